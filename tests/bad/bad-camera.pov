// bad-camera: a focus breathing lens focused inside its focal length.
#version 3.7;
#declare DOF_Focal = 0.050;
#declare DOF_FNumber = 2;
#declare DOF_Focus = 0.04;
#declare DOF_FovModel = 1;
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"
