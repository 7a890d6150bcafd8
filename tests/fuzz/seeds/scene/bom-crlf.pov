sphere { 0, 1 }
box { 0, 1 }plane { x, 1 }
