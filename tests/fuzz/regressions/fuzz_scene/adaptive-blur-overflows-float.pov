#version 3.7;
#declare DOF_Focal = 1e99;
#declare DOF_FNumber = 4;
#declare DOF_Focus = 3;
#declare DOF_Eye = <0, 1, -2>;
#declare DOF_LookAt = <0, 0.5, 0>;
#include "libdof.inc"
light_source { <3, 5, -4> color rgb 1 }
plane { y, 0 pigment { rgb 0.8 } }
sphere { <0, 1, 0>, 0.5 pigment { rgb 1 } }
