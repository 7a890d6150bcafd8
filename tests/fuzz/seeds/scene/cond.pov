#ifndef (DOF_Focal)
  #declare X = 1;
#else
  #declare X = 2;
  #if (X = 2) #while (0) #end #end
#end
#ifdef (X)
  sphere { 0, 1 }
#end
/* block /* nested */ comment */ // line comment
#ifdef (image_width) #declare Y = image_height; #end
