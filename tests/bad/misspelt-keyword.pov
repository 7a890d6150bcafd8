// misspelt-keyword: not a POV-Ray word at all.
#version 3.7;
#include "camera.inc"
sphere { <0, 0, 3>, 0.5 pigmnet { rgb 1 } }
