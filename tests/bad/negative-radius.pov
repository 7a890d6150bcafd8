// negative-radius
#version 3.7;
#include "camera.inc"
sphere { <0, 0, 3>, -0.5 pigment { rgb 1 } }
