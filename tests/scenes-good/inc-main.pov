// A scene that includes a part from its own directory and the camera
// from the include path (tests/test_scene.c).
#version 3.7;
global_settings { assumed_gamma 1 }
#declare DOF_Focal = 0.035;
#declare DOF_Eye = <0, 1, -2>;
#declare DOF_LookAt = <0, 1, 0>;
#include "inc-part.inc"
#include "libdof.inc"
sphere { <0, 0, 0>, Part_R }
