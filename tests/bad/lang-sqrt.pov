#version 3.7;
#declare A = sqrt(1 - 2);
