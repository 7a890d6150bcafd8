// shadow-sharp: hard shadows on an in-focus lit wall.  A point light at the
// upper left lights a grey wall 2 m away (in focus) across the whole frame;
// a sphere outside the frame (radius 6 cm at 1 m, left of the view) throws
// a hard round shadow into the middle of it, and a small sphere resting
// 15 cm in front of the wall (in focus too) throws another beside itself.
// Most of the image is one object, the wall: the shadow edges are steps of
// radiance (about 0.5 to 0.08) with no change of the hit object, and the sphere
// that makes the big one is not in the image at all, so a sampler that
// looks for changes of the hit object, or for the objects the frame shows,
// gives the edges one sample per pixel and leaves them aliased.
// Lens: 50 mm at f/2.8 on 36 x 24 mm film, disk aperture, focus 2 m (the
// wall).
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 2.8; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 2.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
// libdof.inc sits one directory up, in scenes/
#include "../libdof.inc"

background { rgb 0 }
light_source { <-1.0, 1.0, 0> color rgb 1 }

// the wall, in focus
plane { z, 2.0 pigment { rgb 0.8 } }
// outside the frame (it projects 500 px left of the centre at 640 x 480):
// its shadow falls around <0, 0.1, 2> with a radius of about 12 cm
sphere { <-0.5013, 0.5487, 1.0>, 0.06 pigment { rgb <0.8, 0.3, 0.2> } }
// in the frame, right of the centre
sphere { <0.2487, -0.1513, 1.85>, 0.04 pigment { rgb <0.3, 0.5, 0.85> } }
