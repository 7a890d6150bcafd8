// card-offscreen: the card of card.pov moved mostly out of the frame.
#version 3.7;
#include "camera.inc"
box { <-0.2, -0.25, 0>, <0.2, 0.25, 0.0001> pigment { rgb 1 }
  finish { ambient 0 diffuse 0 emission 1 } rotate 5 * z translate <0.9, 0, 3> }
