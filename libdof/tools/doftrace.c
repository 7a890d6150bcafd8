/* doftrace: render a scene file of the project's POV-Ray subset with libdof
 * and write a float32 linear OpenEXR (R, G, B and axial depth Z). */
#define _POSIX_C_SOURCE 200809L
#include "doftrace.h"
#include "exr_write.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* PREFIX/share/libdof, fixed at build time (the Makefile defines it). */
#ifndef DOF_SHARE_DIR
#define DOF_SHARE_DIR "/usr/local/share/libdof"
#endif
/* POV-Ray's standard includes (colors.inc, ...), searched after DOF_SHARE_DIR. */
#ifndef DOF_POVRAY_INCLUDE_DIR
#define DOF_POVRAY_INCLUDE_DIR "/usr/share/povray-3.7/include"
#endif

/* Caps checked before allocating: 16 bytes a pixel, so 2^28 pixels is 4 GiB. */

static const char *usage_text =
    "usage: doftrace SCENE.pov -o OUT.exr [options] [Declare=Name=value ...]\n"
    "\n"
    "Renders SCENE.pov (the POV-Ray 3.7 subset libdof reads; see README) with\n"
    "libdof's thin-lens camera and writes a float32 linear OpenEXR with channels\n"
    "R, G, B (radiance), Z (axial depth of the pixel-centre pinhole ray's first\n"
    "hit; 0 where nothing is hit) and id (1 + 8 x object index + face of that\n"
    "hit, 0 for none: edges between surfaces are where id changes), plus the\n"
    "camera as header attributes.\n"
    "\n"
    "  -o, --output FILE     the EXR to write (written whole, or not at all)\n"
    "  -W, --width N         image width in pixels (default 640)\n"
    "  -H, --height N        image height in pixels (default 480)\n"
    "  -s, --spp N           samples per pixel (default: the scene's DOF_Samples,\n"
    "                        1 for a pinhole camera); at most 1048576\n"
    "  -t, --threads N       worker threads (default: every core); the image is\n"
    "                        bit-identical for any N\n"
    "      --seed N          sampler seed (default 0)\n"
    "      --sampler NAME    jittered (default: k x k strata, concentric disk) or\n"
    "                        random (the write-up's unstratified square)\n"
    "      --filter NAME     box (default: samples spread over each pixel, a 1-px\n"
    "                        box filter) or point (every sample through the pixel\n"
    "                        centre, like POV-Ray without anti-aliasing)\n"
    "      --adaptive        per-pixel sample counts from libdof's plan: about the\n"
    "                        error of a uniform render at spp, with fewer rays\n"
    "                        (one sample where nothing varies; see README)\n"
    "      --max-spp N       cap for --adaptive (default 4 x spp)\n"
    "      --reconstruct     reuse every traced sample in every pixel that sees it:\n"
    "                        spp samples are traced per pixel, then moved by the\n"
    "                        thin-lens rule into --views virtual lens points and\n"
    "                        depth-buffered (see README); pixels whose samples\n"
    "                        reflect or transmit keep their own mean.  The\n"
    "                        reconstruction's time is printed separately, and\n"
    "                        the EXR gains a channel `kind`: how each pixel was\n"
    "                        formed (0 from the views; its own mean: 1 mirror or\n"
    "                        glass, 2 sharp, 3 blurred up to the border, 4 more\n"
    "                        than three surfaces, 6 every pixel: the pilot fell\n"
    "                        back; 5 near the border, partly its own)\n"
    "                        and a channel `reach`: the image area (px) whose\n"
    "                        samples can reach the pixel through its blur (1\n"
    "                        where it keeps its own mean).\n"
    "                        With --adaptive: the plan's counts are traced and\n"
    "                        each sample weighs 1/count of its pixel\n"
    "      --reconstruction-plan  --adaptive --reconstruct: trace the plan for\n"
    "                        reconstruction (fewer samples in blurred bands, whose\n"
    "                        pixels draw on the samples within their blur, more\n"
    "                        at edges in focus) instead of --adaptive's own\n"
    "      --margin N|auto   --reconstruct: also trace N px beyond every border,\n"
    "                        at a quarter of spp, so that pixels near it take\n"
    "                        their lens from the views; its rays are counted\n"
    "                        (default auto: the widest blur the pinhole rays\n"
    "                        near the border see, at most a tenth more rays\n"
    "                        than uniform sampling of the image at spp)\n"
    "      --fallback-below X  --reconstruct: trace every fourth tile along each\n"
    "                        axis first; where their samples allow at most X\n"
    "                        times fewer camera rays than uniform sampling\n"
    "                        (the bound within reach, each pixel's kind from\n"
    "                        its own samples), trace the rest without keeping\n"
    "                        samples or a margin: the image is uniform\n"
    "                        sampling's (--adaptive: the plan's), every pixel\n"
    "                        its own mean, kind 6 (default 1.1; 0: never)\n"
    "      --views N         virtual lens points for --reconstruct (default 64,\n"
    "                        at most 4096)\n"
    "      --max-views N     views for the largest blurs: a pixel whose samples\n"
    "                        see an edge blurred over D px takes views x 4^k of\n"
    "                        them (at most N), the fewest that follow the edge\n"
    "                        at most 1.5 px apart (default 256 with the default\n"
    "                        views, else --views: one set for every pixel)\n"
    "      --first-order     --reconstruct: a surface's radiance in a view's\n"
    "                        cell is its samples' mean moved to the cell's\n"
    "                        centre by the surface's gradient: lower error where\n"
    "                        shading is smooth, about a quarter more\n"
    "                        reconstruction time (see README)\n"
    "  -L, --include DIR     also search DIR for #include files (POV-Ray: +LDIR);\n"
    "                        after the scene's directory and every -L comes\n"
    "                        " DOF_SHARE_DIR ", then POV-Ray's\n"
    "                        " DOF_POVRAY_INCLUDE_DIR "\n"
    "      --no-accel        test every object for every ray (no bounding-volume\n"
    "                        hierarchy, no camera-ray culling): for benchmarks\n"
    "  -q, --quiet           no progress bar (it is shown only on a terminal)\n"
    "      --help            this text\n"
    "      --version         the version\n"
    "  Declare=Name=value    define a float identifier before the scene is read,\n"
    "                        as POV-Ray's Declare= does (e.g. Declare=DOF_FNumber=2.8)\n"
    "\n"
    "Exit status: 0 success; 1 the scene or the render failed; 2 bad command line.\n";

const char *prog = "doftrace";

static void die(int code, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", prog);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(code);
}

static long parse_int(const char *opt, const char *s, long lo, long hi)
{
    char *end;
    long v;
    if (!s)
        die(2, "%s needs a value (see --help)", opt);
    errno = 0;
    v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        die(2, "%s expects a whole number from %ld to %ld, got '%s'", opt, lo, hi, s);
    return v;
}

double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The camera rays of the pixels [x0, x1) x [y0, y1): the plan's counts, or
 * spp each (none where the rectangle is empty). */
static double tile_rays(const job *j, int x0, int y0, int x1, int y1)
{
    double n = 0;
    int x, y;
    if (x0 >= x1 || y0 >= y1)
        return 0;
    if (!j->opt.spp_map)
        return (double)(x1 - x0) * (double)(y1 - y0) * j->opt.spp;
    for (y = y0; y < y1; y++)
        for (x = x0; x < x1; x++)
            n += j->opt.spp_map[(size_t)y * (size_t)j->cam->width + (size_t)x];
    return n;
}

static void *worker(void *arg)
{
    job *j = arg;
    for (;;) {
        int t, tx, ty, x0, y0, x1, y1;
        double rays;
        dof_status st = DOF_OK;
        pthread_mutex_lock(&j->lock);
        t = j->status == DOF_OK && j->next < j->ntiles ? j->next++ : -1;
        pthread_mutex_unlock(&j->lock);
        if (t < 0)
            return NULL;
        t = j->order ? j->order[t] : t;
        tx = t % j->tiles_x;
        ty = t / j->tiles_x;
        x0 = tx * TILE;
        y0 = ty * TILE;
        x1 = x0 + TILE < j->cam->width ? x0 + TILE : j->cam->width;
        y1 = y0 + TILE < j->cam->height ? y0 + TILE : j->cam->height;
        if (j->clip[2]) {
            x0 = x0 > j->clip[0] ? x0 : j->clip[0];
            y0 = y0 > j->clip[1] ? y0 : j->clip[1];
            x1 = x1 < j->clip[2] ? x1 : j->clip[2];
            y1 = y1 < j->clip[3] ? y1 : j->clip[3];
        }
        if (x0 < x1 && y0 < y1)
            st = dof_render_tile(j->scene, j->cam, &j->opt, x0, y0, x1, y1,
                                 j->pixels + 4 * ((size_t)y0 * (size_t)j->cam->width + (size_t)x0),
                                 (size_t)j->cam->width);
        rays = tile_rays(j, x0, y0, x1, y1);
        pthread_mutex_lock(&j->lock);
        j->rays += rays;
        j->done++;
        pthread_cond_signal(&j->progressed);
        if (st != DOF_OK && j->status == DOF_OK)
            j->status = st;
        pthread_mutex_unlock(&j->lock);
    }
}

static void progress(int done, int total, double elapsed)
{
    enum { WIDTH = 40 };
    char bar[WIDTH + 1];
    int i, fill = (int)((double)WIDTH * done / total);
    double eta = done > 0 ? elapsed * (total - done) / done : 0;
    for (i = 0; i < WIDTH; i++)
        bar[i] = i < fill ? '#' : '.';
    bar[WIDTH] = 0;
    fprintf(stderr, "\r%s: [%s] %3d%%  %.1fs elapsed, %.1fs left ", prog, bar,
            100 * done / total, elapsed, eta);
    fflush(stderr);
}

/* The output must be writable before the render starts, not after: its
 * directory must exist and be writable, and the path must not name a
 * directory.  The file itself is written whole or not at all (exr_write.c:
 * a temporary file next to it, renamed).  Output problems are I/O
 * failures, exit status 1, whether found here or when writing. */
static void check_output(const char *path)
{
    struct stat st;
    const char *slash = strrchr(path, '/');
    char dir[4096];
    if (!path[0])
        die(2, "-o needs a file name, got ''");
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        die(1, "%s: cannot write the output file: it is a directory", path);
    /* the file is replaced by a rename: never do that to a device or a pipe
     * (as root, -o /dev/null would replace /dev/null with an image) */
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
        die(1, "%s: cannot write the output file: it is not a regular file (a device, "
            "pipe or socket)", path);
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    if (stat(dir, &st) != 0)
        die(1, "%s: cannot write the output file: directory '%s': %s", path, dir,
            strerror(errno));
    if (!S_ISDIR(st.st_mode))
        die(1, "%s: cannot write the output file: '%s' is not a directory", path, dir);
    if (access(dir, W_OK | X_OK) != 0)
        die(1, "%s: cannot write the output file: directory '%s': %s", path, dir,
            strerror(errno));
}


/* The reconstruction's options from the command line, with the library's
 * defaults filled in (the views and max_views it will use): options.recon,
 * set once by parse_args. */
static dof_reconstruct_options recon_options(const options *o)
{
    dof_reconstruct_options in = {0}, out = {0};
    in.views = (int)o->views;
    in.max_views = (int)o->max_views;
    in.seed = o->seed;
    in.first_order = o->first_order;
    if (dof_reconstruct_defaults(&in, &out) != DOF_OK)
        die(2, "--views %ld or --max-views %ld out of range", o->views, o->max_views);
    return out;
}

static const char **arg_declares, **arg_incs;
static void free_args(void)
{
    free(arg_declares);
    free(arg_incs);
}

int default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > MAX_THREADS ? MAX_THREADS : (int)n;
}

/* Reads the command line into o; a bad one exits with status 2. */
static void parse_args(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->width = 640;
    o->height = 480;
    o->margin = -2;   /* not given: auto with --reconstruct */
    o->sampler = DOF_SAMPLER_JITTERED;
    o->filter = DOF_FILTER_BOX;
    o->declares = arg_declares = calloc((size_t)argc + 1, sizeof *o->declares);
    o->incs = arg_incs = calloc((size_t)argc + 2, sizeof *o->incs);
    atexit(free_args);
    if (!o->declares || !o->incs)
        die(1, "out of memory");
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *next = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage_text, stdout);
            exit(0);
        } else if (!strcmp(a, "--version")) {
            printf("doftrace (libdof) %s\n", dof_version());
            exit(0);
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (!next)
                die(2, "%s needs a file name", a);
            o->out_path = next;
            i++;
        } else if (!strcmp(a, "-W") || !strcmp(a, "--width")) {
            o->width = parse_int(a, next, 1, DOF_MAX_IMAGE_SIDE);
            i++;
        } else if (!strcmp(a, "-H") || !strcmp(a, "--height")) {
            o->height = parse_int(a, next, 1, DOF_MAX_IMAGE_SIDE);
            i++;
        } else if (!strcmp(a, "-s") || !strcmp(a, "--spp")) {
            o->spp = parse_int(a, next, 1, DOF_MAX_SAMPLES);
            i++;
        } else if (!strcmp(a, "-t") || !strcmp(a, "--threads")) {
            o->threads = parse_int(a, next, 1, MAX_THREADS);
            i++;
        } else if (!strcmp(a, "--seed")) {
            o->seed = (unsigned long long)parse_int(a, next, 0, LONG_MAX);
            i++;
        } else if (!strcmp(a, "--max-spp")) {
            o->max_spp = parse_int(a, next, 1, DOF_MAX_SAMPLES);
            i++;
        } else if (!strcmp(a, "--adaptive")) {
            o->adaptive = 1;
        } else if (!strcmp(a, "--reconstruct")) {
            o->reconstruct = 1;
        } else if (!strcmp(a, "--margin")) {
            char *end = NULL;
            if (next && !strcmp(next, "auto"))
                o->margin = -1;
            else {
                errno = 0;
                o->margin = next ? strtol(next, &end, 10) : -1;
                if (!next || errno || end == next || *end || o->margin < 0 ||
                    o->margin > DOF_MAX_IMAGE_SIDE / 4)
                    die(2, "--margin expects auto or a whole number of pixels from 0 to %d, "
                        "got %s%s%s", DOF_MAX_IMAGE_SIDE / 4, next ? "'" : "nothing",
                        next ? next : "", next ? "'" : "");
            }
            i++;
        } else if (!strcmp(a, "--reconstruction-plan")) {
            o->recon_plan = 1;
        } else if (!strcmp(a, "--fallback-below")) {
            char *end;
            errno = 0;
            o->fallback_below = next ? strtod(next, &end) : -1;
            if (!next || errno || end == next || *end || !(o->fallback_below >= 0) ||
                o->fallback_below > 1e6)
                die(2, "--fallback-below expects a number from 0 to 1e6 (0: never), got '%s'",
                    next ? next : "");
            o->fallback_given = 1;
            i++;
        } else if (!strcmp(a, "--first-order")) {
            o->first_order = 1;
        } else if (!strcmp(a, "--views")) {
            o->views = parse_int(a, next, 1, 4096);
            i++;
        } else if (!strcmp(a, "--max-views")) {
            o->max_views = parse_int(a, next, 1, 4096);
            i++;
        } else if (!strcmp(a, "--sampler")) {
            if (!next)
                die(2, "--sampler needs a name: jittered or random");
            if (!strcmp(next, "jittered"))
                o->sampler = DOF_SAMPLER_JITTERED;
            else if (!strcmp(next, "random"))
                o->sampler = DOF_SAMPLER_RANDOM;
            else
                die(2, "--sampler expects jittered or random, got '%s'", next);
            i++;
        } else if (!strcmp(a, "--filter")) {
            if (!next)
                die(2, "--filter needs a name: box or point");
            if (!strcmp(next, "box"))
                o->filter = DOF_FILTER_BOX;
            else if (!strcmp(next, "point"))
                o->filter = DOF_FILTER_POINT;
            else
                die(2, "--filter expects box or point, got '%s'", next);
            i++;
        } else if (!strcmp(a, "-L") || !strcmp(a, "--include")) {
            if (!next)
                die(2, "%s needs a directory", a);
            o->incs[o->n_inc++] = next;
            i++;
        } else if (!strncmp(a, "+L", 2) && a[2]) {
            o->incs[o->n_inc++] = a + 2;
        } else if (!strcmp(a, "--no-accel")) {
            o->no_accel = 1;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            o->quiet = 1;
        } else if (!strncmp(a, "Declare=", 8)) {
            o->declares[o->n_decl++] = a + 8;
        } else if (a[0] == '-' && a[1]) {
            die(2, "unknown option '%s' (see --help)", a);
        } else if (!o->scene_path) {
            o->scene_path = a;
        } else {
            die(2, "more than one scene given ('%s' and '%s')", o->scene_path, a);
        }
    }
    /* The installed libdof.inc and ladder.inc, then POV-Ray's colors.inc and
     * the rest of its library, last: the array has argc + 2 slots and every
     * -L took at least one argument. */
    o->incs[o->n_inc++] = DOF_SHARE_DIR;
    o->incs[o->n_inc++] = DOF_POVRAY_INCLUDE_DIR;
    if (!o->scene_path)
        die(2, "no scene file given (see --help)");
    if (!o->out_path)
        die(2, "no output file given: use -o OUT.exr");
    if ((o->views || o->max_views || o->margin != -2 || o->fallback_given || o->first_order) &&
        !o->reconstruct)
        die(2, "--views, --max-views, --margin, --fallback-below and --first-order are for "
               "--reconstruct");
    if (o->recon_plan && !(o->adaptive && o->reconstruct))
        die(2, "--reconstruction-plan is for --adaptive --reconstruct");
    if (!o->fallback_given)
        o->fallback_below = DEFAULT_FALLBACK_BELOW;
    if (o->margin == -2)
        o->margin = o->reconstruct ? -1 : 0;
    o->recon = recon_options(o);
    if (o->max_views && o->max_views < o->recon.views)
        die(2, "--max-views %ld is below the views (%d)", o->max_views, o->recon.views);
    if (o->width * o->height > MAX_PIXELS)
        die(2, "an image of %ld x %ld pixels exceeds the limit of %ld pixels", o->width,
            o->height, MAX_PIXELS);
    if (o->margin > 0 && (o->width + 2 * o->margin > DOF_MAX_IMAGE_SIDE ||
                          o->height + 2 * o->margin > DOF_MAX_IMAGE_SIDE))
        die(2, "--margin %ld: the %ld x %ld pixels traced exceed the limit of %d on a side",
            o->margin, o->width + 2 * o->margin, o->height + 2 * o->margin, DOF_MAX_IMAGE_SIDE);
    if (o->margin > 0 && (o->width + 2 * o->margin) * (o->height + 2 * o->margin) > MAX_PIXELS)
        die(2, "--margin %ld: the %ld x %ld pixels traced exceed the limit of %ld pixels",
            o->margin, o->width + 2 * o->margin, o->height + 2 * o->margin, MAX_PIXELS);
}


static void release(render *r)
{
    free(r->j.pixels);
    free(r->ids);
    free(r->spp_map);
    free(r->plain_map);
    free(r->samples);
    free(r->order);
    free(r->first);
    free(r->kinds);
    free(r->kind_plane);
    free(r->reach_plane);
    dof_scene_free(r->scene);
}

/* The scene and its camera.  Returns the exit status: 0, 1, or 2 for a bad
 * Declare= (a command-line error). */
static int load(const options *o, render *r)
{
    dof_scene_options so;
    dof_error err;
    dof_status st;
    char msg[1024];
    memset(&so, 0, sizeof so);
    so.width = (int)o->width;
    so.height = (int)o->height;
    so.declares = o->declares;
    so.n_declares = o->n_decl;
    so.include_dirs = o->incs;
    so.n_include_dirs = o->n_inc;
    st = dof_scene_load(o->scene_path, &so, &r->scene, &err);
    if (st != DOF_OK) {
        dof_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "%s: %s\n", prog, msg);
        return err.line == 0 && strcmp(err.file, "command line") == 0 ? 2 : 1;
    }
    if (!dof_scene_declared_camera(r->scene)->present) {
        fprintf(stderr, "%s: %s: the scene has no camera: declare DOF_Focal, DOF_Eye and "
                "DOF_LookAt, then #include \"libdof.inc\"\n", prog, o->scene_path);
        return 1;
    }
    if (o->no_accel)
        dof_scene_drop_accel(r->scene);
    st = dof_scene_make_camera(r->scene, (int)o->width, (int)o->height, &r->cam);
    if (st != DOF_OK) {
        fprintf(stderr, "%s: %s: cannot build the camera: %s\n", prog, o->scene_path,
                dof_status_string(st));
        return 1;
    }
    r->cam0 = r->cam;
    return 0;
}

/* The samples a pixel takes: -s, or the scene's (the lens alone decides
 * it, so the image's camera and the one grown by a margin agree). */
int scene_spp(const options *o, const render *r)
{
    return (int)(o->spp ? o->spp : dof_scene_default_spp(r->scene, &r->cam0));
}

/* The render's options and every buffer, allocated before the render so
 * that a lack of memory is reported at once, not after it; with --adaptive
 * the sampling plan.  Returns the exit status. */
static int prepare(const options *o, render *r)
{
    job *j = &r->j;
    const long tw = r->cam.width, th = r->cam.height;   /* traced */
    size_t npx = (size_t)tw * (size_t)th;
    dof_status st;
    j->scene = r->scene;
    j->cam = &r->cam;
    j->opt.spp = scene_spp(o, r);
    j->opt.sampler = o->sampler;
    j->opt.filter = o->filter;
    j->opt.seed = o->seed;
    j->opt.adaptive = o->adaptive;
    j->opt.max_spp = (int)o->max_spp;
    /* with a margin the image's pixels draw the samples they draw without
     * one: the margin adds samples, it does not change the image's */
    j->opt.sample_dx = j->opt.sample_dy = r->margin;
    j->tiles_x = (int)((tw + TILE - 1) / TILE);
    j->tiles_y = (int)((th + TILE - 1) / TILE);
    j->ntiles = j->tiles_x * j->tiles_y;
    j->status = DOF_OK;
    j->pixels = malloc(npx * 4 * sizeof(float));
    r->ids = malloc(npx * sizeof(float));
    if (!j->pixels || !r->ids) {
        fprintf(stderr, "%s: out of memory: a %ld x %ld image needs %.2f GiB\n", prog, tw, th,
                (double)tw * (double)th * 20 / (1024.0 * 1024 * 1024));
        return 1;
    }
    /* the render writes what each pixel-centre pinhole ray hits, so tools
     * can tell the edges between surfaces */
    j->opt.ids = r->ids;
    if (o->reconstruct) {
        if (!o->adaptive && !r->margin && keep_samples(r, (double)npx * (double)j->opt.spp) != 0)
            return 1;
        r->kinds = calloc(npx, 1);
        r->kind_plane = malloc(npx * sizeof *r->kind_plane);
        r->reach_plane = malloc(npx * sizeof *r->reach_plane);
        if (!r->kinds || !r->kind_plane || !r->reach_plane) {
            fprintf(stderr, "%s: out of memory\n", prog);
            return 1;
        }
    }
    if (!o->adaptive && !r->margin)
        return 0;
    r->spp_map = malloc(npx * sizeof *r->spp_map);
    if (o->adaptive) {
        const int for_recon = o->reconstruct && o->recon_plan;
        if (for_recon && o->fallback_below > 0)
            r->plain_map = malloc(npx * sizeof *r->plain_map);
        if (!r->spp_map || (for_recon && o->fallback_below > 0 && !r->plain_map))
            st = DOF_ERR_NO_MEMORY;
        else if (for_recon) {
            /* the plan for reconstruction, and the plain plan beside it for
             * the pilot's tiles and for the rest if the pilot falls back
             * (docs/reconstruction.md, "A plan for reconstruction") */
            st = dof_adaptive_plan_reconstruct(r->scene, &r->cam, &j->opt, o->recon.max_views,
                                               r->spp_map, r->plain_map);
        } else
            st = dof_adaptive_plan(r->scene, &r->cam, &j->opt, r->spp_map);
        if (st != DOF_OK) {
            fprintf(stderr, "%s: adaptive sampling plan failed: %s\n", prog, dof_status_string(st));
            return 1;
        }
        {
            /* the margin's pixels at most margin_spp of the plan's; the
             * pilot's tiles the plain plan's */
            size_t x, y;
            const uint32_t ms = margin_spp(j->opt.spp);
            for (y = 0; y < (size_t)th; y++)
                for (x = 0; x < (size_t)tw; x++) {
                    const size_t p = y * (size_t)tw + x;
                    const int margin = r->margin && in_margin(r, x, y);
                    if (r->plain_map && margin && r->plain_map[p] > ms)
                        r->plain_map[p] = ms;
                    if (r->plain_map && pilot_tile(j, (int)(x / TILE), (int)(y / TILE)))
                        r->spp_map[p] = r->plain_map[p];
                    if (margin && r->spp_map[p] > ms)
                        r->spp_map[p] = ms;
                }
        }
    } else if (!r->spp_map) {
        fprintf(stderr, "%s: out of memory\n", prog);
        return 1;
    } else {
        /* the image's pixels at spp, the margin's at fewer: its samples
         * only fill the views of the pixels near the border */
        size_t x, y;
        const uint32_t ms = margin_spp(j->opt.spp);
        for (y = 0; y < (size_t)th; y++)
            for (x = 0; x < (size_t)tw; x++)
                r->spp_map[y * (size_t)tw + x] = in_margin(r, x, y) ? ms : (uint32_t)j->opt.spp;
        j->opt.adaptive = 1;
    }
    j->opt.spp_map = r->spp_map;
    if (o->reconstruct) {
        /* the plan's counts, laid end to end */
        r->first = malloc((npx + 1) * sizeof *r->first);
        if (!r->first) {
            fprintf(stderr, "%s: out of memory\n", prog);
            return 1;
        }
        if (keep_samples(r, (double)dof_sample_offsets(r->spp_map, npx, r->first)) != 0)
            return 1;
        j->opt.sample_first = r->first;
    }
    return 0;
}

/* Renders the job's tiles (j->order, j->ntiles of them, clipped to
 * j->clip) on the worker threads (on this one if none can be started),
 * with a progress bar on a terminal for renders that last; adds the time
 * to r->seconds.  Returns the exit status. */
int render_tiles(const options *o, render *r)
{
    job *j = &r->j;
    pthread_t tids[MAX_THREADS];
    int started = 0, i, threads = o->threads ? (int)o->threads : default_threads();
    double t0;
    j->next = j->done = 0;
    pthread_mutex_init(&j->lock, NULL);
    pthread_cond_init(&j->progressed, NULL);
    t0 = now();
    for (i = 0; i < threads; i++) {
        if (pthread_create(&tids[i], NULL, worker, j) != 0)
            break;
        started++;
    }
    if (!started) {
        worker(j);
    } else {
        int show = !o->quiet && isatty(2), shown = 0;
        for (;;) {
            int done;
            struct timespec until;
            /* wake when a tile finishes, or every 0.1 s to redraw the bar */
            clock_gettime(CLOCK_REALTIME, &until);
            until.tv_nsec += 100000000L;
            if (until.tv_nsec >= 1000000000L) {
                until.tv_sec++;
                until.tv_nsec -= 1000000000L;
            }
            pthread_mutex_lock(&j->lock);
            if (j->done < j->ntiles && j->status == DOF_OK)
                pthread_cond_timedwait(&j->progressed, &j->lock, &until);
            done = j->done;
            pthread_mutex_unlock(&j->lock);
            if (done >= j->ntiles || j->status != DOF_OK)
                break;
            /* A bar only for renders that last; short ones stay silent. */
            if (show && now() - t0 > 1.0) {
                progress(done, j->ntiles, now() - t0);
                shown = 1;
            }
        }
        for (i = 0; i < started; i++)
            pthread_join(tids[i], NULL);
        if (shown) {
            progress(j->ntiles, j->ntiles, now() - t0);
            fputc('\n', stderr);
        }
    }
    pthread_cond_destroy(&j->progressed);
    pthread_mutex_destroy(&j->lock);
    if (j->status != DOF_OK) {
        fprintf(stderr, "%s: rendering failed: %s\n", prog, dof_status_string(j->status));
        return 1;
    }
    r->seconds += now() - t0;
    return 0;
}

/* The camera rays traced: the tiles' (with a fallen-back pilot, the
 * pilot's tiles whole and the rest within the image) and the plan's probe
 * a pixel; of them the margin's, those beyond the image's own. */
void count_rays(const options *o, render *r)
{
    const size_t tw = (size_t)r->cam.width, npx = tw * (size_t)r->cam.height;
    double image = o->adaptive ? (double)r->cam0.width * r->cam0.height : 0;
    size_t x, y;
    r->camera_rays = (o->adaptive ? (double)npx : 0) + r->j.rays;
    if (!r->margin)
        return;
    for (y = 0; y < (size_t)r->cam.height; y++)
        for (x = 0; x < tw; x++)
            if (!in_margin(r, x, y))
                image += r->spp_map[y * tw + x];
    r->margin_rays = r->camera_rays - image;
}

/* How the samples were taken, for the messages and the EXR. */
static const char *sampling_name(const options *o, const render *r)
{
    return r->fell_back && o->adaptive   ? "adaptive: reconstruct fell back"
           : r->fell_back                ? "uniform: reconstruct fell back"
           : o->adaptive && o->reconstruct ? "adaptive, reconstruct"
           : o->adaptive                 ? "adaptive"
           : o->reconstruct              ? "reconstruct"
                                         : "uniform";
}

/* The image, its id channel and the camera as header attributes.  Returns
 * the exit status. */
static int write_image(const options *o, const render *r)
{
    static const char *shapes[] = {"disk", "square", "polygon"};
    const dof_camera *cam = &r->cam;
    const dof_scene_camera *declared = dof_scene_declared_camera(r->scene);
    exr_meta meta[48];
    exr_plane planes[7];
    size_t n = 0;
    char msg[1024];
    if (!o->quiet)
        fprintf(stderr, "%s: %ld x %ld, %.0f camera rays (%.2f per pixel, %s), %.2f s\n",
                prog, o->width, o->height, r->camera_rays,
                r->camera_rays / ((double)o->width * o->height),
                sampling_name(o, r), r->seconds);
    if (!o->quiet && r->fell_back)
        fprintf(stderr, "%s: reconstruction skipped: its pilot (every fourth tile along each "
                "axis, %.1f %% of the image's pixels, traced first) found that the samples within "
                "each pixel's reach allow at most about %.3gx fewer camera rays than uniform "
                "sampling here, below --fallback-below %g: the rest was traced without keeping "
                "samples, and the image is %s sampling's (every pixel its own samples' mean, "
                "kind 6)\n", prog, 100.0 * (double)r->pilot_px / ((double)o->width * o->height),
                r->pilot_bound, o->fallback_below, o->adaptive ? "adaptive" : "uniform");
    if (!o->quiet && o->reconstruct && !r->fell_back && r->pilot_px)
        fprintf(stderr, "%s: the pilot's tiles (%.1f %% of the image's pixels) allow at most about "
                "%.3gx fewer camera rays than uniform sampling%s: reconstructed\n", prog,
                100.0 * (double)r->pilot_px / ((double)o->width * o->height), r->pilot_bound,
                r->pilot_bound > 0 ? "" : " (none of their samples varies)");
    if (!o->quiet && o->reconstruct && !r->fell_back)
        fprintf(stderr, "%s: reconstruction %.2f s (%d views, up to %d where blurs are large: %zu "
                "pixels; of %zu pixels %zu kept their own "
                "samples' mean as sharp, %zu as seeing a mirror or glass, %zu as blurred up to "
                "the border, %zu as seeing more than three surfaces; %zu near the border took part of "
                "the lens from their own samples; %zu pixel views empty)\n",
                prog, r->recon_seconds, o->recon.views, o->recon.max_views,
                r->rstats.more_view_pixels, r->rstats.pixels,
                r->rstats.sharp_pixels, r->rstats.fallback_pixels, r->rstats.border_pixels,
                r->rstats.complex_pixels, r->rstats.partial_pixels, r->rstats.empty_views);
    if (!o->quiet && r->margin)
        fprintf(stderr, "%s: traced %d px beyond every border for the reconstruction: %.1f %% "
                "more camera rays than the image's pixels alone\n", prog, r->margin,
                100.0 * r->margin_rays / (r->camera_rays - r->margin_rays));
    /* what it could gain at most, said where it is little */
    if (!o->quiet && o->reconstruct && !r->fell_back && r->kept_share > 0)
        fprintf(stderr, "%s: the pixels kept as their own mean hold about %.1f %% of the samples' "
                "variance: reconstruction can lower the squared error about %.3gx at most "
                "here%s\n",
                prog, 100 * r->kept_share, 1 / r->kept_share,
                r->kept_share > 0.5 ? " (little to gain over uniform sampling)" : "");
    else if (!o->quiet && o->reconstruct && !r->fell_back && r->kept_share == 0 && r->j.opt.spp > 1)
        fprintf(stderr, "%s: no pixel kept as its own mean has samples that vary: the kept "
                "pixels set no bound here\n", prog);
    if (!o->quiet && o->reconstruct && !r->fell_back && r->reach_bound > 0)
        fprintf(stderr, "%s: the samples within each pixel's reach (its blur) allow at most "
                "about %.3gx fewer camera rays than uniform sampling at equal error here, "
                "with these fallbacks\n", prog, r->reach_bound);
    /* what it costs in time, said where that is more than a quarter of the
     * render: uniform sampling given the reconstruction's time as well
     * traces 1 + K times the rays */
    if (!o->quiet && o->reconstruct && !r->fell_back && r->seconds > 0 &&
        r->recon_seconds > 0.25 * r->seconds) {
        double k = r->recon_seconds / r->seconds;
        fprintf(stderr, "%s: the reconstruction took %.3gx the render's time: it saves wall time "
                "over uniform sampling only where it reaches uniform's error with more than "
                "%.3gx fewer camera rays, or where camera rays cost more than here\n",
                prog, k, 1 + k);
    }
#define NUM(nm, v) (meta[n].name = (nm), meta[n].is_string = 0, meta[n].number = (v), n++)
#define STR(nm, v) (meta[n].name = (nm), meta[n].is_string = 1, meta[n].text = (v), n++)
    STR("software", "doftrace (libdof) " DOF_VERSION_STRING);
    STR("libdofScene", o->scene_path);
    NUM("libdofFocalLength", cam->lens.focal_length);
    NUM("libdofFNumber", isinf(cam->lens.f_number) ? 0 : cam->lens.f_number);
    NUM("libdofFocusDistance", isinf(cam->lens.focus_distance) ? 0 : cam->lens.focus_distance);
    NUM("libdofFilmWidth", cam->lens.film_width);
    NUM("libdofFilmHeight", cam->lens.film_height);
    STR("libdofAperture", shapes[cam->lens.aperture]);
    NUM("libdofBlades", cam->lens.blades);
    NUM("libdofRotation", cam->lens.rotation);
    STR("libdofFovModel", cam->lens.fov_model == DOF_FOV_FIXED ? "fixed" : "breathing");
    STR("libdofFit", cam->lens.fit == DOF_FIT_VERTICAL ? "vertical" : "horizontal");
    NUM("libdofEyeX", cam->eye.x);
    NUM("libdofEyeY", cam->eye.y);
    NUM("libdofEyeZ", cam->eye.z);
    NUM("libdofLookAtX", declared->look_at.x);
    NUM("libdofLookAtY", declared->look_at.y);
    NUM("libdofLookAtZ", declared->look_at.z);
    NUM("libdofSamplesPerPixel", r->j.opt.spp);
    NUM("libdofCameraRays", r->camera_rays);
    STR("libdofSampling", sampling_name(o, r));
    if (o->reconstruct) {
        NUM("libdofReconstructSeconds", r->recon_seconds);
        NUM("libdofReconstructViews", o->recon.views);
        NUM("libdofReconstructMaxViews", o->recon.max_views);
        NUM("libdofReconstructFallbackPixels", (double)r->rstats.fallback_pixels);
        NUM("libdofReconstructKeptShare", r->kept_share);
        NUM("libdofReconstructReachBound", r->reach_bound);
        NUM("libdofReconstructMargin", r->margin);
        NUM("libdofReconstructFellBack", r->fell_back);
        NUM("libdofReconstructPilotBound", r->pilot_bound);
        NUM("libdofReconstructPilotPixels", (double)r->pilot_px);
    }
    STR("libdofSampler", o->sampler == DOF_SAMPLER_RANDOM ? "random" : "jittered");
    NUM("libdofSeed", (double)o->seed);
    NUM("libdofRenderSeconds", r->seconds);
    STR("libdofPixelFilter", o->filter == DOF_FILTER_POINT ? "point" : "box 1px");
#undef NUM
#undef STR
    planes[0].name = "R"; planes[0].base = r->j.pixels; planes[0].stride = 4;
    planes[1].name = "G"; planes[1].base = r->j.pixels + 1; planes[1].stride = 4;
    planes[2].name = "B"; planes[2].base = r->j.pixels + 2; planes[2].stride = 4;
    planes[3].name = "Z"; planes[3].base = r->j.pixels + 3; planes[3].stride = 4;
    planes[4].name = "id"; planes[4].base = r->ids; planes[4].stride = 1;
    planes[5].name = "kind"; planes[5].base = r->kind_plane; planes[5].stride = 1;
    planes[6].name = "reach"; planes[6].base = r->reach_plane; planes[6].stride = 1;
    if (exr_write_planes(o->out_path, (int)o->width, (int)o->height, planes,
                         o->reconstruct ? 7 : 5, meta, n, msg,
                         sizeof msg) != 0) {
        fprintf(stderr, "%s: %s: %s\n", prog, o->out_path, msg);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    render r;
    int status;
    parse_args(argc, argv, &o);
    check_output(o.out_path);
    memset(&r, 0, sizeof r);
    status = load(&o, &r);
    if (status == 0)
        status = set_margin(&o, &r);
    if (status == 0)
        status = prepare(&o, &r);
    if (status == 0 && o.reconstruct)
        status = pilot(&o, &r);
    if (status == 0)
        status = render_tiles(&o, &r);
    if (status == 0)
        count_rays(&o, &r);
    if (status == 0 && o.reconstruct && r.fell_back)
        keep_every_pixel(&r);
    else if (status == 0 && o.reconstruct)
        status = reconstruct(&o, &r);
    if (status == 0 && r.margin)
        crop_margin(&r);
    if (status == 0)
        status = write_image(&o, &r);
    release(&r);
    return status;
}
