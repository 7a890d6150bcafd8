#version 3.7;
#declare C = rgb <1, 0, 0, 0.5>;
