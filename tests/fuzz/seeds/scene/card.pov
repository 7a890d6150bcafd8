#version 3.7;
#declare DOF_Focal = 0.050;
#declare DOF_FNumber = 2;
#declare DOF_Focus = 2;
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"
background { rgb 0 }
box { <-0.1, -0.1, 0>, <0.1, 0.1, 0.0001> pigment { rgb 1 }
  finish { ambient 0 diffuse 0 emission 1 } rotate 5 * z translate <0, 0, 3> }
