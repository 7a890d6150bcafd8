/* The reader's expressions: floats and vectors of 2 to 5 components with
 * POV-Ray's operators (? :, & |, comparisons, + - * /, unary - + !),
 * functions, array elements and vector components; POV-Ray's colour forms;
 * and #declare / #local, which bind a value to a name.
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

static void set_vec(dof_value *v, double a, double b, double c)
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

static void need_float(parser *P, const dof_value *v, pos at, const char *fn, int arg)
{
    if (v->n != 1)
        fail(P, DOF_ERR_SYNTAX, at, "%s expects a float as argument %d, found a "
             "%d-component vector", fn, arg, v->n);
}

static void need_vector(parser *P, const dof_value *v, pos at, const char *fn, int arg)
{
    if (v->n < 2 || v->n > 3)
        fail(P, DOF_ERR_SYNTAX, at, "%s expects a vector as argument %d, found %s", fn, arg,
             v->n == 1 ? "a float" : "a colour vector");
}

static void vec3_of(const dof_value *v, double o[3])
{
    o[0] = v->v[0];
    o[1] = v->v[1];
    o[2] = v->n > 2 ? v->v[2] : 0;
}

/* The functions of docs/language.md: name, arguments (-1: 2 or more) and
 * what they take (f floats, v vectors). */
static const struct fn { const char *name; int nargs; char args[3]; } functions[] = {
    {"abs", 1, "f"}, {"acos", 1, "f"}, {"asin", 1, "f"}, {"atan", 1, "f"},
    {"atan2", 2, "ff"}, {"ceil", 1, "f"}, {"cos", 1, "f"}, {"degrees", 1, "f"},
    {"dimension_size", 2, "af"}, {"div", 2, "ff"}, {"exp", 1, "f"}, {"floor", 1, "f"},
    {"int", 1, "f"}, {"ln", 1, "f"}, {"log", 1, "f"}, {"max", -1, "f"},
    {"min", -1, "f"}, {"mod", 2, "ff"}, {"pow", 2, "ff"}, {"radians", 1, "f"},
    {"sin", 1, "f"}, {"sqr", 1, "f"}, {"sqrt", 1, "f"}, {"tan", 1, "f"},
    {"vcross", 2, "vv"}, {"vdot", 2, "vv"}, {"vlength", 1, "v"},
    {"vnormalize", 1, "v"},
};

static void call_function(parser *P, const struct fn *f, dof_value *v, pos at)
{
    dof_value a[16];
    pos aat[16];
    int n = 0, i;
    const tok *t;
    double r = 0, x, y;
    char b[32];
    int save = P->nogt;
    advance(P);
    t = peek(P);
    if (!is_punct(t, '('))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '(' after %s", f->name);
    nest_in(P, t->at);
    advance(P);
    P->nogt = 0;
    if (f->args[0] == 'a') {
        /* dimension_size(ARRAY, DIM) */
        rval *ar;
        t = peek(P);
        if (t->type != T_IDENT || !(ar = lookup(P, t->s, t->len)) || ar->kind != V_ARRAY)
            fail(P, DOF_ERR_SYNTAX, t->at, "dimension_size expects an array identifier");
        n = ((rarray *)ar->p)->ndim;
        {
            /* a copy: the dimension's expression may declare things */
            size_t dims[5];
            memcpy(dims, ((rarray *)ar->p)->dims, sizeof dims);
            advance(P);
            t = peek(P);
            if (!is_punct(t, ','))
                fail(P, DOF_ERR_SYNTAX, t->at, "expected ',' after dimension_size's array");
            advance(P);
            x = float_arg(P, "dimension_size's dimension", &aat[0]);
            /* POV-Ray gives 0 for a dimension the array does not have */
            r = x >= 1 && x < n + 1 ? (double)dims[(int)x - 1] : 0;
        }
        t = peek(P);
        if (!is_punct(t, ')'))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected ')' after dimension_size's arguments");
        advance(P);
        P->depth--;
        P->nogt = save;
        set_float(v, r);
        return;
    }
    for (;;) {
        if (n == 16)
            fail(P, DOF_ERR_LIMIT, peek(P)->at, "%s takes at most 16 arguments here",
                 f->name);
        aat[n] = peek(P)->at;
        parse_expr(P, &a[n]);
        n++;
        t = peek(P);
        if (is_punct(t, ')'))
            break;
        if (!is_punct(t, ','))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected ',' or ')' in the arguments of %s",
                 f->name);
        advance(P);
    }
    advance(P);
    P->depth--;
    P->nogt = save;
    if (f->nargs >= 0 ? n != f->nargs : n < 2)
        fail(P, DOF_ERR_SYNTAX, at, "%s takes %s%d argument%s, got %d", f->name,
             f->nargs < 0 ? "at least " : "", f->nargs < 0 ? 2 : f->nargs,
             f->nargs == 1 ? "" : "s", n);
    for (i = 0; i < n; i++) {
        if (f->args[f->nargs < 0 ? 0 : i] == 'v')
            need_vector(P, &a[i], aat[i], f->name, i + 1);
        else
            need_float(P, &a[i], aat[i], f->name, i + 1);
    }
    x = a[0].v[0];
    y = n > 1 ? a[1].v[0] : 0;
    if (f->args[0] == 'v') {
        double p[3], q[3] = {0, 0, 0};
        vec3_of(&a[0], p);
        if (n > 1)
            vec3_of(&a[1], q);
        if (!strcmp(f->name, "vlength"))
            r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        else if (!strcmp(f->name, "vdot"))
            r = p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
        else if (!strcmp(f->name, "vcross")) {
            set_vec(v, p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                    p[0] * q[1] - p[1] * q[0]);
        } else {
            double l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            /* POV-Ray warns and gives <0,0,0> for a zero vector */
            if (l > 0)
                set_vec(v, p[0] / l, p[1] / l, p[2] / l);
            else
                set_vec(v, 0, 0, 0);
        }
        if (strcmp(f->name, "vlength") && strcmp(f->name, "vdot")) {
            for (i = 0; i < 3; i++)
                if (!isfinite(v->v[i]))
                    fail(P, DOF_ERR_SCENE, at, "%s is not finite", f->name);
            return;
        }
    } else if (!strcmp(f->name, "abs")) r = fabs(x);
    else if (!strcmp(f->name, "acos") || !strcmp(f->name, "asin")) {
        if (!(x >= -1 && x <= 1))
            fail(P, DOF_ERR_SCENE, aat[0], "%s needs a value from -1 to 1, got %s", f->name,
                 num_str(x, b, sizeof b));
        r = f->name[1] == 'c' ? acos(x) : asin(x);
    } else if (!strcmp(f->name, "atan")) r = atan(x);
    else if (!strcmp(f->name, "atan2")) r = atan2(x, y);
    else if (!strcmp(f->name, "ceil")) r = ceil(x);
    else if (!strcmp(f->name, "cos")) r = cos(x);
    else if (!strcmp(f->name, "degrees")) r = x * (180 / PI);
    else if (!strcmp(f->name, "div") || !strcmp(f->name, "mod")) {
        if (y == 0)
            fail(P, DOF_ERR_SCENE, aat[1], "%s by zero", f->name);
        /* POV-Ray: div truncates toward 0, mod is fmod (mod(-7, 3) = -1) */
        r = f->name[0] == 'd' ? trunc(x / y) : fmod(x, y);
    } else if (!strcmp(f->name, "exp")) r = exp(x);
    else if (!strcmp(f->name, "floor")) r = floor(x);
    else if (!strcmp(f->name, "int")) r = trunc(x);
    else if (!strcmp(f->name, "ln") || !strcmp(f->name, "log")) {
        if (!(x > 0))
            fail(P, DOF_ERR_SCENE, aat[0], "%s needs a value greater than 0, got %s",
                 f->name, num_str(x, b, sizeof b));
        /* POV-Ray's log is base 10, ln the natural logarithm */
        r = f->name[1] == 'n' ? log(x) : log10(x);
    } else if (!strcmp(f->name, "max") || !strcmp(f->name, "min")) {
        r = x;
        for (i = 1; i < n; i++)
            r = f->name[1] == 'a' ? (a[i].v[0] > r ? a[i].v[0] : r)
                                  : (a[i].v[0] < r ? a[i].v[0] : r);
    } else if (!strcmp(f->name, "pow")) {
        if (x == 0 && y < 0)
            fail(P, DOF_ERR_SCENE, at, "pow(0, %s) divides by zero", num_str(y, b, sizeof b));
        if (x < 0 && y != floor(y))
            fail(P, DOF_ERR_SCENE, at, "pow of a negative number to a fractional power");
        r = pow(x, y);
    } else if (!strcmp(f->name, "radians")) r = x * (PI / 180);
    else if (!strcmp(f->name, "sin")) r = sin(x);
    else if (!strcmp(f->name, "sqr")) r = x * x;
    else if (!strcmp(f->name, "sqrt")) {
        if (!(x >= 0))
            fail(P, DOF_ERR_SCENE, aat[0], "sqrt needs a value of at least 0, got %s",
                 num_str(x, b, sizeof b));
        r = sqrt(x);
    } else r = tan(x);
    if (!isfinite(r))
        fail(P, DOF_ERR_SCENE, at, "%s is not finite (it overflows)", f->name);
    set_float(v, r);
}

/* The constants POV-Ray predeclares (clock is 0: one frame). */
static int constant(const tok *t, double *out)
{
    static const struct { const char *name; double v; } k[] = {
        {"pi", PI}, {"clock", 0}, {"true", 1}, {"yes", 1}, {"on", 1},
        {"false", 0}, {"no", 0}, {"off", 0},
    };
    size_t i;
    for (i = 0; i < sizeof k / sizeof k[0]; i++)
        if (tok_is(t, k[i].name)) {
            *out = k[i].v;
            return 1;
        }
    return 0;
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
            if (constant(t, &c)) {
                set_float(v, c);
                advance(P);
                return;
            }
            for (i = 0; i < sizeof functions / sizeof functions[0]; i++)
                if (tok_is(t, functions[i].name)) {
                    call_function(P, &functions[i], v, at);
                    return;
                }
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

int is_colour_kw(const tok *t)
{
    return t->type == T_IDENT && (t->kw == K_RGB || t->kw == K_RGBF || t->kw == K_RGBT ||
                                  t->kw == K_RGBFT || t->kw == K_COLOR || t->kw == K_COLOUR);
}

/* The component a colour item sets: red green blue filter transmit (0-4),
 * or -1. */
static int colour_item(const tok *t)
{
    static const char *const names[] = {"red", "green", "blue", "filter", "transmit"};
    int i;
    if (t->type != T_IDENT || t->kw != K_OTHER)
        return -1;
    for (i = 0; i < 5; i++)
        if (tok_is(t, names[i]))
            return i;
    return -1;
}

/* Whether a keyword outside the subset starts an expression (a function or
 * a constant: color max(A, B), rgb pi / 4). */
static int starts_expression(const tok *t)
{
    double c;
    size_t i;
    if (constant(t, &c))
        return 1;
    for (i = 0; i < sizeof functions / sizeof functions[0]; i++)
        if (tok_is(t, functions[i].name))
            return 1;
    return 0;
}

/* One of rgb rgbf rgbt rgbft E: sets the components the keyword names.  A
 * float fills them all; a vector must have exactly as many components or
 * fewer (POV-Ray pads with 0, and warns about more). */
static void colour_keyword(parser *P, int kw, colour *col)
{
    static const struct { int kw, n; const char *name; int slot[4]; } forms[] = {
        {K_RGB, 3, "rgb", {0, 1, 2, -1}}, {K_RGBF, 4, "rgbf", {0, 1, 2, 3}},
        {K_RGBT, 4, "rgbt", {0, 1, 2, 4}}, {K_RGBFT, 5, "rgbft", {0, 1, 2, 3}},
    };
    dof_value v;
    pos eat = peek(P)->at;
    int f = 0, i;
    while (forms[f].kw != kw)
        f++;
    parse_expr(P, &v);
    if (v.n == 0)
        fail(P, DOF_ERR_SYNTAX, eat, "%s needs a float or vector", forms[f].name);
    if (v.n > forms[f].n)
        fail(P, DOF_ERR_UNSUPPORTED, eat,
             "%s takes %d components, found %d (POV-Ray ignores the rest with a "
             "warning)%s", forms[f].name, forms[f].n, v.n,
             kw == K_RGB ? "; write rgbf <r, g, b, f> for a filter" : "");
    memset(col, 0, sizeof *col);
    for (i = 0; i < forms[f].n; i++) {
        int k = i < 4 ? forms[f].slot[i] : 4;
        col->c[k] = v.n == 1 ? v.v[0] : i < v.n ? v.v[i] : 0.0;
    }
}

/* A colour as POV-Ray 3.7 reads one: a sequence of items, each changing the
 * colour so far -- rgb / rgbf / rgbt / rgbft E (all the components the
 * keyword names, the others 0), red / green / blue / filter / transmit F
 * (one component), and after color / colour a colour expression first
 * (color White * 0.8, color C filter 0.5; a float fills all five
 * channels, a 3-vector leaves filter and transmit 0).  The next token is
 * one of the colour keywords. */
colour parse_colour(parser *P, pos *at)
{
    const tok *t = peek(P);
    colour col;
    int first = 1, i, k;
    memset(&col, 0, sizeof col);
    *at = t->at;
    if (t->kw == K_COLOR || t->kw == K_COLOUR) {
        advance(P);
        t = peek(P);
        if (!is_colour_kw(t) && colour_item(t) < 0) {
            dof_value v;
            pos eat = t->at;
            FOUND_BUF;
            if (t->type == T_IDENT && t->kw == K_OTHER && !starts_expression(t))
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "unsupported keyword %s in a colour; write color rgb <r, g, b>, "
                     "color red R green G blue B or color NAME", FOUND(t));
            if (t->type == T_IDENT && t->kw == K_NONE && !lookup(P, t->s, t->len))
                fail(P, DOF_ERR_SYNTAX, t->at, "undeclared identifier %s in a colour (a "
                     "colour name from colors.inc needs #include \"colors.inc\")",
                     FOUND(t));
            parse_expr(P, &v);
            if (v.n == 0)
                fail(P, DOF_ERR_SYNTAX, eat, "expected a colour after color, found a "
                     "texture, object or array");
            for (i = 0; i < 5; i++)
                col.c[i] = v.n == 1 ? v.v[0] : i < v.n ? v.v[i] : 0.0;
            first = 0;
        }
    }
    for (;;) {
        t = peek(P);
        if (t->type == T_IDENT && (t->kw == K_RGB || t->kw == K_RGBF || t->kw == K_RGBT ||
                                   t->kw == K_RGBFT)) {
            colour c;
            int kw = t->kw;
            advance(P);
            colour_keyword(P, kw, &c);
            col = c;
        } else if ((k = colour_item(t)) >= 0) {
            pos fat;
            char what[16];
            snprintf(what, sizeof what, "%.*s", (int)t->len, t->s);
            advance(P);
            col.c[k] = float_arg(P, what, &fat);
        } else {
            if (first)
                fail(P, DOF_ERR_SYNTAX, t->at, "expected a colour after color");
            return col;
        }
        first = 0;
    }
}

dof_rgb rgb_of(const colour *c)
{
    dof_rgb r;
    r.r = c->c[0];
    r.g = c->c[1];
    r.b = c->c[2];
    return r;
}

/* Colours and finish values are at most DOF_MAX_RADIANCE_FACTOR (1e30): a
 * shading term multiplies a handful of them, so with that cap no product
 * can overflow a double (the tracer also saturates what a ray returns). */
void check_rgb(parser *P, dof_rgb c, const char *what, pos at)
{
    char a[32], b[32], d[32];
    if (!(c.r >= 0 && c.g >= 0 && c.b >= 0))
        fail(P, DOF_ERR_SCENE, at, "%s must not be negative, got <%s, %s, %s>", what,
             num_str(c.r, a, sizeof a), num_str(c.g, b, sizeof b),
             num_str(c.b, d, sizeof d));
    if (!(c.r <= DOF_MAX_RADIANCE_FACTOR && c.g <= DOF_MAX_RADIANCE_FACTOR &&
          c.b <= DOF_MAX_RADIANCE_FACTOR))
        fail(P, DOF_ERR_LIMIT, at, "%s must be at most 1e30 (DOF_MAX_RADIANCE_FACTOR), got <%s, %s, %s>",
             what, num_str(c.r, a, sizeof a), num_str(c.g, b, sizeof b),
             num_str(c.b, d, sizeof d));
}

/* A colour (pigment, background, light_source): a colour keyword form, or
 * a colour expression without one, as POV-Ray takes it (pigment { Red },
 * pigment { White * 0.5 }, light_source { P, Gray50 }); a float fills all
 * five channels, a vector gives the components it has. */
colour colour_arg(parser *P, const char *what, pos *at)
{
    const tok *t = peek(P);
    colour col;
    dof_value v;
    int i;
    FOUND_BUF;
    if (is_colour_kw(t) || colour_item(t) >= 0)
        return parse_colour(P, at);
    if (t->type == T_IDENT && t->kw == K_OTHER && !starts_expression(t))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "unsupported keyword %s in %s; a colour is rgb, rgbf, rgbt, rgbft, color "
             "or colour followed by an expression, or a declared colour", FOUND(t), what);
    if (t->type == T_IDENT && t->kw == K_NONE && !lookup(P, t->s, t->len))
        fail(P, DOF_ERR_SYNTAX, t->at, "undeclared identifier %s in %s (a colour name "
             "from colors.inc needs #include \"colors.inc\")", FOUND(t), what);
    if (!(t->type == T_NUM || t->type == T_IDENT || is_punct(t, '<') ||
          is_punct(t, '(') || is_punct(t, '-') || is_punct(t, '+')))
        fail(P, DOF_ERR_SYNTAX, t->at,
             "expected a colour (rgb, rgbf, color, colour or a declared colour) in %s, "
             "found %s", what, FOUND(t));
    *at = t->at;
    parse_expr(P, &v);
    if (v.n == 0)
        fail(P, DOF_ERR_SYNTAX, *at, "expected a colour in %s, found a texture, object "
             "or array", what);
    for (i = 0; i < 5; i++)
        col.c[i] = v.n == 1 ? v.v[0] : i < v.n ? v.v[i] : 0.0;
    /* filter and transmit of a bare colour: more items may follow
     * (pigment { Red filter 0.5 }) */
    t = peek(P);
    if (colour_item(t) >= 0 || is_colour_kw(t)) {
        for (;;) {
            int k;
            t = peek(P);
            if (is_colour_kw(t) && t->kw != K_COLOR && t->kw != K_COLOUR) {
                pos a2;
                col = parse_colour(P, &a2);
                continue;
            }
            if ((k = colour_item(t)) < 0)
                break;
            {
                pos fat;
                char w[16];
                snprintf(w, sizeof w, "%.*s", (int)t->len, t->s);
                advance(P);
                col.c[k] = float_arg(P, w, &fat);
            }
        }
    }
    return col;
}

/* F | COLOUR (finish items, ambient_light): a float is grey. */
dof_rgb colour_or_float(parser *P, const char *what, pos *at)
{
    const tok *t = peek(P);
    dof_value v;
    dof_rgb r;
    if (is_colour_kw(t)) {
        colour c = parse_colour(P, at);
        return rgb_of(&c);
    }
    *at = t->at;
    parse_expr(P, &v);
    if (v.n != 1)
        fail(P, DOF_ERR_UNSUPPORTED, *at,
             "a vector for %s needs a colour keyword here: write rgb <r, g, b>", what);
    r.r = r.g = r.b = v.v[0];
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
