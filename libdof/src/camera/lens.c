/* The lens: defaults, validation and the optics that predict blur.
 * Formulas: docs/optics.md; thin-lens optics as in any optics text (image
 * distance v = f d / (d - f)). */
#include "dof.h"
#include "camera_internal.h"

#include <math.h>

#define DEFAULT_FILM_WIDTH 0.036
#define DEFAULT_FILM_HEIGHT 0.024

dof_status dof_lens_resolve(const dof_lens *in, dof_lens *out)
{
    dof_lens l;
    if (!in || !out)
        return DOF_ERR_NULL;
    l = *in;
    if (!(l.focal_length > 0) || !isfinite(l.focal_length))
        return DOF_ERR_FOCAL_LENGTH;
    if (l.film_width == 0)
        l.film_width = DEFAULT_FILM_WIDTH;
    if (l.film_height == 0)
        l.film_height = DEFAULT_FILM_HEIGHT;
    if (!(l.film_width > 0) || !isfinite(l.film_width) ||
        !(l.film_height > 0) || !isfinite(l.film_height))
        return DOF_ERR_FILM;
    if (l.f_number == 0)
        l.f_number = INFINITY;
    if (!(l.f_number > 0))
        return DOF_ERR_F_NUMBER;
    /* The aperture diameter f/N must itself be a finite length. */
    if (!isfinite(l.focal_length / l.f_number))
        return DOF_ERR_F_NUMBER;
    if (l.focus_distance == 0)
        l.focus_distance = INFINITY;
    if (!(l.focus_distance > 0))
        return DOF_ERR_FOCUS;
    if ((unsigned)l.aperture > (unsigned)DOF_APERTURE_POLYGON)
        return DOF_ERR_APERTURE_SHAPE;
    if (l.aperture == DOF_APERTURE_POLYGON &&
        (l.blades < 3 || l.blades > DOF_MAX_BLADES))
        return DOF_ERR_BLADES;
    if (!isfinite(l.rotation))
        return DOF_ERR_ROTATION;
    if ((unsigned)l.fov_model > (unsigned)DOF_FOV_BREATHING)
        return DOF_ERR_FOV_MODEL;
    if (l.fov_model == DOF_FOV_BREATHING && !(l.focus_distance > l.focal_length))
        return DOF_ERR_FOCUS_INSIDE_FOCAL_LENGTH;
    if ((unsigned)l.fit > (unsigned)DOF_FIT_HORIZONTAL)
        return DOF_ERR_FIT;
    *out = l;
    return DOF_OK;
}

/* Every optics function accepts a lens with defaults still zero: it works
 * on the resolved copy. */
#define RESOLVE_OR(in, l, fail) \
    do { if (dof_lens_resolve((in), &(l)) != DOF_OK) return (fail); } while (0)
#define RESOLVE_OR_STATUS(in, l) \
    do { dof_status st_ = dof_lens_resolve((in), &(l)); \
         if (st_ != DOF_OK) return st_; } while (0)

int dof_is_pinhole(const dof_lens *lens)
{
    return lens && (lens->f_number == 0 || isinf(lens->f_number));
}

static double aperture_diameter(const dof_lens *l)
{
    return isinf(l->f_number) ? 0.0 : l->focal_length / l->f_number;
}

double dof_aperture_diameter(const dof_lens *lens)
{
    dof_lens l;
    RESOLVE_OR(lens, l, NAN);
    return aperture_diameter(&l);
}

double dof__film_distance(const dof_lens *l)
{
    double f = l->focal_length, s = l->focus_distance;
    if (l->fov_model != DOF_FOV_BREATHING || isinf(s))
        return f;
    /* v = f s / (s - f), written to stay finite for s >> f. */
    return f / (1.0 - f / s);
}

double dof_film_distance(const dof_lens *lens)
{
    dof_lens l;
    RESOLVE_OR(lens, l, NAN);
    return dof__film_distance(&l);
}

double dof_vfov(const dof_lens *lens)
{
    dof_lens l;
    RESOLVE_OR(lens, l, NAN);
    return 2.0 * atan(l.film_height / (2.0 * dof__film_distance(&l)));
}

double dof_hfov(const dof_lens *lens)
{
    dof_lens l;
    RESOLVE_OR(lens, l, NAN);
    return 2.0 * atan(l.film_width / (2.0 * dof__film_distance(&l)));
}

dof_status dof__image_tangents(const dof_lens *l, int width, int height,
                               double *tan_w, double *tan_h)
{
    double v = dof__film_distance(l), tw, th;
    if (width < 1 || height < 1 || width > DOF_MAX_IMAGE_SIDE ||
        height > DOF_MAX_IMAGE_SIDE)
        return DOF_ERR_IMAGE_SIZE;
    if (l->fit == DOF_FIT_VERTICAL) {
        th = l->film_height / (2.0 * v);
        tw = th * ((double)width / (double)height);
    } else {
        tw = l->film_width / (2.0 * v);
        th = tw * ((double)height / (double)width);
    }
    /* Beyond ~1e150 the ray arithmetic could overflow; such a view is
     * indistinguishable from 180 degrees anyway. */
    if (!(tw > 0) || !(th > 0) || !(tw < 1e150) || !(th < 1e150))
        return DOF_ERR_FIELD_OF_VIEW;
    *tan_w = tw;
    *tan_h = th;
    return DOF_OK;
}

dof_status dof_image_fov(const dof_lens *lens, int width, int height,
                         double *hfov, double *vfov)
{
    double tw, th;
    dof_status st;
    dof_lens l;
    if (!hfov || !vfov)
        return DOF_ERR_NULL;
    RESOLVE_OR_STATUS(lens, l);
    st = dof__image_tangents(&l, width, height, &tw, &th);
    if (st != DOF_OK)
        return st;
    *hfov = 2.0 * atan(tw);
    *vfov = 2.0 * atan(th);
    return DOF_OK;
}

/* x[0] x[1] ... / (y[0] y[1] ...) for positive finite factors, with the
 * exponents kept apart so that no intermediate overflows or underflows:
 * the result is 0 or INFINITY only when the true value is out of range,
 * never the NaN of 0 * inf (a few roundings more than a plain product). */
static double prod_quot(const double *x, int nx, const double *y, int ny)
{
    double m = 1.0;
    long e = 0;
    int k, ek;
    for (k = 0; k < nx; k++) {
        m *= frexp(x[k], &ek);
        e += ek;
        m = frexp(m, &ek);
        e += ek;
    }
    for (k = 0; k < ny; k++) {
        m /= frexp(y[k], &ek);
        e -= ek;
        m = frexp(m, &ek);
        e += ek;
    }
    if (e > 4096)
        return INFINITY;
    if (e < -4096)
        return 0.0;
    return ldexp(m, (int)e);
}

dof_status dof_coc_film_s(const dof_lens *lens, double d, double *coc)
{
    double a, f, s, rel, c;
    dof_lens l;
    if (!coc)
        return DOF_ERR_NULL;
    RESOLVE_OR_STATUS(lens, l);
    if (!(d > 0))
        return DOF_ERR_DEPTH;
    a = aperture_diameter(&l);
    f = l.focal_length;
    s = l.focus_distance;
    if (a == 0) {
        *coc = 0;
        return DOF_OK;
    }
    /* rel = |1/d - 1/s|, evaluated without cancellation or overflow:
     * |d - s| / d / s when both are finite (d - s is exact near focus). */
    if (isinf(d) && isinf(s))
        rel = 0;
    else if (isinf(s))
        rel = 1.0 / d;
    else if (isinf(d))
        rel = 1.0 / s;
    else
        rel = fabs(d - s) / d / s;
    if (l.fov_model == DOF_FOV_BREATHING && isfinite(s))
        rel /= 1.0 - f / s;   /* times s / (s - f) */
    if ((isinf(d) && isinf(s)) || d == s)
        c = 0;           /* in focus (not a f * 0, which is NaN for a f = inf) */
    else
        c = a * f * rel;
    if (!(c > 0 && c < INFINITY) && !(isinf(d) && isinf(s)) && d != s) {
        /* a f or rel underflowed or overflowed (extreme lenses and depths,
         * e.g. a f below 1e-308 with a subnormal focus: 0 * inf): the
         * same product with separate exponents. */
        double x[3], y[3];
        int nx = 2, ny = 0;
        x[0] = a;
        x[1] = f;
        if (isinf(s)) {
            y[ny++] = d;
        } else if (isinf(d)) {
            y[ny++] = s;
        } else {
            x[nx++] = fabs(d - s);
            y[ny++] = d;
            y[ny++] = s;
        }
        if (l.fov_model == DOF_FOV_BREATHING && isfinite(s))
            y[ny++] = 1.0 - f / s;
        c = prod_quot(x, nx, y, ny);
    }
    *coc = c;
    return DOF_OK;
}

double dof_coc_film(const dof_lens *lens, double depth)
{
    double c;
    return dof_coc_film_s(lens, depth, &c) == DOF_OK ? c : NAN;
}

double dof__px_per_film_m(const dof_lens *l, int width, int height)
{
    return l->fit == DOF_FIT_VERTICAL ? (double)height / l->film_height
                                      : (double)width / l->film_width;
}

double dof_px_per_film_m(const dof_lens *lens, int width, int height)
{
    dof_lens l;
    RESOLVE_OR(lens, l, NAN);
    if (width < 1 || height < 1 || width > DOF_MAX_IMAGE_SIDE ||
        height > DOF_MAX_IMAGE_SIDE)
        return NAN;
    return dof__px_per_film_m(&l, width, height);
}

dof_status dof_coc_px_s(const dof_lens *lens, double d, int width, int height,
                        double *coc_px)
{
    double c;
    dof_status st;
    dof_lens l;
    if (!coc_px)
        return DOF_ERR_NULL;
    RESOLVE_OR_STATUS(lens, l);
    st = dof_coc_film_s(&l, d, &c);
    if (st != DOF_OK)
        return st;
    if (width < 1 || height < 1 || width > DOF_MAX_IMAGE_SIDE ||
        height > DOF_MAX_IMAGE_SIDE)
        return DOF_ERR_IMAGE_SIZE;
    if (c == 0) {
        *coc_px = 0;     /* even when a subnormal film makes px/m infinite */
        return DOF_OK;
    }
    *coc_px = c * dof__px_per_film_m(&l, width, height);
    if (!(*coc_px < INFINITY)) {
        /* c * (size / film): px/m overflowed for a subnormal film */
        double x[2], y[1];
        x[0] = c;
        x[1] = l.fit == DOF_FIT_VERTICAL ? (double)height : (double)width;
        y[0] = l.fit == DOF_FIT_VERTICAL ? l.film_height : l.film_width;
        *coc_px = c < INFINITY ? prod_quot(x, 2, y, 1) : INFINITY;
    }
    return DOF_OK;
}

double dof_coc_px(const dof_lens *lens, double depth, int width, int height)
{
    double c;
    return dof_coc_px_s(lens, depth, width, height, &c) == DOF_OK ? c : NAN;
}

dof_status dof_hyperfocal_s(const dof_lens *lens, double coc, double *h)
{
    double f;
    dof_lens l;
    if (!h)
        return DOF_ERR_NULL;
    RESOLVE_OR_STATUS(lens, l);
    if (!(coc > 0) || !isfinite(coc))
        return DOF_ERR_COC;
    f = l.focal_length;
    /* f^2 / (N c) + f, as (f / N) * (f / c) + f so that f^2 cannot underflow. */
    *h = isinf(l.f_number) ? f : (f / l.f_number) * (f / coc) + f;
    if (!isfinite(*h))
        return DOF_ERR_OUT_OF_RANGE;
    return DOF_OK;
}

double dof_hyperfocal(const dof_lens *lens, double coc)
{
    double h;
    return dof_hyperfocal_s(lens, coc, &h) == DOF_OK ? h : NAN;
}

dof_status dof_limits(const dof_lens *lens, double coc, double *near_m,
                      double *far_m)
{
    double h, hp, s, f, den;
    dof_status st;
    dof_lens l;
    if (!near_m || !far_m)
        return DOF_ERR_NULL;
    RESOLVE_OR_STATUS(lens, l);
    st = dof_hyperfocal_s(&l, coc, &h);
    if (st != DOF_OK)
        return st;
    if (dof_is_pinhole(&l)) {
        *near_m = 0;
        *far_m = INFINITY;
        return DOF_OK;
    }
    s = l.focus_distance;
    f = l.focal_length;
    /* H' = H - f = f^2 / (N c), as dof_hyperfocal_s forms it (before + f). */
    hp = (f / l.f_number) * (f / coc);
    if (isinf(s)) {
        *near_m = hp;
        *far_m = INFINITY;
        return DOF_OK;
    }
    /* The textbook limits are for a focus beyond the focal length: with
     * s < f (which the fixed-FOV model allows) they would put the near
     * limit behind the far one.  dof_depth_for_coc gives model-exact
     * limits there. */
    if (s < f)
        return DOF_ERR_OUT_OF_RANGE;
    /* D_n = s (H - f) / (H + s - 2f) = s / (1 + (s - f) / H'),
     * D_f = s (H - f) / (H - s)     = s / (1 - (s - f) / H'),
     * divided through by H' so that s H' cannot overflow.  The far limit is
     * infinite from s = H on, compared with H itself so that focusing at
     * dof_hyperfocal() gives exactly INFINITY whatever the rounding of s - f. */
    if (s == f) {
        *near_m = *far_m = f;   /* both forms' value at s = f, even for H' = 0 */
        return DOF_OK;
    }
    *near_m = s / (1.0 + (s - f) / hp);
    den = 1.0 - (s - f) / hp;
    *far_m = s >= h || !(den > 0) ? INFINITY : s / den;
    return DOF_OK;
}

dof_status dof_depth_for_coc(const dof_lens *lens, double coc, int side,
                             double *depth)
{
    double a, f, inv_s, k, inv_d;
    dof_lens l;
    if (!depth)
        return DOF_ERR_NULL;
    RESOLVE_OR_STATUS(lens, l);
    if (!(coc >= 0) || !isfinite(coc))
        return DOF_ERR_COC;
    if (coc == 0) {
        *depth = l.focus_distance;
        return DOF_OK;
    }
    if (side == 0)
        return DOF_ERR_OUT_OF_RANGE;
    a = aperture_diameter(&l);
    if (a == 0)
        return DOF_ERR_NO_SOLUTION;   /* a pinhole blurs nothing */
    f = l.focal_length;
    inv_s = 1.0 / l.focus_distance;
    /* coc = a f |1/d - 1/s| (times s/(s-f) when breathing). */
    k = coc / (a * f);
    if (l.fov_model == DOF_FOV_BREATHING)
        k *= 1.0 - f * inv_s;
    inv_d = side < 0 ? inv_s + k : inv_s - k;
    if (side > 0 && inv_d < 0)
        return DOF_ERR_NO_SOLUTION;
    if (!isfinite(inv_d))
        return DOF_ERR_OUT_OF_RANGE;
    *depth = inv_d == 0 ? INFINITY : 1.0 / inv_d;
    if (*depth == 0)
        return DOF_ERR_OUT_OF_RANGE;
    return DOF_OK;
}

dof_status dof_focal_length_for_fov(const dof_lens *lens, double fov,
                                    dof_fit axis, double *focal_length)
{
    dof_lens l;
    double side, v, f;
    if (!lens || !focal_length)
        return DOF_ERR_NULL;
    if (!(fov > 0) || !(fov < 3.14159265358979323846))
        return DOF_ERR_OUT_OF_RANGE;
    if ((unsigned)axis > (unsigned)DOF_FIT_HORIZONTAL)
        return DOF_ERR_FIT;
    l = *lens;
    if (axis == DOF_FIT_VERTICAL)
        side = l.film_height == 0 ? DEFAULT_FILM_HEIGHT : l.film_height;
    else
        side = l.film_width == 0 ? DEFAULT_FILM_WIDTH : l.film_width;
    if (!(side > 0) || !isfinite(side))
        return DOF_ERR_FILM;
    /* The film distance that spans `side` at this angle; under breathing
     * the focal length whose image distance at the focus is v:
     * v = f d / (d - f)  <=>  f = v d / (v + d), written as v / (1 + v/d)
     * so that it stays finite for d >> v and is exactly v at infinity. */
    v = side / (2.0 * tan(0.5 * fov));
    f = v;
    if (l.fov_model == DOF_FOV_BREATHING && l.focus_distance != 0 &&
        !isinf(l.focus_distance))
        f = v / (1.0 + v / l.focus_distance);
    l.focal_length = f;
    {
        /* the rest of the lens validated as any lens is */
        dof_status st = dof_lens_resolve(&l, &l);
        if (st != DOF_OK)
            return st;
    }
    *focal_length = f;
    return DOF_OK;
}
