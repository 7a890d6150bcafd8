/*
 * tests/oracle — the numerical-stability oracle of libdof
 * =======================================================
 *
 * An exact referee for libdof's floating-point geometry.  For every case it
 * takes the *very same doubles* libdof was given (and, for the camera, the
 * camera's own double fields) and decides with CGAL's exact rational kernel
 * (Simple_cartesian<Gmpq>) what the mathematically correct answer is:
 *
 *   - dof_hit_plane, dof_hit_box: whether the ray hits (exact predicate) and
 *     the exact hit parameter t* (a rational);
 *   - dof_hit_sphere: whether it hits (exact sign of the rational
 *     discriminant and of the quadratic's coefficients) and t*, a root of an
 *     exact rational quadratic, approximated with MPFR at 320 bits and then
 *     certified by exact rational sign evaluations of the quadratic at both
 *     ends of a bracket of relative width 2^-250 (failing certification is
 *     itself reported and breaks the run);
 *   - dof_camera_ray / dof_camera_rays / dof_camera_pinhole_ray: the exact
 *     focal-plane point P* = eye + F (d00 + px dpx + py dpy) (F = cam.focus)
 *     and the exact distance from P* to the line (origin, dir) that libdof
 *     returned, relative to the scene scale |P* - eye|; at infinite focus
 *     (and for pinhole rays) the exact sine of the angle between dir and the
 *     pinhole direction d*; | |dir| - 1 |; and bit-identity of the batch.
 *
 * It prints one Markdown row per family of cases (paste it into the README),
 * then "oracle: N cases, M families, K bounds broken" (K = rows whose
 * promise is broken), and exits 1 if K > 0: an error above its bound, a
 * hit/miss disagreement outside the uncertain band, a certification failure,
 * or a NaN/infinity in a returned t, ray origin or direction for valid
 * input.  Inputs come from fixed-seed splitmix64 streams: the run is
 * deterministic and takes ~10 s on one core at -O2 (~1e6 cases).  Details of
 * the first few failures of a family go to stderr.
 *
 * Build and run (from the repository root; needs libcgal-dev, libgmp, libmpfr):
 *
 *   for f in camera/camera camera/lens camera/aperture camera/sampler camera/status \
 *            scene/shapes; do
 *     gcc -std=c99 -O2 -Ilibdof/include -c libdof/src/$f.c -o /tmp/oracle_$(basename $f).o
 *   done
 *   g++ -std=c++17 -O2 -Wall -Wextra -Werror -Ilibdof/include \
 *       tests/oracle/oracle.cpp tests/oracle/exact.cpp \
 *       /tmp/oracle_*.o -lgmp -lmpfr -lm -o /tmp/oracle && /tmp/oracle
 *
 * The oracle passes with the library built as the Makefile builds it
 * (-O3 -fno-math-errno), with -march=native (fma path of the plane test) and
 * even with -ffp-contract=fast.  With -ffast-math it fails (7 families): the
 * compiler may then fold (eye + o) - eye into o and the error-free sums of
 * hit_plane into plain ones, and drop NaN tests; libdof must not be built
 * with it.
 *
 * Families (the extremes the project promises to handle)
 * -----------------------------------------------------
 * camera: focal lengths 1 mm, 50 mm, 1600 mm; f/0.025, f/1.4, f/22, f/1000,
 *   pinhole (0 and inf); focus f(1 + 2^-30) (just beyond f, the breathing
 *   limit), 1.5 f, 0.999 m, 1 m (where the direction scaling switches),
 *   22.75 m, 1e7 m, 1 mm, infinity; both FOV models; images 1x1, 3x2,
 *   640x480, 65536x65536, 65536x1, 1x65536 (with a 1 m film on a 1 mm lens
 *   the view is 179.9 degrees, with breathing at f(1 + 2^-30) it is 1e-6
 *   degrees); disk, square and 3..11-blade polygon apertures, rotated or not;
 *   both handednesses; image corners, centre and random positions; lens
 *   samples 0, 1 - ulp, 0.5 and random; each camera once near the origin and
 *   once translated by 1e6 m on every axis (eye and look_at on a grid, so
 *   the translated camera has bit-identical d00, dpx, dpy).
 * sphere: distances 1e-3..1e7 m, radii 1e-6..1e4 m, |d| 1e-3..1e3 and
 *   2^-600..2^600; origin inside; lines at r(1 +- 10^-k) from the centre,
 *   k = 1..16; exact tangents (discriminant exactly 0); pairs of identical
 *   relative configurations at the origin and translated by 1e6 m.
 * box: generic (1e-3..1e7 m away, 1e-6..1e4 m wide); rays exactly through
 *   edges and corners (grid coordinates, o + k d = P exactly), the same
 *   translated by 1e6 m, moved by 1..8 ulps, and with t* not a double;
 *   +0, -0, subnormal and tiny direction components with the origin on a
 *   face plane, inside, or outside the slab; translated pairs.
 * plane: generic tilted normals 1e-3..1e7 m away; grazing rays n.d ~ 10^-k;
 *   translated pairs.
 * invalid: NaN in any argument, or +-inf in the ray: no hit.
 *
 * Error analysis: the promised bounds
 * -----------------------------------
 * u = 2^-53, gamma_k = k u / (1 - k u).  First-order analysis (terms of
 * order u^2 dropped, then covered by the margin between the first-order
 * constant and the promise).  Each bound is a few ulps times a condition
 * number of the *exact* problem, evaluated per case from the exact values;
 * no constant was fitted to measurements (the measured worst uses are
 * 9 % to 99 % of the bounds, see the table).
 *
 * Sphere (hit_sphere, Haines et al.'s form).  With a unit direction n* =
 * d/|d|, f = o - c, B = f.n*, p = |f - B n*| (distance of the line from the
 * centre), s = sqrt(r^2 - p^2), the roots are -B -+ s.  Perturbing f, the
 * direction and r relatively by e moves a root by at most e K with
 *     K = |f| + (p |f| + r^2) / s,       kappa_sphere = K / (t* |d|),
 * so kappa is the condition number of t*: it is ~1 for a ray through the
 * middle of a sphere, grows like |f|/t* when the origin is near the surface
 * and like r/s (1/sqrt(2 eps) at p = r(1 - eps)) for grazing rays, and is
 * infinite for an exact tangent (a double root).  It does not depend on
 * where the origin of coordinates is.  The code's roundings, as absolute
 * errors in the unit-direction root, each bounded by (coefficient) u K:
 *   f = o - c                          1     (|df| <= u|f|, dt <= (1+p/s) u|f|)
 *   len, n = d / len, final t / len    6     (scale 3.5u on B, 2.5u on t)
 *   rotation of n                      1
 *   b = f.n                            3     (gamma_3 |f|; along n only 2nd order)
 *   perp = f - n b                     2     (u(|B| + p) on p, times p/s)
 *   |perp| (dot, sqrt)                 2.5
 *   disc = (r - |perp|)(r + |perp|)    1.5   (3 roundings, halved by the sqrt)
 *   s = sqrt(disc)                     1
 *   cc = f.f - r^2                     4     (4u (|f|^2+r^2)/(|B|+s) <= 4u K)
 *   q = -(b +- s), cc / q, t0/t1       3
 *   total                              25 u K;
 * second-order terms (e.g. (db)^2 / 2s) are below 4.5 u |f| / r < 0.005 of
 * u K for |f|/r <= 1e13, the family's range.  Promise: |t - t*| / t* <=
 * 32 u kappa_sphere.  Directions with |d| outside 1e+-145 are first scaled
 * by a power of two (exact), so the same bound holds for them.
 *
 * Box (hit_box).  Each slab parameter is fl(fl(b - o) / d): t_i = t*_i (1 +
 * e), |e| <= gamma_2; max and min keep that relative error for the entering
 * and leaving parameters, and the sign of each t is exact, so the same root
 * is chosen as by the exact test (tmin = 0).  Promise: |t - t*| / t* <=
 * gamma_2 ~ 2 u, with no condition number.  The overlap test compares tn
 * lowered and tf raised by a relative 4u: if tn* <= tf* then, as
 * (1 + gamma_2)(1 - 4u)(1 + u) < (1 - gamma_2)(1 + 4u)(1 - u), the computed
 * test passes, so a ray touching an edge or corner is never missed (any
 * false miss breaks the bound); and it can report a false hit only where
 * tn* - tf* < (2 gamma_2 + 8u + 2u) max(|tn*|, |tf*|) = 14u max(|tn*|, |tf*|).
 *
 * Plane (hit_plane).  num = r - n.o by Dot2 over the 4 terms (r, -n_i o_i):
 * |num - num*| <= u |num*| + gamma_4^2 (|r| + sum|n_i o_i|), barring
 * underflow (the Dot2 bound of Ogita, Rump and Oishi, "Accurate sum and dot
 * product", SIAM J. Sci. Comput. 26, 2005); den = n.d plainly:
 * |den - den*| <= gamma_3 sum |n_i d_i|; one division.  With the grazing
 * condition number kappa_d = sum|n_i d_i| / |n.d| and
 * kappa_n = (|r| + sum|n_i o_i|) / |r - n.o|:
 *   |t - t*| / t* <= (2u + u^2 + gamma_4^2 kappa_n (1+u) + gamma_3 kappa_d)
 *                    / (1 - gamma_3 kappa_d)  ~  2u + 3u kappa_d + 16u^2 kappa_n
 * (vacuous when gamma_3 kappa_d >= 1/2).  kappa_n is where the distance from
 * the origin of coordinates enters (|o| / distance to the plane); it now
 * carries u^2, so t no longer depends on where the origin is.
 *
 * Camera (camera_ray, dof_camera_rays).  d = d00 + px dpx + py dpy rounds
 * by <= gamma_3 S componentwise, S_i = |d00_i| + |px dpx_i| + |py dpy_i|.
 * The origin O = fl(eye + o) is what the caller gets, so the oracle takes it
 * as given; the direction is aimed from it: o_e = fl(O - eye) (exact when
 * |eye_i| >= |o_i|, Fast2Sum; else within u|o_e|), D = d s_d - o_e s_o
 * (3 roundings at most per component).  With w = P* - O the exact
 * direction needed, |F D - w| <= 6u (F|S| + |o_e|), and normalizing rotates
 * by <= 2u (slow path included), so the miss distance is <= 8u (F|S| + |o_e|):
 *     miss / |P* - eye| <= 10 u kappa_camera,
 *     kappa_camera = (F |S| + |O - eye|) / (F |d*|)   (>= 1),
 * i.e. the cancellation in d (wide views: kappa ~ 2 tan(hfov/2) at the
 * image centre) and the lens radius relative to the focus.  At infinite
 * focus D = d exactly and sin(angle(dir, d*)) <= gamma_3 |S|/|d*| + 2u <=
 * 10 u kappa with F|S| + |O - eye| read as |S|; pinhole rays likewise.
 * Unit length: dot (gamma_3, halved by the sqrt), sqrt, reciprocal and the
 * product: | |dir| - 1 | <= 4.5u; promise 5u.  dof_camera_rays must equal
 * dof_camera_ray bit for bit (0 mismatches).
 *
 * Uncertain bands (hit/miss disagreements there are counted, not failed)
 * ----------------------------------------------------------------------
 * sphere: the computed hit/miss on the tangent boundary is exactly
 *   [|perp| <= r]; the computed |perp| is within (1 + 1 + 2 + 2.5) u |f| =
 *   6.5u|f| of p*, so the band is |p* - r| <= 16 u |f|, tested (from the
 *   exact D* / A = r^2 - p*^2) as |D*| / A <= 16u |f| (p* + r).  Which
 *   root is returned depends on the sign of cc, off by <= 6u(|f|^2 + r^2):
 *   the band |C*| <= 16u(|f|^2 + r^2) (origin on the surface; t is not
 *   compared there).
 * box: only exact misses with 0 < tn* - tf* <= 16u (|tn*| + |tf*|) (a false
 *   hit needs < 14u max, above).  No exact hit is ever in the band.
 * plane: |n.d*| <= 4u sum|n_i d_i| (the sign of den may flip: gamma_3) or
 *   |r - n.o*| <= 32u^2 (|r| + sum|n_i o_i|) (twice the Dot2 bound).
 * Counts: a few in the generic families, mostly grazing-sphere cases with
 * k >= 14 (there 10^-k r is below u|f|), and, for boxes, rays a few
 * ulps off an edge.
 *
 * Instabilities the oracle found, and the fixes
 * ---------------------------------------------
 * (same families and seeds; numbers are the worst case of the family)
 * 1. camera_ray / dof_camera_rays: the ray was aimed along F d - o, but its
 *    origin is fl(eye + o), off eye + o by up to half an ulp of |eye|.  At
 *    1e6 m with f = 1 mm, f/0.025, focus f(1 + 2^-30), image 1x1, pixel
 *    (0, 0), lens sample (0, 1 - ulp): miss 3.1e-10 |P* - eye| against a
 *    bound of 2.0e-15; family worst 9.3e-8 (7.7e7 times the bound, 15687 of
 *    21312 rays over it); even near the origin (eye (1.5, -2, 3)) 7.1e-15 >
 *    2.1e-15 (2021 rays over).  Fix: aim from the stored origin,
 *    o = fl(eye + o) - eye.  After: worst 2.8e-11 (kappa up to 6.5e7), at
 *    most 0.12 of the bound at 1e6 m and 0.13 near the origin; the batch stays
 *    bit-identical.
 * 2. hit_plane: r - n.o cancels when the plane passes near the ray origin
 *    while |r| and |n||o| are large.  Plane pairs at 1e6 m: relative t
 *    error 2.3e-5 (1.1e10 times the bound; e.g. o at 1e6 m, hit at t =
 *    0.012 m: 7.8e-9), 2.7e-8 for the same pairs at the origin, 2.6e-9 in
 *    the generic family.  Fix: Dot2 (exact products by Veltkamp/Dekker, or
 *    fma where FP_FAST_FMA; error-free sums).  After: 1.8e-13 in both pair
 *    families (kappa_d up to 1.2e4), at most 0.68 of the bound, the same at
 *    the origin and at 1e6 m.
 * 3. hit_box: (a) t = (b - o) * (1/d) rounds three times and breaks exact
 *    ties, and the overlap test tn > tf was exact-or-nothing: 1863 of 30000
 *    rays exactly through an edge or corner were missed (the same at 1e6 m),
 *    4059 of 30000 with t* not a double; (b) a subnormal d component gives
 *    1/d = inf and 0 * inf = NaN, silently dropped: 1748 wrong answers of
 *    16000 (e.g. d.x = 1.7e-310, o.x = hi.x, moving out of the box: exact
 *    miss, reported hit at t = 0.72); (c) three roundings reached 2.95e-16 >
 *    gamma_2 = 2.2e-16; (d) NaN was ignored per axis: 467 NaN boxes (of 6000
 *    NaN cases) hit.  Fix: (b - o) / d, a NaN test per axis,
 *    !(l <= o <= h) for parallel slabs, and the 4u-widened overlap test.
 *    After: 0 false misses, 0 wrong answers outside the band, 0.99 of
 *    gamma_2 at most, 0 hits for NaN.
 * 4. hit_sphere: d.d overflows or underflows for |d| outside 1e+-154, so a
 *    valid non-unit direction missed: 905 of 8000 wrong, relative error up
 *    to 0.16.  Fix: rescale d (and t, tmin) by a power of two when d.d is
 *    outside [1e-290, 1e290] (no recursion, so no flag can make it loop).
 *    After: 0 wrong, 0.13 of the bound.  The rest of hit_sphere (Haines'
 *    perpendicular form, roots as c/q and q) was already within 0.17 of
 *    32 u kappa in every family; for comparison the naive quadratic
 *    -b - sqrt(b^2 - c) (as in the README's example) gives relative errors
 *    of 3e-8 and 3725 wrong hit/miss in the 100000 generic cases, 5965 of
 *    the 20000 tiny-and-far ones.
 *
 * Not covered: tmin != 0; transformed objects (hit_object's world-to-object
 * map) and dof_scene_intersect; dof_camera_init's own rounding (the oracle
 * takes the camera's fields as given); the polygon/disk warps' accuracy
 * (only that the lens ray goes through P* from wherever its origin is).
 */
#include "exact.hpp"

#include "dof_scene.h"

#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace oracle;

namespace {

/* ------------------------------------------------------------ inputs */

// splitmix64: a fixed, portable sequence (not the library's sampler).
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next()
    {
        uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    double u01() { return (double)(next() >> 11) * 0x1p-53; }
    double uni(double a, double b) { return a + (b - a) * u01(); }
    // log-uniform in [lo, hi]
    double logu(double lo, double hi) { return lo * std::pow(hi / lo, u01()); }
    int below(int n) { return (int)(next() % (uint64_t)n); }
    // Three draws in sequence.  (Every draw is its own statement or
    // initializer: the order of evaluation of function arguments is
    // unspecified in C++, and the cases must not depend on the compiler.)
    dof_vec3 cube(double lo, double hi)
    {
        double x = uni(lo, hi), y = uni(lo, hi), z = uni(lo, hi);
        return {x, y, z};
    }
    dof_vec3 unit()
    {
        for (;;) {
            double x = uni(-1, 1), y = uni(-1, 1), z = uni(-1, 1), l = x * x + y * y + z * z;
            if (l > 1e-4 && l <= 1) {
                l = std::sqrt(l);
                return {x / l, y / l, z / l};
            }
        }
    }
};

dof_vec3 v3(double x, double y, double z) { return {x, y, z}; }
dof_vec3 add(dof_vec3 a, dof_vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
dof_vec3 sub(dof_vec3 a, dof_vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
dof_vec3 mul(dof_vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(dof_vec3 a, dof_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
dof_vec3 cross(dof_vec3 a, dof_vec3 b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
dof_vec3 normalize(dof_vec3 a) { return mul(a, 1 / std::sqrt(dot(a, a))); }
// a unit vector perpendicular to w
dof_vec3 perp_to(dof_vec3 w, Rng &g)
{
    return normalize(cross(w, g.unit()));
}
// round to a multiple of 2^-k (exact for |x| < 2^(53-k))
double quant(double x, int k) { return std::ldexp(std::nearbyint(std::ldexp(x, k)), -k); }
dof_vec3 quant(dof_vec3 a, int k) { return {quant(a.x, k), quant(a.y, k), quant(a.z, k)}; }
bool finite3(dof_vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// The translation of the "far from the origin" families.  1e6 + x is exact
// for every x on the 2^-32 grid with |x| < 4e5 (the sum stays in [2^19, 2^21)).
const double T = 1e6;
dof_vec3 shifted(dof_vec3 a) { return {a.x + T, a.y + T, a.z + T}; }

/* ------------------------------------------------------------ table rows */

struct Row {
    std::string name, quantity, bound_text;
    long cases = 0, errs = 0;
    double max_err = 0, max_kappa = 0, max_ratio = 0;
    long dis_out = 0, band_cases = 0, dis_band = 0, nonfinite = 0, over = 0, fail = 0;
    long inf_kappa = 0;     // cases with kappa = inf (a double root): no bound on t
    bool hitmiss = false;   // the family has a hit/miss predicate
    int printed = 0;

    Row(std::string n, std::string q, std::string b, bool hm)
        : name(n), quantity(q), bound_text(b), hitmiss(hm) {}
    bool broken() const { return dis_out || nonfinite || over || fail; }

    void error(double err, double bound, double kappa)
    {
        errs++;
        if (err > max_err)
            max_err = err;
        if (std::isfinite(kappa) && kappa > max_kappa)
            max_kappa = kappa;
        if (std::isinf(kappa))
            inf_kappa++;
        double ratio = bound > 0 ? err / bound : (err > 0 ? INFINITY : 0);
        if (!std::isinf(bound) && ratio > max_ratio)
            max_ratio = ratio;
        if (!(err <= bound))
            over++;
    }
    // One case of a hit/miss family; `what` describes it for stderr.
    void verdict(const Verdict &v, int lib_hit, double lib_t, const char *what)
    {
        cases++;
        bool bad = false;
        if (lib_hit && !std::isfinite(lib_t)) {
            nonfinite++;
            bad = true;
        }
        if (v.band)
            band_cases++;
        if (v.exact_hit != (lib_hit != 0)) {
            if (v.band) {
                dis_band++;
            } else {
                dis_out++;
                bad = true;
            }
        }
        if (v.oracle_fail) {
            fail++;
            bad = true;
        }
        if (v.have_err) {
            long before = over;
            error(v.err, v.bound, v.kappa);
            bad = bad || over != before;
        }
        if (bad && printed < 3) {
            printed++;
            std::fprintf(stderr,
                         "[%s] exact %s, libdof %s (t = %.17g), rel. error %.3g, bound %.3g, "
                         "kappa %.3g%s\n    %s\n",
                         name.c_str(), v.exact_hit ? "hit" : "miss", lib_hit ? "hit" : "miss",
                         lib_t, v.err, v.bound, v.kappa, v.band ? " (in band)" : "", what);
        }
    }
};

std::vector<Row> rows;
Row &row(const char *name, const char *quantity, const char *bound, bool hm)
{
    rows.emplace_back(name, quantity, bound, hm);
    return rows.back();
}

std::string hexv(dof_vec3 a)
{
    char b[160];
    std::snprintf(b, sizeof b, "{%a, %a, %a}", a.x, a.y, a.z);
    return b;
}

/* ------------------------------------------------------------ spheres */

void sphere_case(Row &rw, dof_vec3 o, dof_vec3 d, dof_vec3 c, double r)
{
    dof_ray ray = {o, d};
    double t = NAN;
    int h = dof_hit_sphere(&ray, c, r, 0.0, &t);
    Verdict v = sphere_verdict(ray, c, r, h, t);
    std::string what = "sphere o=" + hexv(o) + " d=" + hexv(d) + " c=" + hexv(c) +
                       " r=" + std::to_string(r);
    rw.verdict(v, h, t, what.c_str());
}

// A sphere at distance L from o, radius r, and a ray aimed at c + h r e
// (e perpendicular to the view): h < 1 hits, h > 1 misses.
struct SphereSetup {
    dof_vec3 o, d, c;
    double r;
};
SphereSetup sphere_setup(Rng &g, dof_vec3 o, double L, double r, double h, int grid)
{
    SphereSetup s;
    dof_vec3 w = g.unit(), e = perp_to(w, g);
    s.o = grid ? quant(o, grid) : o;
    s.c = add(s.o, mul(w, L));
    if (grid)
        s.c = quant(s.c, grid);
    s.r = r;
    dof_vec3 target = add(s.c, mul(e, h * r));
    s.d = sub(target, s.o);
    double k = g.u01() < 0.25 ? g.logu(1e-3, 1e3) : 1.0;   // a quarter not unit length
    s.d = mul(normalize(s.d), k);
    return s;
}

void spheres()
{
    Rng g(0x5EED0001);
    Row &gen = row("sphere: generic (L 1e-3..1e7 m, r 1e-6..1e4 m, |d| 1e-3..1e3)",
                   "rel. t error", "32 u κ", true);
    for (int i = 0; i < 100000; i++) {
        double L = g.logu(1e-3, 1e7), r = g.logu(1e-6, 1e4);
        double h = i % 8 == 0 ? g.uni(1.0, 2.0) : g.uni(0, 1);
        dof_vec3 o = g.cube(-10, 10);
        SphereSetup s = sphere_setup(g, o, L, r, h, 0);
        sphere_case(gen, s.o, s.d, s.c, s.r);
    }
    Row &scl = row("sphere: direction lengths 2^-600..2^600 (not unit)", "rel. t error",
                   "32 u κ", true);
    for (int i = 0; i < 8000; i++) {
        dof_vec3 o = g.cube(-10, 10);
        double L = g.logu(1e-3, 1e7), r = g.logu(1e-6, 1e4);
        double h = i % 8 == 0 ? g.uni(1.0, 2.0) : g.uni(0, 1);
        SphereSetup s = sphere_setup(g, o, L, r, h, 0);
        dof_vec3 d = normalize(s.d);
        int e = g.below(1201) - 600;
        sphere_case(scl, s.o, v3(std::ldexp(d.x, e), std::ldexp(d.y, e), std::ldexp(d.z, e)),
                    s.c, s.r);
    }
    Row &tiny = row("sphere: tiny and far (r 1e-6..1e-3 m at 1e5..1e7 m)", "rel. t error",
                    "32 u κ", true);
    for (int i = 0; i < 20000; i++) {
        dof_vec3 o = g.cube(-1, 1);
        double L = g.logu(1e5, 1e7), r = g.logu(1e-6, 1e-3), h = g.uni(0, 1.2);
        SphereSetup s = sphere_setup(g, o, L, r, h, 0);
        sphere_case(tiny, s.o, s.d, s.c, s.r);
    }
    Row &in = row("sphere: origin inside (r 1e-3..1e4 m)", "rel. t error", "32 u κ", true);
    for (int i = 0; i < 20000; i++) {
        double r = g.logu(1e-3, 1e4);
        dof_vec3 c = g.cube(-100, 100);
        dof_vec3 w = g.unit();
        dof_vec3 o = add(c, mul(w, r * g.uni(0, 0.999)));
        dof_vec3 d = g.unit();
        sphere_case(in, o, d, c, r);
    }
    Row &graze = row("sphere: grazing, line at r(1 ± 10^-k) from the centre, k = 1..16",
                     "rel. t error", "32 u κ", true);
    for (int i = 0; i < 32000; i++) {
        int k = 1 + i % 16;
        double h = 1 + (i / 16 % 2 ? 1 : -1) * std::pow(10.0, -k);
        dof_vec3 o = g.cube(-10, 10);
        double L = g.logu(1e-2, 1e6), r = g.logu(1e-6, 1e4);
        SphereSetup s = sphere_setup(g, o, L, r, h, 0);
        sphere_case(graze, s.o, s.d, s.c, s.r);
    }
    Row &tan = row("sphere: exact tangents (axis-aligned, 2^-20..2^20 m)", "rel. t error",
                   "32 u κ", true);
    for (int i = 0; i < 2000; i++) {
        // line x = r, y = 0 along z touches the sphere at the origin-centred
        // point (r, 0, 0): D = 0 exactly
        double rm = 1.0 + g.below(1024) / 1024.0, re = g.below(41) - 20;
        double zm = 1.0 + g.below(1024) / 1024.0, ze = g.below(41) - 20;
        double r = std::ldexp(rm, (int)re), z = -std::ldexp(zm, (int)ze);
        int ax = i % 3;
        double oo[3] = {0, 0, 0}, dd[3] = {0, 0, 0};
        oo[ax] = r + (i % 7 == 0 ? std::ldexp(r, -52) : 0);   // a few just outside
        oo[(ax + 1) % 3] = 0;
        oo[(ax + 2) % 3] = z;
        dd[(ax + 2) % 3] = 1;
        sphere_case(tan, v3(oo[0], oo[1], oo[2]), v3(dd[0], dd[1], dd[2]), v3(0, 0, 0), r);
    }
    // The same relative configurations at the origin and translated by 1e6.
    Row &p0 = row("sphere: pairs, at the origin (2^-32 grid, L 1e-3..1e5 m)", "rel. t error",
                  "32 u κ", true);
    Row &p1 = row("sphere: the same pairs translated by 1e6 m", "rel. t error", "32 u κ",
                  true);
    for (int i = 0; i < 24000; i++) {
        double L = g.logu(1e-3, 1e5), r = g.logu(1e-6, 1e4);
        double h = i % 8 == 0 ? g.uni(1, 2) : g.uni(0, 1);
        dof_vec3 o = g.cube(-1e3, 1e3);
        SphereSetup s = sphere_setup(g, o, L, r, h, 32);
        sphere_case(p0, s.o, s.d, s.c, s.r);
        sphere_case(p1, shifted(s.o), s.d, shifted(s.c), s.r);
    }
}

/* ------------------------------------------------------------ boxes */

void box_case(Row &rw, dof_vec3 o, dof_vec3 d, dof_vec3 lo, dof_vec3 hi)
{
    dof_ray ray = {o, d};
    double t = NAN;
    int h = dof_hit_box(&ray, lo, hi, 0.0, &t);
    Verdict v = box_verdict(ray, lo, hi, h, t);
    std::string what = "box o=" + hexv(o) + " d=" + hexv(d) + " lo=" + hexv(lo) +
                       " hi=" + hexv(hi);
    rw.verdict(v, h, t, what.c_str());
}

// A box of size ~s at distance L, the ray aimed at a point of the box grown
// by `grow` (so some miss).
void box_setup(Rng &g, dof_vec3 o, double L, double s, double grow, int grid, dof_vec3 *lo,
               dof_vec3 *hi, dof_vec3 *d)
{
    dof_vec3 c = add(o, mul(g.unit(), L)), a = {s * g.uni(0.05, 1), s * g.uni(0.05, 1),
                                                s * g.uni(0.05, 1)};
    *lo = sub(c, a);
    *hi = add(c, a);
    if (grid) {
        *lo = quant(*lo, grid);
        *hi = quant(*hi, grid);
    }
    dof_vec3 target = {c.x + a.x * grow * g.uni(-1, 1), c.y + a.y * grow * g.uni(-1, 1),
                       c.z + a.z * grow * g.uni(-1, 1)};
    *d = sub(target, o);
    double k = g.u01() < 0.25 ? g.logu(1e-3, 1e3) : 1.0;
    *d = mul(normalize(*d), k);
}

void boxes()
{
    Rng g(0x5EED0002);
    Row &gen = row("box: generic (L 1e-3..1e7 m, size 1e-6..1e4 m)", "rel. t error", "γ2 ≈ 2 u",
                   true);
    for (int i = 0; i < 60000; i++) {
        dof_vec3 o = g.cube(-10, 10), lo, hi, d;
        double L = g.logu(1e-3, 1e7), sz = g.logu(1e-6, 1e4);
        box_setup(g, o, L, sz, 1.3, 0, &lo, &hi, &d);
        box_case(gen, o, d, lo, hi);
    }
    // Rays exactly through an edge or corner point P: coordinates on the
    // 2^-10 grid, d on the grid, o = P - k d with k a small integer, so
    // o + k d = P exactly and every difference is exact.
    Row &edge = row("box: rays exactly through edges and corners", "rel. t error", "γ2 ≈ 2 u",
                    true);
    Row &edgeT = row("box: the same edge/corner rays translated by 1e6 m", "rel. t error",
                     "γ2 ≈ 2 u", true);
    Row &near = row("box: edge/corner rays with the origin moved 1..8 ulps", "rel. t error",
                    "γ2 ≈ 2 u", true);
    Row &oblique = row("box: edge/corner rays, t* not a double (o = P - d/3 rounded)",
                       "rel. t error", "γ2 ≈ 2 u", true);
    for (int i = 0; i < 30000; i++) {
        dof_vec3 lo = quant(g.cube(-30, 30), 10);
        dof_vec3 hi = quant(add(lo, g.cube(0.01, 20)), 10);
        double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z}, P[3];
        int free_axis = i % 4 == 3 ? -1 : g.below(3);   // -1: a corner
        for (int a = 0; a < 3; a++)
            P[a] = a == free_axis ? quant(g.uni(l[a], h[a]), 10) : (g.below(2) ? h[a] : l[a]);
        dof_vec3 Pv = v3(P[0], P[1], P[2]);
        dof_vec3 w = g.unit();
        dof_vec3 d = quant(mul(w, g.uni(0.5, 8)), 10);
        double k = 1 + g.below(4);
        dof_vec3 o = sub(Pv, mul(d, k));
        box_case(edge, o, d, lo, hi);
        box_case(edgeT, shifted(o), d, shifted(lo), shifted(hi));
        dof_vec3 o2 = o;
        double *c = g.below(3) == 0 ? &o2.x : g.below(2) ? &o2.y : &o2.z;
        int steps = 1 + g.below(8), up = g.below(2);
        for (int s = 0; s < steps; s++)
            *c = std::nextafter(*c, up ? INFINITY : -INFINITY);
        box_case(near, o2, d, lo, hi);
        dof_vec3 d3 = mul(d, 3.0);
        box_case(oblique, sub(Pv, mul(d3, 1.0 / 3.0)), d3, lo, hi);
    }
    // Zero (+0 and -0), subnormal and tiny direction components, origins in
    // a face plane: the slab the ray runs along.
    Row &zero = row("box: zero, -0, subnormal direction components; origin in a face plane",
                    "rel. t error", "γ2 ≈ 2 u", true);
    const double tiny[] = {0.0, -0.0, 0x1p-1074, -0x1p-1074, 1e-310, 1e-300, 1e-200};
    for (int i = 0; i < 16000; i++) {
        dof_vec3 lo = quant(g.cube(-5, 5), 20);
        dof_vec3 hi = quant(add(lo, g.cube(0.1, 5)), 20);
        double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z}, o[3], d[3];
        dof_vec3 w = g.unit();
        double wv[3] = {w.x, w.y, w.z};
        int ax = g.below(3), ax2 = i % 5 == 0 ? (ax + 1) % 3 : -1;
        for (int a = 0; a < 3; a++) {
            o[a] = g.uni(l[a] - 3, h[a] + 3);
            d[a] = wv[a];
        }
        for (int a : {ax, ax2}) {
            if (a < 0)
                continue;
            d[a] = tiny[g.below(7)];
            int where = g.below(4);   // on lo, on hi, inside, outside
            o[a] = where == 0 ? l[a] : where == 1 ? h[a] : where == 2 ? g.uni(l[a], h[a])
                                                                     : h[a] + g.uni(1e-9, 1);
        }
        // aim the other axes at the box
        for (int a = 0; a < 3; a++)
            if (a != ax && a != ax2)
                d[a] = (g.uni(l[a], h[a]) - o[a]);
        box_case(zero, v3(o[0], o[1], o[2]), v3(d[0], d[1], d[2]), lo, hi);
    }
    Row &p0 = row("box: pairs, at the origin (2^-32 grid)", "rel. t error", "γ2 ≈ 2 u", true);
    Row &p1 = row("box: the same pairs translated by 1e6 m", "rel. t error", "γ2 ≈ 2 u", true);
    for (int i = 0; i < 20000; i++) {
        dof_vec3 o = quant(g.cube(-1e3, 1e3), 32), lo, hi, d;
        double L = g.logu(1e-3, 1e5), sz = g.logu(1e-6, 1e4);
        box_setup(g, o, L, sz, 1.3, 32, &lo, &hi, &d);
        box_case(p0, o, d, lo, hi);
        box_case(p1, shifted(o), d, shifted(lo), shifted(hi));
    }
}

/* ------------------------------------------------------------ planes */

void plane_case(Row &rw, dof_vec3 o, dof_vec3 d, dof_vec3 n, double off)
{
    dof_ray ray = {o, d};
    double t = NAN;
    int h = dof_hit_plane(&ray, n, off, 0.0, &t);
    Verdict v = plane_verdict(ray, n, off, h, t);
    char b[64];
    std::snprintf(b, sizeof b, " r=%a", off);
    std::string what = "plane o=" + hexv(o) + " d=" + hexv(d) + " n=" + hexv(n) + b;
    rw.verdict(v, h, t, what.c_str());
}

const char *PLANE_BOUND = "≈ 2u + 3u κ_d + 16u² κ_n";

void planes()
{
    Rng g(0x5EED0003);
    Row &gen = row("plane: generic tilted (L 1e-3..1e7 m)", "rel. t error", PLANE_BOUND, true);
    for (int i = 0; i < 60000; i++) {
        dof_vec3 o = g.cube(-10, 10);
        dof_vec3 n = g.unit(), w = g.unit();
        dof_vec3 q = add(o, mul(w, g.logu(1e-3, 1e7)));
        dof_vec3 jitter = g.unit();   // aim off q by up to |q - o|
        double a = g.uni(0, 1) * std::sqrt(dot(sub(q, o), sub(q, o)));
        double k = g.u01() < 0.25 ? g.logu(1e-3, 1e3) : 1.0;
        dof_vec3 d = mul(normalize(add(sub(q, o), mul(jitter, a))), k);
        plane_case(gen, o, d, n, dot(n, q));
    }
    Row &graze = row("plane: grazing, n·d ≈ 10^-k, k = 1..16", "rel. t error", PLANE_BOUND,
                     true);
    for (int i = 0; i < 32000; i++) {
        int k = 1 + i % 16;
        dof_vec3 o = g.cube(-10, 10), n = g.unit();
        dof_vec3 e = perp_to(n, g);
        double c = (i / 16 % 2 ? 1 : -1) * std::pow(10.0, -k);
        dof_vec3 d = normalize(add(e, mul(n, c)));
        double dist = g.logu(1e-3, 1e3) * (c > 0 ? 1 : -1) * (i % 5 == 0 ? -1 : 1);
        plane_case(graze, o, d, n, dot(n, o) + dist);
    }
    Row &p0 = row("plane: pairs, at the origin (2^-32 grid)", "rel. t error", PLANE_BOUND,
                  true);
    Row &p1 = row("plane: the same pairs translated by 1e6 m", "rel. t error", PLANE_BOUND,
                  true);
    for (int i = 0; i < 24000; i++) {
        dof_vec3 o = quant(g.cube(-1e3, 1e3), 32);
        dof_vec3 n = g.unit();
        dof_vec3 w = g.unit();
        dof_vec3 q = quant(add(o, mul(w, g.logu(1e-3, 1e5))), 32);
        dof_vec3 jitter = g.unit();
        dof_vec3 d = normalize(add(sub(q, o), mul(jitter, 0.5 * std::sqrt(dot(sub(q, o), sub(q, o))))));
        plane_case(p0, o, d, n, dot(n, q));
        // the plane through the translated point q + T (the offset rounds
        // to the nearest double: the same plane up to that rounding)
        dof_vec3 qT = shifted(q);
        plane_case(p1, shifted(o), d, n, dot(n, qT));
    }
}

/* ------------------------------------------------------------ invalid input */

void invalid()
{
    Rng g(0x5EED0004);
    Row &bad = row("NaN in any argument or ±inf in the ray → no hit", "hits reported",
                   "0", false);
    const double nf[] = {NAN, INFINITY, -INFINITY};
    for (int i = 0; i < 6000; i++) {
        // in[0..5]: ray; sphere: centre in[6..8], radius in[12]; box: lo
        // in[6..8], hi in[9..11]; plane: normal in[6..8], offset in[12]
        double in[13];
        int kind = i % 3;
        dof_vec3 o = g.cube(-1, 1), c = add(o, v3(0, 0, 5));
        double dx = g.uni(-0.1, 0.1), dy = g.uni(-0.1, 0.1);
        dof_vec3 d = normalize(v3(dx, dy, 1));
        if (kind == 2)
            c = normalize(v3(0.3, 0.4, -1));
        in[0] = o.x; in[1] = o.y; in[2] = o.z;
        in[3] = d.x; in[4] = d.y; in[5] = d.z;
        in[6] = c.x; in[7] = c.y; in[8] = c.z;
        in[9] = c.x + 1; in[10] = c.y + 1; in[11] = c.z + 1;
        in[12] = kind == 2 ? dot(c, add(o, v3(0, 0, 5))) : 1.0;
        int which = g.below(kind == 1 ? 12 : 10);
        which = kind != 1 && which >= 9 ? 12 : which;   // the inputs each one reads
        // NaN anywhere; +-inf only in the ray (an infinite box side or
        // radius describes a real, if unbounded, object)
        in[which] = which < 6 ? nf[g.below(3)] : NAN;
        dof_ray ray = {v3(in[0], in[1], in[2]), v3(in[3], in[4], in[5])};
        double t = 0;
        int h;
        if (kind == 0)
            h = dof_hit_sphere(&ray, v3(in[6], in[7], in[8]), in[12], 0, &t);
        else if (kind == 1)
            h = dof_hit_box(&ray, v3(in[6], in[7], in[8]), v3(in[9], in[10], in[11]), 0, &t);
        else
            h = dof_hit_plane(&ray, v3(in[6], in[7], in[8]), in[12], 0, &t);
        bad.cases++;
        if (h) {
            bad.dis_out++;
            if (bad.printed++ < 3)
                std::fprintf(stderr, "[invalid] %s reports a hit (t = %g) for input %d = %g\n",
                             kind == 0 ? "sphere" : kind == 1 ? "box" : "plane", t, which,
                             in[which]);
        }
    }
}

/* ------------------------------------------------------------ camera */

struct CamRows {
    Row *lens0, *lens1, *inf, *pin, *unit, *bits;
};

void camera_rays_for(CamRows &R, const dof_camera &cam, bool far, Rng &g)
{
    const int W = cam.width, H = cam.height;
    const double ONE = 0x1.fffffffffffffp-1;
    std::vector<double> smp;
    for (int k = 0; k < 24; k++) {
        double px, py, u, v;
        switch (k) {
        case 0: px = 0; py = 0; break;
        case 1: px = W; py = H; break;
        case 2: px = W; py = 0; break;
        case 3: px = 0.5 * W; py = 0.5 * H; break;
        default: px = g.u01() * W; py = g.u01() * H; break;
        }
        switch (k % 4) {
        case 0: u = 0; v = ONE; break;
        case 1: u = ONE; v = ONE; break;
        case 2: u = 0.5; v = 0.5; break;
        default: u = g.u01(); v = g.u01(); break;
        }
        if (k >= 8) {
            u = g.u01();
            v = g.u01();
        }
        smp.insert(smp.end(), {px, py, u, v});
    }
    size_t n = smp.size() / 4;
    std::vector<dof_ray> batch(n);
    dof_camera_rays(&cam, n, smp.data(), batch.data());
    for (size_t k = 0; k < n; k++) {
        double px = smp[4 * k], py = smp[4 * k + 1];
        dof_ray r = dof_camera_ray(&cam, px, py, smp[4 * k + 2], smp[4 * k + 3]);
        dof_ray p = dof_camera_pinhole_ray(&cam, px, py);
        // bit-identity of the batch
        R.bits->cases++;
        if (std::memcmp(&r, &batch[k], sizeof r) != 0)
            R.bits->dis_out++;
        for (int which = 0; which < 2; which++) {
            const dof_ray &ray = which ? p : r;
            Row *rw = which ? R.pin
                            : std::isinf(cam.focus) ? R.inf : cam.lens_radius == 0 ? R.pin
                                                                 : far ? R.lens1 : R.lens0;
            rw->cases++;
            R.unit->cases++;
            if (!finite3(ray.origin) || !finite3(ray.dir)) {
                rw->nonfinite++;
                continue;
            }
            CamVerdict c = camera_verdict(cam, px, py, ray, which == 1 || cam.lens_radius == 0);
            double bound = CAMERA_C * U * c.kappa;
            long before = rw->over;
            rw->error(c.miss, bound, c.kappa);
            R.unit->error(c.unit_err, UNIT_C * U, 1);
            if (rw->over != before && rw->printed++ < 3)
                std::fprintf(stderr,
                             "[%s] miss %.3g > bound %.3g (kappa %.3g): f %g N %g focus %.17g "
                             "model %d %dx%d eye %s px %a py %a u %a v %a\n",
                             rw->name.c_str(), c.miss, bound, c.kappa, cam.lens.focal_length,
                             cam.lens.f_number, cam.focus, (int)cam.lens.fov_model, W, H,
                             hexv(cam.eye).c_str(), px, py, smp[4 * k + 2], smp[4 * k + 3]);
        }
    }
}

void cameras()
{
    Rng g(0x5EED0005);
    CamRows R;
    R.lens0 = &row("camera: lens rays, finite focus, eye near the origin",
                   "miss / |P*−eye|", "10 u κ", false);
    R.lens1 = &row("camera: the same cameras with the eye at 1e6 m", "miss / |P*−eye|",
                   "10 u κ", false);
    R.inf = &row("camera: lens rays, infinite focus (parallel to d*)", "sin ∠(dir, d*)",
                 "10 u κ", false);
    R.pin = &row("camera: pinhole rays (f/0, f/∞, dof_camera_pinhole_ray)", "sin ∠(dir, d*)",
                 "10 u κ", false);
    R.unit = &row("camera: unit length of every direction", "| |dir| − 1 |", "5 u", false);
    R.bits = &row("camera: dof_camera_rays bit-identical to dof_camera_ray", "mismatches", "0",
                  false);
    // pointers into `rows` stay valid: reserve() in main

    const double fl[] = {0.001, 0.05, 1.6};
    const double fn[] = {0, 0.025, 1.4, 22, 1000, INFINITY};
    const double focus_k[] = {1 + 0x1p-30, 1.5, -1.0, -0.999, -22.75, -1e7, -INFINITY,
                              -1e-3};   // > 0: times f; < 0: metres (negated)
    const int sizes[][2] = {{1, 1}, {3, 2}, {640, 480}, {65536, 65536}, {65536, 1}, {1, 65536}};
    const dof_vec3 eyes[] = {{1.5, -2.0, 3.0}, {0, 0, 0}, {-0.25, 7.5, 0.125}};
    const dof_vec3 views[] = {{0.5, 0.5, 6.0}, {0, 0, 1}, {-3.0, 1.25, -0.75}};
    long skipped = 0;
    int cfg = 0;
    for (double f : fl)
        for (double N : fn)
            for (double fk : focus_k)
                for (int model = 0; model < 2; model++)
                    for (const auto &sz : sizes)
                        for (int far = 0; far < 2; far++) {
                            cfg++;
                            dof_lens lens = {};
                            lens.focal_length = f;
                            lens.f_number = N;
                            lens.focus_distance = fk > 0 ? fk * f : -fk;
                            lens.fov_model = (dof_fov_model)model;
                            lens.aperture = (dof_aperture_shape)(cfg % 3);
                            lens.blades = lens.aperture == DOF_APERTURE_POLYGON ? 3 + cfg % 9 : 0;
                            lens.rotation = cfg % 2 ? 0.3 : 0.0;
                            lens.fit = (dof_fit)(cfg / 7 % 2);
                            if (cfg % 5 == 0)
                                lens.film_height = 1.0;   // vfov -> 180 degrees with 1 mm
                            dof_camera_desc desc = {};
                            desc.lens = lens;
                            desc.width = sz[0];
                            desc.height = sz[1];
                            dof_vec3 e = eyes[cfg % 3], at = add(e, views[cfg / 3 % 3]);
                            desc.eye = far ? shifted(e) : e;
                            desc.look_at = far ? shifted(at) : at;
                            desc.handedness = (dof_handedness)(cfg / 11 % 2);
                            dof_camera cam;
                            if (dof_camera_init(&cam, &desc) != DOF_OK) {
                                skipped++;
                                continue;
                            }
                            camera_rays_for(R, cam, far, g);
                        }
    std::fprintf(stderr, "camera: %d configurations, %ld rejected by dof_camera_init "
                         "(breathing with focus <= f, or FOV too close to 180 degrees)\n",
                 cfg, skipped);
}

/* ------------------------------------------------------------ table */

// A table cell: '|' and '*' escaped for Markdown.
std::string cell(const std::string &x)
{
    std::string r;
    for (char c : x) {
        if (c == '|' || c == '*')
            r += '\\';
        r += c;
    }
    return r;
}

std::string num(double x)
{
    char b[32];
    if (x == 0)
        return "0";
    std::snprintf(b, sizeof b, "%.2e", x);
    return b;
}

}  // namespace

int main()
{
    rows.reserve(64);
    cameras();
    spheres();
    boxes();
    planes();
    invalid();

    long total = 0;
    int broken = 0;
    std::printf("| family | cases | quantity | max error | max κ | bound | max error / bound "
                "| hit/miss wrong | uncertain band: cases (wrong) | non-finite | verdict |\n");
    std::printf("|---|---:|---|---:|---:|---|---:|---:|---:|---:|---|\n");
    for (const Row &r : rows) {
        total += r.cases;
        broken += r.broken();
        std::string err = r.quantity == "mismatches" || r.quantity == "hits reported"
                              ? std::to_string(r.dis_out) : num(r.max_err);
        std::string ratio = r.errs ? num(r.max_ratio) : "–";
        std::string kap = r.inf_kappa                   ? "∞"
                          : r.errs && r.max_kappa > 0 ? num(r.max_kappa)
                                                      : "–";
        std::string hm = r.hitmiss ? std::to_string(r.dis_out) : "–";
        std::string band = r.hitmiss ? std::to_string(r.band_cases) + " (" +
                                           std::to_string(r.dis_band) + ")"
                                     : "–";
        std::string verdict = r.broken() ? "**BROKEN**" : "ok";
        if (r.over)
            verdict += " (" + std::to_string(r.over) + " over bound)";
        if (r.fail)
            verdict += " (" + std::to_string(r.fail) + " oracle failures)";
        std::printf("| %s | %ld | %s | %s | %s | %s | %s | %s | %s | %ld | %s |\n",
                    cell(r.name).c_str(), r.cases, cell(r.quantity).c_str(), err.c_str(),
                    kap.c_str(), cell(r.bound_text).c_str(), ratio.c_str(), hm.c_str(), band.c_str(), r.nonfinite,
                    verdict.c_str());
    }
    std::printf("\noracle: %ld cases, %zu families, %d bounds broken\n", total, rows.size(),
                broken);
    return broken ? 1 : 0;
}
