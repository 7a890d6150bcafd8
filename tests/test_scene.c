/* The scene reader: the POV-Ray 3.7 subset parsed to the right values, the
 * libdof.inc camera, and every kind of bad input reported where it is.
 * Tests run from the repository root (scenes/, tests/scenes-good/ and
 * tests/scenes-bad/ are relative paths). */
#include "check.h"
#include "dof_scene.h"

#include <float.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static const char *const scene_dirs[] = {"scenes"};

/* Object or light i of a scene (a zero one, and a failed check, past the
 * end). */
static const dof_object *obj(const dof_scene *s, size_t i)
{
    static const dof_object none;
    const dof_object *o = dof_scene_object(s, i);
    if (!o) {
        check_fail(__FILE__, __LINE__, "the scene has no object %zu", i);
        return &none;
    }
    return o;
}

static const dof_light *light(const dof_scene *s, size_t i)
{
    static const dof_light none;
    const dof_light *l = dof_scene_light(s, i);
    if (!l) {
        check_fail(__FILE__, __LINE__, "the scene has no light %zu", i);
        return &none;
    }
    return l;
}

/* Parses text with the project's include path; the scene or NULL. */
static dof_scene *parse_opts(const char *text, const dof_scene_options *opt)
{
    dof_scene *s = NULL;
    dof_error e;
    dof_status st = dof_scene_parse("test.pov", text, strlen(text), opt, &s, &e);
    if (st != DOF_OK) {
        char buf[1200];
        dof_error_format(&e, buf, sizeof buf);
        check_fail(__FILE__, __LINE__, "unexpected error: %s", buf);
        return NULL;
    }
    CHECK(s != NULL);
    CHECK_INT(e.status, DOF_OK);
    return s;
}

static dof_scene *parse(const char *text)
{
    dof_scene_options o;
    memset(&o, 0, sizeof o);
    o.include_dirs = scene_dirs;
    o.n_include_dirs = 1;
    return parse_opts(text, &o);
}

static double sym(const dof_scene *s, const char *name, int i)
{
    const dof_value *v = dof_scene_symbol(s, name);
    if (!v) {
        check_fail(__FILE__, __LINE__, "symbol %s not declared", name);
        return NAN;
    }
    return i < v->n ? v->v[i] : NAN;
}

static int sym_n(const dof_scene *s, const char *name)
{
    const dof_value *v = dof_scene_symbol(s, name);
    return v ? v->n : 0;
}

static dof_vec3 v3(double x, double y, double z)
{
    dof_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}

static dof_vec3 apply(const dof_xform *m, dof_vec3 p)
{
    return v3(m->m[0][0] * p.x + m->m[0][1] * p.y + m->m[0][2] * p.z + m->m[0][3],
              m->m[1][0] * p.x + m->m[1][1] * p.y + m->m[1][2] * p.z + m->m[1][3],
              m->m[2][0] * p.x + m->m[2][1] * p.y + m->m[2][2] * p.z + m->m[2][3]);
}

#define CHECK_VEC(v, ex, ey, ez, tol) \
    do { dof_vec3 v_ = (v); CHECK_NEAR(v_.x, ex, tol); CHECK_NEAR(v_.y, ey, tol); \
         CHECK_NEAR(v_.z, ez, tol); } while (0)
#define CHECK_RGB(c, er, eg, eb) \
    do { dof_rgb c_ = (c); CHECK(c_.r == (er)); CHECK(c_.g == (eg)); \
         CHECK(c_.b == (eb)); } while (0)

/* ------------------------------------------------------------------ */

static void objects_parse_to_their_values(void)
{
    dof_scene *s = parse(
        "#version 3.7;\n"
        "global_settings { assumed_gamma 1.0 }\n"
        "sphere { <1, -2.5, 3>, .5 }\n"
        "box { <2, -1, 5>, <-3, 4, 1> }\n"       /* corners swapped on x and z */
        "plane { <0, 3, 4>, 2 }\n"               /* |n| = 5 */
        "light_source { <10, 20, -30> color rgb <1, 0.5, 0.25> }\n"
        "light_source { <0, 1, 0>, rgb 2 }\n");
    if (!s)
        return;
    CHECK_INT(dof_scene_object_count(s), 3);
    CHECK_INT(dof_scene_light_count(s), 2);
    CHECK_INT(obj(s, 0)->kind, DOF_SPHERE);
    CHECK_VEC(obj(s, 0)->p, 1, -2.5, 3, 0);
    CHECK(obj(s, 0)->r == 0.5);
    CHECK_INT(obj(s, 1)->kind, DOF_BOX);
    CHECK_VEC(obj(s, 1)->p, -3, -1, 1, 0);
    CHECK_VEC(obj(s, 1)->q, 2, 4, 5, 0);
    /* POV-Ray normalizes the normal and keeps the distance along the unit
     * normal (checked with renders: plane { <0,0,2>, 4 } is at z = 4) */
    CHECK_INT(obj(s, 2)->kind, DOF_PLANE);
    CHECK_VEC(obj(s, 2)->p, 0, 0.6, 0.8, 1e-15);
    CHECK(obj(s, 2)->r == 2);
    CHECK_VEC(light(s, 0)->position, 10, 20, -30, 0);
    CHECK_RGB(light(s, 0)->color, 1, 0.5, 0.25);
    CHECK_VEC(light(s, 1)->position, 0, 1, 0, 0);
    CHECK_RGB(light(s, 1)->color, 2, 2, 2);
    /* positions: the object's keyword */
    CHECK_INT(obj(s, 0)->line, 3);
    CHECK_INT(obj(s, 0)->column, 1);
    CHECK_INT(obj(s, 2)->line, 5);
    CHECK_INT(obj(s, 2)->file, 0);
    CHECK_INT(dof_scene_file_count(s), 1);
    CHECK(strcmp(dof_scene_file(s, 0), "test.pov") == 0);
    /* untransformed objects: identity maps */
    CHECK_INT(obj(s, 0)->transformed, 0);
    CHECK(obj(s, 0)->to_world.m[0][0] == 1 && obj(s, 0)->to_world.m[1][3] == 0);
    CHECK(obj(s, 0)->to_object.m[2][2] == 1 && obj(s, 0)->to_object.m[0][1] == 0);
    /* defaults of the scene */
    CHECK_RGB(dof_scene_background(s), 0, 0, 0);
    CHECK_RGB(dof_scene_ambient_light(s), 1, 1, 1);
    CHECK(dof_scene_assumed_gamma(s) == 1);
    CHECK_INT(dof_scene_max_trace_level(s), 5);
    CHECK_INT(dof_scene_declared_camera(s)->present, 0);
    dof_scene_free(s);
}

static void a_non_unit_plane_normal_is_normalized_for_any_scale(void)
{
    dof_scene *s = parse("plane { <0, 0, 1e-9>, -1 } plane { <1e150, 1e150, 0>, 3 }\n"
                         "plane { -y, 0.5 } plane { 2, 0 }");
    if (!s)
        return;
    CHECK_VEC(obj(s, 0)->p, 0, 0, 1, 0);
    CHECK(obj(s, 0)->r == -1);
    CHECK_VEC(obj(s, 1)->p, sqrt(0.5), sqrt(0.5), 0, 2.3e-16);   /* 1 ulp */
    CHECK(obj(s, 1)->r == 3);
    CHECK_VEC(obj(s, 2)->p, 0, -1, 0, 0);
    /* a float normal is promoted to <2, 2, 2> */
    CHECK_VEC(obj(s, 3)->p, 1 / sqrt(3.0), 1 / sqrt(3.0), 1 / sqrt(3.0), 2.3e-16);
    dof_scene_free(s);
}

static void colours_and_their_promotions(void)
{
    dof_scene *s = parse(
        "background { colour rgb 0.25 }\n"
        "global_settings { ambient_light rgb <0.5, 1, 2> max_trace_level 7 }\n"
        "sphere { 0, 1 pigment { rgb 1 } }\n"                     /* 0 */
        "sphere { 0, 1 pigment { rgb <1, 0.5> } }\n"              /* 1: z = 0 */
        "sphere { 0, 1 pigment { rgbf <1, 0.5, 0.25, 0.75> } }\n" /* 2 */
        "sphere { 0, 1 pigment { rgbf 0.5 } }\n"                  /* 3: filter too */
        "sphere { 0, 1 pigment { color rgbf <0.2, 0.4, 0.6> } }\n"/* 4: filter 0 */
        "sphere { 0, 1 pigment { color 0.5 } }\n"                 /* 5: all five */
        "sphere { 0, 1 pigment { colour <0.1, 0.2, 0.3, 0.4, 0.5> } }\n" /* 6 */
        "sphere { 0, 1 pigment { color <0.1, 0.2, 0.3, 0.4> } }\n"       /* 7 */
        "sphere { 0, 1 pigment { rgb 1 } pigment { rgb <0, 0.5, 0> } }\n" /* 8 */
        "sphere { 0, 1 }\n");                                     /* 9: default */
    if (!s)
        return;
    CHECK_RGB(dof_scene_background(s), 0.25, 0.25, 0.25);
    CHECK_RGB(dof_scene_ambient_light(s), 0.5, 1, 2);
    CHECK_INT(dof_scene_max_trace_level(s), 7);
    CHECK_RGB(obj(s, 0)->pigment, 1, 1, 1);
    CHECK(obj(s, 0)->filter == 0 && obj(s, 0)->transmit == 0);
    CHECK_RGB(obj(s, 1)->pigment, 1, 0.5, 0);
    CHECK_RGB(obj(s, 2)->pigment, 1, 0.5, 0.25);
    CHECK(obj(s, 2)->filter == 0.75 && obj(s, 2)->transmit == 0);
    CHECK_RGB(obj(s, 3)->pigment, 0.5, 0.5, 0.5);
    CHECK(obj(s, 3)->filter == 0.5 && obj(s, 3)->transmit == 0);
    CHECK_RGB(obj(s, 4)->pigment, 0.2, 0.4, 0.6);
    CHECK(obj(s, 4)->filter == 0);
    /* POV-Ray's bare colour expression: a float fills every channel (a
     * render shows the background through "color 0.5") */
    CHECK_RGB(obj(s, 5)->pigment, 0.5, 0.5, 0.5);
    CHECK(obj(s, 5)->filter == 0.5 && obj(s, 5)->transmit == 0.5);
    CHECK_RGB(obj(s, 6)->pigment, 0.1, 0.2, 0.3);
    CHECK(obj(s, 6)->filter == 0.4 && obj(s, 6)->transmit == 0.5);
    CHECK(obj(s, 7)->filter == 0.4 && obj(s, 7)->transmit == 0);
    /* a later pigment replaces the earlier one */
    CHECK_RGB(obj(s, 8)->pigment, 0, 0.5, 0);
    /* no pigment: opaque black, as POV-Ray renders it */
    CHECK_RGB(obj(s, 9)->pigment, 0, 0, 0);
    CHECK(obj(s, 9)->filter == 0 && obj(s, 9)->transmit == 0 && obj(s, 9)->ior == 1);
    /* what reconstruction cannot move: a filter or a transmit (2-7), not
     * an opaque one (0, 1, 8, 9), nor none */
    CHECK(!dof_object_fixed(obj(s, 0)) && !dof_object_fixed(obj(s, 1)) &&
          dof_object_fixed(obj(s, 2)) && dof_object_fixed(obj(s, 3)) &&
          !dof_object_fixed(obj(s, 4)) && dof_object_fixed(obj(s, 5)) &&
          dof_object_fixed(obj(s, 6)) && dof_object_fixed(obj(s, 7)) &&
          !dof_object_fixed(obj(s, 8)) && !dof_object_fixed(obj(s, 9)) &&
          !dof_object_fixed(NULL));
    dof_scene_free(s);
}

/* Colours as values, as POV-Ray 3.7 reads them (each checked against
 * povray's #debug of the components): a colour is r g b filter transmit,
 * arithmetic is per component, and the colour items change it in order. */
static void colour_values_and_items(void)
{
    dof_scene *s = parse(
        "#declare W = rgb 1;\n"
        "#declare R = rgb <1, 0, 0>;\n"
        "#declare B = color red 0 green 0 blue 1;\n"
        "#declare Clear = rgbf 1;\n"
        "#declare V = version;\n"
        "#if (V != 3.7) #error \"version\" #end\n"
        "#ifndef (W) #error \"W\" #end\n"
        "background { W * 0.25 }\n"
        "light_source { <0, 5, 0>, R + B }\n"
        "light_source { <0, 5, 0> color W * 0.5 filter 1 }\n"
        "sphere { 0, 1 pigment { R } }\n"                          /* 0 */
        "sphere { 0, 1 pigment { color W * 0.5 } }\n"              /* 1 */
        "sphere { 0, 1 pigment { Clear * 0.5 } }\n"                /* 2: filter 0.5 */
        "sphere { 0, 1 pigment { rgbt <0.1, 0.2, 0.3, 0.4> } }\n"  /* 3 */
        "sphere { 0, 1 pigment { rgbft <0.1, 0.2, 0.3, 0.4, 0.5> } }\n" /* 4 */
        "sphere { 0, 1 pigment { color R green 0.5 transmit 0.25 } }\n" /* 5 */
        "sphere { 0, 1 pigment { rgb <1, 1, 0> * 0.5 } }\n"        /* 6 */
        "sphere { 0, 1 pigment { R filter 0.5 } }\n"               /* 7 */
        "sphere { 0, 1 pigment { rgb (R + B).blue } }\n");         /* 8 */
    if (!s)
        return;
    CHECK_RGB(dof_scene_background(s), 0.25, 0.25, 0.25);
    CHECK_RGB(light(s, 0)->color, 1, 0, 1);
    CHECK_RGB(light(s, 1)->color, 0.5, 0.5, 0.5);
    CHECK_RGB(obj(s, 0)->pigment, 1, 0, 0);
    CHECK(obj(s, 0)->filter == 0 && obj(s, 0)->transmit == 0);
    CHECK_RGB(obj(s, 1)->pigment, 0.5, 0.5, 0.5);
    CHECK(obj(s, 1)->filter == 0 && obj(s, 1)->transmit == 0);
    CHECK_RGB(obj(s, 2)->pigment, 0.5, 0.5, 0.5);
    CHECK(obj(s, 2)->filter == 0.5 && obj(s, 2)->transmit == 0);
    CHECK_RGB(obj(s, 3)->pigment, 0.1, 0.2, 0.3);
    CHECK(obj(s, 3)->filter == 0 && obj(s, 3)->transmit == 0.4);
    CHECK(obj(s, 4)->filter == 0.4 && obj(s, 4)->transmit == 0.5);
    CHECK_RGB(obj(s, 5)->pigment, 1, 0.5, 0);
    CHECK(obj(s, 5)->filter == 0 && obj(s, 5)->transmit == 0.25);
    CHECK_RGB(obj(s, 6)->pigment, 0.5, 0.5, 0);
    CHECK_RGB(obj(s, 7)->pigment, 1, 0, 0);
    CHECK(obj(s, 7)->filter == 0.5);
    CHECK_RGB(obj(s, 8)->pigment, 1, 1, 1);
    dof_scene_free(s);
}

static void finish_defaults_default_directive_and_interior(void)
{
    dof_scene *s = parse(
        "sphere { 0, 1 }\n"                                                 /* 0 */
        "sphere { 0, 1 finish { ambient 0.3 emission rgb <1, 2, 3> } }\n"   /* 1 */
        "sphere { 0, 1 finish { ambient 1 diffuse 0 } finish { diffuse 0.25 } }\n" /* 2 */
        "#default { finish { ambient 0 diffuse 0.9 } }\n"
        "#default { finish { reflection 0.5 } }\n"
        "sphere { 0, 1 interior { ior 1.5 } }\n"                            /* 3 */
        "sphere { 0, 1 finish { reflection rgb <0.1, 0.2, 0.3> } interior { ior 1.2 ior 2 } }\n");
    if (!s)
        return;
    /* POV-Ray 3.7's defaults */
    CHECK_RGB(obj(s, 0)->finish.ambient, 0.1, 0.1, 0.1);
    CHECK(obj(s, 0)->finish.diffuse == 0.6);
    CHECK_RGB(obj(s, 0)->finish.emission, 0, 0, 0);
    CHECK_RGB(obj(s, 0)->finish.reflection, 0, 0, 0);
    CHECK(obj(s, 0)->ior == 1);
    /* a finish changes only what it names */
    CHECK_RGB(obj(s, 1)->finish.ambient, 0.3, 0.3, 0.3);
    CHECK_RGB(obj(s, 1)->finish.emission, 1, 2, 3);
    CHECK(obj(s, 1)->finish.diffuse == 0.6);
    /* a second finish block keeps the first one's items */
    CHECK_RGB(obj(s, 2)->finish.ambient, 1, 1, 1);
    CHECK(obj(s, 2)->finish.diffuse == 0.25);
    /* #default applies to what follows, and a second #default keeps the
     * first's items (both checked with POV-Ray renders) */
    CHECK_RGB(obj(s, 3)->finish.ambient, 0, 0, 0);
    CHECK(obj(s, 3)->finish.diffuse == 0.9);
    CHECK_RGB(obj(s, 3)->finish.reflection, 0.5, 0.5, 0.5);
    CHECK(obj(s, 3)->ior == 1.5);
    CHECK_RGB(obj(s, 4)->finish.reflection, 0.1, 0.2, 0.3);
    CHECK(obj(s, 4)->finish.diffuse == 0.9);
    CHECK(obj(s, 4)->ior == 2);
    /* a reflection makes a sample unmovable, an ior alone does not */
    CHECK(!dof_object_fixed(obj(s, 0)) && !dof_object_fixed(obj(s, 1)) &&
          dof_object_fixed(obj(s, 3)) && dof_object_fixed(obj(s, 4)));
    dof_scene_free(s);
}

static void arithmetic_has_povray_precedence_and_promotion(void)
{
    dof_scene_options o;
    dof_scene *s;
    memset(&o, 0, sizeof o);
    o.width = 800;
    o.height = 600;
    s = parse_opts(
        "#declare A = 2 + 3 * 4 - -1;\n"      /* 15 */
        "#declare B = 8 / 2 / 2;\n"           /* left to right: 2 */
        "#declare C = 1 - 2 - 3;\n"           /* -4 */
        "#declare D = (1 + 2) * 3;\n"
        "#declare E = -2 * -3 + +1;\n"        /* 7 */
        "#declare F = .5 + 1e-3 + 2.5E+2 + 1.;\n"
        "#declare G = image_width / image_height;\n"
        "#declare V = 2 * <1, 2, 3> - 1 / 2;\n"  /* float promoted: <1.5, 3.5, 5.5> */
        "#declare W = <1, 2, 3> / <2, 4, 8>;\n"  /* component-wise */
        "#declare X = 1 / <1, 2, 4>;\n"
        "#declare Y = -<1, 2, 3> * 2 + x;\n"     /* <-1, -4, -6> */
        "#declare Z = <1, 2> + 1;\n"             /* a 2-vector stays 2: <2, 3> */
        "#declare P = <1, 2> * <1, 1, 1>;\n"     /* padded with 0: <1, 2, 0> */
        "#declare Q = <1, 2, 3, 4> + <1, 1, 1>;\n"
        "#declare R = y + z * 2;\n"
        "#declare A2 = A;\n"
        "#declare A = A + 1;\n"                  /* redeclaration replaces */
        "#declare A = <1, 1, 1>;\n",             /* even with another type */
        &o);
    if (!s)
        return;
    CHECK(sym(s, "A2", 0) == 15);
    CHECK(sym(s, "B", 0) == 2);
    CHECK(sym(s, "C", 0) == -4);
    CHECK(sym(s, "D", 0) == 9);
    CHECK(sym(s, "E", 0) == 7);
    CHECK(sym(s, "F", 0) == 0.5 + 0.001 + 250 + 1);
    CHECK(sym(s, "G", 0) == 800.0 / 600.0);
    CHECK_INT(sym_n(s, "V"), 3);
    CHECK(sym(s, "V", 0) == 1.5 && sym(s, "V", 1) == 3.5 && sym(s, "V", 2) == 5.5);
    CHECK(sym(s, "W", 0) == 0.5 && sym(s, "W", 1) == 0.5 && sym(s, "W", 2) == 0.375);
    CHECK(sym(s, "X", 0) == 1 && sym(s, "X", 1) == 0.5 && sym(s, "X", 2) == 0.25);
    CHECK(sym(s, "Y", 0) == -1 && sym(s, "Y", 1) == -4 && sym(s, "Y", 2) == -6);
    CHECK_INT(sym_n(s, "Z"), 2);
    CHECK(sym(s, "Z", 0) == 2 && sym(s, "Z", 1) == 3);
    CHECK_INT(sym_n(s, "P"), 3);
    CHECK(sym(s, "P", 0) == 1 && sym(s, "P", 1) == 2 && sym(s, "P", 2) == 0);
    CHECK_INT(sym_n(s, "Q"), 4);
    CHECK(sym(s, "Q", 0) == 2 && sym(s, "Q", 2) == 4 && sym(s, "Q", 3) == 4);
    CHECK(sym(s, "R", 0) == 0 && sym(s, "R", 1) == 1 && sym(s, "R", 2) == 2);
    CHECK_INT(sym_n(s, "A"), 3);
    CHECK(dof_scene_symbol(s, "Undeclared") == NULL);
    CHECK(dof_scene_symbol(s, NULL) == NULL && dof_scene_symbol(NULL, "A") == NULL);
    dof_scene_free(s);
    /* image_width and image_height default to 640 x 480 */
    s = parse("#declare W = image_width; #declare H = image_height;");
    if (!s)
        return;
    CHECK(sym(s, "W", 0) == 640 && sym(s, "H", 0) == 480);
    dof_scene_free(s);
}

static void float_literals_are_correctly_rounded(void)
{
    dof_scene *s = parse(
        "#declare A = 0.1;\n#declare B = 2.2250738585072014e-308;\n"
        "#declare C = 123456789012345678901234567890;\n#declare D = 0.000001e6;\n"
        "#declare E = 1.7976931348623157e308;\n#declare F = 4.9e-324;\n"
        "#declare G = 1e-400;\n");
    if (!s)
        return;
    CHECK(sym(s, "A", 0) == 0.1);
    CHECK(sym(s, "B", 0) == 2.2250738585072014e-308);
    CHECK(sym(s, "C", 0) == 123456789012345678901234567890.0);
    CHECK(sym(s, "D", 0) == 1);
    CHECK(sym(s, "E", 0) == 1.7976931348623157e308);
    CHECK(sym(s, "F", 0) == 4.9e-324);
    CHECK(sym(s, "G", 0) == 0);
    dof_scene_free(s);
    /* The reader's short path (up to 15 digits, exponents within 22) and
     * its strtod path agree with strtod on 2000 literals of either kind
     * from a fixed linear congruential generator, 1 to 17 digits, exponents
     * -30 to 30. */
    {
        enum { N = 2000 };
        static char text[N * 48], lit[N][32];
        size_t used = 0;
        uint64_t st = 12345;
        int i, bad = 0;
        for (i = 0; i < N; i++) {
            int nd, k, pt, e;
            char *q = lit[i];
            st = st * 6364136223846793005u + 1442695040888963407u;
            nd = 1 + (int)((st >> 33) % 17);
            pt = (int)((st >> 40) % (unsigned)(nd + 1));
            e = (int)((st >> 50) % 61) - 30;
            for (k = 0; k < nd; k++) {
                st = st * 6364136223846793005u + 1442695040888963407u;
                if (k == pt)
                    *q++ = '.';
                *q++ = (char)('0' + (st >> 59) % 10);
            }
            if (pt == nd)
                *q++ = '.', *q++ = '5';
            sprintf(q, "e%d", e);
            used += (size_t)sprintf(text + used, "#declare L%d = %s;\n", i, lit[i]);
        }
        s = parse(text);
        if (!s)
            return;
        for (i = 0; i < N; i++) {
            char name[16];
            sprintf(name, "L%d", i);
            if (sym(s, name, 0) != strtod(lit[i], NULL) && bad++ < 5)
                check_fail(__FILE__, __LINE__, "%s reads as %.17g, strtod gives %.17g",
                           lit[i], sym(s, name, 0), strtod(lit[i], NULL));
        }
        CHECK_INT(bad, 0);
        dof_scene_free(s);
    }
}

static void transforms_compose_in_the_order_written(void)
{
    dof_scene *s = parse(
        "sphere { 0, 1 scale 2 rotate <0, 0, 90> translate <1, 0, 0> }\n"   /* 0 */
        "sphere { 0, 1 translate <1, 0, 0> scale 2 }\n"                     /* 1 */
        "sphere { 0, 1 rotate <-90, 30, 0> }\n"                             /* 2 */
        "sphere { 0, 1 rotate 90 * x }\n"                                   /* 3 */
        "box { -1, 1 scale <1, 2, -3> rotate <10, 20, 30> translate <4, -5, 6>\n"
        "      rotate -45 * y scale 0.125 translate 1e3 }\n"                /* 4 */
        "sphere { 0, 1 translate 0 }\n");                                   /* 5 */
    int k, i, j;
    if (!s)
        return;
    /* (1,0,0): scaled to (2,0,0), rotated about z by +90 to (0,2,0) (the
     * direction POV-Ray's render shows), moved to (1,2,0) */
    CHECK_VEC(apply(&obj(s, 0)->to_world, v3(1, 0, 0)), 1, 2, 0, 1e-15);
    CHECK_VEC(apply(&obj(s, 0)->to_world, v3(0, 1, 0)), -1, 0, 0, 1e-15);
    CHECK_INT(obj(s, 0)->transformed, 1);
    /* the other order: (1,0,0) -> (2,0,0) -> (4,0,0) */
    CHECK_VEC(apply(&obj(s, 1)->to_world, v3(1, 0, 0)), 4, 0, 0, 0);
    /* x first, then y: (0,-3,0) -> (0,0,3) -> (3 sin 30, 0, 3 cos 30) */
    CHECK_VEC(apply(&obj(s, 2)->to_world, v3(0, -3, 0)), 1.5, 0, 3 * cos(PI / 6), 1e-14);
    /* about x by +90: y goes to z */
    CHECK_VEC(apply(&obj(s, 3)->to_world, v3(0, 1, 0)), 0, 0, 1, 1e-15);
    /* to_object is the inverse of to_world */
    for (k = 0; k < 6; k++) {
        dof_vec3 p = v3(0.3 - k, 1.7 * k, -2.5);
        dof_vec3 w = apply(&obj(s, k)->to_world, p), b = apply(&obj(s, k)->to_object, w);
        /* a point's round trip: the rounding of w (box 4 is moved 1000 m,
         * |w| ~ 1e3) comes back magnified by the inverse's 1/0.125 */
        double tol = k == 4 ? 8 * 8 * DBL_EPSILON * (fabs(w.x) + fabs(w.y) + fabs(w.z))
                            : 1e-14;
        CHECK_VEC(b, p.x, p.y, p.z, tol);
        /* and as matrices: to_object o to_world = identity */
        for (i = 0; i < 3; i++)
            for (j = 0; j < 4; j++) {
                double m = obj(s, k)->to_object.m[i][3] * (j == 3);
                int q;
                for (q = 0; q < 3; q++)
                    m += obj(s, k)->to_object.m[i][q] * obj(s, k)->to_world.m[q][j];
                CHECK_NEAR(m, i == j, 1e-12);
            }
    }
    /* the box's geometry stays in object space */
    CHECK_VEC(obj(s, 4)->p, -1, -1, -1, 0);
    CHECK_INT(obj(s, 5)->transformed, 1);
    CHECK_VEC(apply(&obj(s, 5)->to_world, v3(1, 2, 3)), 1, 2, 3, 0);
    dof_scene_free(s);
}

/* The language (docs/language.md), each rule as POV-Ray 3.7 reads it:
 * scoping, macro results, operators, #switch falling through, arrays and
 * what the scene's symbol table keeps. */
static void language_reads_as_povray_does(void)
{
    dof_scene *s = parse(
        "#declare G = 1;\n"
        "#macro M(A) #local G = 5; #declare H = G; #declare G = 6; #end\n"
        "M(0)\n"                                     /* H 5; the local G changed */
        "#macro Sq(A) (A * A) #end\n"
        "#declare Q = Sq(3) + 1;\n"                  /* a macro as a number: 10 */
        "#declare P = (1 | 0 & 0) + 2 * (0 < 1 < 0.5) + 4 * (2 >= 2) + 8 * !0;\n"
        "#declare T = (1 ? 4 : 5) + mod(-7, 3) + int(-2.5) + log(100) + vdot(x, y);\n"
        "#declare S = 0;\n"
        "#switch (1) #case (1) #declare S = S + 1; #case (2) #declare S = S + 2; #break "
        "#case (1) #declare S = S + 4; #end\n"       /* falls through to 2: S 3 */
        "#declare A = array[2][3] { {1, 2, 3}, {4, 5, 6} };\n"
        "#declare E = A[1][2] + dimension_size(A, 2);\n"
        "#for (J, 1, 3) #end\n"                      /* J is 4 afterwards */
        "#declare Tex = texture { pigment { rgb 1 } }\n"
        "#declare U = union { sphere { 0, 1 } sphere { x, 1 pigment { rgb 0.5 } } "
        "texture { Tex } translate z }\n"
        "object { U }\n"
        "#undef Q\n"
        "#declare R = 1; #declare R2 = 1;\n"
        "#macro N(A) #declare A = 9; #end\n"
        "N( R ) N(R2 + 0)\n");                       /* R by reference: 9 */
    if (!s)
        return;
    CHECK_NEAR(sym(s, "G", 0), 1, 0);
    CHECK_NEAR(sym(s, "H", 0), 5, 0);
    CHECK_NEAR(sym(s, "P", 0), 0 + 0 + 4 + 8, 0);
    CHECK_NEAR(sym(s, "T", 0), 4 - 1 - 2 + 2 + 0, 1e-15);
    CHECK_NEAR(sym(s, "S", 0), 3, 0);
    CHECK_NEAR(sym(s, "E", 0), 9, 0);
    CHECK_NEAR(sym(s, "J", 0), 4, 0);
    CHECK(dof_scene_symbol(s, "Q") == NULL);     /* #undef'd */
    CHECK_NEAR(sym(s, "R", 0), 9, 0);
    CHECK_NEAR(sym(s, "R2", 0), 1, 0);
    CHECK(dof_scene_symbol(s, "A") == NULL);     /* arrays, textures, objects and */
    CHECK(dof_scene_symbol(s, "Tex") == NULL);   /* macros are not floats or vectors */
    CHECK(dof_scene_symbol(s, "M") == NULL);
    CHECK_INT(dof_scene_object_count(s), 2);
    CHECK_NEAR(obj(s, 0)->pigment.r, 1, 0);      /* the group's texture fills it */
    CHECK_NEAR(obj(s, 1)->pigment.r, 0.5, 0);    /* its own pigment wins */
    CHECK_INT(obj(s, 1)->transformed, 1);
    CHECK_NEAR(obj(s, 1)->to_world.m[2][3], 1, 0);
    dof_scene_free(s);
}

static void comments_nest_and_directives_work_anywhere(void)
{
    dof_scene *s = parse(
        "/* a /* nested */ comment */ // and a line comment\n"
        "#declare R = 2;\n"
        "sphere { 0, #ifdef (R) R #else 1 #end }\n"
        "sphere { 0, #ifndef (R) R #else 3 #end #declare R = 4; }\n"
        "#ifdef (Nothing)\n"
        "  cylinder { 0, 1, 1 } #while (1) #end #ifdef (R) #else #end \"str\"\n"
        "#else\n"
        "  sphere { 0, R }\n"
        "#end\n"
        "#ifndef (R) #declare S = 1; #end\n");
    if (!s)
        return;
    CHECK_INT(dof_scene_object_count(s), 3);
    CHECK(obj(s, 0)->r == 2);
    CHECK(obj(s, 1)->r == 3);
    CHECK(obj(s, 2)->r == 4);
    CHECK(dof_scene_symbol(s, "S") == NULL);
    dof_scene_free(s);
}

static void command_line_declarations_override_ifndef_defaults(void)
{
    static const char *const decl[] = {"DOF_FNumber=8", "Extra=-2.5e-1"};
    static const char text[] =
        "#ifndef (DOF_FNumber) #declare DOF_FNumber = 3.5; #end\n"
        "#ifndef (Other) #declare Other = 1; #end\n";
    dof_scene_options o;
    dof_scene *s;
    memset(&o, 0, sizeof o);
    s = parse_opts(text, &o);
    if (!s)
        return;
    CHECK(sym(s, "DOF_FNumber", 0) == 3.5);
    dof_scene_free(s);
    o.declares = decl;
    o.n_declares = 2;
    s = parse_opts(text, &o);
    if (!s)
        return;
    CHECK(sym(s, "DOF_FNumber", 0) == 8);
    CHECK(sym(s, "Extra", 0) == -0.25);
    CHECK(sym(s, "Other", 0) == 1);
    CHECK_INT(dof_scene_symbol_count(s), 3);
    dof_scene_free(s);
}

static void the_libdof_inc_camera(void)
{
    dof_scene *s = parse(
        "#declare DOF_Focal = 0.085;\n#declare DOF_FNumber = 2.8;\n"
        "#declare DOF_FilmW = 0.0236;\n#declare DOF_FilmH = 0.0156;\n"
        "#declare DOF_Focus = 2;\n#declare DOF_Aperture = 2;\n#declare DOF_Blades = 7;\n"
        "#declare DOF_Rotation = 30;\n#declare DOF_Samples = 16;\n"
        "#declare DOF_FovModel = 1;\n#declare DOF_Fit = 1;\n"
        "#declare DOF_Eye = <1, 2, -3>;\n#declare DOF_LookAt = <1, 2, 3>;\n"
        "#declare DOF_Up = <0.1, 1, 0>;\n"
        "#include \"libdof.inc\"\n");
    dof_camera cam;
    const dof_scene_camera *c;
    if (!s)
        return;
    c = dof_scene_declared_camera(s);
    CHECK_INT(c->present, 1);
    CHECK(c->lens.focal_length == 0.085);
    CHECK(c->lens.f_number == 2.8);
    CHECK(c->lens.film_width == 0.0236 && c->lens.film_height == 0.0156);
    CHECK(c->lens.focus_distance == 2);
    CHECK_INT(c->lens.aperture, DOF_APERTURE_POLYGON);
    CHECK_INT(c->lens.blades, 7);
    CHECK_NEAR(c->lens.rotation, PI / 6, 1e-15);
    CHECK_INT(c->lens.fov_model, DOF_FOV_BREATHING);
    CHECK_INT(c->lens.fit, DOF_FIT_HORIZONTAL);
    CHECK_INT(c->samples, 16);
    CHECK_VEC(c->eye, 1, 2, -3, 0);
    CHECK_VEC(c->look_at, 1, 2, 3, 0);
    CHECK_VEC(c->up, 0.1, 1, 0, 0);
    /* libdof.inc is found on the include path and listed, not parsed */
    CHECK_INT(dof_scene_file_count(s), 2);
    CHECK(dof_scene_file_count(s) == 2 &&
          strcmp(dof_scene_file(s, 1), "scenes/libdof.inc") == 0);
    /* the camera: left-handed, looking along +z from the eye */
    CHECK_INT(dof_scene_make_camera(s, 320, 200, &cam), DOF_OK);
    CHECK_INT(cam.width, 320);
    CHECK_VEC(cam.forward, 0, 0, 1, 1e-15);
    CHECK(cam.right.x > 0.99);
    CHECK_NEAR(cam.lens_radius, 0.5 * 0.085 / 2.8, 1e-15);
    CHECK_INT(dof_scene_make_camera(s, 0, 200, &cam), DOF_ERR_IMAGE_SIZE);
    CHECK_INT(dof_scene_make_camera(NULL, 320, 200, &cam), DOF_ERR_NULL);
    dof_scene_free(s);
}

static void the_camera_defaults_to_a_pinhole(void)
{
    dof_scene *s = parse(
        "#declare DOF_Focal = 0.050;\n#declare DOF_Eye = <0, 0, 0>;\n"
        "#declare DOF_LookAt = z;\n#include \"libdof.inc\"\n"
        "#declare Half = DOF_FilmH / 2;\n");
    dof_scene *none;
    dof_camera cam;
    const dof_scene_camera *c;
    if (!s)
        return;
    c = dof_scene_declared_camera(s);
    CHECK_INT(c->present, 1);
    /* resolved: a pinhole at infinite focus on 36 x 24 mm film */
    CHECK(isinf(c->lens.f_number) && dof_is_pinhole(&c->lens));
    CHECK(isinf(c->lens.focus_distance));
    CHECK(c->lens.film_width == 0.036 && c->lens.film_height == 0.024);
    CHECK_INT(c->lens.aperture, DOF_APERTURE_DISK);
    CHECK_INT(c->lens.fov_model, DOF_FOV_FIXED);
    CHECK_INT(c->lens.fit, DOF_FIT_VERTICAL);
    CHECK(c->lens.rotation == 0);
    CHECK_INT(c->samples, 64);
    CHECK_VEC(c->up, 0, 1, 0, 0);
    /* libdof.inc's #ifndef defaults are declared after it, as in POV-Ray */
    CHECK(sym(s, "DOF_FNumber", 0) == 0);
    CHECK(sym(s, "DOF_Blades", 0) == 6);
    CHECK(sym(s, "Half", 0) == 0.012);
    CHECK_INT(sym_n(s, "DOF_Up"), 3);
    CHECK(sym(s, "DOF_Up", 1) == 1);
    CHECK_INT(dof_scene_make_camera(s, 640, 480, &cam), DOF_OK);
    CHECK(cam.lens_radius == 0);
    CHECK_NEAR(cam.tan_half_h, 0.012 / 0.05, 1e-15);
    dof_scene_free(s);
    none = parse("sphere { 0, 1 }");
    if (!none)
        return;
    CHECK_INT(dof_scene_make_camera(none, 640, 480, &cam), DOF_ERR_SCENE);
    dof_scene_free(none);
}

/* Every field the same, bit for bit (the padding after poly_n aside). */
static int same_camera(const dof_camera *a, const dof_camera *b)
{
    return memcmp(a, b, offsetof(dof_camera, poly_n)) == 0 && a->poly_n == b->poly_n &&
           memcmp(a->poly_x, b->poly_x, sizeof *a - offsetof(dof_camera, poly_x)) == 0;
}

static void the_scenes_camera_is_built_once_and_is_dof_camera_inits(void)
{
    /* dof_scene_make_camera at the size the scene was read for hands out
     * the reader's camera; it must be, bit for bit, the camera
     * dof_camera_init builds from the declared values, at that size and at
     * any other */
    static const int sizes[3][2] = {{64, 48}, {64, 48}, {320, 200}};
    dof_scene *s = parse(
        "#declare DOF_Focal = 0.085;\n#declare DOF_FNumber = 2.8;\n"
        "#declare DOF_Focus = 2;\n#declare DOF_Aperture = 2;\n#declare DOF_Blades = 7;\n"
        "#declare DOF_Rotation = 30;\n#declare DOF_Eye = <1, 2, -3>;\n"
        "#declare DOF_LookAt = <1, 2, 3>;\n#declare DOF_Up = <0.1, 1, 0>;\n"
        "#include \"libdof.inc\"\n");
    int i;
    if (!s)
        return;
    for (i = 0; i < 3; i++) {
        const dof_scene_camera *c = dof_scene_declared_camera(s);
        dof_camera_desc d;
        dof_camera a, b;
        memset(&d, 0, sizeof d);
        memset(&a, 0x55, sizeof a);
        memset(&b, 0x55, sizeof b);
        d.lens = c->lens;
        d.width = sizes[i][0];
        d.height = sizes[i][1];
        d.eye = c->eye;
        d.look_at = c->look_at;
        d.up = c->up;
        CHECK_INT(dof_camera_init(&a, &d), DOF_OK);
        CHECK_INT(dof_scene_make_camera(s, sizes[i][0], sizes[i][1], &b), DOF_OK);
        CHECK(same_camera(&a, &b));
    }
    dof_scene_free(s);
}

static void a_pinhole_renders_one_sample_unless_told_otherwise(void)
{
    static const char lens[] =
        "#declare DOF_Focal = 0.05;\n#declare DOF_FNumber = 2;\n#declare DOF_Samples = 9;\n"
        "#declare DOF_Focus = 1;\n#declare DOF_Eye = <0, 0, 0>;\n#declare DOF_LookAt = z;\n"
        "#include \"libdof.inc\"\n"
        "light_source { <1, 1, -1>, rgb 1 }\n"
        "sphere { <0.05, 0, 2>, 0.1 pigment { rgb 1 } }\n";
    static const char *const pin[] = {"DOF_Pinhole=1"};
    dof_scene_options o;
    dof_scene *s, *p, *none;
    dof_camera cam, pcam;
    dof_render_options ro;
    float a[64 * 48 * 4], b[64 * 48 * 4];
    memset(&o, 0, sizeof o);
    o.width = 64;
    o.height = 48;
    o.include_dirs = scene_dirs;
    o.n_include_dirs = 1;
    s = parse_opts(lens, &o);
    o.declares = pin;
    o.n_declares = 1;
    p = parse_opts(lens, &o);
    none = parse("sphere { 0, 1 }");
    if (!s || !p || !none) {
        dof_scene_free(s);
        dof_scene_free(p);
        dof_scene_free(none);
        return;
    }
    CHECK_INT(dof_scene_make_camera(s, 64, 48, &cam), DOF_OK);
    CHECK_INT(dof_scene_make_camera(p, 64, 48, &pcam), DOF_OK);
    /* a lens: its DOF_Samples; a pinhole: 1, by the camera or by the
     * declared lens; no camera: 1 */
    CHECK_INT(dof_scene_default_spp(s, &cam), 9);
    CHECK_INT(dof_scene_default_spp(s, NULL), 9);
    CHECK_INT(dof_scene_default_spp(p, &pcam), 1);
    CHECK_INT(dof_scene_default_spp(p, NULL), 1);
    CHECK_INT(dof_scene_default_spp(s, &pcam), 1);
    CHECK_INT(dof_scene_default_spp(none, NULL), 1);
    CHECK_INT(dof_scene_default_spp(NULL, NULL), 1);
    /* the render loop takes it for spp 0 */
    memset(&ro, 0, sizeof ro);
    CHECK_INT(dof_render_tile(p, &pcam, &ro, 0, 0, 64, 48, a, 64), DOF_OK);
    ro.spp = 1;
    CHECK_INT(dof_render_tile(p, &pcam, &ro, 0, 0, 64, 48, b, 64), DOF_OK);
    CHECK(memcmp(a, b, sizeof a) == 0);
    ro.spp = 0;
    CHECK_INT(dof_render_tile(s, &cam, &ro, 0, 0, 64, 48, a, 64), DOF_OK);
    ro.spp = 9;
    CHECK_INT(dof_render_tile(s, &cam, &ro, 0, 0, 64, 48, b, 64), DOF_OK);
    CHECK(memcmp(a, b, sizeof a) == 0);
    dof_scene_free(s);
    dof_scene_free(p);
    dof_scene_free(none);
}

static void a_scenes_contents_are_read_through_functions(void)
{
    dof_scene *s = parse(
        "#declare A = 1;\n#declare B = <1, 2, 3>;\n"
        "sphere { 0, 1 } box { 0, 1 }\nlight_source { <0, 5, 0>, rgb 1 }\n");
    if (!s)
        return;
    CHECK_INT(dof_scene_object_count(s), 2);
    CHECK(dof_scene_object(s, 1) && dof_scene_object(s, 1)->kind == DOF_BOX);
    CHECK(dof_scene_object(s, 2) == NULL);
    CHECK_INT(dof_scene_light_count(s), 1);
    CHECK(dof_scene_light(s, 1) == NULL);
    CHECK_INT(dof_scene_file_count(s), 1);
    CHECK(dof_scene_file(s, 1) == NULL);
    CHECK_INT(dof_scene_symbol_count(s), 2);
    CHECK(dof_scene_symbol_at(s, 1) && strcmp(dof_scene_symbol_at(s, 1)->name, "B") == 0);
    CHECK(dof_scene_symbol_at(s, 1) && dof_scene_symbol_at(s, 1)->value.n == 3);
    CHECK(dof_scene_symbol_at(s, 2) == NULL);
    CHECK(dof_scene_has_accel(s));
    dof_scene_free(s);
    /* a NULL scene: nothing, never a crash */
    CHECK_INT(dof_scene_object_count(NULL), 0);
    CHECK(dof_scene_object(NULL, 0) == NULL);
    CHECK_INT(dof_scene_light_count(NULL), 0);
    CHECK(dof_scene_light(NULL, 0) == NULL);
    CHECK_INT(dof_scene_file_count(NULL), 0);
    CHECK(dof_scene_file(NULL, 0) == NULL);
    CHECK_INT(dof_scene_symbol_count(NULL), 0);
    CHECK(dof_scene_symbol_at(NULL, 0) == NULL);
    CHECK(dof_scene_declared_camera(NULL) == NULL);
    CHECK_INT(dof_scene_max_trace_level(NULL), 0);
    CHECK(dof_scene_assumed_gamma(NULL) == 0);
    CHECK(dof_scene_background(NULL).r == 0 && dof_scene_ambient_light(NULL).g == 0);
    CHECK(!dof_scene_has_accel(NULL));
    CHECK_INT(dof_scene_build_accel(NULL), DOF_ERR_NULL);
}

static void files_from_disk_and_includes(void)
{
    static const char *const dirs[] = {"scenes"};
    dof_scene_options o;
    dof_scene *s = NULL;
    dof_error e;
    memset(&o, 0, sizeof o);
    o.include_dirs = dirs;
    o.n_include_dirs = 1;
    CHECK_INT(dof_scene_load("tests/scenes-good/inc-main.pov", &o, &s, &e), DOF_OK);
    if (!s)
        return;
    CHECK_INT(dof_scene_file_count(s), 3);
    if (dof_scene_file_count(s) == 3) {
        CHECK(strcmp(dof_scene_file(s, 0), "tests/scenes-good/inc-main.pov") == 0);
        CHECK(strcmp(dof_scene_file(s, 1), "tests/scenes-good/inc-part.inc") == 0);
        CHECK(strcmp(dof_scene_file(s, 2), "scenes/libdof.inc") == 0);
    }
    CHECK_INT(dof_scene_object_count(s), 2);
    /* the box comes from the include, on its line 3 */
    CHECK_INT(obj(s, 0)->kind, DOF_BOX);
    CHECK_INT(obj(s, 0)->file, 1);
    CHECK_INT(obj(s, 0)->line, 3);
    CHECK_VEC(obj(s, 0)->q, 1, 2, 3, 0);
    CHECK_INT(obj(s, 1)->file, 0);
    CHECK_INT(obj(s, 1)->line, 10);
    CHECK(obj(s, 1)->r == 0.25);
    CHECK(dof_scene_declared_camera(s)->present &&
          dof_scene_declared_camera(s)->lens.focal_length == 0.035);
    dof_scene_free(s);
    /* a project scene finds libdof.inc in its own directory */
    s = NULL;
    CHECK_INT(dof_scene_load("scenes/seed-cornell.pov", NULL, &s, &e), DOF_OK);
    if (s) {
        CHECK(dof_scene_file_count(s) == 2 &&
              strcmp(dof_scene_file(s, 1), "scenes/libdof.inc") == 0);
        CHECK(dof_scene_declared_camera(s)->present);
        dof_scene_free(s);
    }
}

static void nesting_is_limited_exactly(void)
{
    char *t = malloc(2 * DOF_MAX_NESTING + 64);
    dof_scene *s = NULL;
    dof_error e;
    int i, n;
    if (!t)
        return;
    /* DOF_MAX_NESTING parentheses are fine, one more is not */
    n = sprintf(t, "#declare A = ");
    for (i = 0; i < DOF_MAX_NESTING; i++)
        t[n++] = '(';
    t[n++] = '1';
    for (i = 0; i < DOF_MAX_NESTING; i++)
        t[n++] = ')';
    t[n++] = ';';
    CHECK_INT(dof_scene_parse("n.pov", t, (size_t)n, NULL, &s, &e), DOF_OK);
    dof_scene_free(s);
    n = sprintf(t, "#declare A = (");
    for (i = 0; i < DOF_MAX_NESTING; i++)
        t[n++] = '<';
    CHECK_INT(dof_scene_parse("n.pov", t, (size_t)n, NULL, &s, &e), DOF_ERR_LIMIT);
    CHECK(s == NULL);
    CHECK_INT(e.line, 1);
    CHECK_INT(e.column, 14 + DOF_MAX_NESTING);   /* the bracket one too deep */
    free(t);
}

/* ------------------------------------------------------------------ */
/* Bad input                                                          */
/* ------------------------------------------------------------------ */

typedef struct bad_case {
    const char *file;    /* loaded from disk when text is NULL */
    const char *text;
    dof_status status;
    int line, col;
    const char *word;    /* must appear in the message */
} bad_case;

static const char cam_head[] =
    "#declare DOF_Focal = 0.05;\n#declare DOF_Eye = <0, 0, 0>;\n"
    "#declare DOF_LookAt = <0, 0, 1>;\n";

static void check_bad(const bad_case *c, const dof_scene_options *opt, int idx)
{
    static char sentinel;
    dof_scene *s = (dof_scene *)&sentinel;   /* must be reset to NULL */
    dof_error e;
    dof_status st;
    char line[1200];
    if (c->text)
        st = dof_scene_parse(c->file, c->text, strlen(c->text), opt, &s, &e);
    else
        st = dof_scene_load(c->file, opt, &s, &e);
    dof_error_format(&e, line, sizeof line);
    if (st != c->status || e.status != c->status || e.line != c->line ||
        e.column != c->col || !strstr(e.message, c->word) || s != NULL)
        check_fail(__FILE__, __LINE__,
                   "case %d: want status %d at %d:%d with \"%s\"; got %d: %s", idx,
                   (int)c->status, c->line, c->col, c->word, (int)st, line);
    if (st == DOF_OK && s && s != (dof_scene *)&sentinel)
        dof_scene_free(s);
}

static void bad_inputs_are_reported_where_they_are(void)
{
    static char cam_eye[512], cam_focal[512], cam_breath[512], cam_square[512];
    static char cam_two[512], cam_blades[512], cam_same[512];
    static const bad_case cases[] = {
        /* files */
        {"tests/scenes-bad/no-such-scene.pov", NULL, DOF_ERR_IO, 0, 0, "cannot open"},
        {"tests/scenes-bad/self.pov", NULL, DOF_ERR_LIMIT, 2, 1, "recursion"},
        {"tests/scenes-bad/deep.pov", NULL, DOF_ERR_LIMIT, 3, 1, "nested deeper"},
        {"tests/scenes-bad/missing-include.pov", NULL, DOF_ERR_IO, 2, 3, "no-such-file.inc"},
        {"tests/scenes-bad/binary.pov", NULL, DOF_ERR_SYNTAX, 2, 1, "0x00"},
        /* lexical */
        {"t.pov", "sphere { 0, 1 }\n/* a /* nested */ comment", DOF_ERR_SYNTAX, 2, 1,
         "unterminated comment"},
        {"t.pov", "sphere { 0, 1 }\n\n  \x01\x02garbage", DOF_ERR_SYNTAX, 3, 3, "0x01"},
        {"t.pov", "sphere { 0, 1 } // \x7f in a comment", DOF_ERR_SYNTAX, 1, 20, "0x7F"},
        {"t.pov", "sphere { 0, 1 } \xc3\xa9", DOF_ERR_SYNTAX, 1, 17, "0xC3"},
        {"t.pov", "#include \"abc\n\"", DOF_ERR_SYNTAX, 1, 10, "unterminated string"},
        {"t.pov", "sphere { 0, 1 } @", DOF_ERR_SYNTAX, 1, 17, "'@'"},
        {"t.pov", "#declare A = 1.5.5;", DOF_ERR_SYNTAX, 1, 14, "second '.'"},
        {"t.pov", "#declare A = 2e+;", DOF_ERR_SYNTAX, 1, 14, "exponent"},
        /* grammar */
        {"ladder.pov", "sphere { 0, 1 }\n\n    cylinder { 0, y, 1 }", DOF_ERR_UNSUPPORTED, 3, 5,
         "objects supported here: sphere, box, plane, union, merge, object, light_source"},
        {"t.pov", "sphere { <0, 0, 3> 2.5 }", DOF_ERR_SYNTAX, 1, 20,
         "expected ',' after the sphere's centre, found '2.5'"},
        {"t.pov", "box { <0, 0, 0>, <1, 1, 1>\n pigment { rgb 1 }\n", DOF_ERR_SYNTAX, 1, 5,
         "unterminated box"},
        {"t.pov", "sphere { 0, 1 pigment { rgb 1 }", DOF_ERR_SYNTAX, 1, 8, "unterminated"},
        {"t.pov", "sphere { 0, 1 } }", DOF_ERR_SYNTAX, 1, 17, "unexpected '}'"},
        {"t.pov", "sphere { 0, Radius }", DOF_ERR_SYNTAX, 1, 13, "undeclared identifier 'Radius'"},
        {"t.pov", "Thing { 0, 1 }", DOF_ERR_SYNTAX, 1, 1, "undeclared identifier 'Thing'"},
        {"t.pov", "sphere { 0, 1 texture { normal { bumps } } }", DOF_ERR_UNSUPPORTED, 1, 25,
         "'normal'"},
        {"t.pov", "sphere { 0, 1 scale 2x }", DOF_ERR_SYNTAX, 1, 22, "unexpected keyword 'x'"},
        {"t.pov", "sphere { 0, 1 pigment { Colour } }", DOF_ERR_SYNTAX, 1, 25,
         "undeclared identifier 'Colour'"},
        {"t.pov", "sphere { 0, 1 pigment { checker } }", DOF_ERR_UNSUPPORTED, 1, 25,
         "'checker'"},
        {"t.pov", "sphere { 0, 1 pigment { } }", DOF_ERR_UNSUPPORTED, 1, 25, "empty pigment"},
        {"t.pov", "sphere { 0, 1 finish { phong 1 } }", DOF_ERR_UNSUPPORTED, 1, 24,
         "supported there: ambient, emission, diffuse, reflection"},
        {"t.pov", "sphere { 0, 1 finish { reflection 0.1, 0.5 } }", DOF_ERR_UNSUPPORTED,
         1, 38, "reflection"},
        {"t.pov", "sphere { 0, 1 finish { ambient <1, 0, 0> } }", DOF_ERR_UNSUPPORTED, 1, 32,
         "rgb"},
        {"t.pov", "global_settings { radiosity { } }", DOF_ERR_UNSUPPORTED, 1, 19,
         "'radiosity'"},
        {"t.pov", "sphere { 0, rand(1) }", DOF_ERR_UNSUPPORTED, 1, 13, "'rand'"},
        {"t.pov", "camera { location 0 }", DOF_ERR_UNSUPPORTED, 1, 1, "libdof.inc"},
        {"t.pov", "light_source { <0, 0, 0> rgb 1 spotlight }", DOF_ERR_UNSUPPORTED, 1, 32,
         "'spotlight'"},
        {"t.pov", "background { Redd }", DOF_ERR_SYNTAX, 1, 14, "colors.inc"},
        {"t.pov", "background { rgbt <0.2, 0.3, 0.4, 0.5> }", DOF_ERR_UNSUPPORTED, 1, 14,
         "transmit"},
        {"t.pov", "background { 0.5 }", DOF_ERR_UNSUPPORTED, 1, 14, "transmit"},
        /* POV-Ray's parse errors too: a pigment's colour without a keyword
         * must start with a colour identifier */
        {"t.pov", "#declare V = <1, 0, 0>; sphere { 0, 1 pigment { V } }", DOF_ERR_SYNTAX, 1,
         49, "write rgb"},
        {"t.pov", "sphere { 0, 1 pigment { <1, 0, 0> } }", DOF_ERR_SYNTAX, 1, 25, "'<'"},
        {"t.pov", "sphere { 0, 1 pigment { 0.5 } }", DOF_ERR_SYNTAX, 1, 25, "'0.5'"},
        {"t.pov", "sphere { 0, 1 pigment { rgb <1, 1, 1, 0.5> } }", DOF_ERR_UNSUPPORTED, 1, 29,
         "rgbf"},
        {"t.pov", "sphere { <1, 2, 3, 4>, 1 }", DOF_ERR_SYNTAX, 1, 10, "4-component"},
        {"t.pov", "sphere { 0, <1, 2> }", DOF_ERR_SYNTAX, 1, 13, "expected a float"},
        {"t.pov", "#declare A = <1, <2, 3>>;", DOF_ERR_SYNTAX, 1, 18, "component"},
        {"t.pov", "#declare A = <1, 2, 3, 4, 5, 6>;", DOF_ERR_SYNTAX, 1, 28, "at most 5"},
        {"t.pov", "#declare A = 1\nsphere { 0, 1 }", DOF_ERR_SYNTAX, 2, 1, "';'"},
        {"t.pov", "#declare x = 1;", DOF_ERR_SYNTAX, 1, 10, "reserved"},
        {"t.pov", "#declare C = rgbt <1, 0, 0, 0, 1>;", DOF_ERR_UNSUPPORTED, 1, 19,
         "rgbt takes 4"},
        {"t.pov", "#declare C = color red 1 green;", DOF_ERR_SYNTAX, 1, 31, "expression"},
        {"t.pov", "#declare A = V.x;", DOF_ERR_SYNTAX, 1, 14, "undeclared"},
        {"t.pov", "#declare V = 1; #declare A = V.x;", DOF_ERR_SYNTAX, 1, 31, "'.'"},
        /* directives */
        {"t.pov", "#version 3.6;", DOF_ERR_UNSUPPORTED, 1, 10, "3.7"},
        {"t.pov", "#version 3.7\nsphere { 0, 1 }", DOF_ERR_SYNTAX, 2, 1, "';'"},
        {"t.pov", "#ifdef (A)\nsphere { 0, 1 }\n", DOF_ERR_SYNTAX, 1, 1, "unterminated #ifdef"},
        {"t.pov", "#ifdef A #end", DOF_ERR_SYNTAX, 1, 8, "'('"},
        {"t.pov", "#ifndef (A) #else #else #end", DOF_ERR_SYNTAX, 1, 19, "second #else"},
        {"t.pov", "sphere { 0, 1 }\n#end", DOF_ERR_SYNTAX, 2, 1, "#end without"},
        {"t.pov", "#error \"x\"", DOF_ERR_SCENE, 1, 1, "#error: x"},
        /* found by fuzz_scene: a directive where the '(' belongs was carried
         * out, and each #end read it again one level deeper */
        {"t.pov", "#while #declare A = 1; #end", DOF_ERR_SYNTAX, 1, 8, "'(' after #while"},
        {"t.pov", "#debug \"a\\qb\"", DOF_ERR_SYNTAX, 1, 10, "escape"},
        {"t.pov", "#include \"a\\b.inc\"", DOF_ERR_UNSUPPORTED, 1, 10, "'/'"},
        {"t.pov", "#version 3.4;", DOF_ERR_UNSUPPORTED, 1, 10, "3.7"},
        {"t.pov", "#frobnicate", DOF_ERR_SYNTAX, 1, 1, "unknown directive"},
        {"t.pov", "#include \"missing.inc\"", DOF_ERR_IO, 1, 1, "missing.inc"},
        {"t.pov", "#default { pigment { rgb 1 } }", DOF_ERR_UNSUPPORTED, 1, 12, "finish"},
        /* values */
        {"t.pov", "#declare A = 1e999;", DOF_ERR_SCENE, 1, 14, "not finite"},
        {"t.pov", "#declare A = 1e308 * 10;", DOF_ERR_SCENE, 1, 20, "not finite"},
        {"t.pov", "#declare A = <1, 2, 3> / <1, 0, 1>;", DOF_ERR_SCENE, 1, 24, "division by zero"},
        /* a NaN radius (inf - inf) is stopped at the first overflow */
        {"t.pov", "sphere { 0, (1e300 * 1e300) - (1e300 * 1e300) }", DOF_ERR_SCENE, 1, 20,
         "not finite"},
        {"t.pov", "sphere { 0, 0 / 0 }", DOF_ERR_SCENE, 1, 15, "division by zero"},
        {"t.pov", "sphere { 0,\n  -1 }", DOF_ERR_SCENE, 2, 3,
         "sphere radius must be a finite number greater than 0, got -1"},
        {"t.pov", "box { <0, 1, 2>, <1, 1, 3> }", DOF_ERR_SCENE, 1, 18, "degenerate box"},
        {"t.pov", "plane { <0, 0, 0>, 1 }", DOF_ERR_SCENE, 1, 9, "normal"},
        /* POV-Ray's own limit: "Degenerate plane normal" below 1e-10 */
        {"t.pov", "plane { <0, 0.99e-10, 0>, 1 }", DOF_ERR_SCENE, 1, 9, "1e-10"},
        {"t.pov", "plane { <1e200, 0, 0>, 1 }", DOF_ERR_SCENE, 1, 9, "too long"},
        {"t.pov", "sphere { 0, 1 scale <1, 0, 1> }", DOF_ERR_SCENE, 1, 21, "scale by 0"},
        {"t.pov", "sphere { 0, 1 scale 0 }", DOF_ERR_SCENE, 1, 21, "singular"},
        {"t.pov", "sphere { 0, 1 interior { ior 0 } }", DOF_ERR_SCENE, 1, 30, "ior"},
        {"t.pov", "sphere { 0, 1 finish { diffuse -0.5 } }", DOF_ERR_SCENE, 1, 32, "diffuse"},
        {"t.pov", "sphere { 0, 1 finish { ambient -1 } }", DOF_ERR_SCENE, 1, 32, "negative"},
        {"t.pov", "sphere { 0, 1 pigment { rgbf <1, 1, 1, 2> } }", DOF_ERR_SCENE, 1, 25, "filter"},
        {"t.pov", "global_settings {\n  assumed_gamma 2.2 }", DOF_ERR_SCENE, 2, 17,
         "assumed_gamma 1"},
        {"t.pov", "global_settings { max_trace_level 2.5 }", DOF_ERR_SCENE, 1, 35,
         "max_trace_level"},
        /* the camera (filled in below) */
        {"t.pov", cam_eye, DOF_ERR_SCENE, 5, 1, "DOF_Eye must be a vector"},
        {"t.pov", cam_focal, DOF_ERR_SCENE, 4, 3, "DOF_Focal is not declared"},
        {"t.pov", cam_breath, DOF_ERR_SCENE, 6, 1, "greater than the focal length"},
        {"t.pov", cam_square, DOF_ERR_SCENE, 7, 1, "square"},
        {"t.pov", cam_two, DOF_ERR_SCENE, 5, 1, "second camera"},
        {"t.pov", cam_blades, DOF_ERR_SCENE, 6, 1, "DOF_Blades"},
        {"t.pov", cam_same, DOF_ERR_SCENE, 5, 1, "eye and look_at must differ"},
        {"t.pov", "#declare DOF_Focal = 0.05; #declare DOF_Eye = 0; #declare DOF_LookAt = z;\n"
                  "#include \"libdof.inc\"", DOF_ERR_SCENE, 2, 1, "DOF_Eye"},
        {"sub/t.pov", "sphere { 0, 1 }\n#include \"nope.inc\"", DOF_ERR_IO, 2, 1,
         "\"nope.inc\"; searched 'sub/', 'scenes'"},
    };
    dof_scene_options o;
    size_t i;
    memset(&o, 0, sizeof o);
    o.include_dirs = scene_dirs;
    o.n_include_dirs = 1;
    snprintf(cam_eye, sizeof cam_eye, "%s#declare DOF_Eye = 1;\n#include \"libdof.inc\"\n",
             cam_head);
    snprintf(cam_focal, sizeof cam_focal,
             "#declare DOF_Eye = <0, 0, 0>;\n#declare DOF_LookAt = z;\n\n"
             "  #include \"libdof.inc\"\n");
    snprintf(cam_breath, sizeof cam_breath,
             "%s#declare DOF_FovModel = 1;\n#declare DOF_Focus = 0.05;\n"
             "#include \"libdof.inc\"\n", cam_head);
    snprintf(cam_square, sizeof cam_square,
             "%s#declare DOF_FNumber = 4;\n#declare DOF_Aperture = 1;\n"
             "#declare DOF_Rotation = 10;\n#include \"libdof.inc\"\n", cam_head);
    snprintf(cam_two, sizeof cam_two, "%s#include \"libdof.inc\"\n#include \"libdof.inc\"\n",
             cam_head);
    snprintf(cam_blades, sizeof cam_blades,
             "%s#declare DOF_Aperture = 2;\n#declare DOF_Blades = 2;\n"
             "#include \"libdof.inc\"\n", cam_head);
    snprintf(cam_same, sizeof cam_same,
             "%s#declare DOF_LookAt = DOF_Eye;\n#include \"libdof.inc\"\n", cam_head);
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++)
        check_bad(&cases[i], &o, (int)i);
}

static void deep_nesting_and_big_inputs_are_limits(void)
{
    const size_t n = 10000;
    char *t = malloc(n + 32);
    dof_scene *s = NULL;
    dof_error e;
    size_t i;
    if (!t)
        return;
    /* 10000 '(' : an error at the first one too deep, no crash */
    memcpy(t, "sphere { 0, ", 12);
    for (i = 0; i < n; i++)
        t[12 + i] = '(';
    CHECK_INT(dof_scene_parse("deep.pov", t, 12 + n, NULL, &s, &e), DOF_ERR_LIMIT);
    CHECK_INT(e.line, 1);
    /* the sphere's '{' is level 1 */
    CHECK_INT(e.column, 13 + DOF_MAX_NESTING - 1);
    CHECK(strstr(e.message, "DOF_MAX_NESTING") != NULL);
    /* 10000 unary minus signs are not nesting */
    memcpy(t, "#declare A = ", 13);
    for (i = 0; i < n; i++)
        t[13 + i] = '-';
    memcpy(t + 13 + n, "2;", 2);
    CHECK_INT(dof_scene_parse("minus.pov", t, 15 + n, NULL, &s, &e), DOF_OK);
    if (s) {
        CHECK(dof_scene_symbol(s, "A")->v[0] == 2);   /* an even count */
        dof_scene_free(s);
    }
    free(t);
    /* more lights than DOF_MAX_LIGHTS */
    {
        static const char one[] = "light_source { 0 rgb 1 }\n";
        size_t len = sizeof one - 1, k = DOF_MAX_LIGHTS + 1;
        char *txt = malloc(len * k + 1);
        if (!txt)
            return;
        for (i = 0; i < k; i++)
            memcpy(txt + i * len, one, len);
        s = NULL;
        CHECK_INT(dof_scene_parse("lights.pov", txt, len * (k - 1), NULL, &s, &e), DOF_OK);
        if (s) {
            CHECK_INT(dof_scene_light_count(s), DOF_MAX_LIGHTS);
            dof_scene_free(s);
        }
        CHECK_INT(dof_scene_parse("lights.pov", txt, len * k, NULL, &s, &e), DOF_ERR_LIMIT);
        CHECK_INT(e.line, DOF_MAX_LIGHTS + 1);
        CHECK_INT(e.column, 1);
        free(txt);
    }
    /* a text larger than DOF_MAX_SCENE_BYTES is refused before reading it */
    {
        size_t big = (size_t)DOF_MAX_SCENE_BYTES + 1;
        char *txt = malloc(big);
        if (!txt)
            return;
        memset(txt, ' ', big);
        CHECK_INT(dof_scene_parse("big.pov", txt, big, NULL, &s, &e), DOF_ERR_LIMIT);
        CHECK(strstr(e.message, "DOF_MAX_SCENE_BYTES") != NULL);
        free(txt);
    }
}

static void command_line_errors_name_the_command_line(void)
{
    static const char *const bad[] = {"DOF_Focus=1+2", "=1", "9Lives=1", "x=2",
                                      "NoValue", "A=", "A=nan", "A=1e999", "A=0x10"};
    static const dof_status want[] = {DOF_ERR_SYNTAX, DOF_ERR_SYNTAX, DOF_ERR_SYNTAX,
                                      DOF_ERR_SYNTAX, DOF_ERR_SYNTAX, DOF_ERR_SYNTAX,
                                      DOF_ERR_SYNTAX, DOF_ERR_SCENE, DOF_ERR_SYNTAX};
    dof_scene_options o;
    dof_scene *s = NULL;
    dof_error e;
    size_t i;
    char line[1200];
    memset(&o, 0, sizeof o);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        o.declares = &bad[i];
        o.n_declares = 1;
        CHECK_INT(dof_scene_parse("t.pov", "", 0, &o, &s, &e), want[i]);
        CHECK(strcmp(e.file, "command line") == 0);
        CHECK_INT(e.line, 0);
        dof_error_format(&e, line, sizeof line);
        CHECK(strncmp(line, "command line: ", 14) == 0);
    }
    CHECK(s == NULL);
    o.declares = NULL;
    o.n_declares = 1;
    CHECK_INT(dof_scene_parse("t.pov", "", 0, &o, &s, &e), DOF_ERR_NULL);
}

static void errors_format_as_file_line_column(void)
{
    static const char text[] = "\n\n  sphere { 0, 1 }\n  cylinder { }";
    dof_error e;
    dof_scene *s = NULL;
    char buf[1200], small[16];
    CHECK_INT(dof_scene_parse("ladder.pov", text, sizeof text - 1, NULL, &s, &e),
              DOF_ERR_UNSUPPORTED);
    dof_error_format(&e, buf, sizeof buf);
    CHECK(strcmp(buf, "ladder.pov:4:3: unsupported keyword 'cylinder'; objects supported "
                      "here: sphere, box, plane, union, merge, object, light_source") == 0);
    dof_error_format(&e, small, sizeof small);
    CHECK(strcmp(small, "ladder.pov:4:3:") == 0);     /* truncated, terminated */
    memset(&e, 0, sizeof e);
    e.status = DOF_ERR_IO;
    strcpy(e.file, "scene.pov");
    strcpy(e.message, "cannot open the scene file");
    dof_error_format(&e, buf, sizeof buf);
    CHECK(strcmp(buf, "scene.pov: cannot open the scene file") == 0);
    dof_error_format(NULL, buf, sizeof buf);
    dof_error_format(&e, NULL, 0);
    /* arguments */
    CHECK_INT(dof_scene_parse("t.pov", "", 0, NULL, NULL, &e), DOF_ERR_NULL);
    CHECK_INT(dof_scene_parse("t.pov", NULL, 5, NULL, &s, &e), DOF_ERR_NULL);
    CHECK_INT(dof_scene_load(NULL, NULL, &s, NULL), DOF_ERR_NULL);
    CHECK_INT(dof_scene_parse("t.pov", "", 0, NULL, &s, NULL), DOF_OK);   /* empty is fine */
    dof_scene_free(s);
    dof_scene_free(NULL);
}

/* dof_scene_mirror_unfold: a flat mirror that shows only what it reflects
 * unfolds to the point its reflected ray meets, on the camera ray's line
 * (a mirror facing the camera at z = 1 and a card at z = -2 behind the
 * camera: t = 1 + 3 for a ray along +z); not a curved mirror, nor one
 * lit diffusely, nor one that shows glass; a reflected ray that meets
 * nothing unfolds to INFINITY. */
static void flat_mirrors_unfold_to_what_they_show(void)
{
    dof_scene *s = parse(
        "#version 3.7;\n"
        "light_source { <0, 5, 0> color rgb 1 }\n"
        "box { <-1, -1, 1>, <1, 1, 1.1> finish { ambient 0 diffuse 0 reflection 1 } }\n"
        "box { <-1, -1, -2.1>, <1, 1, -2> pigment { rgb 1 } }\n"
        "sphere { <5, 0, 3>, 1 finish { ambient 0 diffuse 0 reflection 1 } }\n"
        "box { <9, -1, 1>, <11, 1, 1.1> finish { ambient 0 diffuse 0.6 reflection 1 } }\n"
        "box { <19, -1, 1>, <21, 1, 1.1> finish { ambient 0 diffuse 0 reflection 1 } }\n"
        "box { <19, -1, -2.1>, <21, 1, -2> pigment { rgbf <1, 1, 1, 0.9> } }\n"
        "plane { y, -30 finish { ambient 0 diffuse 0 reflection 0.5 } }\n");
    dof_ray r = {{0, 0, 0}, {0, 0, 1}};
    dof_hit_info hit;
    double t = -1;
    if (!s)
        return;
    /* the flat mirror: 1, t = 1 + 3 (along a ray of length 2 per unit: 2) */
    CHECK(dof_scene_intersect(s, &r, 0, &hit) && hit.object == 0);
    CHECK(dof_scene_mirror_unfold(s, &r, &hit, &t) == 1);
    CHECK_NEAR(t, 4.0, 1e-9);
    r.dir.z = 2;
    CHECK(dof_scene_intersect(s, &r, 0, &hit) && hit.object == 0);
    CHECK(dof_scene_mirror_unfold(s, &r, &hit, &t) == 1);
    CHECK_NEAR(t, 2.0, 1e-9);
    /* the curved one */
    r.origin.x = 5;
    r.dir.z = 1;
    CHECK(dof_scene_intersect(s, &r, 0, &hit) && hit.object == 2);
    t = -1;
    CHECK(dof_scene_mirror_unfold(s, &r, &hit, &t) == 0 && t == -1);
    /* lit diffusely: it shows its own shading as well */
    r.origin.x = 10;
    CHECK(dof_scene_intersect(s, &r, 0, &hit) && hit.object == 3);
    CHECK(dof_scene_mirror_unfold(s, &r, &hit, &t) == 0);
    /* what it shows is glass */
    r.origin.x = 20;
    CHECK(dof_scene_intersect(s, &r, 0, &hit) && hit.object == 4);
    CHECK(dof_scene_mirror_unfold(s, &r, &hit, &t) == 0);
    /* a half mirror below: its reflection meets nothing */
    r.origin.x = 30;
    r.dir.y = -1;
    CHECK(dof_scene_intersect(s, &r, 0, &hit) && hit.object == 6);
    CHECK(dof_scene_mirror_unfold(s, &r, &hit, &t) == 1 && isinf(t));
    /* not a mirror, and no hit */
    r.origin.x = 0;
    r.origin.z = -1.5;
    r.dir.y = 0;
    r.dir.z = -1;
    CHECK(dof_scene_intersect(s, &r, 0, &hit) && hit.object == 1);
    CHECK(dof_scene_mirror_unfold(s, &r, &hit, &t) == 0);
    hit.t = INFINITY;
    CHECK(dof_scene_mirror_unfold(s, &r, &hit, &t) == 0);
    CHECK(dof_scene_mirror_unfold(NULL, &r, &hit, &t) == 0);
    dof_scene_free(s);
}

void suite_scene(void)
{
    CHECK_CASES(T(objects_parse_to_their_values),
                T(flat_mirrors_unfold_to_what_they_show),
                T(a_non_unit_plane_normal_is_normalized_for_any_scale),
                T(colours_and_their_promotions),
                T(colour_values_and_items),
                T(finish_defaults_default_directive_and_interior),
                T(arithmetic_has_povray_precedence_and_promotion),
                T(float_literals_are_correctly_rounded),
                T(transforms_compose_in_the_order_written),
                T(comments_nest_and_directives_work_anywhere),
                T(language_reads_as_povray_does),
                T(command_line_declarations_override_ifndef_defaults),
                T(the_libdof_inc_camera),
                T(the_camera_defaults_to_a_pinhole),
                T(the_scenes_camera_is_built_once_and_is_dof_camera_inits),
                T(a_pinhole_renders_one_sample_unless_told_otherwise),
                T(a_scenes_contents_are_read_through_functions),
                T(files_from_disk_and_includes),
                T(nesting_is_limited_exactly),
                T(bad_inputs_are_reported_where_they_are),
                T(deep_nesting_and_big_inputs_are_limits),
                T(command_line_errors_name_the_command_line),
                T(errors_format_as_file_line_column));
    RUN_SUITE("scene");
}
