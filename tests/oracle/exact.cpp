// Exact reference answers: CGAL's exact rational kernel
// (Simple_cartesian<Gmpq>) on the very same doubles libdof used.  Planes and
// boxes have rational hit parameters, computed exactly.  A sphere's hit
// parameter is a root of an exact rational quadratic: it is approximated
// with MPFR at 320 bits and then *certified* by exact rational sign
// evaluations of the quadratic at both ends of a bracket of relative width
// 2^-250 (or wider, down to 2^-100, if that fails), so the error reported
// is exact to far below one ulp.
#include "exact.hpp"

#include <CGAL/Gmpq.h>
#include <CGAL/Simple_cartesian.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>

namespace oracle {

typedef CGAL::Gmpq Q;
typedef CGAL::Simple_cartesian<Q> EK;
typedef EK::Vector_3 V;

namespace {

V vq(dof_vec3 a) { return V(Q(a.x), Q(a.y), Q(a.z)); }
double qd(const Q &q) { return CGAL::to_double(q); }
double qabs(const Q &q) { return std::fabs(qd(q)); }
double qsqrt(const Q &q) { return std::sqrt(std::max(0.0, qd(q))); }
int sgn(const Q &q) { return (int)CGAL::sign(q); }

const mpfr_prec_t PREC = 320;

// A minimal RAII holder for an MPFR number.
struct Mp {
    mpfr_t v;
    Mp() { mpfr_init2(v, PREC); }
    explicit Mp(const Q &q) { mpfr_init2(v, PREC); mpfr_set_q(v, q.mpq(), MPFR_RNDN); }
    ~Mp() { mpfr_clear(v); }
    Mp(const Mp &) = delete;
    Mp &operator=(const Mp &) = delete;
};

Q mp_to_q(const mpfr_t x)
{
    mpq_t t;
    mpq_init(t);
    mpfr_get_q(t, x);
    Q r(t);
    mpq_clear(t);
    return r;
}

Q pow2(int k)   // 2^-k
{
    mpq_t t;
    mpq_init(t);
    mpq_set_ui(t, 1, 1);
    mpq_div_2exp(t, t, (mp_bitcnt_t)k);
    Q r(t);
    mpq_clear(t);
    return r;
}

// q(t) = A t^2 + 2 B t + C
int qsign(const Q &A, const Q &B, const Q &C, const Q &t)
{
    return sgn((A * t + 2 * B) * t + C);
}

double norm(const double s[3]) { return std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]); }

}  // namespace

/* ---------------------------------------------------------------- sphere */

Verdict sphere_verdict(const dof_ray &ray, dof_vec3 centre, double radius, int lib_hit,
                       double lib_t)
{
    Verdict v;
    V f = vq(ray.origin) - vq(centre), d = vq(ray.dir);
    Q R(radius), A = d * d, B = f * d, ff = f * f, C = ff - R * R, D = B * B - A * C;
    // roots of A t^2 + 2 B t + C: (-B -+ sqrt D) / A.  tmin = 0.
    v.exact_hit = sgn(D) >= 0 && (sgn(C) < 0 || sgn(B) < 0);
    double fn = std::sqrt(qd(ff)), r = std::fabs(radius);
    Q DA = D / A;                                 // r^2 - p*^2 (unit direction)
    double p = qsqrt(ff - B * B / A);             // distance of the line from the centre
    bool tangent = qabs(DA) <= SPHERE_BAND_C * U * fn * (p + r);   // |p - r| <= 16 u |f|
    bool surface = qabs(C) <= SPHERE_BAND_C * U * (qd(ff) + r * r);
    v.band = tangent || surface;
    if (!(v.exact_hit && lib_hit) || surface)
        return v;   // which root is the answer is decided by rounding on the surface

    bool near = sgn(C) > 0;          // origin outside: the entry root
    Q t_exact;
    bool rational = sgn(D) == 0 || sgn(C) == 0;
    if (sgn(D) == 0)
        t_exact = -B / A;
    else if (sgn(C) == 0)
        t_exact = -2 * B / A;        // the far root; the other is 0
    Mp ta;
    if (rational) {
        mpfr_set_q(ta.v, t_exact.mpq(), MPFR_RNDN);
    } else {
        Mp mA(A), mB(B), mC(C), mD(D), s, num;
        mpfr_sqrt(s.v, mD.v, MPFR_RNDN);
        // the root without cancellation: C / (-B +- s) or (-B +- s) / A
        if (near) {                                  // B < 0: C / (-B + s)
            mpfr_neg(num.v, mB.v, MPFR_RNDN);
            mpfr_add(num.v, num.v, s.v, MPFR_RNDN);
            mpfr_div(ta.v, mC.v, num.v, MPFR_RNDN);
        } else if (sgn(B) <= 0) {                    // far root (-B + s) / A
            mpfr_neg(num.v, mB.v, MPFR_RNDN);
            mpfr_add(num.v, num.v, s.v, MPFR_RNDN);
            mpfr_div(ta.v, num.v, mA.v, MPFR_RNDN);
        } else {                                     // far root C / (-B - s)
            mpfr_neg(num.v, mB.v, MPFR_RNDN);
            mpfr_sub(num.v, num.v, s.v, MPFR_RNDN);
            mpfr_div(ta.v, mC.v, num.v, MPFR_RNDN);
        }
        // Certify: t* lies in [lo, hi].
        Q t = mp_to_q(ta.v), vtx = -B / A;
        bool ok = false;
        for (int k = 250; k >= 100 && !ok; k -= 50) {
            Q w = t * pow2(k), lo = t - w, hi = t + w;   // t > 0
            int sl = qsign(A, B, C, lo), sh = qsign(A, B, C, hi);
            if (near)
                ok = hi <= vtx && sl >= 0 && sh <= 0;    // q decreasing left of the vertex
            else
                ok = lo >= vtx && sl <= 0 && sh >= 0;    // q increasing right of it
            // both roots inside [lo, hi] (near tangency)
            ok = ok || (lo <= vtx && vtx <= hi && sl >= 0 && sh >= 0);
        }
        if (!ok) {
            v.oracle_fail = true;
            return v;
        }
    }
    {
        Mp e, lt;
        mpfr_set_d(lt.v, lib_t, MPFR_RNDN);
        mpfr_sub(e.v, lt.v, ta.v, MPFR_RNDN);
        mpfr_div(e.v, e.v, ta.v, MPFR_RNDN);
        mpfr_abs(e.v, e.v, MPFR_RNDN);
        v.err = mpfr_get_d(e.v, MPFR_RNDU);
    }
    // Condition number (oracle.cpp, "sphere"): with a unit direction,
    // K = |f| + (p |f| + r^2) / s, s = sqrt(r^2 - p^2); kappa = K / t*.
    double s = qsqrt(DA), tu;
    {
        Mp sa(A);   // t* |d|: the root in units of a unit direction (|d| may be 2^600)
        mpfr_sqrt(sa.v, sa.v, MPFR_RNDN);
        mpfr_mul(sa.v, sa.v, ta.v, MPFR_RNDN);
        tu = mpfr_get_d(sa.v, MPFR_RNDN);
    }
    double K = fn + (p * fn + r * r) / s;
    v.kappa = s > 0 ? K / tu : INFINITY;
    v.bound = SPHERE_T_C * U * v.kappa;
    v.have_err = true;
    return v;
}

/* ---------------------------------------------------------------- box */

Verdict box_verdict(const dof_ray &ray, dof_vec3 lo, dof_vec3 hi, int lib_hit, double lib_t)
{
    Verdict v;
    const double o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
    const double d[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
    const double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
    Q tn, tf;
    bool have = false, parallel_out = false;
    for (int i = 0; i < 3; i++) {
        if (d[i] == 0) {
            // a slab the ray runs parallel to: in it (closed) or never
            if (!(l[i] <= o[i] && o[i] <= h[i]))
                parallel_out = true;
            continue;
        }
        Q qo(o[i]), qd_(d[i]);
        Q t1 = (Q(l[i]) - qo) / qd_, t2 = (Q(h[i]) - qo) / qd_;
        if (t1 > t2)
            std::swap(t1, t2);
        if (!have || t1 > tn)
            tn = t1;
        if (!have || t2 < tf)
            tf = t2;
        have = true;
    }
    if (!have || parallel_out)
        return v;   // no slab crossed (zero direction) or outside a parallel slab
    v.exact_hit = tn <= tf && sgn(tf) > 0;
    if (!v.exact_hit) {
        // a miss because the slab intervals do not overlap, by a margin
        // within rounding of the computed slab parameters
        if (sgn(tf) > 0 && tn > tf)
            v.band = qd(tn - tf) <= BOX_BAND_C * U * (qabs(tn) + qabs(tf));
        return v;
    }
    if (!lib_hit)
        return v;
    Q ts = sgn(tn) > 0 ? tn : tf;
    v.err = qabs((Q(lib_t) - ts) / ts);
    v.kappa = 1;
    v.bound = BOX_T_C * U;
    v.have_err = true;
    return v;
}

/* ---------------------------------------------------------------- plane */

Verdict plane_verdict(const dof_ray &ray, dof_vec3 n, double offset, int lib_hit,
                      double lib_t)
{
    Verdict v;
    V qn = vq(n);
    Q den = qn * vq(ray.dir), num = Q(offset) - qn * vq(ray.origin);
    double sd = std::fabs(n.x * ray.dir.x) + std::fabs(n.y * ray.dir.y) +
                std::fabs(n.z * ray.dir.z);
    double sn = std::fabs(offset) + std::fabs(n.x * ray.origin.x) +
                std::fabs(n.y * ray.origin.y) + std::fabs(n.z * ray.origin.z);
    v.band = qabs(den) <= PLANE_BAND_DEN_C * U * sd ||
             qabs(num) <= PLANE_BAND_NUM_C * U * U * sn;
    if (sgn(den) == 0)
        return v;                       // parallel: never a hit
    Q t = num / den;
    v.exact_hit = sgn(t) > 0;
    if (!(v.exact_hit && lib_hit))
        return v;
    v.err = qabs((Q(lib_t) - t) / t);
    double kd = sd / qabs(den), cn = sn / qabs(num);
    v.kappa = kd;
    // oracle.cpp, "plane": t = num (1 + a) / (den (1 + b)) (1 + u) with
    // |a| <= u + gamma_4^2 cn, |b| <= gamma_3 kd:
    // |t/t* - 1| <= ((1 + u)(1 + u + gamma_4^2 cn) - (1 - gamma_3 kd)) / (1 - gamma_3 kd)
    double g3 = 3 * U / (1 - 3 * U), g4 = 4 * U / (1 - 4 * U), b = g3 * kd;
    v.bound = b < 0.5 ? (2 * U + U * U + g4 * g4 * cn * (1 + U) + b) / (1 - b) * (1 + 0x1p-40)
                      : INFINITY;
    v.have_err = true;
    return v;
}

/* ---------------------------------------------------------------- camera */

CamVerdict camera_verdict(const dof_camera &cam, double px, double py, const dof_ray &ray,
                          bool use_angle)
{
    CamVerdict c;
    V d00 = vq(cam.d00), dpx = vq(cam.dpx), dpy = vq(cam.dpy);
    V ds = d00 + Q(px) * dpx + Q(py) * dpy;          // exact pinhole direction d*
    V dir = vq(ray.dir), eye = vq(cam.eye), org = vq(ray.origin);
    Q dir2 = dir.squared_length(), ds2 = ds.squared_length();
    double S[3] = {
        std::fabs(cam.d00.x) + std::fabs(px * cam.dpx.x) + std::fabs(py * cam.dpy.x),
        std::fabs(cam.d00.y) + std::fabs(px * cam.dpx.y) + std::fabs(py * cam.dpy.y),
        std::fabs(cam.d00.z) + std::fabs(px * cam.dpx.z) + std::fabs(py * cam.dpy.z)};
    double nS = norm(S) * (1 + 4 * U), nds = qsqrt(ds2);
    {
        double x = qd(dir2 - 1);
        c.unit_err = std::fabs(x) / (1 + std::sqrt(1 + x));
    }
    if (use_angle || std::isinf(cam.focus)) {
        // lens rays must be parallel to d*: sin of the angle, exactly
        V cr = CGAL::cross_product(dir, ds);
        c.miss = qsqrt(cr.squared_length() / (dir2 * ds2));
        c.kappa = nS / nds;
        return c;
    }
    Q F(cam.focus);
    V P = eye + F * ds;                               // exact focal-plane point
    V w = P - org, cr = CGAL::cross_product(w, dir);
    c.miss = qsqrt(cr.squared_length() / (dir2 * F * F * ds2));
    double off = qsqrt((org - eye).squared_length());
    c.kappa = (cam.focus * nS + off) / (cam.focus * nds);
    return c;
}

}  // namespace oracle
