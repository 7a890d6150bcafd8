#version 3.7;
#declare Pos = array[3];
#declare Pos[0] = 1;
sphere { <Pos[1], 0, 3>, 0.1 }
