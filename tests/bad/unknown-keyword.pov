// unknown-keyword: a POV-Ray object outside the subset.
#version 3.7;
#include "camera.inc"
torus { 1, 0.25 pigment { rgb 1 } translate <0, 0, 3> }
