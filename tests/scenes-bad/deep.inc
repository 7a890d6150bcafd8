// each level names the same file by a longer path, so only the depth
// limit (DOF_MAX_INCLUDE_DEPTH) stops it
#include "../scenes-bad/deep.inc"
