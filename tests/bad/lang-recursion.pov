#version 3.7;
#macro Deeper(N)
  Deeper(N + 1)
#end
Deeper(0)
