// ladder-f0025: an extreme of the numerical-stability work -- the write-up's
// f/0.025 on a 50 mm lens, an aperture 2 m across, focused at 20 m.  The
// blur-metric ladder (ladder.inc) then stands within a metre of the plane of
// focus: one card in focus, CoC 0.5 to 60 px in front of focus (19.4 to
// 19.99 m) and 1 %, 4.5 % and 12.5 % of the far limit (100 px) behind it
// (1, 4.5 and 12.5 px at 20.2, 20.9 and 22.9 m).
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.050; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 0.025; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 20.0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare Lad_FarFrac1 = 0.01;
#declare Lad_FarFrac2 = 0.045;
#declare Lad_FarFrac3 = 0.125;
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background { rgb 0 }
#default { finish { ambient 0 diffuse 0 emission 1 } }
#include "ladder.inc"
