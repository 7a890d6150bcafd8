/* The camera: focal-plane targeting, as in the write-up.  For each
 * image position a "fake" pinhole ray from the eye meets the plane of focus;
 * the real ray leaves a point on the lens and is aimed at that intersection,
 * so everything on the plane of focus lands where the pinhole put it. */
#include "dof.h"
#include "camera_internal.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

static int finite3(dof_vec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }

/* Unit vector along a, robust to tiny and huge components: scale by the
 * largest component first so that the squares neither underflow nor
 * overflow.  Returns 0 for a zero or non-finite vector. */
static int unit(dof_vec3 a, dof_vec3 *out)
{
    double m = fabs(a.x), len;
    m = fabs(a.y) > m ? fabs(a.y) : m;
    m = fabs(a.z) > m ? fabs(a.z) : m;
    if (!(m > 0) || !isfinite(m))
        return 0;
    if (m < 0x1p-1000 || m > 0x1p1000) {
        /* 1 / m would overflow (m subnormal: a ray aimed from a tiny lens
         * at a subnormal focus) or lose bits (m near DBL_MAX): scale by a
         * power of two instead, which is exact */
        int e;
        frexp(m, &e);
        a = v3(ldexp(a.x, -e), ldexp(a.y, -e), ldexp(a.z, -e));
    } else {
        a = vscale(a, 1.0 / m);
    }
    len = sqrt(vdot(a, a));
    *out = vscale(a, 1.0 / len);
    return 1;
}

dof_status dof_camera_init(dof_camera *cam, const dof_camera_desc *desc)
{
    dof_camera c;
    dof_vec3 fwd, up, right, upv;
    dof_status st;
    int i;
    if (!cam || !desc)
        return DOF_ERR_NULL;
    /* every byte set: the tables an aperture does not use, and padding,
     * zero (a camera built twice from one description is the same bytes) */
    memset(&c, 0, sizeof c);
    st = dof_lens_resolve(&desc->lens, &c.lens);
    if (st != DOF_OK)
        return st;
    if ((unsigned)desc->handedness > (unsigned)DOF_RIGHT_HANDED)
        return DOF_ERR_HANDEDNESS;
    st = dof__image_tangents(&c.lens, desc->width, desc->height,
                             &c.tan_half_w, &c.tan_half_h);
    if (st != DOF_OK)
        return st;
    if (!finite3(desc->eye) || !finite3(desc->look_at) || !finite3(desc->up))
        return DOF_ERR_VECTOR;
    fwd = vsub(desc->look_at, desc->eye);
    if (!finite3(fwd))
        return DOF_ERR_VECTOR;   /* the difference overflowed */
    if (!unit(fwd, &fwd))
        return DOF_ERR_EYE_AT_LOOK_AT;
    up = desc->up;
    if (up.x == 0 && up.y == 0 && up.z == 0)
        up = v3(0, 1, 0);
    if (!unit(up, &up))
        return DOF_ERR_UP_PARALLEL;
    right = desc->handedness == DOF_LEFT_HANDED ? vcross(up, fwd) : vcross(fwd, up);
    /* |right| = sin(angle between up and forward); below 1e-9 the roll is
     * decided by rounding, not by the caller. */
    if (!(sqrt(vdot(right, right)) > 1e-9))
        return DOF_ERR_UP_PARALLEL;
    unit(right, &right);
    upv = desc->handedness == DOF_LEFT_HANDED ? vcross(fwd, right) : vcross(right, fwd);
    unit(upv, &upv);

    c.width = desc->width;
    c.height = desc->height;
    c.eye = desc->eye;
    c.forward = fwd;
    c.right = right;
    c.up = upv;
    /* d(px, py) = forward + (2 px / W - 1) tw right + (1 - 2 py / H) th up */
    c.d00 = v3(fwd.x - c.tan_half_w * right.x + c.tan_half_h * upv.x,
               fwd.y - c.tan_half_w * right.y + c.tan_half_h * upv.y,
               fwd.z - c.tan_half_w * right.z + c.tan_half_h * upv.z);
    c.dpx = vscale(right, 2.0 * c.tan_half_w / c.width);
    c.dpy = vscale(upv, -2.0 * c.tan_half_h / c.height);
    c.focus = c.lens.focus_distance;
    c.inv_focus = isinf(c.focus) ? 0.0 : 1.0 / c.focus;
    c.dir_scale = c.focus >= 1.0 ? 1.0 : c.focus;
    c.offset_scale = c.focus >= 1.0 ? c.inv_focus : 1.0;
    c.lens_radius = isinf(c.lens.f_number)
                        ? 0.0 : 0.5 * (c.lens.focal_length / c.lens.f_number);
    if (!(c.lens_radius < 1e150))
        return DOF_ERR_F_NUMBER;
    c.px_per_film_m = dof__px_per_film_m(&c.lens, c.width, c.height);
    c.rot_c = cos(c.lens.rotation);
    c.rot_s = sin(c.lens.rotation);
    c.poly_n = c.lens.aperture == DOF_APERTURE_POLYGON ? c.lens.blades : 0;
    for (i = 0; i <= DOF_MAX_BLADES; i++)
        c.poly_x[i] = c.poly_y[i] = 0;
    for (i = 0; i < c.poly_n; i++) {
        double a = c.lens.rotation + 2.0 * PI * i / c.poly_n;
        c.poly_x[i] = cos(a);
        c.poly_y[i] = sin(a);
    }
    if (c.poly_n) {
        c.poly_x[c.poly_n] = c.poly_x[0];
        c.poly_y[c.poly_n] = c.poly_y[0];
    }
    memcpy(cam, &c, sizeof c);
    return DOF_OK;
}

static inline void lens_point(const dof_camera *cam, double u, double v,
                              double lens_xy[2])
{
    double p[2];
    switch (cam->lens.aperture) {
    case DOF_APERTURE_SQUARE:
        /* half-side = radius: the side is f/N */
        p[0] = 2.0 * dof__clamp01(u) - 1.0;
        p[1] = 2.0 * dof__clamp01(v) - 1.0;
        if (cam->lens.rotation != 0) {
            double x = p[0];
            p[0] = cam->rot_c * x - cam->rot_s * p[1];
            p[1] = cam->rot_s * x + cam->rot_c * p[1];
        }
        break;
    case DOF_APERTURE_POLYGON:
        dof__warp_polygon_table(u, v, cam->poly_n, cam->poly_x, cam->poly_y, p);
        break;
    default:
        /* A disk is round: its rotation changes nothing visible. */
        dof__warp_disk(u, v, p);
        break;
    }
    lens_xy[0] = cam->lens_radius * p[0];
    lens_xy[1] = cam->lens_radius * p[1];
}

void dof_camera_lens_point(const dof_camera *cam, double u, double v,
                           double lens_xy[2])
{
    lens_point(cam, u, v, lens_xy);
}

/* Unit direction along a, whose magnitude is within 1e-140 .. 1e150 for any
 * camera dof_camera_init accepts; the slow path covers the rest. */
#define NORM_MIN 1e-280
#define NORM_MAX 1e280

static inline dof_vec3 normalize_dir(dof_vec3 a)
{
    double l2 = vdot(a, a);
    if (l2 > NORM_MIN && l2 < NORM_MAX)
        return vscale(a, 1.0 / sqrt(l2));
    if (!unit(a, &a))
        return v3(0, 0, 1);   /* unreachable for finite inputs */
    return a;
}

static inline dof_ray camera_ray(const dof_camera *cam, double px, double py,
                                 double u, double v)
{
    dof_ray r;
    double l[2];
    dof_vec3 d, o;
    d = v3(cam->d00.x + px * cam->dpx.x + py * cam->dpy.x,
           cam->d00.y + px * cam->dpx.y + py * cam->dpy.y,
           cam->d00.z + px * cam->dpx.z + py * cam->dpy.z);
    if (cam->lens_radius == 0) {
        r.origin = cam->eye;
        r.dir = normalize_dir(d);
        return r;
    }
    lens_point(cam, u, v, l);
    o = v3(l[0] * cam->right.x + l[1] * cam->up.x,
           l[0] * cam->right.y + l[1] * cam->up.y,
           l[0] * cam->right.z + l[1] * cam->up.z);
    r.origin = v3(cam->eye.x + o.x, cam->eye.y + o.y, cam->eye.z + o.z);
    /* Aim from the origin as stored, not from eye + o: the sum rounds by up
     * to half an ulp of |eye| (6e-11 m at 1e6 m; 2e-16 m at 3 m from the
     * origin, still 2e-13 of a 1 mm focus), an error the ray would
     * otherwise carry to the focal point.  (eye + o) - eye is exact where
     * |eye| >= |o| (the Fast2Sum lemma), within half an ulp of o elsewhere.
     * See tests/oracle/oracle.cpp. */
    o = v3(r.origin.x - cam->eye.x, r.origin.y - cam->eye.y, r.origin.z - cam->eye.z);
    /* The focal-plane point is eye + F d (d has unit forward component), so
     * the ray direction is F d - o, computed as d s_d - o s_o with
     * (s_d, s_o) = (1, 1/F) when F >= 1 (exactly d at infinity: lens rays
     * parallel to the pinhole ray) and (F, 1) otherwise, so that neither
     * product can overflow. */
    d = v3(d.x * cam->dir_scale - o.x * cam->offset_scale,
           d.y * cam->dir_scale - o.y * cam->offset_scale,
           d.z * cam->dir_scale - o.z * cam->offset_scale);
    r.dir = normalize_dir(d);
    return r;
}

dof_ray dof_camera_ray(const dof_camera *cam, double px, double py,
                       double u, double v)
{
    return camera_ray(cam, px, py, u, v);
}

/* The same arithmetic as camera_ray, staged over blocks of rays so that each
 * stage is a short loop without calls or branches: the compiler can
 * vectorize it and the processor overlap the rays' long dependency chains
 * (division, polynomial, square root).  Every operation is the one
 * camera_ray performs, in the same order, so the results are bit-identical.
 * For the disk and the unrotated square only; the caller checks. */
#define BLOCK 16

#if defined(__GNUC__) || defined(__clang__)
#define DOF_ALWAYS_INLINE __inline__ __attribute__((always_inline))
#else
#define DOF_ALWAYS_INLINE inline
#endif

static DOF_ALWAYS_INLINE void rays_staged(const dof_camera *cam, size_t n,
                                          const double *samples, dof_ray *rays,
                                          double *lens)
{
    double lx[BLOCK], ly[BLOCK], dx[BLOCK], dy[BLOCK], dz[BLOCK], l2[BLOCK];
    const double rad = cam->lens_radius, sd = cam->dir_scale, so = cam->offset_scale;
    size_t i0, j, m;
    for (i0 = 0; i0 < n; i0 += m) {
        const double *s = samples + 4 * i0;
        dof_ray *out = rays + i0;
        int slow = 0;
        m = n - i0 < BLOCK ? n - i0 : BLOCK;
        /* the lens sample mapped to [-1, 1)^2: dof__clamp01's values, with
         * comparisons the vectorizer takes */
        for (j = 0; j < m; j++) {
            double u = s[4 * j + 2], v = s[4 * j + 3];
            u = u >= 0 ? u : 0.0;
            v = v >= 0 ? v : 0.0;
            u = u < 1 ? u : DOF_ONE_MINUS_ULP;
            v = v < 1 ? v : DOF_ONE_MINUS_ULP;
            lx[j] = 2.0 * u - 1.0;
            ly[j] = 2.0 * v - 1.0;
        }
        if (cam->lens.aperture == DOF_APERTURE_DISK) {
            double w[BLOCK];
            for (j = 0; j < m; j++)
                w[j] = fabs(lx[j]) <= fabs(ly[j]) ? 1.0 : 0.0;
            for (j = 0; j < m; j++) {
                double p[2];
                dof__disk_from_w(lx[j], ly[j], w[j], p);
                lx[j] = rad * p[0];
                ly[j] = rad * p[1];
            }
        } else {
            for (j = 0; j < m; j++) {
                lx[j] *= rad;   /* the square: half-side = radius */
                ly[j] *= rad;
            }
        }
        if (lens)
            for (j = 0; j < m; j++) {
                lens[2 * (i0 + j)] = lx[j];
                lens[2 * (i0 + j) + 1] = ly[j];
            }
        for (j = 0; j < m; j++) {
            double px = s[4 * j], py = s[4 * j + 1];
            double ox = lx[j] * cam->right.x + ly[j] * cam->up.x;
            double oy = lx[j] * cam->right.y + ly[j] * cam->up.y;
            double oz = lx[j] * cam->right.z + ly[j] * cam->up.z;
            double ex = cam->d00.x + px * cam->dpx.x + py * cam->dpy.x;
            double ey = cam->d00.y + px * cam->dpx.y + py * cam->dpy.y;
            double ez = cam->d00.z + px * cam->dpx.z + py * cam->dpy.z;
            out[j].origin.x = cam->eye.x + ox;
            out[j].origin.y = cam->eye.y + oy;
            out[j].origin.z = cam->eye.z + oz;
            /* aim from the stored origin, as camera_ray does */
            ox = out[j].origin.x - cam->eye.x;
            oy = out[j].origin.y - cam->eye.y;
            oz = out[j].origin.z - cam->eye.z;
            dx[j] = ex * sd - ox * so;
            dy[j] = ey * sd - oy * so;
            dz[j] = ez * sd - oz * so;
            l2[j] = dx[j] * dx[j] + dy[j] * dy[j] + dz[j] * dz[j];
        }
        for (j = 0; j < m; j++)
            slow |= !(l2[j] > NORM_MIN && l2[j] < NORM_MAX);
        if (slow) {
            for (j = 0; j < m; j++)
                out[j].dir = normalize_dir(v3(dx[j], dy[j], dz[j]));
            continue;
        }
        for (j = 0; j < m; j++) {
            double k = 1.0 / sqrt(l2[j]);
            out[j].dir.x = dx[j] * k;
            out[j].dir.y = dy[j] * k;
            out[j].dir.z = dz[j] * k;
        }
    }
}

/* The staged loop compiled twice on x86-64: for the baseline (SSE2, two
 * doubles a vector) and for AVX2 (four), chosen once per call by what the
 * processor supports.  Neither build contracts a*b+c into a fused
 * multiply-add (ISO C mode in gcc; AVX2 does not include FMA) and division
 * and square root are correctly rounded in both, so the two give the same
 * bits: tests/test_camera.c compares them. */
void dof__camera_rays_staged_generic(const dof_camera *cam, size_t n,
                                     const double *samples, dof_ray *rays, double *lens)
{
    /* two inlined copies: the one with a constant NULL drops the lens
     * stores, so the rays alone cost what they did */
    if (lens)
        rays_staged(cam, n, samples, rays, lens);
    else
        rays_staged(cam, n, samples, rays, NULL);
}

#if DOF__AVX2_DISPATCH
__attribute__((target("avx2")))
void dof__camera_rays_staged_avx2(const dof_camera *cam, size_t n,
                                  const double *samples, dof_ray *rays, double *lens)
{
    /* as in the generic build */
    if (lens)
        rays_staged(cam, n, samples, rays, lens);
    else
        rays_staged(cam, n, samples, rays, NULL);
}

int dof__cpu_has_avx2(void)
{
    static int known = -1;   /* a benign race: every thread stores the same value */
    if (known < 0) {
        __builtin_cpu_init();
        known = __builtin_cpu_supports("avx2") ? 1 : 0;
    }
    return known;
}
#else
int dof__cpu_has_avx2(void) { return 0; }
#endif

void dof_camera_rays_lens(const dof_camera *cam, size_t n, const double *samples,
                          dof_ray *rays, double *lens_xy)
{
    size_t j;
    if (cam->lens_radius == 0 || cam->lens.aperture == DOF_APERTURE_POLYGON ||
        (cam->lens.aperture == DOF_APERTURE_SQUARE && cam->lens.rotation != 0)) {
        for (j = 0; j < n; j++) {
            rays[j] = camera_ray(cam, samples[4 * j], samples[4 * j + 1],
                                 samples[4 * j + 2], samples[4 * j + 3]);
            if (lens_xy)
                lens_point(cam, samples[4 * j + 2], samples[4 * j + 3], lens_xy + 2 * j);
        }
        return;
    }
#if DOF__AVX2_DISPATCH
    if (dof__cpu_has_avx2()) {
        dof__camera_rays_staged_avx2(cam, n, samples, rays, lens_xy);
        return;
    }
#endif
    dof__camera_rays_staged_generic(cam, n, samples, rays, lens_xy);
}

void dof_camera_rays(const dof_camera *cam, size_t n, const double *samples,
                     dof_ray *rays)
{
    dof_camera_rays_lens(cam, n, samples, rays, NULL);
}

dof_ray dof_camera_pinhole_ray(const dof_camera *cam, double px, double py)
{
    dof_ray r;
    r.origin = cam->eye;
    r.dir = normalize_dir(v3(cam->d00.x + px * cam->dpx.x + py * cam->dpy.x,
                             cam->d00.y + px * cam->dpx.y + py * cam->dpy.y,
                             cam->d00.z + px * cam->dpx.z + py * cam->dpy.z));
    return r;
}

int dof_camera_project(const dof_camera *cam, dof_vec3 p, double *px,
                       double *py, double *depth)
{
    dof_vec3 q = vsub(p, cam->eye);
    double x, y, z;
    int e = 0;
    if (!finite3(p))
        return 0;
    if (!finite3(q)) {
        /* p - eye overflowed: work with half of it (exact for such sizes) */
        q = vsub(vscale(p, 0.5), vscale(cam->eye, 0.5));
        e = 1;
    }
    x = vdot(q, cam->right);
    y = vdot(q, cam->up);
    z = vdot(q, cam->forward);
    if (!isfinite(x) || !isfinite(y) || !isfinite(z)) {
        /* a dot product overflowed (|q| near DBL_MAX): a quarter of q keeps
         * every sum finite, and the ratios x/z, y/z do not change */
        q = vscale(q, 0.25);
        e += 2;
        x = vdot(q, cam->right);
        y = vdot(q, cam->up);
        z = vdot(q, cam->forward);
    }
    if (!(z > 0))
        return 0;
    if (px)
        *px = (x / z + cam->tan_half_w) / (2.0 * cam->tan_half_w) * cam->width;
    if (py)
        *py = (cam->tan_half_h - y / z) / (2.0 * cam->tan_half_h) * cam->height;
    if (depth)
        *depth = e ? ldexp(z, e) : z;   /* may overflow to INFINITY */
    return 1;
}

void dof_camera_ray_f(const dof_camera *cam, double px, double py, double u,
                      double v, float origin[3], float dir[3])
{
    dof_ray r = camera_ray(cam, px, py, u, v);
    origin[0] = (float)r.origin.x;
    origin[1] = (float)r.origin.y;
    origin[2] = (float)r.origin.z;
    dir[0] = (float)r.dir.x;
    dir[1] = (float)r.dir.y;
    dir[2] = (float)r.dir.z;
}

dof_status dof_axial_depth(dof_vec3 eye, dof_vec3 look_at, dof_vec3 point,
                           double *depth)
{
    dof_vec3 fwd, q;
    double z;
    int e = 0;
    if (!depth)
        return DOF_ERR_NULL;
    if (!finite3(eye) || !finite3(look_at) || !finite3(point))
        return DOF_ERR_VECTOR;
    fwd = vsub(look_at, eye);
    if (!finite3(fwd))
        return DOF_ERR_VECTOR;
    /* the same unit vector dof_camera_init stores as `forward`, and the
     * same arithmetic dof_camera_project does (with its exact power-of-two
     * rescaling where point - eye or the dot product would overflow), so
     * the depths agree bit for bit */
    if (!unit(fwd, &fwd))
        return DOF_ERR_EYE_AT_LOOK_AT;
    q = vsub(point, eye);
    if (!finite3(q)) {
        q = vsub(vscale(point, 0.5), vscale(eye, 0.5));
        e = 1;
    }
    z = vdot(q, fwd);
    if (!isfinite(z)) {
        q = vscale(q, 0.25);
        e += 2;
        z = vdot(q, fwd);
    }
    *depth = e ? ldexp(z, e) : z;   /* may overflow to +-INFINITY */
    return DOF_OK;
}

dof_status dof_focus_on(dof_camera_desc *desc, dof_vec3 point)
{
    double d;
    dof_status st;
    if (!desc)
        return DOF_ERR_NULL;
    st = dof_axial_depth(desc->eye, desc->look_at, point, &d);
    if (st != DOF_OK)
        return st;
    if (!(d > 0) || !isfinite(d))
        return DOF_ERR_DEPTH;
    desc->lens.focus_distance = d;
    return DOF_OK;
}

dof_status dof_camera_margin(const dof_camera *cam, int margin, dof_camera *out)
{
    dof_camera c;
    double sw, sh;
    if (!cam || !out)
        return DOF_ERR_NULL;
    if (margin < 0)
        return DOF_ERR_OUT_OF_RANGE;
    if (margin > (DOF_MAX_IMAGE_SIDE - cam->width) / 2 || margin > (DOF_MAX_IMAGE_SIDE - cam->height) / 2)
        return DOF_ERR_IMAGE_SIZE;
    memcpy(&c, cam, sizeof c);   /* byte for byte, padding too */
    c.width = cam->width + 2 * margin;
    c.height = cam->height + 2 * margin;
    sw = (double)c.width / cam->width;
    sh = (double)c.height / cam->height;
    /* the same pixels: the direction's change per pixel kept bit for bit,
     * the corner moved out by the margin, the field of view and the film
     * grown with the image (so that pixels per metre of film stay) */
    c.d00 = v3(cam->d00.x - margin * (cam->dpx.x + cam->dpy.x),
               cam->d00.y - margin * (cam->dpx.y + cam->dpy.y),
               cam->d00.z - margin * (cam->dpx.z + cam->dpy.z));
    c.tan_half_w = cam->tan_half_w * sw;
    c.tan_half_h = cam->tan_half_h * sh;
    c.lens.film_width = cam->lens.film_width * sw;
    c.lens.film_height = cam->lens.film_height * sh;
    memcpy(out, &c, sizeof c);
    return DOF_OK;
}
