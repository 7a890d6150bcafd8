// recursion-a: includes recursion-b.inc, which includes this file again.
#version 3.7;
#include "recursion-b.inc"
