#version 3.7;
#include "colors.inc"
sphere { <0, 0, 2>, 0.1 pigment { color Redd } }
