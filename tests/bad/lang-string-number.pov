#version 3.7;
#declare R = 0.1;
sphere { <0, 0, 2>, "R" }
