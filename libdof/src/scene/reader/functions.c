/* The reader's functions and constants: the functions of
 * docs/language.md (abs ... vnormalize) with their arguments' checks, the
 * constants POV-Ray predeclares, and whether a keyword starts an
 * expression. */
#include "reader.h"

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
int named_constant(const tok *t, double *out)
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

/* Function call t (a keyword outside the subset) into v when t names a
 * function: 1; else 0, with nothing read. */
int call_named_function(parser *P, const tok *t, dof_value *v, pos at)
{
    size_t i;
    for (i = 0; i < sizeof functions / sizeof functions[0]; i++)
        if (tok_is(t, functions[i].name)) {
            call_function(P, &functions[i], v, at);
            return 1;
        }
    return 0;
}

/* Whether a keyword outside the subset starts an expression (a function or
 * a constant: color max(A, B), rgb pi / 4). */
int starts_expression(const tok *t)
{
    double c;
    size_t i;
    if (named_constant(t, &c))
        return 1;
    for (i = 0; i < sizeof functions / sizeof functions[0]; i++)
        if (tok_is(t, functions[i].name))
            return 1;
    return 0;
}
