/* Lens optics: the seed's numbers and the textbook formulas (docs/optics.md). */
#include "check.h"
#include "dof.h"

#include <math.h>

#define DEG (180.0 / 3.14159265358979323846)

static dof_lens seed_lens(double n, double focus)
{
    dof_lens l = {0};
    l.focal_length = 0.050;
    l.f_number = n;
    l.focus_distance = focus;
    return l;
}

static void vfov_of_50mm_on_36x24_is_26_9915_degrees(void)
{
    dof_lens l = seed_lens(3.5, 1.0);
    /* 2 atan(24 / 100); the seed's "29.9915" is a one-digit slip. */
    CHECK_NEAR(dof_vfov(&l) * DEG, 26.9915, 5e-5);
    CHECK_NEAR(dof_hfov(&l) * DEG, 39.5978, 5e-5);
}

static void defaults_fill_film_pinhole_and_infinity(void)
{
    dof_lens in = {0}, out;
    in.focal_length = 0.05;
    CHECK_INT(dof_lens_resolve(&in, &out), DOF_OK);
    CHECK(out.film_width == 0.036 && out.film_height == 0.024);
    CHECK(isinf(out.f_number) && isinf(out.focus_distance));
    CHECK(out.aperture == DOF_APERTURE_DISK && out.fov_model == DOF_FOV_FIXED);
    CHECK(out.fit == DOF_FIT_VERTICAL);
    CHECK(dof_is_pinhole(&out));
    /* resolving is idempotent and may work in place */
    CHECK_INT(dof_lens_resolve(&out, &out), DOF_OK);
    CHECK(out.film_width == 0.036 && isinf(out.focus_distance));
}

static void aperture_diameter_is_f_over_n(void)
{
    dof_lens l = seed_lens(3.5, 1.0);
    CHECK_NEAR(dof_aperture_diameter(&l) * 1000, 14.2857, 5e-5);
    l.f_number = 0.025;
    CHECK_NEAR(dof_aperture_diameter(&l), 2.000, 1e-12);
    l.focal_length = 1.6;
    l.f_number = 16;
    CHECK_NEAR(dof_aperture_diameter(&l) * 1000, 100.0, 1e-9);
    l.f_number = INFINITY;
    CHECK(dof_aperture_diameter(&l) == 0);
}

static void breathing_film_distance_is_the_image_distance(void)
{
    dof_lens l = seed_lens(2, 0.25);
    l.fov_model = DOF_FOV_BREATHING;
    /* v = f s / (s - f) = 0.05 * 0.25 / 0.2 */
    CHECK_REL(dof_film_distance(&l), 0.0625, 1e-15);
    CHECK_NEAR(dof_vfov(&l), 2 * atan(0.024 / (2 * 0.0625)), 1e-15);
    l.focus_distance = INFINITY;
    CHECK(dof_film_distance(&l) == 0.05);
    l.fov_model = DOF_FOV_FIXED;
    l.focus_distance = 0.25;
    CHECK(dof_film_distance(&l) == 0.05);
}

/* The textbook thin-lens CoC on the film, derived independently from the
 * image distances: object at d images at v_d = f d / (d - f); the film is at
 * v; a cone of base A converging to v_d crosses the film in A |v_d - v| / v_d. */
static double coc_from_image_distances(double a, double f, double d, double v)
{
    double vd = f * d / (d - f);
    return a * fabs(vd - v) / vd;
}

static void coc_matches_the_textbook_thin_lens_under_breathing(void)
{
    static const double focus[] = {0.25, 0.5, 1.0, 3.0, 50.0};
    static const double depth[] = {0.1, 0.25, 0.3, 0.7, 1.0, 2.0, 50.0, 1e4};
    size_t i, j;
    for (i = 0; i < 5; i++)
        for (j = 0; j < 8; j++) {
            dof_lens l = seed_lens(3.5, focus[i]);
            double v = 0.05 * focus[i] / (focus[i] - 0.05);
            l.fov_model = DOF_FOV_BREATHING;
            CHECK_NEAR(dof_coc_film(&l, depth[j]),
                       coc_from_image_distances(0.05 / 3.5, 0.05, depth[j], v),
                       1e-14);
        }
}

/* Object space: the blur on the plane of focus is A |d - d_f| / d; the plane
 * of focus spans 2 d_f tan(vfov/2) over the image height. */
static double coc_px_object_space(const dof_lens *l, double d, int w, int h)
{
    double hf, vf, a = dof_aperture_diameter(l), s = l->focus_distance;
    dof_image_fov(l, w, h, &hf, &vf);
    (void)hf;
    return a * fabs(d - s) / d / (2 * s * tan(vf / 2)) * h;
}

static void coc_px_matches_object_space_for_both_models(void)
{
    static const double focus[] = {0.25, 0.5, 1.0, 22.75, 50.0};
    static const double depth[] = {0.2, 0.25, 0.5, 1.0, 20.0, 50.0, 1e3};
    size_t i, j;
    int m;
    for (m = 0; m < 2; m++)
        for (i = 0; i < 5; i++)
            for (j = 0; j < 7; j++) {
                dof_lens l = seed_lens(3.5, focus[i]);
                double c = 0, ref;
                l.fov_model = m ? DOF_FOV_BREATHING : DOF_FOV_FIXED;
                CHECK_INT(dof_coc_px_s(&l, depth[j], 640, 480, &c), DOF_OK);
                ref = coc_px_object_space(&l, depth[j], 640, 480);
                CHECK_NEAR(c, ref, 1e-9 * (1 + ref));
            }
}

static void coc_fixed_fov_formula_and_model_ratio(void)
{
    /* fixed: A f |d - d_f| / (d d_f); breathing differs by d_f / (d_f - f) */
    dof_lens l = seed_lens(3.5, 0.25);
    double a = 0.05 / 3.5, fixed, breathing;
    fixed = dof_coc_film(&l, 1.0);
    CHECK_REL(fixed, a * 0.05 * 0.75 / (1.0 * 0.25), 1e-14);
    l.fov_model = DOF_FOV_BREATHING;
    breathing = dof_coc_film(&l, 1.0);
    CHECK_REL(breathing / fixed, 0.25 / 0.20, 1e-14);   /* 25 % at 0.25 m */
}

static void coc_at_and_to_infinity(void)
{
    dof_lens l = seed_lens(2, INFINITY);
    double a = 0.025;
    CHECK(dof_coc_film(&l, INFINITY) == 0);
    CHECK_REL(dof_coc_film(&l, 10.0), a * 0.05 / 10.0, 1e-15);
    l.focus_distance = 10.0;
    CHECK_REL(dof_coc_film(&l, INFINITY), a * 0.05 / 10.0, 1e-15);
    CHECK(dof_coc_film(&l, 10.0) == 0);
    l.fov_model = DOF_FOV_BREATHING;
    CHECK_REL(dof_coc_film(&l, INFINITY), a * 0.05 / (10.0 - 0.05), 1e-14);
}

static void coc_px_uses_the_fit_axis(void)
{
    dof_lens l = seed_lens(2, 1.0);
    double v = dof_coc_px(&l, 2.0, 640, 480), h;
    CHECK_REL(v, dof_coc_film(&l, 2.0) / 0.024 * 480, 1e-14);
    l.fit = DOF_FIT_HORIZONTAL;
    h = dof_coc_px(&l, 2.0, 640, 480);
    CHECK_REL(h, dof_coc_film(&l, 2.0) / 0.036 * 640, 1e-14);
}

static void hyperfocal_of_50mm_f8_is_10_4667_m(void)
{
    dof_lens l = seed_lens(8, 3.0);
    CHECK_NEAR(dof_hyperfocal(&l, 0.03e-3), 10.4667, 5e-5);
    /* focused at H under breathing, infinity blurs by exactly c */
    l.focus_distance = dof_hyperfocal(&l, 0.03e-3);
    l.fov_model = DOF_FOV_BREATHING;
    CHECK_REL(dof_coc_film(&l, INFINITY), 0.03e-3, 1e-12);
}

/* D_n = s (H - f) / (H + s - 2f), D_f = s (H - f) / (H - s): Wikipedia's
 * depth of field article and DOFMaster, H = f^2 / (N c) + f. */
static void dof_limits_at_3_m_are_2_3379_and_4_1853(void)
{
    dof_lens l = seed_lens(8, 3.0);
    double n = 0, f = 0, h = dof_hyperfocal(&l, 0.03e-3);
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK_NEAR(n, 2.3379, 5e-5);
    CHECK_NEAR(f, 4.1853, 5e-5);
    /* the closed forms themselves, to rounding */
    CHECK_REL(n, 3.0 * (h - 0.05) / (h + 3.0 - 0.1), 1e-14);
    CHECK_REL(f, 3.0 * (h - 0.05) / (h - 3.0), 1e-14);
}

static void dof_limits_focused_at_h_reach_infinity_from_h_2(void)
{
    dof_lens l = seed_lens(8, 0);
    double n = 0, f = 0, h;
    l.focus_distance = h = dof_hyperfocal(&l, 0.03e-3);
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK(isinf(f));
    CHECK_REL(n, h / 2, 1e-12);
    /* just short of H the far limit is finite and huge */
    l.focus_distance = h * (1 - 1e-9);
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK(isfinite(f) && f > 1e8);
}

static void dof_limits_beyond_h_and_at_infinity(void)
{
    dof_lens l = seed_lens(8, 20.0);
    double n = 0, f = 0, h = dof_hyperfocal(&l, 0.03e-3);
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK(isinf(f));
    CHECK_REL(n, 20.0 * (h - 0.05) / (h + 20.0 - 0.1), 1e-14);
    CHECK(n > h / 2 && n < h - 0.05);
    /* focus at infinity: near = H - f = f^2 / (N c), the limit of D_n */
    l.focus_distance = INFINITY;
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK_REL(n, 0.05 * 0.05 / (8 * 0.03e-3), 1e-14);
    CHECK_NEAR(n, 10.4167, 5e-5);
    CHECK(isinf(f));
    l.focus_distance = 1e300;
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK_REL(n, 0.05 * 0.05 / (8 * 0.03e-3), 1e-12);
    /* a pinhole: everything is sharp */
    l.f_number = 0;
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK(n == 0 && isinf(f));
}

static void dof_limits_close_in_tend_to_the_focal_length(void)
{
    dof_lens l = seed_lens(8, 0.05);
    double n = 0, f = 0;
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK(n == 0.05 && f == 0.05);
    l.focus_distance = 0.05 * (1 + 1e-6);
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
    CHECK(n < l.focus_distance && f > l.focus_distance);
    CHECK_REL(n, 0.05, 2e-6);
    CHECK_REL(f, 0.05, 2e-6);
    l.focus_distance = 0.049;   /* inside the focal length: no textbook limits */
    CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_ERR_OUT_OF_RANGE);
}

/* Under the breathing model the textbook limits are exact: a point at
 * either limit blurs by c on the film, as dof_depth_for_coc finds. */
static void dof_limits_are_exact_under_breathing(void)
{
    static const double focus[] = {0.2, 1.0, 3.0, 9.0};
    size_t i;
    for (i = 0; i < 4; i++) {
        dof_lens l = seed_lens(2.8, focus[i]);
        double n = 0, f = 0, d = 0;
        l.fov_model = DOF_FOV_BREATHING;
        CHECK_INT(dof_limits(&l, 0.03e-3, &n, &f), DOF_OK);
        CHECK_REL(dof_coc_film(&l, n), 0.03e-3, 1e-12);
        CHECK_INT(dof_depth_for_coc(&l, 0.03e-3, -1, &d), DOF_OK);
        CHECK_REL(n, d, 1e-12);
        CHECK_INT(dof_depth_for_coc(&l, 0.03e-3, +1, &d), DOF_OK);
        CHECK_REL(f, d, 1e-12);
        CHECK_REL(dof_coc_film(&l, f), 0.03e-3, 1e-12);
    }
}

static void depth_for_coc_inverts_coc_for_both_models(void)
{
    static const double cocs[] = {1e-6, 1e-5, 1e-4, 1e-3};
    size_t i;
    int m, side;
    for (m = 0; m < 2; m++)
        for (i = 0; i < 4; i++)
            for (side = -1; side <= 1; side += 2) {
                dof_lens l = seed_lens(1.4, 2.0);
                double d = 0;
                dof_status st;
                l.fov_model = m ? DOF_FOV_BREATHING : DOF_FOV_FIXED;
                st = dof_depth_for_coc(&l, cocs[i], side, &d);
                if (side > 0 && cocs[i] > dof_coc_film(&l, INFINITY)) {
                    CHECK_INT(st, DOF_ERR_NO_SOLUTION);
                    continue;
                }
                CHECK_INT(st, DOF_OK);
                CHECK(side < 0 ? d < 2.0 : d > 2.0);
                CHECK_REL(dof_coc_film(&l, d), cocs[i], 1e-12);
            }
}

static void fixed_fov_hyperfocal_from_depth_for_coc(void)
{
    /* Under the fixed-FOV model infinity blurs by A f / s; the focus where
     * that equals c is f^2 / (N c) -- without the textbook's + f. */
    dof_lens l = seed_lens(8, 10.4167);
    double d = 0;
    l.focus_distance = 0.05 * 0.05 / (8 * 0.03e-3);
    CHECK_REL(dof_coc_film(&l, INFINITY), 0.03e-3, 1e-12);
    CHECK_INT(dof_depth_for_coc(&l, 0.03e-3, +1, &d), DOF_OK);
    CHECK(isinf(d) || d > 1e12);
}

void suite_lens(void)
{
    CHECK_CASES(T(vfov_of_50mm_on_36x24_is_26_9915_degrees),
                T(defaults_fill_film_pinhole_and_infinity),
                T(aperture_diameter_is_f_over_n),
                T(breathing_film_distance_is_the_image_distance),
                T(coc_matches_the_textbook_thin_lens_under_breathing),
                T(coc_px_matches_object_space_for_both_models),
                T(coc_fixed_fov_formula_and_model_ratio),
                T(coc_at_and_to_infinity),
                T(coc_px_uses_the_fit_axis),
                T(hyperfocal_of_50mm_f8_is_10_4667_m),
                T(dof_limits_at_3_m_are_2_3379_and_4_1853),
                T(dof_limits_focused_at_h_reach_infinity_from_h_2),
                T(dof_limits_beyond_h_and_at_infinity),
                T(dof_limits_close_in_tend_to_the_focal_length),
                T(dof_limits_are_exact_under_breathing),
                T(depth_for_coc_inverts_coc_for_both_models),
                T(fixed_fov_hyperfocal_from_depth_for_coc));
    RUN_SUITE("lens");
}
