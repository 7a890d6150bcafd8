// groups-flat: groups.pov's objects written out one by one.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
background { rgb <0.1, 0.1, 0.2> }
light_source { <2, 3, -2> color rgb 1 }

sphere { <-0.15, 0, 0>, 0.1
  pigment { rgb <0.25, 0.5, 1> } finish { ambient 0.05 diffuse 0.8 }
  translate <-0.3, 0.2, 2> }
sphere { <0.15, 0, 0>, 0.1 pigment { rgb <1, 0.25, 0.125> }
  translate <-0.3, 0.2, 2> }
sphere { <-0.15, 0, 0>, 0.1
  pigment { rgb <0.25, 0.5, 1> } finish { ambient 0.05 diffuse 0.8 }
  rotate 30 * z scale 1.5 translate <0.3, -0.1, 2.5> }
sphere { <0.15, 0, 0>, 0.1 pigment { rgb <1, 0.25, 0.125> }
  rotate 30 * z scale 1.5 translate <0.3, -0.1, 2.5> }
box { <-0.1, -0.1, -0.1>, <0.1, 0.1, 0.1> pigment { rgb <0.25, 1, 0.25> }
  rotate <10, 20, 0> translate <0, -0.3, 2> }
sphere { <0, 0.1, 0>, 0.08 pigment { rgb <0.25, 1, 0.25> }
  rotate <10, 20, 0> translate <0, -0.3, 2> }
sphere { <0, 0, 0>, 0.05 pigment { rgb 1 } translate <0, 0.35, 2> }
sphere { <0.125, 0, 0>, 0.05 pigment { rgb <1, 1, 0> } translate <0, 0.35, 2> }
sphere { <0, 0, 0>, 0.0625 pigment { rgb <1, 0, 1> } translate <-0.5, -0.2, 2> }
plane { y, -0.5 pigment { rgb 0.5 } }
