#declare A = (1 + (2 * (3 - (4 / (5 + 0.5e-3)))));
#declare V = <1, 2, 3, 4, 5> / <1, 2, 3, 4, 5>;
#declare W = x + y * 2 + z * 3 + image_width / image_height;
#declare image_width = 320;
#declare K = image_width;
sphere { W, K / 1000 }
