#version 3.7;
#macro Card(X)
  sphere { X, 1 }
#end
Card(<0, 0, 2>, 1)
