#version 3.7;
#declare Pos = array[3] { 1, 2, 3 };
#declare I = 0;
#while (I < 4)
  sphere { <Pos[I], 0, 3>, 0.1 }
  #declare I = I + 1;
#end
