#version 3.7;
#ifdef Red
#end
