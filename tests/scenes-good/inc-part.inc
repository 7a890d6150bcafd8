// Included by inc-main.pov: one declaration and one object.
#declare Part_R = 0.25;
box { <1, 2, 3>, <-1, -2, -3> }
