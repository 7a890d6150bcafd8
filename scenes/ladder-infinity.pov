// ladder-infinity: an extreme -- focus at 1e7 m, as good as infinity for a
// 50 mm lens at f/1.4: every lens ray of a pixel runs (almost) parallel to
// its pinhole ray.  The ladder's near cards blur by 0.5 to 60 px from 71 m
// down to 0.6 m; its far cards, at 6 %, 25 % and 70 % of the far limit
// (3.6e-6 px), stand beyond 1e7 m and measure as sharp.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 1e7; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background { rgb 0 }
#default { finish { ambient 0 diffuse 0 emission 1 } }
#include "ladder.inc"
