// glass-blurred: an out-of-focus glass sphere in front of a sharp lit scene.
// A clear glass sphere (filter 0.95, ior 1.5) of radius 5 cm at 0.55 m,
// blurred by about 24 px at 640 x 480, in front of an in-focus scene 2 m
// away: lit boxes and spheres with hard shadows on a floor and a back wall,
// and two emissive bars.  Seen through the sphere the scene is a small,
// inverted, sharp image (the sphere is a strong lens: its image of the
// scene lies just behind it, far from the plane of focus, so the refracted
// view is blurred by its own amount, different from the sphere's own blur
// and from the scene's).  A sampler that marks the inside of a blurred
// surface as smooth, or takes the sphere's predicted blur for everything it
// shows, misjudges every pixel the sphere covers; its blurred rim also mixes
// the refracted and the direct views.
// Lens: 50 mm at f/2.8 on 36 x 24 mm film, disk aperture, focus 2 m.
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
light_source { <1.0, 1.2, 0.5> color rgb 1 }

// the glass sphere, out of focus, a little left of and above the centre
sphere { <-0.0313, 0.0187, 0.55>, 0.05
  pigment { rgbf <1, 1, 1, 0.95> }
  finish { ambient 0 diffuse 0 reflection 0.05 }
  interior { ior 1.5 } }

// the in-focus scene: back wall, floor, two boxes, three spheres, two bars
plane { z, 2.2013 pigment { rgb <0.6, 0.58, 0.52> } }
plane { y, -0.3987 pigment { rgb <0.5, 0.5, 0.55> } }
box { <-0.15, -0.3987, -0.12>, <0.15, -0.0987, 0.12>
  pigment { rgb <0.75, 0.3, 0.2> } rotate 30 * y translate <-0.2713, 0, 2.0> }
box { <-0.06, -0.3987, -0.06>, <0.06, 0.0813, 0.06>
  pigment { rgb <0.3, 0.6, 0.35> } rotate -20 * y translate <0.2287, 0, 1.95> }
sphere { <0.0113, -0.3187, 1.9>, 0.08 pigment { rgb <0.25, 0.4, 0.85> } }
sphere { <0.4187, 0.2113, 2.05>, 0.1 pigment { rgb <0.9, 0.8, 0.3> } }
sphere { <-0.4613, 0.1787, 2.1>, 0.07 pigment { rgb 0.85 } }
// the bars: 3 cm deep, so neither is a thin card for povcompare's blur
// measurement
box { <-0.1413, 0.3187, 2.13>, <0.1587, 0.3413, 2.16>
  pigment { rgb <1, 0.6, 0.3> } finish { ambient 0 diffuse 0 emission 2 } }
box { <0.0587, -0.1113, 2.13>, <0.0813, 0.3013, 2.16>
  pigment { rgb <0.5, 0.8, 1> } finish { ambient 0 diffuse 0 emission 1.5 } }
