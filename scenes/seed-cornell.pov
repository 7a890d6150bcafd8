// seed-cornell: the write-up's second experiment.  A Cornell box 10 m on
// a side (its open front 20 m from the camera, which is what fits it in the
// 26.99 degree vertical view of a 50 mm lens on 36 x 24 mm film), a glass
// sphere at 22.75 m, focus 22.75 m, f/0.025: a 2 m aperture.  Rendered with the
// square aperture (the write-up's: square blur where the walls meet) and with the
// disk.  It measures one emissive card on the back wall (at 29.98 m,
// predicted CoC 21 px at 480 px height), whose surround is the lit wall.
// variant: square DOF_Aperture=1
// variant: disk DOF_Aperture=0
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 0.025; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 22.75; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 1; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background { rgb 0 }
light_source { <0, 4.5, 23.5> color rgb 1 }

// walls, 0.1 m thick, inner faces on x = +-5, y = +-5, z = 30
box { <-5.1, -5, 20>, <-5, 5, 30.1> pigment { rgb <0.75, 0.15, 0.12> } }
box { <5, -5, 20>, <5.1, 5, 30.1> pigment { rgb <0.15, 0.7, 0.18> } }
box { <-5.1, -5.1, 20>, <5.1, -5, 30.1> pigment { rgb 0.75 } }
box { <-5.1, 5, 20>, <5.1, 5.1, 30.1> pigment { rgb 0.75 } }
box { <-5, -5, 30>, <5, 5, 30.1> pigment { rgb 0.75 } }

// the glass sphere at 22.75 m, resting on the floor
sphere { <-2, -3.5, 22.75>, 1.5
  pigment { rgbf <1, 1, 1, 0.95> }
  finish { ambient 0 diffuse 0 reflection 0.05 }
  interior { ior 1.5 } }
// a white block at the back
box { <-1.25, -2, -1.25>, <1.25, 2, 1.25> pigment { rgb 0.75 }
  rotate 25 * y translate <2, -3, 26.5> }

// the measured card: emissive, unlit, slanted 5 degrees, 2 cm in front of the
// back wall (so its shadow hides behind it)
box { <-0.9, -1.9, 0>, <0.9, 1.9, 0.0003> pigment { rgb 1 }
  finish { ambient 0 diffuse 0 emission 1.5 }
  rotate 5 * z translate <-2.2, 1.4, 29.98> }
