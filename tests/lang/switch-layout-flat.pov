// switch-layout-flat: switch-layout.pov's objects written out.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
background { rgb 0 }
light_source { <0, 2, -2> color rgb 1 }

sphere { <0.125, 0.25, 2>, 0.05 pigment { rgb <1, 0.5, 0> } }
sphere { <0, 0.25, 2>, 0.05 pigment { rgb <0.75, 0.5, 0.25> } }
sphere { <-0.125, 0.25, 2>, 0.05 pigment { rgb <0.5, 0.5, 0.5> } }
sphere { <-0.25, 0.25, 2>, 0.05 pigment { rgb <0.25, 0.5, 0.75> } }
box { <-0.5, -0.175, 1.95>, <-0.45, -0.075, 2.05> pigment { rgb 1 }
  finish { ambient 0 diffuse 0 emission 1 } }
sphere { <-0.375, -0.125, 2>, 0.04 pigment { rgb <1, 0, 0> } }
sphere { <-0.25, -0.125, 2>, 0.04 pigment { rgb <1, 0, 0> } }
sphere { <-0.125, -0.125, 2>, 0.03 pigment { rgb <0, 1, 0> } }
sphere { <0, -0.125, 2>, 0.05 pigment { rgb <0, 1, 0> } }
sphere { <0.125, -0.125, 2>, 0.06 pigment { rgb <0, 0, 1> }
  finish { ambient 0 diffuse 0 emission 0.5 } }
sphere { <0.125, -0.25, 2>, 0.0625 pigment { rgb <0.5, 0.5, 1> } }
sphere { <0.375, 0, 2>, 0.0625 pigment { rgb <1, 0.5, 0> } }
box { <-0.25, 0.25, 2>, <-0.125, 0.375, 2.125>
  pigment { rgb <0.5, 0.5, 0.5> } rotate 15 * y }
