// macros: macros from an include file, a macro calling macros, a macro
// that sets its caller's identifier through a parameter, an array of
// objects, #for counting down and #ifdef of an include file's #local.
// macros-flat.pov writes out what they make.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
#include "card-macros.inc"
background { rgb 0 }
light_source { <1, 1, -1> color rgb 1 }

#for (I, 3, 0, -1)
  Post(I * 0.125 - 0.25, 2 + I * 0.25, 0.125 + I * 0.0625)
#end
#macro Grow(V, By) #declare V = V * By; #end
#declare R = 0.03125;
Grow(R, 2)
Grow(R, 2)
#declare Balls = array[2] {
  sphere { <0, 0, 0>, R pigment { rgb <0.25, 0.5, 1> } },
  sphere { <0, 0, 0>, R / 2 pigment { rgb <1, 0.25, 0.25> } }
}
#for (K, 0, 1)
  object { Balls[K] translate <K * 0.25 - 0.125, 0.125, 2> }
#end
#ifdef (Hidden)
  sphere { <0, 0.3, 2>, 0.2 }
#end
