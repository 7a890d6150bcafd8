/* Shading: the radiance along a ray, by POV-Ray 3.7's rules for the
 * project's subset -- ambient and emission, point lights with hard shadows
 * tinted by transparent blockers, refraction through interiors, mirror
 * reflection, max_trace_level and adc_bailout as POV-Ray counts them.  Rays
 * find their surfaces through the hierarchy's queries (hierarchy.c); the
 * normals and inside tests are the shapes' (shapes.c). */
#include "scene_internal.h"

#include <math.h>
#include <stddef.h>

typedef dof_vec3 vec3;

static dof_rgb rgb(double r, double g, double b)
{
    dof_rgb c;
    c.r = r;
    c.g = g;
    c.b = b;
    return c;
}

/* Secondary rays start exactly at the hit point (as in POV-Ray, without an
 * offset along the normal) and ignore hits closer than this: the rounding
 * error of a point computed as o + t d is a few ulps of |o| + t, and 1e-9 of
 * that is far above it yet far below any feature the scenes have. */
static double surface_epsilon(const dof_ray *ray, double t)
{
    double m = fabs(ray->origin.x);
    m = fabs(ray->origin.y) > m ? fabs(ray->origin.y) : m;
    m = fabs(ray->origin.z) > m ? fabs(ray->origin.z) : m;
    return 1e-9 * (m + t) + 1e-300;
}

static double max3(dof_rgb c)
{
    double m = fabs(c.r) > fabs(c.g) ? fabs(c.r) : fabs(c.g);
    return m > fabs(c.b) ? m : fabs(c.b);
}

/* POV-Ray's grey value (base/types.h weights). */
static double grey(dof_rgb c) { return 0.297 * c.r + 0.589 * c.g + 0.114 * c.b; }

/* A ray's contribution below this is not traced (POV-Ray's adc_bailout). */
#define ADC_BAILOUT (1.0 / 255.0)
/* Interiors a ray can be nested in before the list stops growing. */
#define MAX_INTERIORS 16

/* The objects a ray is inside, innermost last (POV-Ray's interior list). */
typedef struct interiors {
    int n;
    size_t obj[MAX_INTERIORS];
} interiors;

/* The fraction of a light's colour that reaches p: 0 behind an opaque
 * object; each transparent surface crossed tints it by rgb f + t (a
 * transparent sphere tints twice, once per surface, as POV-Ray does).
 * Shadow rays go straight and use no trace level. */
static dof_rgb light_through(const dof_scene *sc, const dof_ray *from, double t_hit,
                             vec3 p, vec3 to_light, double dist)
{
    dof_rgb att = rgb(1, 1, 1);
    dof_ray r;
    double start = surface_epsilon(from, t_hit), t, end;
    size_t obj;
    int face, guard;
    r.origin = p;
    r.dir = to_light;
    end = dist * (1.0 - 1e-9);
    for (guard = 0; guard < 1024; guard++) {
        const dof_object *ob;
        if (!dof__scene_nearest(sc, &r, start, end, &obj, &face, &t))
            return att;
        ob = &sc->objects[obj];
        if (ob->filter + ob->transmit == 0)
            return rgb(0, 0, 0);
        att.r *= ob->pigment.r * ob->filter + ob->transmit;
        att.g *= ob->pigment.g * ob->filter + ob->transmit;
        att.b *= ob->pigment.b * ob->filter + ob->transmit;
        if (max3(att) <= 1e-10)
            return rgb(0, 0, 0);
        start = t + surface_epsilon(&r, t);
    }
    return att;
}

typedef struct tracer {
    const dof_scene *sc;
    int max_level;
} tracer;

static dof_rgb trace_ray(const tracer *tr, const dof_ray *ray, double tmin,
                         int level, double weight, const interiors *in,
                         int continued);

static vec3 reflect(vec3 d, vec3 n) { return vnorm(vsub(d, vscale(n, 2.0 * vdot(d, n)))); }

/* The ior ratio n_from / n_to for a ray crossing object `obj`'s surface,
 * and the interior list on the other side (POV-Ray's ComputeRefraction). */
static double ior_step(const dof_scene *sc, const interiors *in, size_t obj,
                       interiors *out)
{
    int i, k = -1;
    double ior = sc->objects[obj].ior > 0 ? sc->objects[obj].ior : 1.0;
    *out = *in;
    for (i = 0; i < in->n; i++)
        if (in->obj[i] == obj)
            k = i;
    if (in->n == 0) {
        out->n = 1;
        out->obj[0] = obj;
        return 1.0 / ior;
    }
    if (k == in->n - 1) {
        /* leaving the innermost interior */
        out->n--;
        return ior / (out->n ? sc->objects[out->obj[out->n - 1]].ior : 1.0);
    }
    if (k >= 0) {
        /* leaving an interior that is not the innermost: no bending */
        for (i = k; i + 1 < in->n; i++)
            out->obj[i] = in->obj[i + 1];
        out->n--;
        return 1.0;
    }
    /* entering a nested interior */
    {
        double from = sc->objects[in->obj[in->n - 1]].ior;
        if (out->n < MAX_INTERIORS)
            out->obj[out->n++] = obj;
        return from / ior;
    }
}

/* POV-Ray 3.7's shading of a hit for the subset (#version 3.7 rules; see
 * the README, "The tracer"):
 *   local = C (Ka ambient_light + Ke) a + sum over lights C S Kd (N.L) a,
 *   with opacity a = 1 - filter - transmit and S the light reaching the
 *   point through transparent blockers;
 *   + T (x) trace(transmitted), T = C filter + transmit, refracted by the
 *     ior ratio (a total internal reflection adds the reflected light
 *     untinted and suppresses the mirror term);
 *   + Kr (x) trace(reflected).
 * The shading normal faces the incoming ray: every surface is two-sided. */
static dof_rgb shade(const tracer *tr, const dof_ray *ray, double t, size_t obj,
                     int face, int level, double weight, const interiors *in)
{
    const dof_scene *sc = tr->sc;
    const dof_object *ob = &sc->objects[obj];
    dof_rgb C = ob->pigment, col, T;
    double a = 1.0 - ob->filter - ob->transmit, eps;
    double trans;
    int tir = 0, reflects;
    size_t i;
    vec3 p, n;

    col.r = C.r * (ob->finish.ambient.r * sc->ambient_light.r + ob->finish.emission.r) * a;
    col.g = C.g * (ob->finish.ambient.g * sc->ambient_light.g + ob->finish.emission.g) * a;
    col.b = C.b * (ob->finish.ambient.b * sc->ambient_light.b + ob->finish.emission.b) * a;
    T = rgb(C.r * ob->filter + ob->transmit, C.g * ob->filter + ob->transmit,
            C.b * ob->filter + ob->transmit);
    trans = fabs(grey(T));
    if (trans > 1)
        trans = 1;
    reflects = ob->finish.reflection.r != 0 || ob->finish.reflection.g != 0 ||
               ob->finish.reflection.b != 0;
    /* Ambient and emission are all an unlit, opaque, non-reflecting surface
     * shows: no point, normal or secondary ray is needed. */
    if (!(ob->finish.diffuse != 0 && sc->n_lights > 0) && !(trans > ADC_BAILOUT) && !reflects)
        return col;
    p = vadd(ray->origin, vscale(ray->dir, t));
    n = dof__object_normal(ob, p, face);
    eps = surface_epsilon(ray, t);
    if (vdot(n, ray->dir) > 0)
        n = vscale(n, -1.0);
    if (ob->finish.diffuse != 0) {
        for (i = 0; i < sc->n_lights; i++) {
            const dof_light *li = &sc->lights[i];
            vec3 l = vsub(li->position, p);
            double dist = sqrt(vdot(l, l)), c, k;
            dof_rgb S;
            if (!(dist > 0))
                continue;
            l = vscale(l, 1.0 / dist);
            c = vdot(n, l);
            if (c < 1e-10)
                continue;   /* the light is behind the surface */
            S = light_through(sc, ray, t, p, l, dist);
            k = ob->finish.diffuse * c * a;
            col.r += C.r * li->color.r * S.r * k;
            col.g += C.g * li->color.g * S.g * k;
            col.b += C.b * li->color.b * S.b * k;
        }
    }

    if (trans > ADC_BAILOUT) {
        double w2 = weight * max3(T), eta, c1, k;
        interiors in2;
        dof_ray r2;
        dof_rgb R;
        eta = ior_step(sc, in, obj, &in2);
        r2.origin = p;
        if (fabs(eta - 1.0) < 1e-10) {
            r2.dir = ray->dir;
            R = trace_ray(tr, &r2, eps, level, w2, &in2, 1);
        } else {
            c1 = -vdot(ray->dir, n);
            k = 1.0 + eta * eta * (c1 * c1 - 1.0);
            if (k < 0) {
                tir = 1;
                r2.dir = reflect(ray->dir, n);
                R = trace_ray(tr, &r2, eps, level, w2, in, 0);
            } else {
                r2.dir = vnorm(vadd(vscale(ray->dir, eta), vscale(n, eta * c1 - sqrt(k))));
                R = trace_ray(tr, &r2, eps, level, w2, &in2, 0);
            }
        }
        if (tir) {
            col.r += R.r;
            col.g += R.g;
            col.b += R.b;
        } else {
            col.r += T.r * R.r;
            col.g += T.g * R.g;
            col.b += T.b * R.b;
        }
    }
    if (!tir && reflects) {
        dof_ray r2;
        dof_rgb R;
        r2.origin = p;
        r2.dir = reflect(ray->dir, n);
        R = trace_ray(tr, &r2, eps, level, weight * max3(ob->finish.reflection), in, 0);
        col.r += ob->finish.reflection.r * R.r;
        col.g += ob->finish.reflection.g * R.g;
        col.b += ob->finish.reflection.b * R.b;
    }
    return col;
}

/* A ray's radiance, saturated at DOF_MAX_RADIANCE: with colours at most
 * DOF_MAX_RADIANCE_FACTOR (the reader's cap) a shading step multiplies it
 * by at most ~1e60, so no step overflows, and gains above 1 per bounce
 * (reflection 2 between two mirrors) stop growing instead of reaching inf. */
static dof_rgb saturate(dof_rgb c)
{
    c.r = c.r < DOF_MAX_RADIANCE ? c.r : DOF_MAX_RADIANCE;
    c.g = c.g < DOF_MAX_RADIANCE ? c.g : DOF_MAX_RADIANCE;
    c.b = c.b < DOF_MAX_RADIANCE ? c.b : DOF_MAX_RADIANCE;
    return c;
}

/* A ray past max_trace_level surface hits, or worth less than adc_bailout,
 * returns black; a ray that escapes returns the background.  A straight
 * pass through an ior-1 surface ("continued") uses no level. */
static dof_rgb trace_ray(const tracer *tr, const dof_ray *ray, double tmin,
                         int level, double weight, const interiors *in,
                         int continued)
{
    size_t obj;
    int face;
    double t;
    if (level >= tr->max_level || weight < ADC_BAILOUT)
        return rgb(0, 0, 0);
    if (!dof__scene_nearest(tr->sc, ray, tmin, INFINITY, &obj, &face, &t))
        return tr->sc->background;
    if (!continued)
        level++;
    return saturate(shade(tr, ray, t, obj, face, level, weight, in));
}

int dof__scene_has_transparency(const dof_scene *scene)
{
    size_t i;
    for (i = 0; i < scene->n_objects; i++)
        if (scene->objects[i].filter != 0 || scene->objects[i].transmit != 0)
            return 1;
    return 0;
}

/* The tracer's state for a camera ray.  The ray starts inside every object
 * that contains its origin; the list matters only where light is
 * transmitted. */
static void camera_start(const dof_scene *scene, const dof_ray *ray, int transparency,
                         tracer *tr, interiors *in)
{
    size_t i;
    tr->sc = scene;
    tr->max_level = scene->max_trace_level > 0 ? scene->max_trace_level : 5;
    if (tr->max_level > 256)
        tr->max_level = 256;
    in->n = 0;
    for (i = 0; transparency && i < scene->n_objects && in->n < MAX_INTERIORS; i++)
        if (dof__inside_object(&scene->objects[i], ray->origin))
            in->obj[in->n++] = i;
}

dof_rgb dof__trace(const dof_scene *scene, const dof_ray *ray, int transparency)
{
    tracer tr;
    interiors in;
    camera_start(scene, ray, transparency, &tr, &in);
    return trace_ray(&tr, ray, 0.0, 0, 1.0, &in, 0);
}

dof_rgb dof__trace_camera(const dof_scene *scene, const dof_ray *ray, int transparency,
                          const uint32_t *cand, int n)
{
    tracer tr;
    interiors in;
    dof_hit_info hit;
    if (n < 0)
        return dof__trace(scene, ray, transparency);
    camera_start(scene, ray, transparency, &tr, &in);
    /* trace_ray's first step, over the candidates only */
    if (!dof__nearest_among(scene, ray, cand, n, &hit))
        return scene->background;
    return saturate(shade(&tr, ray, hit.t, hit.object, hit.face, 1, 1.0, &in));
}

dof_rgb dof__trace_camera_hit(const dof_scene *scene, const dof_ray *ray, int transparency,
                              const uint32_t *cand, int n, dof_hit_info *hit)
{
    tracer tr;
    interiors in;
    int found;
    camera_start(scene, ray, transparency, &tr, &in);
    /* trace_ray's first step at level 0, weight 1: the same radiance as
     * dof__trace_camera, with the first hit kept */
    found = n < 0 ? dof__scene_nearest(scene, ray, 0.0, INFINITY, &hit->object, &hit->face, &hit->t)
                  : dof__nearest_among(scene, ray, cand, n, hit);
    if (!found) {
        hit->t = INFINITY;
        return scene->background;
    }
    return saturate(shade(&tr, ray, hit->t, hit->object, hit->face, 1, 1.0, &in));
}

int dof__mirror_unfold(const dof_scene *scene, const dof_ray *ray, const dof_hit_info *hit,
                       dof_ray *reflected, dof_hit_info *seen, double *t)
{
    const dof_object *ob, *next;
    int max_level, face;
    size_t obj;
    double t2;
    dof_ray r2;
    vec3 p, n;
    if (!scene || !ray || !hit || !t || !(hit->t < INFINITY) || hit->object >= scene->n_objects)
        return 0;
    ob = &scene->objects[hit->object];
    max_level = scene->max_trace_level > 0 ? scene->max_trace_level : 5;
    /* flat: a box's face or a plane, whatever affine map took it there */
    if (ob->kind != DOF_BOX && ob->kind != DOF_PLANE)
        return 0;
    /* it shows nothing but what it reflects (shade's terms: no ambient or
     * emission, no lit diffuse, nothing transmitted), and the reflection
     * is traced (a second level, worth more than adc_bailout) */
    if (ob->filter != 0 || ob->transmit != 0 || (ob->finish.diffuse != 0 && scene->n_lights > 0) ||
        ob->pigment.r * (ob->finish.ambient.r * scene->ambient_light.r + ob->finish.emission.r) != 0 ||
        ob->pigment.g * (ob->finish.ambient.g * scene->ambient_light.g + ob->finish.emission.g) != 0 ||
        ob->pigment.b * (ob->finish.ambient.b * scene->ambient_light.b + ob->finish.emission.b) != 0 ||
        max3(ob->finish.reflection) < ADC_BAILOUT || max_level < 2 ||
        !(max3(ob->finish.reflection) > 0))
        return 0;
    p = vadd(ray->origin, vscale(ray->dir, hit->t));
    n = dof__object_normal(ob, p, hit->face);
    if (vdot(n, ray->dir) > 0)
        n = vscale(n, -1.0);
    r2.origin = p;
    r2.dir = reflect(ray->dir, n);
    if (reflected)
        *reflected = r2;
    if (!dof__scene_nearest(scene, &r2, surface_epsilon(ray, hit->t), INFINITY, &obj, &face, &t2)) {
        if (seen) {
            seen->t = INFINITY;
            seen->object = 0;
            seen->face = 0;
        }
        *t = INFINITY;
        return 1;
    }
    next = &scene->objects[obj];
    /* what it shows must itself lie at its depth */
    if (dof_object_fixed(next))
        return 0;
    if (seen) {
        seen->t = t2;
        seen->object = obj;
        seen->face = face;
    }
    /* r2.dir is a unit vector, ray->dir need not be */
    *t = hit->t + t2 / sqrt(vdot(ray->dir, ray->dir));
    return 1;
}

int dof_scene_mirror_unfold(const dof_scene *scene, const dof_ray *ray, const dof_hit_info *hit,
                            double *t)
{
    return dof__mirror_unfold(scene, ray, hit, NULL, NULL, t);
}

dof_rgb dof_trace(const dof_scene *scene, const dof_ray *ray)
{
    return dof__trace(scene, ray, dof__scene_has_transparency(scene));
}

uint32_t dof__light_signature(const dof_scene *scene, const dof_ray *ray, double t, size_t obj,
                              int face)
{
    const dof_object *ob = &scene->objects[obj];
    uint32_t sig = 0;
    size_t i;
    vec3 p, n;
    if (ob->finish.diffuse == 0 || scene->n_lights == 0)
        return 0;
    p = vadd(ray->origin, vscale(ray->dir, t));
    n = dof__object_normal(ob, p, face);
    if (vdot(n, ray->dir) > 0)
        n = vscale(n, -1.0);
    for (i = 0; i < scene->n_lights; i++) {
        vec3 l = vsub(scene->lights[i].position, p);
        double dist = sqrt(vdot(l, l));
        uint32_t code = 1;   /* behind the surface or blocked */
        if (dist > 0) {
            l = vscale(l, 1.0 / dist);
            if (vdot(n, l) >= 1e-10) {
                dof_rgb S = light_through(scene, ray, t, p, l, dist);
                double m = max3(S);
                code = m >= 1.0 ? 3u : m > 0 ? 2u : 1u;
            }
        }
        /* two bits a light for the first sixteen, then a hash */
        sig = i < 16 ? sig | code << (2 * i) : (sig ^ code) * 16777619u;
    }
    return sig;
}
