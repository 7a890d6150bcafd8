#include "tests/scenes-good/inc-part.inc"
#declare DOF_Focal = 0.05;
#declare DOF_Eye = <0,0,0>;
#declare DOF_LookAt = <0,0,1>;
#include "libdof.inc"
sphere { <0, 0, 3>, Part_R }
