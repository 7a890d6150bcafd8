// seed-spheres: the write-up's first experiment.  Spheres of radius
// 50 mm at 0.25, 0.5 and 1 m and a green sphere of radius 12 m at 50 m (axial
// depths of their centres), seen through a 50 mm lens at f/3.5 on 36 x 24 mm
// film, rendered four times, focused on each of the four depths.  Beside the
// spheres, four flat emissive cards (slanted 5 degrees) sit at the same four
// depths and measure the blur there: 16 predicted CoC values in one table.
// The frame is 3:2 like the film (720 x 480 by default).
// variant: focus-0.25 DOF_Focus=0.25
// variant: focus-0.5 DOF_Focus=0.5
// variant: focus-1 DOF_Focus=1.0
// variant: focus-50 DOF_Focus=50.0
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 3.5; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 0.5; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background { rgb 0 }
light_source { <1.5, 1, -1> color rgb 1 }

// Positions are given in reference pixels of a 720 x 480 image (x right,
// y down from the top-left corner) and scale with image_height: S_ is the
// size of one reference pixel at depth D_ (DOF_FilmH / DOF_Focal metres per
// image height at unit depth, 480 reference pixels to it).
#declare K_ = image_height / 480;
#declare CX_ = image_width / (2 * K_);
#declare PxM_ = DOF_FilmH / (DOF_Focal * 480);

// The spheres, lit by one point light (POV-Ray's default finish).
#declare D_ = 0.25;
#declare S_ = PxM_ * D_;
sphere { <(-20 - CX_) * S_, (240 + 20) * S_, D_>, 0.05 pigment { rgb <1, 0.2, 0.1> } }
#declare D_ = 0.5;
#declare S_ = PxM_ * D_;
sphere { <(250 - CX_) * S_, (240 - 80) * S_, D_>, 0.05 pigment { rgb <0.2, 0.3, 1> } }
#declare D_ = 1.0;
#declare S_ = PxM_ * D_;
sphere { <(470 - CX_) * S_, (240 - 70) * S_, D_>, 0.05 pigment { rgb <1, 0.9, 0.2> } }
#declare D_ = 50;
#declare S_ = PxM_ * D_;
sphere { <(820 - CX_) * S_, (240 + 150) * S_, D_>, 12 pigment { rgb <0.1, 0.8, 0.1> } }

// The depth-marker cards: white, emitting 1, unlit; sized for the largest
// blur each depth gets in the four variants (R up to 28.4 px): at least
// 2R + 40 by 2R + 110 px, and at least R_i + R_j + 16 px apart.
#declare D_ = 0.25;
#declare S_ = PxM_ * D_;
box { <-49, -84, 0> * S_, <49 * S_, 84 * S_, 0.00001 * D_>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <(95 - CX_) * S_, (240 - 350) * S_, D_> }
#declare D_ = 0.5;
#declare S_ = PxM_ * D_;
box { <-35, -70, 0> * S_, <35 * S_, 70 * S_, 0.00001 * D_>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <(255 - CX_) * S_, (240 - 350) * S_, D_> }
#declare D_ = 1.0;
#declare S_ = PxM_ * D_;
box { <-42, -77, 0> * S_, <42 * S_, 77 * S_, 0.00001 * D_>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <(410 - CX_) * S_, (240 - 350) * S_, D_> }
#declare D_ = 50;
#declare S_ = PxM_ * D_;
box { <-49, -84, 0> * S_, <49 * S_, 84 * S_, 0.00001 * D_>
  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 }
  rotate 5 * z translate <(590 - CX_) * S_, (240 - 350) * S_, D_> }
