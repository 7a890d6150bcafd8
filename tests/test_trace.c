/* The tracer and render loop: the hierarchy finds what brute force finds,
 * shading follows POV-Ray's rules, tiles are independent. */
#include "check.h"
#include "dof_scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Options for a w x h image, with the project's include path scenes/. */
static dof_scene_options sized(int w, int h)
{
    static const char *dirs[] = {"scenes"};
    dof_scene_options o;
    memset(&o, 0, sizeof o);
    o.width = w;
    o.height = h;
    o.include_dirs = dirs;
    o.n_include_dirs = 1;
    return o;
}

static dof_scene *parse(const char *text)
{
    dof_scene *sc = NULL;
    dof_error err;
    dof_scene_options o = sized(64, 48);
    if (dof_scene_parse("test.pov", text, strlen(text), &o, &sc, &err) != DOF_OK) {
        char buf[800];
        dof_error_format(&err, buf, sizeof buf);
        check_fail(__FILE__, __LINE__, "parse: %s", buf);
        return NULL;
    }
    return sc;
}

/* A scene file of the project, read for a w x h image. */
static dof_scene *load(const char *path, int w, int h)
{
    dof_scene *sc = NULL;
    dof_error err;
    dof_scene_options o = sized(w, h);
    CHECK_INT(dof_scene_load(path, &o, &sc, &err), DOF_OK);
    return sc;
}

static double rnd(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * 0x1.0p-53;
}

static void hierarchy_finds_what_brute_force_finds(void)
{
    /* 2000 random spheres and rotated boxes plus a plane; 20000 random rays
     * from inside and outside the cloud: the same object, face and t. */
    size_t cap = 2000 * 160 + 1000, n = 0;
    char *text = malloc(cap);
    unsigned long long s = 99;
    int i, bad = 0;
    dof_scene *sc, *bf;
    n += (size_t)snprintf(text + n, cap - n, "#version 3.7;\nplane { <0,1,0>, -20 }\n");
    for (i = 0; i < 2000; i++) {
        double x = 40 * rnd(&s) - 20, y = 40 * rnd(&s) - 20, z = 40 * rnd(&s) - 20;
        if (i % 2)
            n += (size_t)snprintf(text + n, cap - n, "sphere { <%.6f,%.6f,%.6f>, %.6f }\n", x, y, z,
                                  0.05 + 0.5 * rnd(&s));
        else
            n += (size_t)snprintf(text + n, cap - n,
                                  "box { <-0.3,-0.2,-0.1>, <0.3,0.2,0.1> rotate <%.3f,%.3f,%.3f> "
                                  "translate <%.6f,%.6f,%.6f> }\n",
                                  360 * rnd(&s), 360 * rnd(&s), 360 * rnd(&s), x, y, z);
    }
    /* the same scene twice: with its hierarchy, and without (brute force) */
    sc = parse(text);
    bf = parse(text);
    free(text);
    if (!sc || !bf) {
        dof_scene_free(sc);
        dof_scene_free(bf);
        return;
    }
    CHECK(dof_scene_has_accel(sc));
    dof_scene_drop_accel(bf);
    CHECK(!dof_scene_has_accel(bf));
    for (i = 0; i < 20000; i++) {
        dof_ray r;
        dof_hit_info a, b;
        int ha, hb;
        double l;
        r.origin.x = 60 * rnd(&s) - 30;
        r.origin.y = 60 * rnd(&s) - 30;
        r.origin.z = 60 * rnd(&s) - 30;
        r.dir.x = rnd(&s) - 0.5;
        r.dir.y = rnd(&s) - 0.5;
        r.dir.z = rnd(&s) - 0.5;
        if (i % 7 == 0)
            r.dir.y = 0;   /* zero components hit the slab test's special case */
        l = sqrt(r.dir.x * r.dir.x + r.dir.y * r.dir.y + r.dir.z * r.dir.z);
        r.dir.x /= l;
        r.dir.y /= l;
        r.dir.z /= l;
        ha = dof_scene_intersect(sc, &r, 0, &a);
        hb = dof_scene_intersect(bf, &r, 0, &b);
        if (ha != hb || (ha && (a.object != b.object || a.face != b.face || a.t != b.t)))
            bad++;
    }
    CHECK_INT(bad, 0);
    dof_scene_free(sc);
    dof_scene_free(bf);
}

static void lit_sphere_follows_povrays_diffuse_formula(void)
{
    /* C (Ka + Kd N.L) with POV-Ray's defaults Ka 0.1, Kd 0.6, no fall-off */
    dof_scene *sc = parse("#version 3.7;\n"
                          "sphere { <0, 0, 5>, 1 pigment { rgb <0.8, 0.6, 0.4> } }\n"
                          "light_source { <10, 10, -10> color rgb <1, 0.9, 0.8> }\n");
    dof_ray r;
    dof_rgb c;
    double nx, ny, nz, lx, ly, lz, ll, ndl;
    if (!sc)
        return;
    r.origin.x = 0.3;
    r.origin.y = 0.2;
    r.origin.z = 0;
    r.dir.x = 0;
    r.dir.y = 0;
    r.dir.z = 1;
    c = dof_trace(sc, &r);
    /* hit at (0.3, 0.2, 5 - sqrt(1 - 0.13)) */
    nx = 0.3;
    ny = 0.2;
    nz = -sqrt(1 - 0.13);
    lx = 10 - 0.3;
    ly = 10 - 0.2;
    lz = -10 - (5 + nz);
    ll = sqrt(lx * lx + ly * ly + lz * lz);
    ndl = (nx * lx + ny * ly + nz * lz) / ll;
    CHECK_NEAR(c.r, 0.8 * (0.1 + 0.6 * ndl * 1.0), 1e-12);
    CHECK_NEAR(c.g, 0.6 * (0.1 + 0.6 * ndl * 0.9), 1e-12);
    CHECK_NEAR(c.b, 0.4 * (0.1 + 0.6 * ndl * 0.8), 1e-12);
    /* facing away from the light: ambient only */
    r.origin.x = -0.5;
    r.origin.y = -0.5;
    c = dof_trace(sc, &r);
    CHECK_NEAR(c.r, 0.08, 1e-12);
    dof_scene_free(sc);
}

static void filtered_light_is_tinted_by_the_pigment(void)
{
    /* an emissive card behind a filtering sheet: T = C f + t per channel */
    dof_scene *sc = parse("#version 3.7;\n"
                          "box { <-1,-1,10>, <1,1,10.1> pigment { rgb 1 } "
                          "finish { ambient 0 diffuse 0 emission 1 } }\n"
                          "box { <-2,-2,5>, <2,2,5.1> pigment { rgbf <1, 0.5, 0.25, 0.8> } "
                          "finish { ambient 0 diffuse 0 } }\n");
    dof_ray r;
    dof_rgb c;
    if (!sc)
        return;
    memset(&r, 0, sizeof r);
    r.dir.z = 1;
    c = dof_trace(sc, &r);
    /* two surfaces of the sheet, each tints by (0.8, 0.4, 0.2) */
    CHECK_NEAR(c.r, 0.8 * 0.8, 1e-12);
    CHECK_NEAR(c.g, 0.4 * 0.4, 1e-12);
    CHECK_NEAR(c.b, 0.2 * 0.2, 1e-12);
    dof_scene_free(sc);
}

static const char *card_scene =
    "#version 3.7;\n"
    "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 2; #declare DOF_Focus = 2;\n"
    "#declare DOF_Eye = <0,0,0>; #declare DOF_LookAt = <0,0,1>; #declare DOF_Samples = 9;\n"
    "#include \"libdof.inc\"\n"
    "#default { finish { ambient 0 diffuse 0 emission 1 } }\n"
    "box { <-0.1,-0.1,0>, <0.1,0.1,0.001> pigment { rgb 1 } rotate 5*z translate <0,0,1> }\n"
    "sphere { <0.2,0.1,3>, 0.05 pigment { rgb <1,0.5,0> } }\n";

static void tiles_in_any_order_give_identical_pixels(void)
{
    dof_scene *sc = parse(card_scene);
    dof_camera cam;
    dof_render_options o;
    float *whole, *tiled;
    int x0, y0, t, sizes[3] = {5, 7, 16};
    if (!sc)
        return;
    CHECK_INT(dof_scene_make_camera(sc, 64, 48, &cam), DOF_OK);
    memset(&o, 0, sizeof o);
    o.seed = 7;
    whole = calloc(64 * 48 * 4, sizeof(float));
    tiled = calloc(64 * 48 * 4, sizeof(float));
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 64, 48, whole, 64), DOF_OK);
    for (t = 0; t < 3; t++) {
        int ts = sizes[t];
        memset(tiled, 0, 64 * 48 * 4 * sizeof(float));
        /* bottom-up, right to left */
        for (y0 = ((48 - 1) / ts) * ts; y0 >= 0; y0 -= ts)
            for (x0 = ((64 - 1) / ts) * ts; x0 >= 0; x0 -= ts) {
                int x1 = x0 + ts < 64 ? x0 + ts : 64, y1 = y0 + ts < 48 ? y0 + ts : 48;
                CHECK_INT(dof_render_tile(sc, &cam, &o, x0, y0, x1, y1,
                                          tiled + 4 * (y0 * 64 + x0), 64), DOF_OK);
            }
        CHECK(memcmp(whole, tiled, 64 * 48 * 4 * sizeof(float)) == 0);
    }
    free(whole);
    free(tiled);
    dof_scene_free(sc);
}

static void renders_are_finite_and_cards_read_their_emission(void)
{
    dof_scene *sc = parse(card_scene);
    dof_camera cam;
    dof_render_options o;
    float *px;
    int i, bad = 0;
    if (!sc)
        return;
    CHECK_INT(dof_scene_make_camera(sc, 64, 48, &cam), DOF_OK);
    memset(&o, 0, sizeof o);
    o.spp = 16;
    px = calloc(64 * 48 * 4, sizeof(float));
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 64, 48, px, 64), DOF_OK);
    for (i = 0; i < 64 * 48 * 4; i++)
        bad += !isfinite(px[i]);
    CHECK_INT(bad, 0);
    /* the card covers the centre; its blur at 1 m with focus at 2 m is
     * dof_coc_px = 0.025 * 0.05 * 0.5 / 0.024 * 48 = 1.25 px, far less than
     * its 4.8 px half-size: the centre pixel is pure card, emission 1 */
    CHECK_NEAR(px[4 * (24 * 64 + 32)], 1.0, 1e-6);
    CHECK_NEAR(px[4 * (24 * 64 + 32) + 3], 1.0, 1e-6);   /* Z: axial depth 1 m */
    CHECK(px[4 * (0 * 64 + 0) + 3] == 0);                 /* nothing hit: Z = 0 */
    free(px);
    dof_scene_free(sc);
}

static void render_rejects_bad_arguments(void)
{
    dof_scene *sc = parse(card_scene);
    dof_camera cam;
    dof_render_options o;
    float px[4 * 16];
    if (!sc)
        return;
    CHECK_INT(dof_scene_make_camera(sc, 64, 48, &cam), DOF_OK);
    memset(&o, 0, sizeof o);
    CHECK_INT(dof_render_tile(sc, &cam, &o, 60, 0, 65, 1, px, 5), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 4, 1, px, 3), DOF_ERR_OUT_OF_RANGE);
    o.spp = DOF_MAX_SAMPLES + 1;
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 4, 1, px, 4), DOF_ERR_LIMIT);
    o.spp = 1;
    o.sampler = (dof_sampler)7;
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 4, 1, px, 4), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_render_tile(NULL, &cam, &o, 0, 0, 4, 1, px, 4), DOF_ERR_NULL);
    dof_scene_free(sc);
}

static void adaptive_plan_spends_samples_only_where_blur_is(void)
{
    dof_scene *sc = parse(card_scene);
    dof_camera cam;
    dof_render_options o;
    uint32_t *map, *all;
    float *a, *b;
    int i;
    if (!sc)
        return;
    CHECK_INT(dof_scene_make_camera(sc, 64, 48, &cam), DOF_OK);
    memset(&o, 0, sizeof o);
    o.spp = 16;
    map = calloc(64 * 48, sizeof *map);
    all = calloc(64 * 48, sizeof *all);
    a = calloc(64 * 48 * 4, sizeof *a);
    b = calloc(64 * 48 * 4, sizeof *b);
    CHECK_INT(dof_adaptive_plan(sc, &cam, &o, map), DOF_OK);
    /* the corner sees only black background, far from any blur: 1 sample */
    CHECK_INT(map[0], 1);
    /* the card at 1 m (R 0.625 px) covers the centre; it only emits, so
     * every lens point sees the same value there: 1 sample */
    CHECK_INT(map[24 * 64 + 32], 1);
    /* its edges (and their blur band) get the full count */
    {
        int edge_seen = 0, x;
        for (x = 0; x < 64; x++)
            if (map[24 * 64 + x] == 16)
                edge_seen = 1;
        CHECK(edge_seen);
    }
    /* a map of spp everywhere renders exactly the uniform image */
    for (i = 0; i < 64 * 48; i++)
        all[i] = 16;
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 64, 48, a, 64), DOF_OK);
    o.adaptive = 1;
    o.spp_map = all;
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 64, 48, b, 64), DOF_OK);
    CHECK(memcmp(a, b, 64 * 48 * 4 * sizeof *a) == 0);
    /* The adaptive image: where the plan gives the full count, the pixel
     * draws the uniform render's samples and is bit-identical to it; where
     * it gives one sample, every lens point sees one value (the plan's
     * claim), so the pixel equals the uniform mean to float rounding.  This
     * scene's plan uses no other counts. */
    o.spp_map = map;
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 64, 48, b, 64), DOF_OK);
    {
        int full = 0, single = 0;
        for (i = 0; i < 64 * 48; i++) {
            int c;
            CHECK(map[i] == 1 || map[i] == 16);
            for (c = 0; c < 4; c++) {
                float x = b[4 * i + c], y = a[4 * i + c];
                CHECK(isfinite(x));
                if (map[i] == 16)
                    CHECK(x == y);
                else
                    CHECK(fabs(x - y) <= 1e-6 * (1 + fabs(y)));
            }
            full += map[i] == 16;
            single += map[i] == 1;
        }
        CHECK(full > 0 && single > 0);
    }
    o.spp_map = NULL;
    CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 64, 48, b, 64), DOF_ERR_NULL);
    free(map);
    free(all);
    free(a);
    free(b);
    dof_scene_free(sc);
}

/* The plan for one scene text at 64 x 48, 16 spp. */
static uint32_t *plan_of(const char *text, dof_camera *cam)
{
    dof_scene *sc = parse(text);
    dof_render_options o;
    uint32_t *map = calloc(64 * 48, sizeof *map);
    if (!sc || !map) {
        free(map);
        dof_scene_free(sc);
        return NULL;
    }
    CHECK_INT(dof_scene_make_camera(sc, 64, 48, cam), DOF_OK);
    memset(&o, 0, sizeof o);
    o.spp = 16;
    CHECK_INT(dof_adaptive_plan(sc, cam, &o, map), DOF_OK);
    dof_scene_free(sc);
    return map;
}

#define CAMERA_AT_1M "#version 3.7;\n" \
    "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 2; #declare DOF_Focus = 1;\n" \
    "#declare DOF_Eye = <0,0,0>; #declare DOF_LookAt = <0,0,1>;\n" \
    "#include \"libdof.inc\"\n"

/* What the pinhole probe cannot see without help: a lit surface in focus
 * (it varies across the pixel), a hard shadow edge on it, a mirror's view,
 * an object narrower than a pixel between pixel centres, and the blur of
 * an object outside the image. */
static void adaptive_plan_sees_what_the_probe_cannot(void)
{
    dof_camera cam;
    uint32_t *map;
    int i, x, y, ones;
    /* a lit wall in focus, with the shadow of a small sphere: no pixel is
     * given one sample, and the shadow's edge gets at least the interior's */
    map = plan_of(CAMERA_AT_1M "light_source { <0.3, 0.2, 0.2> color rgb 1 }\n"
                               "box { <-2, -2, 1>, <2, 2, 1.1> pigment { rgb 1 } }\n"
                               "sphere { <0.06, 0.04, 0.6>, 0.03 pigment { rgb 1 } }\n",
                  &cam);
    if (map) {
        for (i = 0, ones = 0; i < 64 * 48; i++)
            ones += map[i] == 1;
        CHECK_INT(ones, 0);
        free(map);
    }
    /* an in-focus mirror: its view moves with the lens point, so every
     * pixel that sees it gets the full count */
    map = plan_of(CAMERA_AT_1M "box { <-2, -2, 1>, <2, 2, 1.1> pigment { rgb 0 }\n"
                               "  finish { ambient 0 diffuse 0 reflection 1 } }\n"
                               "box { <-0.2, -0.2, -1.2>, <0.2, 0.2, -1.1> pigment { rgb 1 }\n"
                               "  finish { ambient 0 diffuse 0 emission 1 } }\n",
                  &cam);
    if (map) {
        CHECK_INT(map[24 * 64 + 32], 16);
        CHECK_INT(map[2 * 64 + 2], 16);
        free(map);
    }
    /* a 0.3 px emissive sphere between pixel centres, blurred: the pixels
     * its blur reaches get the full count though no probe ray hits it */
    {
        double d = 3.0, px = 0.024 / (0.05 * 48) * d;   /* metres per pixel at d */
        char text[1024];
        dof_scene *sc;
        snprintf(text, sizeof text,
                 CAMERA_AT_1M "sphere { <%.9f, %.9f, %.3f>, %.9f pigment { rgb 1 }\n"
                              "  finish { ambient 0 diffuse 0 emission 1 } }\n",
                 0.0, 0.0, d, 0.15 * px);
        map = plan_of(text, &cam);
        sc = parse(text);
        if (map && sc) {
            dof_hit_info hit;
            int seen = 0, full = 0;
            for (y = 0; y < 48; y++)
                for (x = 0; x < 64; x++) {
                    dof_ray r = dof_camera_pinhole_ray(&cam, x + 0.5, y + 0.5);
                    seen += dof_scene_intersect(sc, &r, 0.0, &hit);
                }
            CHECK_INT(seen, 0);
            /* the sphere's image sits on the corner of pixels 31-32 and
             * 23-24, blurred by R = 0.88 px: with the 1-px box filter its
             * light reaches the pixels whose centres are within 1.6 px */
            for (y = 22; y < 26; y++)
                for (x = 30; x < 34; x++)
                    full += map[y * 64 + x] == 16;
            CHECK_INT(full, 16);
            CHECK_INT(map[0], 1);
        }
        free(map);
        dof_scene_free(sc);
    }
    /* an emissive card just outside the image's left edge, blurred by
     * several pixels: the pixels its blur reaches need samples */
    map = plan_of("#version 3.7;\n"
                  "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 0.5; #declare DOF_Focus = 1;\n"
                  "#declare DOF_Eye = <0,0,0>; #declare DOF_LookAt = <0,0,1>;\n"
                  "#include \"libdof.inc\"\n"
                  "box { <-4, -1, 3>, <-0.98, 1, 3.01> pigment { rgb 1 }\n"
                               "  finish { ambient 0 diffuse 0 emission 1 } }\n",
                  &cam);
    if (map) {
        double R = 0.5 * dof_coc_px(&cam.lens, 3.0, 64, 48);
        CHECK(R > 3);
        CHECK(map[24 * 64 + 0] > 1);
        CHECK(map[24 * 64 + 10] == 1);
        CHECK(map[24 * 64 + 63] == 1);
        free(map);
    }
}

static void camera_ray_culling_changes_no_pixel(void)
{
    /* The ladder and the write-up's spheres, rendered with the camera-ray
     * culling (tile candidates through the hierarchy), with every ray
     * testing every object, and with the hierarchy built again: the same
     * bits. */
    static const char *files[] = {"scenes/ladder-polygon.pov", "scenes/seed-spheres.pov",
                                  "scenes/seed-cornell.pov"};
    size_t f;
    for (f = 0; f < 3; f++) {
        dof_scene *sc = load(files[f], 96, 64);
        dof_camera cam;
        dof_render_options o;
        float *a, *b;
        if (!sc)
            continue;
        CHECK_INT(dof_scene_make_camera(sc, 96, 64, &cam), DOF_OK);
        memset(&o, 0, sizeof o);
        o.spp = 4;
        a = calloc(96 * 64 * 4, sizeof *a);
        b = calloc(96 * 64 * 4, sizeof *b);
        CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 96, 64, a, 96), DOF_OK);
        dof_scene_drop_accel(sc);
        CHECK(!dof_scene_has_accel(sc));
        CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 96, 64, b, 96), DOF_OK);
        CHECK(memcmp(a, b, 96 * 64 * 4 * sizeof *a) == 0);
        CHECK_INT(dof_scene_build_accel(sc), DOF_OK);
        CHECK(dof_scene_has_accel(sc));
        CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, 96, 64, b, 96), DOF_OK);
        CHECK(memcmp(a, b, 96 * 64 * 4 * sizeof *a) == 0);
        free(a);
        free(b);
        dof_scene_free(sc);
    }
}

/* Where the plan gives a pixel one sample, every lens and pixel sample must
 * see the same value (or the pixel is noisier than the plan claims): on
 * the emissive ladders, with the disk, square and polygon apertures on both
 * sides of focus, two uniform renders with different seeds must agree
 * bit for bit at every such pixel, and the plan must leave some there. */
static void adaptive_single_sample_pixels_see_one_value(void)
{
    static const char *files[] = {"scenes/ladder-disk.pov", "scenes/ladder-square.pov",
                                  "scenes/ladder-polygon.pov"};
    enum { W = 240, H = 180 };
    size_t f;
    for (f = 0; f < 3; f++) {
        dof_scene *sc = load(files[f], W, H);
        dof_camera cam;
        dof_render_options o;
        float *a, *b;
        uint32_t *map;
        int i, ones = 0, varied = 0, bad = 0;
        if (!sc)
            continue;
        CHECK_INT(dof_scene_make_camera(sc, W, H, &cam), DOF_OK);
        memset(&o, 0, sizeof o);
        o.spp = 16;
        a = calloc((size_t)W * H * 4, sizeof *a);
        b = calloc((size_t)W * H * 4, sizeof *b);
        map = calloc((size_t)W * H, sizeof *map);
        CHECK_INT(dof_adaptive_plan(sc, &cam, &o, map), DOF_OK);
        o.seed = 1;
        CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, W, H, a, W), DOF_OK);
        o.seed = 2;
        CHECK_INT(dof_render_tile(sc, &cam, &o, 0, 0, W, H, b, W), DOF_OK);
        for (i = 0; i < W * H; i++) {
            int same = memcmp(a + 4 * i, b + 4 * i, 3 * sizeof *a) == 0;
            varied += !same;
            if (map[i] == 1) {
                ones++;
                bad += !same;
            }
        }
        CHECK_INT(bad, 0);
        CHECK(ones > W * H / 4);   /* the plan does save samples */
        CHECK(varied > W * H / 50);   /* and the test sees blur bands */
        free(a);
        free(b);
        free(map);
        dof_scene_free(sc);
    }
}

/* The plan for reconstruction through a flat mirror: an in-focus mirror
 * box that shows only what it reflects (an emissive bar behind the camera,
 * blurred at its virtual depth, and nothing around it) beside a curved
 * mirror (a sphere), in
 * front of a lit wall.  The plain plan gives both mirrors every sample (it
 * cannot see what a reflection holds); reconstruction moves what a flat
 * mirror shows (dof_scene_mirror_unfold), so the plan for it sees through
 * the flat one: its pixels take fewer samples, never fewer than min(4, S)
 * (what it shows is not taken as constant: objects narrower than the probe
 * are not looked for there), more where the bar's edges are than where
 * the reflection shows nothing; the sphere keeps every sample; plain is
 * still dof_adaptive_plan's; one view, the plain plan. */
static void adaptive_plan_for_reconstruction_sees_through_flat_mirrors(void)
{
    static const char *mirrors =
        "#version 3.7;\n"
        "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 1.4; #declare DOF_Focus = 0.8;\n"
        "#declare DOF_Eye = <0,0,0>; #declare DOF_LookAt = <0,0,1>;\n"
        "#include \"libdof.inc\"\n"
        "light_source { <0.6, 1.2, -0.3> color rgb 1 }\n"
        "plane { z, 3 pigment { rgb 0.7 } }\n"
        "box { <-0.24,-0.13,0.8>, <0.03,0.13,0.81> pigment { rgb 1 }\n"
        "      finish { ambient 0 diffuse 0 reflection 1 } }\n"
        "sphere { <0.16,0,0.8>, 0.08 pigment { rgb 1 } finish { ambient 0 diffuse 0 reflection 1 } }\n"
        "#declare B = finish { ambient 0 diffuse 0 emission 2 }\n"
        "box { <-0.4,-0.8,-1.05>, <-0.3,0.8,-1.0> pigment { rgb 1 } finish { B } }\n";
    enum { W = 96, H = 64, S = 16 };
    dof_scene *sc = parse(mirrors);
    dof_camera cam;
    dof_render_options o;
    uint32_t *plain = calloc(W * H, sizeof *plain), *ref = calloc(W * H, sizeof *ref);
    uint32_t *map = calloc(W * H, sizeof *map);
    double flat[2] = {0, 0};
    int x, y, nflat = 0, below_floor = 0, sphere_changed = 0, nsphere = 0, most = 0, least = S;
    if (!sc || !plain || !ref || !map) {
        CHECK(0);
        goto done;
    }
    CHECK_INT(dof_scene_make_camera(sc, W, H, &cam), DOF_OK);
    memset(&o, 0, sizeof o);
    o.spp = S;
    CHECK_INT(dof_adaptive_plan(sc, &cam, &o, ref), DOF_OK);
    CHECK_INT(dof_adaptive_plan_reconstruct(sc, &cam, &o, DOF_RECONSTRUCT_DEFAULT_MAX_VIEWS, map,
                                            plain), DOF_OK);
    CHECK(memcmp(plain, ref, W * H * sizeof *ref) == 0);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            size_t i = (size_t)y * W + x;
            /* the pixel centre's pinhole ray: which mirror it meets, 2 px
             * inside its outline */
            dof_ray r = dof_camera_pinhole_ray(&cam, x + 0.5, y + 0.5);
            double px = r.dir.x / r.dir.z * 0.8, py = r.dir.y / r.dir.z * 0.8, m = 2 * 0.8 / 166.7;
            if (px > -0.24 + m && px < 0.03 - m && py > -0.13 + m && py < 0.13 - m) {
                nflat++;
                flat[0] += ref[i];
                flat[1] += map[i];
                if (map[i] < 4)
                    below_floor++;
                most = map[i] > (uint32_t)most ? (int)map[i] : most;
                least = map[i] < (uint32_t)least ? (int)map[i] : least;
            } else if ((px - 0.16) * (px - 0.16) + py * py < (0.08 - m) * (0.08 - m)) {
                nsphere++;
                if (map[i] != ref[i] || ref[i] != S)
                    sphere_changed++;
            }
        }
    printf("    plan for reconstruction through a flat mirror: its %d pixels %.0f -> %.0f samples "
           "(%d to %d a pixel); the sphere's %d pixels %d changed\n",
           nflat, flat[0], flat[1], least, most, nsphere, sphere_changed);
    CHECK(nflat > 600 && nsphere > 150);
    /* the plain plan: every sample on the flat mirror */
    CHECK(flat[0] == (double)S * nflat);
    /* the plan for reconstruction: at most 0.7 of them (measured 0.61: the
     * bar's band keeps about S), none below 4,
     * more at the bar's edges than where nothing varies */
    CHECK(flat[1] <= 0.7 * flat[0]);
    CHECK_INT(below_floor, 0);
    CHECK(most > least);
    CHECK_INT(sphere_changed, 0);
    /* one view: the plain plan */
    CHECK_INT(dof_adaptive_plan_reconstruct(sc, &cam, &o, 1, map, NULL), DOF_OK);
    CHECK(memcmp(map, ref, W * H * sizeof *ref) == 0);
done:
    free(plain);
    free(ref);
    free(map);
    dof_scene_free(sc);
}

/* The plan for reconstruction (dof_adaptive_plan_reconstruct): a small
 * card blurred over 5 px on the left half, a large one in focus on the
 * right, both white on black.  Reconstruction draws a blurred pixel from
 * every pixel within its blur, so the blurred card's band takes fewer
 * samples and the sharp card's edges no fewer (the plain plan gives both
 * 16), the edges' samples at most the plain plan's; its plain map is dof_adaptive_plan's, bit for bit; with one view
 * nothing is drawn from elsewhere, and the counts are the plain plan's. */
static void adaptive_plan_for_reconstruction_thins_blurred_bands(void)
{
    static const char *two_cards =
        "#version 3.7;\n"
        "#declare DOF_Focal = 0.05; #declare DOF_FNumber = 2; #declare DOF_Focus = 2;\n"
        "#declare DOF_Eye = <0,0,0>; #declare DOF_LookAt = <0,0,1>;\n"
        "#include \"libdof.inc\"\n"
        "#default { finish { ambient 0 diffuse 0 emission 1 } }\n"
        "box { <-0.1,-0.02,0>, <-0.07,0.02,0.001> pigment { rgb 1 } translate <0,0,0.5> }\n"
        "box { <0.05,-0.4,0>, <0.6,0.4,0.001> pigment { rgb 1 } translate <0,0,2> }\n";
    enum { W = 96, H = 64 };
    dof_scene *sc = parse(two_cards);
    dof_camera cam;
    dof_render_options o;
    uint32_t *plain = calloc(W * H, sizeof *plain), *ref = calloc(W * H, sizeof *ref);
    uint32_t *map = calloc(W * H, sizeof *map);
    double left[2] = {0, 0}, right[2] = {0, 0};
    int i, fewer_right = 0, ones_changed = 0;
    if (!sc || !plain || !ref || !map) {
        CHECK(0);
        goto done;
    }
    CHECK_INT(dof_scene_make_camera(sc, W, H, &cam), DOF_OK);
    memset(&o, 0, sizeof o);
    o.spp = 16;
    CHECK_INT(dof_adaptive_plan(sc, &cam, &o, ref), DOF_OK);
    CHECK_INT(dof_adaptive_plan_reconstruct(sc, &cam, &o, DOF_RECONSTRUCT_DEFAULT_MAX_VIEWS, map,
                                            plain), DOF_OK);
    CHECK(memcmp(plain, ref, W * H * sizeof *ref) == 0);
    for (i = 0; i < W * H; i++) {
        double *side = i % W < W / 2 ? left : right;
        side[0] += ref[i];
        side[1] += map[i];
        if (i % W >= W / 2 && map[i] < ref[i])
            fewer_right++;
        if (ref[i] == 1 && map[i] != 1)
            ones_changed++;
    }
    printf("    plan for reconstruction: left (blurred) %.0f -> %.0f samples, right (in focus) "
           "%.0f -> %.0f\n", left[0], left[1], right[0], right[1]);
    /* the blurred band: at most 0.8 of the plain plan's samples */
    CHECK(left[0] > W * H / 4 && left[1] <= 0.8 * left[0]);
    /* the sharp edges: no pixel fewer; and no more samples in all than
     * the plain plan's (here the next square, 25, would pass them) */
    CHECK_INT(fewer_right, 0);
    CHECK(left[1] + right[1] <= left[0] + right[0]);
    /* nothing varies where the plain plan gives one sample */
    CHECK_INT(ones_changed, 0);
    /* one view: every pixel's reach is 1, the plain plan */
    CHECK_INT(dof_adaptive_plan_reconstruct(sc, &cam, &o, 1, map, NULL), DOF_OK);
    CHECK(memcmp(map, ref, W * H * sizeof *ref) == 0);
    CHECK_INT(dof_adaptive_plan_reconstruct(sc, &cam, &o, 0, map, NULL), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_adaptive_plan_reconstruct(sc, &cam, &o, DOF_RECONSTRUCT_MAX_VIEWS + 1, map, NULL),
              DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_adaptive_plan_reconstruct(sc, &cam, &o, 64, map, map), DOF_ERR_OUT_OF_RANGE);
    CHECK_INT(dof_adaptive_plan_reconstruct(sc, &cam, &o, 64, NULL, plain), DOF_ERR_NULL);
    CHECK_INT(dof_adaptive_plan_reconstruct(NULL, &cam, &o, 64, map, plain), DOF_ERR_NULL);
done:
    free(plain);
    free(ref);
    free(map);
    dof_scene_free(sc);
}

void suite_trace(void)
{
    CHECK_CASES(T(hierarchy_finds_what_brute_force_finds),
                T(lit_sphere_follows_povrays_diffuse_formula),
                T(filtered_light_is_tinted_by_the_pigment),
                T(tiles_in_any_order_give_identical_pixels),
                T(renders_are_finite_and_cards_read_their_emission),
                T(render_rejects_bad_arguments),
                T(adaptive_plan_spends_samples_only_where_blur_is),
                T(adaptive_single_sample_pixels_see_one_value),
                T(camera_ray_culling_changes_no_pixel),
                T(adaptive_plan_sees_what_the_probe_cannot),
                T(adaptive_plan_for_reconstruction_thins_blurred_bands),
                T(adaptive_plan_for_reconstruction_sees_through_flat_mirrors));
    RUN_SUITE("trace");
}
