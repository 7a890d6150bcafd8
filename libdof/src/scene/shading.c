/* The tracer: spheres, boxes and planes under affine transforms, shaded the
 * way POV-Ray 3.7 shades the project's subset.  A brute-force loop over the
 * objects (see the README for where that stops scaling). */
#include "dof.h"
#include "../camera/camera_internal.h"

#include <math.h>
#include <stddef.h>

typedef dof_vec3 vec3;

static vec3 norm(vec3 a)
{
    double l = sqrt(vdot(a, a));
    return l > 0 ? vscale(a, 1.0 / l) : a;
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
    double dd = vdot(d, d), len, b, disc, q, t0, t1, cc, s, pl, tmin0 = tmin, r0, r1;
    vec3 dn, f, perp;
    int e = 0;
    if (!(dd >= 1e-290 && dd <= 1e290)) {
        /* |d| beyond 1e+-145: d.d would overflow or underflow (a valid
         * direction then missed everything).  Rescale d by a power of two,
         * which is exact, and t and tmin with it.  Zero, infinite or NaN
         * directions miss. */
        double m = fabs(d.x) > fabs(d.y) ? fabs(d.x) : fabs(d.y);
        m = fabs(d.z) > m ? fabs(d.z) : m;
        if (!(m > 0) || !(m < INFINITY) || dd != dd)
            return INFINITY;
        frexp(m, &e);
        d = v3(ldexp(d.x, -e), ldexp(d.y, -e), ldexp(d.z, -e));
        tmin = ldexp(tmin, e);
        dd = vdot(d, d);
    }
    /* Directions of unit length (every world-space ray) skip the
     * normalisation: |dd - 1| within 4 ulps means len = 1 to within 2 ulps. */
    if (fabs(dd - 1.0) <= 0x1p-51) {
        len = 1.0;
        dn = d;
    } else {
        len = sqrt(dd);
        dn = vscale(d, 1.0 / len);
    }
    f = vsub(o, c);
    b = vdot(f, dn);
    perp = vsub(f, vscale(dn, b));
    pl = sqrt(vdot(perp, perp));
    disc = (r - pl) * (r + pl);
    if (disc < 0)
        return INFINITY;
    cc = vdot(f, f) - r * r;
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
    /* t in units of the object-space direction's length; a rescaled t is
     * scaled back, then tested again against the caller's tmin (the scaled
     * tmin can round, and the scaled-back t can underflow or overflow) */
    if (len != 1.0) {
        t0 /= len;
        t1 /= len;
    }
    r0 = e ? ldexp(t0, -e) : t0;
    r1 = e ? ldexp(t1, -e) : t1;
    if (t0 > tmin && r0 > tmin0 && r0 < INFINITY) {
        *face = 0;
        return r0;
    }
    if (t1 > tmin && r1 > tmin0 && r1 < INFINITY) {
        *face = 1;
        return r1;
    }
    return INFINITY;
}

/* Slab test; *face gets the axis (0..2) of the face hit, plus 3 when the
 * hit is on the max side.  Zero direction components are handled without
 * 0 * inf. */
static double hit_box(vec3 o, vec3 d, vec3 lo, vec3 hi, double tmin, int *face)
{
    /* Each slab parameter is (bound - o) / d: two roundings, so every
     * computed t is t* (1 + e) with |e| <= gamma_2 = 2u / (1 - 2u).  (A
     * reciprocal times the difference rounds three times, breaks ties that
     * are exact, and gives 0 * inf = NaN for a subnormal d.)  The overlap
     * test widens both ends by a relative 4u, more than the rounding can
     * move them, so a ray that touches an edge or a corner (tn* = tf*) is
     * never missed; a false hit needs tn* - tf* < 14u max(|tn*|, |tf*|).
     * NaN anywhere gives a miss.  See tests/oracle/oracle.cpp. */
    const double widen = 0x1p-51;   /* 4u */
    double tn = -INFINITY, tf = INFINITY, tn_lo, tf_hi;
    int fn = -1, ff = -1, i;
    double oo[3], dd[3], l[3], h[3];
    oo[0] = o.x; oo[1] = o.y; oo[2] = o.z;
    dd[0] = d.x; dd[1] = d.y; dd[2] = d.z;
    l[0] = lo.x; l[1] = lo.y; l[2] = lo.z;
    h[0] = hi.x; h[1] = hi.y; h[2] = hi.z;
    for (i = 0; i < 3; i++) {
        double t1, t2;
        int f1, f2;
        if (dd[i] == 0) {
            /* parallel to the slab: inside it (closed) or never; NaN fails */
            if (!(oo[i] >= l[i] && oo[i] <= h[i]))
                return INFINITY;
            continue;
        }
        t1 = (l[i] - oo[i]) / dd[i];
        t2 = (h[i] - oo[i]) / dd[i];
        if (t1 != t1 || t2 != t2)
            return INFINITY;   /* NaN input (or inf - inf) */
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
    }
    /* tn moved down, tf up, by a relative 4u (multiplying keeps +-inf) */
    tn_lo = tn * (tn > 0 ? 1.0 - widen : 1.0 + widen);
    tf_hi = tf * (tf > 0 ? 1.0 + widen : 1.0 - widen);
    if (tn_lo > tf_hi)
        return INFINITY;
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
    /* t = (r - n.o) / (n.d).  Far from the origin r - n.o cancels: naively
     * its error is a few ulps of |r| + |n||o| (1e-10 m at 1e6 m), so t
     * would depend on where the origin is.  It is summed here as if in
     * twice the working precision (Ogita, Rump and Oishi's Dot2: exact
     * products by Dekker's split, or by fma where the hardware has it,
     * and error-free sums): error <= u |r - n.o| + 16u^2 (|r| + |n||o|).
     * n.d keeps its plain error, gamma_3 sum |n_i d_i|: that is the
     * conditioning of a grazing ray, not of the position. */
    double dn = vdot(n, d), nn[3], oo[3], num = r, err = 0, t;
    int i;
    if (dn == 0)
        return INFINITY;
    nn[0] = -n.x; nn[1] = -n.y; nn[2] = -n.z;
    oo[0] = o.x; oo[1] = o.y; oo[2] = o.z;
    for (i = 0; i < 3; i++) {
        double p = nn[i] * oo[i], e, s, z;
#ifdef FP_FAST_FMA
        e = fma(nn[i], oo[i], -p);
#else
        {
            const double split = 134217729.0;   /* 2^27 + 1 (Veltkamp) */
            double ca = split * nn[i], cb = split * oo[i];
            double ah = ca - (ca - nn[i]), al = nn[i] - ah;
            double bh = cb - (cb - oo[i]), bl = oo[i] - bh;
            e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
        }
#endif
        s = num + p;
        z = s - num;
        err += ((num - (s - z)) + (p - z)) + e;
        num = s;
    }
    num += err;
    if (num != num)
        num = r - vdot(n, o);   /* the split overflowed (|o| > 1e300) or NaN */
    t = num / dn;
    return t > tmin ? t : INFINITY;
}

int dof_hit_sphere(const dof_ray *ray, dof_vec3 centre, double radius,
                   double tmin, double *t)
{
    int face;
    double h = hit_sphere(ray->origin, ray->dir, centre, radius, tmin, &face);
    if (!(h < INFINITY))
        return 0;
    *t = h;
    return 1;
}

int dof_hit_box(const dof_ray *ray, dof_vec3 lo, dof_vec3 hi, double tmin,
                double *t)
{
    int face;
    double h = hit_box(ray->origin, ray->dir, lo, hi, tmin, &face);
    if (!(h < INFINITY))
        return 0;
    *t = h;
    return 1;
}

int dof_hit_plane(const dof_ray *ray, dof_vec3 normal, double offset,
                  double tmin, double *t)
{
    double h = hit_plane(ray->origin, ray->dir, normal, offset, tmin);
    if (!(h < INFINITY))
        return 0;
    *t = h;
    return 1;
}

/* Intersects one object; returns t (world units along the world ray) and
 * the face code for the normal. */
double dof__hit_object(const dof_object *ob, const dof_ray *ray, double tmin, int *face)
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
        n = vsub(po, ob->p);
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
    if (sc->accel)
        return dof__accel_intersect(sc, ray, tmin, tmax, obj, face, t_out);
    for (i = 0; i < sc->n_objects; i++) {
        double t = dof__hit_object(&sc->objects[i], ray, tmin, &f);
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
        hit->face = face;
    }
    return 1;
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
        if (!intersect(sc, &r, start, end, &obj, &face, &t))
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

static vec3 reflect(vec3 d, vec3 n) { return norm(vsub(d, vscale(n, 2.0 * vdot(d, n)))); }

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
    n = object_normal(ob, p, face);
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
                r2.dir = norm(vadd(vscale(ray->dir, eta), vscale(n, eta * c1 - sqrt(k))));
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
    if (!intersect(tr->sc, ray, tmin, INFINITY, &obj, &face, &t))
        return tr->sc->background;
    if (!continued)
        level++;
    return saturate(shade(tr, ray, t, obj, face, level, weight, in));
}

/* Whether world point p is inside object ob (POV-Ray's Inside tests). */
static int inside_object(const dof_object *ob, vec3 p)
{
    vec3 q = ob->transformed ? xf_point(&ob->to_object, p) : p;
    switch (ob->kind) {
    case DOF_SPHERE: {
        vec3 d = vsub(q, ob->p);
        return vdot(d, d) < ob->r * ob->r;
    }
    case DOF_BOX:
        return q.x >= ob->p.x && q.x <= ob->q.x && q.y >= ob->p.y && q.y <= ob->q.y &&
               q.z >= ob->p.z && q.z <= ob->q.z;
    case DOF_PLANE:
        return vdot(ob->p, q) - ob->r < 1e-10;
    }
    return 0;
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
        if (inside_object(&scene->objects[i], ray->origin))
            in->obj[in->n++] = i;
}

dof_rgb dof__trace(const dof_scene *scene, const dof_ray *ray, int transparency)
{
    tracer tr;
    interiors in;
    camera_start(scene, ray, transparency, &tr, &in);
    return trace_ray(&tr, ray, 0.0, 0, 1.0, &in, 0);
}

int dof__nearest_among(const dof_scene *scene, const dof_ray *ray, const uint32_t *cand,
                       int n, dof_hit_info *hit)
{
    size_t obj = 0;
    int face = 0, f = 0, k, found = 0;
    double best = INFINITY;
    if (n < 0)
        return dof_scene_intersect(scene, ray, 0.0, hit);
    for (k = 0; k < n; k++) {
        double t = dof__hit_object(&scene->objects[cand[k]], ray, 0.0, &f);
        if (t < best || (t == best && found && cand[k] < obj)) {
            best = t;
            obj = cand[k];
            face = f;
            found = 1;
        }
    }
    if (found) {
        hit->t = best;
        hit->object = obj;
        hit->face = face;
    }
    return found;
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

dof_rgb dof_trace(const dof_scene *scene, const dof_ray *ray)
{
    return dof__trace(scene, ray, dof__scene_has_transparency(scene));
}
