// The camera of the language scenes: 50 mm at f/2.8 focused at 2 m on
// 36 x 24 mm film, looking along +z from the origin.
#declare DOF_Focal = 0.050;
#declare DOF_FNumber = 2.8;
#declare DOF_Focus = 2.0;
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "../../scenes/libdof.inc"
