#version 3.7;
// no #declare in the loop changes the condition
#declare I = 0;
#while (I < 1)
#end
