#version 3.7;
#declare R = 1;
object { R translate x }
