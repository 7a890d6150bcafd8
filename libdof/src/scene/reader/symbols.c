/* The reader's symbol table: identifiers hashed to their slots, their
 * values bound and unbound in scopes (#declare global, #local in the
 * innermost macro's frame, macro parameters as aliases of their
 * arguments), the frames and work slots of macro calls, and the nesting
 * count of brackets. */
#include "reader.h"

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

/* The global table's slot of a name, declared or #undef'd; -1 if none. */
static long sym_slot(const parser *P, const char *s, size_t n)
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

long sym_find(const parser *P, const char *s, size_t n)
{
    long i = sym_slot(P, s, n);
    return i >= 0 && P->sx[i].kind != V_NONE ? i : -1;
}

/* Locals first, innermost scope first (POV-Ray's scoping is dynamic: a
 * macro sees its caller's locals), then the global table. */
rval *lookup(parser *P, const char *s, size_t n)
{
    long g;
    if (P->nlocals) {
        size_t i = P->nlocals;
        while (i-- > 0)
            if (P->locals[i].frame >= 0 && name_is(P->locals[i].name, s, n))
                return &P->locals[i].v;
    }
    g = sym_find(P, s, n);
    return g >= 0 ? &P->sx[g] : NULL;
}

const dof_value *sym_get(const parser *P, const char *name)
{
    const rval *r = lookup((parser *)P, name, strlen(name));
    return r && r->kind == V_NUM ? &r->num : NULL;
}

static void hash_insert(size_t *tab, size_t cap, const char *name, size_t idx)
{
    size_t i, mask = cap - 1;
    for (i = name_hash(name, strlen(name)) & mask; tab[i]; i = (i + 1) & mask)
        ;
    tab[i] = idx + 1;
}

/* The global slot of a name, made if new (V_NONE). */
static long sym_make(parser *P, const char *s, size_t n)
{
    long f = sym_slot(P, s, n);
    if (f >= 0)
        return f;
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
    P->sx = grow(P, P->sx, &P->capsx, P->nsyms + 1, sizeof *P->sx, SIZE_MAX);
    P->sx[P->nsyms].kind = V_NONE;
    P->sx[P->nsyms].p = NULL;
    memset(&P->syms[P->nsyms].value, 0, sizeof P->syms[P->nsyms].value);
    P->syms[P->nsyms].name = xstrndup(P, s, n);
    hash_insert(P->hash, P->hcap, P->syms[P->nsyms].name, P->nsyms);
    return (long)P->nsyms++;
}

/* Moves v into the global slot i (v is left empty). */
static void sym_put(parser *P, long i, rval *v)
{
    rval_free(&P->sx[i]);
    P->sx[i] = *v;
    if (v->kind == V_NUM)
        P->syms[i].value = v->num;
    v->kind = V_NONE;
    v->p = NULL;
}

void sym_set(parser *P, const char *s, size_t n, const dof_value *v)
{
    rval r;
    long i = sym_make(P, s, n);
    r.kind = V_NUM;
    r.num = *v;
    r.p = NULL;
    sym_put(P, i, &r);
}

/* A #declare of a macro parameter given a bare identifier: POV-Ray binds
 * the parameter to the caller's identifier, so the caller's binding (the
 * innermost below the parameter's scope, or the global) takes a copy of v
 * too ("#macro M(A) #declare A = 7; #end M(G)" sets G; checked with
 * #debug). */
static void bind_alias(parser *P, size_t li, const rval *v)
{
    const char *a = P->locals[li].alias;
    size_t n = strlen(a), j = li;
    int fr = P->locals[li].frame;
    struct wslot *w = work_push(P, nopos());
    long g;
    rval_copy(P, &w->v, v);
    while (j-- > 0)
        if (P->locals[j].frame >= 0 && P->locals[j].frame < fr &&
            name_is(P->locals[j].name, a, n)) {
            rval_free(&P->locals[j].v);
            P->locals[j].v = w->v;
            w->v.kind = V_NONE;
            w->v.p = NULL;
            work_pop(P);
            return;
        }
    g = sym_make(P, a, n);
    sym_put(P, g, &w->v);
    work_pop(P);
}

/* Binds a name to v, moving it (v is left empty).  #local (local = 1)
 * binds in the innermost scope (the scene file's own scope is the global
 * table); #declare changes the innermost existing binding of the name
 * (POV-Ray: a #declare in a macro of a name #local there changes the
 * local), or makes a global one. */
void bind(parser *P, const char *s, size_t n, rval *v, int local)
{
    size_t i;
    rlocal *l;
    if (local && P->frame > 0) {
        i = P->nlocals;
        while (i-- > 0 && P->locals[i].frame >= P->frame)
            if (P->locals[i].frame == P->frame && name_is(P->locals[i].name, s, n)) {
                rval_free(&P->locals[i].v);
                P->locals[i].v = *v;
                v->kind = V_NONE;
                v->p = NULL;
                return;
            }
        P->locals = grow(P, P->locals, &P->caplocals, P->nlocals + 1, sizeof *P->locals,
                         SIZE_MAX);
        l = &P->locals[P->nlocals];
        l->name = xstrndup(P, s, n);
        l->alias = NULL;
        l->frame = P->frame;
        l->v = *v;
        P->nlocals++;
        v->kind = V_NONE;
        v->p = NULL;
        return;
    }
    if (!local) {
        i = P->nlocals;
        while (i-- > 0)
            if (P->locals[i].frame >= 0 && name_is(P->locals[i].name, s, n)) {
                if (P->locals[i].alias)
                    bind_alias(P, i, v);
                rval_free(&P->locals[i].v);
                P->locals[i].v = *v;
                v->kind = V_NONE;
                v->p = NULL;
                return;
            }
    }
    sym_put(P, sym_make(P, s, n), v);
}

/* #undef: removes the innermost binding; 0 if there was none. */
int unbind(parser *P, const char *s, size_t n)
{
    size_t i = P->nlocals;
    long g;
    while (i-- > 0)
        if (P->locals[i].frame >= 0 && name_is(P->locals[i].name, s, n)) {
            rval_free(&P->locals[i].v);
            free(P->locals[i].name);
            free(P->locals[i].alias);
            memmove(&P->locals[i], &P->locals[i + 1],
                    (P->nlocals - i - 1) * sizeof *P->locals);
            P->nlocals--;
            return 1;
        }
    g = sym_find(P, s, n);
    if (g < 0)
        return 0;
    rval_free(&P->sx[g]);
    P->sx[g].kind = V_NONE;
    return 1;
}

/* Closes the innermost scope: its locals go. */
void frame_pop(parser *P)
{
    size_t i, k = 0;
    for (i = 0; i < P->nlocals; i++) {
        if (P->locals[i].frame == P->frame) {
            rval_free(&P->locals[i].v);
            free(P->locals[i].name);
            free(P->locals[i].alias);
        } else {
            P->locals[k++] = P->locals[i];
        }
    }
    P->nlocals = k;
    P->frame--;
}

struct wslot *work_push(parser *P, pos at)
{
    struct wslot *w;
    if (P->nwork >= RD_MAX_WORK)
        fail(P, DOF_ERR_LIMIT, at,
             "declarations and groups nested deeper than %d", RD_MAX_WORK);
    w = &P->work[P->nwork++];
    w->v.kind = V_NONE;
    w->v.p = NULL;
    w->name = NULL;
    return w;
}

void work_pop(parser *P)
{
    struct wslot *w = &P->work[--P->nwork];
    rval_free(&w->v);
    free(w->name);
    w->name = NULL;
}

void nest_in(parser *P, pos at)
{
    if (P->depth >= DOF_MAX_NESTING)
        fail(P, DOF_ERR_LIMIT, at,
             "nesting deeper than %d levels of braces, parentheses and vector "
             "brackets (DOF_MAX_NESTING)", DOF_MAX_NESTING);
    P->depth++;
}
