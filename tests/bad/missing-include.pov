// missing-include: an include file that exists nowhere on the search path.
#version 3.7;
#include "camera.inc"
#include "no-such-file.inc"
