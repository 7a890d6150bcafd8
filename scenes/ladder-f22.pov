// ladder-f22: the blur-metric ladder (ladder.inc) at the other end of the
// f-stops: a 200 mm lens at f/22 with a disk aperture focused at 2 m on
// 36 x 24 mm film.  (f/N) f is within 2 % of the 50 mm f/1.4 lens's, so the
// same twelve cards stand at nearly the same depths -- one in focus, CoC 0.5
// to 60 px in front of focus and 6 %, 25 % and 70 % of the far limit behind
// it -- but the view is four times narrower and the cards four times smaller.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.200; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 22; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 2.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background { rgb 0 }
#default { finish { ambient 0 diffuse 0 emission 1 } }
#include "ladder.inc"
