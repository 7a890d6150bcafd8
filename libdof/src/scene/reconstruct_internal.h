/* What the reconstruction's files (reconstruct*.c) share: a band's work
 * (recon) and its cells' layers, the views' lens points
 * (reconstruct_views.c), the geometry of the image border
 * (reconstruct_border.c), each sample's cell in a view
 * (reconstruct_cells.c), the work before the views
 * (reconstruct_classify.c) and the splat into them (reconstruct_splat.c).
 * reconstruct.c holds the views' passes that use them and resolves them
 * into the pixels; docs/reconstruction.md gives the rule and the
 * choices. */
#ifndef DOF_RECONSTRUCT_INTERNAL_H
#define DOF_RECONSTRUCT_INTERNAL_H

#include "scene_internal.h"

#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__) || defined(__clang__)
#define ALWAYS_INLINE __inline__ __attribute__((always_inline))
#else
#define ALWAYS_INLINE inline
#endif

/* What a pixel sees near the image border.  Seen from lens point l', a
 * surface whose shift is c shows at image position p what was traced
 * within |c| lmax of p + (c l'_x, -c l'_y) (the thin-lens rule, solved for
 * the traced position over every lens point of the aperture).  The
 * pixel's own samples span shifts [c0, c1]; for every c between them that
 * disk lies within the hull of the two ends' disks, so l' shows only
 * traced content when both ends' disks, grown by BORDER_SLACK for the
 * pixel's own extent, lie inside the image.  Each condition is linear in
 * l'. */
typedef struct border_test {
    double px, py, c[2], rad[2], w, h;
} border_test;

/* a pixel takes views at most this far apart in its edge's motion (px) */
#define TIER_PX 1.5
#ifndef TIER_STEP
#define TIER_STEP 4
#endif
/* two depths whose motions over the lens differ by less than this (px)
 * are one surface (same_surface) */
#define MERGE_PX 0.5
/* a pixel whose own surface's edge moves at most this far (px) over the
 * lens takes that surface's coverage from every ray within its reach,
 * hit or miss (reconstruct_cover.c) */
#define COVER_PX 3.0
/* dof_reconstruct_options.depth_tolerance's default */
#define DOF_RECON_DEFAULT_TOLERANCE 0.02

#define BORDER_SLACK 1.0
#define BORDER_Q 32

static inline int sees_traced(const border_test *t, double lx, double ly)
{
    int k;
    for (k = 0; k < 2; k++) {
        double cx = t->px + t->c[k] * lx, cy = t->py - t->c[k] * ly;
        if (!(cx - t->rad[k] >= 0 && cx + t->rad[k] <= t->w && cy - t->rad[k] >= 0 &&
              cy + t->rad[k] <= t->h))
            return 0;
    }
    return 1;
}

/* How far (pixels) around a pixel near the border its rest of the lens
 * is looked for when none of its own samples lies there (reconstruct.c, partial_value). */
#define REST_RINGS 2

#define MAX_TIERS 8

/* A sample's point is hidden from part of the lens where something nearer
 * crosses it there, and its surface then reaches the cells of every view
 * with fewer samples than an unoccluded one does; its coverage counts
 * 1 / (the share of the lens that sees it), that share probed from this
 * many lens points, counted as (seen + SEEN_PRIOR) / (probed +
 * SEEN_PRIOR), and at most SEEN_CAP (reconstruct_seen.c).  Each may be
 * set at build time (-DSEEN_PROBES=64) for the measurements of
 * docs/reconstruction.md; the defaults are the library's. */
#ifndef SEEN_PROBES
#define SEEN_PROBES 16
#endif
#ifndef SEEN_PRIOR
#define SEEN_PRIOR 1.0
#endif
#ifndef SEEN_CAP
#define SEEN_CAP 4.0
#endif
/* a bit a probe (probe_mirror) */
#if SEEN_PROBES <= 16
typedef uint16_t probe_bits;
#elif SEEN_PROBES <= 64
typedef uint64_t probe_bits;
#else
#error "probe_mirror keeps a bit a probe in 64"
#endif
/* levels of the image's nearest depths (build_nearest): 2^17 > the
 * largest image side */
#define MAX_LEVELS 18

/* Views splatted in one pass over the splat list, a chunk of it at a time:
 * the chunk's samples are read from the cache for every view of the pass
 * after the first, where one view a pass streamed the whole list from
 * memory for each view ("Costs" in docs/reconstruction.md).  Each view
 * has its grid of cells, filled in the samples' order as before. */
#ifndef VIEW_BLOCK
#define VIEW_BLOCK 4
#endif
#define SPLAT_CHUNK 2048
/* the grids of one pass take at most this many bytes (fewer views a pass
 * where a band's cells are many) */
#define GRID_BYTES ((size_t)256 << 20)

/* A surface in one cell of one view: its nearest depth, its radiance
 * summed over its samples, and how many (FIXED_BIT: one of them cannot
 * move). */
typedef struct layer {
    float z, zfar;            /* its nearest and farthest depths */
    float r, g, b;            /* radiance summed over its samples, each times
                                 its weight */
    float w;                  /* its samples' weights summed: the share of a
                                 pixel they stand for, in 1/spp */
    float cover;              /* their coverage weights summed (splat) */
    uint32_t n;
} layer;

/* A sub-pixel cell of a view holds two layers: the front-most surface,
 * and the one behind it (the front's edge shows it where the front does
 * not cover the whole cell); and, in a band with pixels whose samples see
 * three surfaces, a third, the next one behind (read only by those
 * pixels).  The fronts and the layers behind are kept in arrays of their
 * own: most samples join a front, and the fronts alone take half the
 * cache. */

#define FIXED_BIT 0x80000000u
/* a layer holds part of a sample spread over a square half a cell wide or
 * more (a sample standing for a quarter of a cell or more: box_add),
 * which carries its surface's image past the surface's edge */
#define HEAVY_BIT 0x40000000u
/* a layer holds a flat mirror's window (PORTAL_BIT: a DOF_LF_MIRROR
 * sample at the mirror's depth, what it shows splatted apart into the
 * content grids) and other samples (PLAIN_BIT) */
#define PORTAL_BIT 0x20000000u
#define PLAIN_BIT 0x10000000u

/* What a layer keeps of a sample, packed for the splat (which reads the
 * sample's position, lens point and shift from arrays of their own, so
 * that the cells of a view are computed in vector registers). */
typedef struct splat {
    float z, r, g, b;
    float w;                  /* spp over its pixel's count: 1 at spp */
    float cover;              /* w over the share of the lens that sees the
                                 sample's point (dof__recon_seen_weight): what it adds
                                 to its layer's coverage */
    uint32_t fixed;           /* FIXED_BIT, PORTAL_BIT or PLAIN_BIT (and, for
                                 part of a square, HEAVY_BIT) */
} splat;

/* A pixel's own nearest surface when it is sharp (it moves less than
 * sharp_px in any view): its depth range, the share of the pixel's own
 * samples on it and their mean radiance, and the mean of the others. */
typedef struct own_front {
    int sharp;
    float z, zfar;
    double a, f[3], rest[3];
    int has_rest;
    int portal;       /* the front's own samples are all a flat mirror's window */
    int hasg;         /* gr holds the front's radiance gradient: */
    float gr[6];      /* d/dx, d/dy of R, G, B over image position (px)
                         seen from the lens centre, fitted to the samples
                         of the pixel and its neighbours (first order) */
} own_front;
#define COUNT(l) ((l).n & ~(FIXED_BIT | HEAVY_BIT | PORTAL_BIT | PLAIN_BIT))

/* What a pixel's views said of its own nearest surface (own_front): its
 * coverage summed over the views (na of them told it), and what lay
 * beside or behind it, summed over the nb views that saw any
 * (reconstruct_cover.c). */
typedef struct view_cover {
    double a, beside[3];
    int na, nb;
} view_cover;

/* When two depths are one surface: within a relative tolerance, or
 * moving alike, their shifts over any two lens points differing by less
 * than MERGE_PX pixels (|1/z1 - 1/z2| k < MERGE_PX, k = the lens's widest
 * span over pitch).  Surfaces that move alike keep in every view the
 * relation they have in their own, so neither hides more of the other
 * than the traced rays saw: merging them keeps a slanted or curved
 * surface, whose depth changes across a cell, one layer. */
typedef struct same_rule {
    double tol, k;
} same_rule;


static inline int same_surface(const same_rule *m, double z1, double z2)
{
    return (z1 <= z2 * (1.0 + m->tol) && z1 >= z2 * (1.0 - m->tol)) ||
           fabs(1.0 / z1 - 1.0 / z2) * m->k < MERGE_PX;
}

/* Where sample s, moving c px per unit of lens coordinate, shows its
 * surface seen from the lens centre: u = p + c (l_x, -l_y), into u (px;
 * each view sees the surface's radiance at u shifted by its own lens
 * point's move). */
static inline void centre_view(const dof_lf_sample *s, double c, double u[2])
{
    u[0] = s->px + s->lx * c;
    u[1] = s->py - s->ly * c;
}

/* Whether depths z .. zfar (a layer's, or one sample's z = zfar) are a
 * pixel's own nearest surface of: one surface with either of its ends,
 * or within its depth range. */
static inline int on_own_front(const same_rule *m, const own_front *of, double z, double zfar)
{
    return same_surface(m, z, of->z) || same_surface(m, zfar, of->zfar) ||
           (z >= of->z && z <= of->zfar);
}

/* A sample dof_reconstruct_rows accepts: finite positions, a depth > 0
 * (INFINITY: nothing hit), no NaN radiance. */
static inline int dof__recon_sample_ok(const dof_lf_sample *s)
{
    return isfinite(s->px) && isfinite(s->py) && isfinite(s->lx) && isfinite(s->ly) &&
           s->z > 0 && !isnan(s->r) && !isnan(s->g) && !isnan(s->b) &&
           (s->fixed != DOF_LF_MIRROR || s->zv > 0);
}

/* A sample that cannot move (DOF_LF_FIXED or any nonzero mark but a flat
 * mirror's), and one whose first hit is a flat mirror. */
static inline int dof__recon_fixed(const dof_lf_sample *s)
{
    return s->fixed && s->fixed != DOF_LF_MIRROR;
}

static inline int dof__recon_mirror(const dof_lf_sample *s)
{
    return s->fixed == DOF_LF_MIRROR;
}

/* A kind whose pixel is its own samples' mean (1-4 and 6). */
static inline int dof__recon_kept_kind(unsigned char k)
{
    return (k >= DOF_RECON_FIXED && k <= DOF_RECON_COMPLEX) || k == DOF_RECON_UNIFORM;
}

/* The farthest a lens point lies from the lens centre, m: the lens radius,
 * sqrt 2 times it at a square aperture's corners. */
static inline double lens_reach(const dof_camera *cam)
{
    return cam->lens_radius * (cam->lens.aperture == DOF_APERTURE_SQUARE ? sqrt(2.0) : 1.0);
}

/* The rule for one surface at relative depth tolerance tol, the lens's
 * widest span over the pixel pitch setting how far merged depths may move
 * apart (same_surface). */
static inline same_rule surface_rule(const dof_camera *cam, double tol)
{
    same_rule m;
    m.tol = tol;
    m.k = 2.0 * lens_reach(cam) / sqrt(vdot(cam->dpx, cam->dpx));
    return m;
}

/* What dof_reconstruct_rows works on: its arguments, the parameters
 * derived from them, and every work buffer (NULL until allocated, all of
 * them freed by recon_free). */
typedef struct recon {
    const dof_camera *cam;
    const dof_lf_sample *samples;
    const size_t *first;      /* pixel p's samples from first[p] (NULL: p spp) */
    size_t own0;              /* the band's first sample */
    int spp, y0, y1;
    int sx0, sx1;             /* the columns the stats count */
    float *rgbz;
    size_t stride;
    dof_reconstruct_stats *stats;
    dof_reconstruct_options o;
    size_t npx, ns, bh, w, nc, nmax;
    int views, maxv, cells, sy0, sy1, ntiers;
    int tcount[MAX_TIERS], toff[MAX_TIERS];   /* each tier's views, and where they start */
    double tol, pitch, sharp_px, lmax;
    same_rule rule;
    double expect;
    int inside_others;       /* the neighbours a cell inside a surface's
                                image may have without it (front_inside) */
    /* every buffer */
    double (*acc)[3];
    int *nviews;
    unsigned char *cover;    /* the pixel takes its coverage from the rays
                                within reach (COVER_PX) */
    view_cover *vcov;
    unsigned char *fallback;
    float *shift, *own, *rowmax;
    float *vshift;           /* a flat mirror's sample: the shift of what it
                                shows (c(zv)); else its shift */
    float *crange;           /* every pixel's least and greatest shift */
    float *zrange;           /* every pixel's nearest and farthest depth */
    float *blur;             /* a pixel's edge blur, px over the lens (0: none) */
    unsigned char *tier;
    unsigned char *needed;
    double *vlens;
    own_front *ofr;
    border_test *bt;
    double *qlens;   /* BORDER_Q^2 area-uniform lens points */
    double *vpart;   /* a pixel near the border: the share of the lens
                        whose view shows only traced content */
    layer *fr, *bk;          /* each cell's front, and its layer behind, in
                                the view being splatted or resolved: grid
                                k of frs and bks */
    layer *frs, *bks;        /* ngrid grids of nc cells each */
    layer *b2, *b2s;         /* the layer behind bk's (a third surface),
                                the same way; allocated and splatted only
                                where a pixel of the band reads it (NULL
                                else) */
    unsigned char *three;    /* a pixel whose own samples see three
                                surfaces: its cells read the third layer */
    float *fos, *fo;         /* first order: where each front's samples
                                landed in its cell, from the cell's centre,
                                in cells, each times its weight, summed (x,
                                y); ngrid grids, and this view's; NULL at
                                zeroth order */
    layer *cfr, *cbk, *cfrs, *cbks;  /* the same for what flat mirrors show
                                        (NULL without such samples) */
    int ngrid;               /* the views splatted in one pass over the
                                splat list (VIEW_BLOCK, fewer where their
                                cells would take too much memory) */
    int32_t *nlist, *plist;  /* the tier's needed cells and its pixels
                                (dof__recon_mark_needed) */
    size_t nneed, npl;
    int32_t *sat, *cidx;     /* cidx: ngrid chunks' cells (SPLAT_CHUNK) */
    float *cfo;              /* first order: where in their cells the chunks'
                                samples landed, x then y (2 SPLAT_CHUNK a grid) */
    splat *sp;
    float *spx;        /* 5 arrays of the splat list: px, py, lx, ly, c */
    size_t nsp;
    unsigned char *cweighted;  /* a chunk of the splat list (SPLAT_CHUNK)
                                  holds a sample of weight other than 1 */
    splat *csp;        /* the content list: what the flat mirrors' samples
                          show, moved by vshift into cfrs and cbks */
    float *cspx;
    size_t ncsp, ncmax;
    unsigned char *ccweighted;
    double probe[SEEN_PROBES][2];  /* the lens points dof__recon_seen_weight probes */
    float *seen;       /* the coverage factor of each sample of the source
                          rows [sy0, sy1) (dof__recon_seen_weight), 0 until asked */
    size_t seen0;      /* the first of those samples */
    float *probe_z;    /* each pixel's depths seen from the probes
                          (probe_depths), SEEN_PROBES a pixel */
    unsigned char *probe_done;  /* a pixel's probe_z is filled */
    probe_bits *probe_mirror;  /* and bit k of a pixel's: its sample nearest
                                  probe k sees a flat mirror */
    double probe_box[4];       /* the probes' least and greatest lens x, y */
    float *zmip;               /* the nearest depth in blocks of 2^L pixels
                                  (build_nearest), level L from loff[L] */
    size_t loff[MAX_LEVELS];
    int lw[MAX_LEVELS], lh[MAX_LEVELS], nlevels;
} recon;

/* Where pixel gp (of the whole image, row-major) has its first sample,
 * and how many it has. */
static inline size_t pix_first(const recon *rc, size_t gp)
{
    return rc->first ? rc->first[gp] : gp * (size_t)rc->spp;
}

static inline int pix_count(const recon *rc, size_t gp)
{
    return rc->first ? (int)(rc->first[gp + 1] - rc->first[gp]) : rc->spp;
}

/* The one of the n samples s whose lens point lies nearest lens point l
 * (the first of equals). */
static inline int nearest_lens(const dof_lf_sample *s, int n, const double l[2])
{
    double best = INFINITY;
    int j, nearest = 0;
    for (j = 0; j < n; j++) {
        double dx = s[j].lx - l[0], dy = s[j].ly - l[1], d = dx * dx + dy * dy;
        if (d < best) {
            best = d;
            nearest = j;
        }
    }
    return nearest;
}

/* The band's buffer of pixel gp's own depths (own: sorted by
 * classify_pixel). */
static inline float *own_depths(const recon *rc, size_t gp)
{
    return rc->own + (pix_first(rc, gp) - rc->own0);
}

/* Half the side, in cells, of the square a sample of weight w covers:
 * its share of a pixel, w / spp px^2 (box_add). */
static inline double square_half(const recon *rc, double w)
{
    return sqrt(w / rc->spp) * rc->cells / 2;
}

/* The shift of depth z (dof_reconstruct_shift, with the band's pitch):
 * px a metre of lens offset. */
static inline double depth_shift(const recon *rc, double z)
{
    return (1.0 / z - rc->cam->inv_focus) / rc->pitch;
}

/* How far (px) a surface at depth z moves between the lens's extremes:
 * the blur of its edge. */
static inline double edge_blur(const recon *rc, double z)
{
    return fabs(depth_shift(rc, z)) * 2.0 * rc->lmax;
}

/* The band's work before its views (reconstruct_classify.c): every
 * sample's shift, the band's buffers, each pixel's kind and own front,
 * the tiers' views, the border's shares and each pixel's tier. */
dof_status dof__recon_prepare(recon *rc);

/* The kind a pixel's own samples give it (reconstruct_classify.c; s its n
 * samples, shift[k] sample k's shift, 0 where it cannot move; 4 where
 * they see more than most surfaces; own: room for n depths, left sorted
 * where the kind is 0 or 4). */
unsigned char dof__recon_own_kind(const dof_lf_sample *s, const float *shift, const float *vshift,
                                  int n, double lmax,
                                  double sharp_px, const same_rule *rule, int most, float *own);

/* The views' lens points, views of them from the seed, into out (x, y
 * pairs, metres on the lens). */
void dof__recon_view_points(const dof_camera *cam, int views, uint64_t seed, double *out);

/* The means over the neighbours of pixel (x, y) of their least and
 * greatest shifts (crange: two a pixel), into c0 and c1. */
void dof__recon_neighbour_shifts(const float *crange, int w, int h, int x, int y, double *c0,
                                 double *c1);

/* The coverage factor of sample s, whose shift is c (reconstruct_seen.c):
 * 1 over the share of the lens that sees its point, at most SEEN_CAP; 1
 * for a sample that cannot move or that no ray hit. */
float dof__recon_window_weight(recon *rc, const dof_lf_sample *s, double vc);
float dof__recon_seen_weight(recon *rc, const dof_lf_sample *s, double c);
/* The band's buffers for it (rc->seen and what the probes read), the
 * first time a splat list is made. */
dof_status dof__recon_seen_init(recon *rc);

/* A pixel's spp samples' radiance summed into sum, all of them or (t not
 * NULL) those whose lens points would show what was not traced; how many. */
int dof__recon_own_sum(const dof_lf_sample *s, int spp, const border_test *t, double sum[3]);
/* Pixel p of the band (at x, y of the image), resolved from its views into v, with
 * its nearest surface's coverage taken from the rays within reach
 * (reconstruct_cover.c): v gains (a_rays - a_views) (front - beside). */
void dof__recon_cover(const recon *rc, size_t p, int x, int y, double v[3]);
/* The least-squares plane of the radiance of a surface (depths z .. zfar)
 * over the samples of pixel gp and its neighbours, seen from the lens
 * centre (reconstruct_classify.c): its gradient, the radiance's range and
 * the share of its variance left; 0 where undetermined. */
int dof__recon_plane(const recon *rc, size_t gp, float z, float zfar, float gr[6], float lo[3], float hi[3],
                     float fit[3]);
/* The variance of the mean of n samples' radiance (the unbiased sample
 * variance of R, G and B over n, averaged over the three) into *v; 0 (and
 * *v untouched) where it tells none: n < 2, or a radiance saturated to
 * FLT_MAX. */
int dof__recon_mean_variance(const dof_lf_sample *s, int n, double *v);

/* dof__recon_own_sum over the pixels at Chebyshev distance ring from
 * (x, y) (pixel p's samples from first[p], or p spp when first is NULL);
 * how many. */
int dof__recon_ring_sum(const dof_lf_sample *samples, const size_t *first, int w, int h, int spp,
                        int x, int y, int ring, const border_test *t, double sum[3]);

/* The cell of each of the splat list's n samples in the view from lens
 * point (lv0, lv1), into cid (dump where it lands outside the grid). */
void dof__recon_splat_cells(size_t n, size_t nmax, const float *spx, double lv0, double lv1,
                            int cells, double cx0, double cy0, double cw, double ch, int32_t cwn,
                            int32_t dump, int32_t *cid, float *fo);

/* A splat list and the grids it is splatted into: the samples' (rc->sp)
 * into frs and bks, or what flat mirrors show (rc->csp) into cfrs and
 * cbks. */
typedef struct splat_src {
    const splat *sp;
    const float *spx;
    size_t n, nmax;
    const unsigned char *cweighted;
    layer *frs, *bks;
    layer *b2s;               /* the third layers, or NULL (two a cell) */
    float *fos;               /* first order's offsets of the fronts, or NULL */
} splat_src;

/* reconstruct_splat.c: the cells tier t's views must fill marked in
 * rc->needed and listed (0 when the tier has no resolved pixel); the
 * band's splat list for the tier's tv views vl; and the splat of a list
 * into the grids of nv views from lens points lv (at most rc->ngrid). */
int dof__recon_mark_needed(recon *rc, int t);
dof_status dof__recon_splat_list(recon *rc, const double *vl, int tv);
void dof__recon_views_splat(recon *rc, const splat_src *src, const double (*lv)[2], int nv);

#endif
