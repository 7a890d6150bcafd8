#version 3.7;
#declare N = 3;
#if (N > 2)
  #error "N must be at most 2"
#end
