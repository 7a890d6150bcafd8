// ladder-polygon: the blur-metric ladder (ladder.inc) through a 50 mm f/1.4 lens
// with a five-blade aperture turned 10 degrees (blade tips on the circle of
// diameter f/N; an odd count, so blur in front of focus is the mirror image of
// blur behind it) focused at 2 m on 36 x 24 mm film.  It measures twelve
// cards: one in focus (the pixel filter alone), CoC 0.5 to 60 px in front of
// focus (0.46 to 1.97 m) and 1.1, 4.5 and 12.5 px behind it (2.13, 2.67 and
// 6.67 m), each a flat emissive card slanted 5 degrees.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 2.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 2; #end
#ifndef (DOF_Blades)   #declare DOF_Blades = 5; #end
#ifndef (DOF_Rotation) #declare DOF_Rotation = 10; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background { rgb 0 }
#default { finish { ambient 0 diffuse 0 emission 1 } }
#include "ladder.inc"
