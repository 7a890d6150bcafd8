// card: one measurable card (a thin emissive box facing the camera) at 3 m,
// about 40 x 50 px in a 160 x 120 image: the good scene the povcompare cases
// start from (tests/badinput.sh renders it and then breaks the image).
#version 3.7;
#include "camera.inc"
box { <-0.2, -0.25, 0>, <0.2, 0.25, 0.0001> pigment { rgb 1 }
  finish { ambient 0 diffuse 0 emission 1 } rotate 5 * z translate <0, 0, 3> }
