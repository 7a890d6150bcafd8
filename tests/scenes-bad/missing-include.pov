sphere { <0, 0, 3>, 1 }
  #include "no-such-file.inc"
