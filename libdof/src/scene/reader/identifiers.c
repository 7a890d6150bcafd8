/* The DOF_* identifiers and their defaults (identifiers.h).  Lengths in
 * metres, angles in degrees, as the scene files write them. */
#include "identifiers.h"

const dof__identifier dof__identifiers[DOF__ID_COUNT] = {
    {"DOF_Focal", 1, DOF__IDENT_REQUIRED, {0}},
    {"DOF_FNumber", 1, DOF__IDENT_DEFAULT, {0}},        /* 0: pinhole */
    {"DOF_FilmW", 1, DOF__IDENT_DEFAULT, {0.036}},      /* 36 x 24 mm film */
    {"DOF_FilmH", 1, DOF__IDENT_DEFAULT, {0.024}},
    {"DOF_Focus", 1, DOF__IDENT_DEFAULT, {0}},          /* 0: infinity */
    {"DOF_Aperture", 1, DOF__IDENT_DEFAULT, {0}},       /* 0 disk, 1 square, 2 polygon */
    {"DOF_Blades", 1, DOF__IDENT_DEFAULT, {6}},
    {"DOF_Rotation", 1, DOF__IDENT_DEFAULT, {0}},
    {"DOF_Samples", 1, DOF__IDENT_DEFAULT, {64}},       /* lens samples per pixel */
    {"DOF_FovModel", 1, DOF__IDENT_DEFAULT, {0}},       /* 0 fixed, 1 breathing */
    {"DOF_Fit", 1, DOF__IDENT_DEFAULT, {0}},            /* 0 vertical, 1 horizontal */
    {"DOF_Eye", 3, DOF__IDENT_REQUIRED, {0}},
    {"DOF_LookAt", 3, DOF__IDENT_REQUIRED, {0}},
    {"DOF_Up", 3, DOF__IDENT_DEFAULT, {0, 1, 0}},       /* POV-Ray's y */
    {"DOF_Pinhole", 1, DOF__IDENT_DEFAULT, {0}},
    {"DOF_MinSamples", 1, DOF__IDENT_POVRAY_OPTIONAL, {0}},
    {"DOF_Confidence", 1, DOF__IDENT_POVRAY_OPTIONAL, {0}},
    {"DOF_Variance", 1, DOF__IDENT_POVRAY_OPTIONAL, {0}},
    {"DOF_PovApertureScale", 1, DOF__IDENT_POVRAY_DEFAULT, {2}},
};
