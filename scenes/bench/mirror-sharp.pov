// mirror-sharp: an in-focus flat mirror that shows something blurred.  The
// mirror (0.7 x 0.5 m, at 1.5 m, facing the camera) is in focus, so its
// frame against the lit wall behind it is sharp; what it reflects is five
// emissive bars 1 m behind the camera, whose virtual image lies 1.5 + 2.5 =
// 4 m away along the reflected rays and is blurred by about 15 px at
// 640 x 480.  A pinhole probe sees one object (the mirror) over the whole
// mirror and no edge there, so a sampler that looks for changes of the hit
// object gives the mirror's interior one sample per pixel and the bars'
// blurred images come out as speckle: the variation is in what the
// reflected rays see, which moves with the lens point.
// Lens: 50 mm at f/1.4 on 36 x 24 mm film, disk aperture, focus 1.5 m
// (the mirror); the lit back wall at 3 m blurs by about 12 px.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 1.5; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
// libdof.inc sits one directory up, in scenes/
#include "../libdof.inc"

background { rgb 0 }
// above the bars and in front of them, so they cast no shadow on the wall
light_source { <0.6, 1.2, -0.3> color rgb 1 }

// the lit back wall, 3 m away (blurred)
plane { z, 3 pigment { rgb 0.7 } }

// the mirror: 2 cm thick, its front face at 1.5 m
box { <-0.35, -0.25, 1.5>, <0.35, 0.25, 1.52>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 reflection 1 } }

// the bars, 1 m behind the camera, facing it (5 cm deep, so no bar is a
// thin card for povcompare's blur measurement); emission 1 to 3
box { <-0.8613, -0.587, -1.05>, <-0.7387, 0.613, -1.0>
  pigment { rgb <1, 0.35, 0.2> } finish { ambient 0 diffuse 0 emission 2 } }
box { <-0.4613, -0.587, -1.05>, <-0.3387, 0.613, -1.0>
  pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 emission 1 } }
box { <-0.0613, -0.437, -1.05>, <0.0587, 0.463, -1.0>
  pigment { rgb <0.3, 0.6, 1> } finish { ambient 0 diffuse 0 emission 3 } }
box { <0.3413, -0.587, -1.05>, <0.4587, 0.613, -1.0>
  pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 emission 1.5 } }
box { <0.7413, -0.587, -1.05>, <0.8587, 0.613, -1.0>
  pigment { rgb <0.4, 1, 0.3> } finish { ambient 0 diffuse 0 emission 2 } }
// a horizontal bar across the top of the reflected view, 2 cm in front of
// the others (coplanar faces would make the nearer surface ambiguous)
box { <-0.897, 0.5037, -0.98>, <0.913, 0.5613, -0.95>
  pigment { rgb <1, 0.9, 0.6> } finish { ambient 0 diffuse 0 emission 1 } }
