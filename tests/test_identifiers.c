/* The DOF_* camera identifiers are named and defaulted in one table
 * (libdof/src/scene/reader/identifiers.c).  scenes/libdof.inc, POV-Ray's
 * reading of the same identifiers, must agree with it name for name and
 * default for default; the reader must declare the defaults as libdof.inc
 * does; and where the lens has its own default (the film), the two agree.
 * Tests run from the repository root. */
#include "check.h"
#include "dof_scene.h"
#include "../libdof/src/scene/reader/identifiers.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LIBDOF_INC "scenes/libdof.inc"

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0 ||
        !(buf = malloc((size_t)n + 1))) {
        fclose(f);
        return NULL;
    }
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        fclose(f);
        return NULL;
    }
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static int find(const char *name)
{
    int i;
    for (i = 0; i < DOF__ID_COUNT; i++)
        if (strcmp(dof__identifiers[i].name, name) == 0)
            return i;
    return -1;
}

static int has_default(int id)
{
    return dof__identifiers[id].use == DOF__IDENT_DEFAULT ||
           dof__identifiers[id].use == DOF__IDENT_POVRAY_DEFAULT;
}

/* A default as libdof.inc writes it: a number, or one of POV-Ray's x y z. */
static int parse_default(const char *s, int *n, double v[3])
{
    char *end;
    v[0] = v[1] = v[2] = 0;
    if (strlen(s) == 1 && strchr("xyz", s[0])) {
        *n = 3;
        v[s[0] - 'x'] = 1;
        return 1;
    }
    *n = 1;
    v[0] = strtod(s, &end);
    return end != s && *end == '\0';
}

static void libdof_inc_declares_the_tables_defaults(void)
{
    char *text = read_text(LIBDOF_INC), *line;
    int seen[DOF__ID_COUNT] = {0}, i, lines = 0;
    if (!text) {
        check_fail(__FILE__, __LINE__, "cannot read %s", LIBDOF_INC);
        return;
    }
    /* every "#ifndef (NAME) #declare NAME = VALUE; #end" line */
    for (line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        char a[64], b[64], val[64];
        double v[3];
        int n, id;
        if (sscanf(line, " #ifndef (%63[A-Za-z0-9_]) #declare %63[A-Za-z0-9_] = %63[^;]; #end",
                   a, b, val) != 3)
            continue;
        lines++;
        CHECK(strcmp(a, b) == 0);
        id = find(a);
        if (id < 0) {
            check_fail(__FILE__, __LINE__, "%s declares %s, which the table lacks", LIBDOF_INC, a);
            continue;
        }
        seen[id]++;
        if (!has_default(id))
            check_fail(__FILE__, __LINE__, "%s gives %s a default; the table gives it none",
                       LIBDOF_INC, a);
        if (!parse_default(val, &n, v)) {
            check_fail(__FILE__, __LINE__, "%s: cannot read the default '%s' of %s",
                       LIBDOF_INC, val, a);
            continue;
        }
        CHECK_INT(n, dof__identifiers[id].n);
        if (v[0] != dof__identifiers[id].def[0] || v[1] != dof__identifiers[id].def[1] ||
            v[2] != dof__identifiers[id].def[2])
            check_fail(__FILE__, __LINE__, "%s: default of %s is '%s', the table's <%g, %g, %g>",
                       LIBDOF_INC, a, val, dof__identifiers[id].def[0],
                       dof__identifiers[id].def[1], dof__identifiers[id].def[2]);
    }
    CHECK(lines > 0);
    for (i = 0; i < DOF__ID_COUNT; i++)
        if (seen[i] != has_default(i))
            check_fail(__FILE__, __LINE__, "%s declares a default for %s %d times; the table: %s",
                       LIBDOF_INC, dof__identifiers[i].name, seen[i],
                       has_default(i) ? "once" : "never");
    free(text);
}

static void libdof_inc_uses_and_lists_only_the_tables_names(void)
{
    char *text = read_text(LIBDOF_INC), *p;
    int i;
    if (!text) {
        check_fail(__FILE__, __LINE__, "cannot read %s", LIBDOF_INC);
        return;
    }
    /* every DOF_ name in the file is in the table, except libdof.inc's own
     * working names, which end in '_' */
    for (p = strstr(text, "DOF_"); p; p = strstr(p + 1, "DOF_")) {
        char name[64];
        size_t k = 0;
        if (p > text && (isalnum((unsigned char)p[-1]) || p[-1] == '_'))
            continue;
        while (k + 1 < sizeof name && (isalnum((unsigned char)p[k]) || p[k] == '_')) {
            name[k] = p[k];
            k++;
        }
        name[k] = '\0';
        if (name[k - 1] != '_' && find(name) < 0)
            check_fail(__FILE__, __LINE__, "%s uses %s, which the table lacks", LIBDOF_INC,
                       name);
    }
    /* and its opening comment documents every one of the table's names */
    for (i = 0; i < DOF__ID_COUNT; i++) {
        const char *name = dof__identifiers[i].name;
        int listed = 0;
        char *line = text;
        while (line && *line == '/' && line[1] == '/') {
            char *q = strstr(line, name), *nl = strchr(line, '\n');
            if (q && (!nl || q < nl) && !isalnum((unsigned char)q[strlen(name)]))
                listed = 1;
            line = nl ? nl + 1 : NULL;
        }
        if (!listed)
            check_fail(__FILE__, __LINE__, "%s's opening comment does not list %s", LIBDOF_INC,
                       name);
    }
    free(text);
}

/* A scene that declares only what libdof.inc requires, less `skip`. */
static dof_status parse_camera_scene(int skip, dof_scene **s, dof_error *err)
{
    static const char *dirs[] = {"scenes"};
    char text[512];
    size_t n = 0;
    int i;
    dof_scene_options o;
    memset(&o, 0, sizeof o);
    o.include_dirs = dirs;
    o.n_include_dirs = 1;
    for (i = 0; i < DOF__ID_COUNT; i++)
        if (dof__identifiers[i].use == DOF__IDENT_REQUIRED && i != skip)
            n += (size_t)snprintf(text + n, sizeof text - n, "#declare %s = %s;\n",
                                  dof__identifiers[i].name,
                                  i == DOF__ID_FOCAL ? "0.05" : i == DOF__ID_EYE ? "<0, 0, 0>"
                                                                                  : "z");
    snprintf(text + n, sizeof text - n, "#include \"libdof.inc\"\n");
    return dof_scene_parse("camera.pov", text, strlen(text), &o, s, err);
}

static void the_reader_declares_the_defaults_libdof_inc_declares(void)
{
    dof_scene *s = NULL;
    dof_error err;
    dof_vec3 up;
    int i;
    CHECK_INT(parse_camera_scene(-1, &s, &err), DOF_OK);
    if (!s)
        return;
    for (i = 0; i < DOF__ID_COUNT; i++) {
        const dof__identifier *d = &dof__identifiers[i];
        const dof_value *v = dof_scene_symbol(s, d->name);
        if (d->use == DOF__IDENT_DEFAULT) {
            if (!v) {
                check_fail(__FILE__, __LINE__, "the reader does not declare %s", d->name);
                continue;
            }
            CHECK_INT(v->n, d->n);
            CHECK(v->v[0] == d->def[0] && (d->n == 1 || (v->v[1] == d->def[1] &&
                                                         v->v[2] == d->def[2])));
        } else if (d->use != DOF__IDENT_REQUIRED && v) {
            /* POV-Ray's camera alone reads these: the reader leaves them */
            check_fail(__FILE__, __LINE__, "the reader declares %s", d->name);
        }
    }
    /* the defaults reach the camera */
    CHECK_INT(dof_scene_declared_camera(s)->samples,
              (int)dof__identifiers[DOF__ID_SAMPLES].def[0]);
    CHECK_INT(dof_scene_declared_camera(s)->lens.aperture,
              (int)dof__identifiers[DOF__ID_APERTURE].def[0]);
    up = dof_scene_declared_camera(s)->up;
    CHECK(up.x == dof__identifiers[DOF__ID_UP].def[0] &&
          up.y == dof__identifiers[DOF__ID_UP].def[1] &&
          up.z == dof__identifiers[DOF__ID_UP].def[2]);
    dof_scene_free(s);
}

static void every_required_identifier_is_required(void)
{
    int i;
    for (i = 0; i < DOF__ID_COUNT; i++) {
        dof_scene *s = NULL;
        dof_error err;
        if (dof__identifiers[i].use != DOF__IDENT_REQUIRED)
            continue;
        CHECK_INT(parse_camera_scene(i, &s, &err), DOF_ERR_SCENE);
        CHECK(s == NULL);
        if (!strstr(err.message, dof__identifiers[i].name) ||
            !strstr(err.message, "is not declared"))
            check_fail(__FILE__, __LINE__, "without %s: %s", dof__identifiers[i].name,
                       err.message);
    }
}

static void the_film_default_is_the_lenss(void)
{
    /* libdof.inc writes the film out (POV-Ray needs the numbers); the lens
     * takes 0 for the same film, and 0 f-number and focus for a pinhole at
     * infinity, as libdof.inc's comment says */
    dof_lens in, l;
    memset(&in, 0, sizeof in);
    in.focal_length = 0.05;
    CHECK_INT(dof_lens_resolve(&in, &l), DOF_OK);
    CHECK(l.film_width == dof__identifiers[DOF__ID_FILM_W].def[0]);
    CHECK(l.film_height == dof__identifiers[DOF__ID_FILM_H].def[0]);
    in.f_number = dof__identifiers[DOF__ID_FNUMBER].def[0];
    in.focus_distance = dof__identifiers[DOF__ID_FOCUS].def[0];
    CHECK_INT(dof_lens_resolve(&in, &l), DOF_OK);
    CHECK(dof_is_pinhole(&l));
    CHECK(isinf(l.focus_distance));
}

void suite_identifiers(void)
{
    CHECK_CASES(T(libdof_inc_declares_the_tables_defaults),
                T(libdof_inc_uses_and_lists_only_the_tables_names),
                T(the_reader_declares_the_defaults_libdof_inc_declares),
                T(every_required_identifier_is_required),
                T(the_film_default_is_the_lenss));
    RUN_SUITE("identifiers");
}
