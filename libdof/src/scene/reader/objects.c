/* The reader's objects and statements: sphere, box, plane and light_source
 * with their transforms (their pigment, finish and interior: textures.c),
 * unions and declared objects; global_settings, background and #default
 * { finish }.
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
 */
#include "reader.h"

pos open_block(parser *P, const char *what)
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
int close_block(parser *P, const char *what, pos open)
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

NORETURN void bad_item(parser *P, const tok *t, const char *what,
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
    if (t->type == T_IDENT && !lookup(P, t->s, t->len))
        fail(P, DOF_ERR_SYNTAX, t->at,
             "undeclared identifier %s in %s; expected %s or '}'", FOUND(t), what,
             supported);
    fail(P, DOF_ERR_SYNTAX, t->at, "expected %s or '}' in %s, found %s", supported,
         what, FOUND(t));
}

/* The '}' of a block after its last item (close_block), else the error:
 * a keyword outside the subset with what the block supports, anything
 * else as not the '}' expected after `item`. */
void close_after(parser *P, const char *what, pos open, const char *supported, const char *item)
{
    const tok *t;
    FOUND_BUF;
    if (close_block(P, what, open))
        return;
    t = peek(P);
    if (t->type == T_IDENT && t->kw == K_OTHER)
        fail(P, DOF_ERR_UNSUPPORTED, t->at, "unsupported keyword %s in %s; %s", FOUND(t), what,
             supported);
    fail(P, DOF_ERR_SYNTAX, t->at, "expected '}' after %s, found %s", item, FOUND(t));
}

/* A declared value named at the next token (an identifier, with indices
 * when it is an array): it is read and the value returned; NULL, nothing
 * read, when the name is undeclared. */
rval *named_value(parser *P)
{
    const tok *t = peek(P);
    tok name = *t;
    rval *r = lookup(P, t->s, t->len);
    if (!r)
        return NULL;
    advance(P);
    if (r->kind == V_ARRAY && is_punct(peek(P), '[')) {
        r = index_ref(P, &name, name.at);
        if (r->kind == V_NONE)
            fail(P, DOF_ERR_SCENE, name.at, "this element of array '%.*s' is not "
                 "initialised", (int)(name.len > 40 ? 40 : name.len), name.s);
    }
    return r;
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
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            x->m[i][j] = m[i][j];
            x->mi[i][j] = mi[i][j];
        }
        x->t[i] = t[i];
        x->ti[i] = ti[i];
    }
}

/* The transforms apply to every object of a list (a shape, or the members
 * of a group), each step to each object in turn, so that a group's
 * transform gives exactly what the same steps written in each member give. */
typedef struct targets { robj *v; size_t n; } targets;

static void tg_then(parser *P, targets g, double a[3][3], const double ta[3],
                    double ai[3][3], const double tai[3], pos at)
{
    size_t i;
    for (i = 0; i < g.n; i++) {
        xb_then(P, &g.v[i].xb, a, ta, ai, tai, at);
        g.v[i].o.transformed = 1;
    }
}

static void xb_translate(parser *P, targets g, dof_vec3 v, pos at)
{
    double id[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double t[3], ti[3];
    t[0] = v.x; t[1] = v.y; t[2] = v.z;
    ti[0] = -v.x; ti[1] = -v.y; ti[2] = -v.z;
    tg_then(P, g, id, t, id, ti, at);
}

static void xb_scale(parser *P, targets g, dof_vec3 v, pos at)
{
    static const double zero[3] = {0, 0, 0};
    double s[3][3] = {{0}}, si[3][3] = {{0}};
    s[0][0] = v.x; s[1][1] = v.y; s[2][2] = v.z;
    si[0][0] = 1 / v.x; si[1][1] = 1 / v.y; si[2][2] = 1 / v.z;
    tg_then(P, g, s, zero, si, zero, at);
}

/* The rotation by `deg` degrees about axis 0 (x), 1 (y) or 2 (z): the
 * right-hand-rule matrix at the top of this file. */
static void xb_rotate_axis(parser *P, targets g, int axis, double deg, pos at)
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
    tg_then(P, g, r, zero, ri, zero, at);
}

/* translate V | rotate V | scale V (the keyword is the next token); returns
 * 1 if it was a transform. */
static int parse_transform(parser *P, targets g)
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
        xb_translate(P, g, v, kat);
        return 1;
    case K_ROTATE:
        advance(P);
        v = vector_arg(P, "rotate", &at);
        xb_rotate_axis(P, g, 0, v.x, kat);
        xb_rotate_axis(P, g, 1, v.y, kat);
        xb_rotate_axis(P, g, 2, v.z, kat);
        return 1;
    case K_SCALE:
        advance(P);
        v = vector_arg(P, "scale", &at);
        if (v.x == 0 || v.y == 0 || v.z == 0)
            fail(P, DOF_ERR_SCENE, at,
                 "scale by 0 (in %s) makes the transform singular; every scale "
                 "component must be non-zero", v.x == 0 ? "x" : v.y == 0 ? "y" : "z");
        xb_scale(P, g, v, kat);
        return 1;
    default:
        return 0;
    }
}

/* POV-Ray 3.7's finish defaults. */
void default_finish(dof_finish *f)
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


static const char group_mods[] =
    "pigment, finish, texture, interior, translate, rotate, scale";

/* The modifiers of the objects [first, l->n) of l, up to the '}': of one
 * shape (group = 0: its own pigment, finish, texture, interior), or of a
 * group, whose texture and interior go to the members that have none of
 * their own (POV-Ray's rule; a member's own always wins). */
static void parse_mods(parser *P, robjs *l, size_t first, int group, const char *what,
                       pos open)
{
    rtex gt, x;
    int gtex = 0, gint = 0, ntex = 0;
    double gior = 1;
    size_t i;
    if (group)
        tex_default(P, &gt);
    while (!close_block(P, what, open)) {
        const tok *t = peek(P);
        targets tg;
        dof_object *o = group ? NULL : &l->v[first].o;
        tg.v = l->v + first;
        tg.n = l->n - first;
        if (t->type == T_IDENT && (t->kw == K_PIGMENT || t->kw == K_FINISH ||
                                   tok_is(t, "texture"))) {
            int kw = t->kw;
            if (kw == K_OTHER) {
                if (++ntex > 1)
                    fail(P, DOF_ERR_UNSUPPORTED, t->at, "a second texture in one %s "
                         "(layered textures) is not supported", what);
            }
            advance(P);
            if (group) {
                x = gt;
            } else {
                x.pigment = o->pigment;
                x.filter = o->filter;
                x.transmit = o->transmit;
                x.finish = o->finish;
            }
            if (kw == K_PIGMENT)
                parse_pigment(P, &x);
            else if (kw == K_FINISH)
                parse_finish(P, &x.finish);
            else
                parse_texture(P, &x);
            if (group) {
                gt = x;
                gtex = 1;
            } else {
                o = &l->v[first].o;
                o->pigment = x.pigment;
                o->filter = x.filter;
                o->transmit = x.transmit;
                o->finish = x.finish;
                l->v[first].has_tex = 1;
            }
        } else if (t->type == T_IDENT && t->kw == K_INTERIOR) {
            dof_object tmp;
            advance(P);
            tmp.ior = group ? gior : o->ior;
            parse_interior(P, &tmp);
            if (group) {
                gior = tmp.ior;
                gint = 1;
            } else {
                l->v[first].o.ior = tmp.ior;
                l->v[first].has_interior = 1;
            }
        } else if (!parse_transform(P, tg)) {
            if (group && t->type == T_IDENT &&
                (t->kw == K_SPHERE || t->kw == K_BOX || t->kw == K_PLANE ||
                 tok_is(t, "union") || tok_is(t, "merge") || tok_is(t, "object")))
                fail(P, DOF_ERR_SYNTAX, t->at, "an object after the %s's modifiers: write "
                     "the members first, then pigment, texture, transforms", what);
            bad_item(P, t, what, group ? group_mods :
                     "pigment, finish, texture, interior, translate, rotate, scale");
        }
    }
    for (i = first; group && i < l->n; i++) {
        robj *r = &l->v[i];
        if (gtex && !r->has_tex) {
            r->o.pigment = gt.pigment;
            r->o.filter = gt.filter;
            r->o.transmit = gt.transmit;
            r->o.finish = gt.finish;
            r->has_tex = 1;
        }
        if (gint && !r->has_interior) {
            r->o.ior = gior;
            r->has_interior = 1;
        }
    }
}

static void parse_mods(parser *P, robjs *l, size_t first, int group, const char *what,
                       pos open);

/* sphere, box or plane, appended to l. */
static void parse_shape(parser *P, int kind, robjs *l)
{
    const char *what = kind == DOF_SPHERE ? "sphere" : kind == DOF_BOX ? "box" : "plane";
    const tok *t = peek(P);
    pos kat = t->at, open, at, at2;
    dof_object o;
    robj *ro;
    char b1[32], b2[32], b3[32];
    if (P->nobjs + l->n >= DOF_MAX_OBJECTS)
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
         * offset along the unit normal (see reader.h, "objects").  It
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
    ro = robjs_push(P, l);
    ro->o = o;
    xb_identity(&ro->xb);
    ro->has_tex = ro->has_interior = 0;
    parse_mods(P, l, l->n - 1, 0, what, open);
}

static const char supported_objects[] =
    "sphere, box, plane, union, merge, object";

static NORETURN void csg_unsupported(parser *P, const tok *t)
{
    FOUND_BUF;
    fail(P, DOF_ERR_UNSUPPORTED, t->at, "%s is not supported (only groups of whole "
         "objects are); supported objects: %s, light_source", FOUND(t), supported_objects);
}

static int parse_any(parser *P, robjs *l, int in_group);

/* POV-Ray's other finite and infinite primitives. */
static int is_primitive(const tok *t)
{
    static const char *const names[] = {
        "bicubic_patch", "blob", "cone", "cubic", "cylinder", "disc", "height_field",
        "isosurface", "julia_fractal", "lathe", "lemon", "mesh", "mesh2", "ovus",
        "parametric", "poly", "polygon", "polynomial", "prism", "quadric", "quartic",
        "smooth_triangle", "sor", "sphere_sweep", "superellipsoid", "text", "torus",
        "triangle"
    };
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        if (tok_is(t, names[i]))
            return 1;
    return 0;
}

/* union { OBJECTS MODIFIERS } and merge { ... }: merge is union for opaque
 * members (it removes inner surfaces, which only transparent members
 * show), so it refuses transparent ones. */
static void parse_group(parser *P, robjs *l, int merge)
{
    const char *what = merge ? "merge" : "union";
    pos kat = peek(P)->at, open;
    size_t first = l->n, i;
    advance(P);
    open = open_block(P, what);
    while (parse_any(P, l, 1))
        ;
    if (l->n == first) {
        const tok *t = peek(P);
        FOUND_BUF;
        fail(P, DOF_ERR_SYNTAX, t->at, "expected an object (%s) in the %s, found %s",
             supported_objects, what, FOUND(t));
    }
    parse_mods(P, l, first, 1, what, open);
    for (i = first; merge && i < l->n; i++)
        if (l->v[i].o.filter > 0 || l->v[i].o.transmit > 0)
            fail(P, DOF_ERR_UNSUPPORTED, kat, "merge of transparent objects is not "
                 "supported (merge removes the inner surfaces a union shows through "
                 "them); the member at line %d, column %d is transparent: use union",
                 l->v[i].o.line, l->v[i].o.column);
}

/* object { O MODIFIERS } with O a declared object (or an object written
 * in place): a copy, modified as POV-Ray modifies it (a single shape as if
 * the modifiers were written in it, a group as a group). */
static int parse_objref(parser *P, robjs *l)
{
    pos open;
    const tok *t;
    size_t first = l->n, i;
    int group;
    FOUND_BUF;
    advance(P);
    open = open_block(P, "object");
    t = peek(P);
    if (t->type == T_IDENT && t->kw == K_NONE) {
        tok name = *t;
        rval *r = named_value(P);
        const robjs *src;
        if (!r)
            fail(P, DOF_ERR_SYNTAX, name.at, "undeclared identifier %s in object { }; "
                 "expected a declared object", FOUND(&name));
        if (r->kind != V_OBJECT)
            fail(P, DOF_ERR_SYNTAX, name.at, "%s is %s, not an object", FOUND(&name),
                 kind_name(r->kind));
        src = r->p;
        if (P->nobjs + l->n + src->n > DOF_MAX_OBJECTS)
            fail(P, DOF_ERR_LIMIT, name.at, "more than %d objects (DOF_MAX_OBJECTS)",
                 DOF_MAX_OBJECTS);
        group = src->group;
        for (i = 0; i < src->n; i++) {
            robj *d = robjs_push(P, l);
            *d = ((const robjs *)r->p)->v[i];
        }
    } else {
        group = 0;
        if (!parse_any(P, l, 1))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected a declared object or an object (%s) "
                 "in object { }, found %s", supported_objects, FOUND(t));
        group = l->n - first > 1 || tok_is(t, "union");
    }
    parse_mods(P, l, first, group, "object", open);
    return group;
}

/* An object at the next token, appended to l: 1, or 0 if the token starts
 * none. */
static int parse_any(parser *P, robjs *l, int in_group)
{
    const tok *t = peek(P);
    if (t->type != T_IDENT)
        return 0;
    switch (t->kw) {
    case K_SPHERE: parse_shape(P, DOF_SPHERE, l); return 1;
    case K_BOX: parse_shape(P, DOF_BOX, l); return 1;
    case K_PLANE: parse_shape(P, DOF_PLANE, l); return 1;
    case K_LIGHT_SOURCE:
        if (in_group)
            fail(P, DOF_ERR_UNSUPPORTED, t->at, "a light_source in a union or object is "
                 "not supported; write it at the top level");
        return 0;
    case K_OTHER:
        if (tok_is(t, "union")) { parse_group(P, l, 0); return 1; }
        if (tok_is(t, "merge")) { parse_group(P, l, 1); return 1; }
        if (tok_is(t, "object")) { parse_objref(P, l); return 1; }
        if (tok_is(t, "intersection") || tok_is(t, "difference"))
            csg_unsupported(P, t);
        if (is_primitive(t)) {
            FOUND_BUF;
            fail(P, DOF_ERR_UNSUPPORTED, t->at, "unsupported object %s; supported "
                 "objects: %s", FOUND(t), supported_objects);
        }
        return 0;
    case K_NONE:
        if (in_group) {
            rval *r = lookup(P, t->s, t->len);
            FOUND_BUF;
            if (r && r->kind == V_OBJECT)
                fail(P, DOF_ERR_SYNTAX, t->at, "%s is a declared object: write "
                     "object { %.*s }", FOUND(t), (int)(t->len > 40 ? 40 : t->len), t->s);
        }
        return 0;
    default:
        return 0;
    }
}

/* The items of declarations: texture, pigment, finish and objects (the
 * expression layer asks here first).  1 if the next token started one. */
int read_item(parser *P, rval *out)
{
    const tok *t = peek(P);
    rtex *x;
    robjs *l;
    FOUND_BUF;
    if (t->type != T_IDENT)
        return 0;
    if (t->kw == K_PIGMENT || t->kw == K_FINISH || tok_is(t, "texture")) {
        int kw = t->kw;
        x = xrealloc(P, NULL, sizeof *x);
        tex_default(P, x);
        out->p = x;
        out->kind = kw == K_PIGMENT ? V_PIGMENT : kw == K_FINISH ? V_FINISH : V_TEXTURE;
        advance(P);
        if (kw == K_PIGMENT)
            parse_pigment(P, x);
        else if (kw == K_FINISH)
            parse_finish(P, &x->finish);
        else
            parse_texture(P, x);
        return 1;
    }
    if (t->kw == K_LIGHT_SOURCE)
        fail(P, DOF_ERR_UNSUPPORTED, t->at, "declaring a light_source is not supported; "
             "write it at the top level");
    if (t->kw == K_INTERIOR || t->kw == K_BACKGROUND || t->kw == K_GLOBAL_SETTINGS)
        fail(P, DOF_ERR_UNSUPPORTED, t->at, "declaring %s is not supported; a declaration "
             "takes a float, vector, texture, pigment, finish, object or array", FOUND(t));
    if (t->kw != K_SPHERE && t->kw != K_BOX && t->kw != K_PLANE && t->kw != K_OTHER)
        return 0;
    l = xrealloc(P, NULL, sizeof *l);
    memset(l, 0, sizeof *l);
    out->p = l;
    out->kind = V_OBJECT;
    l->group = tok_is(t, "union") || tok_is(t, "merge");
    if (tok_is(t, "object")) {
        l->group = parse_objref(P, l);
        return 1;
    }
    if (parse_any(P, l, 0))
        return 1;
    rval_free(out);
    return 0;
}

static void parse_light(parser *P)
{
    const tok *t = peek(P);
    pos kat = t->at, open, at;
    dof_light l;
    colour c;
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
    close_after(P, "light_source", open, "only point lights (a position and a colour) are supported",
                "the light's colour");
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
    /* POV-Ray ignores a background's filter, but its transmit darkens the
     * colour a render shows (rgbt <0.2, 0.3, 0.4, 0.5> renders as 0.1, 0.15,
     * 0.2; checked in a PPM), which the tracer does not model */
    if (c.c[4] != 0) {
        char a[32];
        fail(P, DOF_ERR_UNSUPPORTED, at,
             "a background with transmit (%s here) is not supported; POV-Ray darkens "
             "the colour by it: write the darkened rgb", num_str(c.c[4], a, sizeof a));
    }
    P->background = rgb_of(&c);
    check_rgb(P, P->background, "the background colour", at);
    if (!close_block(P, "background", open)) {
        t = peek(P);
        fail(P, t->type == T_IDENT && t->kw == K_OTHER ? DOF_ERR_UNSUPPORTED : DOF_ERR_SYNTAX,
             t->at, "expected '}' after the background's colour, found %s", FOUND(t));
    }
}

/* An object statement: its objects, built, go to the scene. */
static void parse_top_object(parser *P)
{
    robjs *l = &P->top;
    size_t i;
    l->n = 0;
    parse_any(P, l, 0);
    if (P->nobjs + l->n > DOF_MAX_OBJECTS)
        fail(P, DOF_ERR_LIMIT, peek(P)->at, "more than %d objects (DOF_MAX_OBJECTS)",
             DOF_MAX_OBJECTS);
    P->objs = grow(P, P->objs, &P->capobjs, P->nobjs + l->n, sizeof *P->objs,
                   DOF_MAX_OBJECTS);
    for (i = 0; i < l->n; i++) {
        dof_object *o = &P->objs[P->nobjs++];
        *o = l->v[i].o;
        xform_store(&l->v[i].xb, &o->to_world, &o->to_object);
    }
    l->n = 0;
}

/* The statements of the scene, up to the end of the scene file. */
void parse_scene(parser *P)
{
    static const char expect[] =
        "an object (sphere, box, plane, union, merge, object, light_source), "
        "global_settings, background or a directive";
    for (;;) {
        const tok *t = peek(P);
        FOUND_BUF;
        if (t->type == T_EOF)
            return;
        if (t->type == T_IDENT) {
            switch (t->kw) {
            case K_SPHERE: case K_BOX: case K_PLANE: parse_top_object(P); continue;
            case K_LIGHT_SOURCE: parse_light(P); continue;
            case K_GLOBAL_SETTINGS: parse_global(P); continue;
            case K_BACKGROUND: parse_background(P); continue;
            case K_OTHER:
                if (tok_is(t, "union") || tok_is(t, "merge") || tok_is(t, "object") ||
                    tok_is(t, "intersection") || tok_is(t, "difference")) {
                    parse_top_object(P);
                    continue;
                }
                if (tok_is(t, "camera"))
                    fail(P, DOF_ERR_UNSUPPORTED, t->at,
                         "unsupported keyword 'camera'; declare the camera with the "
                         "DOF_ identifiers and #include \"libdof.inc\"");
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "unsupported keyword %s; objects supported here: sphere, box, "
                     "plane, union, merge, object, light_source", FOUND(t));
            case K_NONE: {
                const rval *r = lookup(P, t->s, t->len);
                if (!r)
                    fail(P, DOF_ERR_SYNTAX, t->at, "undeclared identifier %s; expected %s",
                         FOUND(t), expect);
                if (r->kind == V_OBJECT)
                    fail(P, DOF_ERR_SYNTAX, t->at, "%s is a declared object: write "
                         "object { %.*s }", FOUND(t), (int)(t->len > 40 ? 40 : t->len),
                         t->s);
                fail(P, DOF_ERR_SYNTAX, t->at, "%s is %s, not an object; expected %s",
                     FOUND(t), r->kind == V_NUM ? "a declared float or vector" :
                     kind_name(r->kind), expect);
            }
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

/* #default { finish { ... } } after the token layer has read "#default" at
 * `at`: the finish of the objects that follow. */
void read_default(parser *P, pos at)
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

