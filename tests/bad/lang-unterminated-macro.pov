#version 3.7;
#macro Card(X)
  sphere { X, 1 }
