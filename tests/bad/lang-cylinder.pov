#version 3.7;
union {
  sphere { 0, 1 }
  cylinder { 0, y, 1 }
}
