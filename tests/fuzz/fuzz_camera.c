/*
 * fuzz_camera.c - libFuzzer target for the lens, the optics, the camera,
 * the warps, the samplers and the ray-primitive tests.
 *
 * The input is read as a stream of fields.  Each floating-point field takes
 * a selector byte first: raw (the next 8 bytes as a double, so NaN, inf,
 * subnormals, huge and tiny values appear), a special value from a table, a
 * small positive value or a moderate signed value; the last three make
 * valid lenses and cameras common enough to reach the code behind
 * validation.  An exhausted input reads as zeros.
 *
 * Invariants (a violation aborts):
 *   - dof_lens_resolve: DOF_OK gives a lens within the documented ranges;
 *   - every _s / status function that returns DOF_OK yields no NaN, and the
 *     double-returning optics of a valid lens are not NaN;
 *   - dof_camera_init: DOF_OK gives an orthonormal basis and, for finite
 *     px, py (any u, v), dof_camera_ray returns a finite origin and a finite
 *     direction with |len - 1| <= 1e-15; dof_camera_rays equals single calls
 *     bit for bit; the pinhole ray is unit too; dof_camera_project returns
 *     no NaN and a positive depth for a point it accepts;
 *   - warps: the square stays in [-1,1]^2, the disk in the unit disk, the
 *     polygon in its polygon (all with a few ulps of slack);
 *   - samplers: values in [0,1); dof_permute(i, n) < n;
 *   - dof_hit_*: a hit has a finite t > tmin;
 *   - the helpers (check_helpers): no NaN, valid results or untouched
 *     outputs.
 */
#include "dof_scene.h"   /* the camera, and the ray-primitive tests */

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FUZZ_CHECK(cond)                                                       \
    do {                                                                       \
        if (!(cond)) {                                                         \
            fprintf(stderr, "fuzz_camera: invariant failed at %s:%d: %s\n",    \
                    __FILE__, __LINE__, #cond);                                \
            abort();                                                           \
        }                                                                      \
    } while (0)

#define PI 3.14159265358979323846

typedef struct in { const uint8_t *p; size_t n; } in;

static unsigned byte(in *s)
{
    unsigned b;
    if (!s->n)
        return 0;
    b = *s->p++;
    s->n--;
    return b;
}

static uint64_t bytes(in *s, int k)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < k; i++)
        v |= (uint64_t)byte(s) << (8 * i);
    return v;
}

static const double specials[] = {
    0.0, -0.0, 1.0, -1.0, 0.5, 2.0, INFINITY, -INFINITY, NAN, DBL_MAX, -DBL_MAX,
    DBL_MIN, 4.9406564584124654e-324, -4.9406564584124654e-324, 1e-300, 1e300,
    1e-150, 1e150, 1e-9, 1e9, 0.050, 0.036, 0.024, 2.8, 0.25, 3.0, 50.0,
    0x1.fffffffffffffp-1, 1e-15, 1e15, 1e6, -1e6
};

static double num(in *s)
{
    unsigned sel = byte(s);
    uint64_t u;
    double d;
    switch (sel & 3) {
    case 0:
        u = bytes(s, 8);
        memcpy(&d, &u, sizeof d);
        return d;
    case 1:
        return specials[(sel >> 2) % (sizeof specials / sizeof specials[0])];
    case 2:
        return 0.001 + (double)bytes(s, 2) / 1000.0;            /* (0, 66] */
    default:
        return (double)(int16_t)bytes(s, 2) / 100.0;            /* [-328, 328) */
    }
}

static int int_field(in *s)
{
    static const int table[] = {0, -1, 1, 2, 3, 4, 7, 640, 480, 65535, 65536, 65537,
                                INT32_MAX, INT32_MIN};
    unsigned sel = byte(s);
    if (sel & 1)
        return (int)(int32_t)(uint32_t)bytes(s, 4);
    return table[(sel >> 1) % (sizeof table / sizeof table[0])];
}

static dof_vec3 vec(in *s)
{
    dof_vec3 v;
    v.x = num(s);
    v.y = num(s);
    v.z = num(s);
    return v;
}

static int finite3(dof_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static double len3(dof_vec3 v) { return sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
static double dot3(dof_vec3 a, dof_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static void check_lens(const dof_lens *in_lens)
{
    dof_lens l;
    dof_status st = dof_lens_resolve(in_lens, &l);
    if (st != DOF_OK) {
        FUZZ_CHECK((int)st > 0 && (int)st < DOF_STATUS_COUNT);
        FUZZ_CHECK(isnan(dof_vfov(in_lens)) && isnan(dof_hfov(in_lens)));
        FUZZ_CHECK(isnan(dof_aperture_diameter(in_lens)));
        return;
    }
    FUZZ_CHECK(l.focal_length > 0 && isfinite(l.focal_length));
    FUZZ_CHECK(l.film_width > 0 && isfinite(l.film_width));
    FUZZ_CHECK(l.film_height > 0 && isfinite(l.film_height));
    FUZZ_CHECK(l.f_number > 0);
    FUZZ_CHECK(l.focus_distance > 0);
    FUZZ_CHECK(isfinite(l.rotation));
    FUZZ_CHECK((unsigned)l.aperture <= DOF_APERTURE_POLYGON);
    FUZZ_CHECK(l.aperture != DOF_APERTURE_POLYGON ||
               (l.blades >= 3 && l.blades <= DOF_MAX_BLADES));
    FUZZ_CHECK((unsigned)l.fov_model <= DOF_FOV_BREATHING);
    FUZZ_CHECK((unsigned)l.fit <= DOF_FIT_HORIZONTAL);
    /* resolving is idempotent */
    {
        dof_lens l2;
        FUZZ_CHECK(dof_lens_resolve(&l, &l2) == DOF_OK);
        FUZZ_CHECK(memcmp(&l, &l2, sizeof l) == 0);
    }
    FUZZ_CHECK(!isnan(dof_vfov(&l)) && !isnan(dof_hfov(&l)));
    FUZZ_CHECK(!isnan(dof_aperture_diameter(&l)) && dof_aperture_diameter(&l) >= 0);
    FUZZ_CHECK(!isnan(dof_film_distance(&l)) && dof_film_distance(&l) > 0);
    FUZZ_CHECK(dof_is_pinhole(&l) == (dof_aperture_diameter(&l) == 0) ||
               !dof_is_pinhole(&l));
}

static void check_optics(const dof_lens *lens, in *s)
{
    double depth = num(s), coc = num(s), out1 = NAN, out2 = NAN;
    int side = (int)(int8_t)byte(s), w = int_field(s), h = int_field(s);
    dof_status st;

#ifdef FUZZ_VERBOSE
    fprintf(stderr, "lens f=%.17g fw=%.17g fh=%.17g N=%.17g s=%.17g ap=%d bl=%d rot=%.17g "
            "fov=%d fit=%d\ndepth=%.17g coc=%.17g side=%d w=%d h=%d\n",
            lens->focal_length, lens->film_width, lens->film_height, lens->f_number,
            lens->focus_distance, (int)lens->aperture, lens->blades, lens->rotation,
            (int)lens->fov_model, (int)lens->fit, depth, coc, side, w, h);
#endif
    st = dof_image_fov(lens, w, h, &out1, &out2);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(out1) && !isnan(out2) && out1 > 0 && out2 > 0 &&
                   out1 <= PI && out2 <= PI);
    st = dof_coc_film_s(lens, depth, &out1);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(out1) && out1 >= 0);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(dof_coc_film(lens, depth)));
    st = dof_coc_px_s(lens, depth, w, h, &out1);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(out1) && out1 >= 0);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(dof_coc_px(lens, depth, w, h)));
    out1 = dof_px_per_film_m(lens, w, h);
    FUZZ_CHECK(isnan(out1) || out1 > 0);
    st = dof_hyperfocal_s(lens, coc, &out1);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(out1) && out1 > 0 && dof_hyperfocal(lens, coc) == out1);
    else
        FUZZ_CHECK(isnan(dof_hyperfocal(lens, coc)));
    FUZZ_CHECK(dof_status_string(st) != NULL && dof_status_string(st)[0]);
    st = dof_limits(lens, coc, &out1, &out2);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(out1) && !isnan(out2) && out1 >= 0 && out2 >= out1);
    st = dof_depth_for_coc(lens, coc, side, &out1);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(out1) && out1 > 0);
    st = dof_depth_for_coc(lens, fabs(coc), side, &out1);
    if (st == DOF_OK)
        FUZZ_CHECK(!isnan(out1) && out1 > 0);
}

/* Inside the polygon of vertices (vx, vy)[0..n] (closed), with slack. */
static int in_polygon(double x, double y, int n, const double *vx, const double *vy)
{
    int i;
    for (i = 0; i < n; i++) {
        double ex = vx[i + 1] - vx[i], ey = vy[i + 1] - vy[i];
        double c = ex * (y - vy[i]) - ey * (x - vx[i]);
        if (c < -1e-12)
            return 0;
    }
    return 1;
}

static void check_warps(in *s)
{
    double u = num(s), v = num(s), rot = num(s), o[2];
    int n = (int)(byte(s) % 70);
    dof_warp_square(u, v, o);
    FUZZ_CHECK(o[0] >= -1 && o[0] <= 1 && o[1] >= -1 && o[1] <= 1);
    dof_warp_disk(u, v, o);
    FUZZ_CHECK(isfinite(o[0]) && isfinite(o[1]));
    FUZZ_CHECK(o[0] * o[0] + o[1] * o[1] <= 1 + 1e-15);
    dof_warp_polygon(u, v, n, rot, o);
    FUZZ_CHECK(isfinite(o[0]) && isfinite(o[1]));
    FUZZ_CHECK(o[0] * o[0] + o[1] * o[1] <= 1 + 1e-15);
    if (n >= 3 && n <= DOF_MAX_BLADES && isfinite(rot) && fabs(rot) < 1e6) {
        double vx[DOF_MAX_BLADES + 1], vy[DOF_MAX_BLADES + 1];
        int i;
        for (i = 0; i < n; i++) {
            vx[i] = cos(rot + 2.0 * PI * i / n);
            vy[i] = sin(rot + 2.0 * PI * i / n);
        }
        vx[n] = vx[0];
        vy[n] = vy[0];
        FUZZ_CHECK(in_polygon(o[0], o[1], n, vx, vy));
    } else if (n < 3 || n > DOF_MAX_BLADES || !isfinite(rot)) {
        FUZZ_CHECK(o[0] == 0 && o[1] == 0);
    }
}

static void check_samplers(in *s)
{
    uint64_t seed = bytes(s, 8);
    uint32_t x = (uint32_t)bytes(s, 4), y = (uint32_t)bytes(s, 4);
    uint32_t idx = (uint32_t)bytes(s, 4), k = (uint32_t)bytes(s, 4);
    uint32_t dim = (uint32_t)bytes(s, 1), n = (uint32_t)bytes(s, 4);
    double o[2];
    uint32_t p;
    dof_sample_random(seed, x, y, idx, dim, o);
    FUZZ_CHECK(o[0] >= 0 && o[0] < 1 && o[1] >= 0 && o[1] < 1);
    if (byte(s) & 1)
        k %= 300;   /* small k: the common case */
    dof_sample_jittered(seed, x, y, idx, k, dim, o);
    FUZZ_CHECK(o[0] >= 0 && o[0] < 1 && o[1] >= 0 && o[1] < 1);
    FUZZ_CHECK(dof_u01(seed) >= 0 && dof_u01(seed) < 1);
    if (n == 0)
        n = 1;
    p = dof_permute(idx % n, n, seed);
    FUZZ_CHECK(p < n);
}

static void check_camera(in *s)
{
    dof_camera_desc d;
    dof_camera cam;
    dof_status st;
    double samples[4 * 5];
    dof_ray rays[5];
    int i;

    memset(&d, 0, sizeof d);
    d.lens.focal_length = num(s);
    d.lens.film_width = num(s);
    d.lens.film_height = num(s);
    d.lens.f_number = num(s);
    d.lens.focus_distance = num(s);
    d.lens.aperture = (dof_aperture_shape)(byte(s) % 4);
    d.lens.blades = (int)(int8_t)byte(s);
    d.lens.rotation = num(s);
    d.lens.fov_model = (dof_fov_model)(byte(s) % 3);
    d.lens.fit = (dof_fit)(byte(s) % 3);
    d.width = int_field(s);
    d.height = int_field(s);
    d.eye = vec(s);
    d.look_at = vec(s);
    d.up = vec(s);
    d.handedness = (dof_handedness)(byte(s) % 3);

    check_lens(&d.lens);
    check_optics(&d.lens, s);

    memset(&cam, 0x5a, sizeof cam);
    st = dof_camera_init(&cam, &d);
#ifdef FUZZ_VERBOSE
    fprintf(stderr, "fuzz_camera: dof_camera_init: %s\n", dof_status_string(st));
#endif
    FUZZ_CHECK((int)st >= 0 && (int)st < DOF_STATUS_COUNT);
    if (st != DOF_OK)
        return;
    FUZZ_CHECK(fabs(len3(cam.right) - 1) <= 1e-15 && fabs(len3(cam.up) - 1) <= 1e-15 &&
               fabs(len3(cam.forward) - 1) <= 1e-15);
    FUZZ_CHECK(fabs(dot3(cam.right, cam.up)) <= 1e-9 &&
               fabs(dot3(cam.right, cam.forward)) <= 1e-9 &&
               fabs(dot3(cam.up, cam.forward)) <= 1e-9);
    FUZZ_CHECK(finite3(cam.d00) && finite3(cam.dpx) && finite3(cam.dpy));
    FUZZ_CHECK(cam.lens_radius >= 0 && isfinite(cam.lens_radius));
    FUZZ_CHECK(cam.tan_half_w > 0 && isfinite(cam.tan_half_w));
    FUZZ_CHECK(cam.tan_half_h > 0 && isfinite(cam.tan_half_h));

    for (i = 0; i < 5; i++) {
        double px = num(s), py = num(s), u = num(s), v = num(s);
        dof_ray r, p;
        double xy[2];
        samples[4 * i] = px;
        samples[4 * i + 1] = py;
        samples[4 * i + 2] = u;
        samples[4 * i + 3] = v;
        dof_camera_lens_point(&cam, u, v, xy);
        FUZZ_CHECK(isfinite(xy[0]) && isfinite(xy[1]));
#ifdef FUZZ_VERBOSE
        fprintf(stderr, "lens point (%.17g, %.17g) radius %.17g shape %d\n", xy[0], xy[1],
                cam.lens_radius, (int)cam.lens.aperture);
#endif
        /* a square reaches sqrt 2 times the radius; a few subnormal steps of
         * slack for radii near 5e-324 */
        FUZZ_CHECK(hypot(xy[0], xy[1]) <=
                   cam.lens_radius * (1 + 1e-12) * sqrt(2.0) + 4 * 4.9406564584124654e-324);
        if (!isfinite(px) || !isfinite(py))
            continue;
        r = dof_camera_ray(&cam, px, py, u, v);
#ifdef FUZZ_VERBOSE
        fprintf(stderr, "camera eye <%.17g, %.17g, %.17g> look <%.17g, %.17g, %.17g> up <%.17g, "
                "%.17g, %.17g> %d x %d hand %d\nray px=%.17g py=%.17g u=%.17g v=%.17g: o <%.17g, "
                "%.17g, %.17g> d <%.17g, %.17g, %.17g>\n", d.eye.x, d.eye.y, d.eye.z,
                d.look_at.x, d.look_at.y, d.look_at.z, d.up.x, d.up.y, d.up.z, d.width,
                d.height, (int)d.handedness, px, py, u, v, r.origin.x, r.origin.y, r.origin.z,
                r.dir.x, r.dir.y, r.dir.z);
#endif
        FUZZ_CHECK(finite3(r.origin));
        FUZZ_CHECK(finite3(r.dir));
        FUZZ_CHECK(fabs(len3(r.dir) - 1) <= 1e-15);
        p = dof_camera_pinhole_ray(&cam, px, py);
        FUZZ_CHECK(finite3(p.dir) && fabs(len3(p.dir) - 1) <= 1e-15);
        FUZZ_CHECK(memcmp(&p.origin, &cam.eye, sizeof p.origin) == 0);
    }
    dof_camera_rays(&cam, 5, samples, rays);
    for (i = 0; i < 5; i++) {
        dof_ray r = dof_camera_ray(&cam, samples[4 * i], samples[4 * i + 1],
                                   samples[4 * i + 2], samples[4 * i + 3]);
        FUZZ_CHECK(memcmp(&r, &rays[i], sizeof r) == 0 ||
                   !isfinite(samples[4 * i]) || !isfinite(samples[4 * i + 1]));
    }
    {
        dof_vec3 q = vec(s);
        double px = NAN, py = NAN, depth = NAN;
        int ok = dof_camera_project(&cam, q, &px, &py, &depth);
#ifdef FUZZ_VERBOSE
        fprintf(stderr, "project <%.17g, %.17g, %.17g> from eye <%.17g, %.17g, %.17g>: %d "
                "%.17g %.17g %.17g\n", q.x, q.y, q.z, cam.eye.x, cam.eye.y, cam.eye.z, ok,
                px, py, depth);
#endif
        if (ok) {
            FUZZ_CHECK(finite3(q));
            FUZZ_CHECK(!isnan(px) && !isnan(py) && depth > 0);
        }
    }
}

static void check_hits(in *s)
{
    dof_ray r;
    dof_vec3 a, b;
    double rad, tmin, t = NAN;
    r.origin = vec(s);
    r.dir = vec(s);
    a = vec(s);
    b = vec(s);
    rad = num(s);
    tmin = num(s);
    if (byte(s) & 1) {
        /* a unit direction, as the tracer passes */
        double l = len3(r.dir);
        if (l > 0 && isfinite(l)) {
            r.dir.x /= l;
            r.dir.y /= l;
            r.dir.z /= l;
        }
    }
#ifdef FUZZ_VERBOSE
    fprintf(stderr, "ray o=<%.17g, %.17g, %.17g> d=<%.17g, %.17g, %.17g> a=<%.17g, %.17g, %.17g>\n"
            "b=<%.17g, %.17g, %.17g> rad=%.17g tmin=%.17g\n", r.origin.x, r.origin.y,
            r.origin.z, r.dir.x, r.dir.y, r.dir.z, a.x, a.y, a.z, b.x, b.y, b.z, rad, tmin);
#endif
    if (dof_hit_sphere(&r, a, rad, tmin, &t))
        FUZZ_CHECK(isfinite(t) && t > tmin);
    t = NAN;
    if (dof_hit_box(&r, a, b, tmin, &t))
        FUZZ_CHECK(isfinite(t) && t > tmin);
    t = NAN;
    if (dof_hit_plane(&r, a, rad, tmin, &t))
        FUZZ_CHECK(isfinite(t) && t > tmin);
}

/* The helpers for renderer authors, read after every other field so that
 * older inputs keep their meaning: a focal length from a field of view is
 * finite and positive and makes a valid lens; an axial depth is never NaN;
 * dof_focus_on leaves a finite positive focus or the desc untouched; the
 * stratified sampler stays in [0,1)^2. */
static void check_helpers(in *s)
{
    dof_lens l;
    dof_camera_desc d;
    double f, fov, depth, before;
    dof_vec3 eye = vec(s), at = vec(s), p = vec(s);
    uint64_t seed = bytes(s, 8);
    uint32_t idx = (uint32_t)bytes(s, 4), n = (uint32_t)bytes(s, 4), dim = (uint32_t)bytes(s, 1);
    double o[2];
    memset(&l, 0, sizeof l);
    l.film_width = num(s);
    l.film_height = num(s);
    l.f_number = num(s);
    l.focus_distance = num(s);
    l.fov_model = (dof_fov_model)(byte(s) % 3);
    fov = num(s);
    if (dof_focal_length_for_fov(&l, fov, (dof_fit)(byte(s) % 3), &f) == DOF_OK) {
        dof_lens r;
        FUZZ_CHECK(f > 0 && isfinite(f));
        l.focal_length = f;
        FUZZ_CHECK(dof_lens_resolve(&l, &r) == DOF_OK);
    }
    if (dof_axial_depth(eye, at, p, &depth) == DOF_OK)
        FUZZ_CHECK(!isnan(depth));
    memset(&d, 0, sizeof d);
    d.eye = eye;
    d.look_at = at;
    d.lens.focus_distance = before = 1.5;
    if (dof_focus_on(&d, p) == DOF_OK)
        FUZZ_CHECK(d.lens.focus_distance > 0 && isfinite(d.lens.focus_distance));
    else
        FUZZ_CHECK(d.lens.focus_distance == before);
    if (byte(s) & 1)
        n %= 300;   /* small counts: the common case */
    dof_sample_stratified(seed, idx % 97, idx / 97, idx, n, dim, o);
    FUZZ_CHECK(o[0] >= 0 && o[0] < 1 && o[1] >= 0 && o[1] < 1);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    in s;
    s.p = data;
    s.n = size;
    check_camera(&s);
    check_warps(&s);
    check_samplers(&s);
    check_hits(&s);
    check_helpers(&s);
    return 0;
}
