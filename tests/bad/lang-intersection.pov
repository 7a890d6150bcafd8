#version 3.7;
#declare Lens = intersection { sphere { -0.5 * x, 1 } sphere { 0.5 * x, 1 } }
