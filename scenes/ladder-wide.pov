// ladder-wide: the blur-metric ladder (ladder.inc) through a lens unlike the
// others: 24 mm at f/1.4 with a seven-blade aperture, focus breathing (the
// film at the image distance, 24.59 mm for focus at 1 m) and horizontal fit
// (the film's 36 mm width spans the image).  Twelve cards: one in focus,
// CoC 0.5 to 60 px in front of focus (0.11 to 0.94 m) and 0.45, 1.9 and
// 5.2 px behind it (1.06, 1.33 and 3.33 m).  An odd blade count, so blur in
// front of focus is the mirror image of blur behind it.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.024; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 1.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 2; #end
#ifndef (DOF_Blades)   #declare DOF_Blades = 7; #end
#ifndef (DOF_Rotation) #declare DOF_Rotation = 0; #end
#ifndef (DOF_FovModel) #declare DOF_FovModel = 1; #end
#ifndef (DOF_Fit)      #declare DOF_Fit = 1; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background { rgb 0 }
#default { finish { ambient 0 diffuse 0 emission 1 } }
#include "ladder.inc"
