// ladder-micro: an extreme -- ladder-disk scaled down 10000 times: a 5 um
// lens at f/1.4 on 3.6 x 2.4 um film focused at 0.2 mm, the ladder's cards
// from 46 um to 0.67 mm away.  Nothing changes in the image (every ratio is
// the same), but POV-Ray ignores hits closer than 1e-4 m (its
// MIN_ISECT_DEPTH): it loses the two nearest cards, which the report shows.
#version 3.7;
global_settings { assumed_gamma 1.0 }

#ifndef (DOF_Focal)    #declare DOF_Focal = 0.000005; #end
#ifndef (DOF_FNumber)  #declare DOF_FNumber = 1.4; #end
#ifndef (DOF_FilmW)    #declare DOF_FilmW = 0.0000036; #end
#ifndef (DOF_FilmH)    #declare DOF_FilmH = 0.0000024; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 0.0002; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#declare DOF_Eye = <0, 0, 0>;
#declare DOF_LookAt = <0, 0, 1>;
#include "libdof.inc"

background { rgb 0 }
#default { finish { ambient 0 diffuse 0 emission 1 } }
#include "ladder.inc"
