/* The camera of #include "libdof.inc".  The reader does not parse that file
 * (POV-Ray's camera statement is outside the subset): when a scene includes
 * it, the camera is built here from the same DOF_* identifiers
 * (identifiers.c), checked, and built once for the image size being read;
 * then the defaults libdof.inc declares are declared, as POV-Ray would. */
#include "reader.h"
#include "identifiers.h"

static const char *name_of(int id) { return dof__identifiers[id].name; }
static double default_of(int id) { return dof__identifiers[id].def[0]; }

/* 1 and the value of a declared float identifier, 0 if undeclared. */
static int cam_float(parser *P, pos at, int id, double *out)
{
    const char *name = name_of(id);
    const dof_value *v = sym_get(P, name);
    if (!v)
        return 0;
    if (v->n != 1)
        fail(P, DOF_ERR_SCENE, at,
             "%s must be a float, but it is declared as a %d-component vector",
             name, v->n);
    *out = v->v[0];
    return 1;
}

static int cam_vector(parser *P, pos at, int id, dof_vec3 *out)
{
    const char *name = name_of(id);
    const dof_value *v = sym_get(P, name);
    if (!v)
        return 0;
    if (v->n == 1)
        fail(P, DOF_ERR_SCENE, at, "%s must be a vector, but it is declared as a float",
             name);
    if (v->n > 3)
        fail(P, DOF_ERR_SCENE, at,
             "%s must be a 3-component vector, but it has %d components", name, v->n);
    out->x = v->v[0];
    out->y = v->v[1];
    out->z = v->n > 2 ? v->v[2] : 0.0;
    return 1;
}

/* An integer-valued identifier within [lo, hi], or its default. */
static int cam_int(parser *P, pos at, int id, int lo, int hi, const char *meaning)
{
    double v = default_of(id);
    char b[32];
    cam_float(P, at, id, &v);
    if (!(v >= lo && v <= hi && v == floor(v)))
        fail(P, DOF_ERR_SCENE, at, "%s must be %s, got %s", name_of(id), meaning,
             num_str(v, b, sizeof b));
    return (int)v;
}

void read_libdof_camera(parser *P, pos at)
{
    dof_lens lens, res;
    dof_camera_desc desc;
    dof_status st;
    double fw = default_of(DOF__ID_FILM_W), fh = default_of(DOF__ID_FILM_H);
    double rot = default_of(DOF__ID_ROTATION), fnum = default_of(DOF__ID_FNUMBER);
    double focus = default_of(DOF__ID_FOCUS), pinhole = default_of(DOF__ID_PINHOLE);
    char b[32];
    int i;
    memset(&lens, 0, sizeof lens);
    memset(&desc, 0, sizeof desc);
    if (!cam_float(P, at, DOF__ID_FOCAL, &lens.focal_length))
        fail(P, DOF_ERR_SCENE, at,
             "%s is not declared: libdof.inc needs the focal length in metres "
             "(e.g. #declare %s = 0.050;) before it is included",
             name_of(DOF__ID_FOCAL), name_of(DOF__ID_FOCAL));
    cam_float(P, at, DOF__ID_FNUMBER, &fnum);
    if (cam_float(P, at, DOF__ID_FILM_W, &fw) && !(fw > 0))
        fail(P, DOF_ERR_SCENE, at,
             "%s must be a film width in metres greater than 0, got %s",
             name_of(DOF__ID_FILM_W), num_str(fw, b, sizeof b));
    if (cam_float(P, at, DOF__ID_FILM_H, &fh) && !(fh > 0))
        fail(P, DOF_ERR_SCENE, at,
             "%s must be a film height in metres greater than 0, got %s",
             name_of(DOF__ID_FILM_H), num_str(fh, b, sizeof b));
    cam_float(P, at, DOF__ID_FOCUS, &focus);
    /* DOF_Pinhole = 1 renders the scene through a pinhole while every
     * identifier (the f-number too, which scenes may use for layout) keeps
     * its value. */
    cam_float(P, at, DOF__ID_PINHOLE, &pinhole);
    if (pinhole != 0 && pinhole != 1)
        fail(P, DOF_ERR_SCENE, at, "%s must be 0 or 1, got %s", name_of(DOF__ID_PINHOLE),
             num_str(pinhole, b, sizeof b));
    lens.f_number = pinhole != 0 ? 0 : fnum;
    lens.film_width = fw;
    lens.film_height = fh;
    lens.focus_distance = focus;
    lens.aperture = (dof_aperture_shape)cam_int(P, at, DOF__ID_APERTURE, 0, 2,
                                                "0 (disk), 1 (square) or 2 (polygon)");
    if (lens.aperture == DOF_APERTURE_POLYGON)
        lens.blades = cam_int(P, at, DOF__ID_BLADES, 3, DOF_MAX_BLADES,
                              "an integer from 3 to 64");
    else {
        /* disks and squares have no blades: a valid count is kept as
         * declared, for the record (doftrace writes it into the image) */
        double bl = default_of(DOF__ID_BLADES);
        cam_float(P, at, DOF__ID_BLADES, &bl);
        lens.blades = bl >= 0 && bl <= DOF_MAX_BLADES && bl == floor(bl) ? (int)bl : 0;
    }
    cam_float(P, at, DOF__ID_ROTATION, &rot);
    if (!isfinite(rot))
        fail(P, DOF_ERR_SCENE, at, "%s must be a finite angle in degrees",
             name_of(DOF__ID_ROTATION));
    if (lens.aperture == DOF_APERTURE_SQUARE && rot != 0 && fnum > 0)
        fail(P, DOF_ERR_SCENE, at,
             "DOF_Rotation must be 0 with a square aperture (DOF_Aperture 1): "
             "libdof.inc cannot express a rotated square in POV-Ray; use "
             "DOF_Aperture 2 with DOF_Blades 4");
    lens.rotation = rot * (PI / 180);
    P->camera.samples = cam_int(P, at, DOF__ID_SAMPLES, 1, DOF_MAX_SAMPLES,
                                "an integer from 1 to 1048576");
    lens.fov_model = (dof_fov_model)cam_int(P, at, DOF__ID_FOV_MODEL, 0, 1,
                                            "0 (fixed) or 1 (breathing)");
    lens.fit = (dof_fit)cam_int(P, at, DOF__ID_FIT, 0, 1,
                                "0 (vertical) or 1 (horizontal)");
    st = dof_lens_resolve(&lens, &res);
    if (st != DOF_OK)
        fail(P, DOF_ERR_SCENE, at, "invalid libdof.inc camera: %s", dof_status_string(st));
    if (!cam_vector(P, at, DOF__ID_EYE, &desc.eye))
        fail(P, DOF_ERR_SCENE, at,
             "%s is not declared: libdof.inc needs the camera position as a "
             "vector before it is included", name_of(DOF__ID_EYE));
    if (!cam_vector(P, at, DOF__ID_LOOK_AT, &desc.look_at))
        fail(P, DOF_ERR_SCENE, at,
             "%s is not declared: libdof.inc needs the point the camera looks "
             "at as a vector before it is included", name_of(DOF__ID_LOOK_AT));
    desc.up.x = dof__identifiers[DOF__ID_UP].def[0];
    desc.up.y = dof__identifiers[DOF__ID_UP].def[1];
    desc.up.z = dof__identifiers[DOF__ID_UP].def[2];
    if (cam_vector(P, at, DOF__ID_UP, &desc.up) &&
        desc.up.x == 0 && desc.up.y == 0 && desc.up.z == 0)
        fail(P, DOF_ERR_SCENE, at, "%s must be a non-zero vector", name_of(DOF__ID_UP));
    desc.lens = res;
    desc.width = P->width;
    desc.height = P->height;
    desc.handedness = DOF_LEFT_HANDED;   /* POV-Ray's convention */
    st = dof_camera_init(&P->built, &desc);
    if (st != DOF_OK)
        fail(P, DOF_ERR_SCENE, at, "invalid libdof.inc camera: %s", dof_status_string(st));
    P->camera.present = 1;
    P->camera.lens = res;
    P->camera.eye = desc.eye;
    P->camera.look_at = desc.look_at;
    P->camera.up = desc.up;
    /* libdof.inc declares the defaults it uses (#ifndef ... #declare), so
     * they are declared after it in POV-Ray too; those only POV-Ray's camera
     * reads are left alone, as they always were. */
    for (i = 0; i < DOF__ID_COUNT; i++) {
        const dof__identifier *d = &dof__identifiers[i];
        if (d->use == DOF__IDENT_DEFAULT && !sym_get(P, d->name)) {
            dof_value v;
            memset(&v, 0, sizeof v);
            v.n = d->n;
            memcpy(v.v, d->def, sizeof d->def);
            sym_set(P, d->name, strlen(d->name), &v);
        }
    }
}
