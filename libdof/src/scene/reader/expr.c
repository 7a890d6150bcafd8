/* The reader's expressions: floats and vectors of 2 to 5 components with
 * + - * / and unary minus, POV-Ray's colour forms, and #declare, which
 * binds an expression to a name. */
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

static void binop(parser *P, dof_value *a, const dof_value *b, int op, pos at)
{
    double x[5], y[5];
    int n = a->n > b->n ? a->n : b->n, i;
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
        nest_in(P, at);
        advance(P);
        parse_expr(P, v);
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
        switch (t->kw) {
        case K_X: set_vec(v, 1, 0, 0); advance(P); return;
        case K_Y: set_vec(v, 0, 1, 0); advance(P); return;
        case K_Z: set_vec(v, 0, 0, 1); advance(P); return;
        case K_IMAGE_WIDTH:
        case K_IMAGE_HEIGHT:
            /* predeclared in POV-Ray, so a #declare may replace them */
            s = sym_find(P, t->s, t->len);
            if (s >= 0)
                *v = P->syms[s].value;
            else
                set_float(v, t->kw == K_IMAGE_WIDTH ? P->width : P->height);
            advance(P);
            return;
        case K_NONE:
            s = sym_find(P, t->s, t->len);
            if (s < 0)
                fail(P, DOF_ERR_SYNTAX, at, "undeclared identifier %s", FOUND(t));
            *v = P->syms[s].value;
            advance(P);
            return;
        case K_OTHER:
            fail(P, DOF_ERR_UNSUPPORTED, at,
                 "unsupported keyword %s in an expression; expressions support "
                 "numbers, declared identifiers, x, y, z, image_width, "
                 "image_height, + - * /, parentheses and <vectors>", FOUND(t));
        default:
            break;
        }
    }
    fail(P, DOF_ERR_SYNTAX, at,
         "expected an expression (a number, identifier, <vector> or '('), found %s",
         FOUND(t));
}

static void parse_unary(parser *P, dof_value *v)
{
    int neg = 0, i;
    for (;;) {                  /* a loop, not recursion: "- - - 1" is flat */
        const tok *t = peek(P);
        if (is_punct(t, '-'))
            neg = !neg;
        else if (!is_punct(t, '+'))
            break;
        advance(P);
    }
    parse_primary(P, v);
    if (neg)
        for (i = 0; i < v->n; i++)
            v->v[i] = -v->v[i];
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

void parse_expr(parser *P, dof_value *v)
{
    const tok *t;
    parse_sum(P, v);
    t = peek(P);
    if (is_punct(t, '.'))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "the '.' operator (components such as V.x) is not supported");
    if (t->type == T_PUNCT && strchr("?:&|!=[", t->c))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "operator '%c' is not supported; expressions support + - * / and "
             "parentheses", t->c);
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
    return t->type == T_IDENT && (t->kw == K_RGB || t->kw == K_RGBF ||
                                  t->kw == K_COLOR || t->kw == K_COLOUR);
}

/* rgb E | rgbf E | color rgb E | color rgbf E | color E (the next token is
 * one of the colour keywords). */
colour parse_colour(parser *P, pos *at)
{
    const tok *t = peek(P);
    int kw = t->kw, i;
    colour col;
    dof_value v;
    pos eat;
    FOUND_BUF;
    *at = t->at;
    advance(P);
    if (kw == K_COLOR || kw == K_COLOUR) {
        t = peek(P);
        if (t->type == T_IDENT && (t->kw == K_RGB || t->kw == K_RGBF)) {
            kw = t->kw;
            advance(P);
        } else if (t->type == T_IDENT && t->kw == K_OTHER) {
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "unsupported keyword %s in a colour; write color rgb <r, g, b> "
                 "or color rgbf <r, g, b, f>", FOUND(t));
        }
    }
    eat = peek(P)->at;
    parse_expr(P, &v);
    memset(&col, 0, sizeof col);
    if (kw == K_RGB) {
        if (v.n > 3)
            fail(P, DOF_ERR_UNSUPPORTED, eat,
                 "rgb takes 3 components, found %d (POV-Ray ignores the rest with "
                 "a warning); write rgbf <r, g, b, f> for a filter", v.n);
        for (i = 0; i < 3; i++)
            col.c[i] = v.n == 1 ? v.v[0] : v.v[i];
    } else if (kw == K_RGBF) {
        if (v.n > 4)
            fail(P, DOF_ERR_UNSUPPORTED, eat,
                 "rgbf takes 4 components, found %d (POV-Ray ignores the rest with "
                 "a warning)", v.n);
        for (i = 0; i < 4; i++)
            col.c[i] = v.n == 1 ? v.v[0] : v.v[i];
    } else {
        /* a bare colour expression: a float fills all five channels */
        for (i = 0; i < 5; i++)
            col.c[i] = v.n == 1 ? v.v[0] : v.v[i];
    }
    return col;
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

/* A colour keyword form, required (pigment, background, light_source). */
colour colour_arg(parser *P, const char *what, pos *at)
{
    const tok *t = peek(P);
    FOUND_BUF;
    if (is_colour_kw(t))
        return parse_colour(P, at);
    if (t->type == T_IDENT && t->kw == K_OTHER)
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "unsupported keyword %s in %s; a colour is rgb, rgbf, color or colour "
             "followed by an expression", FOUND(t), what);
    if (t->type == T_IDENT && t->kw == K_NONE && sym_find(P, t->s, t->len) < 0)
        fail(P, DOF_ERR_SYNTAX, t->at, "undeclared identifier %s in %s", FOUND(t), what);
    if (t->type == T_NUM || (t->type == T_IDENT && t->kw == K_NONE) || is_punct(t, '<') ||
        is_punct(t, '(') || is_punct(t, '-') || is_punct(t, '+'))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "a colour without a keyword is not supported in %s (found %s); "
             "write rgb <r, g, b>", what, FOUND(t));
    fail(P, DOF_ERR_SYNTAX, t->at,
         "expected a colour (rgb, rgbf, color or colour) in %s, found %s", what, FOUND(t));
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

/* #declare NAME = EXPR; after the token layer has read "#declare" at `at`:
 * floats and vectors only, and the ';' POV-Ray 3.7 requires. */
void read_declare(parser *P, pos at)
{
    tok name, eq;
    const tok *t;
    dof_value v;
    FOUND_BUF;
    if (P->in_directive)
        fail(P, DOF_ERR_UNSUPPORTED, at,
             "a #declare inside another #declare or #default is not supported");
    lex_raw(P, &name);
    if (name.type != T_IDENT)
        fail(P, DOF_ERR_SYNTAX, name.at,
             "expected an identifier after #declare, found %s", FOUND(&name));
    if (name.kw != K_NONE && name.kw != K_IMAGE_WIDTH && name.kw != K_IMAGE_HEIGHT)
        fail(P, DOF_ERR_SYNTAX, name.at,
             "cannot #declare %s: it is a POV-Ray reserved word", FOUND(&name));
    set_owned(P, &P->pending, name.s, name.len);
    lex_raw(P, &eq);
    if (!is_punct(&eq, '='))
        fail(P, DOF_ERR_SYNTAX, eq.at, "expected '=' after '#declare %s', found %s",
             P->pending, FOUND(&eq));
    P->in_directive = 1;
    t = peek(P);
    if (t->type == T_STR)
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "string declarations are not supported; #declare takes a float or "
             "vector expression");
    if (t->type == T_IDENT) {
        switch (t->kw) {
        case K_RGB: case K_RGBF: case K_COLOR: case K_COLOUR:
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "colour declarations are not supported; declare a vector "
                 "(#declare %s = <r, g, b>;) and write rgb %s", P->pending, P->pending);
        case K_SPHERE: case K_BOX: case K_PLANE: case K_LIGHT_SOURCE:
        case K_PIGMENT: case K_FINISH: case K_INTERIOR: case K_BACKGROUND:
        case K_GLOBAL_SETTINGS:
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "declaring %s is not supported; #declare takes a float or "
                 "vector expression", FOUND(t));
        default:
            break;
        }
    }
    parse_expr(P, &v);
    t = peek(P);
    if (!is_punct(t, ';'))
        fail(P, DOF_ERR_SYNTAX, t->at,
             "expected ';' after the value of '#declare %s' (POV-Ray 3.7 requires "
             "it), found %s", P->pending, FOUND(t));
    advance(P);
    P->in_directive = 0;
    sym_set(P, P->pending, strlen(P->pending), &v);
}

