// colours-flat: colours.pov's scene with every colour an rgb vector.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
background { rgb 0.1 }
light_source { <2, 3, -2> color rgb 1 }
light_source { <-3, 2, -1> color rgb 0.5 }

sphere { <-0.45, 0.2, 2>, 0.1 pigment { rgb <1, 0, 0> } }
sphere { <-0.15, 0.2, 2>, 0.1 pigment { rgb <0, 1, 0> } }
sphere { <0.15, 0.2, 2>, 0.1 pigment { rgb <1, 0, 1> } finish { ambient 0.05 } }
sphere { <0.45, 0.2, 2>, 0.1 pigment { rgb <0.5, 0.2490195, 0> } }
box { <-0.1, -0.1, -0.1>, <0.1, 0.1, 0.1> pigment { rgb 0.8 } rotate <10, 20, 0>
  translate <-0.3, -0.15, 2.5> }
sphere { <0, -0.15, 2.5>, 0.1 pigment { rgb <1, 0.5, 0.25> } }
sphere { <0.3, -0.15, 2.5>, 0.1 pigment { rgbt <0, 0, 1, 0.5> } }
sphere { <0.6, -0.15, 2.5>, 0.1 pigment { rgbt <1, 1, 0, 0.25> } }
sphere { <-0.6, -0.15, 2.5>, 0.1 pigment { rgb <0, 0, 1> } }
plane { y, -0.5 pigment { rgb 0.5 } }
