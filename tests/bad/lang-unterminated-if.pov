#version 3.7;
#declare A = 1;
#if (A > 0)
  sphere { 0, 1 }
