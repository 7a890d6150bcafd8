#version 3.7;
#for (I, 0, 10, 0)
#end
