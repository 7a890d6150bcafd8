#version 3.7;
#declare Pos = array[2] { 1, 2, 3 };
