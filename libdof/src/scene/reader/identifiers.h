/* The DOF_* identifiers through which a scene declares its camera: the one
 * table that the reader reads them by, and that tests/test_identifiers.c
 * holds scenes/libdof.inc (POV-Ray's reading of the same names) against,
 * names and defaults, so that the two cannot drift apart. */
#ifndef DOF_IDENTIFIERS_H
#define DOF_IDENTIFIERS_H

enum dof__ident {
    DOF__ID_FOCAL, DOF__ID_FNUMBER, DOF__ID_FILM_W, DOF__ID_FILM_H, DOF__ID_FOCUS,
    DOF__ID_APERTURE, DOF__ID_BLADES, DOF__ID_ROTATION, DOF__ID_SAMPLES,
    DOF__ID_FOV_MODEL, DOF__ID_FIT, DOF__ID_EYE, DOF__ID_LOOK_AT, DOF__ID_UP,
    DOF__ID_PINHOLE, DOF__ID_MIN_SAMPLES, DOF__ID_CONFIDENCE, DOF__ID_VARIANCE,
    DOF__ID_POV_APERTURE_SCALE,
    DOF__ID_COUNT
};

/* What libdof.inc and the reader do with an identifier left undeclared. */
enum dof__ident_use {
    DOF__IDENT_REQUIRED,      /* both fail: no default */
    DOF__IDENT_DEFAULT,       /* both declare `def` (#ifndef ... #declare) */
    DOF__IDENT_POVRAY_DEFAULT,/* libdof.inc declares `def`; POV-Ray's camera
                                 alone uses it, so the reader leaves it */
    DOF__IDENT_POVRAY_OPTIONAL/* POV-Ray's camera alone, used only when set */
};

typedef struct dof__identifier {
    const char *name;
    int n;                    /* 1: a float; 3: a vector */
    enum dof__ident_use use;
    double def[3];            /* the default (DOF__IDENT_*DEFAULT) */
} dof__identifier;

/* Indexed by enum dof__ident, in the order libdof.inc lists them. */
extern const dof__identifier dof__identifiers[DOF__ID_COUNT];

#endif
