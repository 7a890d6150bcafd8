// colours: colors.inc's declared colours, colour arithmetic, the colour
// forms and the directives around them; colours-flat.pov is the same
// scene with every colour written as an rgb vector.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "colors.inc"
#include "camera.inc"
#ifndef (Red)
  #error "colors.inc did not declare Red"
#end
#if (version != 3.7)
  #error "colors.inc did not restore #version 3.7"
#end
#ifdef (Colors_Inc_Temp)
  #debug "colours.pov: colors.inc read\n"
#end
#declare Pale = White * 0.8;
#declare Purple = Red + Blue;
#declare Warm = color red 1 green 0.5 blue 0.25;
#declare Half = rgbt <0, 0, 1, 0.5>;
background { color Gray10 }
light_source { <2, 3, -2> color White }
light_source { <-3, 2, -1>, Gray50 }

sphere { <-0.45, 0.2, 2>, 0.1 pigment { Red } }
sphere { <-0.15, 0.2, 2>, 0.1 pigment { color Green } }
sphere { <0.15, 0.2, 2>, 0.1 pigment { Purple } finish { ambient 0.05 } }
sphere { <0.45, 0.2, 2>, 0.1 pigment { color Coral * 0.5 } }
box { <-0.1, -0.1, -0.1>, <0.1, 0.1, 0.1> pigment { Pale } rotate <10, 20, 0>
  translate <-0.3, -0.15, 2.5> }
sphere { <0, -0.15, 2.5>, 0.1 pigment { Warm } }
sphere { <0.3, -0.15, 2.5>, 0.1 pigment { Half } }
sphere { <0.6, -0.15, 2.5>, 0.1 pigment { color Yellow transmit 0.25 } }
sphere { <-0.6, -0.15, 2.5>, 0.1 pigment { rgb CH2RGB(240) } }
plane { y, -0.5 pigment { Gray50 } }
