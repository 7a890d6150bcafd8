// glass-sharp: an in-focus glass sphere over a blurred background.  A clear
// glass sphere (filter 0.95, ior 1.5) of radius 8 cm at 1 m, in focus, in
// front of emissive bars and a lit wall 2.5-2.6 m away, blurred by about
// 21 px at 640 x 480.  Through the sphere the bars appear turned over and
// shrunk, and what each point of the sphere shows depends on where the ray
// crossed the lens: the refracted view is blurred by its own amount, not by
// the sphere's.  A pinhole probe sees one object over the sphere's whole
// disk and no edge inside it, so a sampler that looks for changes of the
// hit object gives the disk one sample per pixel and its refracted bars come
// out speckled; the sphere's shadow on the wall is a radiance step with no
// change of object either.
// Lens: 50 mm at f/1.4 on 36 x 24 mm film, disk aperture, focus 1 m (the
// sphere's centre).
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 1.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
// libdof.inc sits one directory up, in scenes/
#include "../libdof.inc"

background { rgb 0 }
light_source { <-0.8, 0.9, 0.2> color rgb 1 }

// the glass sphere, in focus
sphere { <0.0113, -0.0087, 1.0>, 0.08
  pigment { rgbf <1, 1, 1, 0.95> }
  finish { ambient 0 diffuse 0 reflection 0.05 }
  interior { ior 1.5 } }

// the lit wall behind the bars
plane { z, 2.6 pigment { rgb <0.45, 0.45, 0.5> } }

// emissive bars 2.5 m away, 5 cm deep (no bar is a thin card for
// povcompare's blur measurement); emission 1 to 2.5
box { <-0.5613, -0.6613, 2.45>, <-0.4787, 0.6613, 2.5>
  pigment { rgb <1, 0.4, 0.2> } finish { ambient 0 diffuse 0 emission 2 } }
box { <-0.2613, -0.6613, 2.45>, <-0.1787, 0.6613, 2.5>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } }
box { <0.0387, -0.6613, 2.45>, <0.1213, 0.6613, 2.5>
  pigment { rgb <0.3, 0.6, 1> } finish { ambient 0 diffuse 0 emission 2.5 } }
box { <0.3387, -0.6613, 2.45>, <0.4213, 0.6613, 2.5>
  pigment { rgb <0.4, 1, 0.35> } finish { ambient 0 diffuse 0 emission 1.5 } }
box { <-0.7, 0.1787, 2.42>, <0.7, 0.2413, 2.44>
  pigment { rgb <1, 0.9, 0.6> } finish { ambient 0 diffuse 0 emission 1 } }
