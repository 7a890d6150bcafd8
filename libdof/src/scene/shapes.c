/* Primitive intersection: spheres, boxes and planes under affine
 * transforms, the ray tests for each, their normals and inside tests.  The
 * bottom of the scene layer: the hierarchy and the shading both call these,
 * and these call nothing of theirs. */
#include "scene_internal.h"

#include <math.h>
#include <stddef.h>

typedef dof_vec3 vec3;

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

/* Intersects one object; returns t (world units along the world ray), or
 * INFINITY for a miss, and the face code for the normal. */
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

vec3 dof__object_normal(const dof_object *ob, vec3 p, int face)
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
    return vnorm(n);
}

int dof__inside_object(const dof_object *ob, vec3 p)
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

