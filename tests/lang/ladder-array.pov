// ladder-array: a card ladder written the ordinary POV-Ray way: the cards'
// parameters in an array, a #while loop over it, a #macro with #local and
// #if, a declared texture and a union around the cards.  ladder-array-flat.pov
// is the same cards written out; both render bit-identically in doftrace.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
background { rgb 0 }
light_source { <1, 2, -1> color rgb 1 }

#declare Card_Tex = texture {
  pigment { rgb 1 }
  finish { ambient 0 diffuse 0 emission 1 }
}
// each card: centre x, centre y (metres), depth (metres)
#declare Cards = array[5][3] {
  {-0.375, 0.25, 1.5},
  {-0.25, 0, 2},
  {0, 0.25, 2.5},
  {0.25, 0, 3},
  {0.5, 0.25, 4}
};

// A square card of half-side 1/16 of its depth (twice that when Big),
// slanted 5 degrees, at <Cx, Cy, D>.
#macro Card(Cx, Cy, D, Big)
  #local H = 0.0625 * D;
  #if (Big)
    #local H = H * 2;
  #end
  box { <-H, -H, 0>, <H, H, 0.001>
    texture { Card_Tex }
    rotate 5 * z
    translate <Cx, Cy, D> }
#end

union {
  #declare I = 0;
  #while (I < dimension_size(Cards, 1))
    Card(Cards[I][0], Cards[I][1] - 0.125, Cards[I][2], (I = 2))
    #declare I = I + 1;
  #end
  sphere { <0, -0.3, 2>, 0.1 pigment { rgb <1, 0.5, 0.25> } }
}
