/*
 * reader.h - the reader of libdof's POV-Ray 3.7 scene subset, private to
 * its files.
 *
 * The reader accepts a strict subset of POV-Ray 3.7's scene language with
 * POV-Ray's meaning; everything outside it is an error that names what was
 * met and what is supported there.  The subset, and the POV-Ray behaviour
 * each part was checked against (povray 3.7.0, renders of small test
 * scenes with the camera at the origin looking along +z, +x right, +y up):
 *
 *   comments     // to the end of the line; / * ... * / nest (POV-Ray accepts
 *                "/ * a / * b * / c * /" and reports an unclosed one).  Control
 *                bytes are errors even inside comments (binary data).
 *   directives   #version 3.7; (an include file may set 3.5 to 3.7 and restore
 *                it: #version Colors_Inc_Temp;)  #declare NAME = EXPR;  (the ';' is required in
 *                3.7 for floats and vectors)  #ifdef (NAME)  #ifndef (NAME)
 *                #else  #end  #include "FILE"  #default { finish { ... } },
 *                and the language of docs/language.md: #if #elseif #while
 *                #for #switch #case #range #break #local #undef #macro
 *                #debug #warning #error "TEXT" (a string literal).
 *                Directives are handled between the lexer and the parser, so
 *                like POV-Ray's they may appear between any two tokens
 *                (e.g. inside an object).  A false branch is skipped as
 *                tokens, counting the #if/#ifdef/#ifndef/#while/#for/#switch/
 *                #macro ... #end pairs inside it, as POV-Ray does.
 *   expressions  POV-Ray float literals, vectors of 2 to 5 components (a
 *                2-vector has z = 0, and a float combined with a vector is
 *                promoted to that vector's size: <1,2> + 1 = <2,3> in POV-Ray;
 *                vectors of different sizes combine with missing components
 *                0), declared identifiers, x y z, image_width image_height,
 *                + - * / (component-wise on vectors) and unary + -; the
 *                comparisons, logic, functions, array elements and vector
 *                components of docs/language.md.
 *   groups       textures, pigments, finishes and objects declared and used
 *                by name, union, merge and object { } (docs/language.md).
 *   colours      values of 5 components (r g b filter transmit), so declared
 *                and combined like vectors (#declare C = White * 0.5;, Red +
 *                Blue); rgb E (3 components; a float fills r g b), rgbf E (a
 *                float fills r g b f), rgbt E (r g b t), rgbft E, each item
 *                red / green / blue / filter / transmit F changing one
 *                component, a declared colour alone (pigment { Red }), and
 *                bare color/colour E, which POV-Ray reads as a colour
 *                expression: a float fills all five channels (color 0.5 is
 *                half filter and half transmit: a render shows the background
 *                through it), a 4- or 5-vector gives filter and transmit.
 *   objects      sphere, box (stored min/max), plane, light_source (point).
 *                plane { N, D }: POV-Ray normalizes N and keeps D as the
 *                distance along the unit normal: plane { <0,0,2>, 4 } and
 *                plane { <0,0,0.5>, 4 } both hide a sphere at z = 4.4 and show
 *                one at z = 3.6 (the plane is at z = 4, not 2 or 8).
 *   defaults     an object without a pigment is opaque black (a render shows
 *                it black against a blue background under a white light);
 *                finish defaults ambient 0.1, diffuse 0.6, emission 0,
 *                reflection 0.  #default { finish } changes the finish of the
 *                objects that follow only (an earlier sphere keeps ambient
 *                0.1); a finish block, in an object or in #default, changes
 *                only the items it names (a second finish { diffuse 0 } keeps
 *                an earlier ambient 1, a second #default keeps the first's).
 *   transforms   translate, rotate, scale in the order written; their exact
 *                semantics, and the renders that confirmed them, open
 *                objects.c.
 *
 * Stricter than POV-Ray, on purpose: the comma between an object's
 * arguments is required (POV-Ray makes it optional, so there
 * "sphere { <0,0,3> -1 }" silently means a centre of <0,0,3> - 1; the comma
 * after a light's position stays optional); the scene file's #version must be 3.7; division
 * by zero, a zero scale (POV-Ray warns and uses 1), a negative radius, a
 * degenerate box, ior <= 0 and negative colours or finish values are errors;
 * rgb with 4 or 5 components (POV-Ray warns and drops them) is refused; and
 * a command-line declaration must be a plain number, because POV-Ray's
 * Declare=A=1+2 gives A = 1 (it reads a leading number; checked).
 *
 * Robustness: the lexer is bounds-checked on a (pointer, length) buffer and
 * never needs a terminator; nothing recurses without the DOF_MAX_NESTING
 * counter (parentheses, vector brackets and braces) or RD_MAX_WORK (values
 * being built); includes and macro calls are a stack of sources (at most
 * DOF_MAX_INCLUDE_DEPTH files, RD_MAX_CALL_DEPTH together), not recursion,
 * and loops and calls share the budget RD_MAX_STEPS; errors unwind with
 * longjmp to one place that frees everything the parser owns, and the
 * parser owns every allocation from the moment it is made.
 *
 * The reader is a compiler front end in layers, one file each, every call
 * pointing down (the token layer reaches the bodies of #declare, #default
 * and the camera include through hooks in the parser, set by the entry
 * point, so that it calls nothing above it):
 *
 *   reader.c      the entry point: options, command-line declarations, the
 *                 scene file, and the result handed to the scene
 *   objects.c     objects and statements: sphere, box, plane, light_source,
 *                 transforms, global_settings, background, #default
 *   textures.c    pigment, finish, texture, interior
 *   libdof_inc.c  the camera of #include "libdof.inc", from the DOF_*
 *                 identifiers of identifiers.c
 *   expr.c        expressions, arrays, #declare and #local
 *   functions.c   functions and constants
 *   colours.c     colours
 *   directives.c  the token layer: directives, include files, macro calls
 *   symbols.c     symbols and their scopes, macro frames
 *   files.c       paths, the files opened, a file read whole
 *   values.c      the values beyond floats and vectors (textures, objects,
 *                 arrays, macros): copying and freeing
 *   lexer.c       keywords, numbers, tokens
 *   errors.c      failing with a position, and memory
 */
#ifndef DOF_READER_H
#define DOF_READER_H

#include "../scene_internal.h"

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

#if defined(__GNUC__)
#define NORETURN __attribute__((noreturn))
#define PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define NORETURN
#define PRINTF(a, b)
#endif

enum {
    K_NONE = 0,     /* a plain identifier */
    K_OTHER,        /* a POV-Ray keyword outside the subset */
    K_SPHERE, K_BOX, K_PLANE, K_LIGHT_SOURCE, K_GLOBAL_SETTINGS, K_BACKGROUND,
    K_PIGMENT, K_FINISH, K_INTERIOR, K_TRANSLATE, K_ROTATE, K_SCALE,
    K_AMBIENT, K_EMISSION, K_DIFFUSE, K_REFLECTION, K_IOR,
    K_ASSUMED_GAMMA, K_AMBIENT_LIGHT, K_MAX_TRACE_LEVEL,
    K_RGB, K_RGBF, K_RGBT, K_RGBFT, K_COLOR, K_COLOUR,
    K_X, K_Y, K_Z, K_IMAGE_WIDTH, K_IMAGE_HEIGHT,
    K_VERSION, K_DECLARE, K_IFDEF, K_IFNDEF, K_ELSE, K_END, K_INCLUDE, K_DEFAULT
};

enum { T_EOF, T_NUM, T_IDENT, T_STR, T_PUNCT, T_HASH };

typedef struct pos { int file, line, col; } pos;

typedef struct tok {
    int type;           /* T_... */
    int kw;             /* K_... of a T_IDENT */
    int c;              /* the character of a T_PUNCT */
    const char *s;      /* the text, in its file's buffer: valid only until
                           the lexer leaves that file */
    size_t len;
    double num;         /* a T_NUM's value (may be infinite: checked by use) */
    pos at;
} tok;

/* One file being read (the scene, or an include), or the body of a macro
 * being expanded (a window on its file's text, which the parser keeps until
 * the end: a macro outlives the include that defined it). */
typedef struct src {
    char *buf;          /* owned text (NULL for dof_scene_parse's and macros) */
    const char *text;
    size_t len, pos;
    int line, col;
    int file;           /* index into parser.files */
    int cond_base;      /* conditionals open when the file was entered */
    int is_macro;       /* 1: a macro body; its #end returns to the caller */
    int frame;          /* the scope opened with it (0: none) */
} src;

/* Kinds of open blocks of directives. */
enum { C_IFDEF, C_IF, C_WHILE, C_FOR, C_SWITCH };

/* An open #ifdef, #ifndef, #if, #while, #for or #switch.  Loops keep where
 * to resume in their file (the #while's condition, the #for's body). */
typedef struct cond {
    pos at;
    int kind;           /* C_* */
    int in_else, negate;
    int srcidx;         /* the src the block is in */
    size_t rpos;        /* the resume position, its line and column */
    int rline, rcol;
    double end, step;   /* #for */
    const char *var;    /* #for's identifier, in its file's (kept) text */
    size_t varlen;
} cond;

/* The limits of the language (docs/language.md): nested macro calls and
 * include files together (POV-Ray stops at 98 nested macro calls, "Too many
 * nested symbol tables"), and the loop iterations and macro calls of one
 * parse and the tokens read inside loops and macro bodies, so that an
 * endless #while or a runaway recursion ends with an error in about a
 * second instead of a hang; array elements. */
#define RD_MAX_CALL_DEPTH 98
#define RD_MAX_STEPS 1000000L
#define RD_MAX_REPLAY 1000000L
#define RD_MAX_ARRAY 1000000L
#define RD_MAX_WORK 64

/* POV-Ray's tolerance in conditions and comparisons: a float is true when
 * |F| > 1e-10, = holds within it (docs/language.md). */
#define RD_EPSILON 1e-10
static inline int rd_true(double v) { return fabs(v) > RD_EPSILON; }

/* Values an identifier can hold. */
enum { V_NONE, V_NUM, V_TEXTURE, V_PIGMENT, V_FINISH, V_OBJECT, V_ARRAY, V_MACRO };

/* A texture, pigment or finish value: a pigment (colour, filter, transmit)
 * and a complete finish. */
typedef struct rtex {
    dof_rgb pigment;
    double filter, transmit;
    int has_pigment;
    dof_finish finish;
} rtex;

/* x -> m x + t, and its inverse x -> mi x + ti, built step by step. */
typedef struct xform_b { double m[3][3], t[3], mi[3][3], ti[3]; } xform_b;

/* An object being built: its transform so far, and whether it has a
 * texture (pigment, finish or texture) or interior of its own, which a
 * group's do not replace. */
typedef struct robj {
    dof_object o;
    xform_b xb;
    int has_tex, has_interior;
} robj;

typedef struct robjs { robj *v; size_t n, cap; int group; } robjs;

struct rval;
typedef struct rarray {
    int ndim;
    size_t dims[5];
    size_t n;
    struct rval *el;    /* V_NONE: not initialised */
} rarray;

typedef struct rmacro {
    pos at;
    const char *text;   /* the defining file's (kept) text */
    size_t len, pos;    /* the body starts at pos */
    int line, col;
    int nparams;
    char **params;
} rmacro;

/* An identifier's value: a float or vector in num, or an owned p (rtex,
 * robjs, rarray, rmacro) by kind. */
typedef struct rval {
    int kind;
    dof_value num;
    void *p;
} rval;

/* A #local: visible while its frame (a macro call or include) is open. */
typedef struct rlocal {
    char *name;
    rval v;
    int frame;          /* -1: a macro argument not yet bound */
    char *alias;        /* a parameter given a bare identifier: that name,
                           which a #declare of the parameter changes too */
} rlocal;

#define FILE_CMDLINE (-1)
#define FILE_OPTIONS (-2)
#define FILE_NONE (-3)

typedef struct parser {
    jmp_buf jb;
    dof_error *err;

    src srcs[DOF_MAX_INCLUDE_DEPTH + 1 + RD_MAX_CALL_DEPTH];
    int nsrc;
    int nincl;          /* of which include files (the scene is not one) */
    int frame;          /* scopes open: macro calls and include files */
    long steps;         /* loop iterations and macro calls so far */
    int replay;         /* loops and macro calls open: their tokens count */
    unsigned long rtok; /* tokens read inside loops and macro bodies */
    size_t nmacros;     /* macros declared (0: identifiers need no look-up) */
    char **kept;        /* texts of files left, kept for macros and loops */
    size_t nkept, capkept;
    rval *sx;           /* the value of each symbol (syms[i].value mirrors
                           a V_NUM's); V_NONE: #undef'd */
    size_t capsx;
    rlocal *locals;
    size_t nlocals, caplocals;
    /* values being built (a declaration, a group, a macro's arguments),
     * owned here until they are bound, so that an error frees them */
    struct wslot { rval v; char *name; } work[RD_MAX_WORK];
    int nwork;
    int nogt;           /* >0: '>' ends a vector, not a comparison */
    rval *item_slot;    /* where an expression may leave an item it names */
    int semi_ok;        /* a ';' may follow (after a declared item) */
    double version;     /* the language version #version set (3.7 at the start) */
    robjs top;          /* the objects of the statement being read */
    tok la;             /* the parser's lookahead */
    unsigned long ntok; /* lookaheads fetched (counts a macro argument's tokens) */
    int has_la;
    int depth;          /* braces, parentheses and vector brackets */
    int in_directive;   /* inside #default (no nesting of it) */
    cond conds[DOF_MAX_NESTING];
    int nconds;

    dof_symbol *syms;
    size_t nsyms, capsyms;
    size_t *hash;       /* open addressing: symbol index + 1, 0 = empty */
    size_t hcap;
    char *incname;      /* the file name of the #include being read */
    char *path;         /* a candidate path being tried */

    char **files;
    size_t nfiles, capfiles;

    dof_object *objs;
    size_t nobjs, capobjs;
    dof_light *lights;
    size_t nlights, caplights;

    dof_rgb background, ambient_light;
    double assumed_gamma;
    int max_trace_level;
    dof_scene_camera camera;
    dof_camera built;   /* the camera of `camera` for width x height */
    pos camera_at;
    dof_finish deffinish;

    int width, height;
    const char *const *incdirs;
    size_t nincdirs;

    /* Directives whose bodies belong to the layers above the token layer:
     * #declare (expr.c), #default (objects.c) and #include "libdof.inc"
     * (libdof_inc.c). */
    void (*declare)(struct parser *P, pos at, int local);
    /* the value of a non-numeric declaration (texture, pigment, finish,
     * object; objects.c), and of an expression or identifier (expr.c) */
    int (*parse_item)(struct parser *P, rval *out);
    void (*parse_value)(struct parser *P, rval *out);
    double (*paren_float)(struct parser *P, const char *what, pos *at);
    void (*set_default)(struct parser *P, pos at);
    void (*include_camera)(struct parser *P, pos at);
} parser;

typedef struct colour { double c[5]; } colour;   /* r g b filter transmit */

/* The reader's files share the functions below under short names; they are
 * linked under the library's internal prefix, so that none of them can
 * clash with a program's own names. */
#define nopos dof__rd_nopos
#define fail dof__rd_fail
#define oom dof__rd_oom
#define xrealloc dof__rd_xrealloc
#define grow dof__rd_grow
#define xstrndup dof__rd_xstrndup
#define set_owned dof__rd_set_owned
#define describe dof__rd_describe
#define num_str dof__rd_num_str
#define name_is dof__rd_name_is
#define scan_number dof__rd_scan_number
#define number_value dof__rd_number_value
#define keyword_of dof__rd_keyword_of
#define tok_is dof__rd_tok_is
#define lex_raw dof__rd_lex_raw
#define push_src dof__rd_push_src
#define pop_src dof__rd_pop_src
#define dir_len dof__rd_dir_len
#define same_path dof__rd_same_path
#define open_block dof__rd_open_block
#define close_block dof__rd_close_block
#define bad_item dof__rd_bad_item
#define close_after dof__rd_close_after
#define named_value dof__rd_named_value
#define parse_finish dof__rd_parse_finish
#define tex_default dof__rd_tex_default
#define parse_pigment dof__rd_parse_pigment
#define parse_texture dof__rd_parse_texture
#define parse_interior dof__rd_parse_interior
#define starts_expression dof__rd_starts_expression
#define named_constant dof__rd_named_constant
#define call_named_function dof__rd_call_named_function
#define set_vec dof__rd_set_vec
#define file_add dof__rd_file_add
#define read_whole dof__rd_read_whole
#define errno_text dof__rd_errno_text
#define sym_find dof__rd_sym_find
#define sym_get dof__rd_sym_get
#define sym_set dof__rd_sym_set
#define nest_in dof__rd_nest_in
#define peek_fetch dof__rd_peek_fetch
#define set_float dof__rd_set_float
#define parse_expr dof__rd_parse_expr
#define float_arg dof__rd_float_arg
#define vector_arg dof__rd_vector_arg
#define is_colour_kw dof__rd_is_colour_kw
#define parse_colour dof__rd_parse_colour
#define rgb_of dof__rd_rgb_of
#define check_rgb dof__rd_check_rgb
#define colour_arg dof__rd_colour_arg
#define colour_or_float dof__rd_colour_or_float
#define read_declare dof__rd_read_declare
#define default_finish dof__rd_default_finish
#define parse_scene dof__rd_parse_scene
#define read_default dof__rd_read_default
#define read_item dof__rd_read_item
#define read_libdof_camera dof__rd_read_libdof_camera
#define lookup dof__rd_lookup
#define bind dof__rd_bind
#define unbind dof__rd_unbind
#define rval_free dof__rd_rval_free
#define rval_copy dof__rd_rval_copy
#define frame_pop dof__rd_frame_pop
#define work_push dof__rd_work_push
#define work_pop dof__rd_work_pop
#define kind_name dof__rd_kind_name
#define parse_rvalue dof__rd_parse_rvalue
#define index_ref dof__rd_index_ref
#define cond_float dof__rd_cond_float
#define robjs_push dof__rd_robjs_push
#define xb_identity dof__rd_xb_identity

/* errors.c.  fail records the error and unwinds to the entry point; oom is
 * fail for a lack of memory; the allocators fail instead of returning
 * NULL.  describe and num_str format a token and a value for a message. */
pos nopos(void);
NORETURN PRINTF(4, 5) void fail(parser *P, dof_status st, pos at, const char *fmt, ...);
NORETURN void oom(parser *P);
void *xrealloc(parser *P, void *p, size_t n);
void *grow(parser *P, void *p, size_t *cap, size_t need, size_t elem, size_t limit);
char *xstrndup(parser *P, const char *s, size_t n);
void set_owned(parser *P, char **slot, const char *s, size_t n);
const char *describe(const tok *t, char *buf, size_t n);
const char *num_str(double v, char *buf, size_t n);
#define FOUND(t) describe((t), found_buf_, sizeof found_buf_)
#define FOUND_BUF char found_buf_[96]

/* lexer.c */
static inline int is_digit(int c) { return c >= '0' && c <= '9'; }
static inline int is_alpha(int c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
static inline int is_alnum(int c) { return is_alpha(c) || is_digit(c); }
int name_is(const char *name, const char *s, size_t n);
size_t scan_number(const char *s, size_t n, int *bad_exp);
double number_value(const char *s, size_t n);
int keyword_of(const tok *t);
int tok_is(const tok *t, const char *word);
static inline int is_punct(const tok *t, int c) { return t->type == T_PUNCT && t->c == c; }
void lex_raw(parser *P, tok *t);
void push_src(parser *P, char *buf, const char *text, size_t len, int file);
void pop_src(parser *P);

/* files.c.  The directory part of a path (with its '/'); the index of a
 * path in the list (added if new), and a whole file read with the size
 * limit (RD_*). */
enum { RD_OK, RD_OPEN, RD_READ, RD_BIG, RD_NOMEM };
size_t dir_len(const char *path);
int same_path(const char *a, const char *b);
int file_add(parser *P, const char *path);
int read_whole(const char *path, char **out, size_t *outlen, int *eno);
const char *errno_text(int eno);

/* symbols.c.  Symbols and their scopes; nest_in, which counts a bracket
 * against DOF_MAX_NESTING.  directives.c: the parser's tokens, directives
 * carried out: peek at the next, advance past it. */
long sym_find(const parser *P, const char *s, size_t n);
rval *lookup(parser *P, const char *s, size_t n);
void bind(parser *P, const char *s, size_t n, rval *v, int local);
int unbind(parser *P, const char *s, size_t n);
void frame_pop(parser *P);
struct wslot *work_push(parser *P, pos at);
void work_pop(parser *P);
const dof_value *sym_get(const parser *P, const char *name);
void sym_set(parser *P, const char *s, size_t n, const dof_value *v);
void nest_in(parser *P, pos at);
const tok *peek_fetch(parser *P);
/* The lookahead, fetched when there is none (inline: the parser asks for it
 * after every expression term). */
static inline const tok *peek(parser *P)
{
    return P->has_la ? &P->la : peek_fetch(P);
}
static inline void advance(parser *P) { P->has_la = 0; }

/* values.c.  Values own what they point to: rval_free frees it, rval_copy
 * makes a deep copy; kind_name names a kind for messages. */
void rval_free(rval *v);
void rval_copy(parser *P, rval *dst, const rval *src);
const char *kind_name(int kind);
robj *robjs_push(parser *P, robjs *l);
void xb_identity(xform_b *x);

/* expr.c */
void parse_rvalue(parser *P, rval *out);
rval *index_ref(parser *P, const tok *name, pos at);
void set_float(dof_value *v, double f);
void parse_expr(parser *P, dof_value *v);
double float_arg(parser *P, const char *what, pos *at);
dof_vec3 vector_arg(parser *P, const char *what, pos *at);
void set_vec(dof_value *v, double a, double b, double c);
void read_declare(parser *P, pos at, int local);
double cond_float(parser *P, const char *what, pos *at);

/* functions.c: a predeclared constant's value (1 when t names one), a
 * function call when t names a function (1; else 0, nothing read), and
 * whether a keyword outside the subset starts an expression */
int named_constant(const tok *t, double *out);
int call_named_function(parser *P, const tok *t, dof_value *v, pos at);
int starts_expression(const tok *t);

/* colours.c */
int is_colour_kw(const tok *t);
colour parse_colour(parser *P, pos *at);
dof_rgb rgb_of(const colour *c);
void check_rgb(parser *P, dof_rgb c, const char *what, pos at);
colour colour_arg(parser *P, const char *what, pos *at);
dof_rgb colour_or_float(parser *P, const char *what, pos *at);

/* objects.c.  A block's '{' (nest_in counted; where it opened) and its
 * '}' (1 when at it, else 0; the end of the input reported where the block
 * opened), and the '}' after a block's last item or its error; an item a
 * block does not take, reported with what it does; a
 * declared value named at the next token (NULL, nothing read, when the
 * name is undeclared). */
pos open_block(parser *P, const char *what);
int close_block(parser *P, const char *what, pos open);
NORETURN void bad_item(parser *P, const tok *t, const char *what, const char *supported);
void close_after(parser *P, const char *what, pos open, const char *supported, const char *item);
rval *named_value(parser *P);
void default_finish(dof_finish *f);
void parse_scene(parser *P);
void read_default(parser *P, pos at);
int read_item(parser *P, rval *out);

/* textures.c: a texture's start (black, the #default finish of the
 * moment); a finish, a pigment, a texture and an interior block read into
 * their values */
void tex_default(parser *P, rtex *x);
void parse_finish(parser *P, dof_finish *f);
void parse_pigment(parser *P, rtex *x);
void parse_texture(parser *P, rtex *x);
void parse_interior(parser *P, dof_object *o);

/* libdof_inc.c */
void read_libdof_camera(parser *P, pos at);

#endif
