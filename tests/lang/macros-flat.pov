// macros-flat: macros.pov's objects written out.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
background { rgb 0 }
light_source { <1, 1, -1> color rgb 1 }

box { <0.109375, -0.25, 2.734375>, <0.140625, 0.0625, 2.765625>
  pigment { rgb <1, 0.75, 0.5> } finish { ambient 0 diffuse 0 emission 0.75 } }
box { <-0.015625, -0.25, 2.484375>, <0.015625, 0, 2.515625>
  pigment { rgb <1, 0.75, 0.5> } finish { ambient 0 diffuse 0 emission 0.75 } }
box { <-0.140625, -0.25, 2.234375>, <-0.109375, -0.0625, 2.265625>
  pigment { rgb <1, 0.75, 0.5> } finish { ambient 0 diffuse 0 emission 0.75 } }
box { <-0.265625, -0.25, 1.984375>, <-0.234375, -0.125, 2.015625>
  pigment { rgb <1, 0.75, 0.5> } finish { ambient 0 diffuse 0 emission 0.75 } }
sphere { <0, 0, 0>, 0.125 pigment { rgb <0.25, 0.5, 1> } translate <-0.125, 0.125, 2> }
sphere { <0, 0, 0>, 0.0625 pigment { rgb <1, 0.25, 0.25> } translate <0.125, 0.125, 2> }
