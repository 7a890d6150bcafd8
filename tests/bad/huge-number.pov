// huge-number: a literal past the double range.
#version 3.7;
#include "camera.inc"
sphere { <0, 0, 3>, 1e999 pigment { rgb 1 } }
