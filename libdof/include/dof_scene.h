/*
 * dof_scene.h - libdof's scene layer: a reader of the project's POV-Ray 3.7
 * subset, a tracer of spheres, boxes and planes shaded as POV-Ray shades
 * them, the render loop, and the adaptive sampling plan.  Built on the
 * camera of dof.h, which this header includes.
 *
 * A scene is what a file in the subset describes: spheres, boxes and planes
 * under affine transforms, point lights, a background, and the physical
 * camera declared through the identifiers that scenes/libdof.inc reads
 * (DOF_Focal, DOF_FNumber, ...).  The subset and its POV-Ray semantics are
 * listed at the top of libdof/src/scene/reader/reader.h.
 *
 * DO THIS
 *   1. Load a scene for an image size (and Declare=Name=value overrides):
 *        dof_scene *scene;  dof_error err;
 *        dof_scene_options opt = { .width = 640, .height = 480 };
 *        if (dof_scene_load("scene.pov", &opt, &scene, &err) != DOF_OK) {
 *            char line[1100];  dof_error_format(&err, line, sizeof line);
 *            ... "file:line:column: message"
 *        }
 *   2. Build its camera, and decide the samples per pixel:
 *        dof_camera cam;
 *        dof_scene_make_camera(scene, 640, 480, &cam);
 *        dof_render_options ro = { .spp = dof_scene_default_spp(scene, &cam) };
 *   3. Render tiles, on as many threads as you like, into RGBZ floats:
 *        dof_render_tile(scene, &cam, &ro, x0, y0, x1, y1, rgbz, stride);
 *      or plan per-pixel sample counts first (dof_adaptive_plan, then
 *      ro.adaptive = 1 and ro.spp_map = the plan).
 *   4. dof_scene_free(scene).
 *   What a scene holds is read through functions (dof_scene_object,
 *   dof_scene_declared_camera, ...); the structure itself is private.
 *
 * THREADS
 *   Loading allocates (malloc) and reads files; nothing else here does I/O.
 *   A loaded scene is read-only: every function taking a const dof_scene
 *   may be called from any number of threads at once.  dof_scene_drop_accel
 *   and dof_scene_build_accel change the scene and must not run while
 *   another thread uses it.  dof_adaptive_plan allocates its work images
 *   (DOF_ERR_NO_MEMORY if it cannot); dof_render_tile allocates nothing.
 *
 * The scene layer DOES NOT
 *   - read POV-Ray beyond the subset (anything else is an error naming the
 *     file, line and column, what was met and what is supported there);
 *   - run POV-Ray's camera statement: scenes #include "libdof.inc", and the
 *     reader builds libdof's camera from the same identifiers;
 *   - write images (doftrace, the tool beside the library, writes OpenEXR);
 *   - shade textures, normal perturbations, media, area or spot lights, or
 *     trace CSG, meshes or other shapes than spheres, boxes and planes.
 *
 * Limits, enforced before allocating: DOF_MAX_OBJECTS objects,
 * DOF_MAX_LIGHTS lights, DOF_MAX_SCENE_BYTES per file, DOF_MAX_INCLUDE_DEPTH
 * nested includes, DOF_MAX_NESTING nested braces or parentheses; colours and
 * finish values at most DOF_MAX_RADIANCE_FACTOR.  Radiance is saturated at
 * DOF_MAX_RADIANCE per ray and written to float images saturated at FLT_MAX,
 * so no infinity or NaN reaches a pixel.
 */
#ifndef DOF_SCENE_H
#define DOF_SCENE_H

#include "dof.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DOF_MAX_OBJECTS 1000000
#define DOF_MAX_LIGHTS 1024
#define DOF_MAX_SCENE_BYTES (64L * 1024 * 1024)
#define DOF_MAX_INCLUDE_DEPTH 16
#define DOF_MAX_NESTING 256
#define DOF_MAX_SAMPLES 1048576      /* samples per pixel */
#define DOF_MAX_RADIANCE_FACTOR 1e30 /* any colour or finish value */
#define DOF_MAX_RADIANCE 1e200       /* a ray's radiance saturates here */

typedef struct dof_rgb { double r, g, b; } dof_rgb;

/* POV-Ray's finish, for the subset (defaults are POV-Ray 3.7's). */
typedef struct dof_finish {
    dof_rgb ambient;          /* default 0.1 */
    dof_rgb emission;         /* default 0 */
    double diffuse;           /* default 0.6 */
    dof_rgb reflection;       /* default 0 */
} dof_finish;

typedef enum dof_object_kind {
    DOF_SPHERE = 0,           /* centre p, radius r */
    DOF_BOX,                  /* corners p and q (any order in the file; stored min, max) */
    DOF_PLANE                 /* unit normal p, offset r: points x with p.x = r;
                                 inside is p.x < r */
} dof_object_kind;

/* An affine map x -> M x + t, stored row-major as 3 rows of [M | t]. */
typedef struct dof_xform { double m[3][4]; } dof_xform;

typedef struct dof_object {
    dof_object_kind kind;
    dof_vec3 p, q;            /* see dof_object_kind, in object space */
    double r;
    int transformed;          /* 0: object space is world space */
    dof_xform to_world;       /* object -> world */
    dof_xform to_object;      /* world -> object (the inverse) */
    dof_rgb pigment;
    double filter, transmit;  /* rgbf / rgbt channels, 0 = opaque */
    dof_finish finish;
    double ior;               /* interior { ior }; 1 when absent */
    int line, column;         /* where the object starts in its file */
    int file;                 /* index of that file (dof_scene_file) */
} dof_object;

typedef struct dof_light {
    dof_vec3 position;
    dof_rgb color;
} dof_light;

/* The camera a scene declares (scenes/libdof.inc's identifiers).  `samples`
 * is DOF_Samples: lens samples per pixel (POV-Ray's blur_samples N,N). */
typedef struct dof_scene_camera {
    int present;              /* 0 if the scene never included libdof.inc */
    dof_lens lens;            /* resolved */
    dof_vec3 eye, look_at, up;
    int samples;
} dof_scene_camera;

/* A declared identifier: a float (n = 1) or a vector (n = 3, or 4-5 for
 * colours with filter/transmit). */
typedef struct dof_value {
    int n;
    double v[5];
} dof_value;

typedef struct dof_symbol {
    char *name;
    dof_value value;
} dof_symbol;

/* A loaded scene; opaque, read through the functions below. */
typedef struct dof_scene dof_scene;

/* Where a scene error is, and what it is: "FILE:LINE:COLUMN: MESSAGE". */
typedef struct dof_error {
    dof_status status;
    char file[512];
    int line, column;         /* 1-based; 0 when not about a position */
    char message[512];
} dof_error;

/* Formats an error as one line "file:line:column: message" into buf. */
void dof_error_format(const dof_error *err, char *buf, size_t size);

typedef struct dof_scene_options {
    int width, height;        /* image_width and image_height; 0 -> 640 x 480 */
    /* Command-line declarations "Name=value" (POV-Ray's Declare=Name=value):
     * defined before the file is read, as POV-Ray does. */
    const char *const *declares;
    size_t n_declares;
    /* Extra directories searched for #include files, after the including
     * file's own directory. */
    const char *const *include_dirs;
    size_t n_include_dirs;
} dof_scene_options;

/* Reads a scene file and builds its bounding-volume hierarchy.  On success
 * *out owns a new scene (free it with dof_scene_free).  On failure *out is
 * NULL and err (if given) says where and why. */
dof_status dof_scene_load(const char *path, const dof_scene_options *opt,
                          dof_scene **out, dof_error *err);

/* The same, from a string in memory; `name` is used in messages and as the
 * base for relative includes. */
dof_status dof_scene_parse(const char *name, const char *text, size_t len,
                           const dof_scene_options *opt, dof_scene **out,
                           dof_error *err);

void dof_scene_free(dof_scene *scene);

/* What the scene holds.  Indices run from 0 to the count; past it (or for a
 * NULL scene) the pointers are NULL and the counts 0. */
size_t dof_scene_object_count(const dof_scene *scene);
const dof_object *dof_scene_object(const dof_scene *scene, size_t i);
/* 1 when a camera sample whose first hit is on `ob` cannot be moved by
 * reconstruction at the hit's depth (dof_lf_sample.fixed): ob reflects or
 * transmits, so what the sample shows does not lie there (a flat mirror's
 * hit may still move by what it shows: dof_scene_mirror_unfold); 0
 * otherwise, and for NULL. */
int dof_object_fixed(const dof_object *ob);
size_t dof_scene_light_count(const dof_scene *scene);
const dof_light *dof_scene_light(const dof_scene *scene, size_t i);
/* Files read: [0] the scene, then includes in the order first met. */
size_t dof_scene_file_count(const dof_scene *scene);
const char *dof_scene_file(const dof_scene *scene, size_t i);
/* Every #declare'd identifier with its final value, in declaration order. */
size_t dof_scene_symbol_count(const dof_scene *scene);
const dof_symbol *dof_scene_symbol_at(const dof_scene *scene, size_t i);
/* A declared identifier's final value by name, or NULL. */
const dof_value *dof_scene_symbol(const dof_scene *scene, const char *name);

/* background (default 0) and global_settings: ambient_light (default 1),
 * assumed_gamma (only 1 is read: linear output), max_trace_level
 * (default 5).  A NULL scene gives zeros. */
dof_rgb dof_scene_background(const dof_scene *scene);
dof_rgb dof_scene_ambient_light(const dof_scene *scene);
double dof_scene_assumed_gamma(const dof_scene *scene);
int dof_scene_max_trace_level(const dof_scene *scene);

/* The declared camera (present = 0 without libdof.inc); NULL for NULL. */
const dof_scene_camera *dof_scene_declared_camera(const dof_scene *scene);

/* The camera for a width x height image from the scene's declared camera
 * (DOF_ERR_SCENE when it has none).  The reader builds it once for the size
 * it read the scene for; that size is a copy of it. */
dof_status dof_scene_make_camera(const dof_scene *scene, int width, int height,
                                 dof_camera *cam);

/* Samples per pixel when none is asked for: 1 through a pinhole (DOF_Samples
 * counts lens samples, and a pinhole has no lens to sample), else the
 * scene's DOF_Samples (1 without a camera).  `cam` is the camera the render
 * uses; NULL takes the scene's declared lens.  The one place this rule is
 * decided: dof_render_tile and dof_adaptive_plan use it for spp 0. */
int dof_scene_default_spp(const dof_scene *scene, const dof_camera *cam);

/* The loader builds the bounding-volume hierarchy; this drops it (every ray
 * then tests every object -- for benchmarks and tests) and that builds it
 * again (DOF_ERR_NO_MEMORY if it cannot), the same as before.  Whether the
 * scene has one: */
void dof_scene_drop_accel(dof_scene *scene);
dof_status dof_scene_build_accel(dof_scene *scene);
int dof_scene_has_accel(const dof_scene *scene);

typedef enum dof_sampler {
    DOF_SAMPLER_JITTERED = 0, /* default: k x k strata, k = floor(sqrt(spp));
                                 disk lenses through the concentric map */
    DOF_SAMPLER_RANDOM        /* the write-up's: independent uniform samples */
} dof_sampler;

typedef enum dof_pixel_filter {
    DOF_FILTER_BOX = 0,       /* default: samples spread over the pixel (1-px box) */
    DOF_FILTER_POINT          /* every sample through the pixel centre (POV-Ray
                                 without anti-aliasing and without focal blur) */
} dof_pixel_filter;

typedef struct dof_render_options {
    int spp;                  /* samples per pixel, 1 .. DOF_MAX_SAMPLES;
                                 0 -> dof_scene_default_spp */
    dof_sampler sampler;
    dof_pixel_filter filter;
    uint64_t seed;
    /* Adaptive sampling (dof_adaptive_plan): 1 to take each pixel's sample
     * count from spp_map instead of spp. */
    int adaptive;
    const uint32_t *spp_map;  /* width x height counts, row-major, from the plan */
    int max_spp;              /* plan: cap; 0 -> 4 spp */
    /* Optional output: cam->width x cam->height floats, row-major, receiving
     * for each rendered pixel 1 + 8 x object + face of what its pixel-centre
     * pinhole ray hits (0 for nothing): edges between surfaces are where it
     * changes.  NULL: not written. */
    float *ids;
    /* Optional output for dof_reconstruct_rows: cam->width x cam->height x
     * spp samples, sample s of pixel (x, y) at ((y width + x) spp + s), each
     * as traced (dof_lf_sample).  With adaptive, sample s of pixel p (row-
     * major) at sample_first[p] + s instead: sample_first holds width x
     * height + 1 offsets, sample_first[p + 1] - sample_first[p] the count
     * the render takes for p (spp_map[p], 1 .. DOF_MAX_SAMPLES; a tile
     * whose offsets say otherwise is refused, DOF_ERR_OUT_OF_RANGE, before
     * anything is written); DOF_ERR_NULL without it.  NULL: not written. */
    struct dof_lf_sample *samples;
    const size_t *sample_first;
    /* The pixel numbers the samples are drawn for: pixel (x, y) draws the
     * jittered samples of pixel (x - sample_dx, y - sample_dy) (wrapping as
     * uint32, so pixels left of or above that origin draw numbers no pixel
     * right of and below it draws).  0, 0: its own.  A renderer tracing a
     * margin of m pixels (dof_camera_margin) sets both to m: the image's
     * pixels then take the samples they take without the margin, and a
     * pixel reconstruction keeps as its own mean is that render's pixel. */
    int sample_dx, sample_dy;
} dof_render_options;

/*
 * Adaptive sampling: decides how many samples each pixel needs, so that a
 * render at nominal spp S has about the error of a uniform render at S
 * with fewer camera rays.  A pinhole probe through every pixel centre finds
 * what each pixel sees (object, face, and which point lights reach it),
 * its predicted blur radius R (dof_coc_px / 2 at the hit's axial depth;
 * sqrt 2 times that for a square's corners) and its radiance.  Edges are
 * where the object, the face or the lights' signature (a shadow edge)
 * changes between neighbours; each edge is blurred by the larger R of its
 * two sides and spread over the square of half-size R + sqrt(1/2) around
 * it (the band where the lens, or the 1-px box filter, sees it).  Each
 * pixel then falls in one of four classes:
 *   - full, S samples: within the reach of a surface that reflects or
 *     transmits (its view moves with the lens point: a virtual image with
 *     its own depth and blur, which the probe does not model), or of an
 *     object narrower than 2 px that the probe may have missed between
 *     pixel centres (every object's footprint, its projection grown by its
 *     blur, is known from the geometry);
 *   - edge: in a band or on an edge.  With k x k strata an edge of contrast
 *     C (the range of the probe's radiance over the region the pixel's
 *     blurred view mixes) gives a variance of about C^2 / n^1.5;
 *   - smooth: shaded by point lights, or within the reach of a blurred
 *     shaded surface, and no edge in view.  With a local gradient g of the
 *     probe's radiance (per pixel) and a view of radius R, the variance of
 *     a stratified estimate is about g^2 (R^2/4 + 1/12) / n^2;
 *   - one sample where nothing varies: background and unlit, opaque,
 *     non-reflecting surfaces away from every edge and band, in focus or
 *     blurred -- the same value from every lens and pixel point.
 * Within the edge class and within the smooth class, the counts minimise
 * the total samples subject to the class's modelled error being at most
 * what S samples everywhere give (n_i proportional to A_i^(1/(1+p)) for a
 * variance A_i n^-p), between min(4, S) and max_spp.  Only ratios within a
 * class enter, so the models' constants cancel; classes never trade error
 * with one another.  A pixel's n samples are its own jittered sequence for
 * n (k = floor(sqrt n) strata), exactly what a uniform render at n samples
 * gives that pixel, so the estimate stays unbiased and the output
 * deterministic.  Writes cam->width x cam->height counts into spp_map.
 * Where it cannot help: scenes seen mostly through mirrors or glass, or
 * made of many objects narrower than 2 px, get about S samples everywhere.
 */
dof_status dof_adaptive_plan(const dof_scene *scene, const dof_camera *cam,
                             const dof_render_options *opt, uint32_t *spp_map);

/*
 * The plan for samples that dof_reconstruct_rows will reconstruct (with
 * at most `views` views: its options' max_views, 1 .. 4096): the edge
 * class's samples of dof_adaptive_plan, at most as many, redistributed
 * within the class.  Reconstruction draws a blurred pixel's value from the
 * samples of every pixel within its blur, about g times its own (g: the
 * pixel grown by the blur kernel, in pixels, as dof_reconstruct_pixel_reach
 * gives it, at most the views), so each edge pixel's modelled variance
 * C^2 / n^1.5 is divided by sqrt(g) before the counts are chosen: blurred
 * bands take fewer samples, edges in focus (g = 1) and little blurred
 * more.  The square root, not g: where a blurred view is smoothly shaded,
 * reconstruction's error falls more slowly than one over the samples
 * within reach (its moved samples are not stratified), and on four
 * corpus scenes g itself lost more where either lost (docs/reconstruction.md,
 * "A plan for reconstruction").  An edge pixel's g is its nearer side's
 * (an edge in focus over a blurred background draws on its own samples
 * alone, as dof_reconstruct_pixel_reach takes it), and a pixel of g > 1
 * may fall to 2 samples, where dof_adaptive_plan's floor for a blurred
 * pixel is 4 (but one seen through a flat mirror, below).  The other
 * classes are dof_adaptive_plan's.  Counts are squares (k x k strata), so
 * where the next square would pass the class's samples the in-focus edges
 * keep theirs and the class takes fewer.  With views > 1 the probe also
 * sees through flat mirrors that dof_scene_mirror_unfold unfolds (their
 * samples move by the thin-lens rule at the virtual point's depth): such a
 * pixel is classed by what the mirror shows, its blur the larger of the
 * window's and the content's, and takes at least min(4, S) (what a mirror
 * shows is never taken as constant: objects narrower than the probe are
 * not looked for through it), instead of S as dof_adaptive_plan gives
 * every pixel within reach of a mirror.  plain, if not NULL, receives
 * dof_adaptive_plan's counts (from the same probe, or where the probe saw
 * through a mirror from a second one; for a renderer that may still
 * decide not to reconstruct); it must not be map.
 */
dof_status dof_adaptive_plan_reconstruct(const dof_scene *scene, const dof_camera *cam,
                                         const dof_render_options *opt, int views,
                                         uint32_t *spp_map, uint32_t *plain);

/* What a ray sees: the radiance along it, and the distance to the first hit
 * (INFINITY for none). */
typedef struct dof_hit_info {
    double t;
    size_t object;
    int face;                 /* box: 0..5 (axis, +3 on the max side); sphere:
                                 0 entering, 1 leaving; plane: 0 */
} dof_hit_info;

/* A flat mirror unfolded: 1 when the first hit of ray (hit, from
 * dof_scene_intersect) lies on a flat mirror (a box's face or a plane)
 * that shows only what it reflects (no ambient, emission, lit diffuse or
 * transmission; its reflection traced), and what the reflected ray meets
 * first lies at its own depth (it neither reflects nor transmits), or the
 * reflected ray meets nothing.  Then *t is the ray parameter (in units of
 * ray->dir) of that point unfolded through the mirror, the virtual point
 * the mirror shows, on the line of ray: hit->t plus the reflected ray's
 * length; INFINITY when it meets nothing.  0 otherwise (*t untouched). */
int dof_scene_mirror_unfold(const dof_scene *scene, const dof_ray *ray, const dof_hit_info *hit,
                            double *t);

/* Intersects a ray with the scene: 1 and the nearest hit with t > tmin, or 0. */
int dof_scene_intersect(const dof_scene *scene, const dof_ray *ray,
                        double tmin, dof_hit_info *hit);

/* The tracer's ray-primitive tests, for renderers and tests: 1 and the
 * nearest hit parameter t > tmin along ray (origin + t dir; dir need not be
 * unit length, t is in units of |dir|), or 0.  A sphere by centre and
 * radius, an axis-aligned box by its min and max corners, a plane by a unit
 * normal n and offset r (points x with n.x = r). */
int dof_hit_sphere(const dof_ray *ray, dof_vec3 centre, double radius,
                   double tmin, double *t);
int dof_hit_box(const dof_ray *ray, dof_vec3 lo, dof_vec3 hi, double tmin,
                double *t);
int dof_hit_plane(const dof_ray *ray, dof_vec3 normal, double offset,
                  double tmin, double *t);

/* The radiance along a ray (POV-Ray 3.7 shading for the subset). */
dof_rgb dof_trace(const dof_scene *scene, const dof_ray *ray);

/*
 * Renders pixels [x0, x1) x [y0, y1) of the camera's image into `rgbz`,
 * four floats per pixel (R, G, B linear radiance, Z axial depth of the
 * first hit of the pixel-centre pinhole ray, 0 where nothing is hit),
 * row-major with a row stride of `stride` pixels.  Each pixel is the mean of
 * its samples under a 1-pixel box filter.  The result depends only on the
 * scene, camera, options and the pixel: tiles may be rendered in any order,
 * on any thread, and give bit-identical images.
 */
dof_status dof_render_tile(const dof_scene *scene, const dof_camera *cam,
                           const dof_render_options *opt, int x0, int y0,
                           int x1, int y1, float *rgbz, size_t stride);

/* Where an adaptive render's samples go (dof_render_options.sample_first,
 * dof_reconstruct_options.first): the counts the render takes for the
 * plan's spp_map (each clamped to 1 .. DOF_MAX_SAMPLES) laid end to end
 * over npixels pixels, into first (npixels + 1 offsets, first[0] = 0).
 * Returns the samples in all, first[npixels]. */
size_t dof_sample_offsets(const uint32_t *spp_map, size_t npixels, size_t *first);

/*
 * Reconstruction: every traced sample reused by every pixel that sees it.
 * Under focal-plane targeting a sample traced through image position p from
 * lens point l whose first hit lies at axial depth z is seen from any other
 * lens point l' at image position
 *     p' = p + c(z) (l_x - l'_x, l'_y - l_y),   c(z) = (1/z - 1/F) / pitch,
 * with lens points in metres in the lens plane's (right, up) coordinates, F
 * the focus distance and pitch the change of the pinhole direction per
 * pixel (|cam->dpx|); c is 0 on the plane of focus, and a point at depth z
 * blurs over a disk of radius |c(z)| lens_radius pixels: dof_coc_px / 2
 * (docs/reconstruction.md).  The reconstruction picks `views` lens points
 * l'_j, a lattice mapped to the aperture and shared by the whole image
 * (centred on the lens centre and transformed to the aperture's second
 * moments; a pixel whose own samples see an edge blurred over more than
 * 1.5 sqrt(views) px takes a larger set, up to max_views), moves
 * every sample into every view, keeps in each sub-pixel cell of each view
 * the front-most surface (samples within depth_tolerance of the nearest
 * depth, relative, averaged) and gives each pixel the mean over views of
 * its cells.  Samples that cannot move (their first hit reflects or
 * transmits: what they show lies at another depth) count only at their own
 * pixel: a pixel with such a sample, or whose front in some view is one,
 * keeps the mean of its own samples (a fallback pixel), but for a sample
 * whose first hit is a flat mirror (DOF_LF_MIRROR): the mirror is a window
 * at its depth z, through which the point it shows, at its virtual depth
 * zv, moves by c(zv); in each view a cell whose front is the window shows
 * what those points bring to the cell, resolved by their depths as any
 * cell's (docs/reconstruction.md, "Flat mirrors").  So does a
 * sharp pixel, whose samples all move less than sharp_px, and a pixel
 * whose own samples see more than three surfaces (a cell keeps three).  Near
 * the image border some views of a pixel would show what lies outside the
 * image, where nothing was traced (judged by the shifts of its
 * neighbours' samples): the pixel takes the views that show only traced
 * content over their share of the lens, and its own samples whose lens
 * points lie in the rest over the rest (where none of its own does, those
 * of the pixels within two of it that do; a pixel with no such view keeps
 * its own mean).  A view no sample reaches takes the pixel's own mean.
 */
typedef struct dof_lf_sample {
    float px, py;             /* image position, pixels */
    float lx, ly;             /* lens point, m, (right, up): dof_camera_lens_point */
    float z;                  /* axial depth of the first hit, m, > 0; INFINITY: none */
    float r, g, b;            /* radiance */
    uint32_t fixed;           /* 0: moves by z; DOF_LF_MIRROR: a flat mirror at
                                 z shows the point at zv; any other nonzero
                                 (DOF_LF_FIXED): cannot move (the first hit
                                 reflects or transmits) */
    float zv;                 /* with DOF_LF_MIRROR: the axial depth of the
                                 point the mirror shows, unfolded through it
                                 (dof_scene_mirror_unfold), > 0; INFINITY:
                                 none.  Else unread. */
} dof_lf_sample;
#define DOF_LF_FIXED 1u
#define DOF_LF_MIRROR 2u

/* dof_reconstruct_options' defaults for views and max_views (below) */
#define DOF_RECONSTRUCT_DEFAULT_VIEWS 64
#define DOF_RECONSTRUCT_DEFAULT_MAX_VIEWS 256
#define DOF_RECONSTRUCT_MAX_VIEWS 4096       /* views and max_views at most */

typedef struct dof_reconstruct_options {
    int views;                /* virtual lens points, 1 .. 4096; 0 -> 64 */
    int cells;                /* depth-buffer cells per pixel side, 1 .. 4; 0 -> 1 */
    double depth_tolerance;   /* relative depth within which samples are one
                                 surface, 0 .. 0.5; 0 -> 0.02 */
    double sharp_px;          /* a pixel whose every sample moves less than this
                                 (px) in any view keeps its own mean; 0 -> 1 */
    uint64_t seed;            /* picks the views' lens points */
    unsigned char *kinds;     /* optional output (NULL: none): for each pixel of
                                 rows [y0, y1), laid out as rgbz (first pixel
                                 (0, y0), row stride `stride` pixels), how it
                                 was formed: a dof_reconstruct_kind */
    int max_views;            /* views for the largest blurs, views .. 4096; 0 ->
                                 256 when views is 0, else views.  A pixel
                                 whose own samples see an edge blurred over D
                                 px takes views x 4^t of them (at most this),
                                 the fewest that sample the edge's motion at
                                 most 1.5 px apart: D <= 1.5 sqrt(views) */
    const size_t *first;      /* per-pixel sample counts (NULL: spp every
                                 pixel): width x height + 1 offsets into
                                 `samples` over the whole image, row-major,
                                 first[0] = 0, pixel p's samples from
                                 first[p] to first[p + 1] (1 .. DOF_MAX_SAMPLES
                                 of them), as dof_render_options.samples
                                 writes an adaptive render's.  A sample of a
                                 pixel with n stands for spp / n of a
                                 uniform sample's share of the image, so a
                                 surface's coverage of a cell is counted by
                                 those weights; spp is then the count they
                                 are measured in (the plan's S, say) */
    int stats_x0, stats_x1;   /* the columns [stats_x0, stats_x1) whose pixels
                                 dof_reconstruct_rows counts in its stats;
                                 both 0: every column.  A renderer that
                                 traced a margin beyond its image and
                                 reconstructs the larger image counts its
                                 image's columns (its rows it picks by the
                                 rows it asks for).  0 <= stats_x0 <=
                                 stats_x1 <= width, else
                                 DOF_ERR_OUT_OF_RANGE */
    int first_order;          /* 1: a surface's radiance in a cell it covers
                                 is its samples' mean moved to the cell's
                                 centre by the surface's gradient, fitted to
                                 the samples of the pixel and its neighbours
                                 (docs/reconstruction.md, "Smooth shading":
                                 lower error where shading is smooth, about
                                 a quarter more reconstruction time); 0
                                 (default): the samples' mean */
} dof_reconstruct_options;

/* How dof_reconstruct_rows formed a pixel (dof_reconstruct_options.kinds);
 * each kept-mean kind is counted in the dof_reconstruct_stats field named
 * beside it. */
typedef enum dof_reconstruct_kind {
    DOF_RECON_RESOLVED = 0,   /* from the views */
    DOF_RECON_FIXED = 1,      /* its own mean: cannot move (fallback_pixels) */
    DOF_RECON_SHARP = 2,      /* its own mean: sharp (sharp_pixels) */
    DOF_RECON_BORDER = 3,     /* its own mean: every view looks past the border
                                 (border_pixels) */
    DOF_RECON_COMPLEX = 4,    /* its own mean: more than three surfaces,
                                 with its eight neighbours' depths
                                 (complex_pixels) */
    DOF_RECON_PARTIAL = 5,    /* near the border: views and its own samples
                                 (partial_pixels) */
    DOF_RECON_UNIFORM = 6     /* its own mean: never written by
                                 dof_reconstruct_rows; a renderer that skips
                                 the reconstruction for the whole image,
                                 because a pilot found little to gain
                                 (dof_reconstruct_own_kind), marks its
                                 pixels so.  Kept like kinds 1-4 by the sums
                                 and the reach below */
} dof_reconstruct_kind;

typedef struct dof_reconstruct_stats {
    size_t pixels;            /* pixels written */
    size_t fallback_pixels;   /* of those, kept their own samples' mean: a sample
                                 of theirs (or their front in a view) cannot move */
    size_t sharp_pixels;      /* kept their own mean: sharp (see sharp_px) */
    size_t border_pixels;     /* kept their own mean: every view of theirs would
                                 show what lies past the image border, where
                                 nothing was traced */
    size_t complex_pixels;    /* kept their own mean: their samples see more than
                                 three surfaces (a cell keeps three layers) */
    size_t empty_views;       /* (pixel, view) pairs no sample reached */
    size_t partial_pixels;    /* resolved from the views that show only traced
                                 content, the rest of the lens from their own
                                 samples (near the image border) */
    size_t more_view_pixels;  /* resolved from more than `views` views (an edge
                                 blurred over more than 1.5 sqrt(views) px) */
} dof_reconstruct_stats;

/* Reconstructs rows [y0, y1) of the camera's image from `samples` (spp per
 * pixel, laid out as dof_render_options.samples writes them) into the R, G,
 * B floats of `rgbz` (four floats a pixel, Z left as it is), whose first
 * pixel is (0, y0), row stride `stride` pixels.  Each pixel depends only on
 * the samples and the options, not on the rows asked for: bands may be
 * reconstructed on any threads in any order, bit-identically.  Allocates
 * its work buffers (DOF_ERR_NO_MEMORY); DOF_ERR_OUT_OF_RANGE for a sample
 * with a non-finite position, a depth not > 0 or a NaN radiance, or options
 * out of range.  `stats` (may be NULL) is added to, not cleared. */
dof_status dof_reconstruct_rows(const dof_camera *cam, const dof_lf_sample *samples, int spp,
                                const dof_reconstruct_options *opt, int y0, int y1, float *rgbz,
                                size_t stride, dof_reconstruct_stats *stats);

/* Rows [y0, y1) cut into `bands` bands of about equal reconstruction work,
 * y[0] = y0 <= y[1] <= ... <= y[bands] = y1: band k is rows [y[k],
 * y[k + 1]), for dof_reconstruct_rows on threads of their own.  The work is estimated
 * from the samples (laid out as for dof_reconstruct_rows, with opt's
 * first for per-pixel counts): a pixel resolved from the views costs
 * about spp samples a view, its views as the reconstruction picks them; a
 * pixel kept as its own mean, next to nothing.  Equal rows are no equal
 * work where the blur gathers in part of the image (a blurred foreground
 * along the bottom, a sharp sky above).  The bands change no bit of the
 * image.  DOF_ERR_NULL for a NULL pointer; DOF_ERR_OUT_OF_RANGE for bands
 * < 1, spp out of 1 .. DOF_MAX_SAMPLES, rows outside [0, height), options
 * out of range or offsets that leave a pixel empty; DOF_ERR_NO_MEMORY. */
dof_status dof_reconstruct_bands(const dof_camera *cam, const dof_lf_sample *samples, int spp,
                                 const dof_reconstruct_options *opt, int y0, int y1, int bands,
                                 int *y);

/* What reconstruction can gain at most, from the samples themselves: the
 * share of the image's sampling variance held by the pixels it kept as
 * their own mean (kinds 1-4 and 6; `kinds` as dof_reconstruct_options.kinds
 * wrote it, npixels of them, the samples laid out as for
 * dof_reconstruct_rows from the same first pixel).  A pixel's variance is
 * that of its own samples' mean (the unbiased sample variance of R, G and B
 * over spp, averaged over the three): uniform sampling's squared error
 * there.  A kept pixel keeps that error, so with share k reconstruction
 * lowers the image's squared error at most 1/k-fold at the same spp, and
 * needs at least k times uniform's rays for uniform's error: at most 1/k
 * times fewer.  An estimate: stratified samples vary less than the sample
 * variance says, alike in kept and resolved pixels only roughly.  A pixel
 * with a radiance saturated to FLT_MAX is left out.  0 when
 * no pixel's samples vary (or spp is 1, which tells no variance); -1 for a
 * NULL array or spp < 1. */
double dof_reconstruct_kept_share(const struct dof_lf_sample *samples, int spp,
                                  const unsigned char *kinds, size_t npixels);

/* The same for per-pixel counts: pixel p's samples from first[p] to
 * first[p + 1] (npixels + 1 offsets into samples, as for
 * dof_reconstruct_options.first); a pixel with one sample tells no
 * variance and is left out.  -1 for a NULL array or offsets that do not
 * increase. */
double dof_reconstruct_kept_share_counts(const struct dof_lf_sample *samples, const size_t *first,
                                         const unsigned char *kinds, size_t npixels);

/* The two sums whose ratio is that share: sums[0] the kept pixels'
 * variance, sums[1] every pixel's (first NULL: spp samples a pixel, as
 * dof_reconstruct_kept_share; else per-pixel offsets, as
 * dof_reconstruct_kept_share_counts).  Unlike the share they add over
 * pixel ranges: a renderer whose image is part of the rows it
 * reconstructed (a margin traced beyond the border, tiles) calls it for
 * each row's run of image pixels, adds the sums and divides.  Both 0 where
 * no pixel's samples vary.  DOF_ERR_NULL for a NULL array;
 * DOF_ERR_OUT_OF_RANGE for spp < 1 without offsets, or offsets that do not
 * increase; sums is left alone on an error. */
dof_status dof_reconstruct_kept_sums(const struct dof_lf_sample *samples, int spp,
                                     const size_t *first, const unsigned char *kinds,
                                     size_t npixels, double sums[2]);

/* How far reconstruction by the thin-lens rule can reach for one pixel:
 * the image area, in pixels, of the surface positions its lens integral
 * sees, over which the traced samples lie at the image's density, so
 * about that many times its own samples carry anything of its value.  A
 * surface of shift c (dof_reconstruct_shift) shows the pixel what lies
 * within its blur kernel, the aperture scaled by |c| px a metre of lens:
 * the pixel grown by it, of area 1 + kx + ky + A (the kernel's widths
 * along x and y and its area; pi D^2 / 4 + 2 D + 1 for a disk of D px).
 * The pixel's n samples (s, as dof_reconstruct_rows reads them) give its
 * least and greatest shift: one surface (its depths within the default
 * depth tolerance of each other, or its shifts moving less than half a
 * pixel apart over the lens) takes the larger area of the two; two surfaces take the nearer one's, since it decides which lens
 * points see it and which see what lies behind, and only rays within its
 * blur of the pixel tell that (a model: an estimator that knew the edge
 * to be straight could draw on more).  A flat mirror's samples
 * (DOF_LF_MIRROR): a pixel that sees one surface, all of it window, takes
 * the area of what the mirror shows (its shift at zv), whatever the
 * window's blur; elsewhere that area counts where it is the larger.  1 for a pixel reconstruction keeps as its own
 * mean (kind 1-4 or 6, dof_reconstruct_kind) or a pinhole camera, and where no
 * sample has a depth > 0 (a sample that hit nothing has depth INFINITY
 * and reaches as far as the blur at infinity, as the reconstruction moves
 * it); -1 for NULL or n < 1. */
double dof_reconstruct_pixel_reach(const dof_camera *cam, const struct dof_lf_sample *s, int n,
                                   unsigned char kind);

/* The most reconstruction can gain, from the samples themselves: sums[1]
 * the image's sampling variance (every pixel's, as for
 * dof_reconstruct_kept_sums), sums[0] the same with each pixel's divided
 * by its reach (dof_reconstruct_pixel_reach, `kinds` as
 * dof_reconstruct_options.kinds wrote them).  If a pixel's squared error
 * falls as one over the samples it draws on (uniform sampling's does at
 * least that fast), no reconstruction that draws only on the samples
 * within reach of each pixel gets below sums[0] at the same spp, so it
 * needs at least sums[0] / sums[1] of uniform's rays for uniform's
 * error: at most sums[1] / sums[0] times fewer.  The fallbacks are in it
 * (a kept pixel reaches 1); the kept pixels' share bounds the same more
 * loosely.  They add over pixel ranges as dof_reconstruct_kept_sums;
 * errors as there, and DOF_ERR_NULL for a NULL camera. */
dof_status dof_reconstruct_reach_sums(const dof_camera *cam, const struct dof_lf_sample *samples,
                                      int spp, const size_t *first, const unsigned char *kinds,
                                      size_t npixels, double sums[2]);

/* The options dof_reconstruct_rows uses for `opt` (NULL: all defaults):
 * every field left 0 given its default (views 64; cells 1; depth_tolerance
 * 0.02; sharp_px 1; max_views 256 when views is 0, else views; max_views
 * below views raised to it), the rest copied, into *out.
 * DOF_ERR_OUT_OF_RANGE (and *out untouched) for a field out of its range;
 * DOF_ERR_NULL when out is NULL.  Reconstructing with *out gives the same
 * bits as with opt. */
dof_status dof_reconstruct_defaults(const dof_reconstruct_options *opt,
                                    dof_reconstruct_options *out);

/* The kind a pixel's own n samples give it, as dof_reconstruct_rows
 * decides it with options opt (NULL: the defaults; its sharp_px and
 * depth_tolerance count): DOF_RECON_FIXED where a sample cannot move,
 * else DOF_RECON_SHARP where every sample moves less than sharp_px in any
 * view, else DOF_RECON_COMPLEX where they see more than three surfaces,
 * else DOF_RECON_RESOLVED.  The rows resolve a pixel this calls complex
 * where its eight neighbours' depths join its own into at most three
 * surfaces (a slanted or receding surface whose few samples lie farther
 * apart in depth than one surface's), and the border's kinds (3 and 5) depend on
 * the neighbours and the image's edge: neither is given here, so over a pilot
 * (a part of the image traced first) the kinds and
 * dof_reconstruct_reach_sums bound what reconstruction could gain there
 * a little loosely, before the rest is traced: a renderer that finds
 * little (doftrace: below 1.1x) traces the rest without keeping its
 * samples.  -1 for a NULL camera or samples, n outside 1 ..
 * DOF_MAX_SAMPLES, an option out of range (dof_reconstruct_defaults) or a
 * sample that dof_reconstruct_rows would refuse. */
int dof_reconstruct_own_kind(const dof_camera *cam, const struct dof_lf_sample *s, int n,
                             const dof_reconstruct_options *opt);

/* The image shift of a sample at axial depth z per metre of lens offset,
 * c(z) above, in pixels per metre (0 on the plane of focus). */
double dof_reconstruct_shift(const dof_camera *cam, double z);

#ifdef __cplusplus
}
#endif

#endif /* DOF_SCENE_H */
