/* The reader's textures: finish, pigment, texture (a pigment and a
 * finish, or a declared texture) and interior, with their items and
 * defaults (#default { finish } is objects.c's). */
#include "reader.h"

void parse_finish(parser *P, dof_finish *f)
{
    static const char items[] = "ambient, emission, diffuse, reflection";
    pos open = open_block(P, "finish"), at;
    const tok *t0 = peek(P);
    FOUND_BUF;
    if (t0->type == T_IDENT && t0->kw == K_NONE) {
        /* finish { F ... }: a declared finish, then changes to it */
        tok name = *t0;
        rval *r = named_value(P);
        if (r && r->kind == V_FINISH)
            *f = ((rtex *)r->p)->finish;
        else if (r)
            fail(P, DOF_ERR_SYNTAX, name.at, "%s is %s, not a finish", FOUND(&name),
                 kind_name(r->kind));
    }
    while (!close_block(P, "finish", open)) {
        const tok *t = peek(P);
        int kw = t->type == T_IDENT ? t->kw : -1;
        if (kw == K_AMBIENT || kw == K_EMISSION || kw == K_REFLECTION) {
            const char *name = kw == K_AMBIENT ? "ambient" : kw == K_EMISSION
                               ? "emission" : "reflection";
            char what[48];
            dof_rgb c;
            advance(P);
            t = peek(P);
            if (kw == K_REFLECTION && is_punct(t, '{'))
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "reflection { ... } blocks are not supported; write reflection "
                     "F or reflection rgb <r, g, b>");
            snprintf(what, sizeof what, "the finish's %s", name);
            c = colour_or_float(P, what, &at);
            check_rgb(P, c, what, at);
            t = peek(P);
            if (is_punct(t, ','))
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "%s with a second value (%s MIN, MAX) is not supported", name, name);
            if (kw == K_AMBIENT)
                f->ambient = c;
            else if (kw == K_EMISSION)
                f->emission = c;
            else
                f->reflection = c;
        } else if (kw == K_DIFFUSE) {
            double d;
            char b[32];
            advance(P);
            t = peek(P);
            if (t->type == T_IDENT && t->kw == K_OTHER)
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "unsupported keyword %s after diffuse; write diffuse F", FOUND(t));
            d = float_arg(P, "diffuse", &at);
            if (!(d >= 0))
                fail(P, DOF_ERR_SCENE, at,
                     "diffuse must be a finite number of at least 0, got %s",
                     num_str(d, b, sizeof b));
            if (!(d <= DOF_MAX_RADIANCE_FACTOR))
                fail(P, DOF_ERR_LIMIT, at,
                     "diffuse must be at most 1e30 (DOF_MAX_RADIANCE_FACTOR), got %s",
                     num_str(d, b, sizeof b));
            t = peek(P);
            if (is_punct(t, ','))
                fail(P, DOF_ERR_UNSUPPORTED, t->at,
                     "diffuse with a backside value (diffuse F, B) is not supported");
            f->diffuse = d;
        } else {
            bad_item(P, t, "finish", items);
        }
    }
}

void parse_pigment(parser *P, rtex *x)
{
    pos open = open_block(P, "pigment"), at;
    const tok *t = peek(P);
    colour c;
    FOUND_BUF;
    if (is_punct(t, '}'))
        fail(P, DOF_ERR_UNSUPPORTED, t->at,
             "an empty pigment is not supported; write pigment { rgb <r, g, b> }");
    if (t->type == T_EOF)
        fail(P, DOF_ERR_SYNTAX, open,
             "unterminated pigment: the '{' opened here has no matching '}'");
    if (t->type == T_IDENT && t->kw == K_NONE && lookup(P, t->s, t->len) &&
        lookup(P, t->s, t->len)->kind != V_NUM) {
        /* pigment { P }: a declared pigment */
        tok name = *t;
        rval *r = named_value(P);
        if (r->kind == V_PIGMENT) {
            const rtex *d = r->p;
            x->pigment = d->pigment;
            x->filter = d->filter;
            x->transmit = d->transmit;
            x->has_pigment = 1;
            if (!close_block(P, "pigment", open))
                fail(P, DOF_ERR_SYNTAX, peek(P)->at, "expected '}' after the declared "
                     "pigment %s, found %s", "", FOUND(peek(P)));
            return;
        }
        fail(P, DOF_ERR_SYNTAX, name.at, "%s is %s, not a pigment", FOUND(&name),
             kind_name(r->kind));
    }
    /* POV-Ray takes a colour without a keyword in a pigment only when it
     * starts with a colour identifier: pigment { Red * 0.5 } reads, while
     * pigment { V } of a vector V, pigment { <1, 0, 0> }, pigment { 0.5 }
     * and pigment { (Red) } are its parse errors.  A colour is a value of
     * five components here (a vector has at most three unless written
     * with five). */
    if (!is_colour_kw(t) && !(t->type == T_IDENT && t->kw == K_NONE &&
                              lookup(P, t->s, t->len) &&
                              lookup(P, t->s, t->len)->num.n == 5) &&
        !(t->type == T_IDENT && t->kw == K_NONE && !lookup(P, t->s, t->len))) {
        if (t->type == T_IDENT && t->kw == K_OTHER)
            fail(P, DOF_ERR_UNSUPPORTED, t->at,
                 "unsupported keyword %s in the pigment (patterned pigments are not "
                 "supported); a colour is rgb, rgbf, rgbt, rgbft, color, colour or a "
                 "declared colour", FOUND(t));
        fail(P, DOF_ERR_SYNTAX, t->at,
             "expected a colour in the pigment (rgb, rgbf, rgbt, rgbft, color, colour or "
             "a declared colour), found %s%s", FOUND(t),
             t->type == T_IDENT && t->kw == K_NONE ? " (a vector or float: write rgb before it)"
             : "");
    }
    c = colour_arg(P, "the pigment", &at);
    x->pigment = rgb_of(&c);
    check_rgb(P, x->pigment, "the pigment colour", at);
    if (!(c.c[3] >= 0 && c.c[3] <= 1 && c.c[4] >= 0 && c.c[4] <= 1)) {
        char a[32], b[32];
        fail(P, DOF_ERR_SCENE, at,
             "the pigment's filter and transmit must be between 0 and 1, got %s and %s",
             num_str(c.c[3], a, sizeof a), num_str(c.c[4], b, sizeof b));
    }
    x->filter = c.c[3];
    x->transmit = c.c[4];
    x->has_pigment = 1;
    close_after(P, "pigment", open, "only a single colour is supported there", "the pigment's colour");
}

/* A texture's start: black (POV-Ray's default pigment) and the #default
 * finish of the moment. */
void tex_default(parser *P, rtex *x)
{
    memset(x, 0, sizeof *x);
    x->finish = P->deffinish;
}

/* texture { [T] pigment {...} finish {...} } */
void parse_texture(parser *P, rtex *x)
{
    static const char items[] = "a declared texture, pigment, finish";
    pos open = open_block(P, "texture");
    const tok *t = peek(P);
    FOUND_BUF;
    tex_default(P, x);
    if (t->type == T_IDENT && t->kw == K_NONE) {
        tok name = *t;
        rval *r = named_value(P);
        if (!r)
            fail(P, DOF_ERR_SYNTAX, name.at, "undeclared identifier %s in texture; "
                 "expected a declared texture, pigment { }, finish { } or '}'",
                 FOUND(&name));
        if (r->kind != V_TEXTURE)
            fail(P, DOF_ERR_SYNTAX, name.at, "%s is %s, not a texture", FOUND(&name),
                 kind_name(r->kind));
        *x = *(const rtex *)r->p;
    }
    while (!close_block(P, "texture", open)) {
        t = peek(P);
        if (t->type == T_IDENT && t->kw == K_PIGMENT) {
            advance(P);
            parse_pigment(P, x);
        } else if (t->type == T_IDENT && t->kw == K_FINISH) {
            advance(P);
            parse_finish(P, &x->finish);
        } else {
            bad_item(P, t, "texture", items);
        }
    }
}

void parse_interior(parser *P, dof_object *o)
{
    pos open = open_block(P, "interior"), at;
    while (!close_block(P, "interior", open)) {
        const tok *t = peek(P);
        if (t->type == T_IDENT && t->kw == K_IOR) {
            double v;
            char b[32];
            advance(P);
            v = float_arg(P, "ior", &at);
            if (!(v > 0))
                fail(P, DOF_ERR_SCENE, at,
                     "ior must be a finite number greater than 0, got %s",
                     num_str(v, b, sizeof b));
            o->ior = v;
        } else {
            bad_item(P, t, "interior", "ior");
        }
    }
}
