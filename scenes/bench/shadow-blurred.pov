// shadow-blurred: hard shadow edges out of focus.  The camera stands 35 cm
// above a lit floor that recedes to the horizon, looking slightly down;
// the focus is on a small sphere 1 m away, so the floor beyond it, with the
// shadows of three boxes and a thin post 2.5-6 m away thrown towards the
// camera by a point light behind them, is blurred by 15-21 px at 640 x 480
// (and the floor's own depth changes along every column).  The shadow
// edges are steps of radiance on one object, the floor: a sampler that
// looks for changes of the hit object sees the boxes' outlines but not the
// shadows they cast, and one that spends samples by predicted blur alone
// gives the blurred edges and the smooth floor around them the same.
// Lens: 50 mm at f/2 on 36 x 24 mm film, disk aperture, focus 1 m (axial).
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 2.0; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 1.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0.35, 0>;
#declare DOF_LookAt = <0, 0.2, 1>;
// libdof.inc sits one directory up, in scenes/
#include "../libdof.inc"

background { rgb <0.25, 0.3, 0.4> }
light_source { <2.5, 2.2, 7.5> color rgb 1.4 }

// the floor, and the in-focus sphere on it (axial depth about 1 m)
plane { y, 0 pigment { rgb <0.7, 0.68, 0.62> } }
sphere { <-0.1513, 0.06, 0.98>, 0.06 pigment { rgb <0.85, 0.3, 0.2> } }

// boxes and a post; their shadows run towards the camera and to the left
box { <-0.15, 0, -0.15>, <0.15, 0.3013, 0.15>
  pigment { rgb <0.3, 0.5, 0.8> } rotate 20 * y translate <0.2487, 0, 2.5> }
box { <-0.2, 0, -0.2>, <0.2, 0.4513, 0.2>
  pigment { rgb <0.8, 0.75, 0.3> } rotate -15 * y translate <-0.6013, 0, 4.0> }
box { <-0.25, 0, -0.25>, <0.25, 0.5487, 0.25>
  pigment { rgb <0.4, 0.7, 0.4> } rotate 35 * y translate <0.9013, 0, 6.0> }
box { <-0.02, 0, -0.02>, <0.02, 0.9013, 0.02>
  pigment { rgb 0.8 } translate <-0.0487, 0, 3.2> }
