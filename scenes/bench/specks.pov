// specks: sub-pixel bright objects out of focus.  Eight emissive spheres
// 0.3 to 0.65 px across and four emissive rods 0.3 to 0.5 px wide, on black;
// no pixel-centre ray meets a speck or a straight rod (positions a fraction of
// a pixel off the pixel grid at every image size that is 640 x 480 times
// 2^k: the layout is in pixels of the rendered image, reference pixels of
// 640 x 480 times image_height / 480 plus a fraction of a real pixel), in
// front of and behind the plane of focus and blurred by 6 to 12 px at
// 640 x 480 (twice that at 1280 x 960; the objects stay the same number of
// pixels across).  A pinhole probe through the pixel centres sees nothing
// but background, so a sampler that trusts it gives one sample per pixel
// everywhere and loses the objects' light or keeps it as rare bright
// pixels; the objects' projected bounds, grown by their blur, say where
// the light lands.  Emission is set so that each blurred disk averages
// about 0.4 at 640 x 480 (a speck's light spreads as (diameter / CoC)^2, a
// rod's as width / CoC); a sample that hits a speck carries 34 to 430,
// one that hits a rod 6 to 14.
// Lens: 50 mm at f/2.8 on 36 x 24 mm film, disk aperture, focus 1 m (the
// layout assumes f/2.8 only for the emission: another f-number changes the
// blur and the brightness, not the geometry).
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 2.8; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 1.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
// libdof.inc sits one directory up, in scenes/
#include "../libdof.inc"

background { rgb 0 }

// Spk_K: real pixels per reference pixel; Spk_CX, Spk_CY: the image centre
// in real pixels; Spk_P: metres per real pixel at 1 m depth (the film
// height over the focal length, over the image height).  A point at real
// pixel (X, Y) and depth D is <(X - Spk_CX) S, (Spk_CY - Y) S, D>, S = Spk_P D.
// Reference positions are multiples of 8, so Spk_K times them is a whole
// number of pixels down to 160 x 120.
#declare Spk_K = image_height / 480;
#declare Spk_CX = image_width / 2;
#declare Spk_CY = image_height / 2;
#declare Spk_P = DOF_FilmH / (DOF_Focal * image_height);

// the specks
// 0.30 px across at (96 + 0.12, 88 + 0.21), 0.7 m: blur 7.7 px
#declare D_ = 0.7; #declare S_ = Spk_P * D_;
sphere { <(Spk_K * 96 + 0.12 - Spk_CX) * S_, (Spk_CY - Spk_K * 88 - 0.21) * S_, D_>, 0.150 * S_
  pigment { rgb <1, 0.9, 0.8> } finish { ambient 0 diffuse 0 emission 260 } }
// 0.45 px across at (208 + 0.81, 152 + 0.07), 0.62 m: blur 10.9 px
#declare D_ = 0.62; #declare S_ = Spk_P * D_;
sphere { <(Spk_K * 208 + 0.81 - Spk_CX) * S_, (Spk_CY - Spk_K * 152 - 0.07) * S_, D_>, 0.225 * S_
  pigment { rgb <0.8, 0.9, 1> } finish { ambient 0 diffuse 0 emission 236 } }
// 0.65 px across at (320 + 0.03, 96 + 0.88), 0.75 m: blur 6.0 px
#declare D_ = 0.75; #declare S_ = Spk_P * D_;
sphere { <(Spk_K * 320 + 0.03 - Spk_CX) * S_, (Spk_CY - Spk_K * 96 - 0.88) * S_, D_>, 0.325 * S_
  pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 emission 34 } }
// 0.40 px across at (456 + 0.27, 128 + 0.66), 1.6 m: blur 6.7 px
#declare D_ = 1.6; #declare S_ = Spk_P * D_;
sphere { <(Spk_K * 456 + 0.27 - Spk_CX) * S_, (Spk_CY - Spk_K * 128 - 0.66) * S_, D_>, 0.200 * S_
  pigment { rgb <1, 0.7, 0.4> } finish { ambient 0 diffuse 0 emission 112 } }
// 0.55 px across at (560 + 0.91, 200 + 0.34), 2.2 m: blur 9.7 px
#declare D_ = 2.2; #declare S_ = Spk_P * D_;
sphere { <(Spk_K * 560 + 0.91 - Spk_CX) * S_, (Spk_CY - Spk_K * 200 - 0.34) * S_, D_>, 0.275 * S_
  pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 emission 125 } }
// 0.35 px across at (136 + 0.58, 296 + 0.93), 2.8 m: blur 11.5 px
#declare D_ = 2.8; #declare S_ = Spk_P * D_;
sphere { <(Spk_K * 136 + 0.58 - Spk_CX) * S_, (Spk_CY - Spk_K * 296 - 0.93) * S_, D_>, 0.175 * S_
  pigment { rgb <0.6, 0.8, 1> } finish { ambient 0 diffuse 0 emission 430 } }
// 0.50 px across at (392 + 0.16, 336 + 0.47), 0.66 m: blur 9.2 px
#declare D_ = 0.66; #declare S_ = Spk_P * D_;
sphere { <(Spk_K * 392 + 0.16 - Spk_CX) * S_, (Spk_CY - Spk_K * 336 - 0.47) * S_, D_>, 0.250 * S_
  pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 emission 135 } }
// 0.60 px across at (520 + 0.71, 392 + 0.19), 1.9 m: blur 8.5 px
#declare D_ = 1.9; #declare S_ = Spk_P * D_;
sphere { <(Spk_K * 520 + 0.71 - Spk_CX) * S_, (Spk_CY - Spk_K * 392 - 0.19) * S_, D_>, 0.300 * S_
  pigment { rgb <1, 0.85, 0.6> } finish { ambient 0 diffuse 0 emission 80 } }

// the rods: boxes 0.003 D deep (so that no rod is a thin card for
// povcompare's blur measurement), centred at the given point, the length in
// reference pixels, each turned (rotate <a, b, 0>, for the default 50 mm
// lens on 24 mm film) so that its depth points at the camera: its sides are
// seen edge-on and it looks as wide as it is
// vertical, 0.40 px wide, at (264 + 0.20, 256 + 0.00), 0.68 m: blur 8.4 px
#declare D_ = 0.68; #declare S_ = Spk_P * D_;
box { <-0.200 * S_, -60 * Spk_K * S_, 0>, <0.200 * S_, 60 * Spk_K * S_, 0.003 * D_>
  pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 emission 8 }
  rotate <0.915, -3.205, 0>
  translate <(Spk_K * 264 + 0.2 - Spk_CX) * S_, (Spk_CY - Spk_K * 256) * S_, D_> }
// vertical, 0.30 px wide, at (600 + 0.85, 120 + 0.00), 2.5 m: blur 10.7 px
#declare D_ = 2.5; #declare S_ = Spk_P * D_;
box { <-0.150 * S_, -60 * Spk_K * S_, 0>, <0.150 * S_, 60 * Spk_K * S_, 0.003 * D_>
  pigment { rgb <1, 0.9, 0.7> } finish { ambient 0 diffuse 0 emission 14 }
  rotate <-6.592, 15.642, 0>
  translate <(Spk_K * 600 + 0.85 - Spk_CX) * S_, (Spk_CY - Spk_K * 120) * S_, D_> }
// horizontal, 0.50 px wide, at (304 + 0.00, 440 + 0.95), 1.7 m: blur 7.4 px
#declare D_ = 1.7; #declare S_ = Spk_P * D_;
box { <-0.250 * S_, -100 * Spk_K * S_, 0>, <0.250 * S_, 100 * Spk_K * S_, 0.003 * D_>
  pigment { rgb <0.8, 0.9, 1> } finish { ambient 0 diffuse 0 emission 6 }
  rotate 90 * z
  rotate <11.309, -0.917, 0>
  translate <(Spk_K * 304 - Spk_CX) * S_, (Spk_CY - Spk_K * 440 - 0.95) * S_, D_> }
// slanted 30 degrees, 0.35 px wide, at (440 + 0.00, 256 + 0.00), 0.64 m: blur 10.0 px
#declare D_ = 0.64; #declare S_ = Spk_P * D_;
box { <-0.175 * S_, -50 * Spk_K * S_, 0>, <0.175 * S_, 50 * Spk_K * S_, 0.003 * D_>
  pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 emission 11.5 }
  rotate 30 * z
  rotate <0.91, 6.843, 0>
  translate <(Spk_K * 440 - Spk_CX) * S_, (Spk_CY - Spk_K * 256) * S_, D_> }
