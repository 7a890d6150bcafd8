/*
 * scene_read.c - the reader of libdof's POV-Ray 3.7 scene subset.
 *
 * The reader accepts a strict subset of POV-Ray 3.7's scene language with
 * POV-Ray's meaning; everything outside it is an error that names what was
 * met and what is supported there.  The subset, and the POV-Ray behaviour
 * each part was checked against (povray 3.7.0, renders of small test
 * scenes with the camera at the origin looking along +z, +x right, +y up):
 *
 *   comments     // to the end of the line; / * ... * / nest (POV-Ray accepts
 *                "/ * a / * b * / c * /" and reports an unclosed one).  Control
 *                bytes are errors even inside comments (binary data).
 *   directives   #version 3.7;  #declare NAME = EXPR;  (the ';' is required in
 *                3.7 for floats and vectors)  #ifdef (NAME)  #ifndef (NAME)
 *                #else  #end  #include "FILE"  #default { finish { ... } }.
 *                Directives are handled between the lexer and the parser, so
 *                like POV-Ray's they may appear between any two tokens
 *                (e.g. inside an object).  A false branch is skipped as
 *                tokens, counting the #if/#ifdef/#ifndef/#while/#for/#switch/
 *                #macro ... #end pairs inside it, as POV-Ray does.
 *   expressions  POV-Ray float literals, vectors of 2 to 5 components (a
 *                2-vector has z = 0, and a float combined with a vector is
 *                promoted to that vector's size: <1,2> + 1 = <2,3> in POV-Ray;
 *                vectors of different sizes combine with missing components
 *                0), declared identifiers, x y z, image_width image_height,
 *                + - * / (component-wise on vectors) and unary + -.
 *   colours      rgb E (3 components; a float fills r g b), rgbf E (a float
 *                fills r g b f), color/colour rgb E, color/colour rgbf E, and
 *                bare color/colour E, which POV-Ray reads as a colour
 *                expression: a float fills all five channels (color 0.5 is
 *                half filter and half transmit: a render shows the background
 *                through it), a 4- or 5-vector gives filter and transmit.
 *   objects      sphere, box (stored min/max), plane, light_source (point).
 *                plane { N, D }: POV-Ray normalizes N and keeps D as the
 *                distance along the unit normal: plane { <0,0,2>, 4 } and
 *                plane { <0,0,0.5>, 4 } both hide a sphere at z = 4.4 and show
 *                one at z = 3.6 (the plane is at z = 4, not 2 or 8).
 *   defaults     an object without a pigment is opaque black (a render shows
 *                it black against a blue background under a white light);
 *                finish defaults ambient 0.1, diffuse 0.6, emission 0,
 *                reflection 0.  #default { finish } changes the finish of the
 *                objects that follow only (an earlier sphere keeps ambient
 *                0.1); a finish block, in an object or in #default, changes
 *                only the items it names (a second finish { diffuse 0 } keeps
 *                an earlier ambient 1, a second #default keeps the first's).
 *
 * Transforms.  translate, rotate and scale apply to the object's geometry in
 * the order written: to_world = T_k o ... o T_1 and to_object is built from
 * the exact inverse of each step (-t, R^T, 1/s) composed in reverse order.
 * rotate <a, b, c> (degrees) is a rotation about x by a, then about y by b,
 * then about z by c, each the right-hand-rule matrix (for column vectors):
 *
 *   Rx(a) = | 1   0    0  |   Ry(b) = |  cb  0  sb |   Rz(c) = | cc -sc  0 |
 *           | 0  ca  -sa  |           |  0   1  0  |           | sc  cc  0 |
 *           | 0  sa   ca  |           | -sb  0  cb |           | 0   0   1 |
 *
 *   rotate <a, b, c> = Rz(c) Ry(b) Rx(a).
 *
 * Confirmed by renders: an emissive sphere at <1,0,3> with rotate <0,0,90>
 * moves from the right of the image to above its centre (Rz(90) x = +y), and
 * a sphere at <0,-3,0> with rotate <-90,30,0> appears right of centre at
 * about x/z = 0.58 (Rx(-90) takes it to <0,0,3>, then Ry(30) to
 * <1.5,0,2.6>; applying y first would have left it at the centre).
 *
 * Stricter than POV-Ray, on purpose: the comma between an object's
 * arguments is required (POV-Ray makes it optional, so there
 * "sphere { <0,0,3> -1 }" silently means a centre of <0,0,3> - 1; the comma
 * after a light's position stays optional); #version must be 3.7; division
 * by zero, a zero scale (POV-Ray warns and uses 1), a negative radius, a
 * degenerate box, ior <= 0 and negative colours or finish values are errors;
 * rgb with 4 or 5 components (POV-Ray warns and drops them) is refused; and
 * a command-line declaration must be a plain number, because POV-Ray's
 * Declare=A=1+2 gives A = 1 (it reads a leading number; checked).
 *
 * Robustness: the lexer is bounds-checked on a (pointer, length) buffer and
 * never needs a terminator; nothing recurses without the DOF_MAX_NESTING
 * counter (parentheses, vector brackets and braces); includes are a stack of
 * at most DOF_MAX_INCLUDE_DEPTH files, not recursion; errors unwind with
 * longjmp to one place that frees everything the parser owns, and the
 * parser owns every allocation from the moment it is made.
 */
#include "dof.h"
#include "../../camera/camera_internal.h"

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

#if defined(__GNUC__)
#define NORETURN __attribute__((noreturn))
#define PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define NORETURN
#define PRINTF(a, b)
#endif

/* ------------------------------------------------------------------ */
/* Keywords                                                           */
/* ------------------------------------------------------------------ */

enum {
    K_NONE = 0,     /* a plain identifier */
    K_OTHER,        /* a POV-Ray keyword outside the subset */
    K_SPHERE, K_BOX, K_PLANE, K_LIGHT_SOURCE, K_GLOBAL_SETTINGS, K_BACKGROUND,
    K_PIGMENT, K_FINISH, K_INTERIOR, K_TRANSLATE, K_ROTATE, K_SCALE,
    K_AMBIENT, K_EMISSION, K_DIFFUSE, K_REFLECTION, K_IOR,
    K_ASSUMED_GAMMA, K_AMBIENT_LIGHT, K_MAX_TRACE_LEVEL,
    K_RGB, K_RGBF, K_COLOR, K_COLOUR,
    K_X, K_Y, K_Z, K_IMAGE_WIDTH, K_IMAGE_HEIGHT,
    K_VERSION, K_DECLARE, K_IFDEF, K_IFNDEF, K_ELSE, K_END, K_INCLUDE, K_DEFAULT
};

static const struct { const char *name; int kw; } subset_keywords[] = {
    {"sphere", K_SPHERE}, {"box", K_BOX}, {"plane", K_PLANE},
    {"light_source", K_LIGHT_SOURCE}, {"global_settings", K_GLOBAL_SETTINGS},
    {"background", K_BACKGROUND}, {"pigment", K_PIGMENT}, {"finish", K_FINISH},
    {"interior", K_INTERIOR}, {"translate", K_TRANSLATE}, {"rotate", K_ROTATE},
    {"scale", K_SCALE}, {"ambient", K_AMBIENT}, {"emission", K_EMISSION},
    {"diffuse", K_DIFFUSE}, {"reflection", K_REFLECTION}, {"ior", K_IOR},
    {"assumed_gamma", K_ASSUMED_GAMMA}, {"ambient_light", K_AMBIENT_LIGHT},
    {"max_trace_level", K_MAX_TRACE_LEVEL}, {"rgb", K_RGB}, {"rgbf", K_RGBF},
    {"color", K_COLOR}, {"colour", K_COLOUR}, {"x", K_X}, {"y", K_Y},
    {"z", K_Z}, {"image_width", K_IMAGE_WIDTH},
    {"image_height", K_IMAGE_HEIGHT}, {"version", K_VERSION},
    {"declare", K_DECLARE}, {"ifdef", K_IFDEF}, {"ifndef", K_IFNDEF},
    {"else", K_ELSE}, {"end", K_END}, {"include", K_INCLUDE},
    {"default", K_DEFAULT}
};

/* POV-Ray 3.7's reserved words (sorted for bsearch in the C locale), so that
 * a keyword outside the subset is reported as unsupported rather than as an
 * undeclared identifier, and cannot be #declared.  Each was checked against
 * povray 3.7.0: "#declare WORD = 1;" fails for every one of them.
 * (image_width, image_height, clock_delta, frame_number and a few others
 * are predeclared identifiers there, not reserved words.) */
static const char *const pov_keywords[] = {

    "aa_level", "aa_threshold", "abs", "absorption", "accuracy", "acos",
    "acosh", "adaptive", "adc_bailout", "agate", "agate_turb", "albedo",
    "all", "all_intersections", "alpha", "altitude", "always_sample", "ambient",
    "ambient_light", "angle", "aoi", "aperture", "append", "arc_angle",
    "area_illumination", "area_light", "array", "asc", "ascii", "asin",
    "asinh", "assumed_gamma", "atan", "atan2", "atanh", "autostop",
    "average", "b_spline", "background", "bezier_spline", "bicubic_patch", "bitwise_and",
    "bitwise_or", "bitwise_xor", "black_hole", "blob", "blue", "blur_samples",
    "bokeh", "bounded_by", "box", "boxed", "bozo", "break",
    "brick", "brick_size", "brightness", "brilliance", "bump_map", "bump_size",
    "bumps", "camera", "case", "caustics", "ceil", "cells",
    "charset", "checker", "chr", "circular", "clipped_by", "clock",
    "clock_on", "collect", "color", "color_map", "colour", "colour_map",
    "component", "composite", "concat", "cone", "confidence", "conic_sweep",
    "conserve_energy", "contained_by", "control0", "control1", "coords", "cos",
    "cosh", "count", "crackle", "crand", "cube", "cubic",
    "cubic_spline", "cubic_wave", "cutaway_textures", "cylinder", "cylindrical", "debug",
    "declare", "default", "defined", "degrees", "density", "density_file",
    "density_map", "dents", "df3", "difference", "diffuse", "dimension_size",
    "dimensions", "direction", "disc", "dispersion", "dispersion_samples", "dist_exp",
    "distance", "div", "double_illuminate", "eccentricity", "else", "elseif",
    "emission", "end", "error", "error_bound", "evaluate", "exp",
    "expand_thresholds", "exponent", "exr", "exterior", "extinction", "face_indices",
    "facets", "fade_color", "fade_colour", "fade_distance", "fade_power", "falloff",
    "falloff_angle", "false", "fclose", "file_exists", "filter", "finish",
    "fisheye", "flatness", "flip", "floor", "focal_point", "fog",
    "fog_alt", "fog_offset", "fog_type", "fopen", "for", "form",
    "frequency", "fresnel", "function", "gamma", "gather", "gif",
    "global_lights", "global_settings", "gradient", "granite", "gray", "gray_threshold",
    "green", "hdr", "height_field", "hexagon", "hf_gray_16", "hierarchy",
    "hollow", "hypercomplex", "if", "ifdef", "iff", "ifndef",
    "image_map", "image_pattern", "importance", "include", "inside", "inside_vector",
    "int", "interior", "interior_texture", "internal", "interpolate", "intersection",
    "intervals", "inverse", "ior", "irid", "irid_wavelength", "isosurface",
    "jitter", "jpeg", "julia", "julia_fractal", "lambda", "lathe",
    "leopard", "light_group", "light_source", "linear_spline", "linear_sweep", "ln",
    "load_file", "local", "location", "log", "look_at", "looks_like",
    "low_error_factor", "macro", "magnet", "major_radius", "mandel", "map_type",
    "marble", "material", "material_map", "matrix", "max", "max_extent",
    "max_gradient", "max_intersections", "max_iteration", "max_sample", "max_trace", "max_trace_level",
    "media", "media_attenuation", "media_interaction", "merge", "mesh", "mesh2",
    "mesh_camera", "metallic", "method", "metric", "min", "min_extent",
    "minimum_reuse", "mm_per_unit", "mod", "mortar", "natural_spline", "nearest_count",
    "no", "no_bump_scale", "no_image", "no_radiosity", "no_reflection", "no_shadow",
    "noise_generator", "normal", "normal_indices", "normal_map", "normal_vectors", "now",
    "number_of_waves", "object", "octaves", "off", "offset", "omega",
    "omnimax", "on", "once", "onion", "open", "orient",
    "orientation", "orthographic", "ovus", "panoramic", "parallel", "parametric",
    "pass_through", "pattern", "pavement", "perspective", "pgm", "phase",
    "phong", "phong_size", "photons", "pi", "pigment", "pigment_map",
    "pigment_pattern", "planar", "plane", "png", "point_at", "poly",
    "poly_wave", "polygon", "polynomial", "pot", "pow", "ppm",
    "precision", "precompute", "premultiplied", "pretrace_end", "pretrace_start", "prism",
    "prod", "projected_through", "pwr", "quadratic_spline", "quadric", "quartic",
    "quaternion", "quick_color", "quick_colour", "quilted", "radial", "radians",
    "radiosity", "radius", "rainbow", "ramp_wave", "rand", "range",
    "ratio", "read", "reciprocal", "recursion_limit", "red", "reflection",
    "reflection_exponent", "refraction", "render", "repeat", "rgb", "rgbf",
    "rgbft", "rgbt", "right", "ripples", "rotate", "roughness",
    "samples", "save_file", "scale", "scallop_wave", "scattering", "seed",
    "select", "shadowless", "sin", "sine_wave", "sinh", "size",
    "sky", "sky_sphere", "slice", "slope", "slope_map", "smooth",
    "smooth_triangle", "solid", "sor", "spacing", "specular", "sphere",
    "sphere_sweep", "spherical", "spiral1", "spiral2", "spline", "split_union",
    "spotlight", "spotted", "sqr", "sqrt", "srgb", "srgbf",
    "srgbft", "srgbt", "statistics", "str", "strcmp", "strength",
    "strlen", "strlwr", "strupr", "sturm", "substr", "subsurface",
    "sum", "superellipsoid", "switch", "sys", "t", "tan",
    "tanh", "target", "text", "texture", "texture_list", "texture_map",
    "tga", "thickness", "threshold", "tiff", "tightness", "tile2",
    "tiles", "tiling", "tolerance", "toroidal", "torus", "trace",
    "transform", "translate", "translucency", "transmit", "triangle", "triangle_wave",
    "true", "ttf", "turb_depth", "turbulence", "type", "u",
    "u_steps", "ultra_wide_angle", "undef", "union", "up", "use_alpha",
    "use_color", "use_colour", "use_index", "utf8", "uv_indices", "uv_mapping",
    "uv_vectors", "v", "v_steps", "val", "variance", "vaxis_rotate",
    "vcross", "vdot", "version", "vertex_vectors", "vlength", "vnormalize",
    "vrotate", "vstr", "vturbulence", "warning", "warp", "water_level",
    "waves", "while", "width", "wood", "wrinkles", "write",
    "x", "y", "yes", "z",
};

/* Directive names POV-Ray has and the subset does not. */
static const char *const pov_directives[] = {
    "append", "break", "case", "debug", "elseif", "error", "fclose", "fopen",
    "for", "if", "local", "macro", "range", "read", "render", "statistics",
    "switch", "undef", "version", "warning", "while", "write"
};

/* ------------------------------------------------------------------ */
/* Tokens, sources, the parser                                        */
/* ------------------------------------------------------------------ */

enum { T_EOF, T_NUM, T_IDENT, T_STR, T_PUNCT, T_HASH };

typedef struct pos { int file, line, col; } pos;

typedef struct tok {
    int type;           /* T_... */
    int kw;             /* K_... of a T_IDENT */
    int c;              /* the character of a T_PUNCT */
    const char *s;      /* the text, in its file's buffer: valid only until
                           the lexer leaves that file */
    size_t len;
    double num;         /* a T_NUM's value (may be infinite: checked by use) */
    pos at;
} tok;

/* One file being read (the scene, or an include). */
typedef struct src {
    char *buf;          /* owned text (NULL for dof_scene_parse's) */
    const char *text;
    size_t len, pos;
    int line, col;
    int file;           /* index into parser.files */
    int cond_base;      /* conditionals open when the file was entered */
} src;

/* An open #ifdef / #ifndef. */
typedef struct cond { pos at; int in_else, negate; } cond;

#define FILE_CMDLINE (-1)
#define FILE_OPTIONS (-2)
#define FILE_NONE (-3)

typedef struct parser {
    jmp_buf jb;
    dof_error *err;

    src srcs[DOF_MAX_INCLUDE_DEPTH + 1];
    int nsrc;
    tok la;             /* the parser's lookahead */
    int has_la;
    int depth;          /* braces, parentheses and vector brackets */
    int in_directive;   /* inside #declare or #default (no nesting of those) */
    cond conds[DOF_MAX_NESTING];
    int nconds;

    dof_symbol *syms;
    size_t nsyms, capsyms;
    size_t *hash;       /* open addressing: symbol index + 1, 0 = empty */
    size_t hcap;
    char *pending;      /* the name of the #declare being read */
    char *incname;      /* the file name of the #include being read */
    char *path;         /* a candidate path being tried */

    char **files;
    size_t nfiles, capfiles;

    dof_object *objs;
    size_t nobjs, capobjs;
    dof_light *lights;
    size_t nlights, caplights;

    dof_rgb background, ambient_light;
    double assumed_gamma;
    int max_trace_level;
    dof_scene_camera camera;
    pos camera_at;
    dof_finish deffinish;

    int width, height;
    const char *const *incdirs;
    size_t nincdirs;
} parser;

/* ------------------------------------------------------------------ */
/* Errors and memory                                                  */
/* ------------------------------------------------------------------ */

static pos nopos(void)
{
    pos p;
    p.file = FILE_NONE;
    p.line = p.col = 0;
    return p;
}

static NORETURN PRINTF(4, 5)
void fail(parser *P, dof_status st, pos at, const char *fmt, ...)
{
    dof_error *e = P->err;
    const char *f = "";
    va_list ap;
    if (at.file == FILE_CMDLINE)
        f = "command line";
    else if (at.file == FILE_OPTIONS)
        f = "options";
    else if (at.file >= 0 && (size_t)at.file < P->nfiles)
        f = P->files[at.file];
    e->status = st;
    snprintf(e->file, sizeof e->file, "%s", f);
    e->line = at.line;
    e->column = at.col;
    va_start(ap, fmt);
    vsnprintf(e->message, sizeof e->message, fmt, ap);
    va_end(ap);
    longjmp(P->jb, 1);
}

static NORETURN void oom(parser *P)
{
    pos at = nopos();
    if (P->nfiles > 0)
        at.file = 0;
    fail(P, DOF_ERR_NO_MEMORY, at, "out of memory while reading the scene");
}

/* realloc that unwinds on failure; the old block stays with its owner. */
static void *xrealloc(parser *P, void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (!q)
        oom(P);
    return q;
}

/* Room for `need` elements (at most `limit`), doubling. */
static void *grow(parser *P, void *p, size_t *cap, size_t need, size_t elem,
                  size_t limit)
{
    size_t nc;
    if (need <= *cap)
        return p;
    nc = *cap ? *cap : 16;
    while (nc < need) {
        if (nc > SIZE_MAX / 4 / elem)
            oom(P);
        nc *= 2;
    }
    if (nc > limit && need <= limit)
        nc = limit;
    p = xrealloc(P, p, nc * elem);
    *cap = nc;
    return p;
}

static char *xstrndup(parser *P, const char *s, size_t n)
{
    char *d;
    if (n == SIZE_MAX)
        oom(P);
    d = malloc(n + 1);
    if (!d)
        oom(P);
    memcpy(d, s, n);
    d[n] = '\0';
    return d;
}

/* Replaces an owned string slot. */
static void set_owned(parser *P, char **slot, const char *s, size_t n)
{
    char *d = xstrndup(P, s, n);
    free(*slot);
    *slot = d;
}

/* "'text'" (shortened), "end of file", ... for messages. */
static const char *describe(const tok *t, char *buf, size_t n)
{
    size_t show = t->len > 40 ? 40 : t->len;
    switch (t->type) {
    case T_EOF:
        return "end of file";
    case T_STR:
        snprintf(buf, n, "the string %.*s%s", (int)show, t->s, t->len > show ? "...\"" : "");
        return buf;
    default:
        snprintf(buf, n, "'%.*s%s'", (int)show, t->s, t->len > show ? "..." : "");
        return buf;
    }
}

#define FOUND(t) describe((t), found_buf_, sizeof found_buf_)
#define FOUND_BUF char found_buf_[96]

/* A value for a message: up to 10 significant digits ("-1", "2.2"). */
static const char *num_str(double v, char *buf, size_t n)
{
    snprintf(buf, n, "%.10g", v);
    return buf;
}

/* ------------------------------------------------------------------ */
/* Paths and files                                                    */
/* ------------------------------------------------------------------ */

/* Length of the directory part of a path, with its final '/'. */
static size_t dir_len(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? (size_t)(s - path) + 1 : 0;
}

/* The next path component, skipping separators and "." components. */
static const char *path_comp(const char *p, size_t *n)
{
    for (;;) {
        size_t k = 0;
        while (*p == '/')
            p++;
        if (!*p)
            return NULL;
        while (p[k] && p[k] != '/')
            k++;
        if (k == 1 && p[0] == '.') {
            p++;
            continue;
        }
        *n = k;
        return p;
    }
}

/* Lexically the same path ("a/./b" = "a//b" = "a/b"; ".." is not resolved:
 * a recursion it hides is still caught by DOF_MAX_INCLUDE_DEPTH). */
static int same_path(const char *a, const char *b)
{
    if ((a[0] == '/') != (b[0] == '/'))
        return 0;
    for (;;) {
        size_t na = 0, nb = 0;
        const char *ca = path_comp(a, &na), *cb = path_comp(b, &nb);
        if (!ca || !cb)
            return ca == cb;
        if (na != nb || memcmp(ca, cb, na) != 0)
            return 0;
        a = ca + na;
        b = cb + nb;
    }
}

/* Index of a file in the list, adding it if new. */
static int file_add(parser *P, const char *path)
{
    size_t i;
    for (i = 0; i < P->nfiles; i++)
        if (same_path(P->files[i], path))
            return (int)i;
    if (P->nfiles >= (size_t)INT32_MAX)
        oom(P);
    P->files = grow(P, P->files, &P->capfiles, P->nfiles + 1, sizeof *P->files, SIZE_MAX);
    P->files[P->nfiles] = xstrndup(P, path, strlen(path));
    return (int)P->nfiles++;
}

enum { RD_OK, RD_OPEN, RD_READ, RD_BIG, RD_NOMEM };

/* Reads a whole file, refusing one larger than DOF_MAX_SCENE_BYTES before
 * reading it (by its size where the stream can seek, else as it is read). */
static int read_whole(const char *path, char **out, size_t *outlen, int *eno)
{
    const size_t limit = (size_t)DOF_MAX_SCENE_BYTES;
    FILE *f;
    char *buf;
    size_t cap, len = 0;
    long sz = -1;
    *out = NULL;
    *outlen = 0;
    *eno = 0;
    errno = 0;
    f = fopen(path, "rb");
    if (!f) {
        *eno = errno;
        return RD_OPEN;
    }
    /* a directory opens but does not read: say so, not "too large" */
    if (getc(f) == EOF && ferror(f)) {
        *eno = errno;
        fclose(f);
        return RD_READ;
    }
    rewind(f);
    if (fseek(f, 0, SEEK_END) == 0) {
        sz = ftell(f);
        if (sz > DOF_MAX_SCENE_BYTES) {
            fclose(f);
            return RD_BIG;
        }
    }
    rewind(f);
    cap = sz >= 0 ? (size_t)sz + 1 : 65536;
    buf = malloc(cap);
    if (!buf) {
        fclose(f);
        return RD_NOMEM;
    }
    for (;;) {
        size_t got;
        if (len == cap) {
            size_t nc = cap > limit / 2 ? limit + 1 : cap * 2;
            char *nb;
            if (nc <= cap) {         /* already holds limit + 1 bytes */
                free(buf);
                fclose(f);
                return RD_BIG;
            }
            nb = realloc(buf, nc);
            if (!nb) {
                free(buf);
                fclose(f);
                return RD_NOMEM;
            }
            buf = nb;
            cap = nc;
        }
        errno = 0;
        got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (len > limit) {
            free(buf);
            fclose(f);
            return RD_BIG;
        }
        if (got == 0) {
            if (ferror(f)) {
                *eno = errno;
                free(buf);
                fclose(f);
                return RD_READ;
            }
            break;
        }
    }
    fclose(f);
    *out = buf;
    *outlen = len;
    return RD_OK;
}

static const char *errno_text(int eno)
{
    return eno ? strerror(eno) : "unknown error";
}

/* ------------------------------------------------------------------ */
/* Symbols                                                            */
/* ------------------------------------------------------------------ */

static size_t name_hash(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603u;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= (unsigned char)s[i];
        h *= 1099511628211u;
    }
    return (size_t)(h ^ (h >> 29));
}

static int name_is(const char *name, const char *s, size_t n)
{
    return strncmp(name, s, n) == 0 && name[n] == '\0';
}

static long sym_find(const parser *P, const char *s, size_t n)
{
    size_t i, mask;
    if (!P->hcap)
        return -1;
    mask = P->hcap - 1;
    for (i = name_hash(s, n) & mask;; i = (i + 1) & mask) {
        size_t e = P->hash[i];
        if (!e)
            return -1;
        if (name_is(P->syms[e - 1].name, s, n))
            return (long)(e - 1);
    }
}

static const dof_value *sym_get(const parser *P, const char *name)
{
    long i = sym_find(P, name, strlen(name));
    return i < 0 ? NULL : &P->syms[i].value;
}

static void hash_insert(size_t *tab, size_t cap, const char *name, size_t idx)
{
    size_t i, mask = cap - 1;
    for (i = name_hash(name, strlen(name)) & mask; tab[i]; i = (i + 1) & mask)
        ;
    tab[i] = idx + 1;
}

static void sym_set(parser *P, const char *s, size_t n, const dof_value *v)
{
    long f = sym_find(P, s, n);
    if (f >= 0) {
        P->syms[f].value = *v;     /* redeclaration replaces the value */
        return;
    }
    if (2 * (P->nsyms + 1) > P->hcap) {
        size_t nc = P->hcap ? P->hcap * 2 : 64, i, *tab;
        if (nc > SIZE_MAX / 4 / sizeof *tab)
            oom(P);
        tab = calloc(nc, sizeof *tab);
        if (!tab)
            oom(P);
        for (i = 0; i < P->nsyms; i++)
            hash_insert(tab, nc, P->syms[i].name, i);
        free(P->hash);
        P->hash = tab;
        P->hcap = nc;
    }
    P->syms = grow(P, P->syms, &P->capsyms, P->nsyms + 1, sizeof *P->syms, SIZE_MAX);
    P->syms[P->nsyms].name = xstrndup(P, s, n);
    P->syms[P->nsyms].value = *v;
    hash_insert(P->hash, P->hcap, P->syms[P->nsyms].name, P->nsyms);
    P->nsyms++;
}

/* ------------------------------------------------------------------ */
/* Numbers                                                            */
/* ------------------------------------------------------------------ */

static int is_digit(int c) { return c >= '0' && c <= '9'; }
static int is_alpha(int c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
static int is_alnum(int c) { return is_alpha(c) || is_digit(c); }

/* Length of the POV-Ray float literal at s (digits [. digits] or . digits,
 * then an optional exponent e[+-]digits); *bad_exp is set when an 'e' has no
 * digits after it.  0 if s does not start a number. */
static size_t scan_number(const char *s, size_t n, int *bad_exp)
{
    size_t i = 0, d = 0;
    *bad_exp = 0;
    while (i < n && is_digit(s[i]))
        i++, d++;
    if (i < n && s[i] == '.') {
        i++;
        while (i < n && is_digit(s[i]))
            i++, d++;
    }
    if (d == 0)
        return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1;
        if (j < n && (s[j] == '+' || s[j] == '-'))
            j++;
        if (j < n && is_digit(s[j])) {
            while (j < n && is_digit(s[j]))
                j++;
            i = j;
        } else {
            *bad_exp = 1;
            i = j;
        }
    }
    return i;
}

/* The value of a literal scanned by scan_number, correctly rounded and
 * independent of the C locale's decimal point: the digits are handed to
 * strtod as an integer with an exponent.  At most 780 significant digits
 * are kept, with a sticky 1 for any non-zero digit dropped: a halfway point
 * between two doubles has at most 767 significant digits, so the rounding
 * is unchanged. */
#define KEEP_DIGITS 780
static double number_value(const char *s, size_t n)
{
    char buf[KEEP_DIGITS + 40];
    size_t i = 0, nd = 0, frac = 0, dropped = 0;
    long long e10 = 0;
    int sticky = 0, infrac = 0, esign = 1;
    for (; i < n && (is_digit(s[i]) || s[i] == '.'); i++) {
        if (s[i] == '.') {
            infrac = 1;
            continue;
        }
        if (infrac)
            frac++;
        if (nd == 0 && s[i] == '0')
            continue;                    /* leading zeros */
        if (nd < KEEP_DIGITS)
            buf[nd++] = s[i];
        else {
            dropped++;
            sticky |= s[i] != '0';
        }
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-'))
            esign = s[i++] == '-' ? -1 : 1;
        for (; i < n && is_digit(s[i]); i++)
            if (e10 < 1000000000000000LL)
                e10 = e10 * 10 + (s[i] - '0');
    }
    if (nd == 0)
        return 0.0;
    if (sticky) {
        buf[nd++] = '1';
        dropped--;
    }
    e10 = esign * e10 - (long long)frac + (long long)dropped;
    snprintf(buf + nd, sizeof buf - nd, "e%lld", e10);
    return strtod(buf, NULL);
}

/* ------------------------------------------------------------------ */
/* Lexer                                                              */
/* ------------------------------------------------------------------ */

static int cmp_keyword(const void *key, const void *elem)
{
    const tok *t = key;
    const char *w = *(const char *const *)elem;
    size_t i;
    for (i = 0; i < t->len; i++) {
        unsigned char a = (unsigned char)t->s[i], b = (unsigned char)w[i];
        if (a != b)
            return a < b ? -1 : 1;      /* b == 0 sorts first */
    }
    return w[t->len] ? -1 : 0;
}

static int keyword_of(const tok *t)
{
    size_t i;
    if (t->len > 24 || !(t->s[0] >= 'a' && t->s[0] <= 'z'))
        return K_NONE;               /* POV-Ray keywords are lower case */
    for (i = 0; i < sizeof subset_keywords / sizeof subset_keywords[0]; i++)
        if (name_is(subset_keywords[i].name, t->s, t->len))
            return subset_keywords[i].kw;
    if (bsearch(t, pov_keywords, sizeof pov_keywords / sizeof pov_keywords[0],
                sizeof pov_keywords[0], cmp_keyword))
        return K_OTHER;
    return K_NONE;
}

static int tok_is(const tok *t, const char *word)
{
    return t->type == T_IDENT && name_is(word, t->s, t->len);
}

static int is_punct(const tok *t, int c)
{
    return t->type == T_PUNCT && t->c == c;
}

static pos src_pos(const src *s)
{
    pos p;
    p.file = s->file;
    p.line = s->line;
    p.col = s->col;
    return p;
}

static int is_control(int c)
{
    return (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' &&
            c != '\v') || c == 0x7f;
}

static NORETURN void bad_byte(parser *P, const src *s, int c, const char *where)
{
    fail(P, DOF_ERR_SYNTAX, src_pos(s),
         "unexpected byte 0x%02X%s; a scene file is text (is this binary data?)",
         (unsigned)c, where);
}

/* Steps over one byte that is not a line break. */
static void step(src *s)
{
    s->pos++;
    s->col++;
}

/* Steps over a line break at s->pos ("\n", "\r\n" or a lone "\r"). */
static void step_newline(src *s)
{
    if (s->text[s->pos] == '\r' && s->pos + 1 < s->len && s->text[s->pos + 1] == '\n')
        s->pos++;
    s->pos++;
    s->line++;
    s->col = 1;
}

static void skip_block_comment(parser *P, src *s)
{
    pos start = src_pos(s);
    long depth = 1;
    step(s);
    step(s);
    while (depth > 0) {
        int c;
        if (s->pos >= s->len)
            fail(P, DOF_ERR_SYNTAX, start,
                 "unterminated comment: no '*/' closes the '/*' opened here "
                 "(block comments nest, as in POV-Ray)");
        c = (unsigned char)s->text[s->pos];
        if (c == '/' && s->pos + 1 < s->len && s->text[s->pos + 1] == '*') {
            depth++;
            step(s);
            step(s);
        } else if (c == '*' && s->pos + 1 < s->len && s->text[s->pos + 1] == '/') {
            depth--;
            step(s);
            step(s);
        } else if (c == '\n' || c == '\r') {
            step_newline(s);
        } else if (is_control(c)) {
            bad_byte(P, s, c, " in a comment");
        } else {
            step(s);
        }
    }
}

/* The next token of the current file, directives not interpreted. */
static void lex_raw(parser *P, tok *t)
{
    src *s = &P->srcs[P->nsrc - 1];
    const char *p = s->text;
    size_t n = s->len, i, k;
    int c;
    for (;;) {
        if (s->pos >= n) {
            t->type = T_EOF;
            t->kw = K_NONE;
            t->c = 0;
            t->s = "";
            t->len = 0;
            t->num = 0;
            t->at = src_pos(s);
            return;
        }
        c = (unsigned char)p[s->pos];
        if (c == '\n' || c == '\r')
            step_newline(s);
        else if (c == ' ' || c == '\t' || c == '\f' || c == '\v')
            step(s);
        else if (c == '/' && s->pos + 1 < n && p[s->pos + 1] == '/') {
            while (s->pos < n && p[s->pos] != '\n' && p[s->pos] != '\r') {
                if (is_control((unsigned char)p[s->pos]))
                    bad_byte(P, s, (unsigned char)p[s->pos], " in a comment");
                step(s);
            }
        } else if (c == '/' && s->pos + 1 < n && p[s->pos + 1] == '*')
            skip_block_comment(P, s);
        else
            break;
    }
    i = s->pos;
    t->at = src_pos(s);
    t->s = p + i;
    t->kw = K_NONE;
    t->c = 0;
    t->num = 0;
    if (is_digit(c) || (c == '.' && i + 1 < n && is_digit(p[i + 1]))) {
        int bad;
        k = scan_number(p + i, n - i, &bad);
        t->type = T_NUM;
        t->len = k;
        if (bad) {
            FOUND_BUF;
            fail(P, DOF_ERR_SYNTAX, t->at,
                 "malformed number %s: the exponent has no digits", FOUND(t));
        }
        if (i + k < n && p[i + k] == '.') {
            FOUND_BUF;
            t->len = k + 1;
            fail(P, DOF_ERR_SYNTAX, t->at,
                 "malformed number %s: a second '.' in a number", FOUND(t));
        }
        t->num = number_value(p + i, k);
    } else if (is_alpha(c)) {
        k = 1;
        while (i + k < n && is_alnum(p[i + k]))
            k++;
        t->type = T_IDENT;
        t->len = k;
        t->kw = keyword_of(t);
    } else if (c == '"') {
        for (k = 1;; k++) {
            int ch = i + k < n ? (unsigned char)p[i + k] : -1;
            if (ch < 0 || ch == '\n' || ch == '\r')
                fail(P, DOF_ERR_SYNTAX, t->at,
                     "unterminated string: no closing '\"' on its line");
            if (ch == '"')
                break;
            if (ch == '\\') {
                pos at = t->at;
                at.col += (int)k;
                fail(P, DOF_ERR_UNSUPPORTED, at,
                     "escape sequences ('\\') in strings are not supported; "
                     "write file names with '/'");
            }
            if (is_control(ch)) {
                s->col += (int)k;
                s->pos += k;
                bad_byte(P, s, ch, " in a string");
            }
        }
        t->type = T_STR;
        t->len = k + 1;
    } else if (c == '#') {
        t->type = T_HASH;
        t->len = 1;
    } else if (c != 0 && strchr("{}()<>,;+-*/=.[]?:!&|", c)) {
        t->type = T_PUNCT;
        t->c = c;
        t->len = 1;
    } else if (is_control(c)) {
        bad_byte(P, s, c, "");
    } else if (c >= 0x80) {
        fail(P, DOF_ERR_SYNTAX, t->at,
             "unexpected byte 0x%02X: non-ASCII characters are allowed only in "
             "comments and strings", (unsigned)c);
    } else {
        fail(P, DOF_ERR_SYNTAX, t->at, "unexpected character '%c'", c);
    }
    s->pos += t->len;
    s->col += (int)t->len;
}

static void push_src(parser *P, char *buf, const char *text, size_t len, int file)
{
    src *s = &P->srcs[P->nsrc++];
    s->buf = buf;
    s->text = text;
    s->len = len;
    s->pos = 0;
    s->line = 1;
    s->col = 1;
    s->file = file;
    s->cond_base = P->nconds;
    /* a UTF-8 byte order mark at the start (POV-Ray skips it too) */
    if (len >= 3 && (unsigned char)text[0] == 0xEF &&
        (unsigned char)text[1] == 0xBB && (unsigned char)text[2] == 0xBF)
        s->pos = 3;
}

static void pop_src(parser *P)
{
    src *s = &P->srcs[--P->nsrc];
    free(s->buf);
    s->buf = NULL;
}

/* ------------------------------------------------------------------ */
/* The token layer: directives between the lexer and the parser       */
/* ------------------------------------------------------------------ */

static const tok *peek(parser *P);
static void advance(parser *P);
static void parse_expr(parser *P, dof_value *v);
static void parse_finish(parser *P, dof_finish *f);
static void build_camera(parser *P, pos at);

static void nest_in(parser *P, pos at)
{
    if (P->depth >= DOF_MAX_NESTING)
        fail(P, DOF_ERR_LIMIT, at,
             "nesting deeper than %d levels of braces, parentheses and vector "
             "brackets (DOF_MAX_NESTING)", DOF_MAX_NESTING);
    P->depth++;
}

static int opens_block(const tok *t)
{
    return tok_is(t, "if") || tok_is(t, "ifdef") || tok_is(t, "ifndef") ||
           tok_is(t, "while") || tok_is(t, "for") || tok_is(t, "switch") ||
           tok_is(t, "macro");
}

static const char *cond_name(const cond *c)
{
    return c->negate ? "#ifndef" : "#ifdef";
}

/* Skips the tokens of a branch not taken, up to the #else (if allowed) or
 * #end of the innermost open conditional; returns K_ELSE or K_END. */
static int skip_branch(parser *P, int allow_else)
{
    const cond *c = &P->conds[P->nconds - 1];
    long depth = 0;
    tok t;
    for (;;) {
        pos hash;
        lex_raw(P, &t);
        if (t.type == T_EOF)
            fail(P, DOF_ERR_SYNTAX, c->at,
                 "unterminated %s: the file ends before its #end", cond_name(c));
        if (t.type != T_HASH)
            continue;
        hash = t.at;
        lex_raw(P, &t);
        if (t.type == T_EOF)
            fail(P, DOF_ERR_SYNTAX, c->at,
                 "unterminated %s: the file ends before its #end", cond_name(c));
        if (t.type != T_IDENT)
            continue;
        if (opens_block(&t))
            depth++;
        else if (t.kw == K_END) {
            if (depth == 0)
                return K_END;
            depth--;
        } else if (depth == 0 && t.kw == K_ELSE) {
            if (!allow_else)
                fail(P, DOF_ERR_SYNTAX, hash,
                     "a second #else for the %s at line %d, column %d",
                     cond_name(c), c->at.line, c->at.col);
            return K_ELSE;
        } else if (depth == 0 && tok_is(&t, "elseif")) {
            fail(P, DOF_ERR_UNSUPPORTED, hash,
                 "#elseif is not supported; supported conditionals: #ifdef, "
                 "#ifndef, #else, #end");
        }
    }
}

static void cond_open(parser *P, pos at, int negate)
{
    const char *what = negate ? "#ifndef" : "#ifdef";
    tok t;
    int defined, taken;
    FOUND_BUF;
    lex_raw(P, &t);
    if (!is_punct(&t, '('))
        fail(P, DOF_ERR_SYNTAX, t.at, "expected '(' after %s, found %s", what, FOUND(&t));
    lex_raw(P, &t);
    if (t.type != T_IDENT)
        fail(P, DOF_ERR_SYNTAX, t.at, "expected an identifier in %s ( ), found %s",
             what, FOUND(&t));
    /* image_width and image_height are predeclared in POV-Ray; a reserved
     * word is never declared. */
    defined = sym_find(P, t.s, t.len) >= 0 || t.kw == K_IMAGE_WIDTH ||
              t.kw == K_IMAGE_HEIGHT;
    lex_raw(P, &t);
    if (!is_punct(&t, ')'))
        fail(P, DOF_ERR_SYNTAX, t.at,
             "expected ')' after the identifier in %s, found %s", what, FOUND(&t));
    if (P->nconds >= DOF_MAX_NESTING)
        fail(P, DOF_ERR_LIMIT, at,
             "conditionals nested deeper than %d (DOF_MAX_NESTING)", DOF_MAX_NESTING);
    P->conds[P->nconds].at = at;
    P->conds[P->nconds].in_else = 0;
    P->conds[P->nconds].negate = negate;
    P->nconds++;
    taken = negate ? !defined : defined;
    if (!taken) {
        if (skip_branch(P, 1) == K_ELSE)
            P->conds[P->nconds - 1].in_else = 1;
        else
            P->nconds--;
    }
}

static void cond_else(parser *P, pos at)
{
    const src *s = &P->srcs[P->nsrc - 1];
    cond *c;
    if (P->nconds <= s->cond_base)
        fail(P, DOF_ERR_SYNTAX, at, "#else without an open #ifdef or #ifndef");
    c = &P->conds[P->nconds - 1];
    if (c->in_else)
        fail(P, DOF_ERR_SYNTAX, at, "a second #else for the %s at line %d, column %d",
             cond_name(c), c->at.line, c->at.col);
    /* the branch taken ends here: skip the other one */
    skip_branch(P, 0);
    P->nconds--;
}

static void cond_end(parser *P, pos at)
{
    const src *s = &P->srcs[P->nsrc - 1];
    if (P->nconds <= s->cond_base)
        fail(P, DOF_ERR_SYNTAX, at, "#end without an open #ifdef or #ifndef");
    P->nconds--;
}

static void do_version(parser *P)
{
    tok t;
    double v;
    FOUND_BUF;
    lex_raw(P, &t);
    if (t.type != T_NUM)
        fail(P, DOF_ERR_SYNTAX, t.at,
             "expected a version number after #version, found %s", FOUND(&t));
    v = t.num;
    if (v != 3.7) {
        char b[32];
        fail(P, DOF_ERR_UNSUPPORTED, t.at,
             "#version %s is not supported; libdof reads POV-Ray 3.7 scenes "
             "(#version 3.7;)", num_str(v, b, sizeof b));
    }
    lex_raw(P, &t);
    if (!is_punct(&t, ';'))
        fail(P, DOF_ERR_SYNTAX, t.at, "expected ';' after '#version 3.7', found %s",
             FOUND(&t));
}

static void do_declare(parser *P, pos at)
{
    tok name, eq;
    const tok *t;
    dof_value v;
    FOUND_BUF;
    if (P->in_directive)
        fail(P, DOF_ERR_UNSUPPORTED, at,
             "a #declare inside another #declare or #default is not supported");
    lex_raw(P, &name);
    if (name.type != T_IDENT)
        fail(P, DOF_ERR_SYNTAX, name.at,
             "expected an identifier after #declare, found %s", FOUND(&name));
    if (name.kw != K_NONE && name.kw != K_IMAGE_WIDTH && name.kw != K_IMAGE_HEIGHT)
        fail(P, DOF_ERR_SYNTAX, name.at,
             "cannot #declare %s: it is a POV-Ray reserved word", FOUND(&name));
    set_owned(P, &P->pending, name.s, name.len);
    lex_raw(P, &eq);
    if (!is_punct(&eq, '='))
        fail(P, DOF_ERR_SYNTAX, eq.at, "expected '=' after '#declare %s', found %s",
             P->pending, FOUND(&eq));
    P->in_directive = 1;
    t = peek(P);
    if (t->type == T_STR)
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "string declarations are not supported; #declare takes a float or "
             "vector expression");
    if (t->type == T_IDENT) {
        switch (t->kw) {
        case K_RGB: case K_RGBF: case K_COLOR: case K_COLOUR:
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "colour declarations are not supported; declare a vector "
                 "(#declare %s = <r, g, b>;) and write rgb %s", P->pending, P->pending);
        case K_SPHERE: case K_BOX: case K_PLANE: case K_LIGHT_SOURCE:
        case K_PIGMENT: case K_FINISH: case K_INTERIOR: case K_BACKGROUND:
        case K_GLOBAL_SETTINGS:
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "declaring %s is not supported; #declare takes a float or "
                 "vector expression", FOUND(t));
        default:
            break;
        }
    }
    parse_expr(P, &v);
    t = peek(P);
    if (!is_punct(t, ';'))
        fail(P, DOF_ERR_SYNTAX, t->at,
             "expected ';' after the value of '#declare %s' (POV-Ray 3.7 requires "
             "it), found %s", P->pending, FOUND(t));
    advance(P);
    P->in_directive = 0;
    sym_set(P, P->pending, strlen(P->pending), &v);
}

static void do_default(parser *P, pos at)
{
    const tok *t;
    pos open;
    FOUND_BUF;
    if (P->in_directive)
        fail(P, DOF_ERR_UNSUPPORTED, at,
             "a #default inside a #declare or #default is not supported");
    P->in_directive = 1;
    t = peek(P);
    if (!is_punct(t, '{'))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '{' after #default, found %s", FOUND(t));
    open = t->at;
    nest_in(P, open);
    advance(P);
    for (;;) {
        t = peek(P);
        if (is_punct(t, '}'))
            break;
        if (t->type == T_EOF)
            fail(P, DOF_ERR_SYNTAX, open,
                 "unterminated #default: the '{' opened here has no '}'");
        if (t->type == T_IDENT && t->kw == K_FINISH) {
            advance(P);
            parse_finish(P, &P->deffinish);
        } else if (t->type == T_IDENT && (t->kw == K_OTHER || t->kw == K_PIGMENT)) {
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "unsupported keyword %s in #default; only finish { ... } is "
                 "supported there", FOUND(t));
        } else {
            fail(P, DOF_ERR_SYNTAX, t->at,
                 "expected finish { ... } or '}' in #default, found %s", FOUND(t));
        }
    }
    advance(P);
    P->depth--;
    P->in_directive = 0;
}

/* Appends "'dir'" for the search-path list of a message. */
static void append_dir(char *msg, size_t size, const char *dir, size_t n, int first)
{
    size_t used = strlen(msg);
    if (used + 1 >= size)
        return;
    if (n == 0)
        snprintf(msg + used, size - used, "%s'.'", first ? "" : ", ");
    else
        snprintf(msg + used, size - used, "%s'%.*s'", first ? "" : ", ", (int)n, dir);
}

/* Joins dir (n bytes) and name into P->path. */
static void make_path(parser *P, const char *dir, size_t n, const char *name)
{
    size_t ln = strlen(name), sep = n > 0 && dir[n - 1] != '/';
    char *p;
    if (ln > SIZE_MAX / 2 || n > SIZE_MAX / 2)
        oom(P);
    p = xrealloc(P, P->path, n + sep + ln + 1);
    P->path = p;
    memcpy(p, dir, n);
    if (sep)
        p[n] = '/';
    memcpy(p + n + sep, name, ln + 1);
}

static int file_exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    int ok;
    if (!f)
        return 0;
    ok = getc(f) != EOF || !ferror(f);     /* a directory fails to read */
    fclose(f);
    return ok;
}

/* Finds an include file: the including file's directory, then the include
 * directories in order; leaves the path in P->path. */
static void resolve_include(parser *P, pos at)
{
    const char *name = P->incname;
    const char *cur = P->files[P->srcs[P->nsrc - 1].file];
    char dirs[360];
    size_t i;
    dirs[0] = '\0';
    if (name[0] == '/') {
        make_path(P, "", 0, name);
        if (file_exists(P->path))
            return;
        fail(P, DOF_ERR_IO, at, "cannot find include file \"%s\"", name);
    }
    make_path(P, cur, dir_len(cur), name);
    if (file_exists(P->path))
        return;
    append_dir(dirs, sizeof dirs, cur, dir_len(cur), 1);
    for (i = 0; i < P->nincdirs; i++) {
        const char *d = P->incdirs[i];
        make_path(P, d, strlen(d), name);
        if (file_exists(P->path))
            return;
        append_dir(dirs, sizeof dirs, d, strlen(d), 0);
    }
    fail(P, DOF_ERR_IO, at, "cannot find include file \"%s\"; searched %s", name, dirs);
}

static int is_camera_include(const char *name)
{
    const char *base = strrchr(name, '/');
    return strcmp(base ? base + 1 : name, "libdof.inc") == 0;
}

static void do_include(parser *P, pos at)
{
    tok t;
    char *buf;
    size_t len;
    int i, file, eno, rd;
    FOUND_BUF;
    lex_raw(P, &t);
    if (t.type != T_STR)
        fail(P, DOF_ERR_SYNTAX, t.at,
             "expected a file name in double quotes after #include, found %s",
             FOUND(&t));
    if (t.len <= 2)
        fail(P, DOF_ERR_SYNTAX, t.at, "empty file name after #include");
    set_owned(P, &P->incname, t.s + 1, t.len - 2);
    if (is_camera_include(P->incname)) {
        if (P->camera.present)
            fail(P, DOF_ERR_SCENE, at,
                 "a second camera: libdof.inc was already included at %s:%d:%d",
                 P->files[P->camera_at.file], P->camera_at.line, P->camera_at.col);
        resolve_include(P, at);
        file_add(P, P->path);
        build_camera(P, at);
        P->camera_at = at;
        return;
    }
    resolve_include(P, at);
    for (i = 0; i < P->nsrc; i++)
        if (same_path(P->files[P->srcs[i].file], P->path))
            fail(P, DOF_ERR_LIMIT, at,
                 "include recursion: \"%s\" is already being read", P->path);
    if (P->nsrc > DOF_MAX_INCLUDE_DEPTH)
        fail(P, DOF_ERR_LIMIT, at,
             "includes nested deeper than %d files (DOF_MAX_INCLUDE_DEPTH)",
             DOF_MAX_INCLUDE_DEPTH);
    rd = read_whole(P->path, &buf, &len, &eno);
    if (rd == RD_NOMEM)
        oom(P);
    if (rd == RD_BIG)
        fail(P, DOF_ERR_LIMIT, at,
             "include file \"%s\" is larger than %ld bytes (DOF_MAX_SCENE_BYTES)",
             P->path, (long)DOF_MAX_SCENE_BYTES);
    if (rd != RD_OK)
        fail(P, DOF_ERR_IO, at, "cannot read include file \"%s\": %s", P->path,
             errno_text(eno));
    /* the buffer belongs to the source stack from here; file_add may fail,
     * so it goes there first */
    push_src(P, buf, buf, len, P->srcs[P->nsrc - 1].file);
    file = file_add(P, P->path);
    P->srcs[P->nsrc - 1].file = file;
}

static void directive(parser *P, const tok *hash)
{
    tok name;
    size_t i;
    FOUND_BUF;
    lex_raw(P, &name);
    if (name.type != T_IDENT)
        fail(P, DOF_ERR_SYNTAX, name.at,
             "expected a directive name after '#', found %s", FOUND(&name));
    switch (name.kw) {
    case K_IFDEF: cond_open(P, hash->at, 0); return;
    case K_IFNDEF: cond_open(P, hash->at, 1); return;
    case K_ELSE: cond_else(P, hash->at); return;
    case K_END: cond_end(P, hash->at); return;
    case K_VERSION: do_version(P); return;
    case K_DECLARE: do_declare(P, hash->at); return;
    case K_INCLUDE: do_include(P, hash->at); return;
    case K_DEFAULT: do_default(P, hash->at); return;
    default: break;
    }
    for (i = 0; i < sizeof pov_directives / sizeof pov_directives[0]; i++)
        if (tok_is(&name, pov_directives[i]))
            fail(P, DOF_ERR_UNSUPPORTED, hash->at,
                 "unsupported directive '#%s'; supported: #version, #declare, "
                 "#ifdef, #ifndef, #else, #end, #include, #default",
                 pov_directives[i]);
    fail(P, DOF_ERR_SYNTAX, hash->at, "unknown directive '#%.*s'",
         (int)(name.len > 40 ? 40 : name.len), name.s);
}

/* The next token for the parser: directives are carried out, included
 * files entered and left. */
static void fetch(parser *P, tok *t)
{
    for (;;) {
        lex_raw(P, t);
        if (t->type == T_EOF) {
            const src *s = &P->srcs[P->nsrc - 1];
            if (P->nconds > s->cond_base) {
                const cond *c = &P->conds[P->nconds - 1];
                fail(P, DOF_ERR_SYNTAX, c->at,
                     "unterminated %s: the file ends before its #end", cond_name(c));
            }
            if (P->nsrc > 1) {
                pop_src(P);
                continue;
            }
            return;
        }
        if (t->type == T_HASH) {
            directive(P, t);
            continue;
        }
        return;
    }
}

static const tok *peek(parser *P)
{
    if (!P->has_la) {
        tok t;
        fetch(P, &t);
        P->la = t;
        P->has_la = 1;
    }
    return &P->la;
}

static void advance(parser *P)
{
    P->has_la = 0;
}

/* ------------------------------------------------------------------ */
/* Expressions                                                        */
/* ------------------------------------------------------------------ */

static void set_float(dof_value *v, double f)
{
    memset(v, 0, sizeof *v);
    v->n = 1;
    v->v[0] = f;
}

static void set_vec(dof_value *v, double a, double b, double c)
{
    memset(v, 0, sizeof *v);
    v->n = 3;
    v->v[0] = a;
    v->v[1] = b;
    v->v[2] = c;
}

/* The components of v as an n-vector: a float is promoted to all n, a
 * shorter vector is padded with 0 (POV-Ray's rules). */
static void widen(const dof_value *v, int n, double out[5])
{
    int i;
    for (i = 0; i < 5; i++)
        out[i] = v->n == 1 ? (i < n ? v->v[0] : 0.0) : (i < v->n ? v->v[i] : 0.0);
}

static void binop(parser *P, dof_value *a, const dof_value *b, int op, pos at)
{
    double x[5], y[5];
    int n = a->n > b->n ? a->n : b->n, i;
    widen(a, n, x);
    widen(b, n, y);
    for (i = 0; i < n; i++) {
        double r;
        switch (op) {
        case '+': r = x[i] + y[i]; break;
        case '-': r = x[i] - y[i]; break;
        case '*': r = x[i] * y[i]; break;
        default:
            if (y[i] == 0)
                fail(P, DOF_ERR_SCENE, at, "division by zero");
            r = x[i] / y[i];
            break;
        }
        if (!isfinite(r))
            fail(P, DOF_ERR_SCENE, at, "value is not finite: '%c' overflows", op);
        x[i] = r;
    }
    a->n = n;
    for (i = 0; i < 5; i++)
        a->v[i] = i < n ? x[i] : 0.0;
}

static void parse_primary(parser *P, dof_value *v)
{
    const tok *t = peek(P);
    pos at = t->at;
    FOUND_BUF;
    if (t->type == T_NUM) {
        if (!isfinite(t->num))
            fail(P, DOF_ERR_SCENE, at,
                 "number %s is too large: the value is not finite", FOUND(t));
        set_float(v, t->num);
        advance(P);
        return;
    }
    if (is_punct(t, '(')) {
        nest_in(P, at);
        advance(P);
        parse_expr(P, v);
        t = peek(P);
        if (t->type == T_EOF)
            fail(P, DOF_ERR_SYNTAX, at, "unterminated '(': no ')' closes it");
        if (!is_punct(t, ')'))
            fail(P, DOF_ERR_SYNTAX, t->at,
                 "expected ')' to close the '(' at line %d, column %d, found %s",
                 at.line, at.col, FOUND(t));
        advance(P);
        P->depth--;
        return;
    }
    if (is_punct(t, '<')) {
        int k = 0;
        memset(v, 0, sizeof *v);
        nest_in(P, at);
        advance(P);
        for (;;) {
            dof_value c;
            pos cat = peek(P)->at;
            parse_expr(P, &c);
            if (c.n != 1)
                fail(P, DOF_ERR_SYNTAX, cat,
                     "a vector's component must be a float, found a %d-component "
                     "vector", c.n);
            v->v[k++] = c.v[0];
            t = peek(P);
            if (is_punct(t, '>'))
                break;
            if (t->type == T_EOF)
                fail(P, DOF_ERR_SYNTAX, at, "unterminated vector: no '>' closes the '<'");
            if (!is_punct(t, ','))
                fail(P, DOF_ERR_SYNTAX, t->at,
                     "expected ',' or '>' in the vector started at line %d, column "
                     "%d, found %s", at.line, at.col, FOUND(t));
            if (k == 5)
                fail(P, DOF_ERR_SYNTAX, t->at,
                     "expected '>' after the 5th component: a vector has at most 5");
            advance(P);
        }
        if (k < 2)
            fail(P, DOF_ERR_SYNTAX, at,
                 "a vector needs 2 to 5 components, found 1; write the float "
                 "without '<' '>'");
        v->n = k;
        advance(P);
        P->depth--;
        return;
    }
    if (t->type == T_IDENT) {
        long s;
        switch (t->kw) {
        case K_X: set_vec(v, 1, 0, 0); advance(P); return;
        case K_Y: set_vec(v, 0, 1, 0); advance(P); return;
        case K_Z: set_vec(v, 0, 0, 1); advance(P); return;
        case K_IMAGE_WIDTH:
        case K_IMAGE_HEIGHT:
            /* predeclared in POV-Ray, so a #declare may replace them */
            s = sym_find(P, t->s, t->len);
            if (s >= 0)
                *v = P->syms[s].value;
            else
                set_float(v, t->kw == K_IMAGE_WIDTH ? P->width : P->height);
            advance(P);
            return;
        case K_NONE:
            s = sym_find(P, t->s, t->len);
            if (s < 0)
                fail(P, DOF_ERR_SYNTAX, at, "undeclared identifier %s", FOUND(t));
            *v = P->syms[s].value;
            advance(P);
            return;
        case K_OTHER:
            fail(P, DOF_ERR_UNSUPPORTED, at,
                 "unsupported keyword %s in an expression; expressions support "
                 "numbers, declared identifiers, x, y, z, image_width, "
                 "image_height, + - * /, parentheses and <vectors>", FOUND(t));
        default:
            break;
        }
    }
    fail(P, DOF_ERR_SYNTAX, at,
         "expected an expression (a number, identifier, <vector> or '('), found %s",
         FOUND(t));
}

static void parse_unary(parser *P, dof_value *v)
{
    int neg = 0, i;
    for (;;) {                  /* a loop, not recursion: "- - - 1" is flat */
        const tok *t = peek(P);
        if (is_punct(t, '-'))
            neg = !neg;
        else if (!is_punct(t, '+'))
            break;
        advance(P);
    }
    parse_primary(P, v);
    if (neg)
        for (i = 0; i < v->n; i++)
            v->v[i] = -v->v[i];
}

static void parse_product(parser *P, dof_value *v)
{
    parse_unary(P, v);
    for (;;) {
        const tok *t = peek(P);
        dof_value r;
        pos at;
        int op;
        if (!is_punct(t, '*') && !is_punct(t, '/'))
            return;
        op = t->c;
        at = t->at;
        advance(P);
        parse_unary(P, &r);
        binop(P, v, &r, op, at);
    }
}

static void parse_sum(parser *P, dof_value *v)
{
    parse_product(P, v);
    for (;;) {
        const tok *t = peek(P);
        dof_value r;
        pos at;
        int op;
        if (!is_punct(t, '+') && !is_punct(t, '-'))
            return;
        op = t->c;
        at = t->at;
        advance(P);
        parse_product(P, &r);
        binop(P, v, &r, op, at);
    }
}

static void parse_expr(parser *P, dof_value *v)
{
    const tok *t;
    parse_sum(P, v);
    t = peek(P);
    if (is_punct(t, '.'))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "the '.' operator (components such as V.x) is not supported");
    if (t->type == T_PUNCT && strchr("?:&|!=[", t->c))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "operator '%c' is not supported; expressions support + - * / and "
             "parentheses", t->c);
}

/* A float argument: *at is where it starts. */
static double float_arg(parser *P, const char *what, pos *at)
{
    dof_value v;
    *at = peek(P)->at;
    parse_expr(P, &v);
    if (v.n != 1)
        fail(P, DOF_ERR_SYNTAX, *at, "expected a float for %s, found a %d-component vector",
             what, v.n);
    return v.v[0];
}

/* A 3-vector argument: a float is promoted to <f, f, f>, a 2-vector gets
 * z = 0; 4- and 5-component (colour) vectors are errors, as in POV-Ray. */
static dof_vec3 vector_arg(parser *P, const char *what, pos *at)
{
    dof_value v;
    dof_vec3 r;
    *at = peek(P)->at;
    parse_expr(P, &v);
    if (v.n > 3)
        fail(P, DOF_ERR_SYNTAX, *at,
             "expected a vector for %s, found a %d-component (colour) vector", what, v.n);
    if (v.n == 1) {
        r.x = r.y = r.z = v.v[0];
    } else {
        r.x = v.v[0];
        r.y = v.v[1];
        r.z = v.n > 2 ? v.v[2] : 0.0;
    }
    return r;
}

/* ------------------------------------------------------------------ */
/* Colours                                                            */
/* ------------------------------------------------------------------ */

typedef struct colour { double c[5]; } colour;   /* r g b filter transmit */

static int is_colour_kw(const tok *t)
{
    return t->type == T_IDENT && (t->kw == K_RGB || t->kw == K_RGBF ||
                                  t->kw == K_COLOR || t->kw == K_COLOUR);
}

/* rgb E | rgbf E | color rgb E | color rgbf E | color E (the next token is
 * one of the colour keywords). */
static colour parse_colour(parser *P, pos *at)
{
    const tok *t = peek(P);
    int kw = t->kw, i;
    colour col;
    dof_value v;
    pos eat;
    FOUND_BUF;
    *at = t->at;
    advance(P);
    if (kw == K_COLOR || kw == K_COLOUR) {
        t = peek(P);
        if (t->type == T_IDENT && (t->kw == K_RGB || t->kw == K_RGBF)) {
            kw = t->kw;
            advance(P);
        } else if (t->type == T_IDENT && t->kw == K_OTHER) {
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "unsupported keyword %s in a colour; write color rgb <r, g, b> "
                 "or color rgbf <r, g, b, f>", FOUND(t));
        }
    }
    eat = peek(P)->at;
    parse_expr(P, &v);
    memset(&col, 0, sizeof col);
    if (kw == K_RGB) {
        if (v.n > 3)
            fail(P, DOF_ERR_UNSUPPORTED, eat,
                 "rgb takes 3 components, found %d (POV-Ray ignores the rest with "
                 "a warning); write rgbf <r, g, b, f> for a filter", v.n);
        for (i = 0; i < 3; i++)
            col.c[i] = v.n == 1 ? v.v[0] : v.v[i];
    } else if (kw == K_RGBF) {
        if (v.n > 4)
            fail(P, DOF_ERR_UNSUPPORTED, eat,
                 "rgbf takes 4 components, found %d (POV-Ray ignores the rest with "
                 "a warning)", v.n);
        for (i = 0; i < 4; i++)
            col.c[i] = v.n == 1 ? v.v[0] : v.v[i];
    } else {
        /* a bare colour expression: a float fills all five channels */
        for (i = 0; i < 5; i++)
            col.c[i] = v.n == 1 ? v.v[0] : v.v[i];
    }
    return col;
}

static dof_rgb rgb_of(const colour *c)
{
    dof_rgb r;
    r.r = c->c[0];
    r.g = c->c[1];
    r.b = c->c[2];
    return r;
}

/* Colours and finish values are at most DOF_MAX_RADIANCE_FACTOR (1e30): a
 * shading term multiplies a handful of them, so with that cap no product
 * can overflow a double (the tracer also saturates what a ray returns). */
static void check_rgb(parser *P, dof_rgb c, const char *what, pos at)
{
    char a[32], b[32], d[32];
    if (!(c.r >= 0 && c.g >= 0 && c.b >= 0))
        fail(P, DOF_ERR_SCENE, at, "%s must not be negative, got <%s, %s, %s>", what,
             num_str(c.r, a, sizeof a), num_str(c.g, b, sizeof b),
             num_str(c.b, d, sizeof d));
    if (!(c.r <= DOF_MAX_RADIANCE_FACTOR && c.g <= DOF_MAX_RADIANCE_FACTOR &&
          c.b <= DOF_MAX_RADIANCE_FACTOR))
        fail(P, DOF_ERR_LIMIT, at, "%s must be at most 1e30 (DOF_MAX_RADIANCE_FACTOR), got <%s, %s, %s>",
             what, num_str(c.r, a, sizeof a), num_str(c.g, b, sizeof b),
             num_str(c.b, d, sizeof d));
}

/* A colour keyword form, required (pigment, background, light_source). */
static colour colour_arg(parser *P, const char *what, pos *at)
{
    const tok *t = peek(P);
    FOUND_BUF;
    if (is_colour_kw(t))
        return parse_colour(P, at);
    if (t->type == T_IDENT && t->kw == K_OTHER)
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "unsupported keyword %s in %s; a colour is rgb, rgbf, color or colour "
             "followed by an expression", FOUND(t), what);
    if (t->type == T_IDENT && t->kw == K_NONE && sym_find(P, t->s, t->len) < 0)
        fail(P, DOF_ERR_SYNTAX, t->at, "undeclared identifier %s in %s", FOUND(t), what);
    if (t->type == T_NUM || (t->type == T_IDENT && t->kw == K_NONE) || is_punct(t, '<') ||
        is_punct(t, '(') || is_punct(t, '-') || is_punct(t, '+'))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "a colour without a keyword is not supported in %s (found %s); "
             "write rgb <r, g, b>", what, FOUND(t));
    fail(P, DOF_ERR_SYNTAX, t->at,
         "expected a colour (rgb, rgbf, color or colour) in %s, found %s", what, FOUND(t));
}

/* F | COLOUR (finish items, ambient_light): a float is grey. */
static dof_rgb colour_or_float(parser *P, const char *what, pos *at)
{
    const tok *t = peek(P);
    dof_value v;
    dof_rgb r;
    if (is_colour_kw(t)) {
        colour c = parse_colour(P, at);
        return rgb_of(&c);
    }
    *at = t->at;
    parse_expr(P, &v);
    if (v.n != 1)
        fail(P, DOF_ERR_UNSUPPORTED, *at,
             "a vector for %s needs a colour keyword here: write rgb <r, g, b>", what);
    r.r = r.g = r.b = v.v[0];
    return r;
}

/* ------------------------------------------------------------------ */
/* Blocks                                                             */
/* ------------------------------------------------------------------ */

static pos open_block(parser *P, const char *what)
{
    const tok *t = peek(P);
    pos at = t->at;
    FOUND_BUF;
    if (!is_punct(t, '{'))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '{' after %s, found %s", what, FOUND(t));
    nest_in(P, at);
    advance(P);
    return at;
}

/* At '}' consumes it and returns 1; at the end of the input reports the
 * block as unterminated where it opened. */
static int close_block(parser *P, const char *what, pos open)
{
    const tok *t = peek(P);
    if (t->type == T_EOF)
        fail(P, DOF_ERR_SYNTAX, open,
             "unterminated %s: the '{' opened here has no matching '}'", what);
    if (!is_punct(t, '}'))
        return 0;
    advance(P);
    P->depth--;
    return 1;
}

static NORETURN void bad_item(parser *P, const tok *t, const char *what,
                              const char *supported)
{
    FOUND_BUF;
    if (t->type == T_IDENT && t->kw == K_OTHER)
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "unsupported keyword %s in %s; supported there: %s", FOUND(t), what,
             supported);
    if (t->type == T_IDENT && t->kw != K_NONE)
        fail(P, DOF_ERR_SYNTAX, t->at, "unexpected keyword %s in %s; expected %s or '}'",
             FOUND(t), what, supported);
    if (t->type == T_IDENT && sym_find(P, t->s, t->len) < 0)
        fail(P, DOF_ERR_SYNTAX, t->at,
             "undeclared identifier %s in %s; expected %s or '}'", FOUND(t), what,
             supported);
    fail(P, DOF_ERR_SYNTAX, t->at, "expected %s or '}' in %s, found %s", supported,
         what, FOUND(t));
}

static void parse_finish(parser *P, dof_finish *f)
{
    static const char items[] = "ambient, emission, diffuse, reflection";
    pos open = open_block(P, "finish"), at;
    FOUND_BUF;
    while (!close_block(P, "finish", open)) {
        const tok *t = peek(P);
        int kw = t->type == T_IDENT ? t->kw : -1;
        if (kw == K_AMBIENT || kw == K_EMISSION || kw == K_REFLECTION) {
            const char *name = kw == K_AMBIENT ? "ambient" : kw == K_EMISSION
                               ? "emission" : "reflection";
            char what[48];
            dof_rgb c;
            advance(P);
            t = peek(P);
            if (kw == K_REFLECTION && is_punct(t, '{'))
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "reflection { ... } blocks are not supported; write reflection "
                     "F or reflection rgb <r, g, b>");
            snprintf(what, sizeof what, "the finish's %s", name);
            c = colour_or_float(P, what, &at);
            check_rgb(P, c, what, at);
            t = peek(P);
            if (is_punct(t, ','))
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "%s with a second value (%s MIN, MAX) is not supported", name, name);
            if (kw == K_AMBIENT)
                f->ambient = c;
            else if (kw == K_EMISSION)
                f->emission = c;
            else
                f->reflection = c;
        } else if (kw == K_DIFFUSE) {
            double d;
            char b[32];
            advance(P);
            t = peek(P);
            if (t->type == T_IDENT && t->kw == K_OTHER)
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "unsupported keyword %s after diffuse; write diffuse F", FOUND(t));
            d = float_arg(P, "diffuse", &at);
            if (!(d >= 0))
                fail(P, DOF_ERR_SCENE, at,
                     "diffuse must be a finite number of at least 0, got %s",
                     num_str(d, b, sizeof b));
            if (!(d <= DOF_MAX_RADIANCE_FACTOR))
                fail(P, DOF_ERR_LIMIT, at,
                     "diffuse must be at most 1e30 (DOF_MAX_RADIANCE_FACTOR), got %s",
                     num_str(d, b, sizeof b));
            t = peek(P);
            if (is_punct(t, ','))
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "diffuse with a backside value (diffuse F, B) is not supported");
            f->diffuse = d;
        } else {
            bad_item(P, t, "finish", items);
        }
    }
}

static void parse_pigment(parser *P, dof_object *o)
{
    pos open = open_block(P, "pigment"), at;
    const tok *t = peek(P);
    colour c;
    FOUND_BUF;
    if (is_punct(t, '}'))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "an empty pigment is not supported; write pigment { rgb <r, g, b> }");
    if (t->type == T_EOF)
        fail(P, DOF_ERR_SYNTAX, open,
             "unterminated pigment: the '{' opened here has no matching '}'");
    c = colour_arg(P, "the pigment", &at);
    o->pigment = rgb_of(&c);
    check_rgb(P, o->pigment, "the pigment colour", at);
    if (!(c.c[3] >= 0 && c.c[3] <= 1 && c.c[4] >= 0 && c.c[4] <= 1)) {
        char a[32], b[32];
        fail(P, DOF_ERR_SCENE, at,
             "the pigment's filter and transmit must be between 0 and 1, got %s and %s",
             num_str(c.c[3], a, sizeof a), num_str(c.c[4], b, sizeof b));
    }
    o->filter = c.c[3];
    o->transmit = c.c[4];
    if (!close_block(P, "pigment", open)) {
        t = peek(P);
        if (t->type == T_IDENT && t->kw == K_OTHER)
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "unsupported keyword %s in pigment; only a single colour is "
                 "supported there", FOUND(t));
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '}' after the pigment's colour, found %s",
             FOUND(t));
    }
}

static void parse_interior(parser *P, dof_object *o)
{
    pos open = open_block(P, "interior"), at;
    while (!close_block(P, "interior", open)) {
        const tok *t = peek(P);
        if (t->type == T_IDENT && t->kw == K_IOR) {
            double v;
            char b[32];
            advance(P);
            v = float_arg(P, "ior", &at);
            if (!(v > 0))
                fail(P, DOF_ERR_SCENE, at,
                     "ior must be a finite number greater than 0, got %s",
                     num_str(v, b, sizeof b));
            o->ior = v;
        } else {
            bad_item(P, t, "interior", "ior");
        }
    }
}

/* ------------------------------------------------------------------ */
/* Transforms                                                         */
/* ------------------------------------------------------------------ */

/* x -> m x + t, and its inverse x -> mi x + ti, built step by step. */
typedef struct xform_b { double m[3][3], t[3], mi[3][3], ti[3]; } xform_b;

static void xb_identity(xform_b *x)
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            x->m[i][j] = x->mi[i][j] = i == j;
        x->t[i] = x->ti[i] = 0;
    }
}

/* Applies the step x -> a x + ta after the transform so far; ai, tai is the
 * step's exact inverse. */
static void xb_then(parser *P, xform_b *x, double a[3][3], const double ta[3],
                    double ai[3][3], const double tai[3], pos at)
{
    double m[3][3], t[3], mi[3][3], ti[3];
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double s = 0, si = 0;
            for (k = 0; k < 3; k++) {
                s += a[i][k] * x->m[k][j];
                si += x->mi[i][k] * ai[k][j];
            }
            m[i][j] = s;
            mi[i][j] = si;
        }
        t[i] = ta[i];
        ti[i] = x->ti[i];
        for (k = 0; k < 3; k++) {
            t[i] += a[i][k] * x->t[k];
            ti[i] += x->mi[i][k] * tai[k];
        }
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            if (!isfinite(m[i][j]) || !isfinite(mi[i][j]))
                fail(P, DOF_ERR_SCENE, at,
                     "the transform is not finite (a scale or translation overflows)");
        if (!isfinite(t[i]) || !isfinite(ti[i]))
            fail(P, DOF_ERR_SCENE, at,
                 "the transform is not finite (a scale or translation overflows)");
    }
    memcpy(x->m, m, sizeof m);
    memcpy(x->t, t, sizeof t);
    memcpy(x->mi, mi, sizeof mi);
    memcpy(x->ti, ti, sizeof ti);
}

static void xb_translate(parser *P, xform_b *x, dof_vec3 v, pos at)
{
    double id[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double t[3], ti[3];
    t[0] = v.x; t[1] = v.y; t[2] = v.z;
    ti[0] = -v.x; ti[1] = -v.y; ti[2] = -v.z;
    xb_then(P, x, id, t, id, ti, at);
}

static void xb_scale(parser *P, xform_b *x, dof_vec3 v, pos at)
{
    static const double zero[3] = {0, 0, 0};
    double s[3][3] = {{0}}, si[3][3] = {{0}};
    s[0][0] = v.x; s[1][1] = v.y; s[2][2] = v.z;
    si[0][0] = 1 / v.x; si[1][1] = 1 / v.y; si[2][2] = 1 / v.z;
    xb_then(P, x, s, zero, si, zero, at);
}

/* The rotation by `deg` degrees about axis 0 (x), 1 (y) or 2 (z): the
 * right-hand-rule matrix of the comment at the top of this file. */
static void xb_rotate_axis(parser *P, xform_b *x, int axis, double deg, pos at)
{
    static const double zero[3] = {0, 0, 0};
    double r[3][3] = {{0}}, ri[3][3];
    double a = deg * (PI / 180), c = cos(a), s = sin(a);
    int i = (axis + 1) % 3, j = (axis + 2) % 3, p, q;
    r[axis][axis] = 1;
    r[i][i] = c;
    r[i][j] = -s;
    r[j][i] = s;
    r[j][j] = c;
    for (p = 0; p < 3; p++)
        for (q = 0; q < 3; q++)
            ri[p][q] = r[q][p];
    xb_then(P, x, r, zero, ri, zero, at);
}

/* translate V | rotate V | scale V (the keyword is the next token); returns
 * 1 if it was a transform. */
static int parse_transform(parser *P, xform_b *x)
{
    const tok *t = peek(P);
    pos kat = t->at, at;
    dof_vec3 v;
    if (t->type != T_IDENT)
        return 0;
    switch (t->kw) {
    case K_TRANSLATE:
        advance(P);
        v = vector_arg(P, "translate", &at);
        xb_translate(P, x, v, kat);
        return 1;
    case K_ROTATE:
        advance(P);
        v = vector_arg(P, "rotate", &at);
        xb_rotate_axis(P, x, 0, v.x, kat);
        xb_rotate_axis(P, x, 1, v.y, kat);
        xb_rotate_axis(P, x, 2, v.z, kat);
        return 1;
    case K_SCALE:
        advance(P);
        v = vector_arg(P, "scale", &at);
        if (v.x == 0 || v.y == 0 || v.z == 0)
            fail(P, DOF_ERR_SCENE, at,
                 "scale by 0 (in %s) makes the transform singular; every scale "
                 "component must be non-zero", v.x == 0 ? "x" : v.y == 0 ? "y" : "z");
        xb_scale(P, x, v, kat);
        return 1;
    default:
        return 0;
    }
}

/* ------------------------------------------------------------------ */
/* Objects and statements                                             */
/* ------------------------------------------------------------------ */

static void default_finish(dof_finish *f)
{
    f->ambient.r = f->ambient.g = f->ambient.b = 0.1;
    f->emission.r = f->emission.g = f->emission.b = 0;
    f->diffuse = 0.6;
    f->reflection.r = f->reflection.g = f->reflection.b = 0;
}

static void xform_store(const xform_b *x, dof_xform *w, dof_xform *o)
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            w->m[i][j] = x->m[i][j];
            o->m[i][j] = x->mi[i][j];
        }
        w->m[i][3] = x->t[i];
        o->m[i][3] = x->ti[i];
    }
}

static void check_comma(parser *P, const char *after)
{
    const tok *t = peek(P);
    FOUND_BUF;
    if (!is_punct(t, ','))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected ',' after %s, found %s", after, FOUND(t));
    advance(P);
}

static double vmax3(dof_vec3 v)
{
    double a = fabs(v.x), b = fabs(v.y), c = fabs(v.z);
    return a > b ? (a > c ? a : c) : (b > c ? b : c);
}

static void parse_object(parser *P, int kind)
{
    static const char mods[] = "pigment, finish, interior, translate, rotate, scale";
    const char *what = kind == DOF_SPHERE ? "sphere" : kind == DOF_BOX ? "box" : "plane";
    const tok *t = peek(P);
    pos kat = t->at, open, at, at2;
    dof_object o;
    xform_b xb;
    int transformed = 0;
    char b1[32], b2[32], b3[32];
    if (P->nobjs >= DOF_MAX_OBJECTS)
        fail(P, DOF_ERR_LIMIT, kat, "more than %d objects (DOF_MAX_OBJECTS)",
             DOF_MAX_OBJECTS);
    advance(P);
    memset(&o, 0, sizeof o);
    o.kind = (dof_object_kind)kind;
    o.finish = P->deffinish;
    o.ior = 1;
    o.file = kat.file;
    o.line = kat.line;
    o.column = kat.col;
    xb_identity(&xb);
    open = open_block(P, what);
    if (kind == DOF_SPHERE) {
        o.p = vector_arg(P, "the sphere's centre", &at);
        check_comma(P, "the sphere's centre");
        o.r = float_arg(P, "the sphere's radius", &at);
        if (!(o.r > 0))
            fail(P, DOF_ERR_SCENE, at,
                 "sphere radius must be a finite number greater than 0, got %s",
                 num_str(o.r, b1, sizeof b1));
    } else if (kind == DOF_BOX) {
        dof_vec3 a, c;
        a = vector_arg(P, "the box's first corner", &at);
        check_comma(P, "the box's first corner");
        c = vector_arg(P, "the box's second corner", &at2);
        o.p.x = fmin(a.x, c.x); o.q.x = fmax(a.x, c.x);
        o.p.y = fmin(a.y, c.y); o.q.y = fmax(a.y, c.y);
        o.p.z = fmin(a.z, c.z); o.q.z = fmax(a.z, c.z);
        if (o.p.x == o.q.x || o.p.y == o.q.y || o.p.z == o.q.z) {
            const char *ax = o.p.x == o.q.x ? "x" : o.p.y == o.q.y ? "y" : "z";
            double v = o.p.x == o.q.x ? o.p.x : o.p.y == o.q.y ? o.p.y : o.p.z;
            fail(P, DOF_ERR_SCENE, at2,
                 "degenerate box: both corners have %s = %s, but a box needs a "
                 "non-zero extent on every axis", ax, num_str(v, b1, sizeof b1));
        }
    } else {
        dof_vec3 n;
        double s, len;
        n = vector_arg(P, "the plane's normal", &at);
        check_comma(P, "the plane's normal");
        o.r = float_arg(P, "the plane's distance", &at2);
        /* POV-Ray normalizes the normal and keeps the distance as the
         * offset along the unit normal (see the top of this file).  It
         * rejects a normal shorter than 1e-10 ("Degenerate plane normal";
         * 0.99e-10 fails, 1e-10 passes), and one whose length overflows
         * would become <0, 0, 0> there: both are errors here. */
        len = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
        if (!(len >= 1e-10))
            fail(P, DOF_ERR_SCENE, at,
                 "the plane's normal must be non-zero (at least 1e-10 long, as "
                 "POV-Ray requires), got <%s, %s, %s>", num_str(n.x, b1, sizeof b1),
                 num_str(n.y, b2, sizeof b2), num_str(n.z, b3, sizeof b3));
        if (!isfinite(len))
            fail(P, DOF_ERR_SCENE, at, "the plane's normal is too long: its length "
                 "is not finite");
        s = vmax3(n);           /* normalize without rounding loss */
        n.x /= s; n.y /= s; n.z /= s;
        len = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
        o.p.x = n.x / len; o.p.y = n.y / len; o.p.z = n.z / len;
    }
    while (!close_block(P, what, open)) {
        t = peek(P);
        if (t->type == T_IDENT && t->kw == K_PIGMENT) {
            advance(P);
            parse_pigment(P, &o);
        } else if (t->type == T_IDENT && t->kw == K_FINISH) {
            advance(P);
            parse_finish(P, &o.finish);
        } else if (t->type == T_IDENT && t->kw == K_INTERIOR) {
            advance(P);
            parse_interior(P, &o);
        } else if (parse_transform(P, &xb)) {
            transformed = 1;
        } else {
            bad_item(P, t, what, mods);
        }
    }
    o.transformed = transformed;
    xform_store(&xb, &o.to_world, &o.to_object);
    P->objs = grow(P, P->objs, &P->capobjs, P->nobjs + 1, sizeof *P->objs,
                   DOF_MAX_OBJECTS);
    P->objs[P->nobjs++] = o;
}

static void parse_light(parser *P)
{
    const tok *t = peek(P);
    pos kat = t->at, open, at;
    dof_light l;
    colour c;
    FOUND_BUF;
    if (P->nlights >= DOF_MAX_LIGHTS)
        fail(P, DOF_ERR_LIMIT, kat, "more than %d lights (DOF_MAX_LIGHTS)", DOF_MAX_LIGHTS);
    advance(P);
    open = open_block(P, "light_source");
    l.position = vector_arg(P, "the light's position", &at);
    t = peek(P);
    if (is_punct(t, ','))
        advance(P);
    c = colour_arg(P, "the light_source", &at);
    l.color = rgb_of(&c);
    check_rgb(P, l.color, "the light's colour", at);
    if (!close_block(P, "light_source", open)) {
        t = peek(P);
        if (t->type == T_IDENT && t->kw == K_OTHER)
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "unsupported keyword %s in light_source; only point lights (a "
                 "position and a colour) are supported", FOUND(t));
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '}' after the light's colour, found %s",
             FOUND(t));
    }
    P->lights = grow(P, P->lights, &P->caplights, P->nlights + 1, sizeof *P->lights,
                     DOF_MAX_LIGHTS);
    P->lights[P->nlights++] = l;
}

static void parse_global(parser *P)
{
    static const char items[] = "assumed_gamma, ambient_light, max_trace_level";
    pos open, at;
    char b[32];
    advance(P);
    open = open_block(P, "global_settings");
    while (!close_block(P, "global_settings", open)) {
        const tok *t = peek(P);
        int kw = t->type == T_IDENT ? t->kw : -1;
        if (kw == K_ASSUMED_GAMMA) {
            double g;
            advance(P);
            g = float_arg(P, "assumed_gamma", &at);
            if (g != 1.0)
                fail(P, DOF_ERR_SCENE, at,
                     "assumed_gamma %s is not supported: libdof writes linear images, "
                     "and POV-Ray needs assumed_gamma 1 for linear output",
                     num_str(g, b, sizeof b));
            P->assumed_gamma = g;
        } else if (kw == K_AMBIENT_LIGHT) {
            dof_rgb c;
            advance(P);
            c = colour_or_float(P, "ambient_light", &at);
            check_rgb(P, c, "ambient_light", at);
            P->ambient_light = c;
        } else if (kw == K_MAX_TRACE_LEVEL) {
            double v;
            advance(P);
            v = float_arg(P, "max_trace_level", &at);
            if (!(v >= 1 && v <= 256 && v == floor(v)))
                fail(P, DOF_ERR_SCENE, at,
                     "max_trace_level must be an integer from 1 to 256, got %s",
                     num_str(v, b, sizeof b));
            P->max_trace_level = (int)v;
        } else {
            bad_item(P, t, "global_settings", items);
        }
    }
}

static void parse_background(parser *P)
{
    pos open, at;
    colour c;
    const tok *t;
    FOUND_BUF;
    advance(P);
    open = open_block(P, "background");
    t = peek(P);
    if (t->type == T_EOF)
        fail(P, DOF_ERR_SYNTAX, open,
             "unterminated background: the '{' opened here has no matching '}'");
    c = colour_arg(P, "the background", &at);
    P->background = rgb_of(&c);
    check_rgb(P, P->background, "the background colour", at);
    if (!close_block(P, "background", open)) {
        t = peek(P);
        fail(P, t->type == T_IDENT && t->kw == K_OTHER ? DOF_ERR_UNSUPPORTED : DOF_ERR_SYNTAX,
             t->at, "expected '}' after the background's colour, found %s", FOUND(t));
    }
}

static void parse_scene(parser *P)
{
    static const char expect[] =
        "an object (sphere, box, plane, light_source), global_settings, background "
        "or a directive";
    for (;;) {
        const tok *t = peek(P);
        FOUND_BUF;
        if (t->type == T_EOF)
            return;
        if (t->type == T_IDENT) {
            switch (t->kw) {
            case K_SPHERE: parse_object(P, DOF_SPHERE); continue;
            case K_BOX: parse_object(P, DOF_BOX); continue;
            case K_PLANE: parse_object(P, DOF_PLANE); continue;
            case K_LIGHT_SOURCE: parse_light(P); continue;
            case K_GLOBAL_SETTINGS: parse_global(P); continue;
            case K_BACKGROUND: parse_background(P); continue;
            case K_OTHER:
                if (tok_is(t, "camera"))
                    fail(P, DOF_ERR_UNSUPPORTED, t->at,
                         "unsupported keyword 'camera'; declare the camera with the "
                         "DOF_ identifiers and #include \"libdof.inc\"");
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "unsupported keyword %s; objects supported here: sphere, box, "
                     "plane, light_source", FOUND(t));
            case K_NONE:
                if (sym_find(P, t->s, t->len) < 0)
                    fail(P, DOF_ERR_SYNTAX, t->at, "undeclared identifier %s; expected %s",
                         FOUND(t), expect);
                fail(P, DOF_ERR_SYNTAX, t->at,
                     "%s is a declared float or vector, not an object; expected %s",
                     FOUND(t), expect);
            default:
                fail(P, DOF_ERR_SYNTAX, t->at, "%s is not allowed here; expected %s",
                     FOUND(t), expect);
            }
        }
        if (t->type == T_STR)   /* not "unexpected the string ..." */
            fail(P, DOF_ERR_SYNTAX, t->at, "unexpected string %.*s%s; expected %s",
                 (int)(t->len > 40 ? 40 : t->len), t->s, t->len > 40 ? "...\"" : "",
                 expect);
        fail(P, DOF_ERR_SYNTAX, t->at, "unexpected %s; expected %s", FOUND(t), expect);
    }
}

/* ------------------------------------------------------------------ */
/* The camera of #include "libdof.inc"                                */
/* ------------------------------------------------------------------ */

static int cam_float(parser *P, pos at, const char *name, double *out)
{
    const dof_value *v = sym_get(P, name);
    if (!v)
        return 0;
    if (v->n != 1)
        fail(P, DOF_ERR_SCENE, at,
             "%s must be a float, but it is declared as a %d-component vector",
             name, v->n);
    *out = v->v[0];
    return 1;
}

static int cam_vector(parser *P, pos at, const char *name, dof_vec3 *out)
{
    const dof_value *v = sym_get(P, name);
    if (!v)
        return 0;
    if (v->n == 1)
        fail(P, DOF_ERR_SCENE, at, "%s must be a vector, but it is declared as a float",
             name);
    if (v->n > 3)
        fail(P, DOF_ERR_SCENE, at,
             "%s must be a 3-component vector, but it has %d components", name, v->n);
    out->x = v->v[0];
    out->y = v->v[1];
    out->z = v->n > 2 ? v->v[2] : 0.0;
    return 1;
}

/* An integer-valued identifier within [lo, hi]. */
static int cam_int(parser *P, pos at, const char *name, double def, int lo, int hi,
                   const char *meaning)
{
    double v = def;
    char b[32];
    cam_float(P, at, name, &v);
    if (!(v >= lo && v <= hi && v == floor(v)))
        fail(P, DOF_ERR_SCENE, at, "%s must be %s, got %s", name, meaning,
             num_str(v, b, sizeof b));
    return (int)v;
}

static void build_camera(parser *P, pos at)
{
    static const struct { const char *name; int n; double v[3]; } defaults[] = {
        {"DOF_FNumber", 1, {0}}, {"DOF_FilmW", 1, {0.036}}, {"DOF_FilmH", 1, {0.024}},
        {"DOF_Focus", 1, {0}}, {"DOF_Aperture", 1, {0}}, {"DOF_Blades", 1, {6}},
        {"DOF_Rotation", 1, {0}}, {"DOF_Samples", 1, {64}}, {"DOF_FovModel", 1, {0}},
        {"DOF_Fit", 1, {0}}, {"DOF_Up", 3, {0, 1, 0}}, {"DOF_Pinhole", 1, {0}}
    };
    dof_lens lens, res;
    dof_camera cam;
    dof_camera_desc desc;
    dof_status st;
    double fw = 0.036, fh = 0.024, rot = 0, fnum = 0, focus = 0, pinhole = 0;
    char b[32];
    size_t i;
    memset(&lens, 0, sizeof lens);
    memset(&desc, 0, sizeof desc);
    if (!cam_float(P, at, "DOF_Focal", &lens.focal_length))
        fail(P, DOF_ERR_SCENE, at,
             "DOF_Focal is not declared: libdof.inc needs the focal length in metres "
             "(e.g. #declare DOF_Focal = 0.050;) before it is included");
    cam_float(P, at, "DOF_FNumber", &fnum);
    if (cam_float(P, at, "DOF_FilmW", &fw) && !(fw > 0))
        fail(P, DOF_ERR_SCENE, at,
             "DOF_FilmW must be a film width in metres greater than 0, got %s",
             num_str(fw, b, sizeof b));
    if (cam_float(P, at, "DOF_FilmH", &fh) && !(fh > 0))
        fail(P, DOF_ERR_SCENE, at,
             "DOF_FilmH must be a film height in metres greater than 0, got %s",
             num_str(fh, b, sizeof b));
    cam_float(P, at, "DOF_Focus", &focus);
    /* DOF_Pinhole = 1 renders the scene through a pinhole while every
     * identifier (the f-number too, which scenes may use for layout) keeps
     * its value. */
    cam_float(P, at, "DOF_Pinhole", &pinhole);
    if (pinhole != 0 && pinhole != 1)
        fail(P, DOF_ERR_SCENE, at, "DOF_Pinhole must be 0 or 1, got %s",
             num_str(pinhole, b, sizeof b));
    lens.f_number = pinhole != 0 ? 0 : fnum;
    lens.film_width = fw;
    lens.film_height = fh;
    lens.focus_distance = focus;
    lens.aperture = (dof_aperture_shape)cam_int(P, at, "DOF_Aperture", 0, 0, 2,
                                                "0 (disk), 1 (square) or 2 (polygon)");
    if (lens.aperture == DOF_APERTURE_POLYGON)
        lens.blades = cam_int(P, at, "DOF_Blades", 6, 3, DOF_MAX_BLADES,
                              "an integer from 3 to 64");
    else {
        double bl = 6;
        cam_float(P, at, "DOF_Blades", &bl);
        lens.blades = bl >= 0 && bl <= DOF_MAX_BLADES && bl == floor(bl) ? (int)bl : 0;
    }
    cam_float(P, at, "DOF_Rotation", &rot);
    if (!isfinite(rot))
        fail(P, DOF_ERR_SCENE, at, "DOF_Rotation must be a finite angle in degrees");
    if (lens.aperture == DOF_APERTURE_SQUARE && rot != 0 && fnum > 0)
        fail(P, DOF_ERR_SCENE, at,
             "DOF_Rotation must be 0 with a square aperture (DOF_Aperture 1): "
             "libdof.inc cannot express a rotated square in POV-Ray; use "
             "DOF_Aperture 2 with DOF_Blades 4");
    lens.rotation = rot * (PI / 180);
    P->camera.samples = cam_int(P, at, "DOF_Samples", 64, 1, DOF_MAX_SAMPLES,
                                "an integer from 1 to 1048576");
    lens.fov_model = (dof_fov_model)cam_int(P, at, "DOF_FovModel", 0, 0, 1,
                                            "0 (fixed) or 1 (breathing)");
    lens.fit = (dof_fit)cam_int(P, at, "DOF_Fit", 0, 0, 1,
                                "0 (vertical) or 1 (horizontal)");
    st = dof_lens_resolve(&lens, &res);
    if (st != DOF_OK)
        fail(P, DOF_ERR_SCENE, at, "invalid libdof.inc camera: %s", dof_status_string(st));
    if (!cam_vector(P, at, "DOF_Eye", &desc.eye))
        fail(P, DOF_ERR_SCENE, at,
             "DOF_Eye is not declared: libdof.inc needs the camera position as a "
             "vector before it is included");
    if (!cam_vector(P, at, "DOF_LookAt", &desc.look_at))
        fail(P, DOF_ERR_SCENE, at,
             "DOF_LookAt is not declared: libdof.inc needs the point the camera looks "
             "at as a vector before it is included");
    desc.up.x = 0;
    desc.up.y = 1;
    desc.up.z = 0;
    if (cam_vector(P, at, "DOF_Up", &desc.up) &&
        desc.up.x == 0 && desc.up.y == 0 && desc.up.z == 0)
        fail(P, DOF_ERR_SCENE, at, "DOF_Up must be a non-zero vector");
    desc.lens = res;
    desc.width = P->width;
    desc.height = P->height;
    desc.handedness = DOF_LEFT_HANDED;
    st = dof_camera_init(&cam, &desc);
    if (st != DOF_OK)
        fail(P, DOF_ERR_SCENE, at, "invalid libdof.inc camera: %s", dof_status_string(st));
    P->camera.present = 1;
    P->camera.lens = res;
    P->camera.eye = desc.eye;
    P->camera.look_at = desc.look_at;
    P->camera.up = desc.up;
    /* libdof.inc declares the defaults it uses (#ifndef ... #declare), so
     * they are declared after it in POV-Ray too */
    for (i = 0; i < sizeof defaults / sizeof defaults[0]; i++)
        if (!sym_get(P, defaults[i].name)) {
            dof_value v;
            memset(&v, 0, sizeof v);
            v.n = defaults[i].n;
            memcpy(v.v, defaults[i].v, sizeof defaults[i].v);
            sym_set(P, defaults[i].name, strlen(defaults[i].name), &v);
        }
}

/* ------------------------------------------------------------------ */
/* Command-line declarations, options, the entry points               */
/* ------------------------------------------------------------------ */

static void cmdline_declare(parser *P, size_t idx, const char *d)
{
    pos at;
    const char *eq;
    size_t n, k, vlen;
    int bad;
    dof_value v;
    tok name;
    at.file = FILE_CMDLINE;
    at.line = at.col = 0;
    if (!d)
        fail(P, DOF_ERR_NULL, at, "declaration %zu is NULL", idx);
    eq = strchr(d, '=');
    n = eq ? (size_t)(eq - d) : strlen(d);
    if (!eq)
        fail(P, DOF_ERR_SYNTAX, at,
             "declaration '%.60s' has no '=': write Name=value, e.g. DOF_Focus=0.5", d);
    name.s = d;
    name.len = n;
    for (k = 0; k < n; k++)
        if (!(k == 0 ? is_alpha(d[k]) : is_alnum(d[k])))
            break;
    if (n == 0 || k < n)
        fail(P, DOF_ERR_SYNTAX, at,
             "declaration '%.60s': '%.*s' is not an identifier (letters, digits and '_', "
             "not starting with a digit)", d, (int)(n > 40 ? 40 : n), d);
    k = (size_t)keyword_of(&name);
    if (k != K_NONE && k != K_IMAGE_WIDTH && k != K_IMAGE_HEIGHT)
        fail(P, DOF_ERR_SYNTAX, at,
             "declaration '%.60s': '%.*s' is a POV-Ray reserved word", d,
             (int)(n > 40 ? 40 : n), d);
    eq++;
    vlen = strlen(eq);
    k = (vlen > 0 && (eq[0] == '-' || eq[0] == '+')) ? 1 : 0;
    /* POV-Ray's Declare= reads a leading number and ignores the rest
     * (Declare=A=1+2 gives 1): accept exactly a number, so both agree. */
    if (vlen == k || scan_number(eq + k, vlen - k, &bad) != vlen - k || bad)
        fail(P, DOF_ERR_SYNTAX, at,
             "declaration '%.60s': the value must be a number such as 0.5, -2 or 1e-3 "
             "(POV-Ray's Declare= reads only a number)", d);
    set_float(&v, number_value(eq + k, vlen - k));
    if (eq[0] == '-')
        v.v[0] = -v.v[0];
    if (!isfinite(v.v[0]))
        fail(P, DOF_ERR_SCENE, at, "declaration '%.60s': the value is not finite", d);
    sym_set(P, d, n, &v);
}

static void parser_free(parser *P)
{
    size_t i;
    while (P->nsrc > 0)
        pop_src(P);
    for (i = 0; i < P->nsyms; i++)
        free(P->syms[i].name);
    free(P->syms);
    free(P->hash);
    free(P->pending);
    free(P->incname);
    free(P->path);
    for (i = 0; i < P->nfiles; i++)
        free(P->files[i]);
    free(P->files);
    free(P->objs);
    free(P->lights);
}

/* Everything that may fail after the parser is set up: returns 0 or 1 (an
 * error was recorded). */
static int run(parser *P, const dof_scene_options *opt, const char *name,
               const char *text, size_t len, int load)
{
    size_t i;
    pos at;
    if (setjmp(P->jb))
        return 1;
    at.file = FILE_OPTIONS;
    at.line = at.col = 0;
    file_add(P, name);
    if (opt) {
        if (opt->width < 0 || opt->height < 0 || opt->width > DOF_MAX_IMAGE_SIDE ||
            opt->height > DOF_MAX_IMAGE_SIDE)
            fail(P, DOF_ERR_IMAGE_SIZE, at,
                 "the image width and height must be 0 (640 x 480) or 1 to %d, got %d x %d",
                 DOF_MAX_IMAGE_SIDE, opt->width, opt->height);
        if (opt->width > 0)
            P->width = opt->width;
        if (opt->height > 0)
            P->height = opt->height;
        if (opt->n_declares && !opt->declares)
            fail(P, DOF_ERR_NULL, at, "n_declares is %zu but declares is NULL",
                 opt->n_declares);
        if (opt->n_include_dirs && !opt->include_dirs)
            fail(P, DOF_ERR_NULL, at, "n_include_dirs is %zu but include_dirs is NULL",
                 opt->n_include_dirs);
        for (i = 0; i < opt->n_include_dirs; i++)
            if (!opt->include_dirs[i])
                fail(P, DOF_ERR_NULL, at, "include_dirs[%zu] is NULL", i);
        P->incdirs = opt->include_dirs;
        P->nincdirs = opt->n_include_dirs;
        for (i = 0; i < opt->n_declares; i++)
            cmdline_declare(P, i, opt->declares[i]);
    }
    at.file = 0;
    if (load) {
        char *buf;
        size_t n;
        int eno, rd = read_whole(name, &buf, &n, &eno);
        if (rd == RD_NOMEM)
            oom(P);
        if (rd == RD_BIG)
            fail(P, DOF_ERR_LIMIT, at, "the scene file is larger than %ld bytes "
                 "(DOF_MAX_SCENE_BYTES)", (long)DOF_MAX_SCENE_BYTES);
        if (rd == RD_OPEN)
            fail(P, DOF_ERR_IO, at, "cannot open the scene file: %s", errno_text(eno));
        if (rd != RD_OK)
            fail(P, DOF_ERR_IO, at, "cannot read the scene file: %s", errno_text(eno));
        push_src(P, buf, buf, n, 0);
    } else {
        if (len > (size_t)DOF_MAX_SCENE_BYTES)
            fail(P, DOF_ERR_LIMIT, at, "the scene text is larger than %ld bytes "
                 "(DOF_MAX_SCENE_BYTES)", (long)DOF_MAX_SCENE_BYTES);
        push_src(P, NULL, text, len, 0);
    }
    parse_scene(P);
    return 0;
}

static dof_status read_scene(const char *name, const char *text, size_t len, int load,
                             const dof_scene_options *opt, dof_scene **out,
                             dof_error *err)
{
    parser *P;
    dof_error local;
    dof_scene *sc;
    if (!err)
        err = &local;
    memset(err, 0, sizeof *err);
    if (out)
        *out = NULL;
    if (!out || !name || (!load && !text && len > 0)) {
        err->status = DOF_ERR_NULL;
        snprintf(err->message, sizeof err->message, "%s", dof_status_string(DOF_ERR_NULL));
        return DOF_ERR_NULL;
    }
    P = calloc(1, sizeof *P);
    sc = calloc(1, sizeof *sc);
    if (!P || !sc) {
        free(P);
        free(sc);
        err->status = DOF_ERR_NO_MEMORY;
        snprintf(err->file, sizeof err->file, "%s", name);
        snprintf(err->message, sizeof err->message, "out of memory while reading the scene");
        return DOF_ERR_NO_MEMORY;
    }
    P->err = err;
    P->width = 640;
    P->height = 480;
    P->ambient_light.r = P->ambient_light.g = P->ambient_light.b = 1;
    P->assumed_gamma = 1;
    P->max_trace_level = 5;
    default_finish(&P->deffinish);
    if (run(P, opt, name, text ? text : "", len, load)) {
        parser_free(P);
        free(P);
        free(sc);
        return err->status;
    }
    sc->objects = P->objs;
    sc->n_objects = P->nobjs;
    sc->lights = P->lights;
    sc->n_lights = P->nlights;
    sc->background = P->background;
    sc->ambient_light = P->ambient_light;
    sc->assumed_gamma = P->assumed_gamma;
    sc->max_trace_level = P->max_trace_level;
    sc->camera = P->camera;
    sc->symbols = P->syms;
    sc->n_symbols = P->nsyms;
    sc->files = P->files;
    sc->n_files = P->nfiles;
    P->objs = NULL;
    P->lights = NULL;
    P->syms = NULL;
    P->nsyms = 0;
    P->files = NULL;
    P->nfiles = 0;
    parser_free(P);
    free(P);
    if (dof__accel_build(sc) != DOF_OK) {
        dof_scene_free(sc);
        err->status = DOF_ERR_NO_MEMORY;
        snprintf(err->file, sizeof err->file, "%s", name);
        snprintf(err->message, sizeof err->message,
                 "out of memory while building the scene's bounding-volume hierarchy");
        return DOF_ERR_NO_MEMORY;
    }
    err->status = DOF_OK;
    *out = sc;
    return DOF_OK;
}

dof_status dof_scene_load(const char *path, const dof_scene_options *opt,
                          dof_scene **out, dof_error *err)
{
    return read_scene(path, NULL, 0, 1, opt, out, err);
}

dof_status dof_scene_parse(const char *name, const char *text, size_t len,
                           const dof_scene_options *opt, dof_scene **out,
                           dof_error *err)
{
    return read_scene(name ? name : "<string>", text, len, 0, opt, out, err);
}
