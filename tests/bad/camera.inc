// camera.inc - the camera the bad-input scenes share (tests/badinput.sh):
// 50 mm at f/2 focused at 2 m, at the origin looking along +z.
#declare DOF_Focal = 0.050;
#declare DOF_FNumber = 2;
#declare DOF_Focus = 2;
#declare DOF_Samples = 4;
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"
background { rgb 0 }
