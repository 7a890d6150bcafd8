#version 3.7;
#macro Card(X, R)
  sphere { X, R }
#end
Card(<0, 0, 2>)
