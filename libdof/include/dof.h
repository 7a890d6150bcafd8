/*
 * dof.h - libdof's camera: a physical thin lens for ray tracers.
 *
 * A camera described as a photographer describes one (focal length, film,
 * f-stop, focus distance, aperture shape), rays that give correct depth of
 * field by focal-plane targeting, deterministic aperture samplers, and the
 * optics that predict how blurred any depth will be (circle of confusion,
 * hyperfocal distance, limits of acceptable sharpness).  The formulas are
 * those of docs/optics.md.  This header is the whole camera library; the
 * POV-Ray scene reader and tracer built on it are in dof_scene.h.
 *
 * Units: metres for lengths, radians for angles, pixels for image positions.
 * Any other length unit works as well if the focal length, the film, the
 * focus distance and the scene all share it: the camera is scale-free (its
 * rays and its blur in pixels depend only on ratios of lengths).  Only the
 * defaults are metres (36 x 24 mm film = 0.036 x 0.024): a scene in
 * millimetres sets film_width = 36, film_height = 24.
 *
 * DO THIS
 *   1. Describe the lens; zero means default (36 x 24 mm film, disk
 *      aperture, fixed field of view, vertical fit):
 *        dof_lens lens = { .focal_length = 0.050, .f_number = 3.5,
 *                          .focus_distance = 0.5 };
 *   2. Build the camera once for an image size and a view:
 *        dof_camera cam;
 *        dof_camera_desc desc = { .lens = lens, .width = 640, .height = 480,
 *                                 .eye = {0, 0, 0}, .look_at = {0, 0, 1} };
 *        if (dof_camera_init(&cam, &desc) != DOF_OK) ... dof_status_string()
 *   3. For every pixel (i, j) and sample s < k*k, draw a pixel and a lens
 *      sample and make the ray; trace it with your own renderer:
 *        double p[2], l[2];
 *        dof_sample_jittered(seed, i, j, s, k, DOF_DIM_PIXEL, p);
 *        dof_sample_jittered(seed, i, j, s, k, DOF_DIM_LENS, l);
 *        dof_ray r = dof_camera_ray(&cam, i + p[0], j + p[1], l[0], l[1]);
 *      (dof_camera_rays makes many rays in one call, bit for bit the same;
 *      dof_sample_stratified stratifies any sample count, not only k*k.)
 *   4. Predict the blur of any depth, to check a render or place an object:
 *        double coc = dof_coc_px(&cam.lens, depth, 640, 480);   (diameter)
 *
 * CONVENTIONS
 *   Image positions are continuous: (0, 0) is the top-left corner of the
 *   top-left pixel, x grows to the right (columns), y grows downwards (rows),
 *   pixel (i, j) covers [i, i+1) x [j, j+1) and its centre is (i+0.5, j+0.5).
 *   The camera looks from `eye` towards `look_at`; `up` (default +y) fixes
 *   the roll.  With DOF_LEFT_HANDED (the default, POV-Ray's and pbrt's
 *   convention) image-right is up x forward: a camera at the origin looking
 *   along +z with up +y has +x on the right, exactly as in POV-Ray.  With
 *   DOF_RIGHT_HANDED image-right is forward x up (OpenGL: looking along -z
 *   with up +y puts +x on the right).  The wrong choice mirrors the image
 *   left to right and nothing fails, so check it once, in one line: a point
 *   your renderer calls right of the view axis must land right of centre,
 *     dof_camera_project(&cam, right_point, &px, NULL, NULL) && px > cam.width / 2.0
 *   (right_point = look_at + your camera's right vector); if it does not,
 *   use the other handedness.
 *
 *   Depth means axial depth: distance along the view axis, not along the ray.
 *   The plane of focus is perpendicular to the view axis.
 *
 *   Two field-of-view models (dof_fov_model):
 *   - DOF_FOV_FIXED (default): the film sits one focal length behind the lens
 *     whatever the focus, so vfov = 2 atan(h / 2f).  The write-up's and
 *     POV-Ray's convention: refocusing does not change the framing.
 *   - DOF_FOV_BREATHING: the textbook thin lens; the film sits at the image
 *     distance v = f d_f / (d_f - f), so the view narrows as the focus comes
 *     closer.  Needs d_f > f.
 *   Every optics function uses the lens's own model, so a prediction agrees
 *   with a render made with the same lens.
 *
 *   Aperture size: the aperture "diameter" is A = f / N.  A disk has
 *   diameter A; a square has side A (the write-up's and POV-Ray's square
 *   bokeh); a regular polygon has its blade tips on the circle of diameter A.
 *
 * THREADS
 *   dof_lens and dof_camera are plain values.  A camera is built once and is
 *   read-only afterwards; every function taking a const pointer may be called
 *   from any number of threads at once.  Nothing in this header allocates,
 *   does I/O, reads the clock or keeps global state (beyond one cached flag:
 *   whether the processor has AVX2).
 *
 * libdof's camera DOES NOT
 *   - model thick lenses, aberrations, vignetting or diffraction;
 *   - tilt or shift the lens (the plane of focus is always fronto-parallel);
 *   - pick samples for you: samplers and warps are separate functions;
 *   - intersect rays with anything: that is the renderer's job (dof_scene.h
 *     has a small tracer of its own);
 *   - depend on anything but the C99 standard library and libm.
 */
#ifndef DOF_H
#define DOF_H

#include <stdint.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DOF_VERSION_MAJOR 0
#define DOF_VERSION_MINOR 4
#define DOF_VERSION_PATCH 0
#define DOF_VERSION_STRING "0.4.0"

/* The library's version string, for checking the one linked at run time. */
const char *dof_version(void);

/* Every function that can fail returns one of these; each invalid input has
 * its own.  The codes after "scene layer" come only from dof_scene.h's
 * functions; they are here so that both layers share one enum. */
typedef enum dof_status {
    DOF_OK = 0,
    DOF_ERR_NULL,            /* a required pointer argument is NULL */
    DOF_ERR_FOCAL_LENGTH,    /* focal length <= 0, NaN or infinite */
    DOF_ERR_F_NUMBER,        /* f-number < 0 or NaN */
    DOF_ERR_FILM,            /* film width or height < 0, NaN or infinite */
    DOF_ERR_FOCUS,           /* focus distance < 0 or NaN */
    DOF_ERR_FOCUS_INSIDE_FOCAL_LENGTH, /* breathing model with focus <= f */
    DOF_ERR_APERTURE_SHAPE,  /* not a dof_aperture_shape */
    DOF_ERR_BLADES,          /* polygon aperture with fewer than 3 blades */
    DOF_ERR_ROTATION,        /* aperture rotation NaN or infinite */
    DOF_ERR_FOV_MODEL,       /* not a dof_fov_model */
    DOF_ERR_FIT,             /* not a dof_fit */
    DOF_ERR_FIELD_OF_VIEW,   /* the lens and film give a field of view too
                                close to 180 degrees to represent */
    DOF_ERR_IMAGE_SIZE,      /* width or height < 1 or > DOF_MAX_IMAGE_SIDE */
    DOF_ERR_VECTOR,          /* eye, look_at or up not finite */
    DOF_ERR_EYE_AT_LOOK_AT,  /* eye and look_at coincide */
    DOF_ERR_UP_PARALLEL,     /* up is zero or parallel to the view axis */
    DOF_ERR_HANDEDNESS,      /* not a dof_handedness */
    DOF_ERR_DEPTH,           /* depth <= 0 or NaN */
    DOF_ERR_COC,             /* acceptable circle of confusion <= 0 or NaN */
    DOF_ERR_OUT_OF_RANGE,    /* an argument outside its documented range */
    DOF_ERR_NO_SOLUTION,     /* no depth has the requested blur */
    /* scene layer */
    DOF_ERR_IO,              /* a file could not be opened, read or written */
    DOF_ERR_SYNTAX,          /* a scene file is malformed (see dof_error) */
    DOF_ERR_UNSUPPORTED,     /* a scene uses something outside the subset */
    DOF_ERR_SCENE,           /* a scene value is invalid (see dof_error) */
    DOF_ERR_LIMIT,           /* a documented limit would be exceeded */
    DOF_ERR_NO_MEMORY,       /* an allocation failed */
    DOF_STATUS_COUNT
} dof_status;

/* A fixed English sentence for a status; never NULL. */
const char *dof_status_string(dof_status status);

typedef enum dof_aperture_shape {
    DOF_APERTURE_DISK = 0,   /* default */
    DOF_APERTURE_SQUARE,     /* side f/N, axis-aligned before rotation */
    DOF_APERTURE_POLYGON     /* regular, `blades` sides, tips on diameter f/N */
} dof_aperture_shape;

typedef enum dof_fov_model {
    DOF_FOV_FIXED = 0,       /* default: film at f, framing independent of focus */
    DOF_FOV_BREATHING        /* film at v = f d_f / (d_f - f) */
} dof_fov_model;

typedef enum dof_fit {
    DOF_FIT_VERTICAL = 0,    /* default: film height spans the image height */
    DOF_FIT_HORIZONTAL       /* film width spans the image width */
} dof_fit;

/*
 * A lens and film.  Zero means default for every field but focal_length,
 * which has none (a lens without a focal length is a mistake, not a choice):
 *   film_width 0       -> 0.036 m       film_height 0 -> 0.024 m
 *   f_number 0         -> pinhole (as is INFINITY)
 *   focus_distance 0   -> INFINITY (focused at infinity)
 *   aperture 0         -> disk          blades 0      -> 0 (only polygons use it)
 *   rotation 0         -> blade tip on the image-right axis
 *   fov_model 0        -> fixed FOV     fit 0         -> vertical
 * With vertical fit only film_height affects the image (its width follows
 * the image's aspect ratio with square pixels); with horizontal fit only
 * film_width does.
 */
typedef struct dof_lens {
    double focal_length;      /* m, > 0, required */
    double film_width;        /* m */
    double film_height;       /* m */
    double f_number;          /* N; aperture diameter f/N; 0 or INFINITY: pinhole */
    double focus_distance;    /* m, axial; finite > 0 or INFINITY */
    dof_aperture_shape aperture;
    int blades;               /* polygon: >= 3 */
    double rotation;          /* rad, from image-right toward image-up (y up) */
    dof_fov_model fov_model;
    dof_fit fit;
} dof_lens;

/* Validates `in` and writes it to `out` with every default filled in.
 * `out` may equal `in`.  On error `out` is left untouched. */
dof_status dof_lens_resolve(const dof_lens *in, dof_lens *out);

/* Optics: pure functions of a lens.  Defaults are applied as by
 * dof_lens_resolve, so a zero-default lens may be passed.  Functions
 * returning double return NaN only when given an invalid lens or argument;
 * the dof_status (_s) forms say why. */

/* True (1) for a pinhole lens (f_number 0 or infinite). */
int dof_is_pinhole(const dof_lens *lens);

/* Aperture "diameter" A = f/N in m (0 for a pinhole): disk diameter, square
 * side, polygon circumdiameter.  The write-up's values: 50 mm at f/3.5 -> 14.2857 mm;
 * f/0.025 -> 2 m; 1600 mm at f/16 -> 100 mm. */
double dof_aperture_diameter(const dof_lens *lens);

/* Distance from the lens to the film in m under the lens's FOV model:
 * f (fixed) or f d_f / (d_f - f) (breathing; f at infinite focus). */
double dof_film_distance(const dof_lens *lens);

/* Vertical and horizontal field of view of the whole film, in radians:
 * 2 atan(h / 2v) and 2 atan(w / 2v) with v = dof_film_distance().
 * 50 mm on 36 x 24 mm film, fixed FOV: vfov = 26.9915 degrees. */
double dof_vfov(const dof_lens *lens);
double dof_hfov(const dof_lens *lens);

/* Field of view of a width x height image under the lens's fit, radians. */
dof_status dof_image_fov(const dof_lens *lens, int width, int height,
                         double *hfov, double *vfov);

/* Circle of confusion: diameter on the film (m) of the blur of a point at
 * axial depth `depth` (m, > 0, may be INFINITY):
 *   fixed FOV:  c = A f |d - d_f| / (d d_f)
 *   breathing:  c = A f |d - d_f| / (d (d_f - f))
 * For a square the value is the side of the blur square; for a polygon the
 * circumdiameter of the blur polygon. */
dof_status dof_coc_film_s(const dof_lens *lens, double depth, double *coc);
double dof_coc_film(const dof_lens *lens, double depth);

/* The same blur in pixels of a width x height image (the film axis chosen
 * by the lens's fit spans that axis of the image). */
dof_status dof_coc_px_s(const dof_lens *lens, double depth, int width,
                        int height, double *coc_px);
double dof_coc_px(const dof_lens *lens, double depth, int width, int height);

/* Pixels per metre of film for a width x height image under the lens's fit. */
double dof_px_per_film_m(const dof_lens *lens, int width, int height);

/* Hyperfocal distance for an acceptable film CoC `coc` (m):
 * H = f^2 / (N c) + f.  This is the textbook (DOFMaster) value and is also
 * exact for the breathing model.  Under the fixed-FOV model a point at
 * infinity is acceptably sharp from f^2/(N c) on; dof_depth_for_coc() gives
 * that model-exact value.  A pinhole gives H = f.
 * 50 mm, f/8, c = 0.03 mm -> 10.4667 m. */
dof_status dof_hyperfocal_s(const dof_lens *lens, double coc, double *h);
double dof_hyperfocal(const dof_lens *lens, double coc);

/* Textbook near and far limits of acceptable sharpness (Wikipedia's depth
 * of field article, DOFMaster), with H the hyperfocal distance above:
 *     D_n = s (H - f) / (H + s - 2f),   D_f = s (H - f) / (H - s),
 * far is INFINITY for s >= H.  Focused at H: near = H / 2; focus at infinity:
 * near = H - f = f^2 / (N c); s = f: both f; s < f: DOF_ERR_OUT_OF_RANGE.  A
 * pinhole gives near = 0 and far = INFINITY (everything is sharp).  These are
 * exact for the breathing model (a point at either limit blurs by exactly c
 * on the film); under the fixed-FOV model dof_depth_for_coc() gives the
 * model-exact limits.
 * 50 mm, f/8, c = 0.03 mm, s = 3 m -> 2.3379 m and 4.1853 m. */
dof_status dof_limits(const dof_lens *lens, double coc, double *near_m,
                      double *far_m);

/* Model-exact inverse of dof_coc_film: the depth on the near (side < 0) or
 * far (side > 0) side of focus whose film CoC is `coc`.  Far depths saturate:
 * DOF_ERR_NO_SOLUTION when `coc` is past the far side's limit (the CoC at
 * infinity), INFINITY when exactly at it.  Near depths exist for any coc.
 * With `side` = 0 and coc = 0 returns the focus distance. */
dof_status dof_depth_for_coc(const dof_lens *lens, double coc, int side,
                             double *depth);

typedef struct dof_vec3 { double x, y, z; } dof_vec3;

typedef struct dof_ray {
    dof_vec3 origin;          /* on the lens, world space, m */
    dof_vec3 dir;             /* unit length */
} dof_ray;

/* Camera: a lens, an image size and a view, built once into a plain value. */
#define DOF_MAX_IMAGE_SIDE 65536
#define DOF_MAX_BLADES 64

typedef enum dof_handedness {
    DOF_LEFT_HANDED = 0,      /* default; POV-Ray, pbrt: right = up x forward */
    DOF_RIGHT_HANDED          /* right = forward x up */
} dof_handedness;

/* What the camera is built from.  `handedness` decides which side of the
 * view axis is image-right, and so whether a scene comes out mirrored:
 * - DOF_RIGHT_HANDED: right = forward x up.  A right-handed scene (OpenGL,
 *   most renderers written with right-handed vector maths: x right, y up,
 *   the camera looking along -z) renders as its author sees it.
 * - DOF_LEFT_HANDED (default): right = up x forward.  A left-handed scene
 *   (POV-Ray, pbrt) renders as its author sees it; a right-handed one comes
 *   out mirrored left to right (x of the image flipped, up and depth and
 *   every blur unchanged), which looks plausible: check with the one line
 *   of CONVENTIONS above. */
typedef struct dof_camera_desc {
    dof_lens lens;
    int width, height;        /* pixels, 1 .. DOF_MAX_IMAGE_SIDE */
    dof_vec3 eye, look_at;    /* m, world space */
    dof_vec3 up;              /* zero -> (0, 1, 0); need not be orthogonal */
    dof_handedness handedness;
} dof_camera_desc;

/*
 * A built camera: a plain value.  The fields are readable; change them only
 * through dof_camera_init, which sets every byte (what an aperture does not
 * use is zero), so cameras built from one description compare equal with
 * memcmp.  For pixel position (px, py) the pinhole ray's
 * direction is d = d00 + px * dpx + py * dpy, whose component along
 * `forward` is exactly 1, so the pinhole ray meets the plane of focus at
 * eye + focus * d.
 */
typedef struct dof_camera {
    dof_lens lens;            /* resolved */
    int width, height;
    dof_vec3 eye;
    dof_vec3 right, up, forward;  /* orthonormal basis, world space */
    dof_vec3 d00;             /* pinhole direction at image position (0, 0) */
    dof_vec3 dpx, dpy;        /* change of that direction per pixel in x, y */
    double tan_half_w;        /* tan(hfov/2) of the image */
    double tan_half_h;        /* tan(vfov/2) of the image */
    double focus;             /* axial focus distance, m (may be INFINITY) */
    double inv_focus;         /* 1/focus, 0 at infinity */
    double dir_scale, offset_scale;  /* ray direction = d dir_scale - o offset_scale */
    double lens_radius;       /* A/2, m; 0 for a pinhole */
    double px_per_film_m;     /* image pixels per metre of film */
    /* aperture tables: polygon vertices at unit circumradius, rotated,
     * the first repeated at [poly_n]; cos and sin of the rotation */
    int poly_n;
    double poly_x[DOF_MAX_BLADES + 1], poly_y[DOF_MAX_BLADES + 1];
    double rot_c, rot_s;
} dof_camera;

dof_status dof_camera_init(dof_camera *cam, const dof_camera_desc *desc);

/*
 * The ray for continuous image position (px, py) and lens sample (u, v) in
 * [0,1)^2, by focal-plane targeting: the pinhole ray through (px, py) meets
 * the plane of focus at P; the ray leaves the lens point for (u, v) and
 * passes through P.  At infinite focus every lens ray of a pixel is parallel
 * to its pinhole ray.  The direction is unit length and finite for any
 * finite px, py and any u, v (values outside [0,1) are clamped).
 */
dof_ray dof_camera_ray(const dof_camera *cam, double px, double py,
                       double u, double v);

/* Many rays at once: samples[4 i .. 4 i + 3] = (px, py, u, v) of ray i;
 * rays[i] = dof_camera_ray(cam, px, py, u, v), bit for bit.  The loop has
 * no call per ray, so a compiler can overlap the rays' arithmetic. */
void dof_camera_rays(const dof_camera *cam, size_t n, const double *samples,
                     dof_ray *rays);

/* dof_camera_rays, and in lens_xy[2 i], lens_xy[2 i + 1] the lens point of
 * ray i, dof_camera_lens_point(cam, u, v) bit for bit (what a renderer
 * records for dof_reconstruct_rows), computed once for both.  lens_xy may
 * be NULL: the rays alone, as dof_camera_rays. */
void dof_camera_rays_lens(const dof_camera *cam, size_t n, const double *samples,
                          dof_ray *rays, double *lens_xy);

/* The same camera seen through an image `margin` pixels larger on every
 * side: pixel (x, y) of *out is pixel (x - margin, y - margin) of *cam,
 * its rays for image position (px + margin, py + margin) those of *cam for
 * (px, py) (to the rounding of the moved corner, d00; the change per pixel
 * is kept bit for bit), and its film, field of view and dof_coc_px scale
 * grown with it, so that a depth blurs by the same pixels.  For a renderer
 * that traces beyond the border what a reconstruction of the image needs
 * (dof_reconstruct_rows of rows [margin, margin + height)).
 * DOF_ERR_NULL; DOF_ERR_OUT_OF_RANGE for margin < 0; DOF_ERR_IMAGE_SIZE
 * when a side would pass DOF_MAX_IMAGE_SIDE. */
dof_status dof_camera_margin(const dof_camera *cam, int margin, dof_camera *out);

/* The pinhole ray through (px, py): origin eye, unit direction. */
dof_ray dof_camera_pinhole_ray(const dof_camera *cam, double px, double py);

/* The lens point for sample (u, v), in metres, in the lens plane's
 * (right, up) coordinates: the aperture warp scaled to the lens. */
void dof_camera_lens_point(const dof_camera *cam, double u, double v,
                           double lens_xy[2]);

/* Projects a world point to continuous image position and axial depth.
 * Returns 0 (and leaves outputs alone) for points at or behind the eye. */
int dof_camera_project(const dof_camera *cam, dof_vec3 p, double *px,
                       double *py, double *depth);

/* The ray of dof_camera_ray in single precision, for renderers whose
 * vectors are float: the double ray rounded to float (dir stays unit length
 * to float rounding).  The double path is untouched.  Far from the world
 * origin a float origin loses more than the double one: 2^-24 of |eye|. */
void dof_camera_ray_f(const dof_camera *cam, double px, double py, double u,
                      double v, float origin[3], float dir[3]);

/* Helpers for renderers that describe their camera by a field of view and
 * their focus by an object. */

/* Axial depth of a world point for a camera at `eye` looking at `look_at`:
 * (point - eye) . unit(look_at - eye), the depth dof_camera_project gives
 * (bit for bit) without building a camera first.  Negative or 0 at and
 * behind the eye; +-INFINITY only when the true depth is beyond DBL_MAX,
 * never NaN.  DOF_ERR_VECTOR for non-finite input,
 * DOF_ERR_EYE_AT_LOOK_AT when eye and look_at coincide. */
dof_status dof_axial_depth(dof_vec3 eye, dof_vec3 look_at, dof_vec3 point,
                           double *depth);

/* Focuses desc->lens on a world point: focus_distance becomes the point's
 * axial depth from desc->eye towards desc->look_at, so the point is sharp
 * (its CoC is 0) in the camera dof_camera_init then builds.  DOF_ERR_DEPTH
 * for a point at or behind the eye (or so far that its depth overflows);
 * desc is left untouched on error. */
dof_status dof_focus_on(dof_camera_desc *desc, dof_vec3 point);

/* The focal length, in the film's unit, that gives the lens a field of view
 * `fov` (radians, 0 < fov < pi) across the film's height (axis =
 * DOF_FIT_VERTICAL) or width (DOF_FIT_HORIZONTAL), under the lens's FOV
 * model and focus: the inverse of dof_vfov / dof_hfov.  lens->focal_length
 * is ignored (0 is fine); every other field is used with its default.
 *   fixed FOV:  f = h / (2 tan(fov/2))
 *   breathing:  v = h / (2 tan(fov/2)), f = v d_f / (v + d_f)  (f = v at
 *               infinite focus; always f < d_f)
 * With axis equal to the lens's fit this is the image's field of view along
 * that axis for every image size (the other axis follows the aspect ratio).
 * 26.9915 degrees across 24 mm film -> 50 mm.  DOF_ERR_OUT_OF_RANGE for a
 * bad fov, DOF_ERR_FIT for a bad axis, the lens's own errors otherwise. */
dof_status dof_focal_length_for_fov(const dof_lens *lens, double fov,
                                    dof_fit axis, double *focal_length);

/* Aperture warps: [0,1)^2 onto the aperture's shape, area-uniform, so
 * uniform (or stratified) samples stay so on the lens.  Square [-1,1]^2: */
void dof_warp_square(double u, double v, double out[2]);
/* Unit disk by Shirley and Chiu's concentric mapping (strata stay compact). */
void dof_warp_disk(double u, double v, double out[2]);
/* Regular n-gon (3 <= n <= DOF_MAX_BLADES) inscribed in the unit circle with
 * a vertex at angle `rotation` from +x: u picks the fan triangle and the
 * position across it, v the radial position (sqrt), so the map is
 * continuous, area-uniform and keeps strata compact. */
void dof_warp_polygon(double u, double v, int n, double rotation,
                      double out[2]);

/*
 * Samplers, deterministic and counter-based: every number is a pure function of (seed, pixel x, pixel y, sample index,
 * dimension): no state, the same on every machine and thread count.
 * Dimensions separate independent uses within one sample; DOF_DIM_PIXEL and
 * DOF_DIM_LENS are the two the render loop uses.
 */
enum { DOF_DIM_PIXEL = 0, DOF_DIM_LENS = 1 };

/* 64-bit integer hash used by the samplers (a bijective mixer). */
uint64_t dof_hash64(uint64_t x);

/* Uniform double in [0,1) from 53 bits of h. */
double dof_u01(uint64_t h);

/* Random square: two independent uniform numbers in [0,1) with 32 bits
 * each (the write-up's unstratified aperture sampling). */
void dof_sample_random(uint64_t seed, uint32_t x, uint32_t y, uint32_t index,
                       uint32_t dim, double out[2]);

/* Jittered k x k: sample `index` in [0, k*k) falls in its own stratum of
 * the unit square, uniformly inside it.  The assignment of indices to strata
 * is a pseudo-random permutation per (pixel, dimension), so the pixel and
 * lens dimensions of one sample are not correlated.  Indices >= k*k start a
 * new, independently permuted k x k set.  k must be >= 1 (k = 0 acts as 1). */
void dof_sample_jittered(uint64_t seed, uint32_t x, uint32_t y, uint32_t index,
                         uint32_t k, uint32_t dim, double out[2]);

/* Stratified for any count n >= 1 (n = 0 acts as 1): sample `index` in
 * [0, n) falls in its own cell of an equal-area partition of the unit
 * square, uniformly inside it.  For n = k*k the cells are the k x k grid and
 * the numbers are dof_sample_jittered's with that k, bit for bit.  Otherwise
 * r = round(sqrt(n)) rows; n mod r rows hold floor(n/r) + 1 cells and the
 * others floor(n/r); a row of c cells is c/n high and its cells 1/c wide, so
 * every cell has area 1/n and sides within a factor of about 2 of
 * 1/sqrt(n) (docs/samplers.md).  Cells are ordered by a pseudo-random
 * permutation per (pixel, dimension), so pixel and lens dimensions are not
 * correlated; indices >= n start a new, independently permuted set. */
void dof_sample_stratified(uint64_t seed, uint32_t x, uint32_t y,
                           uint32_t index, uint32_t n, uint32_t dim,
                           double out[2]);

/* The same numbers, a pixel at a time: the pixel's key is hashed once and
 * each sample costs one hash (plus a permutation for jittered).  For every
 * argument, dof_pixel_jittered(&ps, i, k, dim) equals dof_sample_jittered(
 * seed, x, y, i, k, dim) for ps from dof_pixel_sampler_init(&ps, seed, x, y),
 * and likewise for random and stratified. */
typedef struct dof_pixel_sampler {
    uint64_t key;             /* the pixel's hash */
    uint64_t strata_key[2];   /* first set's permutation keys, dims 0 and 1 */
} dof_pixel_sampler;
void dof_pixel_sampler_init(dof_pixel_sampler *ps, uint64_t seed, uint32_t x,
                            uint32_t y);
void dof_pixel_jittered(const dof_pixel_sampler *ps, uint32_t index, uint32_t k,
                        uint32_t dim, double out[2]);
void dof_pixel_random(const dof_pixel_sampler *ps, uint32_t index, uint32_t dim,
                      double out[2]);
void dof_pixel_stratified(const dof_pixel_sampler *ps, uint32_t index,
                          uint32_t n, uint32_t dim, double out[2]);

/* A pseudo-random permutation of [0, n): the image of i (i < n) for a given
 * key; bijective for every n >= 1 and key. */
uint32_t dof_permute(uint32_t i, uint32_t n, uint64_t key);

#ifdef __cplusplus
}
#endif

#endif /* DOF_H */
