/* The reader's entry point: the parser set up with POV-Ray's defaults, the
 * options and command-line declarations applied, the scene file read, and
 * what it declared handed to the scene (scene.c then builds the
 * hierarchy). */
#include "reader.h"

/* One Declare=Name=value of the command line: a plain number, as POV-Ray
 * reads it. */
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
    for (i = 0; i < P->nsyms; i++) {
        free(P->syms[i].name);
        rval_free(&P->sx[i]);
    }
    free(P->syms);
    free(P->sx);
    free(P->hash);
    for (i = 0; i < P->nlocals; i++) {
        free(P->locals[i].name);
        free(P->locals[i].alias);
        rval_free(&P->locals[i].v);
    }
    free(P->locals);
    while (P->nwork > 0)
        work_pop(P);
    for (i = 0; i < P->nkept; i++)
        free(P->kept[i]);
    free(P->kept);
    free(P->top.v);
    free(P->incname);
    free(P->path);
    for (i = 0; i < P->nfiles; i++)
        free(P->files[i]);
    free(P->files);
    free(P->objs);
    free(P->lights);
}

/* Applies the options and command-line declarations, then reads the
 * scene file or text: everything that may fail once the parser is set up.
 * Returns 0, or 1 when an error was recorded (fail unwinds to here). */
static int apply_options_and_parse(parser *P, const dof_scene_options *opt,
                                   const char *name, const char *text, size_t len,
                                   int load)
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

dof_status dof__read_scene(const char *name, const char *text, size_t len, int load,
                           const dof_scene_options *opt, dof_scene *sc, dof_error *err)
{
    size_t i;
    parser *P = calloc(1, sizeof *P);
    if (!P) {
        err->status = DOF_ERR_NO_MEMORY;
        snprintf(err->file, sizeof err->file, "%s", name);
        snprintf(err->message, sizeof err->message, "out of memory while reading the scene");
        return DOF_ERR_NO_MEMORY;
    }
    P->err = err;
    P->width = 640;
    P->version = 3.7;
    P->height = 480;
    P->ambient_light.r = P->ambient_light.g = P->ambient_light.b = 1;
    P->assumed_gamma = 1;
    P->max_trace_level = 5;
    default_finish(&P->deffinish);
    P->declare = read_declare;
    P->parse_item = read_item;
    P->parse_value = parse_rvalue;
    P->paren_float = cond_float;
    P->set_default = read_default;
    P->include_camera = read_libdof_camera;
    if (apply_options_and_parse(P, opt, name, text, len, load)) {
        parser_free(P);
        free(P);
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
    sc->built = P->built;
    /* the scene's symbols are its floats and vectors, in declaration order
     * (textures, objects, arrays, macros and #undef'd names stay here) */
    {
        size_t k = 0;
        for (i = 0; i < P->nsyms; i++) {
            if (P->sx[i].kind == V_NUM) {
                P->syms[i].value = P->sx[i].num;
                P->syms[k++] = P->syms[i];
            } else {
                free(P->syms[i].name);
            }
            rval_free(&P->sx[i]);
        }
        P->nsyms = k;
    }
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
    return DOF_OK;
}
