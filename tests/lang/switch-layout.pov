// switch-layout: a layout computed with #for, #switch (#case, #range,
// #break, #else and a #case falling through to the next), #if / #elseif,
// a recursive macro, a macro that expands to a finish, #undef, the ternary
// operator, vector components and the float and vector functions.
// switch-layout-flat.pov writes out what they compute.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "camera.inc"
background { rgb 0 }
light_source { <0, 2, -2> color rgb 1 }

#macro Glow(E) finish { ambient 0 diffuse 0 emission E } #end

// N spheres, right to left, by recursion
#macro Row(N, Y)
  #if (N > 0)
    sphere { <(N - 3) * 0.125, Y, 2>, 0.05 pigment { rgb <N / 4, 0.5, 1 - N / 4> } }
    Row(N - 1, Y)
  #end
#end
Row(4, 0.25)

#for (K, 0, 5)
  #switch (K)
    #case (0)
      box { <-0.5, -0.175, 1.95>, <-0.45, -0.075, 2.05> pigment { rgb 1 } Glow(1) }
    #break
    #range (1, 2)
      sphere { <-0.5 + K * 0.125, -0.125, 2>, 0.04 pigment { rgb <1, 0, 0> } }
    #break
    #case (3)
    #case (4)
      sphere { <-0.5 + K * 0.125, -0.125, 2>, (mod(K, 2) = 1 ? 0.03 : 0.05)
        pigment { rgb <0, 1, 0> } }
    #break
    #else
      sphere { <-0.5 + K * 0.125, -0.125, 2>, 0.06 pigment { rgb <0, 0, 1> } Glow(0.5) }
  #end
#end

#declare V = vcross(x, y) * 0.25 + <max(0.125, 0.0625, -1), abs(-0.125), 0>;
sphere { <V.x, V.y - 0.375, V.z + 1.75>, sqrt(0.0625) / 4
  pigment { rgb <pow(2, -1), floor(2.7) / 4, ceil(0.2)> } }
#declare A = 2;
#if (A < 1)
  sphere { <0.5, 0, 2>, 0.1 }
#elseif (A >= 2 & A != 3)
  sphere { <0.375, 0, 2>, vlength(<3, 4, 0>) / 80 pigment { rgb <1, 0.5, 0> } }
#else
  sphere { <0.25, 0, 2>, 0.1 }
#end
#undef A
#ifndef (A)
  box { <int(-2.5) / 8, min(3, 2) / 8, 2>, <-0.125, 0.375, 2.125>
    pigment { rgb <0.5, 0.5, 0.5> } rotate degrees(pi / 12) * y }
#end
