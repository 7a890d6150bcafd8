// no-card: a scene for povcompare without anything to measure.
#version 3.7;
#include "camera.inc"
sphere { <0, 0, 3>, 0.3 pigment { rgb 1 } finish { emission 1 } }
