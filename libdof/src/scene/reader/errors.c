/* The reader's errors and memory: a failure records where and why, then
 * unwinds to the entry point, which frees everything the parser owns. */
#include "reader.h"

pos nopos(void)
{
    pos p;
    p.file = FILE_NONE;
    p.line = p.col = 0;
    return p;
}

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

void oom(parser *P)
{
    pos at = nopos();
    if (P->nfiles > 0)
        at.file = 0;
    fail(P, DOF_ERR_NO_MEMORY, at, "out of memory while reading the scene");
}

/* realloc that unwinds on failure; the old block stays with its owner. */
void *xrealloc(parser *P, void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (!q)
        oom(P);
    return q;
}

/* Room for `need` elements (at most `limit`), doubling. */
void *grow(parser *P, void *p, size_t *cap, size_t need, size_t elem,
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

char *xstrndup(parser *P, const char *s, size_t n)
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
void set_owned(parser *P, char **slot, const char *s, size_t n)
{
    char *d = xstrndup(P, s, n);
    free(*slot);
    *slot = d;
}

/* "'text'" (shortened), "end of file", ... for messages. */
const char *describe(const tok *t, char *buf, size_t n)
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

/* A value for a message: up to 10 significant digits ("-1", "2.2"). */
const char *num_str(double v, char *buf, size_t n)
{
    snprintf(buf, n, "%.10g", v);
    return buf;
}
