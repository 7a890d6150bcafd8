// includes itself: an include recursion
#include "self.pov"
