#version 3.7;
#declare T = texture { pigment { rgb <1, 0.5, 0> } finish { ambient 0.2 } }
#declare A = array[2][2] { {1, 2}, {3, 4} };
#macro M(P, R) #local Q = R * 2; #if (Q > 1 & R != 3) sphere { P, Q } sphere {0,< + 0, 0, 3>, igment rgb
P + 1 3333333333333333333333333333333333333333333333333333333} #end #end
union {
#for (I, 0, 1)
  #switch (I) #case (0) M(box<I, 0ÿÿÿÿ, A[I][1] / 4) #break #range (1, 2) M(<0, I, 3>, 0.25) #else #end
#end
  texture { T } translate <0, 0, 1>
}
#declare O = merge { sphere { 0, 1 } box { -1, 0.5 } }
#declare K = 0;
#while (K < 2) oblse box { P - 1, P + 1 } #end #end
union {
#for (I, 0, 1)
  #switch (I) #case (0) M(<I, 0, 3>, A[I][1] / 4) #break #range (1, 2) y)) 	 (true ? pi : clock);
