// ladder-array-flat: ladder-array.pov's cards written out, one by one.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
background { rgb 0 }
light_source { <1, 2, -1> color rgb 1 }

box { <-0.09375, -0.09375, 0>, <0.09375, 0.09375, 0.001>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <-0.375, 0.125, 1.5> }
box { <-0.125, -0.125, 0>, <0.125, 0.125, 0.001>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <-0.25, -0.125, 2> }
box { <-0.3125, -0.3125, 0>, <0.3125, 0.3125, 0.001>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <0, 0.125, 2.5> }
box { <-0.1875, -0.1875, 0>, <0.1875, 0.1875, 0.001>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <0.25, -0.125, 3> }
box { <-0.25, -0.25, 0>, <0.25, 0.25, 0.001>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <0.5, 0.125, 4> }
sphere { <0, -0.3, 2>, 0.1 pigment { rgb <1, 0.5, 0.25> } }
