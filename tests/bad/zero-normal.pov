// zero-normal: a plane without a direction.
#version 3.7;
#include "camera.inc"
plane { <0, 0, 0>, 3 pigment { rgb 1 } }
