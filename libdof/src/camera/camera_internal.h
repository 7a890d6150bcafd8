/* The camera layer's private header: what its files share, and what the
 * scene layer above it may use (the render loop's batch sampler and the
 * vector helpers).  Nothing here knows about scenes. */
#ifndef DOF_CAMERA_INTERNAL_H
#define DOF_CAMERA_INTERNAL_H

#include "dof.h"

#include <math.h>
#include <string.h>

/* The largest double below 1: the top of [0,1). */
#define DOF_ONE_MINUS_ULP 0x1.fffffffffffffp-1

/* lens.c's optics on an already resolved lens (the camera builds on them). */
double dof__film_distance(const dof_lens *l);
double dof__px_per_film_m(const dof_lens *l, int width, int height);
dof_status dof__image_tangents(const dof_lens *l, int width, int height,
                               double *tan_w, double *tan_h);

/* dof_camera_rays' staged loop, for the baseline instruction set and, on
 * x86-64 with gcc or clang, also for AVX2, picked at run time (define
 * DOF_NO_DISPATCH to build the baseline only).  Both give the same bits. */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(__AVX2__) && !defined(DOF_NO_DISPATCH)
#define DOF__AVX2_DISPATCH 1
#else
#define DOF__AVX2_DISPATCH 0
#endif
void dof__camera_rays_staged_generic(const dof_camera *cam, size_t n,
                                     const double *samples, dof_ray *rays, double *lens);
#if DOF__AVX2_DISPATCH
void dof__camera_rays_staged_avx2(const dof_camera *cam, size_t n,
                                  const double *samples, dof_ray *rays, double *lens);
#endif
int dof__cpu_has_avx2(void);

/* A jittered sampler's per-k constants, and the sample with them. */
typedef struct dof__strata {
    uint32_t k, n;            /* strata per side, k * k */
    double inv;               /* 1 / k */
} dof__strata;
void dof__strata_init(dof__strata *S, uint32_t k);
void dof__pixel_jittered_k(const dof_pixel_sampler *ps, uint32_t index, const dof__strata *S,
                           uint32_t dim, double out[2]);
void dof__pixel_jittered_batch(const dof_pixel_sampler *ps, uint32_t first, uint32_t count,
                               const dof__strata *S, double *out);

/* Small vector helpers shared by the camera and the tracer. */
static inline dof_vec3 v3(double x, double y, double z)
{
    dof_vec3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}
static inline dof_vec3 vadd(dof_vec3 a, dof_vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline dof_vec3 vsub(dof_vec3 a, dof_vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline dof_vec3 vscale(dof_vec3 a, double s) { return v3(a.x * s, a.y * s, a.z * s); }
static inline double vdot(dof_vec3 a, dof_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline dof_vec3 vcross(dof_vec3 a, dof_vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

/* sin and cos of |x| <= pi/4 to about 1 ulp, without libm's range
 * reduction: Taylor series to x^15 and x^16 (the first omitted terms are
 * below 5e-17 and 3e-18 there), evaluated by Estrin's scheme in z = x^2 so
 * the dependency chain stays short. */
static inline void dof__sincos_small(double x, double *s, double *c)
{
    double z = x * x, z2 = z * z, z4 = z2 * z2;
    double s01 = -1.0 / 6.0 + z * (1.0 / 120.0);
    double s23 = -1.0 / 5040.0 + z * (1.0 / 362880.0);
    double s45 = -1.0 / 39916800.0 + z * (1.0 / 6227020800.0);
    double s6 = -1.0 / 1307674368000.0;
    double c01 = -0.5 + z * (1.0 / 24.0);
    double c23 = -1.0 / 720.0 + z * (1.0 / 40320.0);
    double c45 = -1.0 / 3628800.0 + z * (1.0 / 479001600.0);
    double c67 = -1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0);
    double ps = s01 + z2 * s23 + z4 * (s45 + z2 * s6);
    double pc = c01 + z2 * c23 + z4 * (c45 + z2 * c67);
    *s = x + x * z * ps;
    *c = 1.0 + z * pc;
}

/* Shirley and Chiu, "A Low Distortion Map Between Disk and Square" (1997):
 * concentric squares go to concentric circles, each octant's square edge to
 * its arc; area-preserving, so strata stay compact.  Written with selects
 * instead of branches: which octant a sample falls in is random, and a
 * mispredicted branch costs more than the whole map. */
/* c ? x : y without a branch (compilers turn a ternary on doubles into a
 * jump, and the octant of a random sample is unpredictable). */
static inline double dof__select(int c, double x, double y)
{
    uint64_t m = (uint64_t)0 - (uint64_t)(c != 0), bx, by;
    memcpy(&bx, &x, sizeof bx);
    memcpy(&by, &y, sizeof by);
    bx = (bx & m) | (by & ~m);
    memcpy(&x, &bx, sizeof x);
    return x;
}

static inline double dof__clamp01(double u)
{
    /* NaN and negatives go to 0; 1 and above to the largest value below 1. */
    u = dof__select(u >= 0, u, 0.0);
    return dof__select(u < 1, u, DOF_ONE_MINUS_ULP);
}

/* The concentric map's arithmetic after the octant test: w = 1 when the
 * angle is within pi/4 of +-y (|a| <= |b|), else 0.  The blends w x + (1 - w) y
 * are exact for w in {0, 1} (and a, b are never -0), so the scalar path,
 * which gets w without a branch, and the batch path, which gets it from a
 * vectorizable comparison, give the same bits. */
static inline void dof__disk_from_w(double a, double b, double w, double out[2])
{
    double nw = 1.0 - w;
    double r = w * b + nw * a, num = w * a + nw * b;
    double den = r + (r == 0 ? 1.0 : 0.0);  /* r = 0 only at the centre */
    double s, c;
    dof__sincos_small(0.78539816339744830962 * (num / den), &s, &c);
    /* steep: angle pi/2 - phi, so cos and sin trade places */
    out[0] = r * (w * s + nw * c);
    out[1] = r * (w * c + nw * s);
}

static inline void dof__warp_disk(double u, double v, double out[2])
{
    double a = 2.0 * dof__clamp01(u) - 1.0;
    double b = 2.0 * dof__clamp01(v) - 1.0;
    dof__disk_from_w(a, b, dof__select(fabs(a) <= fabs(b), 1.0, 0.0), out);
}

/* Polygon warp with precomputed vertices (n + 1 entries, the last repeating
 * the first).  u * n picks the fan triangle k (centre, vertex k, vertex k+1)
 * and its fraction t the position across it; sqrt(v) the distance from the
 * centre.  Each triangle gets 1/n of [0,1)^2 and, within it, the map
 * (t, v) -> sqrt(v) ((1 - t) V_k + t V_{k+1}) has constant Jacobian, so the
 * whole map is area-uniform, continuous, and keeps strata compact. */
static inline void dof__warp_polygon_table(double u, double v, int n,
                                           const double *vx, const double *vy,
                                           double out[2])
{
    double x = dof__clamp01(u) * n, t, r;
    int k = (int)x;
    k = k < n ? k : n - 1;
    t = x - k;
    r = sqrt(dof__clamp01(v));
    out[0] = r * ((1.0 - t) * vx[k] + t * vx[k + 1]);
    out[1] = r * ((1.0 - t) * vy[k] + t * vy[k + 1]);
}

#endif
