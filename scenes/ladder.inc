// ladder.inc - the blur-metric ladder: twelve flat emissive cards facing the
// camera, each slanted 5 degrees about the view axis, at depths chosen so that
// their predicted circles of confusion run from 0 (one card in focus) through
// 0.5, 1, 2, 4, 8, 16, 32 and 60 px in front of the plane of focus, and 6 %,
// 25 % and 70 % of the far-side limit (the CoC of infinity) behind it.
//
// The layout is in reference pixels of a 640 x 480 image and scales with
// image_height; every card's sharp image keeps at least R_i + R_j + 16 px from
// its neighbours and R + 2 px from the border, so blurs never overlap and no
// card shades another's lens cone (docs/blur-estimator.md).  The near CoC targets
// are in pixels whatever the lens, so overriding DOF_FNumber moves the cards,
// not the blur; the far ones are fractions of the lens's far limit.
//
// Needs, declared before it: DOF_Focal, DOF_FNumber > 0, DOF_FilmW,
// DOF_FilmH, DOF_Focus > 0 (finite), DOF_FovModel and DOF_Fit (libdof.inc
// declares all of them), a camera looking along +z (from DOF_Eye: the cards
// are placed relative to it), and a default finish that makes the cards emit
// (ambient 0 diffuse 0 emission 1).  Either FOV model and either fit.
//
// Lad_S is the size of one reference pixel at the card's depth:
// image_height / 480 px per reference px, film side / (film distance x image
// side) metres per px at unit depth.  Lad_PxA is the CoC in px per dioptre of
// defocus, |1/d - 1/d_f|: (f/N) x film distance x image side / film side
// (the CoC on the film is A v |1/d - 1/d_f| under both FOV models, with v the
// film distance).

// The far cards' CoC as fractions of the far limit; a lens with a huge far
// limit (f/0.025) declares smaller ones so they keep their sizes.
#ifndef (Lad_FarFrac1) #declare Lad_FarFrac1 = 0.06; #end
#ifndef (Lad_FarFrac2) #declare Lad_FarFrac2 = 0.25; #end
#ifndef (Lad_FarFrac3) #declare Lad_FarFrac3 = 0.7; #end

// The fit axis (film height over image height, or with DOF_Fit = 1 film
// width over image width) and the film distance (f, or the image distance
// f d_f / (d_f - f) when breathing), picked by arithmetic: libdof's reader
// has no #if.  Each is exact when the factor is 0.
#declare Lad_FilmSide = DOF_FilmH + DOF_Fit * (DOF_FilmW - DOF_FilmH);
#declare Lad_ImageSide = image_height + DOF_Fit * (image_width - image_height);
#declare Lad_V = DOF_Focal + DOF_FovModel * (DOF_Focal * DOF_Focus / (DOF_Focus - DOF_Focal) - DOF_Focal);
#declare Lad_K = image_height / 480;
#declare Lad_PxM = Lad_FilmSide / (Lad_V * Lad_ImageSide);
#declare Lad_PxA = (DOF_Focal / DOF_FNumber) * Lad_V / Lad_FilmSide * Lad_ImageSide;
#declare Lad_Far = Lad_PxA / DOF_Focus;
#declare Lad_CX = image_width / (2 * Lad_K);
#declare Lad_CY = 240;

// card 01: near CoC 60 px
#declare Lad_D = 1 / (1 / DOF_Focus + 60 * Lad_K / Lad_PxA);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-52, -88, 0> * Lad_S, <52 * Lad_S, 88 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(100 - Lad_CX) * Lad_S, (Lad_CY - 128) * Lad_S, Lad_D> + DOF_Eye }

// card 02: near CoC 32 px
#declare Lad_D = 1 / (1 / DOF_Focus + 32 * Lad_K / Lad_PxA);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-38, -74, 0> * Lad_S, <38 * Lad_S, 74 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(266 - Lad_CX) * Lad_S, (Lad_CY - 128) * Lad_S, Lad_D> + DOF_Eye }

// card 03: near CoC 16 px
#declare Lad_D = 1 / (1 / DOF_Focus + 16 * Lad_K / Lad_PxA);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-30, -66, 0> * Lad_S, <30 * Lad_S, 66 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(386 - Lad_CX) * Lad_S, (Lad_CY - 128) * Lad_S, Lad_D> + DOF_Eye }

// card 04: far, Lad_FarFrac3 (0.7) of the far limit
#declare Lad_D = DOF_Focus / (1 - Lad_FarFrac3);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-29, -65, 0> * Lad_S, <29 * Lad_S, 65 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(486 - Lad_CX) * Lad_S, (Lad_CY - 128) * Lad_S, Lad_D> + DOF_Eye }

// card 05: near CoC 8 px
#declare Lad_D = 1 / (1 / DOF_Focus + 8 * Lad_K / Lad_PxA);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-26, -62, 0> * Lad_S, <26 * Lad_S, 62 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(578 - Lad_CX) * Lad_S, (Lad_CY - 128) * Lad_S, Lad_D> + DOF_Eye }

// card 06: near CoC 4 px
#declare Lad_D = 1 / (1 / DOF_Focus + 4 * Lad_K / Lad_PxA);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-24, -60, 0> * Lad_S, <24 * Lad_S, 60 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(70 - Lad_CX) * Lad_S, (Lad_CY - 330) * Lad_S, Lad_D> + DOF_Eye }

// card 07: far, Lad_FarFrac2 (0.25) of the far limit
#declare Lad_D = DOF_Focus / (1 - Lad_FarFrac2);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-25, -61, 0> * Lad_S, <25 * Lad_S, 61 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(150 - Lad_CX) * Lad_S, (Lad_CY - 330) * Lad_S, Lad_D> + DOF_Eye }

// card 08: near CoC 2 px
#declare Lad_D = 1 / (1 / DOF_Focus + 2 * Lad_K / Lad_PxA);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-23, -59, 0> * Lad_S, <23 * Lad_S, 59 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(230 - Lad_CX) * Lad_S, (Lad_CY - 330) * Lad_S, Lad_D> + DOF_Eye }

// card 09: near CoC 1 px
#declare Lad_D = 1 / (1 / DOF_Focus + 1 * Lad_K / Lad_PxA);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-22.5, -58.5, 0> * Lad_S, <22.5 * Lad_S, 58.5 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(310 - Lad_CX) * Lad_S, (Lad_CY - 330) * Lad_S, Lad_D> + DOF_Eye }

// card 10: far, Lad_FarFrac1 (0.06) of the far limit
#declare Lad_D = DOF_Focus / (1 - Lad_FarFrac1);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-23, -59, 0> * Lad_S, <23 * Lad_S, 59 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(390 - Lad_CX) * Lad_S, (Lad_CY - 330) * Lad_S, Lad_D> + DOF_Eye }

// card 11: near CoC 0.5 px
#declare Lad_D = 1 / (1 / DOF_Focus + 0.5 * Lad_K / Lad_PxA);
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-22.5, -58.5, 0> * Lad_S, <22.5 * Lad_S, 58.5 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(470 - Lad_CX) * Lad_S, (Lad_CY - 330) * Lad_S, Lad_D> + DOF_Eye }

// card 12: in focus
#declare Lad_D = DOF_Focus;
#declare Lad_S = Lad_K * Lad_PxM * Lad_D;
box { <-22, -58, 0> * Lad_S, <22 * Lad_S, 58 * Lad_S, 0.00001 * Lad_D>
  pigment { rgb 1 }
  rotate 5 * z
  translate <(550 - Lad_CX) * Lad_S, (Lad_CY - 330) * Lad_S, Lad_D> + DOF_Eye }
