#declare A = 1e308 * 10;
