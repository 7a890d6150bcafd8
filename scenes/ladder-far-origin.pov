// ladder-far-origin: an extreme -- the blur-metric ladder of ladder-disk
// (50 mm, f/1.4, focus 2 m) with the camera 1.7e6 m from the origin, at
// <1e6, -1e6, 1e6>: every coordinate carries six more digits, and the
// results must not depend on where the origin is.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 2.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <1000000, -1000000, 1000000>;
#declare DOF_LookAt = DOF_Eye + z;
#include "libdof.inc"

background { rgb 0 }
#default { finish { ambient 0 diffuse 0 emission 1 } }
#include "ladder.inc"
