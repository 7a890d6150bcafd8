#version 3.7;
sphere { <0, 0, 3>, 1
  texture { Chrome_Metal } }
