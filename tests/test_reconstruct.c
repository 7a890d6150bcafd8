/* test_reconstruct: the reconstruction's promises (dof_scene.h,
 * docs/reconstruction.md).
 *
 *   1. The rule: a traced ray's first hit, seen from another lens point at
 *      the moved image position, is the same world point (to 1e-9 of its
 *      depth), for disk, square and polygon apertures, both FOV models,
 *      both handednesses, finite and infinite focus.
 *   2. A sample moved to its own lens point stays where it is; a sample on
 *      the plane of focus does not move (shift exactly 0).
 *   3. A card at a known CoC reconstructs to the exact convolution (card x
 *      disk x pixel box, by quadrature over the lens) with an RMSE below
 *      uniform sampling's at the same spp, and its image mean within 0.2 %;
 *      at 4 spp four cards' means within 0.5 % and their RMSE below
 *      bounds that the rules for few samples a cell must meet.
 *   4. A near card in focus over a bright blurred far card: every pixel of
 *      the near card's interior is exactly the near card's radiance (no far
 *      light through it).
 *   5. Bit-identical across bands of rows (threads): 1, 3 and 7 bands; 1
 *      and 7 with 3 x 3 cells a pixel.
 *   6. The kinds output: the same for any bands, each kind counted in its
 *      statistic, a kept pixel equal to its own samples' mean, and the
 *      near card's in-focus interior kept as sharp.
 *   7. Per-pixel counts (an adaptive render's samples): counts all equal
 *      to spp give spp's bits; the render records each pixel's samples at
 *      its offsets and refuses missing or wrong ones; the card from
 *      libdof's plan (a quarter of the rays) within 1.25 of uniform
 *      reconstruction's RMSE, from a checkerboard of 1 and 31 samples
 *      within 2.5, from 32 a pixel measured in 16 below uniform
 *      reconstruction's at 16, each with the mean within 0.2 % and the
 *      same bits on 1 and 3 bands; one band and a band a row the same on
 *      made-up samples.
 *
 * Prints its figures and exits 1 if a promise fails. */
#include "dof_scene.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failed;

#define EXPECT(cond, ...)                                                   \
    do {                                                                    \
        if (!(cond)) {                                                      \
            fprintf(stderr, "test_reconstruct: %s:%d: FAIL: ", __FILE__,    \
                    __LINE__);                                              \
            fprintf(stderr, __VA_ARGS__);                                   \
            fputc('\n', stderr);                                            \
            failed = 1;                                                     \
        }                                                                   \
    } while (0)

/* Options for a w x h image, with the project's include path scenes/. */
static dof_scene_options sized(int w, int h)
{
    static const char *dirs[] = {"scenes"};
    dof_scene_options so;
    memset(&so, 0, sizeof so);
    so.width = w;
    so.height = h;
    so.include_dirs = dirs;
    so.n_include_dirs = 1;
    return so;
}

static dof_scene *parse(const char *text, int w, int h)
{
    dof_scene_options so = sized(w, h);
    dof_scene *sc = NULL;
    dof_error err;
    if (dof_scene_parse("test.pov", text, strlen(text), &so, &sc, &err) != DOF_OK) {
        char line[1200];
        dof_error_format(&err, line, sizeof line);
        fprintf(stderr, "test_reconstruct: %s\n", line);
        exit(1);
    }
    return sc;
}

/* A w x h camera at the origin looking along +z: 50 mm at f/f_number
 * (0: a pinhole) on the default film, focused at `focus` m, its aperture
 * `shape` with `blades` turned by `rotation`. */
static dof_status make_lens_camera(dof_camera *cam, int w, int h, double f_number, double focus,
                                   dof_aperture_shape shape, int blades, double rotation)
{
    dof_camera_desc d;
    memset(&d, 0, sizeof d);
    d.width = w;
    d.height = h;
    d.look_at.z = 1;
    d.lens.focal_length = 0.05;
    d.lens.f_number = f_number;
    d.lens.focus_distance = focus;
    d.lens.aperture = shape;
    d.lens.blades = blades;
    d.lens.rotation = rotation;
    return dof_camera_init(cam, &d);
}

/* The same at f/1.4 with a disk. */
static dof_status make_camera(dof_camera *cam, int w, int h, double focus)
{
    return make_lens_camera(cam, w, h, 1.4, focus, DOF_APERTURE_DISK, 0, 0);
}

/* The camera ray from lens sample b through image position p moved by
 * the rule from lens sample a, for a point at axial depth z:
 * p + c(z) (l_a - l_b) in the rule's coordinates. */
static dof_ray moved_ray(const dof_camera *cam, const double p[2], const double a[2],
                         const double b[2], double z)
{
    double l[2], l2[2], q[2], c = dof_reconstruct_shift(cam, z);
    dof_camera_lens_point(cam, a[0], a[1], l);
    dof_camera_lens_point(cam, b[0], b[1], l2);
    q[0] = p[0] + (l[0] - l2[0]) * c;
    q[1] = p[1] + (l2[1] - l[1]) * c;
    return dof_camera_ray(cam, q[0], q[1], b[0], b[1]);
}

/* 1. The rule against the camera's own rays. */
static void test_rule(void)
{
    static const struct {
        const char *lens;
        int handed;
    } lenses[] = {
        {"#declare DOF_FNumber = 1.4; #declare DOF_Focus = 2;", 0},
        {"#declare DOF_FNumber = 2; #declare DOF_Focus = 0.7; #declare DOF_Aperture = 1;", 0},
        {"#declare DOF_FNumber = 2; #declare DOF_Focus = 1.5; #declare DOF_Aperture = 2;"
         " #declare DOF_Blades = 5; #declare DOF_Rotation = 17;", 1},
        {"#declare DOF_FNumber = 1.4; #declare DOF_Focus = 0.5; #declare DOF_FovModel = 1;", 1},
        {"#declare DOF_FNumber = 4; #declare DOF_Focus = 0;", 0},
    };
    double worst = 0;
    size_t k;
    int tested = 0;
    for (k = 0; k < sizeof lenses / sizeof lenses[0]; k++) {
        char text[2048];
        dof_scene *sc;
        dof_camera cam;
        int i;
        snprintf(text, sizeof text,
                 "#declare DOF_Focal = 0.05; %s\n"
                 "#declare DOF_Eye = <0.3, 0.2, -0.1>; #declare DOF_LookAt = <0, 0, 2>;\n"
                 "#include \"libdof.inc\"\n"
                 "plane { y, -0.5 pigment { rgb 1 } }\n"
                 "sphere { <0.2, 0, 0.8>, 0.2 pigment { rgb 1 } }\n"
                 "box { <-1, -1, 4>, <1, 1, 4.1> pigment { rgb 1 } }\n",
                 lenses[k].lens);
        sc = parse(text, 64, 48);
        if (dof_scene_make_camera(sc, 64, 48, &cam) != DOF_OK) {
            EXPECT(0, "camera");
            dof_scene_free(sc);
            continue;
        }
        for (i = 0; i < 2000; i++) {
            double a[2], b[2], p[2], z, px, py, zz;
            dof_ray r, r2;
            dof_hit_info hit;
            dof_vec3 x;
            dof_sample_random(7, (uint32_t)i, (uint32_t)k, 0, DOF_DIM_PIXEL, p);
            dof_sample_random(7, (uint32_t)i, (uint32_t)k, 0, DOF_DIM_LENS, a);
            dof_sample_random(7, (uint32_t)i, (uint32_t)k, 1, DOF_DIM_LENS, b);
            p[0] *= 64;
            p[1] *= 48;
            r = dof_camera_ray(&cam, p[0], p[1], a[0], a[1]);
            if (!dof_scene_intersect(sc, &r, 0, &hit))
                continue;
            x.x = r.origin.x + hit.t * r.dir.x;
            x.y = r.origin.y + hit.t * r.dir.y;
            x.z = r.origin.z + hit.t * r.dir.z;
            if (!dof_camera_project(&cam, x, &px, &py, &z))
                continue;
            r2 = moved_ray(&cam, p, a, b, z);
            {
                /* distance of x from the ray from l' through q */
                dof_vec3 d = {x.x - r2.origin.x, x.y - r2.origin.y, x.z - r2.origin.z};
                double t = d.x * r2.dir.x + d.y * r2.dir.y + d.z * r2.dir.z;
                dof_vec3 e = {d.x - t * r2.dir.x, d.y - t * r2.dir.y, d.z - t * r2.dir.z};
                double off = sqrt(e.x * e.x + e.y * e.y + e.z * e.z) / z;
                if (off > worst)
                    worst = off;
            }
            tested++;
            (void)zz;
        }
        /* on the plane of focus the shift is exactly 0 */
        if (isfinite(cam.focus))
            EXPECT(dof_reconstruct_shift(&cam, cam.focus) == 0, "shift at focus %g",
                   dof_reconstruct_shift(&cam, cam.focus));
        /* |c| lens_radius is half the CoC in pixels */
        {
            double z = 3.0, coc = dof_coc_px(&cam.lens, z, 64, 48);
            EXPECT(fabs(fabs(dof_reconstruct_shift(&cam, z)) * cam.lens_radius - coc / 2) <=
                       1e-9 * coc, "shift %g vs CoC/2 %g", dof_reconstruct_shift(&cam, z) *
                       cam.lens_radius, coc / 2);
        }
        dof_scene_free(sc);
    }
    printf("rule: %d traced samples moved to another lens point: worst miss %.3g of depth\n",
           tested, worst);
    EXPECT(tested > 5000 && worst <= 1e-9, "rule: %d samples, worst %g", tested, worst);
}

/* 2. Samples at their own lens point, and samples in focus, stay put. */
static void test_stay(void)
{
    enum { W = 24, H = 16, S = 4 };
    dof_lf_sample *s = malloc(sizeof *s * W * H * S);
    float *out = calloc(4 * W * H, sizeof *out);
    dof_camera cam;
    dof_reconstruct_options ro;
    double lv[2];
    int i, bad = 0, bad2 = 0;
    if (!s || !out || make_camera(&cam, W, H, 1.3) != DOF_OK) {
        EXPECT(0, "setup");
        free(s);
        free(out);
        return;
    }
    memset(&ro, 0, sizeof ro);
    ro.views = 1;
    ro.seed = 5;
    ro.sharp_px = 1e-12;   /* every pixel through the moving path */
    /* the one view's lens point: the views are centred on the lens
     * centre, so a single view is the centre itself */
    lv[0] = lv[1] = 0;
    for (i = 0; i < W * H * S; i++) {
        int px = (i / S) % W, py = (i / S) / W;
        s[i].px = (float)(px + 0.125 + 0.25 * (i % S));
        s[i].py = (float)(py + 0.5);
        s[i].lx = (float)lv[0];
        s[i].ly = (float)lv[1];
        s[i].z = (float)(0.3 + 0.37 * (i % 7));   /* any depth: every sample blurred */
        s[i].r = s[i].g = s[i].b = (float)(i / S);
        s[i].fixed = 0;
    }
    if (dof_reconstruct_rows(&cam, s, S, &ro, 0, H, out, W, NULL) != DOF_OK)
        EXPECT(0, "reconstruct");
    for (i = 0; i < W * H; i++)
        bad += out[4 * i] != (float)i;
    EXPECT(bad == 0, "own lens point: %d pixels moved", bad);
    /* in focus: any lens point, any view, and every sample stays */
    ro.views = 16;
    for (i = 0; i < W * H * S; i++) {
        double l[2], u[2];
        dof_sample_random(3, (uint32_t)i, 0, 0, DOF_DIM_LENS, u);
        dof_camera_lens_point(&cam, u[0], u[1], l);
        s[i].lx = (float)l[0];
        s[i].ly = (float)l[1];
        s[i].z = (float)cam.focus;
    }
    if (dof_reconstruct_rows(&cam, s, S, &ro, 0, H, out, W, NULL) != DOF_OK)
        EXPECT(0, "reconstruct");
    for (i = 0; i < W * H; i++)
        bad2 += out[4 * i] != (float)i;
    EXPECT(bad2 == 0, "in focus: %d pixels moved", bad2);
    printf("stay: own lens point %d of %d pixels changed; in focus %d of %d\n", bad, W * H, bad2,
           W * H);
    free(s);
    free(out);
}

/* Renders with the sample hook, then reconstructs in `bands` bands with
 * the options `ro` (NULL: the defaults; its kinds, if set, take the whole
 * image's, each band writing its rows). */
static int render_counts(const dof_scene *sc, const dof_camera *cam, int spp, uint64_t seed,
                         const uint32_t *counts, const dof_reconstruct_options *ro, int bands,
                         float *uniform, float *recon, dof_reconstruct_stats *st, double *rays);

static int render_both(const dof_scene *sc, const dof_camera *cam, int spp, uint64_t seed,
                       const dof_reconstruct_options *ro, int bands, float *uniform, float *recon,
                       dof_reconstruct_stats *st)
{
    return render_counts(sc, cam, spp, seed, NULL, ro, bands, uniform, recon, st, NULL);
}

/* render_both with per-pixel counts (NULL: spp every pixel): an adaptive
 * render of them into `uniform`, its samples at the offsets of the counts
 * laid end to end, reconstructed with them (spp the count they are
 * measured in); the camera rays into *rays. */
static int render_counts(const dof_scene *sc, const dof_camera *cam, int spp, uint64_t seed,
                         const uint32_t *counts, const dof_reconstruct_options *ro, int bands,
                         float *uniform, float *recon, dof_reconstruct_stats *st, double *rays)
{
    size_t n = (size_t)cam->width * (size_t)cam->height, total = n * (size_t)spp, k;
    size_t *first = counts ? malloc((n + 1) * sizeof *first) : NULL;
    dof_lf_sample *s;
    dof_render_options o;
    dof_reconstruct_options bo;
    int b, ok = 1;
    if (counts) {
        if (!first)
            return 0;
        first[0] = 0;
        for (k = 0; k < n; k++)
            first[k + 1] = first[k] + counts[k];
        total = first[n];
    }
    s = malloc(total * sizeof *s);
    if (!s) {
        free(first);
        return 0;
    }
    if (rays)
        *rays = (double)total;
    memset(&o, 0, sizeof o);
    o.spp = spp;
    o.seed = seed;
    o.samples = s;
    o.adaptive = counts != NULL;
    o.spp_map = counts;
    o.sample_first = first;
    if (ro)
        bo = *ro;
    else
        memset(&bo, 0, sizeof bo);
    bo.first = first;
    if (dof_render_tile(sc, cam, &o, 0, 0, cam->width, cam->height, uniform,
                        (size_t)cam->width) != DOF_OK)
        ok = 0;
    memcpy(recon, uniform, n * 4 * sizeof *recon);
    for (b = 0; ok && b < bands; b++) {
        int y0 = cam->height * b / bands, y1 = cam->height * (b + 1) / bands;
        bo.kinds = ro && ro->kinds ? ro->kinds + (size_t)y0 * (size_t)cam->width : NULL;
        if (dof_reconstruct_rows(cam, s, spp, &bo, y0, y1,
                                 recon + 4 * (size_t)y0 * (size_t)cam->width,
                                 (size_t)cam->width, st) != DOF_OK)
            ok = 0;
    }
    free(s);
    free(first);
    return ok;
}

/* Overlap of [a, b] with [lo, hi]. */
static double overlap(double a, double b, double lo, double hi)
{
    double l = a > lo ? a : lo, h = b < hi ? b : hi;
    return h > l ? h - l : 0;
}

/* 3. A card at a known CoC against the exact convolution: a bright card
 * in the middle of the image, and a black one across its left border in
 * front of a bright card in focus.  Near the border a pixel's views that
 * would show what lies past it (where nothing was traced: the part of the
 * black card that hides the bright one there) take their share of the
 * lens from the pixel's own samples; with those views resolved, the
 * bright card's traced samples would show through where the black card
 * should hide it.  The card is cx0..cx1 (m) wide at 0.5 m; `band` > 0
 * scores only the pixels within band px of the border, over `seeds`
 * renders. */
/* the samples a pixel card_case traces (uniform, or the plan's for it),
 * and how far its image mean may lie from the exact convolution's */
static int card_spp = 16;
static double card_mean_tol = 0.002;

static double card_case(double cx0, double cx1, double hy, double zc, int band, int seeds,
                        int max_views, int check_tiers, int counts_mode, double below)
{
    static uint32_t counts[96 * 64];
    double rays = 0, r1;
    enum { W = 96, H = 64, Q = 128 };
    static float uni[W * H * 4], rec[W * H * 4];
    static double ref[W * H], lens[Q * Q][2];
    char text[1024];
    dof_scene *sc;
    dof_camera cam;
    dof_reconstruct_stats st;
    dof_reconstruct_options ro;
    double x0, y0, x1, y1, c, dummy, e_u = 0, e_r = 0, m_ref = 0, m_rec = 0, m_uni = 0;
    double m_in = 0;   /* the card's interior (reference exactly 1) */
    int n_in = 0;
    dof_vec3 lo = {0, 0, 0}, hi = {0, 0, 0};
    int i, j, a, b, k, n = 0;
    /* focus at 2 m, f/1.4: the card's CoC is 7.1 px at 96 x 64 */
    snprintf(text, sizeof text,
             "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 1.4; #declare DOF_Focus = 2;\n"
             "#declare DOF_Eye = <0, 0, 0>; #declare DOF_LookAt = <0, 0, 1>;\n"
             "#include \"libdof.inc\"\n"
             "background { rgb 0 }\n"
             "#default { finish { ambient 0 diffuse 0 emission 1 } }\n"
             "box { <%.4f, %.4f, %.7f>, <%.4f, %.4f, %.7f> pigment { rgb %d } }\n"
             "%s\n",
             cx0, -hy, zc, cx1, hy, zc + 1e-6, band > 0 ? 0 : 1,
             band > 0 ? "box { <-2, -1.5, 2>, <2, 1.5, 2.01> pigment { rgb 1 } }" : "");
    sc = parse(text, W, H);
    if (dof_scene_make_camera(sc, W, H, &cam) != DOF_OK) {
        EXPECT(0, "camera");
        return NAN;
    }
    lo.y = -hy;
    hi.y = hy;
    lo.x = cx0;
    hi.x = cx1;
    lo.z = hi.z = zc;
    dof_camera_project(&cam, lo, &x0, &y1, &dummy);
    dof_camera_project(&cam, hi, &x1, &y0, &dummy);
    c = dof_reconstruct_shift(&cam, zc);
    /* the exact image: for each lens point (a Q x Q midpoint grid through
     * the area-uniform disk map) the card's image moves by c times the lens
     * point; the pixel box's overlap with it is exact */
    for (b = 0; b < Q; b++)
        for (a = 0; a < Q; a++)
            dof_camera_lens_point(&cam, (a + 0.5) / Q, (b + 0.5) / Q, lens[b * Q + a]);
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++) {
            double sum = 0;
            for (a = 0; a < Q * Q; a++) {
                /* the card seen from lens point l: its pinhole image moved
                 * by the rule (from l to the lens centre) */
                double sx = lens[a][0] * c, sy = -lens[a][1] * c;
                sum += overlap(i, i + 1, x0 - sx, x1 - sx) * overlap(j, j + 1, y0 - sy, y1 - sy);
            }
            ref[j * W + i] = sum / ((double)Q * Q);
            if (band > 0)   /* the bright card, in focus, where the black one does not hide it */
                ref[j * W + i] = 1 - ref[j * W + i];
        }
    memset(&st, 0, sizeof st);
    memset(&ro, 0, sizeof ro);
    ro.max_views = max_views;
    if (counts_mode == 1) {
        /* libdof's plan for card_spp */
        dof_render_options po;
        memset(&po, 0, sizeof po);
        po.spp = card_spp;
        if (dof_adaptive_plan(sc, &cam, &po, counts) != DOF_OK)
            EXPECT(0, "plan");
    } else if (counts_mode == 2) {
        /* a checkerboard of 1 and 31 samples: 16 on average */
        for (i = 0; i < W * H; i++)
            counts[i] = (i % W + i / W) % 2 ? 31 : 1;
    } else if (counts_mode == 3) {
        /* 32 samples everywhere, measured in 16: each weighs 1/2 */
        for (i = 0; i < W * H; i++)
            counts[i] = 32;
    }
    for (k = 0; k < seeds; k++) {
        if (!render_counts(sc, &cam, card_spp, (uint64_t)k, counts_mode ? counts : NULL, &ro, 1, uni, rec,
                           &st, &r1)) {
            EXPECT(0, "render");
            dof_scene_free(sc);
            return NAN;
        }
        for (j = 0; j < H; j++)
            for (i = 0; i < W; i++) {
                int e = i < j ? i : j, p = j * W + i;
                e = W - 1 - i < e ? W - 1 - i : e;
                e = H - 1 - j < e ? H - 1 - j : e;
                /* the border case: the band's pixels the black card darkens */
                if (band > 0 && (e >= band || ref[p] > 1 - 1e-9))
                    continue;
                e_u += (uni[4 * p] - ref[p]) * (uni[4 * p] - ref[p]);
                e_r += (rec[4 * p] - ref[p]) * (rec[4 * p] - ref[p]);
                m_ref += ref[p];
                m_rec += rec[4 * p];
                m_uni += uni[4 * p];
                n++;
                if (band == 0 && ref[p] > 1 - 1e-12) {
                    m_in += rec[4 * p];
                    n_in++;
                }
            }
        rays += r1 / (W * H) / seeds;
    }
    if (counts_mode) {
        /* the same counts on 1 and 3 bands */
        static float r3[W * H * 4];
        int same = render_counts(sc, &cam, card_spp, 0, counts, &ro, 1, uni, rec, NULL, NULL) &&
                   render_counts(sc, &cam, card_spp, 0, counts, &ro, 3, uni, r3, NULL, NULL) &&
                   memcmp(rec, r3, sizeof r3) == 0;
        printf("bands: 1 and 3 bands with per-pixel counts %s\n", same ? "bit-identical" : "DIFFER");
        EXPECT(same, "bands differ with per-pixel counts");
    }
    if (check_tiers) {
        /* with pixels on more views than others: 1 and 5 bands */
        static float r5[W * H * 4];
        int same = render_both(sc, &cam, 16, 0, &ro, 1, uni, rec, NULL) &&
                   render_both(sc, &cam, 16, 0, &ro, 5, uni, r5, NULL) &&
                   memcmp(rec, r5, sizeof r5) == 0;
        printf("bands: 1 and 5 bands with the large blur's tiers %s (%zu pixels on more views, "
               "%d seeds)\n", same ? "bit-identical" : "DIFFER", st.more_view_pixels, seeds);
        EXPECT(same, "bands differ with tiers");
        EXPECT(st.more_view_pixels > 0, "large blur: no pixel took more views");
    }
    e_u = sqrt(e_u / n);
    e_r = sqrt(e_r / n);
    if (band > 0) {
        printf("black card across the border over a bright one (CoC %.1f px), its pixels within %d px of the border, %d seeds at %d spp: "
               "RMSE uniform %.5f, reconstruct %.5f; means reference %.5f, uniform %.5f, "
               "reconstruct %.5f (%+.3f %%); %zu pixels took part of the lens from their own "
               "samples, %zu kept their own mean\n",
               2 * fabs(c) * cam.lens_radius, band, seeds, card_spp, e_u, e_r, m_ref / n, m_uni / n,
               m_rec / n, 100 * (m_rec / m_ref - 1), st.partial_pixels / seeds,
               st.border_pixels / seeds);
        EXPECT(st.partial_pixels > 0, "border card: no pixel took part of the lens from its own samples");
        /* Tolerances: a pixel right at the border takes about half its
         * lens from its own 8 or so samples there, so its error is about
         * uniform's; over these pixels the RMSE must be below 0.8 of
         * uniform's (measured 0.67).  Their mean to 0.5 %: uniform's is off
         * by -0.33 % over these 8 seeds, reconstruction's by +0.19 %;
         * resolving every view instead lets the bright card through, +3.3 %,
         * and taking the mirrored views as the ones that see past the
         * border gives +0.68 %. */
        EXPECT(e_r < 0.8 * e_u, "border card: reconstruction RMSE %g not below 0.8 of uniform's %g",
               e_r, e_u);
        EXPECT(fabs(m_rec / m_ref - 1) <= 0.005, "border card: mean off by %g", m_rec / m_ref - 1);
    } else {
        printf("card (CoC %.1f px) at %d spp%s, %s: RMSE %s %.5f, reconstruct %.5f; means "
               "reference %.5f, %s %.5f, reconstruct %.5f (%+.3f %%); %.2f camera rays a pixel\n",
               2 * fabs(c) * cam.lens_radius, card_spp,
               counts_mode == 1   ? " (libdof's plan)"
               : counts_mode == 2 ? " (1 and 31 in a checkerboard)"
               : counts_mode == 3 ? " (32 a pixel)"
                                  : "",
               max_views ? "64 views" : "default views", counts_mode ? "adaptive" : "uniform", e_u,
               e_r, m_ref / n, counts_mode ? "adaptive" : "uniform", m_uni / n, m_rec / n,
               100 * (m_rec / m_ref - 1), rays);
        if (n_in)
            printf("  its interior (%d pixels over the seeds, exactly 1): reconstruct %.5f\n", n_in,
                   m_in / n_in);
        /* Every view sees the interior covered.  (Traced once a pixel,
         * as the plan traces it, its samples scatter in each view, each
         * by its own lens point's offset; splatted as they are, -0.06 %
         * here, and 1-2 % dark on the disk ladder's 16-px card at 640 x
         * 480, which tests/blur_metric.sh measures; docs/reconstruction.md,
         * "Per-pixel counts".) */
        EXPECT(!n_in || fabs(m_in / n_in - 1) <= 0.002, "card: interior off by %g", m_in / n_in - 1);
        EXPECT(e_r < below * e_u, "card: reconstruction RMSE %g not below %g of uniform's %g", e_r,
               below, e_u);
        EXPECT(fabs(m_rec / m_ref - 1) <= card_mean_tol, "card: mean off by %g (at most %g)",
               m_rec / m_ref - 1, card_mean_tol);
    }
    dof_scene_free(sc);
    return e_r;
}

static void test_card(void)
{
    double e64, et, e_uni, e_plan, e_chk, e_32;
    e_uni = card_case(-0.05, 0.05, 0.035, 0.5, 0, 8, 0, 0, 0, 0.5);
    /* A card blurred by 2 px: its edge pixels take the card's coverage
     * from every ray within its blur, hit or miss (COVER_PX,
     * reconstruct_cover.c), not from the count of its samples landing in
     * each view.  Over these 8 seeds RMSE 0.00540 against uniform's
     * 0.01077 (0.50); counted in the views, 0.00658 (0.61): below 0.56 of
     * uniform's tells the two apart.  From the plan the same (0.00542):
     * a rule that kept the views' counts wherever counts within reach lay
     * more than a factor 2 apart read 0.00658 there. */
    card_case(-0.1, 0.1, 0.07, 1.087, 0, 8, 0, 0, 0, 0.56);
    card_case(-0.1, 0.1, 0.07, 1.087, 0, 8, 0, 0, 1, 0.56);
    card_case(-0.1, 0.1, 0.07, 1.087, 0, 8, 0, 0, 2, 1.0);
    card_case(-0.1, 0.1, 0.07, 1.087, 0, 8, 0, 0, 3, 1.0);
    /* the frame's left edge is at x = -0.18 at 0.5 m */
    card_case(-0.3, -0.08, 0.035, 0.5, 12, 8, 0, 0, 0, 0.5);
    /* A smaller card at 0.18 m (CoC 24 px; its blur ends 15 px from the
     * border): its edge pixels take 256 views, 1.5 px apart in its edge's
     * motion; with 64 they are 3 px apart and its blur is a sum of 64
     * shifted sharp edges, stepped (docs/reconstruction.md, "Views for
     * large blurs").  Its mean within 0.2 % over these 8 seeds (measured
     * +0.095 %, uniform -0.61 %): many of its pixels lie near enough to the
     * border to take part of their lens from their own samples, and where
     * none of those lies in that part, before the samples around them
     * stood in for it, the mean was +0.44 %.  The cards are 1 um thick:
     * a 1 mm card's edges, which the exact convolution leaves out, add
     * about +0.15 % of light at this blur (docs/reconstruction.md). */
    e64 = card_case(-0.01, 0.01, 0.006, 0.18, 0, 8, 64, 0, 0, 0.5);
    et = card_case(-0.01, 0.01, 0.006, 0.18, 0, 8, 0, 1, 0, 0.5);
    printf("large blur: RMSE with 64 views %.5f, with the default tiers %.5f (%.2f)\n", e64, et,
           et / e64);
    EXPECT(et < 0.8 * e64, "large blur: the tiers' RMSE %g not below 0.8 of 64 views' %g", et, e64);
    /* 7. Per-pixel counts: the card of the first case from libdof's plan
     * for 16 spp, and from a checkerboard of 1 and 31 samples, whose
     * one-sample pixels' samples weigh 16 each: the same promises (RMSE
     * below half the adaptive render's, mean within 0.2 %) */
    e_plan = card_case(-0.05, 0.05, 0.035, 0.5, 0, 8, 0, 0, 1, 0.5);
    e_chk = card_case(-0.05, 0.05, 0.035, 0.5, 0, 8, 0, 0, 2, 0.5);
    /* twice the samples, each weighing half: better than 16, and its mean
     * within 0.2 % (weighed as 1 each, every coverage would double) */
    e_32 = card_case(-0.05, 0.05, 0.035, 0.5, 0, 8, 0, 0, 3, 0.5);
    EXPECT(e_32 < e_uni, "32 a pixel: RMSE %g not below 16 spp's %g", e_32, e_uni);
    /* a card blurred by 8 px, 70 x 50 px: the plan traces its interior once
     * a pixel */
    card_case(-0.12, 0.12, 0.085, 0.457, 0, 4, 0, 0, 1, 0.5);
    /* At 4 spp a cell inside a blurred card's image in a view often
     * holds no sample of the card (16 seeds each card).  Two rules
     * (reconstruct.c, front_inside and nearer_around;
     * docs/reconstruction.md, rule 3):
     * - a cell that only samples of what lies behind reached, where its
     *   neighbours have the card in front, shows the card, as a cell no
     *   sample reached does.  Without it the card blurred over 24 px read
     *   -1.08 % (13.5 px: -0.46 %), showing what lay behind;
     * - where a cell expects few samples, two of its neighbours may lack
     *   the card (empty, or showing what lies behind) and it still lies
     *   inside the card's image.  Without it (all eight must have the
     *   card) the RMSE was 0.092, 0.118, 0.197 and 0.195 of uniform's on
     *   the four cards, the means +0.15 %, +0.36 %, +0.65 % and +0.20 %;
     *   now 0.072, 0.081, 0.142 and 0.134, and +0.28 %, +0.08 %, +0.21 %
     *   and +0.06 %.  The bounds below tell the two apart.
     * Means within 0.5 %: at 4 spp a cell that keeps its count (a
     * neighbour lacks the card) counts high, as the samples that missed
     * the neighbour landed around it.  At 16 spp empty cells are rare,
     * neither rule allows more, and the means are held to 0.2 % above. */
    card_spp = 4;
    card_mean_tol = 0.005;
    card_case(-0.01, 0.01, 0.006, 0.18, 0, 16, 0, 0, 0, 0.08);
    card_case(-0.03, 0.03, 0.02, 0.3, 0, 16, 0, 0, 0, 0.1);
    card_case(-0.05, 0.05, 0.035, 0.5, 0, 16, 0, 0, 0, 0.17);
    card_case(-0.12, 0.12, 0.085, 0.457, 0, 16, 0, 0, 0, 0.16);
    card_spp = 16;
    card_mean_tol = 0.002;
    printf("per-pixel counts: RMSE from the plan %.2f, from the checkerboard %.2f of uniform "
           "reconstruction's at 16 spp\n", e_plan / e_uni, e_chk / e_uni);
    /* The plan traces about a quarter of uniform's rays here (the card's
     * interior and the black around it once), and reconstruction from them
     * is as good as from uniform's: measured 1.02 of its RMSE.  The
     * checkerboard's one-sample pixels each stand for a whole pixel:
     * spread over the cells their area covers, 2.06 of uniform
     * reconstruction's RMSE; dropped into one cell at full weight, 3.0. */
    EXPECT(e_plan < 1.25 * e_uni, "plan: RMSE %g not within 1.25 of uniform reconstruction's %g",
           e_plan, e_uni);
    EXPECT(e_chk < 2.5 * e_uni, "checkerboard: RMSE %g not within 2.5 of uniform reconstruction's %g",
           e_chk, e_uni);
}

/* 4 and 5. A near card in focus over a bright blurred far card. */
/* 6. The kinds output, on the occlusion scene (the near card's sharp
 * image spans [x0, x1] x [y0, y1]). */
/* The stats over a column range (dof_reconstruct_options.stats_x0, x1):
 * each kind counted over those columns of the whole image's kinds (k,
 * whose stats are all), the three ranges' counts adding up to the whole's,
 * and ranges off the image refused. */
static void test_stats_columns(const dof_scene *sc, const dof_camera *cam, const unsigned char *k,
                               const dof_reconstruct_stats *all)
{
    enum { W = 96, H = 64 };
    static float uni[W * H * 4], rec[W * H * 4];
    const int cut[4] = {0, 20, 70, W};
    dof_reconstruct_stats st[3], sum;
    dof_reconstruct_options ro;
    dof_lf_sample one = {0};
    float px[4];
    int r, x, y, ok = 1, bad = 0;
    memset(&sum, 0, sizeof sum);
    for (r = 0; r < 3; r++) {
        size_t count[6] = {0};
        memset(&st[r], 0, sizeof st[r]);
        memset(&ro, 0, sizeof ro);
        ro.stats_x0 = cut[r];
        ro.stats_x1 = cut[r + 1];
        ok = ok && render_both(sc, cam, 16, 0, &ro, 2, uni, rec, &st[r]);
        for (y = 0; y < H; y++)
            for (x = cut[r]; x < cut[r + 1]; x++)
                count[k[(size_t)y * W + (size_t)x]]++;
        bad += st[r].pixels != (size_t)(H * (cut[r + 1] - cut[r])) ||
               st[r].fallback_pixels != count[DOF_RECON_FIXED] ||
               st[r].sharp_pixels != count[DOF_RECON_SHARP] ||
               st[r].border_pixels != count[DOF_RECON_BORDER] ||
               st[r].complex_pixels != count[DOF_RECON_COMPLEX] ||
               st[r].partial_pixels != count[DOF_RECON_PARTIAL];
        sum.pixels += st[r].pixels;
        sum.empty_views += st[r].empty_views;
        sum.more_view_pixels += st[r].more_view_pixels;
        sum.sharp_pixels += st[r].sharp_pixels;
    }
    printf("stats by columns: [0, 20) %zu sharp, %zu on more views; [20, 70) %zu, %zu; "
           "[70, 96) %zu, %zu\n", st[0].sharp_pixels, st[0].more_view_pixels,
           st[1].sharp_pixels, st[1].more_view_pixels, st[2].sharp_pixels, st[2].more_view_pixels);
    EXPECT(ok, "stats by columns: render");
    EXPECT(bad == 0, "stats by columns: %d ranges count other than their columns' kinds", bad);
    EXPECT(sum.pixels == all->pixels && sum.empty_views == all->empty_views &&
               sum.more_view_pixels == all->more_view_pixels &&
               sum.sharp_pixels == all->sharp_pixels,
           "stats by columns: the ranges add to %zu pixels, %zu empty views, %zu on more views; "
           "the whole %zu, %zu, %zu", sum.pixels, sum.empty_views, sum.more_view_pixels,
           all->pixels, all->empty_views, all->more_view_pixels);
    EXPECT(st[1].sharp_pixels > 0 && st[0].sharp_pixels + st[2].sharp_pixels > 0,
           "stats by columns: want sharp pixels inside and outside the middle range");
    /* off the image, or ending before they start: refused, nothing
     * written (a 1 x 1 image, so that a range let through reads no sample
     * it was not given) */
    {
        const int bad_range[3][2] = {{-1, 1}, {1, 0}, {0, 2}};
        dof_camera c1 = *cam;
        int i;
        c1.width = 1;
        c1.height = 1;
        for (i = 0; i < 3; i++) {
            memset(&ro, 0, sizeof ro);
            ro.stats_x0 = bad_range[i][0];
            ro.stats_x1 = bad_range[i][1];
            one.px = 0.5f;
            one.py = 0.5f;
            one.z = 1.0f;
            px[0] = -1.0f;
            EXPECT(dof_reconstruct_rows(&c1, &one, 1, &ro, 0, 1, px, 1, NULL) ==
                       DOF_ERR_OUT_OF_RANGE && px[0] == -1.0f,
                   "stats by columns: [%d, %d) of a 1-px image not refused", ro.stats_x0,
                   ro.stats_x1);
        }
    }
}

static void test_kinds(const dof_scene *sc, const dof_camera *cam, double x0, double y0, double x1,
                       double y1)
{
    enum { W = 96, H = 64, KINDS = 6 };
    static float uni[W * H * 4], r1[W * H * 4], r3[W * H * 4];
    static unsigned char k1[W * H], k3[W * H];
    dof_reconstruct_stats st;
    dof_reconstruct_options ro;
    size_t count[KINDS] = {0}, stat[KINDS];
    int i, j, bad_mean = 0, bad_kind = 0, sharp_inside = 0, inside = 0, k;
    double worst = 0;
    if (cam->width != W || cam->height != H) {
        EXPECT(0, "kinds: a %d x %d camera", cam->width, cam->height);
        return;
    }
    memset(&st, 0, sizeof st);
    memset(k1, 0xff, sizeof k1);
    memset(k3, 0xff, sizeof k3);
    memset(&ro, 0, sizeof ro);
    ro.kinds = k1;
    i = render_both(sc, cam, 16, 0, &ro, 1, uni, r1, &st);
    ro.kinds = k3;
    i = i && render_both(sc, cam, 16, 0, &ro, 3, uni, r3, NULL);
    if (!i) {
        EXPECT(0, "kinds: render");
        return;
    }
    EXPECT(memcmp(k1, k3, sizeof k1) == 0, "kinds: 1 and 3 bands differ");
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++) {
            size_t p = (size_t)j * W + (size_t)i;
            k = k1[p];
            if (k >= KINDS) {
                bad_kind++;
                continue;
            }
            count[k]++;
            if (k >= DOF_RECON_FIXED && k <= DOF_RECON_COMPLEX) {
                /* kept: its own 16 samples' mean, which the uniform render
                 * of the same samples is (summed in another order) */
                double d = fabs(r1[4 * p] - uni[4 * p]);
                double rel = d / (uni[4 * p] > 1e-6f ? uni[4 * p] : 1e-6f);
                worst = rel > worst ? rel : worst;
                bad_mean += rel > 1e-6;
            }
            if (j >= (int)ceil(y0) && j + 1 <= (int)floor(y1) && i >= (int)ceil(x0) &&
                i + 1 <= (int)floor(x1)) {
                inside++;
                sharp_inside += k == DOF_RECON_SHARP;
            }
        }
    stat[DOF_RECON_RESOLVED] = st.pixels - st.fallback_pixels - st.sharp_pixels - st.border_pixels -
                               st.complex_pixels - st.partial_pixels;
    stat[DOF_RECON_FIXED] = st.fallback_pixels;
    stat[DOF_RECON_SHARP] = st.sharp_pixels;
    stat[DOF_RECON_BORDER] = st.border_pixels;
    stat[DOF_RECON_COMPLEX] = st.complex_pixels;
    stat[DOF_RECON_PARTIAL] = st.partial_pixels;
    printf("kinds: resolved %zu, fixed %zu, sharp %zu, border %zu, complex %zu, partial %zu; "
           "kept pixels off their own mean by at most %.2g (relative); %d of %d interior pixels "
           "of the near card sharp\n",
           count[0], count[1], count[2], count[3], count[4], count[5], worst, sharp_inside, inside);
    EXPECT(bad_kind == 0, "kinds: %d pixels unwritten or out of range", bad_kind);
    for (k = 0; k < KINDS; k++)
        EXPECT(count[k] == stat[k], "kinds: kind %d on %zu pixels, its statistic %zu", k, count[k],
               stat[k]);
    EXPECT(bad_mean == 0, "kinds: %d kept pixels are not their own mean", bad_mean);
    EXPECT(count[DOF_RECON_RESOLVED] > 0 && count[DOF_RECON_SHARP] > 0,
           "kinds: want resolved and sharp pixels");
    EXPECT(inside > 100 && sharp_inside == inside, "kinds: %d of %d interior pixels sharp",
           sharp_inside, inside);
    test_stats_columns(sc, cam, k1, &st);
}

static void test_occlusion(void)
{
    enum { W = 96, H = 64 };
    static float uni[W * H * 4], r1[W * H * 4], r3[W * H * 4], r7[W * H * 4];
    dof_scene *sc;
    dof_camera cam;
    dof_reconstruct_stats st;
    dof_reconstruct_options ro;
    double x0, y0, x1, y1, dummy;
    dof_vec3 lo = {-0.2, -0.15, 1.0}, hi = {0.2, 0.15, 1.0};
    int i, j, leaks = 0, inside = 0;
    sc = parse("#declare DOF_Focal = 0.05; #declare DOF_FNumber = 1.4; #declare DOF_Focus = 1;\n"
               "#declare DOF_Eye = <0, 0, 0>; #declare DOF_LookAt = <0, 0, 1>;\n"
               "#include \"libdof.inc\"\n"
               "background { rgb 0 }\n"
               "#default { finish { ambient 0 diffuse 0 emission 1 } }\n"
               "box { <-0.2, -0.15, 1>, <0.2, 0.15, 1.001> pigment { rgb 0.25 } }\n"
               "box { <-0.8, -0.5, 3>, <0.8, 0.5, 3.01> pigment { rgb 8 } }\n",
               W, H);
    if (dof_scene_make_camera(sc, W, H, &cam) != DOF_OK) {
        EXPECT(0, "camera");
        return;
    }
    dof_camera_project(&cam, lo, &x0, &y1, &dummy);
    dof_camera_project(&cam, hi, &x1, &y0, &dummy);
    memset(&st, 0, sizeof st);
    if (!render_both(sc, &cam, 16, 0, NULL, 1, uni, r1, &st) ||
        !render_both(sc, &cam, 16, 0, NULL, 3, uni, r3, NULL) ||
        !render_both(sc, &cam, 16, 0, NULL, 7, uni, r7, NULL)) {
        EXPECT(0, "render");
        dof_scene_free(sc);
        return;
    }
    /* the interior: pixels wholly inside the card's sharp image */
    for (j = (int)ceil(y0); j + 1 <= (int)floor(y1); j++)
        for (i = (int)ceil(x0); i + 1 <= (int)floor(x1); i++) {
            inside++;
            leaks += r1[4 * (j * W + i)] != 0.25f;
        }
    printf("occlusion: %d interior pixels of the in-focus near card, %d show far light; "
           "far card CoC %.1f px\n", inside, leaks, dof_coc_px(&cam.lens, 3.0, W, H));
    EXPECT(inside > 100 && leaks == 0, "occlusion: %d of %d interior pixels leak", leaks, inside);
    i = memcmp(r1, r3, sizeof r1) == 0 && memcmp(r1, r7, sizeof r1) == 0;
    printf("bands: 1, 3 and 7 bands of rows %s\n", i ? "bit-identical" : "DIFFER");
    EXPECT(i, "bands differ");
    /* the options with their defaults filled in give the defaults' bits */
    if (dof_reconstruct_defaults(NULL, &ro) != DOF_OK ||
        !render_both(sc, &cam, 16, 0, &ro, 1, uni, r3, NULL)) {
        EXPECT(0, "render");
        dof_scene_free(sc);
        return;
    }
    i = memcmp(r1, r3, sizeof r1) == 0;
    printf("defaults: the options dof_reconstruct_defaults fills in %s\n",
           i ? "give the same bits" : "give OTHER bits");
    EXPECT(i, "dof_reconstruct_defaults' options change the bits");
    /* the same with 3 x 3 cells a pixel, whose grid the splat indexes
     * differently: 1 and 7 bands, 16 views */
    memset(&ro, 0, sizeof ro);
    ro.views = 16;
    ro.cells = 3;
    if (!render_both(sc, &cam, 16, 0, &ro, 1, uni, r1, NULL) ||
        !render_both(sc, &cam, 16, 0, &ro, 7, uni, r7, NULL)) {
        EXPECT(0, "render");
        dof_scene_free(sc);
        return;
    }
    i = memcmp(r1, r7, sizeof r1) == 0;
    printf("bands: 3 x 3 cells a pixel, 1 and 7 bands %s\n", i ? "bit-identical" : "DIFFER");
    EXPECT(i, "bands differ with 3 x 3 cells");
    test_kinds(sc, &cam, x0, y0, x1, y1);
    dof_scene_free(sc);
}

/* dof_reconstruct_defaults: each default, the rules between views and
 * max_views, and every range refused with *out untouched. */
static void test_defaults(void)
{
    dof_reconstruct_options in, out;
    int i, bad = 0;
    memset(&in, 0, sizeof in);
    EXPECT(dof_reconstruct_defaults(NULL, &out) == DOF_OK && out.views == 64 &&
               out.max_views == 256 && out.cells == 1 && out.depth_tolerance == 0.02 &&
               out.sharp_px == 1.0 && out.seed == 0 && out.kinds == NULL && out.first_order == 0,
           "defaults of NULL: views %d max %d cells %d tol %g sharp %g", out.views, out.max_views,
           out.cells, out.depth_tolerance, out.sharp_px);
    in.views = 100;
    in.seed = 9;
    EXPECT(dof_reconstruct_defaults(&in, &out) == DOF_OK && out.views == 100 &&
               out.max_views == 100 && out.seed == 9,
           "views 100 alone: views %d max %d", out.views, out.max_views);
    in.views = 16;
    in.max_views = 8;
    EXPECT(dof_reconstruct_defaults(&in, &out) == DOF_OK && out.views == 16 && out.max_views == 16,
           "max_views below views: views %d max %d", out.views, out.max_views);
    in.views = 0;
    in.max_views = 1024;
    in.depth_tolerance = 0.1;
    in.sharp_px = 0.25;
    in.cells = 2;
    EXPECT(dof_reconstruct_defaults(&in, &out) == DOF_OK && out.views == 64 &&
               out.max_views == 1024 && out.depth_tolerance == 0.1 && out.sharp_px == 0.25 &&
               out.cells == 2,
           "given values kept: views %d max %d", out.views, out.max_views);
    for (i = 0; i < 10; i++) {
        memset(&in, 0, sizeof in);
        switch (i) {
        case 8: in.first_order = 2; break;
        case 0: in.views = -1; break;
        case 1: in.views = 4097; break;
        case 2: in.max_views = -1; break;
        case 3: in.max_views = 4097; break;
        case 4: in.cells = 5; break;
        case 5: in.cells = -1; break;
        case 6: in.depth_tolerance = 0.51; break;
        case 7: in.depth_tolerance = NAN; break;
        default: in.sharp_px = -1; break;
        }
        memset(&out, 0x5a, sizeof out);
        if (dof_reconstruct_defaults(&in, &out) != DOF_ERR_OUT_OF_RANGE || out.views != 0x5a5a5a5a)
            bad++;
    }
    EXPECT(bad == 0, "defaults: %d of 10 out-of-range options accepted or *out written", bad);
    EXPECT(dof_reconstruct_defaults(NULL, NULL) == DOF_ERR_NULL, "defaults: NULL out");
    printf("defaults: views 64, max_views 256 (views alone: max = views), cells 1, tolerance 0.02, "
           "sharp 1 px, zeroth order; %d of 10 out-of-range options accepted\n", bad);
}

/* dof_reconstruct_kept_share on samples of known variance. */
static void test_kept_share(void)
{
    enum { N = 5, S = 4 };
    static const float val[N][S] = {
        {0.5f, 0.5f, 0.5f, 0.5f},   /* no variance */
        {0, 1, 0, 1},               /* variance of the mean 1/12 */
        {0, 2, 0, 2},               /* 1/3 */
        {0, 0, 0, 4},               /* 1 */
        {0, 8, 0, 8},               /* 16/3 */
    };
    dof_lf_sample s[N * S];
    unsigned char kinds[N] = {DOF_RECON_SHARP, DOF_RECON_FIXED, DOF_RECON_RESOLVED,
                              DOF_RECON_SHARP, DOF_RECON_PARTIAL};
    unsigned char all[N] = {DOF_RECON_COMPLEX, DOF_RECON_BORDER, DOF_RECON_FIXED, DOF_RECON_SHARP,
                            DOF_RECON_UNIFORM};
    double k, want = (1.0 / 12 + 1) / (1.0 / 12 + 1.0 / 3 + 1 + 16.0 / 3);
    int i;
    memset(s, 0, sizeof s);
    for (i = 0; i < N * S; i++) {
        s[i].r = s[i].g = s[i].b = val[i / S][i % S];
        s[i].z = 1;
    }
    k = dof_reconstruct_kept_share(s, S, kinds, N);
    printf("kept share: %.6f on samples of known variance (exact %.6f)\n", k, want);
    EXPECT(fabs(k - want) < 1e-12, "kept share %.9f, want %.9f", k, want);
    EXPECT(dof_reconstruct_kept_share(s, S, all, N) == 1.0, "every pixel kept: not 1");
    memset(all, DOF_RECON_RESOLVED, sizeof all);
    EXPECT(dof_reconstruct_kept_share(s, S, all, N) == 0.0, "no pixel kept: not 0");
    {
        unsigned char many[N * S];   /* read as 20 pixels of one sample */
        memset(many, DOF_RECON_SHARP, sizeof many);
        EXPECT(dof_reconstruct_kept_share(s, 1, many, N * S) == 0.0, "one sample a pixel: not 0");
    }
    EXPECT(dof_reconstruct_kept_share(NULL, S, kinds, N) == -1.0 &&
               dof_reconstruct_kept_share(s, S, NULL, N) == -1.0 &&
               dof_reconstruct_kept_share(s, 0, kinds, N) == -1.0,
           "NULL or spp 0 accepted");
    {
        /* the two sums: their ratio is the share, they add over pixel
         * ranges (pixels 0-1 and 2-4, spp and per-pixel offsets alike),
         * and an error leaves them alone */
        double whole[2], a[2], b[2], c[2] = {7, 7};
        size_t first[N + 1];
        for (i = 0; i <= N; i++)
            first[i] = (size_t)i * S;
        EXPECT(dof_reconstruct_kept_sums(s, S, NULL, kinds, N, whole) == DOF_OK &&
                   fabs(whole[0] - (1.0 / 12 + 1)) < 1e-12 &&
                   fabs(whole[1] - (1.0 / 12 + 1.0 / 3 + 1 + 16.0 / 3)) < 1e-12,
               "kept sums %.9f, %.9f", whole[0], whole[1]);
        EXPECT(dof_reconstruct_kept_sums(s, S, NULL, kinds, 2, a) == DOF_OK &&
                   dof_reconstruct_kept_sums(s + 2 * S, S, NULL, kinds + 2, N - 2, b) == DOF_OK &&
                   fabs(a[0] + b[0] - whole[0]) < 1e-12 && fabs(a[1] + b[1] - whole[1]) < 1e-12,
               "kept sums over two ranges do not add to the whole's");
        EXPECT(dof_reconstruct_kept_sums(s, 0, first, kinds, 2, a) == DOF_OK &&
                   dof_reconstruct_kept_sums(s, 0, first + 2, kinds + 2, N - 2, b) == DOF_OK &&
                   fabs(a[0] + b[0] - whole[0]) < 1e-12 && fabs(a[1] + b[1] - whole[1]) < 1e-12,
               "kept sums from offsets over two ranges do not add to the whole's");
        EXPECT(dof_reconstruct_kept_sums(s, 1, NULL, kinds, N, a) == DOF_OK && a[0] == 0 &&
                   a[1] == 0,
               "one sample a pixel: sums not 0");
        first[3] = first[2];
        EXPECT(dof_reconstruct_kept_sums(NULL, S, NULL, kinds, N, c) == DOF_ERR_NULL &&
                   dof_reconstruct_kept_sums(s, S, NULL, NULL, N, c) == DOF_ERR_NULL &&
                   dof_reconstruct_kept_sums(s, S, NULL, kinds, N, NULL) == DOF_ERR_NULL &&
                   dof_reconstruct_kept_sums(s, 0, NULL, kinds, N, c) == DOF_ERR_OUT_OF_RANGE &&
                   dof_reconstruct_kept_sums(s, 0, first, kinds, N, c) == DOF_ERR_OUT_OF_RANGE &&
                   c[0] == 7 && c[1] == 7,
               "kept sums: a NULL, spp 0 or an empty pixel accepted, or the sums touched");
    }
    /* a radiance saturated to FLT_MAX (as the renderer stores it) tells no
     * variance: that pixel is left out, whichever channel */
    s[2 * S + 1].g = FLT_MAX;
    want = (1.0 / 12 + 1) / (1.0 / 12 + 1 + 16.0 / 3);
    k = dof_reconstruct_kept_share(s, S, kinds, N);
    EXPECT(fabs(k - want) < 1e-12, "with a saturated radiance: %.9f, want %.9f", k, want);
    s[2 * S + 1].g = INFINITY;
    k = dof_reconstruct_kept_share(s, S, kinds, N);
    EXPECT(fabs(k - want) < 1e-12, "with an infinite radiance: %.9f, want %.9f", k, want);
}

/* A 50 mm f/1.4 lens focused at 2 m, an emissive card at 0.5 m over a grey
 * background: the per-pixel-count and margin tests' scene. */
#define CARD_SCENE \
        "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 1.4; #declare DOF_Focus = 2;\n" \
        "#declare DOF_Eye = <0, 0, 0>; #declare DOF_LookAt = <0, 0, 1>;\n" \
        "#include \"libdof.inc\"\n" \
        "background { rgb 0.2 }\n" \
        "#default { finish { ambient 0 diffuse 0 emission 1 } }\n" \
        "box { <-0.05, -0.03, 0.5>, <0.05, 0.03, 0.501> pigment { rgb <1, 0.5, 0.25> } }\n"

/* Per-pixel counts through the API: counts all equal to spp give the
 * bits spp gives; the render records an adaptive render's samples where
 * the offsets say (each pixel's mean is its rendered value) and refuses
 * missing or wrong offsets before writing; the reconstruction refuses
 * offsets that do not increase; the kept share reads them. */
static void test_counts_api(void)
{
    enum { W = 24, H = 16, S = 9 };
    static const char *text = CARD_SCENE;
    static float uni[W * H * 4], a[W * H * 4], b[W * H * 4];
    static uint32_t counts[W * H];
    static size_t first[W * H + 1];
    static dof_lf_sample smp[W * H * 4 * S];
    dof_scene *sc = parse(text, W, H);
    dof_camera cam;
    dof_render_options o;
    dof_reconstruct_options ro;
    int i, k, worst_ok = 1;
    double worst = 0;
    if (dof_scene_make_camera(sc, W, H, &cam) != DOF_OK) {
        EXPECT(0, "camera");
        return;
    }
    for (i = 0; i < W * H; i++)
        counts[i] = S;
    EXPECT(render_both(sc, &cam, S, 3, NULL, 1, uni, a, NULL) &&
               render_counts(sc, &cam, S, 3, counts, NULL, 2, uni, b, NULL, NULL) &&
               memcmp(a, b, sizeof a) == 0,
           "counts all spp: not the bits of spp");
    {
        /* dof_sample_offsets: the render's counts (0 taken as 1, past
         * DOF_MAX_SAMPLES as DOF_MAX_SAMPLES) laid end to end */
        const uint32_t plan[4] = {3, 0, DOF_MAX_SAMPLES + 5u, 1};
        size_t off[5];
        EXPECT(dof_sample_offsets(plan, 4, off) == 5 + DOF_MAX_SAMPLES && off[0] == 0 && off[1] == 3 &&
                   off[2] == 4 && off[3] == 4 + DOF_MAX_SAMPLES && off[4] == 5 + DOF_MAX_SAMPLES,
               "dof_sample_offsets");
    }
    /* counts from 1 to 4 spp, recorded at their offsets */
    first[0] = 0;
    for (i = 0; i < W * H; i++) {
        counts[i] = 1 + (uint32_t)((i * 7) % (4 * S));
        first[i + 1] = first[i] + counts[i];
    }
    memset(&o, 0, sizeof o);
    o.spp = S;
    o.seed = 5;
    o.adaptive = 1;
    o.spp_map = counts;
    o.samples = smp;
    EXPECT(dof_render_tile(sc, &cam, &o, 0, 0, W, H, uni, W) == DOF_ERR_NULL,
           "adaptive samples without offsets accepted");
    o.sample_first = first;
    first[5]++;
    EXPECT(dof_render_tile(sc, &cam, &o, 0, 0, W, H, uni, W) == DOF_ERR_OUT_OF_RANGE,
           "wrong offsets accepted");
    first[5]--;
    EXPECT(dof_render_tile(sc, &cam, &o, 0, 0, W, H, uni, W) == DOF_OK, "adaptive render");
    for (i = 0; i < W * H; i++) {
        double m = 0;
        for (k = 0; k < (int)counts[i]; k++)
            m += smp[first[i] + (size_t)k].r;
        m /= counts[i];
        worst = fabs(m - uni[4 * i]) > worst ? fabs(m - uni[4 * i]) : worst;
        worst_ok &= fabs(m - uni[4 * i]) <= 1e-6 * fabs(m) + 1e-7;
    }
    printf("per-pixel counts: the recorded samples' means off the rendered pixels by at most "
           "%.2g\n", worst);
    EXPECT(worst_ok, "recorded samples' means off the rendered pixels by %g", worst);
    memset(&ro, 0, sizeof ro);
    ro.first = first;
    EXPECT(dof_reconstruct_rows(&cam, smp, S, &ro, 0, H, a, W, NULL) == DOF_OK, "reconstruct");
    first[7] = first[8];   /* a pixel of no samples */
    EXPECT(dof_reconstruct_rows(&cam, smp, S, &ro, 0, H, a, W, NULL) == DOF_ERR_OUT_OF_RANGE,
           "a pixel of no samples accepted");
    first[7] = first[6] + counts[6];
    {
        /* the kept share: the same whether the counts are equal or given */
        unsigned char kinds[W * H];
        size_t eq[W * H + 1];
        for (i = 0; i < W * H; i++)
            kinds[i] = i % 3 ? DOF_RECON_RESOLVED : DOF_RECON_SHARP;
        for (i = 0; i <= W * H; i++)
            eq[i] = (size_t)i * 4;
        EXPECT(dof_reconstruct_kept_share_counts(smp, eq, kinds, W * H) ==
                   dof_reconstruct_kept_share(smp, 4, kinds, W * H),
               "kept share: counts of 4 differ from spp 4");
        EXPECT(dof_reconstruct_kept_share_counts(smp, first, kinds, W * H) >= 0,
               "kept share with counts");
        eq[3] = eq[2];
        EXPECT(dof_reconstruct_kept_share_counts(smp, eq, kinds, W * H) == -1.0,
               "kept share: a pixel of no samples accepted");
    }
    dof_scene_free(sc);
}

/* A number in [0, 1) from a linear congruential step of *st. */
static double lcg(uint64_t *st)
{
    *st = *st * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*st >> 11) * 0x1p-53;
}

/* A uniform render of the whole image at spp, seed 99 (the reference the
 * tests below score against); 0 if it failed. */
static int render_reference(const dof_scene *sc, const dof_camera *cam, int spp, float *out)
{
    dof_render_options o;
    memset(&o, 0, sizeof o);
    o.spp = spp;
    o.seed = 99;
    return dof_render_tile(sc, cam, &o, 0, 0, cam->width, cam->height, out,
                           (size_t)cam->width) == DOF_OK;
}

/* Over n RGBZ pixels, added to sums: the reference's, uniform's and the
 * reconstruction's R + G + B, and uniform's and the reconstruction's
 * squared errors against the reference. */
static void add_sums(const float *ref, const float *uni, const float *rec, size_t n, double sums[5])
{
    size_t i;
    int k;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) {
            double e = (double)ref[4 * i + k];
            sums[0] += e;
            sums[1] += uni[4 * i + k];
            sums[2] += rec[4 * i + k];
            sums[3] += (uni[4 * i + k] - e) * (uni[4 * i + k] - e);
            sums[4] += (rec[4 * i + k] - e) * (rec[4 * i + k] - e);
        }
}

/* 8. Surfaces hidden from part of the lens: 150 emissive cards at depths
 * uniform in dioptres from 0.8 to 15 m over a dim background (a sparse
 * `dense`), 240 x 180 at f/1.4, focus 2.5 m, blurred by up to 11 px.  A
 * card seen past a nearer card's blurred edge is hidden from part of the
 * lens, so its traced samples reach the cells of each view where it shows
 * with that share of an unoccluded card's; counted so, its coverage reads
 * low and the image dark.  Each sample's coverage counts 1 over the share
 * of the lens that sees its point (seen_weight).  The image's mean, two
 * seeds at 16 spp, against a 256-spp uniform render, within 0.1 %:
 * measured +0.081 % (+0.065 % when pixels that see three surfaces kept
 * their own mean; -0.163 % with every coverage weight 1; +0.157 %, which
 * fails, with such pixels resolved from a cell's first two layers, the
 * third surface lost behind the second).  The RMSE below 0.63 of
 * uniform's at the same spp (measured 0.60; 0.67 with those pixels kept,
 * which fails; 0.70 with the weights 1): the weights must not buy the
 * mean with noise, and pixels that see three surfaces are resolved (fewer
 * than 1 % of the pixels kept as complex: measured 0.23 %; doftrace
 * --margin 0 kept 5.5 % of this scene's pixels when three surfaces were
 * complex). */
static void test_hidden(void)
{
    enum { W = 240, H = 180, SPP = 16, REF_SPP = 256, CARDS = 150 };
    static float uni[W * H * 4], rec[W * H * 4], ref[W * H * 4];
    static char text[CARDS * 120 + 512];
    dof_scene *sc;
    dof_camera cam;
    uint64_t st = 5;
    double sums[5] = {0, 0, 0, 0, 0};
    size_t len, complex = 0;
    int k, seed;
    len = (size_t)sprintf(text, "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 1.4; #declare DOF_Focus = 2.5;\n"
                                "#declare DOF_Eye = <0, 0, 0>; #declare DOF_LookAt = <0, 0, 1>;\n"
                                "#include \"libdof.inc\"\n"
                                "background { rgb 0.05 }\n"
                                "#default { finish { ambient 0 diffuse 0 emission 1 } }\n");
    for (k = 0; k < CARDS; k++) {
        double d = 1.0 / (1.0 / 15 + lcg(&st) * (1.0 / 0.8 - 1.0 / 15));
        double x = (lcg(&st) * 0.8 - 0.4) * d, y = (lcg(&st) * 0.6 - 0.3) * d;
        double r = (0.01 + 0.02 * lcg(&st)) * d, g = 0.3 + 0.3 * (double)(int)(lcg(&st) * 3);
        len += (size_t)sprintf(text + len, "box { <%.4f, %.4f, %.4f>, <%.4f, %.4f, %.4f> pigment { rgb %.2f } }\n",
                               x - r, y - r, d, x + r, y + r, d + 0.001, g);
    }
    sc = parse(text, W, H);
    if (!sc || dof_scene_make_camera(sc, W, H, &cam) != DOF_OK) {
        EXPECT(0, "hidden: scene");
        if (sc)
            dof_scene_free(sc);
        return;
    }
    if (!render_reference(sc, &cam, REF_SPP, ref)) {
        EXPECT(0, "hidden: reference");
        dof_scene_free(sc);
        return;
    }
    for (seed = 1; seed <= 2; seed++) {
        dof_reconstruct_stats rs;
        /* dof_reconstruct_rows adds to its stats */
        memset(&rs, 0, sizeof rs);
        if (!render_both(sc, &cam, SPP, (uint64_t)seed, NULL, 1, uni, rec, &rs)) {
            EXPECT(0, "hidden: render");
            dof_scene_free(sc);
            return;
        }
        add_sums(ref, uni, rec, (size_t)W * H, sums);
        complex += rs.complex_pixels;
    }
    /* the sums over two seeds: reference, uniform, reconstruction, and
     * the squared errors */
    printf("hidden cards at %d spp: means reference %.5f, uniform %+.3f %%, reconstruct %+.3f %%; "
           "RMSE uniform %.5f, reconstruct %.5f; %.2f %% of the pixels kept as complex\n", SPP,
           sums[0] / (6.0 * W * H), 100 * (sums[1] / sums[0] - 1), 100 * (sums[2] / sums[0] - 1),
           sqrt(sums[3] / (6.0 * W * H)), sqrt(sums[4] / (6.0 * W * H)), 100.0 * complex / (2.0 * W * H));
    EXPECT(fabs(sums[2] / sums[0] - 1) < 0.001,
           "hidden: reconstruction's mean %+.3f %% off the reference", 100 * (sums[2] / sums[0] - 1));
    EXPECT(sums[4] < 0.63 * 0.63 * sums[3],
           "hidden: reconstruction's RMSE %.5f not below 0.63 of uniform's %.5f",
           sqrt(sums[4] / (6.0 * W * H)), sqrt(sums[3] / (6.0 * W * H)));
    EXPECT(complex < 0.01 * 2 * W * H, "hidden: %zu of the two renders' pixels kept as seeing more "
           "than three surfaces", complex);
    dof_scene_free(sc);
}

/* 9. Flat mirrors.  A camera ray whose first hit is a flat mirror shows
 * the point its reflected ray meets, which lies, unfolded through the
 * mirror, on the ray's own line at the ray parameter
 * dof_scene_mirror_unfold gives: that virtual point moves by the rule at
 * its own depth.  (a) From another lens point, the camera ray through the
 * moved position, where it meets the mirror, unfolds to the same virtual
 * point (to 1e-9 of its depth).  (b) A mirror in focus at 0.8 m showing
 * emissive bars behind the camera (their virtual image at 2 m, blurred by
 * 9 px at 240 x 180) over a dim emissive wall at 2 m (blurred as much):
 * the mirror is a window at its own depth, through which its samples'
 * virtual points are splatted apart.  Two seeds at 16 spp against a
 * 256-spp uniform render: the image mean within 0.2 %, the RMSE below 0.3
 * of uniform's, no pixel left to its own mean for its mirror, and around
 * the mirror's outline (the wall 1-6 px outside it, where the bars' blur
 * would spill if what the mirror shows were not bounded by the window) the
 * mean within 1 % of the reference's; 1 and 3 bands the same bits. */
static void test_mirror(void)
{
    enum { W = 240, H = 180, SPP = 16, REF_SPP = 256 };
    static float uni[W * H * 4], rec[W * H * 4], ref[W * H * 4];
    static const char text[] =
        "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 1.4; #declare DOF_Focus = 0.8;\n"
        "#declare DOF_Eye = <0, 0, 0>; #declare DOF_LookAt = <0, 0, 1>;\n"
        "#include \"libdof.inc\"\n"
        "background { rgb 0 }\n"
        "#default { finish { ambient 0 diffuse 0 emission 1 } }\n"
        "plane { z, 2 pigment { rgb 0.2 } }\n"
        "box { <-0.15, -0.1, 0.8>, <0.15, 0.1, 0.82> pigment { rgb 1 }\n"
        "  finish { ambient 0 diffuse 0 emission 0 reflection 1 } }\n"
        "box { <-0.32, -0.3, -0.45>, <-0.28, 0.3, -0.4> pigment { rgb <1, 0.4, 0.2> } }\n"
        "box { <-0.17, -0.3, -0.45>, <-0.13, 0.3, -0.4> pigment { rgb 1 } }\n"
        "box { <-0.02, -0.3, -0.45>, <0.02, 0.3, -0.4> pigment { rgb <0.3, 0.6, 2> } }\n"
        "box { <0.13, -0.3, -0.45>, <0.17, 0.3, -0.4> pigment { rgb 1.5 } }\n"
        "box { <0.28, -0.3, -0.45>, <0.32, 0.3, -0.4> pigment { rgb <0.4, 1, 0.3> } }\n"
        "box { <-0.4, 0.18, -0.43>, <0.4, 0.21, -0.38> pigment { rgb 1 } }\n";
    dof_scene *sc = parse(text, W, H);
    dof_camera cam;
    dof_reconstruct_stats st;
    double worst = 0, sums[5] = {0, 0, 0, 0, 0}, rr = 0, rx = 0;
    size_t i;
    int k, seed, tested = 0, nring = 0, x, y;
    if (!sc || dof_scene_make_camera(sc, W, H, &cam) != DOF_OK) {
        EXPECT(0, "mirror: scene");
        if (sc)
            dof_scene_free(sc);
        return;
    }
    /* (a) the rule through the mirror */
    for (i = 0; i < 4000; i++) {
        double a[2], b[2], p[2], t, t2, zv;
        dof_ray r, r2;
        dof_hit_info hit, hit2;
        dof_sample_random(11, (uint32_t)i, 0, 0, DOF_DIM_PIXEL, p);
        dof_sample_random(11, (uint32_t)i, 0, 0, DOF_DIM_LENS, a);
        dof_sample_random(11, (uint32_t)i, 0, 1, DOF_DIM_LENS, b);
        p[0] *= W;
        p[1] *= H;
        r = dof_camera_ray(&cam, p[0], p[1], a[0], a[1]);
        if (!dof_scene_intersect(sc, &r, 0, &hit) || hit.object != 1 ||
            !dof_scene_mirror_unfold(sc, &r, &hit, &t) || !isfinite(t))
            continue;
        zv = t * (r.dir.x * cam.forward.x + r.dir.y * cam.forward.y + r.dir.z * cam.forward.z);
        r2 = moved_ray(&cam, p, a, b, zv);
        if (!dof_scene_intersect(sc, &r2, 0, &hit2) || hit2.object != 1 ||
            !dof_scene_mirror_unfold(sc, &r2, &hit2, &t2) || !isfinite(t2))
            continue;   /* from l' the point is seen past the mirror's edge */
        {
            double dx = r.origin.x + t * r.dir.x - (r2.origin.x + t2 * r2.dir.x);
            double dy = r.origin.y + t * r.dir.y - (r2.origin.y + t2 * r2.dir.y);
            double dz = r.origin.z + t * r.dir.z - (r2.origin.z + t2 * r2.dir.z);
            double off = sqrt(dx * dx + dy * dy + dz * dz) / zv;
            worst = off > worst ? off : worst;
        }
        tested++;
    }
    printf("mirror: %d samples through the mirror moved to another lens point: worst miss %.3g of "
           "depth\n", tested, worst);
    EXPECT(tested > 300 && worst <= 1e-9, "mirror rule: %d samples, worst %g", tested, worst);
    /* (b) the reconstruction */
    if (!render_reference(sc, &cam, REF_SPP, ref)) {
        EXPECT(0, "mirror: reference");
        dof_scene_free(sc);
        return;
    }
    memset(&st, 0, sizeof st);
    for (seed = 1; seed <= 2; seed++) {
        if (!render_both(sc, &cam, SPP, (uint64_t)seed, NULL, 1, uni, rec, &st)) {
            EXPECT(0, "mirror: render");
            dof_scene_free(sc);
            return;
        }
        add_sums(ref, uni, rec, (size_t)W * H, sums);
        /* the ring outside the mirror's outline (its front face's
         * corner projected: the image spans W/2 +- hx, H/2 +- hy) */
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                const dof_vec3 corner = {0.15, 0.1, 0.8};
                double hx, hy, dx, dy, d, zc;
                if (!dof_camera_project(&cam, corner, &hx, &hy, &zc))
                    continue;
                hx = fabs(hx - W / 2.0);
                hy = fabs(hy - H / 2.0);
                dx = fabs(x + 0.5 - W / 2.0) - hx;
                dy = fabs(y + 0.5 - H / 2.0) - hy;
                d = dx > dy ? dx : dy;
                if (!(d >= 1 && d <= 6))
                    continue;
                for (k = 0; k < 3; k++) {
                    rr += ref[4 * ((size_t)y * W + x) + k];
                    rx += rec[4 * ((size_t)y * W + x) + k];
                }
                nring++;
            }
    }
    /* the sums over two seeds: reference, uniform, reconstruction, and
     * the squared errors */
    printf("mirror at %d spp: means reference %.5f, uniform %+.3f %%, reconstruct %+.3f %%; "
           "RMSE uniform %.5f, reconstruct %.5f; around the mirror (%d pixel renders) %+.3f %%; "
           "%zu pixels kept for a mirror\n", SPP, sums[0] / (6.0 * W * H),
           100 * (sums[1] / sums[0] - 1), 100 * (sums[2] / sums[0] - 1),
           sqrt(sums[3] / (6.0 * W * H)), sqrt(sums[4] / (6.0 * W * H)), nring,
           100 * (rx / rr - 1), st.fallback_pixels);
    EXPECT(fabs(sums[2] / sums[0] - 1) < 0.002,
           "mirror: reconstruction's mean %+.3f %% off the reference", 100 * (sums[2] / sums[0] - 1));
    EXPECT(sums[4] < 0.09 * sums[3],
           "mirror: reconstruction's RMSE %.5f not below 0.3 of uniform's %.5f",
           sqrt(sums[4] / (6.0 * W * H)), sqrt(sums[3] / (6.0 * W * H)));
    EXPECT(nring > 1000 && fabs(rx / rr - 1) < 0.01, "mirror: around its outline %+.3f %% off",
           100 * (rx / rr - 1));
    EXPECT(st.fallback_pixels == 0, "mirror: %zu pixels kept for a mirror", st.fallback_pixels);
    /* from the plan for reconstruction's counts (fewer on the mirror
     * where it shows nothing, more at the bars' blurred edges): the mean
     * within 0.2 % too */
    {
        static uint32_t map[W * H];
        static float prec[W * H * 4];
        dof_render_options po;
        double pm = 0, pr = 0;
        memset(&po, 0, sizeof po);
        po.spp = SPP;
        if (dof_adaptive_plan_reconstruct(sc, &cam, &po, DOF_RECONSTRUCT_DEFAULT_MAX_VIEWS, map, NULL) !=
            DOF_OK)
            EXPECT(0, "mirror: plan");
        for (seed = 1; seed <= 2; seed++) {
            if (!render_counts(sc, &cam, SPP, (uint64_t)seed, map, NULL, 1, uni, prec, NULL, NULL)) {
                EXPECT(0, "mirror: render from the plan");
                break;
            }
            for (i = 0; i < (size_t)W * H; i++)
                for (k = 0; k < 3; k++) {
                    pm += prec[4 * i + (size_t)k];
                    pr += ref[4 * i + (size_t)k];
                }
        }
        printf("mirror from the plan for reconstruction at %d spp: mean %+.3f %%\n", SPP,
               100 * (pm / pr - 1));
        EXPECT(fabs(pm / pr - 1) < 0.002, "mirror from the plan: mean %+.3f %% off the reference",
               100 * (pm / pr - 1));
    }
    /* the last seed again in 3 bands: the same bits */
    if (!render_both(sc, &cam, SPP, 2, NULL, 3, uni, ref, NULL))
        EXPECT(0, "mirror: render in bands");
    else
        EXPECT(memcmp(rec, ref, sizeof rec) == 0, "mirror: 1 and 3 bands differ");
    dof_scene_free(sc);
}

/* 9 (c). A mirror out of focus that shows what lies in focus:
 * scenes/bench/mirror-blurred.pov at 160 x 120, whose mirror box turned
 * 45 degrees shows the lit side wall through its front face and, through
 * its end face (about a pixel wide, blurred over the mirror's 4-6 px),
 * the back wall 6.5 m away unfolded: two windows at one depth, whose
 * contents the content grids hold together.  What the front face shows is
 * in focus, so a content cell holds the same few samples in every view; a
 * sharp content front takes its coverage from their count (as a sharp
 * front in the image takes it from its pixel's own samples), not from
 * whether its neighbours have it (front_inside: inside its image, covered),
 * which would hide what the end face shows.  Two seeds at 16 spp against a
 * 256-spp uniform render: the image mean within 0.2 % and the RMSE below
 * uniform's. */
static void test_mirror_blurred(void)
{
    enum { W = 160, H = 120, SPP = 16, REF_SPP = 256 };
    static float uni[W * H * 4], rec[W * H * 4], ref[W * H * 4];
    dof_scene_options so = sized(W, H);
    dof_scene *sc = NULL;
    dof_error err;
    dof_camera cam;
    dof_reconstruct_stats st;
    double sums[5] = {0, 0, 0, 0, 0};
    int seed;
    if (dof_scene_load("scenes/bench/mirror-blurred.pov", &so, &sc, &err) != DOF_OK)
        sc = NULL;
    if (!sc || dof_scene_make_camera(sc, W, H, &cam) != DOF_OK || !render_reference(sc, &cam, REF_SPP, ref)) {
        EXPECT(0, "blurred mirror: scene or reference");
        if (sc)
            dof_scene_free(sc);
        return;
    }
    memset(&st, 0, sizeof st);
    for (seed = 1; seed <= 2; seed++) {
        if (!render_both(sc, &cam, SPP, (uint64_t)seed, NULL, 1, uni, rec, &st)) {
            EXPECT(0, "blurred mirror: render");
            dof_scene_free(sc);
            return;
        }
        add_sums(ref, uni, rec, (size_t)W * H, sums);
    }
    printf("blurred mirror at %d spp: means reference %.5f, uniform %+.3f %%, reconstruct %+.3f %%; "
           "RMSE uniform %.5f, reconstruct %.5f; %zu pixels kept for a mirror\n", SPP,
           sums[0] / (6.0 * W * H), 100 * (sums[1] / sums[0] - 1), 100 * (sums[2] / sums[0] - 1),
           sqrt(sums[3] / (6.0 * W * H)), sqrt(sums[4] / (6.0 * W * H)), st.fallback_pixels);
    EXPECT(fabs(sums[2] / sums[0] - 1) < 0.002,
           "blurred mirror: reconstruction's mean %+.3f %% off the reference", 100 * (sums[2] / sums[0] - 1));
    EXPECT(sums[4] < sums[3], "blurred mirror: reconstruction's RMSE %.5f not below uniform's %.5f",
           sqrt(sums[4] / (6.0 * W * H)), sqrt(sums[3] / (6.0 * W * H)));
    dof_scene_free(sc);
}

/* The lit wall of the smooth-shading cases (bench/falloff's), parsed for
 * a w x h camera into *cam, and its uniform reference at ref_spp into
 * ref; NULL (and a failed check named by what) when that failed. */
static dof_scene *wall_scene(int w, int h, dof_camera *cam, int ref_spp, float *ref, const char *what)
{
    const char *text = "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 1.4; #declare DOF_Focus = 1.4;\n"
                       "#declare DOF_Eye = <0, 0, 0>; #declare DOF_LookAt = <0, 0, 1>;\n"
                       "#include \"libdof.inc\"\n"
                       "background { rgb 0 }\n"
                       "plane { z, 1 pigment { rgb 0.8 } rotate 60 * y }\n"
                       "light_source { <0.4928, 0.3, 0.7464> color rgb 1.5 }\n";
    dof_scene *sc = parse(text, w, h);
    if (!sc || dof_scene_make_camera(sc, w, h, cam) != DOF_OK || !render_reference(sc, cam, ref_spp, ref)) {
        EXPECT(0, "%s: scene or reference", what);
        if (sc)
            dof_scene_free(sc);
        return NULL;
    }
    return sc;
}

/* Over the n pixels whose kind is DOF_RECON_RESOLVED: the squared errors
 * of a and b against ref added to *sa and *sb, their count to *nres. */
static void resolved_sums(const unsigned char *kinds, const float *ref, const float *a, const float *b,
                          size_t n, double *sa, double *sb, size_t *nres)
{
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        if (kinds[i] != DOF_RECON_RESOLVED)
            continue;
        ++*nres;
        for (k = 0; k < 3; k++) {
            double ea = a[4 * i + k] - ref[4 * i + k], eb = b[4 * i + k] - ref[4 * i + k];
            *sa += ea * ea;
            *sb += eb * eb;
        }
    }
}

/* 11. Smooth shading (docs/reconstruction.md, "Smooth shading"): a lit
 * wall turned 60 degrees (bench/falloff's) in focus at its near, right
 * end and blurred towards its far end, 200 x 150 at f/1.4, focus 1.4 m.
 * In a view, a cell's radiance is the mean of the samples that landed in
 * it, which land anywhere in it: where the radiance has a gradient, the
 * mean scatters with where they fell.  Moved to the cell's centre by the
 * gradient fitted to the pixel's own samples, it does not.  Two seeds at
 * 16 spp against a 256-spp uniform render (jittered: its own error a few
 * hundredths of uniform's at 16): the squared error over the pixels
 * resolved from the views below a third of the zeroth order's (the
 * samples' mean alone; measured 0.090), the whole image's below it
 * (measured 0.89: the pixels kept as their own mean, sharp or near the
 * border, hold most of it), the image mean within 0.05 % of the
 * reference's with either; 1 and 3 bands the same bits. */
static void test_smooth_shading(void)
{
    enum { W = 200, H = 150, SPP = 16, REF_SPP = 256 };
    static float uni[W * H * 4], rec[W * H * 4], rec0[W * H * 4], rec3[W * H * 4],
        ref[W * H * 4];
    static unsigned char kinds[W * H];
    dof_camera cam;
    dof_scene *sc = wall_scene(W, H, &cam, REF_SPP, ref, "smooth shading");
    dof_reconstruct_options ro;
    double sums[5] = {0, 0, 0, 0, 0}, sums0[5] = {0, 0, 0, 0, 0}, res = 0, res0 = 0;
    size_t nres = 0;
    int seed, same = 1;
    if (!sc)
        return;
    for (seed = 1; seed <= 2; seed++) {
        memset(&ro, 0, sizeof ro);
        ro.kinds = kinds;
        ro.first_order = 1;
        if (!render_both(sc, &cam, SPP, (uint64_t)seed, &ro, 1, uni, rec, NULL)) {
            EXPECT(0, "smooth shading: render");
            break;
        }
        ro.first_order = 0;
        ro.kinds = NULL;
        if (!render_both(sc, &cam, SPP, (uint64_t)seed, &ro, 1, uni, rec0, NULL)) {
            EXPECT(0, "smooth shading: render");
            break;
        }
        add_sums(ref, uni, rec, (size_t)W * H, sums);
        add_sums(ref, uni, rec0, (size_t)W * H, sums0);
        resolved_sums(kinds, ref, rec, rec0, (size_t)W * H, &res, &res0, &nres);
        if (seed == 1) {
            memset(&ro, 0, sizeof ro);
            ro.first_order = 1;
            if (!render_both(sc, &cam, SPP, 1, &ro, 3, uni, rec3, NULL) ||
                memcmp(rec3, rec, sizeof rec) != 0)
                same = 0;
        }
    }
    printf("smooth shading at %d spp: means reference %.5f, first order %+.4f %%, zeroth %+.4f %%; "
           "RMSE uniform %.3g, first order %.3g, zeroth %.3g; over the %zu resolved pixels "
           "%.3g against %.3g (ratio %.3f)\n", SPP, sums[0] / (6.0 * W * H),
           100 * (sums[2] / sums[0] - 1), 100 * (sums0[2] / sums0[0] - 1), sqrt(sums[3] / (6.0 * W * H)),
           sqrt(sums[4] / (6.0 * W * H)), sqrt(sums0[4] / (6.0 * W * H)), nres, res, res0, res / res0);
    EXPECT(nres > (size_t)W * H, "smooth shading: only %zu pixels resolved over two renders", nres);
    EXPECT(res < res0 / 3, "smooth shading: resolved pixels' squared error %.3g not below a third of "
           "the zeroth order's %.3g", res, res0);
    EXPECT(sums[4] < sums0[4], "smooth shading: squared error %.3g not below the zeroth order's %.3g",
           sums[4], sums0[4]);
    EXPECT(fabs(sums[2] / sums[0] - 1) < 0.0005 && fabs(sums0[2] / sums0[0] - 1) < 0.0005,
           "smooth shading: means %+.4f %%, %+.4f %% off the reference", 100 * (sums[2] / sums[0] - 1),
           100 * (sums0[2] / sums0[0] - 1));
    EXPECT(same, "smooth shading: 1 and 3 bands differ");
    dof_scene_free(sc);
}

/* Stand-ins on smooth shading: the wall of test_smooth_shading traced
 * with N = 1 and N = 4 samples in every pixel (spp 16; 4 is doftrace's
 * margin at a quarter of spp) and reconstructed, two seeds, against the
 * 256-spp uniform render.  Every pixel's neighbourhood sees one surface,
 * so each is splatted as 16 stand-ins.  A stand-in that took its nearest
 * sample's radiance unchanged showed the surface at that sample's point,
 * not its own: the pixels resolved from the views had 0.064 (N = 1) and
 * 0.097 (N = 4) of the N-sample render's squared error there; moved along
 * the fitted plane of the surface's radiance, 0.0005 and 0.0019.  The test
 * asks below a hundredth, the image's mean within 0.05 %, 1 and 3 bands
 * the same bits. */
static void standins_case(int n_own)
{
    enum { W = 200, H = 150, SPP = 16, REF_SPP = 256 };
    static float uni[W * H * 4], rec[W * H * 4], rec3[W * H * 4], ref[W * H * 4];
    static uint32_t counts[W * H];
    static unsigned char kinds[W * H];
    dof_camera cam;
    dof_scene *sc = wall_scene(W, H, &cam, REF_SPP, ref, "stand-ins");
    dof_reconstruct_options ro;
    double sums[5] = {0, 0, 0, 0, 0}, res = 0, res_own = 0;
    size_t i, nres = 0;
    int seed, same = 1;
    if (!sc)
        return;
    for (i = 0; i < (size_t)W * H; i++)
        counts[i] = (uint32_t)n_own;
    for (seed = 1; seed <= 2; seed++) {
        memset(&ro, 0, sizeof ro);
        ro.kinds = kinds;
        if (!render_counts(sc, &cam, SPP, (uint64_t)seed, counts, &ro, 1, uni, rec, NULL, NULL)) {
            EXPECT(0, "stand-ins: render");
            break;
        }
        add_sums(ref, uni, rec, (size_t)W * H, sums);
        resolved_sums(kinds, ref, rec, uni, (size_t)W * H, &res, &res_own, &nres);
        if (seed == 1 && (!render_counts(sc, &cam, SPP, 1, counts, NULL, 3, uni, rec3, NULL, NULL) ||
                          memcmp(rec3, rec, sizeof rec) != 0))
            same = 0;
    }
    printf("stand-ins on smooth shading, %d sample(s) a pixel at spp %d: means reference %.5f, "
           "the %d-sample render %+.4f %%, reconstruction %+.4f %%; over the %zu resolved pixels "
           "squared error %.3g against the %d-sample render's %.3g (ratio %.4f)\n",
           n_own, SPP, sums[0] / (6.0 * W * H), n_own, 100 * (sums[1] / sums[0] - 1),
           100 * (sums[2] / sums[0] - 1), nres, res, n_own, res_own, res / res_own);
    EXPECT(nres > (size_t)W * H, "stand-ins: only %zu pixels resolved over two renders", nres);
    EXPECT(res < res_own / 100, "stand-ins (%d a pixel): resolved pixels' squared error %.3g not below "
           "a hundredth of the render's own %.3g", n_own, res, res_own);
    EXPECT(fabs(sums[2] / sums[0] - 1) < 0.0005, "stand-ins: mean %+.4f %% off the reference",
           100 * (sums[2] / sums[0] - 1));
    EXPECT(same, "stand-ins: 1 and 3 bands differ");
    dof_scene_free(sc);
}

static void test_standins_smooth(void)
{
    standins_case(1);
    standins_case(4);
}

/* A far card's blurred edge over what lies beyond it (no hit), which
 * moves as the card does, so that the two count as one surface: 320 x
 * 120, the card 50 m away, focus 0.5 m, f/3.5, its edge blurred over
 * about 7 px; the pixels within 12 px of the edge traced with 4 samples
 * (spp 16; the rest 16, as where doftrace's margin meets such an edge),
 * four seeds, against a 256-spp uniform render; each column's mean error
 * over the rows.  Splatted as stand-ins, each copying the sample nearest
 * its lens point, those pixels put the step between card and background
 * at the wrong lens points: the worst column read 0.045 off (and a
 * doftrace render of such a card whose edge lies on the image's border,
 * through its margin, up to 0.030 dark).  Their radiance is no plane, so
 * they are splatted as squares of their share instead: measured 0.0038,
 * and 0.0046 with every pixel at 16 samples, which is noise.  The test
 * asks every column within 0.012. */
static void test_standins_step(void)
{
    enum { W = 320, H = 120, SPP = 16, REF_SPP = 256, SEEDS = 4, EDGE = 224, BAND = 12 };
    static float uni[W * H * 4], rec[W * H * 4], ref[W * H * 4];
    static uint32_t counts[W * H];
    static double col[2][W];
    const char *text = "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 3.5; #declare DOF_Focus = 0.5;\n"
                       "#declare DOF_Eye = <0, 0, 0>; #declare DOF_LookAt = <0, 0, 1>;\n"
                       "#include \"libdof.inc\"\n"
                       "background { rgb 0 }\n"
                       "#declare S_ = DOF_FilmH / (DOF_Focal * image_height) * 50;\n"
                       "box { <-100 * S_, -image_height * S_, 50>, <(224 - image_width / 2) * S_, image_height * S_, 50.001>\n"
                       "  pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } }\n";
    dof_scene *sc = parse(text, W, H);
    dof_camera cam;
    double worst[2] = {0, 0};
    size_t i;
    int pass, seed, x, y;
    if (!sc || dof_scene_make_camera(sc, W, H, &cam) != DOF_OK || !render_reference(sc, &cam, REF_SPP, ref)) {
        EXPECT(0, "step: scene or reference");
        if (sc)
            dof_scene_free(sc);
        return;
    }
    for (pass = 0; pass < 2; pass++) {
        for (i = 0; i < (size_t)W * H; i++)
            counts[i] = pass == 0 && abs((int)(i % W) - EDGE) <= BAND ? 4 : SPP;
        for (seed = 1; seed <= SEEDS; seed++) {
            if (!render_counts(sc, &cam, SPP, (uint64_t)seed, counts, NULL, 1, uni, rec, NULL, NULL)) {
                EXPECT(0, "step: render");
                dof_scene_free(sc);
                return;
            }
            for (y = 0; y < H; y++)
                for (x = 0; x < W; x++)
                    col[pass][x] += (rec[4 * ((size_t)y * W + x)] - ref[4 * ((size_t)y * W + x)]) /
                                    ((double)H * SEEDS);
        }
        for (x = EDGE - 2 * BAND; x <= EDGE + 2 * BAND; x++)
            worst[pass] = fmax(worst[pass], fabs(col[pass][x]));
    }
    printf("a far card's edge, pixels of 4 samples around it: worst column %.4f off (every pixel at 16: "
           "%.4f)\n", worst[0], worst[1]);
    EXPECT(worst[0] < 0.012, "step: a column %.4f off (every pixel at 16: %.4f)", worst[0], worst[1]);
    dof_scene_free(sc);
}

/* Per-pixel counts, one band against a band a row: samples made up for a
 * 24 x 24 camera, each row at a depth whose samples move 0.5 to 2 px (a
 * row within a few of a band reaches its cells only just), some 5 % off
 * it, the last row near, counts of 1 and 7 in a checkerboard at spp 4 (weights 4 and 4/7,
 * spread over squares).  The same bits for every band (a source row
 * skipped by the bound of unweighted samples, or the squares' overlaps
 * rounded from the band's origin, broke this: 2 pixels of these 40 images
 * differed). */
static void test_counts_bands(void)
{
    enum { W = 24, H = 24, S = 4, TRIALS = 40 };
    static float a[W * H * 4], b[W * H * 4];
    static size_t first[W * H + 1];
    static dof_lf_sample smp[W * H * 7];
    dof_camera cam;
    int t, y, differ = 0;
    size_t p, i;
    if (make_camera(&cam, W, H, 2) != DOF_OK) {
        EXPECT(0, "camera");
        return;
    }
    for (t = 0; t < TRIALS; t++) {
        uint64_t st = 1234 + (uint64_t)t;
        double zrow[H];
        dof_reconstruct_options ro;
        first[0] = 0;
        for (p = 0; p < (size_t)W * H; p++)
            first[p + 1] = first[p] + ((p % W + p / W) % 2 ? 7 : 1);
        for (y = 0; y < H; y++) {
            /* its move over the lens, M = 2 sqrt 2 lens_radius |c| */
            double m = 0.5 + 1.5 * lcg(&st), c = m / (2 * sqrt(2.0) * cam.lens_radius);
            double c1 = dof_reconstruct_shift(&cam, 1.0);   /* (1 - 1/F) / pitch */
            zrow[y] = 1.0 / (c * (1.0 - cam.inv_focus) / c1 + cam.inv_focus);
        }
        zrow[H - 1] = 0.3;   /* and a near row, blurred over many */
        for (p = 0; p < (size_t)W * H; p++)
            for (i = first[p]; i < first[p + 1]; i++) {
                double u = lcg(&st), v = lcg(&st), l[2];
                dof_camera_lens_point(&cam, u, v, l);
                smp[i].px = (float)((double)(p % W) + lcg(&st));
                smp[i].py = (float)((double)(p / W) + lcg(&st));
                smp[i].lx = (float)l[0];
                smp[i].ly = (float)l[1];
                smp[i].z = (float)(lcg(&st) < 0.3 ? zrow[p / W] * (1 + 0.05 * lcg(&st)) : zrow[p / W]);
                smp[i].r = (float)lcg(&st);
                smp[i].g = (float)lcg(&st);
                smp[i].b = (float)lcg(&st);
                smp[i].fixed = 0;
            }
        memset(&ro, 0, sizeof ro);
        ro.first = first;
        ro.views = 16;
        ro.seed = (uint64_t)t;
        ro.sharp_px = 1e-9;   /* every pixel resolved */
        if (dof_reconstruct_rows(&cam, smp, S, &ro, 0, H, a, W, NULL) != DOF_OK) {
            EXPECT(0, "reconstruct");
            return;
        }
        for (y = 0; y < H; y++)
            if (dof_reconstruct_rows(&cam, smp, S, &ro, y, y + 1, b + 4 * (size_t)y * W, W, NULL) != DOF_OK) {
                EXPECT(0, "reconstruct a row");
                return;
            }
        for (i = 0; i < (size_t)W * H * 4; i += 4)
            differ += memcmp(a + i, b + i, 3 * sizeof *a) != 0;
    }
    printf("per-pixel counts: one band against a band a row, %d made-up images: %d pixels differ\n",
           TRIALS, differ);
    EXPECT(differ == 0, "per-pixel counts: %d pixels differ between one band and a band a row", differ);
}

/* Bands of equal work (dof_reconstruct_bands): samples made up for a 32 x
 * 32 camera whose top 8 rows lie at a depth blurred over about 6 px and
 * whose other rows lie on the plane of focus (sharp: kept, next to no
 * work), so two bands split inside the top quarter, not at row 16; the
 * image over those bands is one band's to the bit; bad arguments are
 * refused. */
static void test_bands(void)
{
    enum { W = 32, H = 32, S = 4 };
    static dof_lf_sample smp[W * H * S];
    static float a[W * H * 4], b[W * H * 4];
    static size_t first[W * H + 1];
    dof_reconstruct_options ro;
    dof_camera cam;
    uint64_t st = 99;
    double cblur, c1;
    int y[6], k, ok = 1;
    size_t p, i;
    if (make_camera(&cam, W, H, 2) != DOF_OK) {
        EXPECT(0, "camera");
        return;
    }
    /* a depth whose samples move 6 px over the lens (2 radii) */
    cblur = 6.0 / (2 * cam.lens_radius);
    c1 = dof_reconstruct_shift(&cam, 1.0);
    for (p = 0; p < (size_t)W * H; p++)
        for (i = p * S; i < (p + 1) * S; i++) {
            double l[2];
            dof_camera_lens_point(&cam, lcg(&st), lcg(&st), l);
            smp[i].px = (float)((double)(p % W) + lcg(&st));
            smp[i].py = (float)((double)(p / W) + lcg(&st));
            smp[i].lx = (float)l[0];
            smp[i].ly = (float)l[1];
            smp[i].z = (float)(p / W < 8 ? 1.0 / (cblur * (1.0 - cam.inv_focus) / c1 + cam.inv_focus) : 2.0);
            smp[i].r = smp[i].g = smp[i].b = (float)lcg(&st);
            smp[i].fixed = 0;
        }
    memset(&ro, 0, sizeof ro);
    ro.views = 16;
    EXPECT(dof_reconstruct_bands(&cam, smp, S, &ro, 0, H, 2, y) == DOF_OK, "bands: 2");
    printf("bands of equal work: the blurred top quarter over a sharp rest splits at row %d\n", y[1]);
    EXPECT(y[0] == 0 && y[2] == H && y[1] >= 1 && y[1] <= 8,
           "bands: 2 bands split at row %d, not inside the blurred top 8 rows", y[1]);
    EXPECT(dof_reconstruct_bands(&cam, smp, S, &ro, 0, H, 1, y) == DOF_OK && y[0] == 0 && y[1] == H,
           "bands: one band is the image");
    EXPECT(dof_reconstruct_bands(&cam, smp, S, &ro, 4, 20, 2, y) == DOF_OK && y[0] == 4 && y[2] == 20 &&
               y[1] > 4 && y[1] <= 8,
           "bands: rows [4, 20) cut at %d, not inside the blurred rows 4-7", y[1]);
    EXPECT(dof_reconstruct_bands(&cam, smp, S, &ro, 0, H, 5, y) == DOF_OK, "bands: 5");
    for (k = 0; k < 5; k++)
        ok &= y[k] <= y[k + 1];
    EXPECT(ok && y[0] == 0 && y[5] == H, "bands: 5 bands do not cover the image in order");
    /* the image over those bands, against one band */
    if (dof_reconstruct_rows(&cam, smp, S, &ro, 0, H, a, W, NULL) != DOF_OK) {
        EXPECT(0, "reconstruct");
        return;
    }
    for (k = 0; k < 5; k++)
        if (dof_reconstruct_rows(&cam, smp, S, &ro, y[k], y[k + 1], b + 4 * (size_t)y[k] * W, W, NULL) !=
            DOF_OK) {
            EXPECT(0, "reconstruct a band");
            return;
        }
    for (i = 0, k = 0; i < (size_t)W * H * 4; i += 4)
        k += memcmp(a + i, b + i, 3 * sizeof *a) != 0;
    EXPECT(k == 0, "bands: %d pixels differ from one band's", k);
    EXPECT(dof_reconstruct_bands(NULL, smp, S, &ro, 0, H, 2, y) == DOF_ERR_NULL &&
               dof_reconstruct_bands(&cam, NULL, S, &ro, 0, H, 2, y) == DOF_ERR_NULL &&
               dof_reconstruct_bands(&cam, smp, S, &ro, 0, H, 2, NULL) == DOF_ERR_NULL,
           "bands: NULL not refused");
    EXPECT(dof_reconstruct_bands(&cam, smp, S, &ro, 0, H, 0, y) == DOF_ERR_OUT_OF_RANGE &&
               dof_reconstruct_bands(&cam, smp, 0, &ro, 0, H, 2, y) == DOF_ERR_OUT_OF_RANGE &&
               dof_reconstruct_bands(&cam, smp, S, &ro, 4, 2, 2, y) == DOF_ERR_OUT_OF_RANGE &&
               dof_reconstruct_bands(&cam, smp, S, &ro, 0, H + 1, 2, y) == DOF_ERR_OUT_OF_RANGE,
           "bands: 0 bands, 0 spp or rows out of the image not refused");
    /* per-pixel offsets leaving a pixel empty */
    for (p = 0; p <= (size_t)W * H; p++)
        first[p] = p * S;
    first[5] = first[4];
    ro.first = first;
    EXPECT(dof_reconstruct_bands(&cam, smp, S, &ro, 0, H, 2, y) == DOF_ERR_OUT_OF_RANGE,
           "bands: an empty pixel not refused");
}

/* A margin traced beyond the border (dof_camera_margin, as doftrace
 * --margin does it): samples made up for a plane blurred over 8 px whose
 * radiance is linear across its sharp image, a + b x0 (x0 where the lens
 * centre sees the sample), so that every pixel's exact value is a + b at
 * its centre.  Reconstructed from the image's samples alone, the pixels
 * near the border take part of their lens from their own few samples; with
 * a margin of 10 px traced at a quarter of spp (per-pixel counts, each
 * margin sample weighing 4) they take it from the views: fewer such
 * pixels, and a lower RMSE over the border's band. */
static void margin_case(const dof_camera *cam, int m, int spp, int margin_spp, double *rmse,
                        size_t *partial)
{
    enum { MAXPX = 80 * 64 };
    static dof_lf_sample smp[MAXPX * 16];
    static size_t first[MAXPX + 1];
    static float out[MAXPX * 4];
    static unsigned char kinds[MAXPX];
    dof_camera ext;
    dof_reconstruct_options ro;
    const double c = 8.0 / (2 * cam->lens_radius), c1 = dof_reconstruct_shift(cam, 1.0);
    const double z = 1.0 / (c * (1.0 - cam->inv_focus) / c1 + cam->inv_focus);
    double e2 = 0;
    uint64_t st = 5;
    size_t p, i, n = 0;
    int w, h, x, y;
    dof_camera_margin(cam, m, &ext);
    w = ext.width;
    h = ext.height;
    first[0] = 0;
    for (p = 0; p < (size_t)w * h; p++) {
        int px = (int)(p % (size_t)w), py = (int)(p / (size_t)w);
        int in = px >= m && px < w - m && py >= m && py < h - m;
        first[p + 1] = first[p] + (size_t)(in ? spp : margin_spp);
        for (i = first[p]; i < first[p + 1]; i++, n++) {
            double l[2];
            dof_camera_lens_point(&ext, lcg(&st), lcg(&st), l);
            smp[i].px = (float)(px + lcg(&st));
            smp[i].py = (float)(py + lcg(&st));
            smp[i].lx = (float)l[0];
            smp[i].ly = (float)l[1];
            smp[i].z = (float)z;
            /* x0 = px + c lx, in the image's own pixels */
            smp[i].r = smp[i].g = smp[i].b = (float)(0.2 + 0.01 * (smp[i].px + dof_reconstruct_shift(&ext, z) * smp[i].lx - m));
            smp[i].fixed = 0;
        }
    }
    memset(&ro, 0, sizeof ro);
    ro.first = first;
    ro.views = 16;
    ro.kinds = kinds;
    if (dof_reconstruct_rows(&ext, smp, spp, &ro, m, m + cam->height, out, (size_t)w, NULL) != DOF_OK) {
        EXPECT(0, "margin: reconstruct");
        return;
    }
    /* the image's pixels near the border (the margin's columns are
     * reconstructed too, and not counted); the band within 8 px of it */
    *partial = 0;
    for (y = 0, n = 0; y < cam->height; y++)
        for (x = 0; x < cam->width; x++) {
            double want = 0.2 + 0.01 * (x + 0.5), d;
            unsigned char k = kinds[(size_t)y * w + (size_t)(x + m)];
            *partial += k == DOF_RECON_PARTIAL || k == DOF_RECON_BORDER;
            if (x >= 8 && x < cam->width - 8 && y >= 8 && y < cam->height - 8)
                continue;
            d = out[4 * ((size_t)y * w + (size_t)(x + m))] - want;
            e2 += d * d;
            n++;
        }
    *rmse = sqrt(e2 / (double)n);
}

/* A render over a margin with sample_dx = sample_dy = m draws, for the
 * image's pixels, the samples a render of the image alone draws: the same
 * lens points and radiance, positions moved by m; without the shift they
 * are others. */
static int margin_samples_agree(int dx, double *worst_pos)
{
    enum { W = 24, H = 16, S = 9, M = 5, TW = W + 2 * M, TH = H + 2 * M };
    static const char *text = CARD_SCENE
        "sphere { <0.3, 0.1, 3>, 0.4 pigment { rgb <0.2, 0.9, 0.4> } }\n";
    static float pix[TW * TH * 4];
    static uint32_t counts[TW * TH];
    static size_t first[TW * TH + 1];
    static dof_lf_sample a[W * H * S], b[TW * TH * S];
    dof_scene *sc = parse(text, W, H);
    dof_camera cam, ext;
    dof_render_options o;
    int x, y, k, same = 1;
    *worst_pos = 0;
    if (dof_scene_make_camera(sc, W, H, &cam) != DOF_OK || dof_camera_margin(&cam, M, &ext) != DOF_OK) {
        dof_scene_free(sc);
        return -1;
    }
    memset(&o, 0, sizeof o);
    o.spp = S;
    o.seed = 11;
    o.samples = a;
    if (dof_render_tile(sc, &cam, &o, 0, 0, W, H, pix, W) != DOF_OK) {
        dof_scene_free(sc);
        return -1;
    }
    first[0] = 0;
    for (k = 0; k < TW * TH; k++) {
        x = k % TW;
        y = k / TW;
        counts[k] = x >= M && x < M + W && y >= M && y < M + H ? S : 3;
        first[k + 1] = first[k] + counts[k];
    }
    o.adaptive = 1;
    o.spp_map = counts;
    o.sample_first = first;
    o.samples = b;
    o.sample_dx = o.sample_dy = dx;
    if (dof_render_tile(sc, &ext, &o, 0, 0, TW, TH, pix, TW) != DOF_OK) {
        dof_scene_free(sc);
        return -1;
    }
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            for (k = 0; k < S; k++) {
                const dof_lf_sample *p = a + ((size_t)y * W + (size_t)x) * S + k;
                const dof_lf_sample *q = b + first[(size_t)(y + M) * TW + (size_t)(x + M)] + k;
                double dp = fabs(q->px - M - p->px) + fabs(q->py - M - p->py);
                if (dp > *worst_pos)
                    *worst_pos = dp;
                same &= p->lx == q->lx && p->ly == q->ly && p->r == q->r && p->g == q->g &&
                        p->b == q->b && p->z == q->z && p->fixed == q->fixed;
            }
    dof_scene_free(sc);
    return same;
}

static void test_margin(void)
{
    dof_camera cam;
    double r0, r1;
    size_t k0, k1;
    if (make_camera(&cam, 60, 44, 2) != DOF_OK) {
        EXPECT(0, "camera");
        return;
    }
    {
        double pos0, pos1;
        int with = margin_samples_agree(5, &pos1), without = margin_samples_agree(0, &pos0);
        printf("margin: the image's samples with sample_dx = sample_dy = 5 %s the image's own "
               "(positions within %.2g of +5); without the shift %s\n",
               with == 1 ? "are" : "are not", pos1, without == 1 ? "the same" : "others");
        EXPECT(with == 1 && pos1 < 1e-5, "margin: the shifted sample numbers do not give the image's samples");
        EXPECT(without == 0, "margin: without the shift the samples are the same (the test cannot tell)");
    }
    margin_case(&cam, 0, 4, 4, &r0, &k0);
    margin_case(&cam, 10, 4, 1, &r1, &k1);
    printf("margin: the border's band of a plane blurred over 8 px: RMSE %.5f without a margin, "
           "%.5f with 10 px at a quarter of spp; %zu and %zu pixels near the border took part of "
           "the lens from their own samples\n", r0, r1, k0, k1);
    EXPECT(k1 * 4 < k0, "margin: %zu pixels still near the border against %zu", k1, k0);
    EXPECT(r1 < 0.6 * r0, "margin: the border's band RMSE %.5f, not below 0.6 of %.5f", r1, r0);
}

/* The area of the pixel [0,1)^2 grown by the blur kernel of shift c: the
 * convex hull (monotone chain) of the pixel's corners each moved by c
 * times the lens points the camera's own lens map gives on a 97 x 97 grid
 * of the unit square, its border included: independent of the library's
 * vertex tables. */
static int by_xy(const void *a, const void *b)
{
    const double *p = a, *q = b;
    return p[0] < q[0] ? -1 : p[0] > q[0] ? 1 : p[1] < q[1] ? -1 : p[1] > q[1];
}

static double hull_reach(const dof_camera *cam, double c)
{
    enum { M = 97, P = 4 * M * M };
    static double pt[P][2], h[P + 1][2];
    int n = 0, i, j, k = 0, lower;
    double a = 0;
    for (i = 0; i < M; i++)
        for (j = 0; j < M; j++) {
            double u = fmin((double)i / (M - 1), 0x1.fffffffffffffp-1);
            double v = fmin((double)j / (M - 1), 0x1.fffffffffffffp-1), l[2];
            int corner;
            dof_camera_lens_point(cam, u, v, l);
            for (corner = 0; corner < 4; corner++) {
                pt[n][0] = (corner & 1) + c * l[0];
                pt[n][1] = (corner >> 1) + c * l[1];
                n++;
            }
        }
    qsort(pt, (size_t)n, sizeof pt[0], by_xy);
#define TURN(o, p, q) (((p)[0] - (o)[0]) * ((q)[1] - (o)[1]) - ((p)[1] - (o)[1]) * ((q)[0] - (o)[0]))
    for (i = 0; i < n; i++) {
        while (k >= 2 && TURN(h[k - 2], h[k - 1], pt[i]) <= 0)
            k--;
        h[k][0] = pt[i][0];
        h[k++][1] = pt[i][1];
    }
    for (i = n - 2, lower = k + 1; i >= 0; i--) {
        while (k >= lower && TURN(h[k - 2], h[k - 1], pt[i]) <= 0)
            k--;
        h[k][0] = pt[i][0];
        h[k++][1] = pt[i][1];
    }
#undef TURN
    for (i = 0; i + 1 < k; i++)
        a += h[i][0] * h[i + 1][1] - h[i + 1][0] * h[i][1];
    return fabs(a) / 2;
}

/* dof_reconstruct_pixel_reach and dof_reconstruct_reach_sums: the area
 * against the hull of the camera's own lens points, for a disk, a turned
 * square and a turned hexagon; the nearer of two surfaces; the fallbacks
 * and a pinhole at 1; the sums on samples of known variance. */
static void test_reach(void)
{
    static const dof_aperture_shape shapes[3] = {DOF_APERTURE_DISK, DOF_APERTURE_SQUARE,
                                                 DOF_APERTURE_POLYGON};
    static const char *names[3] = {"disk", "square", "hexagon"};
    enum { S = 4 };
    dof_lf_sample s[S];
    int a, i;
    double worst = 0;
    memset(s, 0, sizeof s);
    for (a = 0; a < 3; a++) {
        dof_camera cam;
        double zs[3] = {0.6, 1.1, 7.0}, g, want;
        int j;
        if (make_lens_camera(&cam, 160, 120, 2.8, 2.0, shapes[a], a == 2 ? 6 : 0, a ? 0.3 : 0) !=
            DOF_OK) {
            EXPECT(0, "reach: camera %s", names[a]);
            continue;
        }
        for (j = 0; j < 3; j++) {
            /* one surface, flat */
            for (i = 0; i < S; i++)
                s[i].z = (float)zs[j];
            g = dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_RESOLVED);
            want = hull_reach(&cam, dof_reconstruct_shift(&cam, zs[j]));
            worst = fmax(worst, fabs(g / want - 1));
            EXPECT(fabs(g / want - 1) < 1e-4, "reach %s at z %.1f: %.6f, the hull's %.6f", names[a],
                   zs[j], g, want);
            EXPECT(dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_PARTIAL) == g,
                   "reach %s: a pixel near the border reaches otherwise", names[a]);
        }
        printf("reach %s: %.2f, %.2f, %.2f px at 0.6, 1.1 and 7 m (blurs %.1f, %.1f, %.1f px "
               "across)\n", names[a], hull_reach(&cam, dof_reconstruct_shift(&cam, 0.6)),
               hull_reach(&cam, dof_reconstruct_shift(&cam, 1.1)),
               hull_reach(&cam, dof_reconstruct_shift(&cam, 7.0)),
               fabs(dof_reconstruct_shift(&cam, 0.6)) * 2 * cam.lens_radius,
               fabs(dof_reconstruct_shift(&cam, 1.1)) * 2 * cam.lens_radius,
               fabs(dof_reconstruct_shift(&cam, 7.0)) * 2 * cam.lens_radius);
        /* two surfaces, the near one less blurred than the far: the near's;
         * and the near one more blurred: the near's again */
        s[0].z = s[1].z = 1.5f;
        s[2].z = s[3].z = 40.0f;
        g = dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_RESOLVED);
        want = hull_reach(&cam, dof_reconstruct_shift(&cam, 1.5));
        EXPECT(fabs(g / want - 1) < 1e-4 && g < hull_reach(&cam, dof_reconstruct_shift(&cam, 40.0)),
               "reach %s, two surfaces: %.4f, the near one's %.4f", names[a], g, want);
        s[0].z = s[1].z = 0.6f;
        s[2].z = s[3].z = 2.5f;
        g = dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_RESOLVED);
        want = hull_reach(&cam, dof_reconstruct_shift(&cam, 0.6));
        EXPECT(fabs(g / want - 1) < 1e-4, "reach %s, a blurred surface in front: %.4f, want %.4f",
               names[a], g, want);
        /* a slanted surface (depths within 2 %): the more blurred end's */
        s[0].z = s[1].z = 3.0f;
        s[2].z = s[3].z = 3.05f;
        g = dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_RESOLVED);
        want = hull_reach(&cam, dof_reconstruct_shift(&cam, 3.05));
        EXPECT(fabs(g / want - 1) < 1e-4, "reach %s, a slanted surface: %.4f, want %.4f", names[a], g,
               want);
        /* in focus: the pixel alone; the kept kinds: 1 */
        for (i = 0; i < S; i++)
            s[i].z = 2.0f;
        g = dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_RESOLVED);
        EXPECT(fabs(g - 1) < 1e-6, "reach %s in focus: %.9f", names[a], g);
        /* a flat mirror's window alone: what it shows, whatever the
         * window's blur (in focus showing 7 m; at 0.6 m showing what lies
         * in focus); half the pixel beside a window at 0.6 m showing 7 m:
         * the larger, what it shows */
        for (i = 0; i < S; i++) {
            s[i].fixed = DOF_LF_MIRROR;
            s[i].zv = 7.0f;
        }
        g = dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_RESOLVED);
        want = hull_reach(&cam, dof_reconstruct_shift(&cam, 7.0));
        EXPECT(fabs(g / want - 1) < 1e-4, "reach %s, a window in focus: %.4f, want %.4f", names[a], g,
               want);
        for (i = 0; i < S; i++) {
            s[i].z = 0.6f;
            s[i].zv = 2.0f;
        }
        g = dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_RESOLVED);
        EXPECT(fabs(g - 1) < 1e-6, "reach %s, a blurred window showing what is in focus: %.6f",
               names[a], g);
        s[2].fixed = s[3].fixed = 0;
        s[2].z = s[3].z = 2.0f;
        s[0].zv = s[1].zv = 7.0f;
        g = dof_reconstruct_pixel_reach(&cam, s, S, DOF_RECON_RESOLVED);
        want = fmax(hull_reach(&cam, dof_reconstruct_shift(&cam, 0.6)),
                    hull_reach(&cam, dof_reconstruct_shift(&cam, 7.0)));
        EXPECT(fabs(g / want - 1) < 1e-4, "reach %s, a window's edge: %.4f, want %.4f", names[a], g,
               want);
        for (i = 0; i < S; i++) {
            s[i].fixed = 0;
            s[i].zv = 0;
            s[i].z = 2.0f;
        }
        for (i = 0; i < S; i++)
            s[i].z = 0.6f;
        for (i = DOF_RECON_FIXED; i <= DOF_RECON_UNIFORM; i++)
            EXPECT(dof_reconstruct_pixel_reach(&cam, s, S, (unsigned char)i) == 1.0 ||
                       i == DOF_RECON_PARTIAL,
                   "reach %s: kind %d not 1", names[a], i);
    }
    printf("reach: within %.2g of the hull of the camera's lens points\n", worst);
    {
        dof_camera pin, cam;
        EXPECT(make_lens_camera(&pin, 64, 48, 0, 0, DOF_APERTURE_DISK, 0, 0) == DOF_OK &&
                   dof_reconstruct_pixel_reach(&pin, s, S, DOF_RECON_RESOLVED) == 1.0,
               "reach: a pinhole not 1");
        EXPECT(make_camera(&cam, 64, 48, 2.0) == DOF_OK, "reach: camera");
        EXPECT(dof_reconstruct_pixel_reach(NULL, s, S, 0) == -1 &&
                   dof_reconstruct_pixel_reach(&cam, NULL, S, 0) == -1 &&
                   dof_reconstruct_pixel_reach(&cam, s, 0, 0) == -1,
               "reach: NULL or no sample accepted");
        for (i = 0; i < S; i++)
            s[i].z = 0;
        EXPECT(dof_reconstruct_pixel_reach(&cam, s, S, 0) == 1.0, "reach: no valid depth not 1");
        {
            /* samples that hit nothing move as at infinity: that blur's area */
            double g, want = hull_reach(&cam, dof_reconstruct_shift(&cam, INFINITY));
            for (i = 0; i < S; i++)
                s[i].z = INFINITY;
            g = dof_reconstruct_pixel_reach(&cam, s, S, 0);
            EXPECT(fabs(g / want - 1) < 1e-4 && g > 1, "reach at infinity: %.5f, the hull's %.5f", g, want);
        }
        {
            /* the sums: pixels of known variance, each with its reach */
            enum { N = 4 };
            static const float val[N][S] = {{0, 1, 0, 1}, {0, 2, 0, 2}, {0, 0, 0, 4}, {3, 3, 3, 3}};
            static const float z[N] = {0.5f, 2.0f, 0.4f, 0.5f};
            static const double var[N] = {1.0 / 12, 1.0 / 3, 1, 0};
            unsigned char kinds[N] = {DOF_RECON_RESOLVED, DOF_RECON_PARTIAL, DOF_RECON_RESOLVED,
                                      DOF_RECON_RESOLVED};
            dof_lf_sample px[N * S];
            double sums[2], want0 = 0, want1 = 0, lo[2], hi[2], keep[2] = {5, 5};
            size_t first[N + 1];
            memset(px, 0, sizeof px);
            for (i = 0; i < N * S; i++) {
                px[i].r = px[i].g = px[i].b = val[i / S][i % S];
                px[i].z = z[i / S];
            }
            for (i = 0; i < N; i++) {
                want1 += var[i];
                want0 += var[i] / dof_reconstruct_pixel_reach(&cam, px + i * S, S, kinds[i]);
                first[i] = (size_t)i * S;
            }
            first[N] = N * S;
            EXPECT(dof_reconstruct_reach_sums(&cam, px, S, NULL, kinds, N, sums) == DOF_OK &&
                       fabs(sums[0] - want0) < 1e-12 && fabs(sums[1] - want1) < 1e-12 &&
                       sums[0] < 0.5 * sums[1],
                   "reach sums %.9f, %.9f, want %.9f, %.9f", sums[0], sums[1], want0, want1);
            printf("reach sums: at most %.3gx fewer rays on four pixels of known variance\n",
                   sums[1] / sums[0]);
            EXPECT(dof_reconstruct_reach_sums(&cam, px, 0, first, kinds, 1, lo) == DOF_OK &&
                       dof_reconstruct_reach_sums(&cam, px, 0, first + 1, kinds + 1, N - 1, hi) == DOF_OK &&
                       fabs(lo[0] + hi[0] - sums[0]) < 1e-12 && fabs(lo[1] + hi[1] - sums[1]) < 1e-12,
                   "reach sums over two ranges do not add to the whole's");
            kinds[0] = DOF_RECON_SHARP;
            EXPECT(dof_reconstruct_reach_sums(&cam, px, S, NULL, kinds, N, lo) == DOF_OK &&
                       fabs(lo[0] - (want0 - var[0] / dof_reconstruct_pixel_reach(&cam, px, S, 0) + var[0])) < 1e-12,
                   "reach sums: a kept pixel not counted at its own variance");
            first[2] = first[1];
            EXPECT(dof_reconstruct_reach_sums(NULL, px, S, NULL, kinds, N, keep) == DOF_ERR_NULL &&
                       dof_reconstruct_reach_sums(&cam, NULL, S, NULL, kinds, N, keep) == DOF_ERR_NULL &&
                       dof_reconstruct_reach_sums(&cam, px, S, NULL, NULL, N, keep) == DOF_ERR_NULL &&
                       dof_reconstruct_reach_sums(&cam, px, S, NULL, kinds, N, NULL) == DOF_ERR_NULL &&
                       dof_reconstruct_reach_sums(&cam, px, 0, NULL, kinds, N, keep) == DOF_ERR_OUT_OF_RANGE &&
                       dof_reconstruct_reach_sums(&cam, px, 0, first, kinds, N, keep) == DOF_ERR_OUT_OF_RANGE &&
                       keep[0] == 5 && keep[1] == 5,
                   "reach sums: a NULL, spp 0 or an empty pixel accepted, or the sums touched");
        }
    }
}

/* A pixel whose own few samples lie farther apart in depth than one
 * surface's (a receding floor at 4 spp) is resolved where its eight
 * neighbours' depths fill the gaps: made-up samples, 4 a pixel, in three
 * parts.  On the left a surface whose inverse depths step by 0.6 /m
 * within a pixel (from 0.33 to 1.5 m: more than same_surface's MERGE_PX
 * apart in every view, 1.9 px a 1/m here), each pixel's steps shifted by
 * a ninth of a step from its neighbours' (so the nine pixels' depths step
 * by 0.067 /m, well within it); in the middle three surfaces apart in
 * every pixel (0.4, 0.7 and 9 m), which a cell's three layers hold; on
 * the right four (0.4, 0.7, 1.2 and 9 m).  dof_reconstruct_own_kind calls
 * the left and the right complex and the middle not; the rows resolve the
 * left and the middle (every pixel they do not judge by the border) and
 * keep the right (but each part's first column, beside the part before
 * it, whose depths may join its own: the left's from 0.33 to 1.5 m join
 * 0.4 and 0.7 m into one surface). */
static void test_complex_bridged(void)
{
    enum { W = 72, H = 16, SPP = 4, PART = W / 3 };
    static dof_lf_sample s[W * H * SPP];
    static float out[W * H * 4];
    static unsigned char kinds[W * H];
    dof_camera cam;
    dof_reconstruct_options ro;
    int x, y, k, n[3] = {0, 0, 0}, own_complex[3] = {0, 0, 0}, resolved[3] = {0, 0, 0},
                 complex[3] = {0, 0, 0};
    if (make_camera(&cam, W, H, 2.0) != DOF_OK) {
        EXPECT(0, "bridged: camera");
        return;
    }
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            for (k = 0; k < SPP; k++) {
                dof_lf_sample *q = &s[((size_t)y * W + (size_t)x) * SPP + (size_t)k];
                double u = (k % 2 + 0.5) / 2, v = (k / 2 + 0.5) / 2, r = cam.lens_radius * sqrt(u);
                static const float three[SPP] = {0.4f, 0.7f, 9.0f, 9.0f}, four[SPP] = {0.4f, 0.7f, 1.2f, 9.0f};
                q->px = (float)(x + u);
                q->py = (float)(y + v);
                q->lx = (float)(r * cos(6.283185307179586 * v));
                q->ly = (float)(r * sin(6.283185307179586 * v));
                q->r = q->g = q->b = (float)(0.3 + 0.1 * k);
                q->fixed = 0;
                q->z = x < PART       ? (float)(1.0 / (3.0 - 0.6 * (k + ((x % 3) + 3 * (y % 3)) / 9.0)))
                       : x < 2 * PART ? three[k]
                                      : four[k];
            }
    memset(&ro, 0, sizeof ro);
    ro.kinds = kinds;
    if (dof_reconstruct_rows(&cam, s, SPP, &ro, 0, H, out, W, NULL) != DOF_OK) {
        EXPECT(0, "bridged: reconstruction");
        return;
    }
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            const size_t p = (size_t)y * W + (size_t)x;
            int part = x / PART;
            if (kinds[p] == DOF_RECON_BORDER || kinds[p] == DOF_RECON_PARTIAL || (part && x % PART == 0))
                continue;
            n[part]++;
            own_complex[part] += dof_reconstruct_own_kind(&cam, s + p * SPP, SPP, NULL) == DOF_RECON_COMPLEX;
            resolved[part] += kinds[p] == DOF_RECON_RESOLVED;
            complex[part] += kinds[p] == DOF_RECON_COMPLEX;
        }
    printf("bridged: a surface stepping 0.6 /m within a pixel: %d of %d pixels complex by their own "
           "samples, %d resolved; three surfaces: %d of %d complex by their own, %d resolved; four: "
           "%d of %d complex by their own, %d kept complex\n",
           own_complex[0], n[0], resolved[0], own_complex[1], n[1], resolved[1], own_complex[2], n[2],
           complex[2]);
    EXPECT(n[0] > 100 && own_complex[0] == n[0] && resolved[0] == n[0],
           "bridged: of %d pixels of the stepped surface %d complex by their own samples, %d resolved",
           n[0], own_complex[0], resolved[0]);
    EXPECT(n[1] > 100 && own_complex[1] == 0 && resolved[1] == n[1],
           "bridged: of %d pixels of three surfaces %d complex by their own samples, %d resolved",
           n[1], own_complex[1], resolved[1]);
    EXPECT(n[2] > 100 && own_complex[2] == n[2] && complex[2] == n[2],
           "bridged: of %d pixels of four surfaces %d complex by their own samples, %d kept complex",
           n[2], own_complex[2], complex[2]);
}

/* dof_reconstruct_own_kind: on made-up samples of seven bands of columns
 * (in focus; one surface blurred; two surfaces; three; one sample that
 * cannot move; four surfaces; blurred by just over a pixel), every pixel
 * dof_reconstruct_rows does not judge by the border (kinds 3 and 5) has
 * the kind the rows gave it, with the default sharp_px and with 40 px;
 * each band its expected kind (three surfaces resolved, a cell keeping
 * three layers; four complex); and the refusals. */
static void test_own_kind(void)
{
    enum { W = 56, H = 32, SPP = 16, NB = 7 };
    static dof_lf_sample s[W * H * SPP];
    static float out[W * H * 4];
    static unsigned char kinds[W * H];
    static const int want[NB] = {DOF_RECON_SHARP, DOF_RECON_RESOLVED, DOF_RECON_RESOLVED,
                                 DOF_RECON_RESOLVED, DOF_RECON_FIXED, DOF_RECON_COMPLEX,
                                 DOF_RECON_RESOLVED};
    dof_camera cam;
    dof_reconstruct_options ro;
    double sharp[2] = {0, 40};
    int x, y, k, pass, compared[NB] = {0}, bad_band = 0;
    if (make_camera(&cam, W, H, 2.0) != DOF_OK) {
        EXPECT(0, "own kind: camera");
        return;
    }
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            for (k = 0; k < SPP; k++) {
                dof_lf_sample *q = &s[((size_t)y * W + (size_t)x) * SPP + (size_t)k];
                double u = (k % 4 + 0.5) / 4, v = (k / 4 + 0.5) / 4, r = cam.lens_radius * sqrt(u);
                int band = x / 8;
                q->px = (float)(x + u);
                q->py = (float)(y + v);
                q->lx = (float)(r * cos(6.283185307179586 * v));
                q->ly = (float)(r * sin(6.283185307179586 * v));
                q->r = q->g = q->b = (float)(0.2 + 0.05 * k);
                q->fixed = 0;
                /* blurs (px across) 3.6 at 0.5 m, 4.8 at 0.4, 2.2 at 0.7,
                 * 0.9 at 8 and 9, 1.05 at 1.06: some of its samples move
                 * more than a pixel over the lens, others less; 1.2 m
                 * lies apart from 0.7 and 9 m by more than MERGE_PX */
                q->z = band == 0   ? 2.0f
                       : band == 1 ? 0.5f
                       : band == 2 ? (k % 2 ? 8.0f : 0.5f)
                       : band == 3 ? (k % 3 == 0 ? 0.4f : k % 3 == 1 ? 0.7f : 9.0f)
                       : band == 4 ? 0.5f
                       : band == 5 ? (k % 4 == 0 ? 0.4f : k % 4 == 1 ? 0.7f : k % 4 == 2 ? 1.2f : 9.0f)
                                   : 1.06f;
                if (band == 4 && k == 5)
                    q->fixed = 1;
            }
    for (pass = 0; pass < 2; pass++) {
        int bad = 0, n = 0;
        memset(&ro, 0, sizeof ro);
        ro.sharp_px = sharp[pass];
        ro.kinds = kinds;
        if (dof_reconstruct_rows(&cam, s, SPP, &ro, 0, H, out, W, NULL) != DOF_OK) {
            EXPECT(0, "own kind: reconstruction, sharp_px %g", sharp[pass]);
            return;
        }
        ro.kinds = NULL;
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                const size_t p = (size_t)y * W + (size_t)x;
                int own = dof_reconstruct_own_kind(&cam, s + p * SPP, SPP, &ro);
                if (kinds[p] == DOF_RECON_BORDER || kinds[p] == DOF_RECON_PARTIAL)
                    continue;
                n++;
                bad += own != kinds[p];
                if (pass == 0) {
                    compared[x / 8]++;
                    bad_band += own != want[x / 8];
                } else
                    bad_band += own != (x / 8 == 4 ? DOF_RECON_FIXED : DOF_RECON_SHARP);
            }
        printf("own kind, sharp_px %g: %d of %d pixels judged as the rows judged them\n",
               sharp[pass], n - bad, n);
        EXPECT(bad == 0 && n > W * H / 2, "own kind, sharp_px %g: %d of %d pixels differ from the "
               "rows' kinds", sharp[pass], bad, n);
    }
    for (k = 0; k < NB; k++)
        EXPECT(compared[k] >= 8 * H / 2, "own kind: band %d has %d pixels judged", k, compared[k]);
    EXPECT(bad_band == 0, "own kind: %d pixels not of their band's kind", bad_band);
    /* refusals */
    EXPECT(dof_reconstruct_own_kind(NULL, s, SPP, NULL) == -1 &&
           dof_reconstruct_own_kind(&cam, NULL, SPP, NULL) == -1 &&
           dof_reconstruct_own_kind(&cam, s, 0, NULL) == -1 &&
           dof_reconstruct_own_kind(&cam, s, DOF_MAX_SAMPLES + 1, NULL) == -1,
           "own kind: NULL, no samples or too many accepted");
    memset(&ro, 0, sizeof ro);
    ro.depth_tolerance = 0.9;
    EXPECT(dof_reconstruct_own_kind(&cam, s, SPP, &ro) == -1, "own kind: a tolerance of 0.9 accepted");
    s[3].r = NAN;
    EXPECT(dof_reconstruct_own_kind(&cam, s, SPP, NULL) == -1, "own kind: a NaN radiance accepted");
    s[3].r = 0.5f;
    s[3].z = 0;
    EXPECT(dof_reconstruct_own_kind(&cam, s, SPP, NULL) == -1, "own kind: depth 0 accepted");
    s[3].z = 2.0f;
    EXPECT(dof_reconstruct_own_kind(&cam, s, SPP, NULL) == DOF_RECON_SHARP, "own kind: mended sample");
}

int main(void)
{
    test_defaults();
    test_kept_share();
    test_reach();
    test_own_kind();
    test_complex_bridged();
    test_counts_api();
    test_counts_bands();
    test_bands();
    test_margin();
    test_rule();
    test_stay();
    test_card();
    test_occlusion();
    test_hidden();
    test_mirror();
    test_mirror_blurred();
    test_smooth_shading();
    test_standins_smooth();
    test_standins_step();
    if (failed) {
        fprintf(stderr, "test_reconstruct: FAILED\n");
        return 1;
    }
    printf("test_reconstruct: all passed\n");
    return 0;
}
