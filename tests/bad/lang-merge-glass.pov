#version 3.7;
merge {
  sphere { <0, 0, 3>, 1 }
  sphere { <0.5, 0, 3>, 1 pigment { rgbf <1, 1, 1, 0.9> } }
}
