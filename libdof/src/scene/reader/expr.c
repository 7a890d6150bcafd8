/* The reader's expressions: floats and vectors of 2 to 5 components with
 * POV-Ray's operators (? :, & |, comparisons, + - * /, unary - + !),
 * array elements and vector components; and #declare / #local, which bind
 * a value to a name.  (The functions and constants: functions.c; POV-Ray's
 * colour forms: colours.c.)
 *
 * Precedence, as POV-Ray 3.7 reads it (checked with #debug): the ternary
 * C ? A : B lowest, then & and | together, left to right ("1 | 0 & 0" is
 * 0), then the comparisons < <= = >= > != together, left to right
 * ("0 < 1 < 0.5" is 0), then + -, then * /, then unary - + !.  Inside a
 * vector '>' ends the vector, so a comparison there needs parentheses. */
#include "reader.h"

void set_float(dof_value *v, double f)
{
    memset(v, 0, sizeof *v);
    v->n = 1;
    v->v[0] = f;
}

void set_vec(dof_value *v, double a, double b, double c)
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

static NORETURN void not_number(parser *P, pos at)
{
    fail(P, DOF_ERR_SYNTAX, at, "a texture, object or array cannot be part of an "
         "expression");
}

static void binop(parser *P, dof_value *a, const dof_value *b, int op, pos at)
{
    double x[5], y[5];
    int n = a->n > b->n ? a->n : b->n, i;
    if (a->n == 0 || b->n == 0)
        not_number(P, at);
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

static void parse_ternary(parser *P, dof_value *v);
static void parse_array(parser *P, rval *out);

/* An item (texture, object, array...) met where a value may be one: it
 * goes to P's item slot, and the value is marked n = 0 so that no operator
 * can use it. */
static void take_item(parser *P, dof_value *v, const rval *r, pos at, const tok *name)
{
    FOUND_BUF;
    if (!P->item_slot)
        fail(P, DOF_ERR_SYNTAX, at, "%s is %s, not a float or vector", FOUND(name),
             kind_name(r->kind));
    if (P->item_slot->kind != V_NONE)
        fail(P, DOF_ERR_SYNTAX, at, "%s is %s: it cannot be part of an expression",
             FOUND(name), kind_name(r->kind));
    rval_copy(P, P->item_slot, r);
    memset(v, 0, sizeof *v);
}

/* NAME[I]...: the element of array NAME, every dimension indexed (the
 * next token is the first '['); the name is looked up again after each
 * index (an index's expression may call a macro that declares things). */
rval *index_ref(parser *P, const tok *name, pos at)
{
    size_t idx[5], off = 0;
    int k, nd;
    const tok *t;
    rval *r = lookup(P, name->s, name->len);
    rarray *a;
    char b[32];
    int nl = (int)(name->len > 40 ? 40 : name->len);
    if (!r || r->kind != V_ARRAY)
        fail(P, DOF_ERR_SYNTAX, at, "'%.*s' is not an array: it cannot be indexed", nl,
             name->s);
    nd = ((rarray *)r->p)->ndim;
    for (k = 0; k < nd; k++) {
        pos iat, open;
        double f;
        t = peek(P);
        if (!is_punct(t, '['))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected '[' for dimension %d of array '%.*s' "
                 "(it has %d dimensions)", k + 1, nl, name->s, nd);
        open = t->at;
        nest_in(P, open);
        advance(P);
        f = float_arg(P, "an array index", &iat);
        t = peek(P);
        if (!is_punct(t, ']'))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected ']' to close the index opened at line "
                 "%d, column %d", open.line, open.col);
        advance(P);
        P->depth--;
        r = lookup(P, name->s, name->len);
        if (!r || r->kind != V_ARRAY || ((rarray *)r->p)->ndim != nd)
            fail(P, DOF_ERR_SCENE, at, "'%.*s' is no longer the array it was", nl, name->s);
        a = r->p;
        /* POV-Ray truncates an index (A[1.7] is A[1]); a negative one is
         * its "Negative subscript" error */
        if (!(f >= 0 && f < (double)a->dims[k]))
            fail(P, DOF_ERR_SCENE, iat, "array index %s is out of range for '%.*s': "
                 "dimension %d has %lu elements (0 to %lu)", num_str(f, b, sizeof b), nl,
                 name->s, k + 1, (unsigned long)a->dims[k],
                 (unsigned long)(a->dims[k] - 1));
        idx[k] = (size_t)f;
    }
    if (is_punct(peek(P), '['))
        fail(P, DOF_ERR_SYNTAX, peek(P)->at, "array '%.*s' has %d dimension%s", nl, name->s,
             nd, nd == 1 ? "" : "s");
    a = r->p;
    for (k = 0; k < nd; k++)
        off = off * a->dims[k] + idx[k];
    return &a->el[off];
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
        int save = P->nogt;
        nest_in(P, at);
        advance(P);
        P->nogt = 0;
        parse_ternary(P, v);
        P->nogt = save;
        if (v->n == 0)
            not_number(P, at);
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
        P->nogt++;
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
        P->nogt--;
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
        rval *r;
        double c;
        size_t i;
        switch (t->kw) {
        case K_X: set_vec(v, 1, 0, 0); advance(P); return;
        case K_VERSION: set_float(v, P->version); advance(P); return;
        case K_RGB: case K_RGBF: case K_RGBT: case K_RGBFT: case K_COLOR: case K_COLOUR: {
            /* a colour in an expression is a 5-component vector (r g b
             * filter transmit), as POV-Ray's colour arithmetic has it */
            colour col = parse_colour(P, &at);
            memset(v, 0, sizeof *v);
            v->n = 5;
            for (i = 0; i < 5; i++)
                v->v[i] = col.c[i];
            return;
        }
        case K_Y: set_vec(v, 0, 1, 0); advance(P); return;
        case K_Z: set_vec(v, 0, 0, 1); advance(P); return;
        case K_IMAGE_WIDTH:
        case K_IMAGE_HEIGHT:
            /* predeclared in POV-Ray, so a #declare may replace them */
            s = sym_find(P, t->s, t->len);
            if (s >= 0 && P->sx[s].kind == V_NUM)
                *v = P->sx[s].num;
            else
                set_float(v, t->kw == K_IMAGE_WIDTH ? P->width : P->height);
            advance(P);
            return;
        case K_NONE: {
            tok name = *t;
            r = lookup(P, t->s, t->len);
            if (!r)
                fail(P, DOF_ERR_SYNTAX, at, "undeclared identifier %s", FOUND(t));
            if (r->kind == V_ARRAY) {
                advance(P);
                if (!is_punct(peek(P), '[')) {
                    r = lookup(P, name.s, name.len);
                    take_item(P, v, r, at, &name);
                    return;
                }
                r = index_ref(P, &name, at);
                if (r->kind == V_NONE)
                    fail(P, DOF_ERR_SCENE, at, "this element of array '%.*s' is not "
                         "initialised", (int)(name.len > 40 ? 40 : name.len), name.s);
                if (r->kind != V_NUM) {
                    take_item(P, v, r, at, &name);
                    return;
                }
                *v = r->num;
                return;
            }
            if (r->kind != V_NUM) {
                advance(P);
                take_item(P, v, r, at, &name);
                return;
            }
            *v = r->num;
            advance(P);
            return;
        }
        case K_OTHER:
            if (named_constant(t, &c)) {
                set_float(v, c);
                advance(P);
                return;
            }
            if (call_named_function(P, t, v, at))
                return;
            fail(P, DOF_ERR_UNSUPPORTED, at,
                 "unsupported keyword %s in an expression; expressions support "
                 "numbers, declared identifiers, x, y, z, pi, true, false, clock, "
                 "image_width, image_height, operators, parentheses, <vectors> and "
                 "the functions of docs/language.md", FOUND(t));
        default:
            break;
        }
    }
    fail(P, DOF_ERR_SYNTAX, at,
         "expected an expression (a number, identifier, <vector> or '('), found %s",
         FOUND(t));
}

/* V.x, V.y, V.z (also .u .v .t and the colour names): one component. */
static void parse_postfix(parser *P, dof_value *v)
{
    static const struct { const char *n; int i; } comp[] = {
        {"x", 0}, {"y", 1}, {"z", 2}, {"t", 3}, {"u", 0}, {"v", 1}, {"red", 0},
        {"green", 1}, {"blue", 2}, {"filter", 3}, {"transmit", 4},
    };
    parse_primary(P, v);
    for (;;) {
        const tok *t = peek(P);
        pos at = t->at;
        size_t i;
        if (!is_punct(t, '.'))
            return;
        if (v->n < 2)
            fail(P, DOF_ERR_SYNTAX, at, "'.' takes a component of a vector, not of a float");
        advance(P);
        t = peek(P);
        for (i = 0; i < sizeof comp / sizeof comp[0]; i++)
            if (tok_is(t, comp[i].n))
                break;
        if (i == sizeof comp / sizeof comp[0])
            fail(P, DOF_ERR_SYNTAX, t->at, "expected a component (x, y, z, t, u, v, red, "
                 "green, blue, filter or transmit) after '.'");
        if (comp[i].i >= v->n && !(comp[i].i == 2 && v->n == 2))
            fail(P, DOF_ERR_SYNTAX, t->at, "the vector has %d components: no .%s", v->n,
                 comp[i].n);
        set_float(v, comp[i].i < v->n ? v->v[comp[i].i] : 0.0);
        advance(P);
    }
}

static void parse_unary(parser *P, dof_value *v)
{
    char ops[DOF_MAX_NESTING];
    int n = 0, i, k;
    pos at = peek(P)->at;
    for (;;) {                  /* a loop, not recursion: "- - - 1" is flat */
        const tok *t = peek(P);
        int c = is_punct(t, '-') ? '-' : is_punct(t, '!') ? '!' : is_punct(t, '+') ? '+' : 0;
        if (!c)
            break;
        advance(P);
        if (c == '+')
            continue;
        if (c == '-' && n > 0 && ops[n - 1] == '-') {
            n--;                /* "- -" cancels */
            continue;
        }
        if (n == DOF_MAX_NESTING)
            fail(P, DOF_ERR_LIMIT, t->at, "more than %d unary operators in a row",
                 DOF_MAX_NESTING);
        ops[n++] = (char)c;
    }
    parse_postfix(P, v);
    if (n && v->n == 0)
        not_number(P, at);
    for (k = n - 1; k >= 0; k--) {
        if (ops[k] == '-') {
            for (i = 0; i < v->n; i++)
                v->v[i] = -v->v[i];
        } else {
            if (v->n != 1)
                fail(P, DOF_ERR_SYNTAX, at, "'!' needs a float, found a %d-component vector",
                     v->n);
            set_float(v, rd_true(v->v[0]) ? 0 : 1);
        }
    }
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

static int rel_op(parser *P, pos *at)
{
    const tok *t = peek(P);
    int op;
    *at = t->at;
    if (is_punct(t, '=')) op = '=';
    else if (is_punct(t, '<')) op = '<';
    else if (is_punct(t, '>') && !P->nogt) op = '>';
    else if (is_punct(t, '!')) op = '!';
    else return 0;
    advance(P);
    t = peek(P);
    if (op == '!') {
        if (!is_punct(t, '='))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected '=' after '!' (the operator is !=)");
        advance(P);
        return 'n';
    }
    if ((op == '<' || op == '>') && is_punct(t, '=')) {
        advance(P);
        return op == '<' ? 'l' : 'g';
    }
    return op;
}

static double as_float(parser *P, const dof_value *v, pos at, const char *what)
{
    if (v->n == 0)
        not_number(P, at);
    if (v->n != 1)
        fail(P, DOF_ERR_SYNTAX, at, "%s compares floats, found a %d-component vector", what,
             v->n);
    return v->v[0];
}

static void parse_relation(parser *P, dof_value *v)
{
    pos at0 = peek(P)->at;
    parse_sum(P, v);
    for (;;) {
        dof_value r;
        pos at;
        int op = rel_op(P, &at);
        double a, b, c;
        if (!op)
            return;
        a = as_float(P, v, at0, "a comparison");
        parse_sum(P, &r);
        b = as_float(P, &r, at, "a comparison");
        /* POV-Ray's: = and != within 1e-10, <= and >= allow 1e-10, < and >
         * are exact (1 = 1 + 0.9e-10 is 1, 1 + 1e-12 <= 1 is 1, 1 < 1 + 1e-12
         * is 1; checked with #debug) */
        switch (op) {
        case '=': c = fabs(a - b) < RD_EPSILON; break;
        case 'n': c = !(fabs(a - b) < RD_EPSILON); break;
        case '<': c = a < b; break;
        case 'l': c = a <= b + RD_EPSILON; break;
        case '>': c = a > b; break;
        default: c = a >= b - RD_EPSILON; break;
        }
        set_float(v, c);
    }
}

static void parse_logical(parser *P, dof_value *v)
{
    pos at0 = peek(P)->at;
    parse_relation(P, v);
    for (;;) {
        const tok *t = peek(P);
        dof_value r;
        pos at = t->at;
        int op;
        double a, b;
        if (!is_punct(t, '&') && !is_punct(t, '|'))
            return;
        op = t->c;
        advance(P);
        a = as_float(P, v, at0, op == '&' ? "'&'" : "'|'");
        parse_relation(P, &r);
        b = as_float(P, &r, at, op == '&' ? "'&'" : "'|'");
        set_float(v, op == '&' ? (rd_true(a) && rd_true(b)) : (rd_true(a) || rd_true(b)));
    }
}

/* C ? A : B (both branches are read; the one not chosen is discarded). */
static void parse_ternary(parser *P, dof_value *v)
{
    const tok *t;
    dof_value a, b;
    pos at = peek(P)->at;
    double c;
    FOUND_BUF;
    parse_logical(P, v);
    t = peek(P);
    if (!is_punct(t, '?'))
        return;
    c = as_float(P, v, at, "'?'");
    advance(P);
    parse_ternary(P, &a);
    t = peek(P);
    if (!is_punct(t, ':'))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected ':' in C ? A : B, found %s", FOUND(t));
    advance(P);
    parse_ternary(P, &b);
    if (a.n == 0 || b.n == 0)
        not_number(P, at);
    *v = rd_true(c) ? a : b;
}

void parse_expr(parser *P, dof_value *v)
{
    rval *slot = P->item_slot;
    const tok *t;
    P->item_slot = NULL;
    parse_ternary(P, v);
    P->item_slot = slot;
    t = peek(P);
    if (is_punct(t, '['))
        fail(P, DOF_ERR_SYNTAX, t->at, "'[' indexes an array, and this is not one");
}

/* A value of any kind for a macro argument, an array element or a
 * declaration: an item (texture, pigment, finish, object) through the
 * objects layer, an array, an identifier of any kind, or an expression. */
void parse_rvalue(parser *P, rval *out)
{
    const tok *t = peek(P);
    rval *slot;
    dof_value v;
    out->kind = V_NONE;
    out->p = NULL;
    if (t->type == T_IDENT && (t->kw != K_NONE && t->kw != K_X && t->kw != K_Y &&
                               t->kw != K_Z && t->kw != K_IMAGE_WIDTH &&
                               t->kw != K_IMAGE_HEIGHT) &&
        !(t->kw == K_OTHER && tok_is(t, "array")) && P->parse_item(P, out))
        return;
    if (tok_is(t, "array")) {
        parse_array(P, out);
        return;
    }
    slot = P->item_slot;
    P->item_slot = out;
    parse_ternary(P, &v);
    P->item_slot = slot;
    if (out->kind != V_NONE)
        return;
    out->kind = V_NUM;
    out->num = v;
}

/* A float argument: *at is where it starts. */
double float_arg(parser *P, const char *what, pos *at)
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
dof_vec3 vector_arg(parser *P, const char *what, pos *at)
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

/* One dimension of an array's initialiser, { E, E, ... } or nested. */
static void array_init(parser *P, rarray *a, int dim, size_t *off)
{
    const tok *t = peek(P);
    pos open = t->at;
    size_t i;
    FOUND_BUF;
    if (dim < 0 || dim >= 5 || dim >= a->ndim)
        return;
    if (!is_punct(t, '{'))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '{' for dimension %d of the array's "
             "initialiser, found %s", dim + 1, FOUND(t));
    nest_in(P, open);
    advance(P);
    for (i = 0; i < a->dims[dim]; i++) {
        if (i > 0) {
            t = peek(P);
            if (is_punct(t, '}'))
                fail(P, DOF_ERR_SCENE, t->at, "the array's initialiser has %lu elements in "
                     "dimension %d, the array %lu", (unsigned long)i, dim + 1,
                     (unsigned long)a->dims[dim]);
            if (!is_punct(t, ','))
                fail(P, DOF_ERR_SYNTAX, t->at, "expected ',' or '}' in the array's "
                     "initialiser, found %s", FOUND(t));
            advance(P);
        }
        if (dim + 1 < a->ndim)
            array_init(P, a, dim + 1, off);
        else
            parse_rvalue(P, &a->el[(*off)++]);
    }
    t = peek(P);
    if (is_punct(t, ','))           /* POV-Ray accepts a trailing comma */
        advance(P), t = peek(P);
    if (t->type == T_EOF)
        fail(P, DOF_ERR_SYNTAX, open, "unterminated array initialiser: no '}'");
    if (!is_punct(t, '}'))
        fail(P, DOF_ERR_SCENE, t->at, "the array's initialiser has more than the %lu "
             "elements of dimension %d", (unsigned long)a->dims[dim], dim + 1);
    advance(P);
    P->depth--;
}

/* array[N]...[M] [{ initialiser }] */
static void parse_array(parser *P, rval *out)
{
    const tok *t;
    rarray *a;
    size_t total = 1, i;
    pos at = peek(P)->at;
    char b[32];
    advance(P);
    a = xrealloc(P, NULL, sizeof *a);
    memset(a, 0, sizeof *a);
    out->kind = V_ARRAY;
    out->p = a;
    for (;;) {
        pos dat;
        double f;
        t = peek(P);
        if (!is_punct(t, '['))
            break;
        if (a->ndim == 5)
            fail(P, DOF_ERR_LIMIT, t->at, "an array has at most 5 dimensions");
        nest_in(P, t->at);
        advance(P);
        f = float_arg(P, "an array's size", &dat);
        if (!(f >= 1 && f == floor(f) && f <= RD_MAX_ARRAY))
            fail(P, DOF_ERR_SCENE, dat, "an array's size must be a whole number from 1 to "
                 "%ld, got %s", RD_MAX_ARRAY, num_str(f, b, sizeof b));
        t = peek(P);
        if (!is_punct(t, ']'))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected ']' after the array's size");
        advance(P);
        P->depth--;
        a->dims[a->ndim++] = (size_t)f;
        total *= (size_t)f;
        if (total > (size_t)RD_MAX_ARRAY)
            fail(P, DOF_ERR_LIMIT, dat, "an array has at most %ld elements", RD_MAX_ARRAY);
    }
    if (a->ndim == 0)
        fail(P, DOF_ERR_SYNTAX, at, "expected '[' and a size after array");
    a->el = xrealloc(P, NULL, total * sizeof *a->el);
    for (i = 0; i < total; i++) {
        a->el[i].kind = V_NONE;
        a->el[i].p = NULL;
    }
    a->n = total;
    if (is_punct(peek(P), '{')) {
        size_t off = 0;
        array_init(P, a, 0, &off);
    }
}

/* #declare NAME = VALUE  or  #local NAME = VALUE, after the token layer has
 * read the directive at `at`; NAME[I]... = VALUE sets an array element.
 * A float or vector takes the ';' POV-Ray 3.7 requires; after an item
 * (texture, object, array) a ';' is optional. */
void read_declare(parser *P, pos at, int local)
{
    const char *dname = local ? "#local" : "#declare";
    tok name;
    const tok *t;
    struct wslot *w;
    long off = -1;
    FOUND_BUF;
    lex_raw(P, &name);
    if (name.type != T_IDENT)
        fail(P, DOF_ERR_SYNTAX, name.at,
             "expected an identifier after %s, found %s", dname, FOUND(&name));
    if (name.kw != K_NONE && name.kw != K_IMAGE_WIDTH && name.kw != K_IMAGE_HEIGHT)
        fail(P, DOF_ERR_SYNTAX, name.at,
             "cannot %s %s: it is a POV-Ray reserved word", dname, FOUND(&name));
    w = work_push(P, at);
    w->name = xstrndup(P, name.s, name.len);
    t = peek(P);
    if (is_punct(t, '[')) {
        rval *e = index_ref(P, &name, name.at);
        off = (long)(e - ((rarray *)lookup(P, name.s, name.len)->p)->el);
        t = peek(P);
    }
    if (!is_punct(t, '='))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '=' after '%s %s', found %s", dname,
             w->name, FOUND(t));
    advance(P);
    t = peek(P);
    if (t->type == T_STR)
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "string declarations are not supported; %s takes a float, vector, texture, "
             "pigment, finish, object or array", dname);
    parse_rvalue(P, &w->v);
    if (w->v.kind == V_NUM) {
        t = peek(P);
        if (!is_punct(t, ';'))
            fail(P, DOF_ERR_SYNTAX, t->at,
                 "expected ';' after the value of '%s %s' (POV-Ray 3.7 requires "
                 "it), found %s", dname, w->name, FOUND(t));
        advance(P);
    } else if (P->has_la) {
        if (is_punct(&P->la, ';'))
            advance(P);
    } else {
        P->semi_ok = 1;
    }
    if (off >= 0) {
        rval *r = lookup(P, name.s, name.len);
        rarray *a;
        if (!r || r->kind != V_ARRAY || (long)((rarray *)r->p)->n <= off)
            fail(P, DOF_ERR_SCENE, name.at, "'%s' is no longer the array it was", w->name);
        a = r->p;
        rval_free(&a->el[off]);
        a->el[off] = w->v;
        w->v.kind = V_NONE;
        w->v.p = NULL;
    } else {
        bind(P, w->name, strlen(w->name), &w->v, local);
    }
    work_pop(P);
}

/* ( F ) of #if, #while, #case...: the ')' ends it, nothing after it is
 * read (the lexer goes on from there, or skips).  what == NULL: a float
 * argument of #for or #range. */
double cond_float(parser *P, const char *what, pos *at)
{
    const tok *t;
    pos open;
    double v;
    int save = P->nogt;
    FOUND_BUF;
    if (!what)
        return float_arg(P, "the directive", at);
    if (P->has_la) {
        t = peek(P);
        if (!is_punct(t, '('))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected '(' after %s, found %s", what,
                 FOUND(t));
        open = t->at;
        advance(P);
    } else {
        /* the '(' is read raw, as POV-Ray requires it right after the
         * directive: a directive there (#while #declare ...) would be
         * carried out first, and a #while's #end would read the condition,
         * and so the directive, again, one level deeper each time */
        tok r;
        lex_raw(P, &r);
        if (!is_punct(&r, '('))
            fail(P, DOF_ERR_SYNTAX, r.at, "expected '(' after %s, found %s", what,
                 FOUND(&r));
        open = r.at;
    }
    nest_in(P, open);
    P->nogt = 0;
    v = float_arg(P, what, at);
    P->nogt = save;
    t = peek(P);
    if (t->type == T_EOF)
        fail(P, DOF_ERR_SYNTAX, open, "unterminated '(' after %s", what);
    if (!is_punct(t, ')'))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected ')' after the condition of %s, found %s",
             what, FOUND(t));
    advance(P);
    P->depth--;
    return v;
}
