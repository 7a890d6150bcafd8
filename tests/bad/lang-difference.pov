#version 3.7;
difference {
  box { -1, 1 }
  sphere { 0, 1.2 }
}
