// nan-radius: a radius whose expression would be inf - inf = NaN; the first
// overflowing product is reported.
#version 3.7;
#include "camera.inc"
#declare Big = 1e300;
sphere { <0, 0, 3>, Big * Big - Big * Big pigment { rgb 1 } }
