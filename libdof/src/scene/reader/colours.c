/* The reader's colours: POV-Ray's colour forms (rgb, rgbf, rgbt, rgbft,
 * color / colour, the red ... transmit items changing one component, and
 * declared colours combined like vectors), a colour's RGB and its check,
 * and a colour or a float where POV-Ray takes either. */
#include "reader.h"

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
