/* The reader's token layer, between the lexer and the parser: directives
 * (#version, #ifdef, #ifndef, #else, #end, #include), the files they open,
 * and the symbol table.  Like POV-Ray's, directives may appear between any
 * two tokens.  #declare, #default and the camera include have bodies that
 * belong to the layers above; those are reached through the parser's hooks,
 * so that no call goes up. */
#include "reader.h"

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
int same_path(const char *a, const char *b)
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
int file_add(parser *P, const char *path)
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

/* Reads a whole file, refusing one larger than DOF_MAX_SCENE_BYTES before
 * reading it (by its size where the stream can seek, else as it is read). */
int read_whole(const char *path, char **out, size_t *outlen, int *eno)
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

const char *errno_text(int eno)
{
    return eno ? strerror(eno) : "unknown error";
}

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

long sym_find(const parser *P, const char *s, size_t n)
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

const dof_value *sym_get(const parser *P, const char *name)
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

void sym_set(parser *P, const char *s, size_t n, const dof_value *v)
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

/* Directive names POV-Ray has and the subset does not. */
static const char *const pov_directives[] = {
    "append", "break", "case", "debug", "elseif", "error", "fclose", "fopen",
    "for", "if", "local", "macro", "range", "read", "render", "statistics",
    "switch", "undef", "version", "warning", "while", "write"
};

void nest_in(parser *P, pos at)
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
        P->include_camera(P, at);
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
    case K_DECLARE: P->declare(P, hash->at); return;
    case K_INCLUDE: do_include(P, hash->at); return;
    case K_DEFAULT: P->set_default(P, hash->at); return;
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

const tok *peek(parser *P)
{
    if (!P->has_la) {
        tok t;
        fetch(P, &t);
        P->la = t;
        P->has_la = 1;
    }
    return &P->la;
}

void advance(parser *P)
{
    P->has_la = 0;
}
