/* The reader's lexer: POV-Ray's keywords, numbers and tokens, one file at a
 * time.  Directives are not interpreted here (directives.c does that). */
#include "reader.h"

#include <float.h>

/* The subset's keywords (K_*), and its directive names. */
/* Sorted by bytes, as cmp_keyword compares (bsearch). */
static const struct kwent { const char *name; int kw; } subset_keywords[] = {
    {"ambient", K_AMBIENT}, {"ambient_light", K_AMBIENT_LIGHT},
    {"assumed_gamma", K_ASSUMED_GAMMA}, {"background", K_BACKGROUND}, {"box", K_BOX},
    {"color", K_COLOR}, {"colour", K_COLOUR}, {"declare", K_DECLARE},
    {"default", K_DEFAULT}, {"diffuse", K_DIFFUSE}, {"else", K_ELSE},
    {"emission", K_EMISSION}, {"end", K_END}, {"finish", K_FINISH},
    {"global_settings", K_GLOBAL_SETTINGS}, {"ifdef", K_IFDEF}, {"ifndef", K_IFNDEF},
    {"image_height", K_IMAGE_HEIGHT}, {"image_width", K_IMAGE_WIDTH},
    {"include", K_INCLUDE}, {"interior", K_INTERIOR}, {"ior", K_IOR},
    {"light_source", K_LIGHT_SOURCE}, {"max_trace_level", K_MAX_TRACE_LEVEL},
    {"pigment", K_PIGMENT}, {"plane", K_PLANE}, {"reflection", K_REFLECTION},
    {"rgb", K_RGB}, {"rgbf", K_RGBF}, {"rgbft", K_RGBFT}, {"rgbt", K_RGBT}, {"rotate", K_ROTATE}, {"scale", K_SCALE},
    {"sphere", K_SPHERE}, {"translate", K_TRANSLATE}, {"version", K_VERSION},
    {"x", K_X}, {"y", K_Y}, {"z", K_Z}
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

int name_is(const char *name, const char *s, size_t n)
{
    return strncmp(name, s, n) == 0 && name[n] == '\0';
}

/* Length of the POV-Ray float literal at s (digits [. digits] or . digits,
 * then an optional exponent e[+-]digits); *bad_exp is set when an 'e' has no
 * digits after it.  0 if s does not start a number. */
size_t scan_number(const char *s, size_t n, int *bad_exp)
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
double number_value(const char *s, size_t n)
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
    /* The common case without strtod: at most 15 digits (an integer below
     * 2^53, exact in a double) and |e10| <= 22 (10^22 is exact too), so one
     * multiplication or division of two exact doubles, which IEEE rounds
     * correctly: the same double strtod gives (where doubles are evaluated
     * as doubles, FLT_EVAL_METHOD 0; x87 arithmetic takes strtod). */
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
    if (nd <= 15 && e10 >= -22 && e10 <= 22) {
        static const double p10[23] = {
            1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
            1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
        };
        uint64_t m = 0;
        size_t k;
        for (k = 0; k < nd; k++)
            m = m * 10 + (uint64_t)(buf[k] - '0');
        return e10 < 0 ? (double)m / p10[-e10] : (double)m * p10[e10];
    }
#endif
    snprintf(buf + nd, sizeof buf - nd, "e%lld", e10);
    return strtod(buf, NULL);
}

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

int keyword_of(const tok *t)
{
    const struct kwent *e;
    if (t->len > 24 || !(t->s[0] >= 'a' && t->s[0] <= 'z'))
        return K_NONE;               /* POV-Ray keywords are lower case */
    e = bsearch(t, subset_keywords, sizeof subset_keywords / sizeof subset_keywords[0],
                sizeof subset_keywords[0], cmp_keyword);
    if (e)
        return e->kw;
    if (bsearch(t, pov_keywords, sizeof pov_keywords / sizeof pov_keywords[0],
                sizeof pov_keywords[0], cmp_keyword))
        return K_OTHER;
    return K_NONE;
}

int tok_is(const tok *t, const char *word)
{
    return t->type == T_IDENT && name_is(word, t->s, t->len);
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
void lex_raw(parser *P, tok *t)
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
                /* an escape (\n, \"): the escaped character does not end
                 * the string; directives.c decodes it where a string is
                 * printed */
                int e = i + k + 1 < n ? (unsigned char)p[i + k + 1] : -1;
                if (e >= 0 && e != '\n' && e != '\r' && !is_control(e))
                    k++;
                continue;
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
    P->rtok += P->replay > 0;
}

void push_src(parser *P, char *buf, const char *text, size_t len, int file)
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
    s->is_macro = 0;
    s->frame = 0;
    /* a UTF-8 byte order mark at the start (POV-Ray skips it too) */
    if (len >= 3 && (unsigned char)text[0] == 0xEF &&
        (unsigned char)text[1] == 0xBB && (unsigned char)text[2] == 0xBF)
        s->pos = 3;
}

void pop_src(parser *P)
{
    src *s = &P->srcs[--P->nsrc];
    free(s->buf);
    s->buf = NULL;
}
