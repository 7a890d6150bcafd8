/* The scene layer's private header: the scene itself, and what the layer's
 * files offer one another.  Calls point one way, down:
 *
 *   render.c, adaptive.c -> shading.c -> hierarchy.c -> shapes.c
 *   render.c, adaptive.c -> scene.c (the default spp) -> reader/, hierarchy.c
 *
 * (render.c and adaptive.c also take camera-ray candidates from
 * hierarchy.c; shading.c takes normals and inside tests from shapes.c), and
 * every file may use the camera layer below (camera_internal.h). */
#ifndef DOF_SCENE_INTERNAL_H
#define DOF_SCENE_INTERNAL_H

#include "dof_scene.h"
#include "../camera/camera_internal.h"

struct dof__accel;

struct dof_scene {
    dof_object *objects;
    size_t n_objects;
    dof_light *lights;
    size_t n_lights;
    dof_rgb background;       /* default 0 */
    dof_rgb ambient_light;    /* global_settings; default 1 */
    double assumed_gamma;     /* global_settings; 1 (the reader refuses others) */
    int max_trace_level;      /* global_settings; default 5 */
    dof_scene_camera camera;  /* as declared */
    dof_camera built;         /* camera.present: the camera the reader built,
                                 for the image size it read the scene for */
    dof_symbol *symbols;      /* every #declare'd identifier, final values */
    size_t n_symbols;
    char **files;             /* files read: [0] the scene, then includes */
    size_t n_files;
    struct dof__accel *accel; /* the bounding-volume hierarchy; NULL: every
                                 ray tests every object */
};

/* Unit vector along a (a zero vector stays zero). */
static inline dof_vec3 vnorm(dof_vec3 a)
{
    double l = sqrt(vdot(a, a));
    return l > 0 ? vscale(a, 1.0 / l) : a;
}

/* shapes.c.  One object's nearest hit t > tmin (INFINITY for none) and the
 * face code (dof_hit_info.face); the outward unit normal at world point p
 * of a hit on `face`; whether world point p is inside (POV-Ray's Inside
 * tests). */
double dof__hit_object(const dof_object *ob, const dof_ray *ray, double tmin, int *face);
dof_vec3 dof__object_normal(const dof_object *ob, dof_vec3 p, int face);
int dof__inside_object(const dof_object *ob, dof_vec3 p);

/* hierarchy.c.  Building and freeing the hierarchy; the nearest hit in
 * (tmin, tmax) through it, or by testing every object when the scene has
 * none (1 and *obj, *face, *t_out, or 0); the objects a camera ray of an
 * image position in [x0, x1] x [y0, y1] can hit, with their blur (-1 when
 * there are more than cap or the scene has no hierarchy: then every object
 * must be tested); and the nearest hit (t > 0) of a camera ray among those
 * n candidates (all objects when n < 0), ties going to the lowest index. */
dof_status dof__accel_build(dof_scene *scene);
void dof__accel_free(dof_scene *scene);
int dof__scene_nearest(const dof_scene *sc, const dof_ray *ray, double tmin, double tmax,
                       size_t *obj, int *face, double *t_out);
int dof__camera_candidates(const dof_scene *sc, const dof_camera *cam, double x0,
                           double y0, double x1, double y1, uint32_t *out, int cap);
/* Where in the image lens rays can see object obj: [q0, q1] x [q2, q3] in
 * pixels (its projection grown by its worst blur and a pixel); its smallest
 * width on the image, px; and that worst blur, px (how far a lens ray's
 * image position strays from the pinhole's).  0 for a plane, an unbounded
 * object or one reaching behind the lens plane. */
int dof__object_footprint(const dof_scene *sc, const dof_camera *cam, size_t obj, double q[4],
                          double *width_px, double *blur_px);
int dof__nearest_among(const dof_scene *scene, const dof_ray *ray, const uint32_t *cand,
                       int n, dof_hit_info *hit);

/* shading.c.  Whether any object transmits light (the render loop asks
 * once); the radiance along a ray; the same for a camera ray whose first
 * surface is looked for among n candidates (all objects when n < 0; later
 * rays test all objects). */
int dof__scene_has_transparency(const dof_scene *scene);
dof_rgb dof__trace(const dof_scene *scene, const dof_ray *ray, int transparency);
dof_rgb dof__trace_camera(const dof_scene *scene, const dof_ray *ray, int transparency,
                          const uint32_t *cand, int n);
/* The same radiance as dof__trace_camera, and the camera ray's first hit
 * (t = INFINITY when nothing is hit): the reconstruction's per-sample
 * depth. */
dof_rgb dof__trace_camera_hit(const dof_scene *scene, const dof_ray *ray, int transparency,
                              const uint32_t *cand, int n, dof_hit_info *hit);
/* Which point lights reach a hit at distance t along `ray` on object obj's
 * `face`, and how: for each light, behind the surface or blocked (code 1),
 * tinted by transparent blockers (2), or fully (3), two bits a light for
 * the first sixteen and hashed beyond; 0 for a surface no light shades.  A
 * change between neighbouring pixels is a shadow edge. */
uint32_t dof__light_signature(const dof_scene *scene, const dof_ray *ray, double t, size_t obj,
                              int face);

/* dof_scene_mirror_unfold, with the reflected ray (unit direction) and
 * what it meets (seen->t along it, INFINITY when nothing), when not
 * NULL. */
int dof__mirror_unfold(const dof_scene *scene, const dof_ray *ray, const dof_hit_info *hit,
                       dof_ray *reflected, dof_hit_info *seen, double *t);

/* reader/.  Reads a scene file (load != 0: from the file `name`) or text
 * into `sc`, which must be zeroed: objects, lights, settings, the declared
 * and the built camera, symbols and files, all owned by sc afterwards.  On
 * failure sc is left zeroed and err says where and why. */
dof_status dof__read_scene(const char *name, const char *text, size_t len, int load,
                           const dof_scene_options *opt, dof_scene *sc, dof_error *err);

#endif
