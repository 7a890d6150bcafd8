/* The reader's token layer, between the lexer and the parser: directives
 * (#version, #if, #ifdef, #ifndef, #elseif, #else, #end, #while, #for,
 * #switch, #case, #range, #break, #macro, #undef, #include) and macro
 * calls (files.c reads the files they open, symbols.c keeps the symbol
 * table with its scopes).  Like
 * POV-Ray's, directives may appear between any two tokens.  #declare,
 * #local, #default, the camera include and the expressions of conditions
 * and macro arguments belong to the layers above; those are reached
 * through the parser's hooks, so that no call goes up.
 *
 * Loops and macros replay their text: a #while keeps where its condition
 * starts, a #for where its body starts, a macro where its body starts (in
 * its file's text, which the parser keeps to the end), and the lexer is
 * sent back there.  Nothing is recorded as tokens, so a scene without
 * loops or macros is read exactly as before, at the same speed. */
#include "reader.h"

/* Directive names POV-Ray has and the subset does not. */
static const char *const pov_directives[] = {
    "append", "fclose", "fopen", "read", "render", "statistics", "write"
};

static int opens_block(const tok *t)
{
    return tok_is(t, "if") || tok_is(t, "ifdef") || tok_is(t, "ifndef") ||
           tok_is(t, "while") || tok_is(t, "for") || tok_is(t, "switch") ||
           tok_is(t, "macro");
}

static const char *cond_name(const cond *c)
{
    switch (c->kind) {
    case C_IF: return "#if";
    case C_WHILE: return "#while";
    case C_FOR: return "#for";
    case C_SWITCH: return "#switch";
    default: return c->negate ? "#ifndef" : "#ifdef";
    }
}

static src *cur_src(parser *P) { return &P->srcs[P->nsrc - 1]; }

/* One more loop iteration or macro call: the parse's budget. */
static void step_budget(parser *P, pos at, const char *what)
{
    if (++P->steps > RD_MAX_STEPS)
        fail(P, DOF_ERR_LIMIT, at,
             "more than %ld loop iterations and macro calls in one scene (%s here): "
             "an endless loop or runaway recursion?", RD_MAX_STEPS, what);
    if (P->rtok > (unsigned long)RD_MAX_REPLAY)
        fail(P, DOF_ERR_LIMIT, at,
             "more than %ld tokens read in loops and macros in one scene (%s here): "
             "an endless loop or runaway recursion?", RD_MAX_REPLAY, what);
}

/* What skip_tokens stopped at. */
enum { SK_END = 1, SK_ELSE = 2, SK_ELSEIF = 4, SK_CASE = 8, SK_RANGE = 16 };

/* Skips tokens not taken up to the #end that closes `depth` blocks (0:
 * the innermost), or a directive of `stops` at depth 0; returns which.
 * `what` and `at` name the block for a message when the file ends. */
static int skip_tokens(parser *P, long depth, int stops, const char *what, pos at,
                       pos *hash_at)
{
    tok t;
    for (;;) {
        pos hash;
        lex_raw(P, &t);
        if (t.type == T_EOF)
            fail(P, DOF_ERR_SYNTAX, at, "unterminated %s: the %s ends before its #end",
                 what, cur_src(P)->is_macro ? "macro" : "file");
        if (t.type != T_HASH)
            continue;
        hash = t.at;
        lex_raw(P, &t);
        if (t.type == T_EOF)
            fail(P, DOF_ERR_SYNTAX, at, "unterminated %s: the %s ends before its #end",
                 what, cur_src(P)->is_macro ? "macro" : "file");
        if (t.type != T_IDENT)
            continue;
        *hash_at = hash;
        if (opens_block(&t))
            depth++;
        else if (t.kw == K_END) {
            if (depth == 0)
                return SK_END;
            depth--;
        } else if (depth == 0 && t.kw == K_ELSE && (stops & SK_ELSE))
            return SK_ELSE;
        else if (depth == 0 && tok_is(&t, "elseif") && (stops & SK_ELSEIF))
            return SK_ELSEIF;
        else if (depth == 0 && tok_is(&t, "case") && (stops & SK_CASE))
            return SK_CASE;
        else if (depth == 0 && tok_is(&t, "range") && (stops & SK_RANGE))
            return SK_RANGE;
    }
}

static cond *cond_push(parser *P, pos at, int kind)
{
    cond *c;
    if (P->nconds >= DOF_MAX_NESTING)
        fail(P, DOF_ERR_LIMIT, at,
             "conditionals nested deeper than %d (DOF_MAX_NESTING)", DOF_MAX_NESTING);
    c = &P->conds[P->nconds++];
    memset(c, 0, sizeof *c);
    c->at = at;
    c->kind = kind;
    c->srcidx = P->nsrc - 1;
    return c;
}

/* The open block of the current file, or NULL. */
static cond *cond_top(parser *P)
{
    return P->nconds > cur_src(P)->cond_base ? &P->conds[P->nconds - 1] : NULL;
}

static void cond_open(parser *P, pos at, int negate)
{
    const char *what = negate ? "#ifndef" : "#ifdef";
    tok t;
    int defined, taken;
    pos h;
    cond *c;
    FOUND_BUF;
    lex_raw(P, &t);
    if (!is_punct(&t, '('))
        fail(P, DOF_ERR_SYNTAX, t.at, "expected '(' after %s, found %s", what, FOUND(&t));
    lex_raw(P, &t);
    if (t.type != T_IDENT)
        fail(P, DOF_ERR_SYNTAX, t.at, "expected an identifier in %s ( ), found %s",
             what, FOUND(&t));
    /* image_width and image_height are predeclared in POV-Ray; a reserved
     * word is never declared. */
    defined = lookup(P, t.s, t.len) != NULL || t.kw == K_IMAGE_WIDTH ||
              t.kw == K_IMAGE_HEIGHT;
    lex_raw(P, &t);
    if (!is_punct(&t, ')'))
        fail(P, DOF_ERR_SYNTAX, t.at,
             "expected ')' after the identifier in %s, found %s", what, FOUND(&t));
    c = cond_push(P, at, C_IFDEF);
    c->negate = negate;
    taken = negate ? !defined : defined;
    if (!taken) {
        if (skip_tokens(P, 0, SK_ELSE, what, at, &h) == SK_ELSE)
            c->in_else = 1;
        else
            P->nconds--;
    }
}

/* #if (F) ... [#elseif (F) ...] [#else ...] #end: a branch is taken when
 * its float is true (rd_true: |F| > 1e-10, POV-Ray's rule). */
static int truth(double v) { return rd_true(v); }

static void do_if(parser *P, pos at)
{
    pos fat, h;
    cond *c = cond_push(P, at, C_IF);
    int r;
    if (truth(P->paren_float(P, "#if", &fat)))
        return;
    for (;;) {
        r = skip_tokens(P, 0, SK_ELSE | SK_ELSEIF, "#if", at, &h);
        if (r == SK_END) {
            P->nconds--;
            return;
        }
        if (r == SK_ELSE) {
            c->in_else = 1;
            return;
        }
        if (truth(P->paren_float(P, "#elseif", &fat)))
            return;
    }
}

static void cond_else(parser *P, pos at, int elseif)
{
    cond *c = cond_top(P);
    pos h;
    if (c && c->kind == C_SWITCH) {
        /* a clause being read falls through an #else (POV-Ray) */
        return;
    }
    if (!c || (c->kind != C_IF && c->kind != C_IFDEF))
        fail(P, DOF_ERR_SYNTAX, at, "%s without an open #if, #ifdef or #ifndef",
             elseif ? "#elseif" : "#else");
    if (elseif && c->kind == C_IFDEF)
        fail(P, DOF_ERR_SYNTAX, at, "#elseif in the %s at line %d, column %d: #elseif "
             "belongs to #if", cond_name(c), c->at.line, c->at.col);
    if (c->in_else)
        fail(P, DOF_ERR_SYNTAX, at, "%s after the #else of the %s at line %d, column %d",
             elseif ? "#elseif" : "a second #else", cond_name(c), c->at.line, c->at.col);
    /* the branch taken ends here: skip the others */
    if (skip_tokens(P, 0, c->kind == C_IFDEF ? SK_ELSE : 0, cond_name(c), c->at, &h) ==
        SK_ELSE)
        fail(P, DOF_ERR_SYNTAX, h, "a second #else for the %s at line %d, column %d",
             cond_name(c), c->at.line, c->at.col);
    P->nconds--;
}

static void seek(src *s, size_t p, int line, int col)
{
    s->pos = p;
    s->line = line;
    s->col = col;
}

static void do_while(parser *P, pos at)
{
    src *s = cur_src(P);
    cond *c = cond_push(P, at, C_WHILE);
    pos fat, h;
    c->rpos = s->pos;
    c->rline = s->line;
    c->rcol = s->col;
    if (!truth(P->paren_float(P, "#while", &fat))) {
        skip_tokens(P, 0, 0, "#while", at, &h);
        P->nconds--;
        return;
    }
    P->replay++;
}

/* #for (I, START, END [, STEP]): I from START while I <= END (STEP > 0)
 * or I >= END (STEP < 0); I keeps its last value + STEP afterwards, as in
 * POV-Ray. */
static int for_test(const cond *c, double v)
{
    return c->step > 0 ? v <= c->end : v >= c->end;
}

static void expect_punct(parser *P, int ch, const char *after)
{
    const tok *t = peek(P);
    FOUND_BUF;
    if (!is_punct(t, ch))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '%c' %s, found %s", ch, after, FOUND(t));
    advance(P);
}

static void do_for(parser *P, pos at)
{
    const tok *t;
    cond *c;
    pos fat, h;
    double start;
    rval v;
    src *s;
    char b[32];
    FOUND_BUF;
    expect_punct(P, '(', "after #for");
    t = peek(P);
    if (t->type != T_IDENT || t->kw != K_NONE)
        fail(P, DOF_ERR_SYNTAX, t->at, "expected an identifier after '#for (', found %s",
             FOUND(t));
    c = cond_push(P, at, C_FOR);
    c->var = t->s;
    c->varlen = t->len;
    advance(P);
    expect_punct(P, ',', "after the #for identifier");
    start = P->paren_float(P, NULL, &fat);
    expect_punct(P, ',', "after the #for start value");
    c->end = P->paren_float(P, NULL, &fat);
    c->step = 1;
    t = peek(P);
    if (is_punct(t, ',')) {
        advance(P);
        c->step = P->paren_float(P, NULL, &fat);
        if (c->step == 0)
            fail(P, DOF_ERR_SCENE, fat, "the #for step must not be 0 (the loop would "
                 "not end), got %s", num_str(c->step, b, sizeof b));
    }
    t = peek(P);
    if (!is_punct(t, ')'))
        fail(P, DOF_ERR_SYNTAX, t->at,
             "expected ')' after #for (I, START, END [, STEP]), found %s", FOUND(t));
    /* the ')' is consumed without reading further: the body starts here */
    advance(P);
    s = cur_src(P);
    c->rpos = s->pos;
    c->rline = s->line;
    c->rcol = s->col;
    v.kind = V_NUM;
    set_float(&v.num, start);
    v.p = NULL;
    bind(P, c->var, c->varlen, &v, 1);
    if (!for_test(c, start)) {
        skip_tokens(P, 0, 0, "#for", at, &h);
        P->nconds--;
        return;
    }
    P->replay++;
}

/* #switch (F) { #case (F) | #range (LO, HI) | #else } ... #end: reading
 * starts at the first clause that matches and goes on, through later
 * #case, #range and #else lines, up to #break or #end (POV-Ray falls
 * through them; checked by rendering).  #case matches within 1e-10,
 * #range exactly (POV-Ray's, checked with #debug). */
static int clause_matches(parser *P, int which, double v)
{
    pos fat;
    double a, b;
    if (which == SK_ELSE)
        return 1;
    if (which == SK_CASE)
        return fabs(P->paren_float(P, "#case", &fat) - v) < RD_EPSILON;
    expect_punct(P, '(', "after #range");
    a = P->paren_float(P, NULL, &fat);
    expect_punct(P, ',', "after #range's low value");
    b = P->paren_float(P, NULL, &fat);
    expect_punct(P, ')', "after #range (LOW, HIGH)");
    return v >= a && v <= b;
}

static void do_switch(parser *P, pos at)
{
    pos fat, h;
    cond *c;
    double v = P->paren_float(P, "#switch", &fat);
    c = cond_push(P, at, C_SWITCH);
    c->end = v;
    for (;;) {
        int r = skip_tokens(P, 0, SK_CASE | SK_RANGE | SK_ELSE, "#switch", at, &h);
        if (r == SK_END) {
            P->nconds--;
            return;
        }
        if (clause_matches(P, r, v))
            return;
    }
}

/* #case or #range inside a clause being read: its value is read and the
 * clause goes on. */
static void fall_through(parser *P, pos at, int which)
{
    cond *c = cond_top(P);
    if (!c || c->kind != C_SWITCH)
        fail(P, DOF_ERR_SYNTAX, at, "%s outside a #switch",
             which == SK_CASE ? "#case" : "#range");
    clause_matches(P, which, 0);
}

static void do_break(parser *P, pos at)
{
    int i, base = cur_src(P)->cond_base;
    pos h;
    for (i = P->nconds - 1; i >= base; i--)
        if (P->conds[i].kind == C_SWITCH || P->conds[i].kind == C_WHILE ||
            P->conds[i].kind == C_FOR)
            break;
    if (i < base)
        fail(P, DOF_ERR_SYNTAX, at, "#break outside a #switch, #while or #for");
    skip_tokens(P, P->nconds - 1 - i, 0, cond_name(&P->conds[i]), P->conds[i].at, &h);
    while (P->nconds > i) {
        int k = P->conds[--P->nconds].kind;
        if (k == C_WHILE || k == C_FOR)
            P->replay--;
    }
}

static void leave_src(parser *P)
{
    src *s = cur_src(P);
    if (s->buf) {
        P->kept = grow(P, P->kept, &P->capkept, P->nkept + 1, sizeof *P->kept, SIZE_MAX);
        P->kept[P->nkept++] = s->buf;
        s->buf = NULL;
    }
    if (s->frame)
        frame_pop(P);
    if (!s->is_macro)
        P->nincl--;
    else
        P->replay--;
    pop_src(P);
}

static void cond_end(parser *P, pos at)
{
    src *s = cur_src(P);
    cond *c = cond_top(P);
    pos fat;
    size_t epos;
    int eline, ecol;
    if (!c) {
        if (s->is_macro) {
            leave_src(P);
            return;
        }
        fail(P, DOF_ERR_SYNTAX, at, "#end without an open #if, #ifdef, #ifndef, "
             "#while, #for, #switch or #macro");
    }
    if (c->kind != C_WHILE && c->kind != C_FOR) {
        P->nconds--;
        return;
    }
    step_budget(P, c->at, cond_name(c));
    epos = s->pos;
    eline = s->line;
    ecol = s->col;
    if (c->kind == C_WHILE) {
        seek(s, c->rpos, c->rline, c->rcol);
        if (truth(P->paren_float(P, "#while", &fat)))
            return;
    } else {
        rval *r = lookup(P, c->var, c->varlen);
        rval v;
        double x;
        if (!r || r->kind != V_NUM || r->num.n != 1)
            fail(P, DOF_ERR_SCENE, at, "the #for identifier '%.*s' is no longer a float "
                 "at the loop's #end", (int)(c->varlen > 40 ? 40 : c->varlen), c->var);
        x = r->num.v[0] + c->step;
        if (!isfinite(x))
            fail(P, DOF_ERR_SCENE, at, "the #for identifier overflows");
        v.kind = V_NUM;
        set_float(&v.num, x);
        v.p = NULL;
        bind(P, c->var, c->varlen, &v, 1);
        if (for_test(c, x)) {
            seek(s, c->rpos, c->rline, c->rcol);
            return;
        }
    }
    seek(s, epos, eline, ecol);
    P->nconds--;
    P->replay--;
}

/* #macro NAME (P1, ...) BODY #end: the body is skipped (its directives
 * balanced) and kept as a place in the file. */
static void do_macro(parser *P, pos at)
{
    tok t;
    struct wslot *w;
    rmacro *m;
    src *s;
    pos h;
    FOUND_BUF;
    lex_raw(P, &t);
    if (t.type != T_IDENT)
        fail(P, DOF_ERR_SYNTAX, t.at, "expected a macro name after #macro, found %s",
             FOUND(&t));
    if (t.kw != K_NONE)
        fail(P, DOF_ERR_SYNTAX, t.at, "cannot name a macro %s: it is a POV-Ray reserved "
             "word", FOUND(&t));
    w = work_push(P, at);
    w->name = xstrndup(P, t.s, t.len);
    m = xrealloc(P, NULL, sizeof *m);
    memset(m, 0, sizeof *m);
    w->v.kind = V_MACRO;
    w->v.p = m;
    m->at = at;
    lex_raw(P, &t);
    if (!is_punct(&t, '('))
        fail(P, DOF_ERR_SYNTAX, t.at, "expected '(' after '#macro %s', found %s", w->name,
             FOUND(&t));
    lex_raw(P, &t);
    while (!is_punct(&t, ')')) {
        if (t.type != T_IDENT || t.kw != K_NONE)
            fail(P, DOF_ERR_SYNTAX, t.at, "expected a parameter name or ')' in '#macro "
                 "%s (', found %s", w->name, FOUND(&t));
        if (m->nparams >= 64)
            fail(P, DOF_ERR_LIMIT, t.at, "a macro takes at most 64 parameters");
        m->params = xrealloc(P, m->params, (size_t)(m->nparams + 1) * sizeof *m->params);
        m->params[m->nparams++] = xstrndup(P, t.s, t.len);
        lex_raw(P, &t);
        if (is_punct(&t, ','))
            lex_raw(P, &t);
        else if (!is_punct(&t, ')'))
            fail(P, DOF_ERR_SYNTAX, t.at, "expected ',' or ')' after the parameter in "
                 "'#macro %s (', found %s", w->name, FOUND(&t));
    }
    s = cur_src(P);
    m->text = s->text;
    m->len = s->len;
    m->pos = s->pos;
    m->line = s->line;
    m->col = s->col;
    m->at.file = s->file;
    skip_tokens(P, 0, 0, "#macro", at, &h);
    P->nmacros++;
    bind(P, w->name, strlen(w->name), &w->v, 0);
    work_pop(P);
}

/* A macro's name met as a token: its arguments are read (in the caller's
 * scope), bound as locals of a new scope, and the lexer continues in the
 * body; the body's #end comes back (cond_end). */
static void call_macro(parser *P, const tok *name, rmacro *m)
{
    const tok *t;
    size_t base = P->nlocals, i;
    int k, np = m->nparams;
    pos open;
    const char *text = m->text;
    size_t len = m->len, bpos = m->pos;
    int line = m->line, col = m->col, file = m->at.file;
    char nm[48];
    src *s;
    FOUND_BUF;
    snprintf(nm, sizeof nm, "%.*s", (int)(name->len > 40 ? 40 : name->len), name->s);
    step_budget(P, name->at, "a macro call");
    if (P->frame >= RD_MAX_CALL_DEPTH || P->nsrc >= (int)(sizeof P->srcs / sizeof P->srcs[0]))
        fail(P, DOF_ERR_LIMIT, name->at,
             "macro calls and include files nested deeper than %d (runaway "
             "recursion?)", RD_MAX_CALL_DEPTH);
    /* the locals are made first, invisible (frame -1) until the call */
    for (k = 0; k < np; k++) {
        rlocal *l;
        P->locals = grow(P, P->locals, &P->caplocals, P->nlocals + 1, sizeof *P->locals,
                         SIZE_MAX);
        l = &P->locals[P->nlocals];
        l->name = NULL;
        l->alias = NULL;
        l->v.kind = V_NONE;
        l->v.p = NULL;
        l->frame = -1;
        P->nlocals++;
        l->name = xstrndup(P, m->params[k], strlen(m->params[k]));
    }
    t = peek(P);
    if (!is_punct(t, '('))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected '(' after the macro name '%s', found %s",
             nm, FOUND(t));
    open = t->at;
    nest_in(P, open);
    advance(P);
    t = peek(P);
    for (k = 0; !is_punct(t, ')'); k++) {
        struct wslot *w;
        tok first;
        unsigned long ntok;
        if (t->type == T_EOF)
            fail(P, DOF_ERR_SYNTAX, open, "unterminated call of macro '%s': no ')'", nm);
        if (k >= np)
            fail(P, DOF_ERR_SYNTAX, t->at, "too many arguments: macro '%s' takes %d", nm,
                 np);
        first = *t;
        ntok = P->ntok;
        /* built in a work slot (the locals may move while it is read, and
         * an error must find what it holds) */
        w = work_push(P, first.at);
        P->parse_value(P, &w->v);
        P->locals[base + (size_t)k].v = w->v;
        w->v.kind = V_NONE;
        w->v.p = NULL;
        work_pop(P);
        t = peek(P);
        /* a bare identifier (one token, then ',' or ')'): by reference */
        if (first.type == T_IDENT && first.kw == K_NONE && P->ntok == ntok + 1 &&
            (is_punct(t, ',') || is_punct(t, ')')))
            P->locals[base + (size_t)k].alias = xstrndup(P, first.s, first.len);
        if (is_punct(t, ','))
            advance(P), t = peek(P);
        else if (!is_punct(t, ')'))
            fail(P, DOF_ERR_SYNTAX, t->at, "expected ',' or ')' in the arguments of macro "
                 "'%s', found %s", nm, FOUND(t));
    }
    if (k < np)
        fail(P, DOF_ERR_SYNTAX, t->at, "too few arguments: macro '%s' takes %d, got %d", nm,
             np, k);
    advance(P);
    P->depth--;
    P->frame++;
    for (i = base; i < P->nlocals; i++)
        if (P->locals[i].frame < 0)
            P->locals[i].frame = P->frame;
    /* the macro's body, read from where it starts in its file's text */
    push_src(P, NULL, text, len, file);
    s = &P->srcs[P->nsrc - 1];
    s->pos = bpos;
    s->line = line;
    s->col = col;
    s->is_macro = 1;
    s->frame = P->frame;
    P->replay++;
}

static void do_undef(parser *P)
{
    tok t;
    FOUND_BUF;
    lex_raw(P, &t);
    if (t.type != T_IDENT || t.kw != K_NONE)
        fail(P, DOF_ERR_SYNTAX, t.at, "expected an identifier after #undef, found %s",
             FOUND(&t));
    unbind(P, t.s, t.len);   /* POV-Ray only warns about an undeclared one */
}

/* #version F; -- F any float expression (#version Colors_Inc_Temp; restores
 * what the include saved with #declare Colors_Inc_Temp = version;).  The
 * scene file itself must say 3.7: the subset has 3.7's semantics.  An
 * include file may set 3.5 to 3.7 (POV-Ray's standard includes set 3.5 or
 * 3.6 while they declare colours, finishes and macros, and restore the
 * caller's version at their end); the version in force when an object,
 * light or camera is read is the scene's, since each standard include
 * restores it. */
static void do_version(parser *P, pos at)
{
    const tok *t;
    double v;
    pos vat;
    char b[32];
    FOUND_BUF;
    v = float_arg(P, "#version", &vat);
    if (P->nsrc <= 1 && !(fabs(v - 3.7) < 1e-9))
        fail(P, DOF_ERR_UNSUPPORTED, vat,
             "#version %s is not supported in the scene file; libdof reads POV-Ray 3.7 "
             "scenes (#version 3.7;)", num_str(v, b, sizeof b));
    if (!(v >= 3.5 - 1e-9 && v <= 3.7 + 1e-9))
        fail(P, DOF_ERR_UNSUPPORTED, vat,
             "#version %s is not supported; an include file may set 3.5 to 3.7",
             num_str(v, b, sizeof b));
    P->version = v;
    t = peek(P);
    if (!is_punct(t, ';'))
        fail(P, DOF_ERR_SYNTAX, t->at, "expected ';' after '#version %s', found %s",
             num_str(v, b, sizeof b), FOUND(t));
    (void)at;
    advance(P);
}

/* The text of a string token with POV-Ray's escapes decoded (\n \t \r \\
 * \" \' \a \b \f \v), into buf (cut at size - 1 bytes). */
static void decode_string(parser *P, const tok *t, char *buf, size_t size)
{
    size_t i, o = 0;
    for (i = 1; i + 1 < t->len; i++) {
        char c = t->s[i];
        if (c == '\\') {
            const char *esc = "n\nt\tr\ra\ab\bf\fv\v\\\\\"\"''";
            size_t k;
            pos at = t->at;
            char e = t->s[++i];
            for (k = 0; esc[k] && esc[k] != e; k += 2)
                ;
            at.col += (int)i - 1;
            if (!esc[k])
                fail(P, DOF_ERR_SYNTAX, at, "unknown escape sequence '\\%c' in a string "
                     "(\\n \\t \\r \\a \\b \\f \\v \\\\ \\\" \\' are known)", e);
            c = esc[k + 1];
        }
        if (o + 1 < size)
            buf[o++] = c;
    }
    buf[o] = '\0';
}

/* #debug "TEXT", #warning "TEXT", #error "TEXT": a string literal (string
 * expressions -- concat, str -- are not supported).  #debug prints TEXT to
 * stderr as POV-Ray's debug stream shows it (no newline added); #warning
 * prints FILE:LINE:COL: warning: TEXT; #error stops the reading there. */
static void do_message(parser *P, pos at, const char *what)
{
    tok t;
    char text[768];
    FOUND_BUF;
    lex_raw(P, &t);
    if (t.type != T_STR)
        fail(P, DOF_ERR_SYNTAX, t.at, "expected a string in double quotes after #%s, "
             "found %s%s", what, FOUND(&t),
             t.type == T_IDENT ? " (string expressions are not supported)" : "");
    decode_string(P, &t, text, sizeof text);
    if (what[0] == 'e')
        fail(P, DOF_ERR_SCENE, at, "#error: %s", text);
    if (what[0] == 'd')
        fputs(text, stderr);
    else
        fprintf(stderr, "%s:%d:%d: warning: %s\n", P->files[at.file], at.line, at.col, text);
}

/* Appends "'dir'" for the search-path list of a message. */
static void append_dir(char *msg, size_t size, const char *dir, size_t n, int first)
{
    size_t used = strlen(msg);
    if (used + 1 >= size)
        return;
    if (n == 0)
        snprintf(msg + used, size - used, "%s'.'", first ? "" : ", ");
    else
        snprintf(msg + used, size - used, "%s'%.*s'", first ? "" : ", ", (int)n, dir);
}

/* Joins dir (n bytes) and name into P->path. */
static void make_path(parser *P, const char *dir, size_t n, const char *name)
{
    size_t ln = strlen(name), sep = n > 0 && dir[n - 1] != '/';
    char *p;
    if (ln > SIZE_MAX / 2 || n > SIZE_MAX / 2)
        oom(P);
    p = xrealloc(P, P->path, n + sep + ln + 1);
    P->path = p;
    memcpy(p, dir, n);
    if (sep)
        p[n] = '/';
    memcpy(p + n + sep, name, ln + 1);
}

static int file_exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    int ok;
    if (!f)
        return 0;
    ok = getc(f) != EOF || !ferror(f);     /* a directory fails to read */
    fclose(f);
    return ok;
}

/* Finds an include file: the including file's directory, then the include
 * directories in order; leaves the path in P->path. */
static void resolve_include(parser *P, pos at)
{
    const char *name = P->incname;
    const char *cur = P->files[P->srcs[P->nsrc - 1].file];
    char dirs[360];
    size_t i;
    dirs[0] = '\0';
    if (name[0] == '/') {
        make_path(P, "", 0, name);
        if (file_exists(P->path))
            return;
        fail(P, DOF_ERR_IO, at, "cannot find include file \"%s\"", name);
    }
    make_path(P, cur, dir_len(cur), name);
    if (file_exists(P->path))
        return;
    append_dir(dirs, sizeof dirs, cur, dir_len(cur), 1);
    for (i = 0; i < P->nincdirs; i++) {
        const char *d = P->incdirs[i];
        make_path(P, d, strlen(d), name);
        if (file_exists(P->path))
            return;
        append_dir(dirs, sizeof dirs, d, strlen(d), 0);
    }
    fail(P, DOF_ERR_IO, at, "cannot find include file \"%s\"; searched %s", name, dirs);
}

static int is_camera_include(const char *name)
{
    const char *base = strrchr(name, '/');
    return strcmp(base ? base + 1 : name, "libdof.inc") == 0;
}

static void do_include(parser *P, pos at)
{
    tok t;
    char *buf;
    size_t len;
    int i, file, eno, rd;
    FOUND_BUF;
    lex_raw(P, &t);
    if (t.type != T_STR)
        fail(P, DOF_ERR_SYNTAX, t.at,
             "expected a file name in double quotes after #include, found %s",
             FOUND(&t));
    if (t.len <= 2)
        fail(P, DOF_ERR_SYNTAX, t.at, "empty file name after #include");
    if (memchr(t.s, '\\', t.len))
        fail(P, DOF_ERR_UNSUPPORTED, t.at,
             "escape sequences ('\\') in file names are not supported; write file names "
             "with '/'");
    set_owned(P, &P->incname, t.s + 1, t.len - 2);
    if (is_camera_include(P->incname)) {
        if (P->camera.present)
            fail(P, DOF_ERR_SCENE, at,
                 "a second camera: libdof.inc was already included at %s:%d:%d",
                 P->files[P->camera_at.file], P->camera_at.line, P->camera_at.col);
        resolve_include(P, at);
        file_add(P, P->path);
        P->include_camera(P, at);
        P->camera_at = at;
        return;
    }
    resolve_include(P, at);
    for (i = 0; i < P->nsrc; i++)
        if (same_path(P->files[P->srcs[i].file], P->path))
            fail(P, DOF_ERR_LIMIT, at,
                 "include recursion: \"%s\" is already being read", P->path);
    if (P->nincl >= DOF_MAX_INCLUDE_DEPTH)
        fail(P, DOF_ERR_LIMIT, at,
             "includes nested deeper than %d files (DOF_MAX_INCLUDE_DEPTH)",
             DOF_MAX_INCLUDE_DEPTH);
    rd = read_whole(P->path, &buf, &len, &eno);
    if (rd == RD_NOMEM)
        oom(P);
    if (rd == RD_BIG)
        fail(P, DOF_ERR_LIMIT, at,
             "include file \"%s\" is larger than %ld bytes (DOF_MAX_SCENE_BYTES)",
             P->path, (long)DOF_MAX_SCENE_BYTES);
    if (rd != RD_OK)
        fail(P, DOF_ERR_IO, at, "cannot read include file \"%s\": %s", P->path,
             errno_text(eno));
    /* the buffer belongs to the source stack from here; file_add may fail,
     * so it goes there first */
    if (P->frame >= RD_MAX_CALL_DEPTH || P->nsrc >= (int)(sizeof P->srcs / sizeof P->srcs[0])) {
        free(buf);
        fail(P, DOF_ERR_LIMIT, at, "macro calls and include files nested deeper than %d",
             RD_MAX_CALL_DEPTH);
    }
    push_src(P, buf, buf, len, P->srcs[P->nsrc - 1].file);
    P->nincl++;
    /* an include file is a scope of its own for #local (POV-Ray) */
    P->frame++;
    P->srcs[P->nsrc - 1].frame = P->frame;
    file = file_add(P, P->path);
    P->srcs[P->nsrc - 1].file = file;
}

static void directive(parser *P, const tok *hash)
{
    tok name;
    size_t i;
    pos at = hash->at;
    FOUND_BUF;
    lex_raw(P, &name);
    if (name.type != T_IDENT)
        fail(P, DOF_ERR_SYNTAX, name.at,
             "expected a directive name after '#', found %s", FOUND(&name));
    switch (name.kw) {
    case K_IFDEF: cond_open(P, at, 0); return;
    case K_IFNDEF: cond_open(P, at, 1); return;
    case K_ELSE: cond_else(P, at, 0); return;
    case K_END: cond_end(P, at); return;
    case K_VERSION: do_version(P, at); return;
    case K_DECLARE: P->declare(P, at, 0); return;
    case K_INCLUDE: do_include(P, at); return;
    case K_DEFAULT: P->set_default(P, at); return;
    case K_OTHER:
        if (tok_is(&name, "if")) { do_if(P, at); return; }
        if (tok_is(&name, "elseif")) { cond_else(P, at, 1); return; }
        if (tok_is(&name, "while")) { do_while(P, at); return; }
        if (tok_is(&name, "for")) { do_for(P, at); return; }
        if (tok_is(&name, "switch")) { do_switch(P, at); return; }
        if (tok_is(&name, "case")) { fall_through(P, at, SK_CASE); return; }
        if (tok_is(&name, "range")) { fall_through(P, at, SK_RANGE); return; }
        if (tok_is(&name, "break")) { do_break(P, at); return; }
        if (tok_is(&name, "local")) { P->declare(P, at, 1); return; }
        if (tok_is(&name, "macro")) { do_macro(P, at); return; }
        if (tok_is(&name, "undef")) { do_undef(P); return; }
        if (tok_is(&name, "debug")) { do_message(P, at, "debug"); return; }
        if (tok_is(&name, "warning")) { do_message(P, at, "warning"); return; }
        if (tok_is(&name, "error")) { do_message(P, at, "error"); return; }
        break;
    default: break;
    }
    for (i = 0; i < sizeof pov_directives / sizeof pov_directives[0]; i++)
        if (tok_is(&name, pov_directives[i]))
            fail(P, DOF_ERR_UNSUPPORTED, at,
                 "unsupported directive '#%s'; supported: #version, #declare, #local, "
                 "#undef, #if, #ifdef, #ifndef, #elseif, #else, #end, #while, #for, "
                 "#switch, #case, #range, #break, #macro, #include, #default, #debug, "
                 "#warning, #error",
                 pov_directives[i]);
    fail(P, DOF_ERR_SYNTAX, at, "unknown directive '#%.*s'",
         (int)(name.len > 40 ? 40 : name.len), name.s);
}

/* The next token for the parser: directives are carried out, macros
 * called, included files entered and left. */
static void fetch(parser *P, tok *t)
{
    int have = 0;
    for (;;) {
        if (!have)
            lex_raw(P, t);
        have = 0;
        if (t->type == T_EOF) {
            const src *s = &P->srcs[P->nsrc - 1];
            if (P->nconds > s->cond_base) {
                const cond *c = &P->conds[P->nconds - 1];
                fail(P, DOF_ERR_SYNTAX, c->at,
                     "unterminated %s: the %s ends before its #end", cond_name(c),
                     s->is_macro ? "macro" : "file");
            }
            if (s->is_macro)
                fail(P, DOF_ERR_SYNTAX, t->at, "the macro's body ends without its #end");
            if (P->nsrc > 1) {
                leave_src(P);
                continue;
            }
            return;
        }
        if (t->type == T_HASH) {
            directive(P, t);
            /* a directive that ends without a closing token (a declared
             * object, an array) has read the token after it */
            if (P->has_la) {
                *t = P->la;
                P->has_la = 0;
                return;
            }
            if (P->semi_ok) {
                /* the optional ';' after a declared item */
                P->semi_ok = 0;
                lex_raw(P, t);
                have = !is_punct(t, ';');
            }
            continue;
        }
        if (t->type == T_IDENT && t->kw == K_NONE && P->nmacros) {
            rval *r = lookup(P, t->s, t->len);
            if (r && r->kind == V_MACRO) {
                tok name = *t;
                call_macro(P, &name, r->p);
                continue;
            }
        }
        return;
    }
}
const tok *peek_fetch(parser *P)
{
    tok t;
    fetch(P, &t);
    P->la = t;
    P->has_la = 1;
    P->ntok++;
    return &P->la;
}
