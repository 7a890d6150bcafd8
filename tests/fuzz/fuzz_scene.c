/*
 * fuzz_scene.c - libFuzzer target for the scene reader (and, for scenes that
 * load, the camera and a tiny render).
 *
 * The whole input is the scene text; its first byte also picks the image
 * size and a few command-line declarations, so seeds that are real scene
 * files stay real scene files.  Run from the repository root: includes are
 * searched in the including file's directory (".") and in "scenes".
 *
 * Invariants checked (any violation aborts, which libFuzzer reports):
 *   failure: a known non-OK status equal to err.status, a non-empty
 *            NUL-terminated message and file name, line and column >= 0
 *            (and a file whenever there is a line), and dof_error_format
 *            gives a non-empty line;
 *   success: every number of every object, light, symbol and setting is
 *            finite and within its documented range, the declared camera
 *            (if any) builds at a small size with the same aspect ratio, and
 *            a 4 x 3 render at 2 spp gives finite floats only; so does
 *            the adaptive plan's render, its counts within 1 .. 4 x spp.
 *
 * Also built without libFuzzer by tests/fuzz/replay.c.
 */
#include "dof_scene.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FUZZ_CHECK(cond)                                                       \
    do {                                                                       \
        if (!(cond)) {                                                         \
            fprintf(stderr, "fuzz_scene: invariant failed at %s:%d: %s\n",     \
                    __FILE__, __LINE__, #cond);                                \
            abort();                                                           \
        }                                                                      \
    } while (0)

static const char *const include_dirs[] = {"scenes"};

/* Declaration sets chosen by the first byte (bits 2..4). */
static const char *const decl_sets[8][3] = {
    {NULL, NULL, NULL},
    {"DOF_FNumber=2.8", NULL, NULL},
    {"DOF_Focus=0.5", "DOF_Samples=4", NULL},
    {"DOF_Pinhole=1", NULL, NULL},
    {"DOF_Aperture=2", "DOF_Blades=5", "DOF_Rotation=10"},
    {"DOF_Focal=0.035", "DOF_FovModel=1", "DOF_Focus=3"},
    {"DOF_Aperture=1", "DOF_FNumber=1e-3", NULL},
    {"image_width=-1", "A=1e308", "B=-0"},
};

/* Image sizes chosen by the first byte (bits 0..1): all 4:3, so a camera
 * valid at the parse size is valid at 4 x 3. */
static const int sizes[4][2] = {{0, 0}, {8, 6}, {4, 3}, {64, 48}};

static int finite3(dof_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static int finite_rgb(dof_rgb c) { return isfinite(c.r) && isfinite(c.g) && isfinite(c.b); }
static int nonneg_rgb(dof_rgb c) { return c.r >= 0 && c.g >= 0 && c.b >= 0; }

static int finite_xform(const dof_xform *x)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++)
            if (!isfinite(x->m[i][j]))
                return 0;
    return 1;
}

/* A C string within a fixed array: NUL-terminated inside it. */
static int terminated(const char *s, size_t n) { return memchr(s, '\0', n) != NULL; }

static void check_failure(dof_status st, const dof_error *err)
{
    char line[1400];
    FUZZ_CHECK(st != DOF_OK && (int)st > 0 && (int)st < DOF_STATUS_COUNT);
    FUZZ_CHECK(err->status == st);
    FUZZ_CHECK(terminated(err->message, sizeof err->message));
    FUZZ_CHECK(terminated(err->file, sizeof err->file));
    FUZZ_CHECK(err->message[0] != '\0');
    FUZZ_CHECK(err->line >= 0 && err->column >= 0);
    FUZZ_CHECK(err->line > 0 || err->column == 0);
    FUZZ_CHECK(err->line == 0 || err->file[0] != '\0');
    memset(line, 'x', sizeof line);
    dof_error_format(err, line, sizeof line);
    FUZZ_CHECK(terminated(line, sizeof line));
    FUZZ_CHECK(line[0] != '\0');
    /* a short buffer is truncated, still terminated */
    memset(line, 'x', sizeof line);
    dof_error_format(err, line, 7);
    FUZZ_CHECK(terminated(line, 7));
}

static void check_object(const dof_scene *s, const dof_object *o)
{
    FUZZ_CHECK((unsigned)o->kind <= (unsigned)DOF_PLANE);
    FUZZ_CHECK(finite3(o->p) && finite3(o->q) && isfinite(o->r));
    FUZZ_CHECK(finite_xform(&o->to_world) && finite_xform(&o->to_object));
    FUZZ_CHECK(finite_rgb(o->pigment) && nonneg_rgb(o->pigment));
    FUZZ_CHECK(o->filter >= 0 && o->filter <= 1 && o->transmit >= 0 && o->transmit <= 1);
    FUZZ_CHECK(finite_rgb(o->finish.ambient) && nonneg_rgb(o->finish.ambient));
    FUZZ_CHECK(finite_rgb(o->finish.emission) && nonneg_rgb(o->finish.emission));
    FUZZ_CHECK(finite_rgb(o->finish.reflection) && nonneg_rgb(o->finish.reflection));
    FUZZ_CHECK(isfinite(o->finish.diffuse) && o->finish.diffuse >= 0);
    FUZZ_CHECK(isfinite(o->ior) && o->ior > 0);
    FUZZ_CHECK(o->line > 0 && o->column > 0);
    FUZZ_CHECK(o->file >= 0 && (size_t)o->file < dof_scene_file_count(s));
    switch (o->kind) {
    case DOF_SPHERE:
        FUZZ_CHECK(o->r > 0);
        break;
    case DOF_BOX:
        FUZZ_CHECK(o->p.x < o->q.x && o->p.y < o->q.y && o->p.z < o->q.z);
        break;
    case DOF_PLANE: {
        double l = sqrt(o->p.x * o->p.x + o->p.y * o->p.y + o->p.z * o->p.z);
        FUZZ_CHECK(fabs(l - 1) <= 1e-12);
        break;
    }
    }
}

static void check_scene(const dof_scene *s)
{
    size_t i, n_objects = dof_scene_object_count(s), n_lights = dof_scene_light_count(s);
    size_t n_files = dof_scene_file_count(s), n_symbols = dof_scene_symbol_count(s);
    const dof_scene_camera *cam = dof_scene_declared_camera(s);
    FUZZ_CHECK(n_objects <= DOF_MAX_OBJECTS && n_lights <= DOF_MAX_LIGHTS);
    FUZZ_CHECK(n_files >= 1 && dof_scene_file(s, 0));
    for (i = 0; i < n_files; i++)
        FUZZ_CHECK(dof_scene_file(s, i) != NULL);
    for (i = 0; i < n_objects; i++) {
        FUZZ_CHECK(dof_scene_object(s, i) != NULL);
        check_object(s, dof_scene_object(s, i));
    }
    FUZZ_CHECK(dof_scene_object(s, n_objects) == NULL);
    for (i = 0; i < n_lights; i++) {
        const dof_light *l = dof_scene_light(s, i);
        FUZZ_CHECK(l != NULL);
        FUZZ_CHECK(finite3(l->position));
        FUZZ_CHECK(finite_rgb(l->color) && nonneg_rgb(l->color));
    }
    for (i = 0; i < n_symbols; i++) {
        const dof_symbol *sym = dof_scene_symbol_at(s, i);
        const dof_value *v;
        int k;
        FUZZ_CHECK(sym != NULL);
        v = &sym->value;
        FUZZ_CHECK(sym->name && sym->name[0]);
        FUZZ_CHECK(v->n >= 1 && v->n <= 5);
        for (k = 0; k < v->n; k++)
            FUZZ_CHECK(isfinite(v->v[k]));
        FUZZ_CHECK(dof_scene_symbol(s, sym->name) != NULL);
    }
    FUZZ_CHECK(finite_rgb(dof_scene_background(s)) && nonneg_rgb(dof_scene_background(s)));
    FUZZ_CHECK(finite_rgb(dof_scene_ambient_light(s)) && nonneg_rgb(dof_scene_ambient_light(s)));
    FUZZ_CHECK(dof_scene_assumed_gamma(s) == 1);
    FUZZ_CHECK(dof_scene_max_trace_level(s) >= 1 && dof_scene_max_trace_level(s) <= 256);
    FUZZ_CHECK(cam != NULL);
    if (cam->present) {
        dof_lens l;
        FUZZ_CHECK(dof_lens_resolve(&cam->lens, &l) == DOF_OK);
        FUZZ_CHECK(finite3(cam->eye) && finite3(cam->look_at) && finite3(cam->up));
        FUZZ_CHECK(cam->samples >= 1 && cam->samples <= DOF_MAX_SAMPLES);
    }
}

static void render_tiny(const dof_scene *s)
{
    enum { W = 4, H = 3 };
    dof_camera cam;
    dof_render_options ro;
    float px[W * H * 4];
    size_t i;
    dof_status st;
    if (!dof_scene_declared_camera(s)->present) {
        FUZZ_CHECK(dof_scene_make_camera(s, W, H, &cam) == DOF_ERR_SCENE);
        return;
    }
    st = dof_scene_make_camera(s, W, H, &cam);
    FUZZ_CHECK(st == DOF_OK);
    if (dof_scene_object_count(s) > 1000)
        return;   /* a brute-force tracer: keep each run short */
    memset(&ro, 0, sizeof ro);
    ro.spp = 2;
    for (i = 0; i < sizeof px / sizeof px[0]; i++)
        px[i] = NAN;
    st = dof_render_tile(s, &cam, &ro, 0, 0, W, H, px, W);
    FUZZ_CHECK(st == DOF_OK);
#ifdef FUZZ_VERBOSE
    for (i = 0; i < W * H; i++)
        fprintf(stderr, "pixel %d,%d: %g %g %g Z %g\n", (int)(i % W), (int)(i / W),
                px[4 * i], px[4 * i + 1], px[4 * i + 2], px[4 * i + 3]);
#endif
    /* every pixel finite: radiance saturates (DOF_MAX_RADIANCE, FLT_MAX),
     * and so does a depth beyond the float range; Z never negative */
    for (i = 0; i < W * H; i++) {
        int c;
        for (c = 0; c < 4; c++)
            FUZZ_CHECK(isfinite(px[4 * i + c]));
        FUZZ_CHECK(px[4 * i + 3] >= 0);
    }
    /* the adaptive plan: every count within 1 .. its cap (4 x spp), and the
     * render from it finite too */
    {
        uint32_t map[W * H];
        ro.max_spp = 0;
        st = dof_adaptive_plan(s, &cam, &ro, map);
        FUZZ_CHECK(st == DOF_OK);
        for (i = 0; i < W * H; i++)
            FUZZ_CHECK(map[i] >= 1 && map[i] <= 4u * (uint32_t)ro.spp);
        ro.adaptive = 1;
        ro.spp_map = map;
        st = dof_render_tile(s, &cam, &ro, 0, 0, W, H, px, W);
        FUZZ_CHECK(st == DOF_OK);
        for (i = 0; i < W * H * 4; i++)
            FUZZ_CHECK(isfinite(px[i]));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    dof_scene_options opt;
    dof_scene *scene = (dof_scene *)&opt;   /* must be reset to NULL on failure */
    dof_error err;
    dof_status st;
    unsigned sel = size ? data[0] : 0;
    const char *decl[3];
    size_t nd = 0, k;

    memset(&opt, 0, sizeof opt);
    opt.width = sizes[sel & 3][0];
    opt.height = sizes[sel & 3][1];
    opt.include_dirs = include_dirs;
    opt.n_include_dirs = 1;
    if (sel & 0x80) {
        for (k = 0; k < 3; k++)
            if (decl_sets[(sel >> 2) & 7][k])
                decl[nd++] = decl_sets[(sel >> 2) & 7][k];
        opt.declares = decl;
        opt.n_declares = nd;
    }
    memset(&err, 0x55, sizeof err);   /* the reader must fill every field it reports */
    st = dof_scene_parse("fuzz.pov", (const char *)data, size, &opt, &scene, &err);
    if (st != DOF_OK) {
        FUZZ_CHECK(scene == NULL);
        check_failure(st, &err);
        return 0;
    }
    FUZZ_CHECK(scene != NULL && err.status == DOF_OK);
    check_scene(scene);
    render_tiny(scene);
    dof_scene_free(scene);
    return 0;
}
