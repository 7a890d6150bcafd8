/* Camera: focal-plane targeting, conventions, projection and extremes. */
#include "check.h"
#include "dof.h"
#include "../libdof/src/camera/camera_internal.h"   /* the staged loop's two builds */

#include <math.h>
#include <string.h>

static double dot3(dof_vec3 a, dof_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static dof_vec3 sub3(dof_vec3 a, dof_vec3 b)
{
    dof_vec3 r = {a.x - b.x, a.y - b.y, a.z - b.z};
    return r;
}
static dof_vec3 axpy(dof_vec3 o, double t, dof_vec3 d)
{
    dof_vec3 r = {o.x + t * d.x, o.y + t * d.y, o.z + t * d.z};
    return r;
}
static double len3(dof_vec3 a) { return sqrt(dot3(a, a)); }

static dof_camera make_cam(dof_lens lens, int w, int h, dof_vec3 eye,
                           dof_vec3 at)
{
    dof_camera cam;
    dof_camera_desc d = {0};
    d.lens = lens;
    d.width = w;
    d.height = h;
    d.eye = eye;
    d.look_at = at;
    CHECK_INT(dof_camera_init(&cam, &d), DOF_OK);
    return cam;
}

static dof_lens lens_of(double f, double n, double focus, dof_aperture_shape s)
{
    dof_lens l = {0};
    l.focal_length = f;
    l.f_number = n;
    l.focus_distance = focus;
    l.aperture = s;
    l.blades = s == DOF_APERTURE_POLYGON ? 7 : 0;
    l.rotation = s == DOF_APERTURE_POLYGON ? 0.3 : 0;
    return l;
}

/* A tiny deterministic generator for test inputs (not the library's). */
static double rnd(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * 0x1.0p-53;
}

static void every_lens_ray_passes_through_its_focal_plane_point(void)
{
    static const double focus[] = {0.25, 0.5, 0.9, 1.0, 22.75, 1e4};
    static const double fnum[] = {0.025, 1.4, 3.5, 22};
    dof_vec3 eye = {1.5, -2.0, 3.0}, at = {2.0, -1.5, 9.0};
    unsigned long long seed = 1;
    double worst = 0;
    int s, i, j, k;
    for (s = 0; s < 3; s++)
        for (i = 0; i < 6; i++)
            for (j = 0; j < 4; j++) {
                dof_camera cam = make_cam(lens_of(0.05, fnum[j], focus[i],
                                                  (dof_aperture_shape)s),
                                          640, 480, eye, at);
                for (k = 0; k < 2000; k++) {
                    double px = rnd(&seed) * 640, py = rnd(&seed) * 480;
                    dof_ray pin = dof_camera_pinhole_ray(&cam, px, py);
                    dof_ray r = dof_camera_ray(&cam, px, py, rnd(&seed), rnd(&seed));
                    /* pinhole ray meets the plane of focus at axial F */
                    dof_vec3 p = axpy(pin.origin, cam.focus / dot3(pin.dir, cam.forward),
                                      pin.dir);
                    /* the lens ray, from its (axial ~0) origin to axial F */
                    double t = (cam.focus - dot3(sub3(r.origin, cam.eye), cam.forward)) /
                               dot3(r.dir, cam.forward);
                    dof_vec3 q = axpy(r.origin, t, r.dir);
                    double e = len3(sub3(q, p)) / len3(sub3(p, cam.eye));
                    if (e > worst)
                        worst = e;
                }
            }
    CHECK(worst <= 1e-12);
}

static void at_infinite_focus_lens_rays_are_parallel_to_the_pinhole_ray(void)
{
    dof_vec3 eye = {0, 0, 0}, at = {0, 0, 1};
    dof_camera cam = make_cam(lens_of(0.05, 0.025, INFINITY, DOF_APERTURE_DISK),
                              320, 240, eye, at);
    unsigned long long seed = 7;
    int k;
    CHECK(cam.inv_focus == 0 && isinf(cam.focus));
    for (k = 0; k < 1000; k++) {
        double px = rnd(&seed) * 320, py = rnd(&seed) * 240;
        dof_ray pin = dof_camera_pinhole_ray(&cam, px, py);
        dof_ray r = dof_camera_ray(&cam, px, py, rnd(&seed), rnd(&seed));
        CHECK(len3(sub3(r.dir, pin.dir)) <= 4e-16);
        CHECK(len3(sub3(r.origin, cam.eye)) > 0 || k == 0);
    }
}

static void directions_are_finite_and_unit_at_the_extremes(void)
{
    /* focus at infinity, pinhole, f/0.025 (a 2 m lens), 1 mm and 1600 mm
     * lenses, focus just past f, images 1x1 and 65536x65536 */
    static const double f[] = {0.001, 0.05, 1.6};
    static const double n[] = {0, 0.025, 1.0, 1000, INFINITY};
    static const double focus[] = {INFINITY, 1e7, 22.75, 0.0500001, 1e-3};
    static const int size[] = {1, 3, 640, 65536};
    dof_vec3 eye = {1e6, -1e6, 1e6}, at = {1e6 + 1, -1e6, 1e6 + 2};
    unsigned long long seed = 3;
    size_t a, b, c, d;
    int k, bad = 0;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 5; b++)
            for (c = 0; c < 5; c++)
                for (d = 0; d < 4; d++) {
                    dof_camera cam = make_cam(lens_of(f[a], n[b], focus[c],
                                                      (dof_aperture_shape)(d % 3)),
                                              size[d], size[3 - d], eye, at);
                    for (k = 0; k < 200; k++) {
                        double px = rnd(&seed) * size[d], py = rnd(&seed) * size[3 - d];
                        dof_ray r = dof_camera_ray(&cam, px, py, rnd(&seed), rnd(&seed));
                        double l = len3(r.dir);
                        if (!(fabs(l - 1) <= 4e-16) || !isfinite(r.origin.x) ||
                            !isfinite(r.origin.y) || !isfinite(r.origin.z))
                            bad++;
                    }
                }
    CHECK_INT(bad, 0);
}

static void lens_origins_lie_inside_the_aperture_shape(void)
{
    dof_vec3 eye = {0, 1, -3}, at = {0.3, 1.2, 0};
    unsigned long long seed = 11;
    int s, k;
    for (s = 0; s < 3; s++) {
        dof_lens l = lens_of(0.05, 1.4, 2.0, (dof_aperture_shape)s);
        dof_camera cam;
        double r;
        l.rotation = 0.4;
        cam = make_cam(l, 64, 48, eye, at);
        r = cam.lens_radius;
        CHECK_REL(r, 0.5 * 0.05 / 1.4, 1e-15);
        for (k = 0; k < 5000; k++) {
            dof_ray ray = dof_camera_ray(&cam, rnd(&seed) * 64, rnd(&seed) * 48,
                                         rnd(&seed), rnd(&seed));
            dof_vec3 o = sub3(ray.origin, cam.eye);
            double x = dot3(o, cam.right) / r, y = dot3(o, cam.up) / r;
            double z = dot3(o, cam.forward) / r;
            CHECK(fabs(z) <= 1e-12);
            if (s == DOF_APERTURE_DISK) {
                CHECK(x * x + y * y <= 1 + 1e-12);
            } else if (s == DOF_APERTURE_SQUARE) {
                double c = cos(0.4), sn = sin(0.4);
                double xr = c * x + sn * y, yr = -sn * x + c * y;   /* unrotate */
                CHECK(fabs(xr) <= 1 + 1e-12 && fabs(yr) <= 1 + 1e-12);
            } else {
                int e;
                for (e = 0; e < 7; e++) {
                    /* inside every edge: distance to centre along the edge
                     * normal <= the apothem cos(pi/7) */
                    double mid = 0.4 + (2 * e + 1) * 3.14159265358979323846 / 7;
                    CHECK(x * cos(mid) + y * sin(mid) <= cos(3.14159265358979323846 / 7) + 1e-12);
                }
            }
        }
    }
}

/* Second moments of the ray origins about the eye, from the camera's own
 * rays (single and batch), against the aperture's: a disk of diameter
 * A = f/N has E[r^2] = A^2/8, a square of side A has E[x^2] = E[y^2] =
 * A^2/12 whatever its rotation, a regular n-gon of circumradius R = A/2 has
 * E[r^2] = R^2 (2 + cos(2 pi/n)) / 6 (a fan of n triangles with a vertex at
 * the centre).  A regular grid of lens samples keeps the sampling error far
 * below the 0.5 % bound, so a lens scaled by even 1 % fails.  The extent
 * must be reached too: the farthest origin within 1 % of the aperture's
 * rim (tip, corner, or the disk's edge). */
static void lens_origins_have_the_aperture_moments_and_reach(void)
{
    enum { G = 128, N = G * G };
    static double smp[4 * N];
    static dof_ray batch[N];
    const double pi = 3.14159265358979323846;
    dof_vec3 eye = {0.2, 1.5, -2}, at = {0.4, 1.0, 3};
    unsigned long long seed = 5;
    static const struct { dof_aperture_shape shape; int blades; double rot; } cases[] = {
        {DOF_APERTURE_DISK, 0, 0}, {DOF_APERTURE_SQUARE, 0, 0}, {DOF_APERTURE_SQUARE, 0, 0.4},
        {DOF_APERTURE_POLYGON, 3, 0.1}, {DOF_APERTURE_POLYGON, 5, 0}, {DOF_APERTURE_POLYGON, 7, 0.3},
    };
    size_t c;
    int k, batch_path;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (batch_path = 0; batch_path < 2; batch_path++) {
            dof_lens l = lens_of(0.05, 1.4, 2.0, cases[c].shape);
            dof_camera cam;
            double a = 0.05 / 1.4, sx = 0, sy = 0, sr = 0, reach = 0, want_r2, want_reach;
            l.blades = cases[c].blades;
            l.rotation = cases[c].rot;
            cam = make_cam(l, 64, 48, eye, at);
            for (k = 0; k < N; k++) {
                smp[4 * k] = rnd(&seed) * 64;
                smp[4 * k + 1] = rnd(&seed) * 48;
                smp[4 * k + 2] = (k % G + 0.5) / G;
                smp[4 * k + 3] = (k / G + 0.5) / G;
            }
            if (batch_path)
                dof_camera_rays(&cam, N, smp, batch);
            for (k = 0; k < N; k++) {
                dof_ray r = batch_path ? batch[k]
                                       : dof_camera_ray(&cam, smp[4 * k], smp[4 * k + 1],
                                                        smp[4 * k + 2], smp[4 * k + 3]);
                dof_vec3 o = sub3(r.origin, eye);
                double x = dot3(o, cam.right), y = dot3(o, cam.up);
                sx += x * x;
                sy += y * y;
                sr += x * x + y * y;
                if (x * x + y * y > reach)
                    reach = x * x + y * y;
            }
            sx /= N;
            sy /= N;
            sr /= N;
            reach = sqrt(reach);
            if (cases[c].shape == DOF_APERTURE_DISK) {
                want_r2 = a * a / 8;
                want_reach = a / 2;
            } else if (cases[c].shape == DOF_APERTURE_SQUARE) {
                want_r2 = a * a / 6;
                want_reach = a / sqrt(2.0);   /* the corners */
                CHECK_REL(sx, a * a / 12, 5e-3);
                CHECK_REL(sy, a * a / 12, 5e-3);
            } else {
                want_r2 = a * a / 4 * (2 + cos(2 * pi / cases[c].blades)) / 6;
                want_reach = a / 2;            /* the blade tips */
            }
            CHECK_REL(sr, want_r2, 5e-3);
            CHECK(reach <= want_reach * (1 + 1e-12) && reach >= want_reach * 0.99);
        }
}

static void povray_convention_x_right_y_up_looking_along_z(void)
{
    dof_vec3 eye = {0, 0, 0}, at = {0, 0, 1};
    dof_camera cam = make_cam(lens_of(0.05, 0, 0, DOF_APERTURE_DISK), 640, 480, eye, at);
    dof_ray r = dof_camera_pinhole_ray(&cam, 640, 0);   /* top-right corner */
    CHECK(r.dir.x > 0 && r.dir.y > 0 && r.dir.z > 0);
    CHECK(cam.right.x == 1 && cam.up.y == 1 && cam.forward.z == 1);
    /* right-handed: looking along -z with up +y, +x is still on the right */
    {
        dof_camera c2;
        dof_camera_desc d = {0};
        d.lens = lens_of(0.05, 0, 0, DOF_APERTURE_DISK);
        d.width = 640;
        d.height = 480;
        d.look_at.z = -1;
        d.handedness = DOF_RIGHT_HANDED;
        CHECK_INT(dof_camera_init(&c2, &d), DOF_OK);
        CHECK_NEAR(c2.right.x, 1, 1e-15);
        CHECK_NEAR(c2.up.y, 1, 1e-15);
    }
}

static void pixel_rays_match_povray_primary_rays(void)
{
    /* POV-Ray: dir = D + x0 R + y0 U, x0 = (i+0.5)/W - 0.5,
     * y0 = 0.5 - (j+0.5)/H, |R| = W/H, |U| = 1, |D| = |R| / (2 tan(hfov/2)),
     * hfov = 2 atan(tan(vfov/2) W / H). */
    dof_vec3 eye = {0, 0, 0}, at = {0, 0, 1};
    dof_camera cam = make_cam(lens_of(0.05, 0, 0, DOF_APERTURE_DISK), 64, 48, eye, at);
    double vfov = 2 * atan(0.024 / 0.1), hfov = 2 * atan(tan(vfov / 2) * 64 / 48.0);
    double rl = 64 / 48.0, dl = rl / (2 * tan(hfov / 2));
    int i, j;
    for (j = 0; j < 48; j += 7)
        for (i = 0; i < 64; i += 5) {
            double x0 = (i + 0.5) / 64 - 0.5, y0 = 0.5 - (j + 0.5) / 48;
            dof_vec3 p = {x0 * rl, y0, dl};
            double l = len3(p);
            dof_ray r = dof_camera_pinhole_ray(&cam, i + 0.5, j + 0.5);
            CHECK_NEAR(r.dir.x, p.x / l, 1e-15);
            CHECK_NEAR(r.dir.y, p.y / l, 1e-15);
            CHECK_NEAR(r.dir.z, p.z / l, 1e-15);
        }
}

static void project_inverts_the_pinhole_ray(void)
{
    dof_vec3 eye = {3, 4, 5}, at = {-1, 2, 30};
    dof_camera cam = make_cam(lens_of(0.035, 2, 5, DOF_APERTURE_DISK), 800, 600, eye, at);
    unsigned long long seed = 5;
    int k;
    for (k = 0; k < 1000; k++) {
        double px = rnd(&seed) * 800, py = rnd(&seed) * 600, qx = 0, qy = 0, z = 0;
        dof_ray r = dof_camera_pinhole_ray(&cam, px, py);
        double t = 0.1 + 100 * rnd(&seed);
        CHECK(dof_camera_project(&cam, axpy(r.origin, t, r.dir), &qx, &qy, &z));
        CHECK_NEAR(qx, px, 1e-9);
        CHECK_NEAR(qy, py, 1e-9);
        CHECK_NEAR(z, t * dot3(r.dir, cam.forward), 1e-12 * t);
    }
    CHECK(!dof_camera_project(&cam, axpy(eye, -1, cam.forward), NULL, NULL, NULL));
    CHECK(!dof_camera_project(&cam, eye, NULL, NULL, NULL));
}

/* The blur of an on-axis point, traced: rays from the rim of the lens
 * through a point at depth d cross the plane of focus on a circle whose
 * pinhole image has the predicted CoC as its diameter. */
static void traced_blur_of_a_point_matches_coc_px(void)
{
    static const double depth[] = {0.3, 0.45, 0.8, 3.0, 1e3};
    dof_vec3 eye = {0, 0, 0}, at = {0, 0, 1};
    int m;
    size_t i;
    for (m = 0; m < 2; m++)
        for (i = 0; i < 5; i++) {
            dof_lens l = lens_of(0.05, 1.4, 0.6, DOF_APERTURE_DISK);
            dof_camera cam;
            dof_vec3 p = {0, 0, depth[i]}, rim, q;
            double px, py, cx, cy, t;
            l.fov_model = m ? DOF_FOV_BREATHING : DOF_FOV_FIXED;
            cam = make_cam(l, 640, 480, eye, at);
            rim.x = cam.lens_radius;
            rim.y = rim.z = 0;
            /* from the rim through p, on to the plane of focus */
            t = cam.focus / depth[i];
            q = axpy(rim, t, sub3(p, rim));
            CHECK(dof_camera_project(&cam, q, &px, &py, NULL));
            CHECK(dof_camera_project(&cam, p, &cx, &cy, NULL));
            CHECK_NEAR(2 * fabs(px - cx), dof_coc_px(&cam.lens, depth[i], 640, 480),
                       1e-9);
            (void)py;
        }
}

static void batch_rays_equal_single_rays_bit_for_bit(void)
{
    static double smp[4 * 333], lens[2 * 333];
    static dof_ray batch[333], batch2[333];
    dof_vec3 eye = {0.5, 1, -2}, at = {0, 1.1, 3};
    unsigned long long seed = 21;
    int s, k, f;
    static const double focus[] = {0.4, 3.0, INFINITY};
    /* disk, square, polygon; then a turned square and a pinhole, which
     * take the call-per-ray path */
    for (s = 0; s < 5; s++)
        for (f = 0; f < 3; f++) {
            dof_lens l = lens_of(0.05, s == 4 ? INFINITY : 1.8, focus[f],
                                 (dof_aperture_shape)(s == 3 ? 1 : s == 4 ? 0 : s));
            dof_camera cam;
            if (s == 3)
                l.rotation = 0.3;
            cam = make_cam(l, 320, 200, eye, at);
            for (k = 0; k < 333; k++) {
                smp[4 * k] = rnd(&seed) * 320;
                smp[4 * k + 1] = rnd(&seed) * 200;
                smp[4 * k + 2] = rnd(&seed);
                smp[4 * k + 3] = k % 50 == 0 ? 1.5 : rnd(&seed);   /* out of range too */
            }
            dof_camera_rays(&cam, 333, smp, batch);
            /* with the lens points: the same rays, and each lens point
             * dof_camera_lens_point's */
            dof_camera_rays_lens(&cam, 333, smp, batch2, lens);
            for (k = 0; k < 333; k++) {
                dof_ray r = dof_camera_ray(&cam, smp[4 * k], smp[4 * k + 1], smp[4 * k + 2],
                                           smp[4 * k + 3]);
                double lp[2];
                dof_camera_lens_point(&cam, smp[4 * k + 2], smp[4 * k + 3], lp);
                CHECK(memcmp(&r, &batch[k], sizeof r) == 0);
                CHECK(memcmp(&r, &batch2[k], sizeof r) == 0);
                CHECK(memcmp(lp, lens + 2 * k, sizeof lp) == 0);
            }
        }
}

/* dof_camera_rays picks its staged loop's build by the processor (AVX2 or
 * the SSE2 baseline on x86-64): both builds, and the single-ray call, must
 * give the same bits, or images would depend on the machine.  Samples
 * include the lens centre, both ends of [0,1), -0, NaN and out-of-range
 * values; cameras include infinite focus and an eye far from the origin. */
static void staged_builds_give_the_same_bits(void)
{
    enum { N = 4099 };
    static double smp[4 * N];
    static dof_ray gen[N], fast[N], gen2[N];
    static double lgen[2 * N], lfast[2 * N];
    static const double odd[] = {0.0, 0.5, 1.0, -0.0, -1e-300, 1.5, 0.25, 0.75, NAN,
                                 DOF_ONE_MINUS_ULP, 4.9e-324, 0.5 + 1e-16};
    unsigned long long seed = 77;
    static const double focus[] = {0.06, 2.0, INFINITY};
    dof_vec3 eyes[2] = {{0.5, 1, -2}, {1e6, -3e5, 2e6}};
    int s, f, e, k, compared = 0;
    for (s = 0; s < 2; s++)   /* disk, square: the staged apertures */
        for (f = 0; f < 3; f++)
            for (e = 0; e < 2; e++) {
                dof_vec3 at = {eyes[e].x + 0.1, eyes[e].y + 0.2, eyes[e].z + 3};
                dof_camera cam = make_cam(lens_of(0.05, s ? 0.025 : 1.4, focus[f],
                                                  (dof_aperture_shape)s),
                                          640, 480, eyes[e], at);
                for (k = 0; k < N; k++) {
                    int o = (int)(sizeof odd / sizeof odd[0]);
                    smp[4 * k] = rnd(&seed) * 640;
                    smp[4 * k + 1] = rnd(&seed) * 480;
                    smp[4 * k + 2] = k % 7 == 0 ? odd[(k / 7) % o] : rnd(&seed);
                    smp[4 * k + 3] = k % 5 == 0 ? odd[(k / 5) % o] : rnd(&seed);
                }
                /* the rays alone, then with the lens points */
                dof__camera_rays_staged_generic(&cam, N, smp, gen, NULL);
#if DOF__AVX2_DISPATCH
                if (dof__cpu_has_avx2())
                    dof__camera_rays_staged_avx2(&cam, N, smp, fast, lfast);
                else
#endif
                    dof__camera_rays_staged_generic(&cam, N, smp, fast, lfast);
                dof__camera_rays_staged_generic(&cam, N, smp, gen2, lgen);
                for (k = 0; k < N; k++) {
                    dof_ray r = dof_camera_ray(&cam, smp[4 * k], smp[4 * k + 1],
                                               smp[4 * k + 2], smp[4 * k + 3]);
                    double lp[2];
                    dof_camera_lens_point(&cam, smp[4 * k + 2], smp[4 * k + 3], lp);
                    CHECK(memcmp(&r, &gen[k], sizeof r) == 0);
                    CHECK(memcmp(&fast[k], &gen[k], sizeof r) == 0);
                    CHECK(memcmp(&gen2[k], &gen[k], sizeof r) == 0);
                    CHECK(memcmp(lp, lgen + 2 * k, sizeof lp) == 0);
                    CHECK(memcmp(lp, lfast + 2 * k, sizeof lp) == 0);
                    CHECK(isfinite(gen[k].dir.x + gen[k].dir.y + gen[k].dir.z));
                    compared++;
                }
            }
    CHECK(compared == 12 * N);
}

/* dof_camera_margin: the same rays, shifted by the margin, for every
 * aperture, both fits and a turned camera; the same blur in pixels and the
 * same projection; bad arguments refused. */
static void a_margin_keeps_the_rays_and_the_blur(void)
{
    static const dof_aperture_shape shapes[] = {DOF_APERTURE_DISK, DOF_APERTURE_SQUARE,
                                                 DOF_APERTURE_POLYGON};
    unsigned long long st = 7;
    double worst = 0;
    int s, fit, k;
    for (s = 0; s < 3; s++)
        for (fit = 0; fit < 2; fit++) {
            dof_lens l = lens_of(0.05, 2.0, 1.7, shapes[s]);
            dof_camera cam, ext;
            dof_vec3 eye = {0.3, -0.2, 0.1}, at = {1.1, 0.4, 2.9};
            const int m = 13;
            l.fit = fit ? DOF_FIT_HORIZONTAL : DOF_FIT_VERTICAL;
            cam = make_cam(l, 96, 64, eye, at);
            CHECK_INT(dof_camera_margin(&cam, m, &ext), DOF_OK);
            CHECK_INT(ext.width, 96 + 2 * m);
            CHECK_INT(ext.height, 64 + 2 * m);
            for (k = 0; k < 200; k++) {
                double px = rnd(&st) * 140 - 20, py = rnd(&st) * 100 - 20, u = rnd(&st), v = rnd(&st);
                dof_ray a = dof_camera_ray(&cam, px, py, u, v), b = dof_camera_ray(&ext, px + m, py + m, u, v);
                double d = len3(sub3(a.dir, b.dir)) + len3(sub3(a.origin, b.origin));
                worst = d > worst ? d : worst;
            }
            {
                /* the same blur in pixels, and a point projects m px over */
                double c0 = dof_coc_px(&cam.lens, 0.6, cam.width, cam.height);
                double c1 = dof_coc_px(&ext.lens, 0.6, ext.width, ext.height);
                double x0 = NAN, y0 = NAN, x1 = NAN, y1 = NAN;
                dof_vec3 q = {0.9, 0.5, 2.0};
                CHECK_REL(c1, c0, 1e-12);
                CHECK(dof_camera_project(&cam, q, &x0, &y0, NULL) && dof_camera_project(&ext, q, &x1, &y1, NULL));
                CHECK_NEAR(x1, x0 + m, 1e-9);
                CHECK_NEAR(y1, y0 + m, 1e-9);
            }
            {
                dof_camera same;
                CHECK_INT(dof_camera_margin(&cam, 0, &same), DOF_OK);
                CHECK(memcmp(&same, &cam, sizeof cam) == 0);
                CHECK_INT(dof_camera_margin(&cam, -1, &same), DOF_ERR_OUT_OF_RANGE);
                CHECK_INT(dof_camera_margin(&cam, DOF_MAX_IMAGE_SIDE, &same), DOF_ERR_IMAGE_SIZE);
                CHECK_INT(dof_camera_margin(NULL, 1, &same), DOF_ERR_NULL);
                CHECK_INT(dof_camera_margin(&cam, 1, NULL), DOF_ERR_NULL);
            }
        }
    CHECK(worst <= 1e-13);
}

void suite_camera(void)
{
    CHECK_CASES(T(every_lens_ray_passes_through_its_focal_plane_point),
                T(at_infinite_focus_lens_rays_are_parallel_to_the_pinhole_ray),
                T(directions_are_finite_and_unit_at_the_extremes),
                T(lens_origins_lie_inside_the_aperture_shape),
                T(lens_origins_have_the_aperture_moments_and_reach),
                T(povray_convention_x_right_y_up_looking_along_z),
                T(pixel_rays_match_povray_primary_rays),
                T(project_inverts_the_pinhole_ray),
                T(traced_blur_of_a_point_matches_coc_px),
                T(batch_rays_equal_single_rays_bit_for_bit),
                T(staged_builds_give_the_same_bits),
                T(a_margin_keeps_the_rays_and_the_blur));
    RUN_SUITE("camera");
}
