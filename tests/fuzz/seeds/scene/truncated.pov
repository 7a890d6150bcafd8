sphere { <0, 0, 3>, 1 pigment { rgb
