#version 3.7;
global_settings { assumed_gamma 1 ambient_light rgb <1, 0.5, 0.25> max_trace_level 7 }
#declare DOF_Focal = 0.050;
#declare DOF_FNumber = 2.8;
#declare DOF_Focus = 1.5;
#declare DOF_Aperture = 2;
#declare DOF_Blades = 7;
#declare DOF_Rotation = 15;
#declare DOF_Samples = 16;
#declare DOF_FovModel = 1;
#declare DOF_Fit = 1;
#declare DOF_FilmW = 0.036;
#declare DOF_FilmH = 0.024;
#declare DOF_Eye = <0, 1, -3>;
#declare DOF_LookAt = <0, 0.5, 0>;
#declare DOF_Up = <0, 1, 0.1>;
#include "libdof.inc"
background { color rgb <0.1, 0.2, 0.3> }
light_source { <2, 4, -3>, color rgb 1 }
light_source { <-2, 4, -3> rgb <0.5, 0.5, 0.5> }
