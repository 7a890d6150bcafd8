/* The tracer: spheres, boxes and planes under affine transforms, shaded the
 * way POV-Ray 3.7 shades the project's subset.  A brute-force loop over the
 * objects (see the README for where that stops scaling). */
#include "dof.h"
#include "internal.h"

#include <math.h>
#include <stddef.h>

typedef dof_vec3 vec3;

static vec3 v3(double x, double y, double z)
{
    vec3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}
static vec3 add(vec3 a, vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static vec3 sub(vec3 a, vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static vec3 mul(vec3 a, double s) { return v3(a.x * s, a.y * s, a.z * s); }
static double dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static vec3 norm(vec3 a)
{
    double l = sqrt(dot(a, a));
    return l > 0 ? mul(a, 1.0 / l) : a;
}

static dof_rgb rgb(double r, double g, double b)
{
    dof_rgb c;
    c.r = r;
    c.g = g;
    c.b = b;
    return c;
}

/* x -> M x + t, and the linear part alone (for directions). */
static vec3 xf_point(const dof_xform *x, vec3 p)
{
    return v3(x->m[0][0] * p.x + x->m[0][1] * p.y + x->m[0][2] * p.z + x->m[0][3],
              x->m[1][0] * p.x + x->m[1][1] * p.y + x->m[1][2] * p.z + x->m[1][3],
              x->m[2][0] * p.x + x->m[2][1] * p.y + x->m[2][2] * p.z + x->m[2][3]);
}
static vec3 xf_dir(const dof_xform *x, vec3 d)
{
    return v3(x->m[0][0] * d.x + x->m[0][1] * d.y + x->m[0][2] * d.z,
              x->m[1][0] * d.x + x->m[1][1] * d.y + x->m[1][2] * d.z,
              x->m[2][0] * d.x + x->m[2][1] * d.y + x->m[2][2] * d.z);
}
/* Normals transform by the inverse transpose: n_world = (M^-1)^T n_obj,
 * and to_object holds M^-1. */
static vec3 xf_normal(const dof_xform *inv, vec3 n)
{
    return v3(inv->m[0][0] * n.x + inv->m[1][0] * n.y + inv->m[2][0] * n.z,
              inv->m[0][1] * n.x + inv->m[1][1] * n.y + inv->m[2][1] * n.z,
              inv->m[0][2] * n.x + inv->m[1][2] * n.y + inv->m[2][2] * n.z);
}

/* Nearest root t > tmin of the ray o + t d (d of any length) with the
 * sphere |x - c| = r, or INFINITY.  The discriminant is formed from the
 * perpendicular from the centre to the ray (Haines et al., "Precision
 * Improvements for Ray/Sphere Intersection", Ray Tracing Gems, 2019) and
 * the roots as c/q and q (no cancellation between -b and the root). */
static double hit_sphere(vec3 o, vec3 d, vec3 c, double r, double tmin, int *face)
{
    double len = sqrt(dot(d, d)), b, disc, q, t0, t1, cc, s;
    vec3 dn, f, perp;
    if (!(len > 0))
        return INFINITY;
    dn = mul(d, 1.0 / len);
    f = sub(o, c);
    b = dot(f, dn);
    perp = sub(f, mul(dn, b));
    disc = (r - sqrt(dot(perp, perp))) * (r + sqrt(dot(perp, perp)));
    if (disc < 0)
        return INFINITY;
    cc = dot(f, f) - r * r;
    s = sqrt(disc);
    q = b >= 0 ? -(b + s) : -(b - s);
    if (q == 0)
        return tmin < 0 ? 0 : INFINITY;
    t0 = cc / q;
    t1 = q;
    if (t0 > t1) {
        double tt = t0;
        t0 = t1;
        t1 = tt;
    }
    /* t in units of the object-space direction's length */
    t0 /= len;
    t1 /= len;
    if (t0 > tmin) {
        *face = 0;
        return t0;
    }
    if (t1 > tmin) {
        *face = 1;
        return t1;
    }
    return INFINITY;
}

/* Slab test; *face gets the axis (0..2) of the face hit, plus 3 when the
 * hit is on the max side.  Zero direction components are handled without
 * 0 * inf. */
static double hit_box(vec3 o, vec3 d, vec3 lo, vec3 hi, double tmin, int *face)
{
    double tn = -INFINITY, tf = INFINITY;
    int fn = -1, ff = -1, i;
    double oo[3], dd[3], l[3], h[3];
    oo[0] = o.x; oo[1] = o.y; oo[2] = o.z;
    dd[0] = d.x; dd[1] = d.y; dd[2] = d.z;
    l[0] = lo.x; l[1] = lo.y; l[2] = lo.z;
    h[0] = hi.x; h[1] = hi.y; h[2] = hi.z;
    for (i = 0; i < 3; i++) {
        double inv, t1, t2;
        int f1, f2;
        if (dd[i] == 0) {
            if (oo[i] < l[i] || oo[i] > h[i])
                return INFINITY;
            continue;
        }
        inv = 1.0 / dd[i];
        t1 = (l[i] - oo[i]) * inv;
        t2 = (h[i] - oo[i]) * inv;
        f1 = i;
        f2 = i + 3;
        if (t1 > t2) {
            double t = t1;
            int f = f1;
            t1 = t2;
            t2 = t;
            f1 = f2;
            f2 = f;
        }
        if (t1 > tn) {
            tn = t1;
            fn = f1;
        }
        if (t2 < tf) {
            tf = t2;
            ff = f2;
        }
        if (tn > tf)
            return INFINITY;
    }
    if (tn > tmin && fn >= 0) {
        *face = fn;
        return tn;
    }
    if (tf > tmin && ff >= 0 && isfinite(tf)) {
        *face = ff;
        return tf;
    }
    return INFINITY;
}

static double hit_plane(vec3 o, vec3 d, vec3 n, double r, double tmin)
{
    double dn = dot(n, d), t;
    if (dn == 0)
        return INFINITY;
    t = (r - dot(n, o)) / dn;
    return t > tmin ? t : INFINITY;
}

/* Intersects one object; returns t (world units along the world ray) and
 * the face code for the normal. */
static double hit_object(const dof_object *ob, const dof_ray *ray, double tmin,
                         int *face)
{
    vec3 o = ray->origin, d = ray->dir;
    if (ob->transformed) {
        o = xf_point(&ob->to_object, o);
        d = xf_dir(&ob->to_object, d);
    }
    switch (ob->kind) {
    case DOF_SPHERE:
        return hit_sphere(o, d, ob->p, ob->r, tmin, face);
    case DOF_BOX:
        return hit_box(o, d, ob->p, ob->q, tmin, face);
    case DOF_PLANE:
        *face = 0;
        return hit_plane(o, d, ob->p, ob->r, tmin);
    }
    return INFINITY;
}

/* The geometric (outward) unit normal at world point p of a hit. */
static vec3 object_normal(const dof_object *ob, vec3 p, int face)
{
    vec3 n, po = ob->transformed ? xf_point(&ob->to_object, p) : p;
    switch (ob->kind) {
    case DOF_SPHERE:
        n = sub(po, ob->p);
        break;
    case DOF_BOX: {
        int axis = face % 3;
        double s = face >= 3 ? 1.0 : -1.0;
        n = v3(axis == 0 ? s : 0, axis == 1 ? s : 0, axis == 2 ? s : 0);
        break;
    }
    default:
        n = ob->p;
        break;
    }
    if (ob->transformed)
        n = xf_normal(&ob->to_object, n);
    return norm(n);
}

static int intersect(const dof_scene *sc, const dof_ray *ray, double tmin,
                     double tmax, size_t *obj, int *face, double *t_out)
{
    double best = tmax;
    size_t i, bi = 0;
    int found = 0, f = 0, bf = 0;
    for (i = 0; i < sc->n_objects; i++) {
        double t = hit_object(&sc->objects[i], ray, tmin, &f);
        if (t < best) {
            best = t;
            bi = i;
            bf = f;
            found = 1;
        }
    }
    if (found) {
        *obj = bi;
        *face = bf;
        *t_out = best;
    }
    return found;
}

int dof_scene_intersect(const dof_scene *scene, const dof_ray *ray,
                        double tmin, dof_hit_info *hit)
{
    size_t obj = 0;
    int face = 0;
    double t = INFINITY;
    if (!scene || !ray)
        return 0;
    if (!intersect(scene, ray, tmin, INFINITY, &obj, &face, &t))
        return 0;
    if (hit) {
        hit->t = t;
        hit->object = obj;
    }
    return 1;
}

/* Secondary rays start on a surface; hits closer than this (relative to the
 * size of the coordinates) are the surface itself. */
static double surface_epsilon(vec3 p)
{
    double m = fabs(p.x);
    m = fabs(p.y) > m ? fabs(p.y) : m;
    m = fabs(p.z) > m ? fabs(p.z) : m;
    return 1e-9 * (m > 1 ? m : 1);
}

static double max3(dof_rgb c)
{
    double m = c.r > c.g ? c.r : c.g;
    return m > c.b ? m : c.b;
}

/* The fraction of a light's colour that reaches p: 0 behind an opaque
 * object; through transparent objects, filtered by their colour. */
static dof_rgb light_through(const dof_scene *sc, vec3 p, vec3 to_light,
                             double dist)
{
    dof_rgb att = rgb(1, 1, 1);
    dof_ray r;
    double start = surface_epsilon(p), t;
    size_t obj;
    int face, guard;
    r.origin = p;
    r.dir = to_light;
    /* Walk through every surface between p and the light. */
    for (guard = 0; guard < 64; guard++) {
        const dof_object *ob;
        double f, tr;
        if (!intersect(sc, &r, start, dist, &obj, &face, &t))
            return att;
        ob = &sc->objects[obj];
        f = ob->filter;
        tr = ob->transmit;
        if (f + tr <= 0)
            return rgb(0, 0, 0);
        att.r *= f * ob->pigment.r + tr;
        att.g *= f * ob->pigment.g + tr;
        att.b *= f * ob->pigment.b + tr;
        if (max3(att) <= 0)
            return att;
        start = t + surface_epsilon(add(r.origin, mul(r.dir, t)));
    }
    return att;
}

typedef struct trace_state {
    const dof_scene *sc;
    int max_level;
} trace_state;

static dof_rgb trace_ray(const trace_state *ts, const dof_ray *ray, double tmin,
                         int level, double weight, int inside, double ior_here);

/* POV-Ray 3.7's shading of one hit for the subset (see README, "The
 * tracer"): ambient and emission, Lambertian diffuse from point lights
 * with hard (filtered) shadows, then reflection and transmission added. */
static dof_rgb shade(const trace_state *ts, const dof_ray *ray, double t,
                     size_t obj, int face, int level, double weight,
                     int inside, double ior_here)
{
    const dof_scene *sc = ts->sc;
    const dof_object *ob = &sc->objects[obj];
    vec3 p = add(ray->origin, mul(ray->dir, t));
    vec3 n = object_normal(ob, p, face);
    double cosi = dot(n, ray->dir);
    int entering = cosi < 0;
    vec3 ns = entering ? n : mul(n, -1.0);   /* facing the incoming ray */
    dof_rgb pig = ob->pigment, c, local;
    double f = ob->filter, tr = ob->transmit, opaque = 1.0 - f - tr;
    size_t i;

    local.r = pig.r * (ob->finish.ambient.r * sc->ambient_light.r + ob->finish.emission.r);
    local.g = pig.g * (ob->finish.ambient.g * sc->ambient_light.g + ob->finish.emission.g);
    local.b = pig.b * (ob->finish.ambient.b * sc->ambient_light.b + ob->finish.emission.b);
    if (ob->finish.diffuse > 0) {
        for (i = 0; i < sc->n_lights; i++) {
            const dof_light *li = &sc->lights[i];
            vec3 l = sub(li->position, p);
            double dist = sqrt(dot(l, l)), ndl;
            dof_rgb vis;
            if (!(dist > 0))
                continue;
            l = mul(l, 1.0 / dist);
            ndl = dot(ns, l);
            if (ndl <= 0)
                continue;
            vis = light_through(sc, p, l, dist);
            local.r += pig.r * ob->finish.diffuse * ndl * li->color.r * vis.r;
            local.g += pig.g * ob->finish.diffuse * ndl * li->color.g * vis.g;
            local.b += pig.b * ob->finish.diffuse * ndl * li->color.b * vis.b;
        }
    }
    c = rgb(local.r * opaque, local.g * opaque, local.b * opaque);

    /* reflection */
    if (max3(ob->finish.reflection) > 0) {
        double w = weight * max3(ob->finish.reflection);
        dof_ray rr;
        dof_rgb rc;
        rr.origin = p;
        rr.dir = norm(sub(ray->dir, mul(ns, 2.0 * dot(ray->dir, ns))));
        rc = trace_ray(ts, &rr, surface_epsilon(p), level + 1, w, inside, ior_here);
        c.r += ob->finish.reflection.r * rc.r;
        c.g += ob->finish.reflection.g * rc.g;
        c.b += ob->finish.reflection.b * rc.b;
    }

    /* transmission, refracted by the interior's ior */
    if (f + tr > 0) {
        dof_rgb k = rgb(f * pig.r + tr, f * pig.g + tr, f * pig.b + tr);
        double w = weight * max3(k);
        dof_ray tr_ray;
        dof_rgb tc;
        double eta, c1, c2sq;
        int now_inside = entering ? 1 : 0;
        double n1 = entering ? 1.0 : ob->ior, n2 = entering ? ob->ior : 1.0;
        (void)ior_here;
        tr_ray.origin = p;
        eta = n1 / n2;
        c1 = -dot(ray->dir, ns);
        c2sq = 1.0 - eta * eta * (1.0 - c1 * c1);
        if (eta == 1.0) {
            tr_ray.dir = ray->dir;
        } else if (c2sq < 0) {
            /* total internal reflection: the transmitted share reflects */
            tr_ray.dir = norm(sub(ray->dir, mul(ns, 2.0 * dot(ray->dir, ns))));
            now_inside = inside;
        } else {
            tr_ray.dir = norm(add(mul(ray->dir, eta), mul(ns, eta * c1 - sqrt(c2sq))));
        }
        tc = trace_ray(ts, &tr_ray, surface_epsilon(p), level + 1, w, now_inside, n2);
        c.r += k.r * tc.r;
        c.g += k.g * tc.g;
        c.b += k.b * tc.b;
    }
    return c;
}

/* POV-Ray stops tracing a ray whose contribution falls below adc_bailout
 * (1/255) and past max_trace_level; such rays return black. */
#define ADC_BAILOUT (1.0 / 255.0)

static dof_rgb trace_ray(const trace_state *ts, const dof_ray *ray, double tmin,
                         int level, double weight, int inside, double ior_here)
{
    size_t obj;
    int face;
    double t;
    if (level > ts->max_level || weight < ADC_BAILOUT)
        return rgb(0, 0, 0);
    if (!intersect(ts->sc, ray, tmin, INFINITY, &obj, &face, &t))
        return ts->sc->background;
    return shade(ts, ray, t, obj, face, level, weight, inside, ior_here);
}

dof_rgb dof_trace(const dof_scene *scene, const dof_ray *ray)
{
    trace_state ts;
    ts.sc = scene;
    ts.max_level = scene->max_trace_level > 0 ? scene->max_trace_level : 5;
    if (ts.max_level > 256)
        ts.max_level = 256;
    return trace_ray(&ts, ray, 0.0, 1, 1.0, 0, 1.0);
}
