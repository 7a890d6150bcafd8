// mirror-blurred: an out-of-focus mirror that shows something sharp.  A
// flat mirror 0.8 m away, turned 45 degrees about the vertical, folds the
// view onto a lit side wall 1.2 m to the right, so the wall's virtual image
// lies 0.8 + 1.2 = 2 m away: in focus, like the lit back wall seen directly
// around the mirror.  The mirror itself is blurred by 14-26 px at 640 x 480
// (its edges, and its depth from 0.64 to 0.96 m).  A sampler that treats
// the inside of a blurred surface as smooth (its predicted blur is large,
// its hit object constant) undersamples the mirror, though the spheres and
// bars it shows are sharp and the view through it moves with the lens
// point; and where the blurred frame overlaps the sharp back wall both
// views mix.
// Lens: 50 mm at f/2 on 36 x 24 mm film, disk aperture, focus 2 m (the back
// wall and the mirror's virtual image).
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 2.0; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 2.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
// libdof.inc sits one directory up, in scenes/
#include "../libdof.inc"

background { rgb 0 }
light_source { <0.6, 0.7, 0.3> color rgb 1 }

// the back wall at 2 m, seen directly around the mirror (in focus)
plane { z, 2.0013 pigment { rgb <0.65, 0.6, 0.5> } }
// lit spheres resting against it
sphere { <-0.4113, 0.2187, 1.9>, 0.09 pigment { rgb <0.8, 0.25, 0.15> } }
sphere { <0.3687, -0.2613, 1.92>, 0.07 pigment { rgb <0.2, 0.45, 0.85> } }

// the side wall on the right, facing the mirror; its part seen in the mirror
// maps to the plane z = 2 (the mirror swaps x and z - 0.8)
box { <1.2013, -1, -0.5>, <1.25, 1, 1.95> pigment { rgb <0.55, 0.65, 0.55> } }
// on it: lit spheres and emissive bars, all about 2 m from the camera by
// way of the mirror; the bars are 4 cm thick
sphere { <1.1313, 0.0587, 0.7413>, 0.06 pigment { rgb <0.9, 0.8, 0.2> } }
sphere { <1.1013, -0.1413, 1.0113>, 0.08 pigment { rgb <0.85, 0.3, 0.6> } }
sphere { <1.0787, 0.1913, 1.0613>, 0.05 pigment { rgb 0.85 } }
box { <1.16, -0.2413, 0.5187>, <1.2, 0.2387, 0.5413>
  pigment { rgb <1, 0.5, 0.2> } finish { ambient 0 diffuse 0 emission 1.5 } }
box { <1.16, -0.2213, 1.1187>, <1.2, 0.2387, 1.1313>
  pigment { rgb <0.4, 0.8, 1> } finish { ambient 0 diffuse 0 emission 2 } }
box { <1.16, -0.2913, 0.6113>, <1.2, -0.2787, 1.0887>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } }

// the mirror: 0.44 x 0.26 m, 1 cm thick, turned so that its front faces
// the camera and the side wall (normal <1, 0, -1>/sqrt 2)
box { <-0.22, -0.13, -0.005>, <0.22, 0.13, 0.005>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 reflection 1 }
  rotate -45 * y translate <0, 0, 0.8> }
