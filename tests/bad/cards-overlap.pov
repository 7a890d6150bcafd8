// cards-overlap: two cards whose blurs run into each other (4 px apart).
#version 3.7;
#include "camera.inc"
box { <-0.2, -0.25, 0>, <0.2, 0.25, 0.0001> pigment { rgb 1 }
  finish { ambient 0 diffuse 0 emission 1 } rotate 5 * z translate <-0.22, 0, 3> }
box { <-0.2, -0.25, 0>, <0.2, 0.25, 0.0001> pigment { rgb 1 }
  finish { ambient 0 diffuse 0 emission 1 } rotate 5 * z translate <0.22, 0, 3> }
