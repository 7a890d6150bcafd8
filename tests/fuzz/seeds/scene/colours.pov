#version 3.7;
#declare Colors_Inc_Temp = version;
#ifndef (White) #declare White = rgb 1; #end
#declare Red = color red 1 green 0 blue 0;
#declare Clear = rgbf 1;
#declare Gray50 = White * 0.5;
#declare C = (Red + Gray50) * <0.5, 1, 1> + rgbt <0, 0, 0.25, 0.5>;
#ifndef (C) #debug "colours: C\n" #warning "no \"C\"" #end
background { color Gray50 filter 0.5 }
light_source { <0, 5, 0>, White * 0.8 }
sphere { <0, 0, 3>, 1 pigment { C } }
sphere { <1, 0, 3>, 1 pigment { color Red green 0.5 transmit C.transmit } }
box { -1, 1 pigment { rgbft <0.1, 0.2, 0.3, 0.4, 0.5> } translate 3 * z }
#if (C.blue > 1) #error "blue" #end
