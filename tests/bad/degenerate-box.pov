// degenerate-box: both corners at z = 3, a box without depth.
#version 3.7;
#include "camera.inc"
box { <-1, -1, 3>, <1, 1, 3> pigment { rgb 1 } }
