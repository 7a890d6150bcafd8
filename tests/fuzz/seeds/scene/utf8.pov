sphere { <0,0,1>, 1 } // é utf-8 in a comment
"é"
