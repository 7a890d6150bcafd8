#version 3.7;
#declare A = 1 + 2 * 3 - 4 / 5;
#declare B = <1, 2, 3> * 2 + <1, 1> - 1;
#declare C = -(A - 1) * --+-2;
#declare D = <A, B.x, 3>;
