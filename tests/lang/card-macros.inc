// card-macros.inc: macros for tests/lang/macros.pov, defined in an include file
// and called after it has been read.
#macro Post(X, Z, H)
  box { <X - 0.015625, -0.25, Z - 0.015625>, <X + 0.015625, -0.25 + H, Z + 0.015625>
    Glow(0.75) }
#end
#macro Glow(E) pigment { rgb <1, 0.75, 0.5> } finish { ambient 0 diffuse 0 emission E } #end
#local Hidden = 1;     // local to this file
