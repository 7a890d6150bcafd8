#version 3.7;
#declare DOF_Focal = 0.035;
#declare DOF_FNumber = 4;
#declare DOF_Focus = 3;
#declare DOF_Eye = <0, 1, -4>;
#declare DOF_LookAt = <0, 0.5, 0>;
#include "libdof.inc"
#default { finish { ambient 0.2 diffuse 0.7 } }
light_source { <3, 5, -4> color rgb 1 }
plane { y, 0 pigment { rgb <0.8, 0.8, 0.8> } finish { reflection 0.2 } }
plane { <0, 0, -2>, 5 pigment { rgb 0.5 } }
sphere { <0, 1, 0>, 0.5 pigment { rgbf <1, 1, 1, 0.9> } interior { ior 1.5 } }
sphere { 0, 0.3 scale <1, 2, 1> rotate <10, 20, 30> translate <1, 0.6, 0.5>
  pigment { color rgb <1, 0, 0> } finish { emission 0.5 ambient rgb <0.1, 0.2, 0.3> } }
box { <-1, 0, 1>, <-0.5, 1, 1.5> pigment { color <0.2, 0.4, 0.6, 0.1, 0.2> }
  rotate 45 * y }
box { <0.5, 0, -1>, <1, 0.5, -0.5> pigment { colour rgbf 0.5 } finish { diffuse 0 reflection rgb <0.1, 0.2, 0.3> } }
