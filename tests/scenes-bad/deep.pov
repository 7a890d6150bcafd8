// the depth limit: deep.inc includes itself by ever longer paths
#include "deep.inc"
