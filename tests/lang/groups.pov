// groups: unions with transforms and textures on the group.  A group's
// texture fills the members that have none of their own (POV-Ray's rule), a
// nested group's texture wins over the outer one, object { } copies a
// declared group with transforms of its own, and merge of opaque members is
// a union.  groups-flat.pov writes every object out with the texture and
// the transforms it ends up with.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
background { rgb <0.1, 0.1, 0.2> }
light_source { <2, 3, -2> color rgb 1 }

#declare Red = pigment { rgb <1, 0.25, 0.125> }
#declare Soft = finish { ambient 0.05 diffuse 0.8 }
#declare Blue = texture { pigment { rgb <0.25, 0.5, 1> } finish { Soft } }
#declare Pair = union {
  sphere { <-0.15, 0, 0>, 0.1 }
  sphere { <0.15, 0, 0>, 0.1 pigment { Red } }
  texture { Blue }
}
object { Pair translate <-0.3, 0.2, 2> }
object { Pair rotate 30 * z scale 1.5 translate <0.3, -0.1, 2.5> }
merge {
  box { <-0.1, -0.1, -0.1>, <0.1, 0.1, 0.1> }
  sphere { <0, 0.1, 0>, 0.08 }
  pigment { rgb <0.25, 1, 0.25> }
  rotate <10, 20, 0>
  translate <0, -0.3, 2>
}
union {
  union { sphere { <0, 0, 0>, 0.05 } pigment { rgb 1 } }
  sphere { <0.125, 0, 0>, 0.05 }
  translate <0, 0.35, 2>
  pigment { rgb <1, 1, 0> }
}
#declare Ball = sphere { <0, 0, 0>, 0.0625 }
object { Ball pigment { rgb <1, 0, 1> } translate <-0.5, -0.2, 2> }
plane { y, -0.5 pigment { rgb 0.5 } }
