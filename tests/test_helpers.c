/* The helpers for renderer authors (focal length for a field of view, axial
 * depth, focusing on a point, the stratified sampler for any count, the
 * float ray), and the camera's scale-freedom: a scene in metres and the
 * same scene in millimetres give the same image. */
#include "check.h"
#include "dof.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* Upper 0.1 % point of chi-square with k degrees of freedom (Wilson and
 * Hilferty's approximation, good to a fraction of a percent from k = 10). */
static double chi_limit(int k)
{
    double z = 3.0902, a = 2.0 / (9.0 * k);
    return k * pow(1 - a + z * sqrt(a), 3);
}

static void focal_length_for_fov_gives_the_write_ups_lens(void)
{
    /* 50 mm on 24 mm film is 26.9915 degrees vertical (README, "The seed's
     * 29.9915") */
    dof_lens l;
    double f;
    memset(&l, 0, sizeof l);
    CHECK_INT(dof_focal_length_for_fov(&l, 26.9915 * PI / 180, DOF_FIT_VERTICAL, &f), DOF_OK);
    CHECK_NEAR(f, 0.050, 5e-7);   /* four decimals of a degree: 2e-6 relative */
    l.focal_length = 0.050;
    CHECK_INT(dof_focal_length_for_fov(&l, dof_vfov(&l), DOF_FIT_VERTICAL, &f), DOF_OK);
    CHECK_REL(f, 0.050, 1e-15);
    /* 36 mm across: the same lens by its horizontal field */
    CHECK_INT(dof_focal_length_for_fov(&l, dof_hfov(&l), DOF_FIT_HORIZONTAL, &f), DOF_OK);
    CHECK_REL(f, 0.050, 1e-15);
}

static void focal_length_for_fov_inverts_the_fov(void)
{
    /* Both models, both axes, focus from close to infinity, film in metres
     * and in millimetres: the lens built with the result has that field of
     * view to a few roundings (tan, atan and two divisions). */
    static const double focus[] = {0, 0.3, 2, 1e4};
    static const double film[][2] = {{0, 0}, {36, 24}, {0.0236, 0.0157}};
    int m, a, fi, fm, deg;
    for (m = 0; m < 2; m++)
        for (a = 0; a < 2; a++)
            for (fi = 0; fi < 4; fi++)
                for (fm = 0; fm < 3; fm++)
                    for (deg = 1; deg < 180; deg += 7) {
                        dof_lens l;
                        double f, fov = deg * PI / 180, got;
                        memset(&l, 0, sizeof l);
                        l.fov_model = (dof_fov_model)m;
                        l.focus_distance = focus[fi] * (fm == 1 ? 1000 : 1);
                        l.film_width = film[fm][0];
                        l.film_height = film[fm][1];
                        CHECK_INT(dof_focal_length_for_fov(&l, fov, (dof_fit)a, &f), DOF_OK);
                        l.focal_length = f;
                        got = a == DOF_FIT_VERTICAL ? dof_vfov(&l) : dof_hfov(&l);
                        CHECK_REL(got, fov, 1e-14);
                    }
}

static void focal_length_for_fov_frames_the_image(void)
{
    /* With the axis the lens's fit, the image has that field of view along
     * that axis whatever its aspect ratio. */
    dof_lens l;
    double f, hf, vf;
    memset(&l, 0, sizeof l);
    CHECK_INT(dof_focal_length_for_fov(&l, 40 * PI / 180, DOF_FIT_VERTICAL, &f), DOF_OK);
    l.focal_length = f;
    CHECK_INT(dof_image_fov(&l, 1000, 300, &hf, &vf), DOF_OK);
    CHECK_REL(vf, 40 * PI / 180, 1e-14);
    l.fit = DOF_FIT_HORIZONTAL;
    CHECK_INT(dof_focal_length_for_fov(&l, 75 * PI / 180, DOF_FIT_HORIZONTAL, &f), DOF_OK);
    l.focal_length = f;
    CHECK_INT(dof_image_fov(&l, 300, 1000, &hf, &vf), DOF_OK);
    CHECK_REL(hf, 75 * PI / 180, 1e-14);
}

static void focal_length_for_fov_rejects_bad_input(void)
{
    dof_lens l;
    double f = 7;
    memset(&l, 0, sizeof l);
    CHECK_INT(dof_focal_length_for_fov(&l, 0, DOF_FIT_VERTICAL, &f), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_focal_length_for_fov(&l, PI, DOF_FIT_VERTICAL, &f), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_focal_length_for_fov(&l, -1, DOF_FIT_VERTICAL, &f), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_focal_length_for_fov(&l, NAN, DOF_FIT_VERTICAL, &f), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_focal_length_for_fov(&l, 1, (dof_fit)2, &f), DOF_ERR_FIT);
    CHECK_INT(dof_focal_length_for_fov(NULL, 1, DOF_FIT_VERTICAL, &f), DOF_ERR_NULL);
    CHECK_INT(dof_focal_length_for_fov(&l, 1, DOF_FIT_VERTICAL, NULL), DOF_ERR_NULL);
    l.film_height = -1;
    CHECK_INT(dof_focal_length_for_fov(&l, 1, DOF_FIT_VERTICAL, &f), DOF_ERR_FILM);
    l.film_height = 0;
    l.f_number = -2;   /* the rest of the lens is checked as any lens is */
    CHECK_INT(dof_focal_length_for_fov(&l, 1, DOF_FIT_VERTICAL, &f), DOF_ERR_F_NUMBER);
    CHECK(f == 7);     /* untouched on error */
}

/* A deterministic point in [-s, s]^3. */
static dof_vec3 point(int i, double s)
{
    dof_vec3 p;
    p.x = s * sin(1.3 * i + 0.2);
    p.y = s * sin(2.9 * i + 1.1);
    p.z = s * sin(0.7 * i + 2.3);
    return p;
}

static void axial_depth_is_the_projected_depth(void)
{
    int i, h;
    for (h = 0; h < 2; h++)
        for (i = 0; i < 2000; i++) {
            dof_camera cam;
            dof_camera_desc d;
            double depth, px, py, z;
            memset(&d, 0, sizeof d);
            d.lens.focal_length = 0.035;
            d.width = 64;
            d.height = 48;
            d.handedness = (dof_handedness)h;
            d.eye = point(i, 5);
            d.look_at = point(i + 7919, 5);
            if (dof_camera_init(&cam, &d) != DOF_OK)
                continue;   /* up parallel to the view: another case */
            CHECK_INT(dof_axial_depth(d.eye, d.look_at, point(3 * i + 1, 20), &depth), DOF_OK);
            if (dof_camera_project(&cam, point(3 * i + 1, 20), &px, &py, &z))
                CHECK(z == depth);   /* bit for bit */
            else
                CHECK(depth <= 0);
        }
}

static void axial_depth_rejects_bad_input(void)
{
    dof_vec3 o = {0, 0, 0}, z = {0, 0, 1}, bad = {0, NAN, 0}, big = {-1e308, 0, 0};
    dof_vec3 far = {1e308, 0, 0};
    double d = 3;
    CHECK_INT(dof_axial_depth(o, z, z, NULL), DOF_ERR_NULL);
    CHECK_INT(dof_axial_depth(o, o, z, &d), DOF_ERR_EYE_AT_LOOK_AT);
    CHECK_INT(dof_axial_depth(bad, z, z, &d), DOF_ERR_VECTOR);
    CHECK_INT(dof_axial_depth(o, z, bad, &d), DOF_ERR_VECTOR);
    CHECK_INT(dof_axial_depth(big, far, z, &d), DOF_ERR_VECTOR);   /* look_at - eye overflows */
    CHECK(d == 3);
    CHECK_INT(dof_axial_depth(o, z, point(5, 1), &d), DOF_OK);
    CHECK(d == point(5, 1).z);
    {
        /* point - eye overflows, the depth does not: rescaled exactly */
        dof_vec3 e = {-1e308, 0, 0}, at = {-1e308, 0, 1}, p = {1e308, 0, 5};
        CHECK_INT(dof_axial_depth(e, at, p, &d), DOF_OK);
        CHECK(d == 5);
        p.z = 1.5e308;   /* and where the depth itself is past DBL_MAX */
        p.x = 0;
        e.z = -1.5e308;
        at.z = 0;
        at.x = e.x = 0;
        CHECK_INT(dof_axial_depth(e, at, p, &d), DOF_OK);
        CHECK(d == INFINITY);
    }
}

static void focus_on_makes_the_point_sharp(void)
{
    /* Every lens ray through the point's image position passes through the
     * point: distance from the point to the ray's line at most 1e-12 of the
     * point's distance (measured ~1e-16), at each aperture shape. */
    int i, s, a;
    for (a = 0; a < 3; a++)
        for (i = 0; i < 200; i++) {
            dof_camera cam;
            dof_camera_desc d;
            dof_vec3 p = point(i, 3);
            double px, py, z;
            memset(&d, 0, sizeof d);
            d.lens.focal_length = 0.085;
            d.lens.f_number = 1.4;
            d.lens.aperture = (dof_aperture_shape)a;
            d.lens.blades = 7;
            d.width = 300;
            d.height = 200;
            d.eye.x = 10;
            d.look_at = p;
            d.look_at.y += 0.5;   /* the point off the view axis */
            d.look_at.z += 0.5;
            d.handedness = DOF_RIGHT_HANDED;
            CHECK_INT(dof_focus_on(&d, p), DOF_OK);
            CHECK_INT(dof_camera_init(&cam, &d), DOF_OK);
            CHECK(dof_coc_px(&cam.lens, d.lens.focus_distance, 300, 200) == 0);
            CHECK(dof_camera_project(&cam, p, &px, &py, &z));
            for (s = 0; s < 16; s++) {
                dof_ray r = dof_camera_ray(&cam, px, py, (s % 4 + 0.5) / 4, (s / 4 + 0.5) / 4);
                double qx = p.x - r.origin.x, qy = p.y - r.origin.y, qz = p.z - r.origin.z;
                double t = qx * r.dir.x + qy * r.dir.y + qz * r.dir.z;
                double ex = qx - t * r.dir.x, ey = qy - t * r.dir.y, ez = qz - t * r.dir.z;
                CHECK(sqrt(ex * ex + ey * ey + ez * ez) <= 1e-12 * (10 + t));
            }
        }
}

static void focus_on_rejects_points_behind(void)
{
    dof_camera_desc d;
    dof_vec3 behind = {0, 0, -1}, at = {0, 0, 0}, side = {1, 0, 0};
    memset(&d, 0, sizeof d);
    d.lens.focal_length = 0.05;
    d.lens.focus_distance = 2;
    d.look_at.z = 1;
    CHECK_INT(dof_focus_on(&d, behind), DOF_ERR_DEPTH);
    CHECK_INT(dof_focus_on(&d, at), DOF_ERR_DEPTH);
    CHECK_INT(dof_focus_on(&d, side), DOF_ERR_DEPTH);   /* in the eye's plane */
    CHECK_INT(dof_focus_on(NULL, side), DOF_ERR_NULL);
    CHECK(d.lens.focus_distance == 2);
}

static void stratified_equals_jittered_at_squares(void)
{
    uint32_t k, i, x, dim;
    for (k = 1; k <= 9; k++)
        for (x = 0; x < 20; x++)
            for (dim = 0; dim < 3; dim++)
                for (i = 0; i < 3 * k * k; i++) {
                    double a[2], b[2];
                    dof_sample_stratified(5, x, 2 * x, i, k * k, dim, a);
                    dof_sample_jittered(5, x, 2 * x, i, k, dim, b);
                    CHECK(a[0] == b[0] && a[1] == b[1]);
                }
}

/* The cell of the documented construction holding (u, v) for n samples
 * (n not a square): the row from the rows' spans, then the column. */
static uint32_t cell_of(const double p[2], uint32_t n)
{
    uint32_t k = (uint32_t)floor(sqrt((double)n)), q, e, row, first = 0, c = 0;
    k = n - k * k > k ? k + 1 : k;   /* r = round(sqrt(n)) */
    q = n / k;
    e = n % k;
    for (row = 0; row < k; row++) {
        c = row < e ? q + 1 : q;
        if (p[1] < (double)(first + c) / n)
            break;
        first += c;
    }
    if (row == k)
        return n;   /* outside: fails the check */
    return first + (uint32_t)floor(p[0] * c);
}

static void stratified_puts_one_sample_in_each_cell(void)
{
    /* Every set of n consecutive indices fills each of the n equal-area
     * cells once, for every n up to 130 and a few large ones (primes
     * among them). */
    static const uint32_t big[] = {1021, 1000, 4093, 65537};
    static unsigned char seen[65537];
    uint32_t n, i, set, x, j;
    for (j = 0; j < 130 + 4; j++) {
        n = j < 130 ? j + 1 : big[j - 130];
        {
            uint32_t k = (uint32_t)floor(sqrt((double)n));
            if (k * k == n)
                continue;   /* the jittered grid, tested above and in test_sampling.c */
        }
        for (x = 0; x < (n > 200 ? 2u : 6u); x++)
            for (set = 0; set < 2; set++) {
                uint32_t dim = x % 2;
                memset(seen, 0, n);
                for (i = set * n; i < (set + 1) * n; i++) {
                    double p[2];
                    uint32_t c;
                    dof_sample_stratified(9, x, 1, i, n, dim, p);
                    CHECK(p[0] >= 0 && p[0] < 1 && p[1] >= 0 && p[1] < 1);
                    c = cell_of(p, n);
                    CHECK(c < n);
                    if (c < n)
                        seen[c]++;
                }
                for (i = 0; i < n; i++)
                    CHECK_INT(seen[i], 1);
            }
    }
}

static void stratified_pixel_and_lens_are_independent(void)
{
    /* Over 20000 pixels, the joint (pixel cell, lens cell) of the samples of
     * an n-sample set is uniform over the n^2 pairs, and the cell of sample
     * 0 alone uniform over the n cells (the keyed bijection alone, over
     * 20000 keys, gives chi-square 173 on 24 degrees of freedom and 1617 on
     * 4 at n = 5: docs/samplers.md). */
    static const uint32_t ns[] = {3, 5, 6, 7, 12};
    int count[144], first[12], x, i, t;
    for (t = 0; t < 5; t++) {
        uint32_t n = ns[t];
        double chi = 0, chi0 = 0, e = 20000.0 / n;
        memset(count, 0, sizeof count);
        memset(first, 0, sizeof first);
        for (x = 0; x < 20000; x++)
            for (i = 0; i < (int)n; i++) {
                double p[2], l[2];
                dof_sample_stratified(1, (uint32_t)x, 7, (uint32_t)i, n, DOF_DIM_PIXEL, p);
                dof_sample_stratified(1, (uint32_t)x, 7, (uint32_t)i, n, DOF_DIM_LENS, l);
                count[cell_of(p, n) * n + cell_of(l, n)]++;
                if (i == 0)
                    first[cell_of(l, n)]++;
            }
        for (i = 0; i < (int)(n * n); i++)
            chi += (count[i] - e) * (count[i] - e) / e;
        for (i = 0; i < (int)n; i++)
            chi0 += (first[i] - e) * (first[i] - e) / e;
        CHECK(chi < chi_limit((int)(n * n) - 1));
        CHECK(chi0 < chi_limit((int)n - 1));
    }
}

static void stratified_beats_random_on_an_edge(void)
{
    /* The fraction of a pixel covered by a disk edge, estimated with 12
     * samples over 4000 pixels (the disk placed differently in each): the
     * stratified estimate's mean squared error must be well under the
     * random sampler's (edge integrands: about n^-1.5 against n^-1, so
     * 12^-0.5 = 0.29 in theory; the check asks for < 0.5). */
    double es = 0, er = 0;
    int x, i;
    for (x = 0; x < 4000; x++) {
        double cx = 0.5 + 0.4 * sin(x * 0.37), cy = 0.5 + 0.4 * cos(x * 0.91), r = 0.35;
        double ss = 0, sr = 0, exact = 0;
        int a, b;
        for (a = 0; a < 200; a++)
            for (b = 0; b < 200; b++) {
                double u = (a + 0.5) / 200 - cx, v = (b + 0.5) / 200 - cy;
                exact += u * u + v * v < r * r;
            }
        exact /= 40000;
        for (i = 0; i < 12; i++) {
            double p[2];
            dof_sample_stratified(3, (uint32_t)x, 0, (uint32_t)i, 12, 0, p);
            ss += (p[0] - cx) * (p[0] - cx) + (p[1] - cy) * (p[1] - cy) < r * r;
            dof_sample_random(3, (uint32_t)x, 0, (uint32_t)i, 0, p);
            sr += (p[0] - cx) * (p[0] - cx) + (p[1] - cy) * (p[1] - cy) < r * r;
        }
        es += (ss / 12 - exact) * (ss / 12 - exact);
        er += (sr / 12 - exact) * (sr / 12 - exact);
    }
    CHECK(es < 0.5 * er);
}

static void stratified_pixel_sampler_gives_the_stateless_numbers(void)
{
    uint32_t x, i, n;
    for (x = 0; x < 30; x++)
        for (n = 0; n <= 20; n += 3)
            for (i = 0; i < 50; i++) {
                dof_pixel_sampler ps;
                double a[2], b[2];
                dof_pixel_sampler_init(&ps, 77, x, 3);
                dof_pixel_stratified(&ps, i, n, x % 3, a);
                dof_sample_stratified(77, x, 3, i, n, x % 3, b);
                CHECK(a[0] == b[0] && a[1] == b[1]);
            }
    {
        double a[2], b[2];   /* n = 0 acts as 1 */
        dof_sample_stratified(1, 2, 3, 4, 0, 1, a);
        dof_sample_stratified(1, 2, 3, 4, 1, 1, b);
        CHECK(a[0] == b[0] && a[1] == b[1]);
    }
}

static void float_ray_is_the_double_ray_rounded(void)
{
    dof_camera cam;
    dof_camera_desc d;
    int i;
    memset(&d, 0, sizeof d);
    d.lens.focal_length = 0.05;
    d.lens.f_number = 2;
    d.lens.focus_distance = 1.5;
    d.width = 64;
    d.height = 48;
    d.eye.y = 1;
    d.look_at.z = -3;
    CHECK_INT(dof_camera_init(&cam, &d), DOF_OK);
    for (i = 0; i < 1000; i++) {
        float o[3], dir[3];
        double px = 64 * (0.5 + 0.5 * sin(i)), py = 48 * (0.5 + 0.5 * sin(3 * i));
        double u = 0.5 + 0.5 * sin(5 * i), v = 0.5 + 0.5 * sin(7 * i);
        dof_ray r = dof_camera_ray(&cam, px, py, u, v);
        dof_camera_ray_f(&cam, px, py, u, v, o, dir);
        CHECK(o[0] == (float)r.origin.x && o[1] == (float)r.origin.y && o[2] == (float)r.origin.z);
        CHECK(dir[0] == (float)r.dir.x && dir[1] == (float)r.dir.y && dir[2] == (float)r.dir.z);
    }
}

/* Units.  The scene: three spheres and the camera, lengths in metres times
 * `scale`; the camera's focal length, film and focus in the same unit.
 * Each pixel: 16 stratified samples, the fraction that hit a sphere and the
 * mean hit distance (in the scene's unit, divided by `scale`). */
enum { UW = 48, UH = 32, USPP = 16 };

static void render_units(double scale, float *cover, double *dist, long *hits)
{
    static const double sc[3][4] = {{0.0, 0.0, -2.0, 0.3}, {0.5, 0.2, -3.5, 0.4},
                                    {-0.6, -0.1, -1.2, 0.15}};
    dof_camera cam;
    dof_camera_desc d;
    int x, y, s, k;
    memset(&d, 0, sizeof d);
    d.lens.focal_length = 0.035 * scale;
    d.lens.film_width = 0.036 * scale;
    d.lens.film_height = 0.024 * scale;
    d.lens.f_number = 1.8;
    d.lens.focus_distance = 2.0 * scale;
    d.width = UW;
    d.height = UH;
    d.eye.y = 0.1 * scale;
    d.look_at.z = -1.0 * scale;
    d.handedness = DOF_RIGHT_HANDED;
    CHECK_INT(dof_camera_init(&cam, &d), DOF_OK);
    *hits = 0;
    for (y = 0; y < UH; y++)
        for (x = 0; x < UW; x++) {
            double sum = 0, tsum = 0;
            for (s = 0; s < USPP; s++) {
                double p[2], l[2], best = INFINITY;
                dof_ray r;
                dof_sample_stratified(1, (uint32_t)x, (uint32_t)y, (uint32_t)s, USPP, 0, p);
                dof_sample_stratified(1, (uint32_t)x, (uint32_t)y, (uint32_t)s, USPP, 1, l);
                r = dof_camera_ray(&cam, x + p[0], y + p[1], l[0], l[1]);
                for (k = 0; k < 3; k++) {
                    double fx = r.origin.x - sc[k][0] * scale, fy = r.origin.y - sc[k][1] * scale;
                    double fz = r.origin.z - sc[k][2] * scale, rad = sc[k][3] * scale;
                    double b = fx * r.dir.x + fy * r.dir.y + fz * r.dir.z;
                    double qx = fx - b * r.dir.x, qy = fy - b * r.dir.y, qz = fz - b * r.dir.z;
                    double h = rad * rad - (qx * qx + qy * qy + qz * qz);
                    if (h >= 0 && -b - sqrt(h) > 0 && -b - sqrt(h) < best)
                        best = -b - sqrt(h);
                }
                if (best < INFINITY) {
                    sum += 1;
                    tsum += best / scale;
                    ++*hits;
                }
            }
            cover[y * UW + x] = (float)(sum / USPP);
            dist[y * UW + x] = sum > 0 ? tsum / sum : 0;
        }
}

static void same_image_in_metres_and_millimetres(void)
{
    /* Tolerance: coverage exactly equal and hit distances within 1e-12
     * relative.  The rays of the two cameras agree to a few roundings
     * (1000 is not a power of two, so not bit for bit); a sample can only
     * change from hit to miss if its ray passes within ~1e-15 of a
     * sphere's silhouette, which none of these 24 576 does (the test would
     * show it as a coverage difference of 1/16). */
    static float cm[UW * UH], cmm[UW * UH];
    static double dm[UW * UH], dmm[UW * UH];
    long hm, hmm;
    int i, differ = 0;
    double worst = 0;
    render_units(1.0, cm, dm, &hm);
    render_units(1000.0, cmm, dmm, &hmm);
    CHECK(hm > 2000);   /* the spheres are in view */
    CHECK_INT(hm, hmm);
    for (i = 0; i < UW * UH; i++) {
        differ += cm[i] != cmm[i];
        if (dm[i] > 0)
            worst = fmax(worst, fabs(dmm[i] - dm[i]) / dm[i]);
    }
    CHECK_INT(differ, 0);
    CHECK(worst <= 1e-12);
}

void suite_helpers(void)
{
    CHECK_CASES(T(focal_length_for_fov_gives_the_write_ups_lens),
                T(focal_length_for_fov_inverts_the_fov),
                T(focal_length_for_fov_frames_the_image),
                T(focal_length_for_fov_rejects_bad_input),
                T(axial_depth_is_the_projected_depth),
                T(axial_depth_rejects_bad_input),
                T(focus_on_makes_the_point_sharp),
                T(focus_on_rejects_points_behind),
                T(stratified_equals_jittered_at_squares),
                T(stratified_puts_one_sample_in_each_cell),
                T(stratified_pixel_and_lens_are_independent),
                T(stratified_beats_random_on_an_edge),
                T(stratified_pixel_sampler_gives_the_stateless_numbers),
                T(float_ray_is_the_double_ray_rounded),
                T(same_image_in_metres_and_millimetres));
    RUN_SUITE("helpers");
}
