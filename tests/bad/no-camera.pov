// no-camera: a valid scene that never includes libdof.inc.
#version 3.7;
background { rgb 0 }
sphere { <0, 0, 3>, 0.5 pigment { rgb 1 } }
