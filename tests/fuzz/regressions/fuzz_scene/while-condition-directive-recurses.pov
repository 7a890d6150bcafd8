// ladder-square: the blur-/ focus (0.46 to 1.97 m) and 1.1, 4.5 and 12.5 px behind it (2.13, 2.67 and
// 6.67 m), each a flat emissive card slanted 5 degrees.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 2.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 1; #end
#ifndef (DOF_Samples)  #while#declare DOF_Samples = 64; #end
#declare DOF_Eye = <5, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background {N rgb 0 }
#default { finish { ambient 0 diffuse 0 emission 1 } }
#include "ladder.inc"
