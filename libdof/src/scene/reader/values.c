/* The reader's values beyond floats and vectors: textures, pigments,
 * finishes, objects, arrays and macros, each owned by the identifier (or
 * array element) that holds it. */
#include "reader.h"

void rval_free(rval *v)
{
    if (!v->p)
        return;
    if (v->kind == V_OBJECT) {
        robjs *l = v->p;
        free(l->v);
    } else if (v->kind == V_ARRAY) {
        rarray *a = v->p;
        size_t i;
        for (i = 0; i < a->n; i++)
            rval_free(&a->el[i]);
        free(a->el);
    } else if (v->kind == V_MACRO) {
        rmacro *m = v->p;
        int i;
        for (i = 0; i < m->nparams; i++)
            free(m->params[i]);
        free(m->params);
    }
    free(v->p);
    v->p = NULL;
    v->kind = V_NONE;
}

/* dst (uninitialised) becomes a deep copy of src.  On a lack of memory dst
 * holds a valid partial copy, so that its owner can free it. */
void rval_copy(parser *P, rval *dst, const rval *src)
{
    *dst = *src;
    dst->p = NULL;
    if (!src->p)
        return;
    switch (src->kind) {
    case V_TEXTURE: case V_PIGMENT: case V_FINISH:
        dst->p = xrealloc(P, NULL, sizeof(rtex));
        memcpy(dst->p, src->p, sizeof(rtex));
        return;
    case V_OBJECT: {
        const robjs *s = src->p;
        robjs *d = xrealloc(P, NULL, sizeof *d);
        d->v = NULL;
        d->n = d->cap = 0;
        dst->p = d;
        if (s->n) {
            d->v = xrealloc(P, NULL, s->n * sizeof *d->v);
            memcpy(d->v, s->v, s->n * sizeof *d->v);
            d->n = d->cap = s->n;
        }
        return;
    }
    case V_ARRAY: {
        const rarray *s = src->p;
        rarray *d = xrealloc(P, NULL, sizeof *d);
        size_t i;
        *d = *s;
        d->n = 0;
        d->el = NULL;
        dst->p = d;
        d->el = xrealloc(P, NULL, s->n * sizeof *d->el);
        for (i = 0; i < s->n; i++) {
            d->el[i].kind = V_NONE;
            d->el[i].p = NULL;
        }
        d->n = s->n;
        for (i = 0; i < s->n; i++)
            rval_copy(P, &d->el[i], &s->el[i]);
        return;
    }
    default:
        /* macros are not copied: only their identifier refers to them */
        dst->kind = V_NONE;
        return;
    }
}

const char *kind_name(int kind)
{
    switch (kind) {
    case V_NUM: return "a float or vector";
    case V_TEXTURE: return "a texture";
    case V_PIGMENT: return "a pigment";
    case V_FINISH: return "a finish";
    case V_OBJECT: return "an object";
    case V_ARRAY: return "an array";
    case V_MACRO: return "a macro";
    default: return "undefined";
    }
}

robj *robjs_push(parser *P, robjs *l)
{
    if (l->n >= DOF_MAX_OBJECTS)
        oom(P);
    l->v = grow(P, l->v, &l->cap, l->n + 1, sizeof *l->v, DOF_MAX_OBJECTS);
    return &l->v[l->n++];
}

void xb_identity(xform_b *x)
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            x->m[i][j] = x->mi[i][j] = i == j;
        x->t[i] = x->ti[i] = 0;
    }
}
