// recursion-b: the other half of recursion-a.pov's include loop.
#include "recursion-a.pov"
