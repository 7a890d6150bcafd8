// falloff: smooth light falloff, in and out of focus, and nothing sharp.
// One wall fills the frame, turned 60 degrees about the vertical so that it
// runs from 1.3 m (right edge) to 4.5 m (left edge at 640 x 480); the focus
// is on its middle, 2 m away, so its ends are blurred by about 10 px.  A
// point light 20 cm off the wall, just beyond the right edge of the frame,
// grazes it: the lit radiance falls smoothly from right to left, with no edge, no shadow and no second object anywhere.
// Every pixel is worth one sample, or nearly: a sampler must not be fooled
// into many by the blur or the gradient (and a test of "never worse than
// uniform" has a scene where uniform sampling wastes the most).
// Lens: 50 mm at f/1.4 on 36 x 24 mm film, disk aperture, focus 2 m.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 2.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
// libdof.inc sits one directory up, in scenes/
#include "../libdof.inc"

background { rgb 0 }

// the wall: the plane z = 1 turned 60 degrees about y, so its normal is
// <sin 60, 0, cos 60> and it lies 1 m from the camera along that normal
plane { z, 1 pigment { rgb 0.8 } rotate 60 * y }
// the light: moved 0.2 m off the wall towards the camera from the wall's
// point 0.5 m to the right of the frame's right edge (which is 0.9 m along
// the wall from Wall_N_, the point nearest the camera, the frame's left edge
// 4.6 m) and 0.3 m up
#declare Wall_N_ = <0.8660254, 0, 0.5>;
#declare Wall_U_ = <0.5, 0, -0.8660254>;
light_source { 0.8 * Wall_N_ - 0.4 * Wall_U_ + 0.3 * y color rgb 1.5 }
