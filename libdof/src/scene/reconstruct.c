/* Reconstruction: the traced samples forward-warped into a set of virtual
 * lens points by the thin-lens rule, depth-buffered per sub-pixel cell, and
 * averaged over the views (dof_scene.h; docs/reconstruction.md has the
 * derivation and the choices).  This file holds the views' passes: the
 * cells' layers, the splat list, each view's splat and resolve, and the
 * pixels' values; reconstruct_classify.c the work before them. */
#include "reconstruct_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

/* the cells a view's splat fetches ahead of the sample it joins */
#if defined(__GNUC__) || defined(__clang__)
#define PREFETCH(p) __builtin_prefetch((p), 1)
#else
#define PREFETCH(p) ((void)0)
#endif
#define PREFETCH_AHEAD 24

/* a front over alpha and what lies behind over the rest; radiance summed
 * into floats may have saturated to infinity, which must not become NaN */
static double mix(double a, double front, double behind)
{
    double v = a == 1.0 ? front : a * front + (1 - a) * behind;
    return isnan(v) ? front : v;
}

/* a pixel's radiance into a float: never negative (alpha above 1 may
 * overshoot), saturated at the float range */
static float to_pixel(double v)
{
    return v > FLT_MAX ? FLT_MAX : v > 0 ? (float)v : 0.0f;
}

static void layer_set(layer *l, const splat *s)
{
    l->z = l->zfar = s->z;
    l->r = s->r * s->w;
    l->g = s->g * s->w;
    l->b = s->b * s->w;
    l->w = s->w;
    l->cover = s->cover;
    l->n = 1 | s->fixed;
}

/* Joins a sample to a layer if it is the same surface; 1 if it did. */
static int layer_join(layer *l, const splat *s, const same_rule *m)
{
    /* a slanted surface grows the layer from either end */
    if (!(s->z >= l->z && s->z <= l->zfar) && !same_surface(m, s->z, l->z) &&
        !same_surface(m, s->z, l->zfar))
        return 0;
    if (s->z < l->z)
        l->z = s->z;
    if (s->z > l->zfar)
        l->zfar = s->z;
    l->r += s->r * s->w;
    l->g += s->g * s->w;
    l->b += s->b * s->w;
    l->w += s->w;
    l->cover += s->cover;
    l->n = (l->n + 1) | s->fixed;
    return 1;
}

/* Adds a sample to a cell: the front's surface joins it; a nearer surface
 * becomes the front and the old front the layer behind; behind it, the
 * nearest surface is kept in b and, where b2 is given (a band with pixels
 * that see three surfaces), the next one in b2; farther ones are hidden.
 * f and b hold the same whether b2 is given or not.  What became of the
 * front: JOINED, SET (the sample alone), or 0 (the sample went behind
 * it). */
enum { FRONT_JOINED = 1, FRONT_SET = 2 };
static ALWAYS_INLINE int cell_add(layer *f, layer *b, layer *b2, const splat *s, const same_rule *m)
{
    if (COUNT(*f) && s->z >= f->z && s->z <= f->zfar) {
        /* within the front's depth range: layer_join's first case, the
         * common one, without the call */
        f->r += s->r * s->w;
        f->g += s->g * s->w;
        f->b += s->b * s->w;
        f->w += s->w;
        f->cover += s->cover;
        f->n = (f->n + 1) | s->fixed;
        return FRONT_JOINED;
    } else if (!COUNT(*f)) {
        layer_set(f, s);
        return FRONT_SET;
    } else if (layer_join(f, s, m)) {
        return FRONT_JOINED;
    } else if (s->z < f->z) {
        if (b2)
            *b2 = *b;
        *b = *f;
        layer_set(f, s);
        return FRONT_SET;
    } else if (!COUNT(*b) || (s->z < b->z && !same_surface(m, s->z, b->z))) {
        if (b2 && COUNT(*b))
            *b2 = *b;
        layer_set(b, s);
    } else if (!layer_join(b, s, m) && b2) {
        /* the third surface: nearer ones than it kept, farther hidden */
        if (!COUNT(*b2) || (s->z < b2->z && !same_surface(m, s->z, b2->z)))
            layer_set(b2, s);
        else
            layer_join(b2, s, m);
    }
    return 0;
}

/* cell_add for a sample of weight 1 (every sample of a uniform render):
 * the same sums without the products by 1, which change no bit */
static ALWAYS_INLINE int cell_add_unit(layer *f, layer *b, layer *b2, const splat *s, const same_rule *m)
{
    if (COUNT(*f) && s->z >= f->z && s->z <= f->zfar) {
        f->r += s->r;
        f->g += s->g;
        f->b += s->b;
        f->w += 1.0f;
        f->cover += s->cover;
        f->n = (f->n + 1) | s->fixed;
        return FRONT_JOINED;
    }
    return cell_add(f, b, b2, s, m);
}

/* First order: the front of a cell whose offsets are fo (x, y) took
 * (how, cell_add's) a sample of weight w that landed (dx, dy) cells from
 * the cell's centre. */
static ALWAYS_INLINE void front_offset(float *fo, int how, float w, float dx, float dy)
{
    if (how == FRONT_JOINED) {
        fo[0] += dx * w;
        fo[1] += dy * w;
    } else if (how == FRONT_SET) {
        fo[0] = dx * w;
        fo[1] = dy * w;
    }
}

/* The share of a pixel's own samples (their depths sorted, n of them) at
 * or before the surface at depth z: nearer, or the same surface (which,
 * beyond z, holds for a prefix of the farther depths). */
static double own_cover(const float *z_sorted, int n, double z, const same_rule *m)
{
    int lo = 0, hi = n;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (z_sorted[mid] <= z || same_surface(m, z_sorted[mid], z))
            lo = mid + 1;
        else
            hi = mid;
    }
    return (double)lo / n;
}

/* The neighbours of a cell inside a surface's image in a view that may
 * lack the surface in front (empty, or showing what lies behind it) where
 * a cell expects few samples, INSIDE_EXPECT (spp / cells^2) or fewer: a
 * neighbour inside the image then holds none of the surface's samples one
 * time in e^INSIDE_EXPECT (150) or more often.  A straight edge through a
 * cell leaves at least three of its neighbours on or beyond it.  With
 * more samples a neighbour without the surface marks its edge, and none
 * may.  None may either where the surface's layers hold parts of squares
 * half a cell wide or more (HEAVY_BIT), which carry its image past its
 * edge. */
#define INSIDE_OTHERS 2
#define INSIDE_EXPECT 5.0

/* 1 when f's surface and a neighbour's front g are one surface (f's
 * depth range meets g's, or either end is the same surface) */
static int same_front(const layer *f, const layer *g, const same_rule *m)
{
    return (g->z <= f->zfar && g->zfar >= f->z) || same_surface(m, g->z, f->z) ||
           same_surface(m, g->zfar, f->zfar);
}

/* 1 when cell ci lies inside the image of the surface of f in this view
 * (a view is a pinhole image, its edges are sharp), which then covers all
 * of it: none of its eight neighbours has something nearer in front, and
 * all but at most `others` (0 or INSIDE_OTHERS) have f's surface there,
 * the others being empty or showing what lies behind it.  A cell's sample
 * count there only adds noise to a coverage that is 1; a cell on the
 * surface's edge has more neighbours without it. */
static int front_inside(const layer *fr, size_t ci, size_t cw, const layer *f, const same_rule *m,
                        int others)
{
    const ptrdiff_t w = (ptrdiff_t)cw;
    const ptrdiff_t d[8] = {-w - 1, -w, -w + 1, -1, 1, w - 1, w, w + 1};
    uint32_t heavy = f->n & HEAVY_BIT;
    int k, lack = 0;
    for (k = 0; k < 8; k++) {
        const layer *g = &fr[(ptrdiff_t)ci + d[k]];
        if (COUNT(*g) && same_front(f, g, m)) {
            heavy |= g->n & HEAVY_BIT;
            continue;
        }
        if ((COUNT(*g) && g->z < f->z) || ++lack > others)
            return 0;
    }
    return !lack || !heavy;
}

/* 1 when cell ci lies inside the image of the nearest surface in front of
 * its eight neighbours (front_inside): their fronts on it pooled into
 * *pool (depth range, radiance and weight summed, counts and the
 * cannot-move, window and plain bits). */
static int surface_around(const layer *fr, size_t ci, size_t cw, const same_rule *m, int others,
                          layer *pool)
{
    const ptrdiff_t w = (ptrdiff_t)cw;
    const ptrdiff_t d[8] = {-w - 1, -w, -w + 1, -1, 1, w - 1, w, w + 1};
    const layer *g0 = NULL;
    uint32_t n = 0, fixed = 0;
    int k;
    for (k = 0; k < 8; k++) {
        const layer *g = &fr[(ptrdiff_t)ci + d[k]];
        if (COUNT(*g) && (!g0 || g->z < g0->z))
            g0 = g;
    }
    if (!g0 || !front_inside(fr, ci, cw, g0, m, others))
        return 0;
    *pool = *g0;
    pool->r = pool->g = pool->b = pool->w = pool->cover = 0;
    for (k = 0; k < 8; k++) {
        const layer *g = &fr[(ptrdiff_t)ci + d[k]];
        if (!COUNT(*g) || !same_front(g0, g, m))
            continue;
        pool->z = g->z < pool->z ? g->z : pool->z;
        pool->zfar = g->zfar > pool->zfar ? g->zfar : pool->zfar;
        pool->r += g->r;
        pool->g += g->g;
        pool->b += g->b;
        pool->w += g->w;
        pool->cover += g->cover;
        n += COUNT(*g);
        fixed |= g->n & (FIXED_BIT | PORTAL_BIT | PLAIN_BIT);
    }
    pool->n = n | fixed;
    return 1;
}

/* 1 when cell ci, whose front f is a farther surface, lies inside the
 * image of a nearer one (surface_around; none of its depths the same
 * surface as f's nearest): only samples of what lies behind that surface
 * reached the cell.  The nearer surface pooled into *pool. */
static ALWAYS_INLINE int nearer_around(const layer *fr, size_t ci, size_t cw, const layer *f,
                                       const same_rule *m, int others, layer *pool)
{
    /* three neighbours first: inside a nearer surface's image at least one
     * of them has it in front, and in the common case each is f's own */
    const layer *g[3] = {&fr[ci - 1], &fr[ci + 1], &fr[ci - cw]};
    int k, near = 0;
    for (k = 0; k < 3; k++)
        near |= COUNT(*g[k]) && g[k]->zfar < f->z && !same_surface(m, g[k]->zfar, f->z);
    return near && surface_around(fr, ci, cw, m, others, pool) && pool->zfar < f->z &&
           !same_surface(m, pool->zfar, f->z);
}

/* No surface: what farthest_around gives where its eight neighbours are
 * all empty. */
static const layer no_layer = {0, 0, 0, 0, 0, 0, 0, 0};

/* The farthest surface among the eight neighbours of cell ci (a cell that
 * a resolved pixel reads: never on the grid's outer ring, so all eight
 * exist), the first of equals in row order: what a cell's uncovered part
 * shows when no sample behind its front reached it.  Asked for only where
 * the pixel's value reads it. */
static const layer *farthest_around(const layer *fr, const layer *bk, size_t ci, size_t cw)
{
    const ptrdiff_t w = (ptrdiff_t)cw;
    const ptrdiff_t d[8] = {-w - 1, -w, -w + 1, -1, 1, w - 1, w, w + 1};
    const layer *best = &no_layer;
    int k;
    for (k = 0; k < 8; k++) {
        const ptrdiff_t q = (ptrdiff_t)ci + d[k];
        const layer *l = COUNT(bk[q]) ? &bk[q] : &fr[q];
        if (COUNT(*l) && (!COUNT(*best) || l->z > best->z))
            best = l;
    }
    return best;
}

/* The parameters derived from the options and the camera. */
static void recon_params(recon *rc, const dof_camera *cam, const dof_lf_sample *samples, int spp,
                         const dof_reconstruct_options *o, int y0, int y1, float *rgbz, size_t stride,
                         dof_reconstruct_stats *stats)
{
    rc->cam = cam;
    rc->samples = samples;
    rc->spp = spp;
    rc->o = *o;
    rc->y0 = y0;
    rc->y1 = y1;
    rc->rgbz = rgbz;
    rc->stride = stride;
    rc->stats = stats;
    /* o has its defaults filled in (dof_reconstruct_defaults) */
    rc->views = o->views;
    rc->maxv = o->max_views;
    rc->cells = o->cells;
    rc->tol = o->depth_tolerance;
    rc->sharp_px = o->sharp_px;
    /* the farthest a lens point lies from the centre: a square's corner */
    rc->lmax = lens_reach(cam);
    rc->rule = surface_rule(cam, rc->tol);
    rc->expect = (double)spp / (rc->cells * rc->cells);
    rc->inside_others = rc->expect <= INSIDE_EXPECT ? INSIDE_OTHERS : 0;
    rc->w = (size_t)cam->width;
    rc->npx = rc->w * (size_t)cam->height;
    rc->first = o->first;
    rc->ns = o->first ? o->first[rc->npx] : rc->npx * (size_t)spp;
    rc->own0 = o->first ? o->first[(size_t)y0 * rc->w] : (size_t)y0 * rc->w * (size_t)spp;
    rc->pitch = sqrt(vdot(cam->dpx, cam->dpx));
    rc->sx0 = o->stats_x0 || o->stats_x1 ? o->stats_x0 : 0;
    rc->sx1 = o->stats_x0 || o->stats_x1 ? o->stats_x1 : cam->width;
}

/* The stats a pixel of column x is counted in: NULL outside the columns
 * asked for. */
static dof_reconstruct_stats *stats_at(const recon *rc, int x)
{
    return x >= rc->sx0 && x < rc->sx1 ? rc->stats : NULL;
}

/* The cells a view of tier t must fill: those of the pixels that are
 * resolved (not kept at their own mean; marked 2) and, for the surface
 * around a cell, a ring of one cell around them (1).  Samples landing
 * elsewhere are never read, so dropping them changes no bit.  Those pixels
 * (plist, in the pixels' order) and those cells (nlist, in the cells'
 * order) are listed too: each view clears and resolves them alone, so a
 * tier of few pixels costs a view a few cells, not the band's every cell.
 * 0 when the tier has no such pixel. */
static int mark_needed(recon *rc, int t)
{
    const size_t w = rc->w;
    const int cells = rc->cells;
    const size_t cwi = w * (size_t)cells + 2;
    unsigned char *needed = rc->needed;
    size_t ci;
    int x, y;
    rc->npl = rc->nneed = 0;
    for (y = 0; y < (int)rc->bh; y++)
        for (x = 0; x < rc->cam->width; x++) {
            const size_t p = (size_t)y * w + (size_t)x;
            int cy, cx;
            if (rc->fallback[p] || rc->tier[p] != t)
                continue;
            rc->plist[rc->npl++] = (int32_t)p;
            for (cy = 0; cy <= cells + 1; cy++)
                for (cx = 0; cx <= cells + 1; cx++) {
                    int own_cell = cy >= 1 && cy <= cells && cx >= 1 && cx <= cells;
                    ci = ((size_t)y * cells + (size_t)cy) * cwi + (size_t)x * cells + (size_t)cx;
                    if (own_cell)
                        needed[ci] = 2;
                    else if (!needed[ci])
                        needed[ci] = 1;
                }
        }
    for (ci = 0; ci < rc->nc; ci++)
        if (needed[ci])
            rc->nlist[rc->nneed++] = (int32_t)ci;
    return rc->npl > 0;
}

/* 1 when sample s, whose shift is c, may land in a needed cell in a view
 * whose lens coordinates lie in [lxa, lxb] x [lya, lyb]: the box of cells
 * it spans over them, grown by margin cells on every side (the square a
 * weighted sample covers, box_add), holds a needed one (the summed-area
 * table sat). */
static int lands_needed(const recon *rc, const dof_lf_sample *s, double c, double lxa, double lxb,
                        double lya, double lyb, double margin)
{
    const int cells = rc->cells;
    const size_t cwi = rc->w * (size_t)cells + 2, chi = rc->bh * (size_t)cells + 2;
    const double cx0 = -1, cy0 = (double)rc->y0 * cells - 1;
    const double cw = (double)cwi, ch = (double)chi;
    const int32_t *sat = rc->sat;
    /* the same expressions as the splat's, at the extremes */
    double qa = ((double)s->px + ((double)s->lx - lxa) * c) * cells - cx0;
    double qb = ((double)s->px + ((double)s->lx - lxb) * c) * cells - cx0;
    double ra = ((double)s->py + (lya - (double)s->ly) * c) * cells - cy0;
    double rb = ((double)s->py + (lyb - (double)s->ly) * c) * cells - cy0;
    double xlo = (qa < qb ? qa : qb) - margin, xhi = (qa < qb ? qb : qa) + margin;
    double ylo = (ra < rb ? ra : rb) - margin, yhi = (ra < rb ? rb : ra) + margin;
    size_t x0c, x1c, y0c, y1c;
    if (!(xhi >= 0 && xlo < cw && yhi >= 0 && ylo < ch))
        return 0;
    x0c = xlo < 0 ? 0 : (size_t)xlo;
    x1c = xhi >= cw ? cwi - 1 : (size_t)xhi;
    y0c = ylo < 0 ? 0 : (size_t)ylo;
    y1c = yhi >= ch ? chi - 1 : (size_t)yhi;
    return sat[(y1c + 1) * (cwi + 1) + x1c + 1] - sat[y0c * (cwi + 1) + x1c + 1] -
           sat[(y1c + 1) * (cwi + 1) + x0c] + sat[y0c * (cwi + 1) + x0c] != 0;
}

/* Sample s at depth z, moved by shift c, appended to a splat list (its
 * arrays sp and spx of stride nmax, *np entries, the chunks holding a
 * weight other than 1 marked in cweighted) with its weight, its coverage
 * factor and the layer bits it brings: what the splat reads of it. */
static void list_append(splat *sp, float *spx, size_t nmax, size_t *np, unsigned char *cweighted,
                        const dof_lf_sample *s, float z, float c, float weight, float seen,
                        uint32_t bits)
{
    const size_t nsp = *np;
    splat *t;
    spx[nsp] = s->px;
    spx[nsp + nmax] = s->py;
    spx[nsp + 2 * nmax] = s->lx;
    spx[nsp + 3 * nmax] = s->ly;
    spx[nsp + 4 * nmax] = c;
    t = &sp[(*np)++];
    t->z = z;
    t->r = s->r;
    t->g = s->g;
    t->b = s->b;
    t->w = weight;
    t->cover = weight * seen;
    t->fixed = bits;
    if (weight != 1.0f)
        cweighted[nsp / SPLAT_CHUNK] = 1;
}

/* Sample s, whose shift is c, appended to the samples' splat list with its
 * weight and its coverage factor (dof__recon_seen_weight). */
static void splat_append(recon *rc, const dof_lf_sample *s, float c, float weight, float seen)
{
    list_append(rc->sp, rc->spx, rc->nmax, &rc->nsp, rc->cweighted, s, s->z, c, weight, seen,
                dof__recon_fixed(s) ? FIXED_BIT : dof__recon_mirror(s) ? PORTAL_BIT : PLAIN_BIT);
}

/* What flat mirror's sample s shows, moved by its shift vc, appended to
 * the content list (at its depth zv; its coverage factor
 * dof__recon_window_weight's). */
static void content_append(recon *rc, const dof_lf_sample *s, float vc, float weight)
{
    list_append(rc->csp, rc->cspx, rc->ncmax, &rc->ncsp, rc->ccweighted, s, s->zv, vc, weight,
                dof__recon_window_weight(rc, s, vc), PLAIN_BIT);
}

/* Sample k of the spp that stand in for pixel gp = (x, y) when it has
 * only n < spp samples of its own (s, their shifts sc): a lens point and
 * an image position of its own (rank-1 lattices over the lens and the
 * pixel, shifted by numbers drawn from the seed and the pixel), and the
 * depth and shift of the pixel's own sample whose lens point is nearest;
 * its radiance that sample's, moved along the surface's gradient pl (a
 * least-squares plane, dof__recon_plane's, or NULL) from the point that
 * sample sees to the point the stand-in does, within the range of the
 * radiance the plane was fitted to.
 * Moved into a view, a pixel's few samples land far apart (each by its
 * own lens point's offset from the view's), and a surface seen by one
 * sample a pixel is a scatter of points there, holes between them that
 * show what lies behind; spp of these, as a uniform render's stratified
 * samples would, cover it.  Exact where the pixel sees one surface of one
 * radiance from the whole lens (the adaptive plan's one-sample pixels),
 * and to first order where that radiance is a plane over the pixel and
 * its neighbours (docs/reconstruction.md, "Stand-ins on smooth shading").
 * Only such pixels take stand-ins (splat_list): where the radiance steps
 * across what the depths call one surface (a far card's edge over the
 * background, a shadow, a texture), a stand-in copying the sample nearest
 * its lens point shows the step at the wrong lens points, and the pixel's
 * own samples are splatted as squares of their share instead. */
/* the share of the radiance's variance a plane may leave unexplained and
 * still stand for the radiance around a pixel (docs/reconstruction.md) */
#define PLANE_FIT 0.1
typedef struct plane_fit {
    float gr[6];      /* d/dx, d/dy of R, G, B over u (px) */
    float lo[3], hi[3];
    float fit[3];     /* the share of the variance it leaves */
} plane_fit;

/* 1 when the plane pl leaves at most PLANE_FIT of each channel's variance
 * (or the channel has one radiance) */
static int planar(const plane_fit *pl)
{
    int q;
    for (q = 0; q < 3; q++)
        if (pl->hi[q] > pl->lo[q] && !(pl->fit[q] <= PLANE_FIT))
            return 0;
    return 1;
}

static void stand_in(const recon *rc, size_t gp, int k, const dof_lf_sample *s, const float *sc,
                     int n, const plane_fit *pl, dof_lf_sample *out, float *c)
{
    const int spp = rc->spp;
    uint64_t h = dof_hash64(rc->o.seed ^ (0xd1b54a32d192ed03ull * (uint64_t)(gp + 1)));
    double s1 = (double)(h >> 11) * 0x1p-53, s2 = (double)(dof_hash64(h + 1) >> 11) * 0x1p-53;
    double s3 = (double)(dof_hash64(h + 2) >> 11) * 0x1p-53, s4 = (double)(dof_hash64(h + 3) >> 11) * 0x1p-53;
    double l[2];
    int nearest;
    dof_camera_lens_point(rc->cam, fmod((k + 0.5) / spp + s1, 1.0), fmod(k * 0.61803398874989485 + s2, 1.0), l);
    nearest = nearest_lens(s, n, l);
    *out = s[nearest];
    out->lx = (float)l[0];
    out->ly = (float)l[1];
    out->px = (float)((double)(gp % rc->w) + fmod(k * 0.75487766624669276 + s3, 1.0));
    out->py = (float)((double)(gp / rc->w) + fmod(k * 0.56984029099805327 + s4, 1.0));
    *c = sc[nearest];
    /* the plane is the plain samples' (dof__recon_plane): not what a
     * mirror shows, nor what cannot move */
    if (pl && !dof__recon_mirror(out) && !dof__recon_fixed(out)) {
        double u[2], us[2], du, dv;
        float *rgb[3];
        int q;
        /* from the point its sample sees to its own */
        centre_view(out, *c, u);
        centre_view(&s[nearest], *c, us);
        du = u[0] - us[0];
        dv = u[1] - us[1];
        rgb[0] = &out->r;
        rgb[1] = &out->g;
        rgb[2] = &out->b;
        for (q = 0; q < 3; q++) {
            double v;
            if (!(pl->hi[q] > pl->lo[q]))
                continue;   /* one radiance: the sample's own bits */
            v = *rgb[q] + pl->gr[2 * q] * du + pl->gr[2 * q + 1] * dv;
            *rgb[q] = (float)(v < pl->lo[q] ? pl->lo[q] : v > pl->hi[q] ? pl->hi[q] : v);
        }
    }
}

/* 1 when pixel gp = (x, y) and its eight neighbours all see one surface:
 * the nearest and farthest depth among their samples (into *zlo, *zhi)
 * are one by the layers' rule.  A pixel of few samples there sees that
 * surface from its whole lens (its own samples cannot tell: one sample
 * always sees one surface, on a blurred edge as well). */
static int flat_around(const recon *rc, size_t gp, float *zlo, float *zhi)
{
    const int x = (int)(gp % rc->w), y = (int)(gp / rc->w);
    float lo = rc->zrange[2 * gp], hi = rc->zrange[2 * gp + 1];
    int nx, ny;
    for (ny = y - 1; ny <= y + 1; ny++)
        for (nx = x - 1; nx <= x + 1; nx++) {
            size_t q;
            if (nx < 0 || ny < 0 || nx >= rc->cam->width || ny >= rc->cam->height)
                continue;
            q = (size_t)ny * rc->w + (size_t)nx;
            lo = rc->zrange[2 * q] < lo ? rc->zrange[2 * q] : lo;
            hi = rc->zrange[2 * q + 1] > hi ? rc->zrange[2 * q + 1] : hi;
        }
    *zlo = lo;
    *zhi = hi;
    return lo == hi || same_surface(&rc->rule, lo, hi);
}

/* The band's splat list for the tv views vl: every sample that lands in a
 * needed cell in at least one view, in the samples' order (a cell's layers
 * depend on the order its samples arrive in), with what the splat reads of
 * it; and the cell index of each.  A sample's cell coordinate is a
 * monotone function of the view's lens coordinate (each rounded operation
 * is monotone), so over all views it lies between its values at the
 * views' extreme lens coordinates; a sample whose box of cells holds no
 * needed cell (a summed-area table of them) lands nothing any view
 * reads. */
static dof_status splat_list(recon *rc, const double *vl, int tv)
{
    const size_t w = rc->w, cwi = w * (size_t)rc->cells + 2, chi = rc->bh * (size_t)rc->cells + 2;
    const int y0 = rc->y0, y1 = rc->y1;
    const unsigned char *needed = rc->needed;
    double lxa = vl[0], lxb = vl[0], lya = vl[1], lyb = vl[1];
    int32_t *sat;
    size_t row, u, v, i, gp;
    int j;
    for (j = 1; j < tv; j++) {
        lxa = vl[2 * j] < lxa ? vl[2 * j] : lxa;
        lxb = vl[2 * j] > lxb ? vl[2 * j] : lxb;
        lya = vl[2 * j + 1] < lya ? vl[2 * j + 1] : lya;
        lyb = vl[2 * j + 1] > lyb ? vl[2 * j + 1] : lyb;
    }
    if (!rc->seen && dof__recon_seen_init(rc) != DOF_OK)
        return DOF_ERR_NO_MEMORY;
    sat = rc->sat = calloc((cwi + 1) * (chi + 1), sizeof *rc->sat);
    rc->sp = malloc((rc->nmax ? rc->nmax : 1) * sizeof *rc->sp);
    rc->cweighted = calloc(rc->nmax / SPLAT_CHUNK + 1, 1);
    rc->spx = malloc(5 * (rc->nmax ? rc->nmax : 1) * sizeof *rc->spx);
    if (!sat || !rc->sp || !rc->spx || !rc->cweighted)
        return DOF_ERR_NO_MEMORY;
    if (rc->ncmax) {
        rc->csp = malloc(rc->ncmax * sizeof *rc->csp);
        rc->ccweighted = calloc(rc->ncmax / SPLAT_CHUNK + 1, 1);
        rc->cspx = malloc(5 * rc->ncmax * sizeof *rc->cspx);
        if (!rc->csp || !rc->cspx || !rc->ccweighted)
            return DOF_ERR_NO_MEMORY;
    }
    for (v = 0; v < chi; v++)
        for (u = 0; u < cwi; u++)
            sat[(v + 1) * (cwi + 1) + u + 1] = sat[v * (cwi + 1) + u + 1] +
                                               sat[(v + 1) * (cwi + 1) + u] -
                                               sat[v * (cwi + 1) + u] + (needed[v * cwi + u] != 0);
    for (row = (size_t)rc->sy0; row < (size_t)rc->sy1; row++) {
        /* a source row whose samples all move less than its distance from
         * the band (with the bound the band's reach uses) lands nothing in
         * it */
        double rr = rc->rowmax[row] * 2.0 * sqrt(2.0) * rc->cam->lens_radius + 2.0 +
                    (rc->first ? 1.0 : 0.0);   /* and a weighted square's half side */
        if ((double)row + rr < y0 || (double)row - rr > y1)
            continue;
        for (gp = row * w; gp < (row + 1) * w; gp++) {
            /* each sample stands for 1/n of its pixel: spp / n of the
             * 1/spp a sample of a uniform render does (exactly 1 there);
             * a pixel of fewer is splatted as spp stand-ins of weight 1 */
            const int n = pix_count(rc, gp);
            const float weight = rc->first && n != rc->spp ? (float)((double)rc->spp / n) : 1.0f;
            const double margin = weight != 1.0f ? square_half(rc, weight) + 1 : 0;
            const size_t first = pix_first(rc, gp), last = first + (size_t)n;
            float zlo, zhi;
            plane_fit pl;
            int hasg = 0;
            /* stand-ins where the neighbourhood sees one surface whose
             * radiance is a plane (or too few samples to tell) */
            if (n < rc->spp && flat_around(rc, gp, &zlo, &zhi) &&
                (!(hasg = dof__recon_plane(rc, gp, zlo, zhi, pl.gr, pl.lo, pl.hi, pl.fit)) || planar(&pl))) {
                int k;
                for (k = 0; k < rc->spp; k++) {
                    dof_lf_sample t;
                    float c;
                    stand_in(rc, gp, k, rc->samples + first, rc->shift + first, n, hasg ? &pl : NULL, &t, &c);
                    if (lands_needed(rc, &t, c, lxa, lxb, lya, lyb, 0))
                        splat_append(rc, &t, c, 1.0f, dof__recon_seen_weight(rc, &t, c));
                    if (dof__recon_mirror(&t)) {
                        const float vc = (float)depth_shift(rc, t.zv);
                        if (lands_needed(rc, &t, vc, lxa, lxb, lya, lyb, 0))
                            content_append(rc, &t, vc, 1.0f);
                    }
                }
                continue;
            }
            for (i = first; i < last; i++) {
                float *seen = &rc->seen[i - rc->seen0];
                if (dof__recon_mirror(&rc->samples[i]) &&
                    lands_needed(rc, &rc->samples[i], rc->vshift[i], lxa, lxb, lya, lyb, margin))
                    content_append(rc, &rc->samples[i], rc->vshift[i], weight);
                if (!lands_needed(rc, &rc->samples[i], rc->shift[i], lxa, lxb, lya, lyb, margin))
                    continue;
                /* the same for every tier: worked out once */
                if (*seen == 0.0f)
                    *seen = dof__recon_seen_weight(rc, &rc->samples[i], rc->shift[i]);
                splat_append(rc, &rc->samples[i], rc->shift[i], weight, *seen);
            }
        }
    }
    free(rc->sat);
    rc->sat = NULL;
    rc->cidx = malloc((size_t)rc->ngrid * (SPLAT_CHUNK + PREFETCH_AHEAD) * sizeof *rc->cidx);
    if (rc->fos)
        rc->cfo = malloc((size_t)rc->ngrid * 2 * SPLAT_CHUNK * sizeof *rc->cfo);
    if (!rc->cidx || (rc->fos && !rc->cfo))
        return DOF_ERR_NO_MEMORY;
    return DOF_OK;
}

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

/* Splat sample i of the list, which stands for more (or less) of its
 * pixel than a uniform sample (a pixel of an adaptive render with fewer
 * samples than spp), over the cells its share of the pixel covers when
 * moved to lens point lv: a square of its area, 1/n px^2, about its
 * moved position, each covered cell taking the part of its weight that
 * falls in it.  Spread so, a pixel traced once where nothing varies still
 * covers the cells its whole area moves to, not one cell at full weight
 * and its neighbours at none. */
static void box_add(recon *rc, const splat_src *src, size_t i, const double lv[2], double cw,
                    double ch, int32_t cwn, layer *fr, layer *bk, layer *b2, float *fo)
{
    const size_t nmax = src->nmax;
    const float *spx = src->spx;
    const splat *sp = &src->sp[i];
    const int cells = rc->cells;
    double c = spx[i + 4 * nmax];
    /* in cells of the whole image, not of the band's grid: the grid's
     * origin would enter the roundings of the overlaps, and the band must
     * change no bit */
    double qx = ((double)spx[i] + ((double)spx[i + 2 * nmax] - lv[0]) * c) * cells;
    double qy = ((double)spx[i + nmax] + (lv[1] - (double)spx[i + 3 * nmax]) * c) * cells;
    double h = square_half(rc, sp->w), side = 2 * h;
    double x0 = qx - h, x1 = qx + h, y0 = qy - h, y1 = qy + h;
    /* the grid's cell (u, v) is the image's (u - 1, v + gy) */
    const double gy = (double)rc->y0 * cells - 1;
    double lx = x0 > -1 ? x0 : -1, hx = x1 < cw - 1 ? x1 : cw - 1;
    double ly = y0 > gy ? y0 : gy, hy = y1 < gy + ch ? y1 : gy + ch;
    double ix, iy;
    if (!(hx > lx && hy > ly))
        return;
    for (iy = floor(ly); iy < hy; iy++)
        for (ix = floor(lx); ix < hx; ix++) {
            double ox = (x1 < ix + 1 ? x1 : ix + 1) - (x0 > ix ? x0 : ix);
            double oy = (y1 < iy + 1 ? y1 : iy + 1) - (y0 > iy ? y0 : iy);
            size_t ci;
            splat part;
            int how;
            if (!(ox > 0 && oy > 0) || ix + 1 < 0 || ix + 1 >= cw || iy - gy < 0 || iy - gy >= ch)
                continue;
            ci = (size_t)(iy - gy) * (size_t)cwn + (size_t)(ix + 1);
            if (!rc->needed[ci])
                continue;
            part = *sp;
            part.w = (float)((double)sp->w * ox * oy / (side * side));
            part.cover = (float)((double)sp->cover * ox * oy / (side * side));
            if (side >= 0.5)
                part.fixed |= HEAVY_BIT;
            how = cell_add(&fr[ci], &bk[ci], b2 ? &b2[ci] : NULL, &part, &rc->rule);
            if (fo)   /* the part's centre, from the cell's */
                front_offset(fo + 2 * ci, how, part.w,
                             (float)(((x1 < ix + 1 ? x1 : ix + 1) + (x0 > ix ? x0 : ix)) * 0.5 - (ix + 0.5)),
                             (float)(((y1 < iy + 1 ? y1 : iy + 1) + (y0 > iy ? y0 : iy)) * 0.5 - (iy + 0.5)));
        }
}

/* The n samples sc of weight 1 whose cells in a view are cidx (fetched
 * PREFETCH_AHEAD past n) into that view's layers fr, bk and b2 (NULL: two
 * a cell), those that land in needed cells; inlined, so that a call with
 * b2 NULL is the two-layer loop alone. */
static ALWAYS_INLINE void units_add(layer *fr, layer *bk, layer *b2, const splat *sc, const int32_t *cidx,
                                    size_t n, const unsigned char *needed, const same_rule *rule)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const int32_t c = cidx[i];
        PREFETCH(&fr[cidx[i + PREFETCH_AHEAD]]);
        if (needed[c])
            cell_add_unit(&fr[c], &bk[c], b2 ? &b2[c] : NULL, &sc[i], rule);
    }
}

/* The cells of the nv views from lens points lv (nv at most ngrid), view
 * k into grid k: a chunk of the splat list at a time, each sample's cell
 * in each view without branches, then the samples landing in needed cells
 * join their layers (a list of those first, without a branch, cost more
 * than the branch: about nine in ten land in a needed cell); a sample of
 * weight other than 1 joins the cells its square covers instead
 * (box_add).  Each grid takes its samples in the list's order, so it
 * holds what one view a pass gave. */
static void views_splat(recon *rc, const splat_src *src, const double (*lv)[2], int nv)
{
    const int cells = rc->cells;
    const double cx0 = -1, cy0 = (double)rc->y0 * cells - 1;
    const double cw = (double)rc->w * cells + 2, ch = (double)rc->bh * cells + 2;
    const int32_t cwn = (int32_t)cw, dump = (int32_t)rc->nc;
    const unsigned char *needed = rc->needed;
    const splat *sp = src->sp;
    const same_rule rule = rc->rule;
    const size_t nc = rc->nc, nsp = src->n;
    const int32_t *nlist = rc->nlist;
    const size_t nneed = rc->nneed;
    size_t i, s0;
    int k;
    /* only needed cells are written (below) or read (view_resolve) */
    for (k = 0; k < nv; k++) {
        layer *fr = src->frs + (size_t)k * nc, *bk = src->bks + (size_t)k * nc;
        layer *b2 = src->b2s ? src->b2s + (size_t)k * nc : NULL;
        for (i = 0; i < nneed; i++)
            fr[nlist[i]].n = bk[nlist[i]].n = 0;
        if (b2)
            for (i = 0; i < nneed; i++)
                b2[nlist[i]].n = 0;
    }
    for (s0 = 0; s0 < nsp; s0 += SPLAT_CHUNK) {
        const size_t n = nsp - s0 < SPLAT_CHUNK ? nsp - s0 : SPLAT_CHUNK;
        for (k = 0; k < nv; k++) {
            int32_t *cidx = rc->cidx + (size_t)k * (SPLAT_CHUNK + PREFETCH_AHEAD);
            layer *fr = src->frs + (size_t)k * nc, *bk = src->bks + (size_t)k * nc;
            layer *b2 = src->b2s ? src->b2s + (size_t)k * nc : NULL;
            /* first order: where in its cell each sample landed */
            float *fo = src->fos ? src->fos + 2 * (size_t)k * nc : NULL;
            float *cfx = fo ? rc->cfo + (size_t)k * 2 * SPLAT_CHUNK : NULL;
            float *cfy = fo ? cfx + SPLAT_CHUNK : NULL;
            dof__recon_splat_cells(n, src->nmax, src->spx + s0, lv[k][0], lv[k][1], cells, cx0, cy0,
                                   cw, ch, cwn, dump, cidx, cfx);
            /* past the chunk's last cell, cell 0: fetched ahead, never joined */
            for (i = n; i < n + PREFETCH_AHEAD; i++)
                cidx[i] = 0;
            if (!src->cweighted[s0 / SPLAT_CHUNK]) {
                const splat *sc = sp + s0;
                if (fo)
                    for (i = 0; i < n; i++) {
                        const int32_t c = cidx[i];
                        PREFETCH(&fr[cidx[i + PREFETCH_AHEAD]]);
                        if (needed[c])
                            front_offset(fo + 2 * (size_t)c,
                                         cell_add_unit(&fr[c], &bk[c], b2 ? &b2[c] : NULL, &sc[i], &rule),
                                         1.0f, cfx[i], cfy[i]);
                    }
                else if (b2)
                    units_add(fr, bk, b2, sc, cidx, n, needed, &rule);
                else   /* the common case, two layers: its own copy of the loop */
                    units_add(fr, bk, NULL, sc, cidx, n, needed, &rule);
                continue;
            }
            for (i = 0; i < n; i++) {
                const int32_t c = cidx[i];
                PREFETCH(&fr[cidx[i + PREFETCH_AHEAD]]);
                if (sp[s0 + i].w != 1.0f) {
                    box_add(rc, src, s0 + i, lv[k], cw, ch, cwn, fr, bk, b2, fo);
                    continue;
                }
                if (needed[c]) {
                    const int how = cell_add(&fr[c], &bk[c], b2 ? &b2[c] : NULL, &sp[s0 + i], &rule);
                    if (fo)
                        front_offset(fo + 2 * (size_t)c, how, 1.0f, cfx[i], cfy[i]);
                }
            }
        }
    }
}

/* The two layers cell ci of the grids fr (fronts) and bk (the layers
 * behind them), cw cells wide, shows in this view, as every cell is
 * resolved: into *fo its front, and into *bo what lies behind it, or the
 * front itself where the front covers the cell.  The front is the cell's
 * own, or the surface around it pooled into *pool where no sample reached
 * the cell and its neighbours have that surface in front (surface_around),
 * or where only samples of what lies behind a nearer surface did
 * (nearer_around; *around is then 1, and the cell's own front is what lies
 * behind); else what lies around.  Behind: the cell's second surface, else
 * the farthest one around if it is another surface, behind the front (on
 * one surface alone the front covers the cell).  0 when no sample reached
 * the cell or lies around it. */
static ALWAYS_INLINE int cell_layers(const recon *rc, const layer *fr, const layer *bk, size_t ci,
                                     size_t cw, layer *pool, const layer **fo, const layer **bo,
                                     int *around)
{
    const layer *f = &fr[ci], *behind = &bk[ci];
    const same_rule *rule = &rc->rule;
    double nf = COUNT(*f) ? f->w : 0;
    *around = 0;
    if (!nf) {
        if (surface_around(fr, ci, cw, rule, rc->inside_others, pool))
            f = pool;
        else
            f = farthest_around(fr, bk, ci, cw);
        nf = COUNT(*f) ? f->w : 0;
        if (!nf)
            return 0;
        *bo = f;
    } else if (nearer_around(fr, ci, cw, f, rule, rc->inside_others, pool)) {
        *bo = f;
        f = pool;
        *around = 1;
    } else {
        const layer *ar = COUNT(*behind) ? behind : farthest_around(fr, bk, ci, cw);
        *bo = COUNT(*behind) ? behind
              : COUNT(*ar) && ar->z > f->zfar && !same_surface(rule, ar->z, f->zfar)
                  ? ar
                  : f;
    }
    *fo = f;
    return 1;
}

/* 1 when the pixel of cell ci (of the band's grid, cw cells wide) has
 * spp samples. */
static ALWAYS_INLINE int even_cell(const recon *rc, size_t ci, size_t cw)
{
    const size_t x = (ci % cw - 1) / (size_t)rc->cells, y = (ci / cw - 1) / (size_t)rc->cells;
    return !rc->first || pix_count(rc, ((size_t)rc->y0 + y) * rc->w + x) == rc->spp;
}

/* What flat mirrors show in cell ci (of a grid cw cells wide) of this
 * view (the content grids), resolved as any cell (cell_layers): the front
 * over its coverage (1 inside its surface's image, where the cell's pixel
 * has spp samples: from an adaptive plan's other counts that read the
 * mirror's content +0.9 % bright on bench/mirror-sharp at 64 spp, cause
 * not found)
 * and what lies behind it over the rest; 0 when nothing reached the cell
 * or lies around it. */
static ALWAYS_INLINE int content_in(const recon *rc, size_t ci, size_t cw, double v[3])
{
    const layer *f, *b;
    layer pool;
    int around;
    double a;
    if (!rc->cfr || !cell_layers(rc, rc->cfr, rc->cbk, ci, cw, &pool, &f, &b, &around))
        return 0;
    if (f == b || around ||
        (even_cell(rc, ci, cw) && edge_blur(rc, f->z) >= rc->sharp_px &&
         front_inside(rc->cfr, ci, cw, f, &rc->rule, rc->inside_others)))
        a = 1.0;
    else
        a = f->cover / rc->expect;
    v[0] = mix(a, f->r / f->w, b->r / b->w);
    v[1] = mix(a, f->g / f->w, b->g / b->w);
    v[2] = mix(a, f->b / f->w, b->b / b->w);
    return 1;
}

/* The radiance layer l shows in cell ci of this view, into v: its
 * samples' mean (over nw; 0: over its own weight, in single precision); but a flat mirror's window shows what reached the
 * cell through it (content_in), and its own samples' mean only where
 * nothing did; a layer where a window and other samples are one surface
 * leaves pixel p its own mean (what the window shows cannot be told from
 * what the rest of it shows). */
static ALWAYS_INLINE void layer_radiance(recon *rc, size_t p, const layer *l, double nw, size_t ci,
                                         size_t cw, double v[3])
{
    if (l->n & PORTAL_BIT) {
        if (l->n & PLAIN_BIT)
            rc->fallback[p] = 1;
        else if (content_in(rc, ci, cw, v))
            return;
    }
    if (nw == 0) {
        v[0] = l->r / l->w;
        v[1] = l->g / l->w;
        v[2] = l->b / l->w;
    } else {
        v[0] = l->r / nw;
        v[1] = l->g / nw;
        v[2] = l->b / nw;
    }
}

/* Cell ci (of a grid cw cells wide) of pixel p, whose own nearest surface
 * is sharp and which nothing nearer reached in this view: that surface's
 * coverage and radiance are its own samples' (they barely move), and the
 * view gives what lies behind it: the first layer farther than that
 * surface, else the pixel's own samples behind it.  Its value into v. */
static ALWAYS_INLINE void cell_behind_own(recon *rc, size_t p, size_t ci, size_t cw, double v[3])
{
    const own_front *of = &rc->ofr[p];
    const layer *cand[3], *beh = NULL;
    int q;
    cand[0] = &rc->fr[ci];
    cand[1] = &rc->bk[ci];
    for (q = 0; q < 3 && !beh; q++) {
        if (q == 2)
            cand[2] = farthest_around(rc->fr, rc->bk, ci, cw);
        if (COUNT(*cand[q]) && cand[q]->z > of->zfar && !same_surface(&rc->rule, cand[q]->z, of->zfar))
            beh = cand[q];
    }
    double fv[3], bv[3] = {0, 0, 0};
    if (beh && (beh->n & FIXED_BIT))
        rc->fallback[p] = 1;
    /* a window in front shows what reached the cell through it */
    if (!of->portal || !content_in(rc, ci, cw, fv))
        for (q = 0; q < 3; q++)
            fv[q] = of->f[q];
    if (beh)
        layer_radiance(rc, p, beh, 0, ci, cw, bv);
    for (q = 0; q < 3; q++) {
        double back = beh ? bv[q] : of->has_rest ? of->rest[q] : fv[q];
        v[q] = mix(of->a, fv[q], back);
    }
}

/* Cell ci (of a grid cw cells wide) of pixel p in this view: the front
 * surface over the cell's coverage alpha and what lies behind it over the
 * rest, into v.  0 when no sample reached the cell or lies around it.  An
 * unoccluded surface reaches a cell with expect = spp / cells^2 samples
 * on average in every view (moving samples by depth keeps their density),
 * so alpha = n / expect: for a front that does not move, the same
 * stratified coverage a uniform render gives, and unbiased where it moves
 * (not clamped at 1: that would bias every full cell towards what lies
 * behind).  Behind: the cell's second surface, else the farthest one
 * around (a hole behind a nearer edge shows what lies behind that edge),
 * else the front itself. */
static ALWAYS_INLINE int cell_in_view(recon *rc, size_t p, size_t ci, size_t cw, double v[3],
                                       view_cover *vc)
{
    const layer *f = &rc->fr[ci], *bk;
    layer pool;
    int around;
    double a, nf = COUNT(*f) ? f->w : 0, fv[3], bv[3];
    const own_front *of = &rc->ofr[p];
    const same_rule *rule = &rc->rule;
    if (of->sharp && !(nf && f->z < of->z && !same_surface(rule, f->z, of->z))) {
        cell_behind_own(rc, p, ci, cw, v);
        return 1;
    }
    if (!cell_layers(rc, rc->fr, rc->bk, ci, cw, &pool, &f, &bk, &around))
        return 0;
    nf = f->w;
    if ((f->n | bk->n) & FIXED_BIT)
        rc->fallback[p] = 1;
    if (f == bk)
        a = 1.0;
    else if (edge_blur(rc, f->z) < rc->sharp_px)
        a = own_cover(own_depths(rc, p + (size_t)rc->y0 * rc->w), pix_count(rc, p + (size_t)rc->y0 * rc->w),
                      f->zfar, rule);
    else if (around || front_inside(rc->fr, ci, cw, f, rule, rc->inside_others))
        a = 1.0;
    else
        a = f->cover / rc->expect;
    layer_radiance(rc, p, f, nf, ci, cw, fv);
    if (rc->fo && of->hasg && a == 1.0 && f == &rc->fr[ci] && !(f->n & PORTAL_BIT) &&
        (same_surface(rule, f->z, of->z) || same_surface(rule, f->zfar, of->zfar) ||
         (f->z <= of->zfar && f->zfar >= of->z))) {
        const float *gg = of->gr;
        double mx = rc->fo[2 * ci] / f->w / rc->cells, my = rc->fo[2 * ci + 1] / f->w / rc->cells;
        int q;
        for (q = 0; q < 3; q++)
            fv[q] -= gg[2 * q] * mx + gg[2 * q + 1] * my;
    }
    if (bk == f) {
        bv[0] = fv[0];
        bv[1] = fv[1];
        bv[2] = fv[2];
    } else {
        layer_radiance(rc, p, bk, 0, ci, cw, bv);
        if (rc->three[p] && bk == &rc->bk[ci] && COUNT(rc->b2[ci])) {
            /* a pixel that sees three surfaces, and a third reached
             * the cell: what lies behind the front is the second
             * surface over its coverage (its count over expect, the
             * share of the cell its image covers, independent of the
             * front's; not clamped at 1, as the front's is not) and the
             * third over the rest */
            const layer *l3 = &rc->b2[ci];
            double ab = bk->cover / rc->expect, cv[3];
            if (l3->n & FIXED_BIT)
                rc->fallback[p] = 1;
            layer_radiance(rc, p, l3, 0, ci, cw, cv);
            bv[0] = mix(ab, bv[0], cv[0]);
            bv[1] = mix(ab, bv[1], cv[1]);
            bv[2] = mix(ab, bv[2], cv[2]);
        }
    }
    v[0] = mix(a, fv[0], bv[0]);
    v[1] = mix(a, fv[1], bv[1]);
    v[2] = mix(a, fv[2], bv[2]);
    if (vc) {
        /* the pixel's own surface: its coverage here, and what lies
         * behind it; or it is absent, the cell showing what lies beyond
         * it; or something nearer covers the cell, and the cell tells
         * nothing of its coverage */
        if (on_own_front(rule, of, f->z, f->zfar)) {
            vc->a += a;
            vc->na++;
            if (bk != f) {
                vc->beside[0] += bv[0];
                vc->beside[1] += bv[1];
                vc->beside[2] += bv[2];
                vc->nb++;
            }
        } else if (f->z > of->zfar) {
            vc->na++;
            vc->beside[0] += v[0];
            vc->beside[1] += v[1];
            vc->beside[2] += v[2];
            vc->nb++;
        }
    }
    return 1;
}

/* Pixel (x, y) of the band (of tier t) in the view from lens point lv,
 * added to its sum over views: the mean over its cells of cell_in_view. */
static ALWAYS_INLINE void pixel_in_view(recon *rc, int t, const double lv[2], int x, int y)
{
    const int cells = rc->cells;
    const double cw = (double)rc->w * cells + 2;
    size_t p = (size_t)y * rc->w + (size_t)x;
    double r = 0, g = 0, b = 0;
    int cy, cx, got = 0;
    view_cover vc = {0, {0, 0, 0}, 0, 0};
    if (rc->fallback[p] || rc->tier[p] != t)
        return;   /* it keeps its own mean whatever the views show,
                     or takes another tier's views */
    if (rc->vpart[p] < 1.0 && !sees_traced(&rc->bt[p], lv[0], lv[1]))
        return;   /* this view would show what was not traced */
    for (cy = 0; cy < cells; cy++)
        for (cx = 0; cx < cells; cx++) {
            size_t ci = ((size_t)y * cells + cy + 1) * (size_t)cw + (size_t)x * cells + cx + 1;
            double v[3];
            if (!cell_in_view(rc, p, ci, (size_t)cw, v, rc->cover[p] ? &vc : NULL))
                continue;
            r += v[0];
            g += v[1];
            b += v[2];
            got++;
        }
    if (!got) {
        /* no sample reached the pixel in this view: its own samples'
         * mean, an unbiased estimate of the whole lens, stands in for the
         * view */
        double m[3] = {0, 0, 0};
        const size_t gp = (size_t)(y + rc->y0) * rc->w + (size_t)x;
        got = dof__recon_own_sum(rc->samples + pix_first(rc, gp), pix_count(rc, gp),
                      NULL, m);
        r = m[0];
        g = m[1];
        b = m[2];
        if (stats_at(rc, x))
            rc->stats->empty_views++;
    }
    if (rc->cover[p]) {
        /* the view's cells averaged, as its value is; a view whose cells
         * did not all tell the coverage leaves the pixel to its views */
        view_cover *pc = &rc->vcov[p];
        if (vc.na == got) {
            pc->a += vc.a / got;
            pc->na++;
        }
        if (vc.nb) {
            pc->beside[0] += vc.beside[0] / vc.nb;
            pc->beside[1] += vc.beside[1] / vc.nb;
            pc->beside[2] += vc.beside[2] / vc.nb;
            pc->nb++;
        }
    }
    rc->acc[p][0] += r / got;
    rc->acc[p][1] += g / got;
    rc->acc[p][2] += b / got;
    rc->nviews[p]++;
}

/* Each pixel's value in the view from lens point lv (its pixels of tier
 * t), added to its sum: pixel_in_view. */
static void view_resolve(recon *rc, int t, const double lv[2])
{
    const int w = rc->cam->width;
    size_t i;
    for (i = 0; i < rc->npl; i++)
        pixel_in_view(rc, t, lv, rc->plist[i] % w, rc->plist[i] / w);
}

/* The pass of tier t: its needed cells, its splat list, and each of its
 * views splatted and resolved into its pixels' sums. */
static dof_status tier_pass(recon *rc, int t)
{
    const double *vl = rc->vlens + 2 * (size_t)rc->toff[t];
    const int tv = rc->tcount[t];
    dof_status status;
    int j;
    memset(rc->needed, 0, rc->nc + 1);
    free(rc->cidx);
    free(rc->cfo);
    free(rc->sp);
    free(rc->cweighted);
    free(rc->spx);
    free(rc->csp);
    free(rc->ccweighted);
    free(rc->cspx);
    rc->cidx = NULL;
    rc->cfo = NULL;
    rc->sp = NULL;
    rc->cweighted = NULL;
    rc->spx = NULL;
    rc->csp = NULL;
    rc->ccweighted = NULL;
    rc->cspx = NULL;
    rc->nsp = rc->ncsp = 0;
    if (!mark_needed(rc, t))
        return DOF_OK;
    status = splat_list(rc, vl, tv);
    if (status != DOF_OK)
        return status;
    for (j = 0; j < tv; j += rc->ngrid) {
        double lv[VIEW_BLOCK][2];
        const int nv = tv - j < rc->ngrid ? tv - j : rc->ngrid;
        int k;
        for (k = 0; k < nv; k++) {
            lv[k][0] = vl[2 * (j + k)];
            lv[k][1] = vl[2 * (j + k) + 1];
        }
        const splat_src own_list = {rc->sp, rc->spx, rc->nsp, rc->nmax, rc->cweighted, rc->frs, rc->bks,
                                    rc->b2s, rc->fos};
        views_splat(rc, &own_list, (const double (*)[2])lv, nv);
        if (rc->cfrs) {
            const splat_src content = {rc->csp, rc->cspx, rc->ncsp, rc->ncmax, rc->ccweighted,
                                       rc->cfrs, rc->cbks, NULL, NULL};
            views_splat(rc, &content, (const double (*)[2])lv, nv);
        }
        for (k = 0; k < nv; k++) {
            rc->fr = rc->frs + (size_t)k * rc->nc;
            rc->bk = rc->bks + (size_t)k * rc->nc;
            rc->b2 = rc->b2s ? rc->b2s + (size_t)k * rc->nc : NULL;
            rc->fo = rc->fos ? rc->fos + 2 * (size_t)k * rc->nc : NULL;
            if (rc->cfrs) {
                rc->cfr = rc->cfrs + (size_t)k * rc->nc;
                rc->cbk = rc->cbks + (size_t)k * rc->nc;
            }
            view_resolve(rc, t, lv[k]);
        }
    }
    return DOF_OK;
}

/* A pixel that keeps its own samples' mean (s), into v; its kind, counted
 * in stats (write_pixel's: NULL where its column is not counted). */
static unsigned char kept_mean(recon *rc, size_t p, const dof_lf_sample *s,
                               dof_reconstruct_stats *stats, double v[3])
{
    const unsigned char *fallback = rc->fallback;
    const int spp = pix_count(rc, p + (size_t)rc->y0 * rc->w);
    double m[3] = {0, 0, 0};
    unsigned char kind;
    dof__recon_own_sum(s, spp, NULL, m);
    v[0] = m[0] / spp;
    v[1] = m[1] / spp;
    v[2] = m[2] / spp;
    /* no view at all (fallback 0): every view it would take looks past
     * the border, though some lens points do not */
    kind = fallback[p] == 2   ? DOF_RECON_SHARP
           : fallback[p] == 3 || !fallback[p] ? DOF_RECON_BORDER
           : fallback[p] == 4 ? DOF_RECON_COMPLEX
                              : DOF_RECON_FIXED;
    if (stats && kind == DOF_RECON_SHARP)
        stats->sharp_pixels++;
    else if (stats && kind == DOF_RECON_BORDER)
        stats->border_pixels++;
    else if (stats && kind == DOF_RECON_COMPLEX)
        stats->complex_pixels++;
    else if (stats)
        stats->fallback_pixels++;
    return kind;
}

/* Pixel p = (x, y) of the image near the border, its own samples s: the
 * views that show only traced content over their share of the lens, fV,
 * and the pixel's own samples whose lens points lie in the rest over 1 -
 * fV, into v.  Where none of its own does (the rest is smaller than a
 * lens stratum), the samples of the pixels around it whose lens points
 * lie in its rest stand for them: its own mean there would be that of the
 * views' part alone, biased towards what only that part sees (a blurred
 * card seen from one side of the lens: +0.5 % on the test's 24-px card,
 * docs/reconstruction.md); all of its own samples only if no sample
 * within REST_RINGS pixels has its lens point there either. */
static void partial_value(recon *rc, size_t p, int x, int y, const dof_lf_sample *s, double v[3])
{
    const int spp = pix_count(rc, p + (size_t)rc->y0 * rc->w);
    double m[3] = {0, 0, 0}, fv = rc->vpart[p];
    int n = dof__recon_own_sum(s, spp, &rc->bt[p], m), ring;
    for (ring = 1; !n && ring <= REST_RINGS; ring++)
        n = dof__recon_ring_sum(rc->samples, rc->first, rc->cam->width, rc->cam->height, rc->spp, x, y,
                                ring, &rc->bt[p], m);
    if (!n)
        n = dof__recon_own_sum(s, spp, NULL, m);
    v[0] = fv * rc->acc[p][0] / rc->nviews[p] + (1 - fv) * m[0] / n;
    v[1] = fv * rc->acc[p][1] / rc->nviews[p] + (1 - fv) * m[1] / n;
    v[2] = fv * rc->acc[p][2] / rc->nviews[p] + (1 - fv) * m[2] / n;
}

/* Pixel (x, y) of the image into rgbz (and kinds), counted in the
 * stats. */
static void write_pixel(recon *rc, int x, int y)
{
    const size_t w = rc->w;
    dof_reconstruct_stats *stats = stats_at(rc, x);
    size_t p = (size_t)(y - rc->y0) * w + (size_t)x;
    float *out = rc->rgbz + 4 * ((size_t)(y - rc->y0) * rc->stride + (size_t)x);
    double v[3];
    const dof_lf_sample *s = rc->samples + pix_first(rc, (size_t)y * w + (size_t)x);
    unsigned char kind = DOF_RECON_RESOLVED;
    if (rc->fallback[p] || rc->nviews[p] == 0) {
        kind = kept_mean(rc, p, s, stats, v);
    } else if (rc->vpart[p] < 1.0) {
        partial_value(rc, p, x, y, s, v);
        kind = DOF_RECON_PARTIAL;
        if (stats)
            stats->partial_pixels++;
    } else {
        v[0] = rc->acc[p][0] / rc->nviews[p];
        v[1] = rc->acc[p][1] / rc->nviews[p];
        v[2] = rc->acc[p][2] / rc->nviews[p];
        if (rc->cover[p] && rc->vcov[p].na == rc->nviews[p] && rc->vcov[p].nb)
            dof__recon_cover(rc, p, x, y, v);
    }
    out[0] = to_pixel(v[0]);
    out[1] = to_pixel(v[1]);
    out[2] = to_pixel(v[2]);
    /* counted here, not at the tier's choice: a pixel can still fall back
     * while its views are resolved */
    if (stats && rc->tier[p] > 0 && (kind == DOF_RECON_RESOLVED || kind == DOF_RECON_PARTIAL))
        stats->more_view_pixels++;
    if (rc->o.kinds)
        rc->o.kinds[(size_t)(y - rc->y0) * rc->stride + (size_t)x] = kind;
}

/* Every pixel of the band through write_pixel. */
static void write_pixels(recon *rc)
{
    int x, y;
    for (y = rc->y0; y < rc->y1; y++)
        for (x = 0; x < rc->cam->width; x++)
            write_pixel(rc, x, y);
    if (rc->stats)
        rc->stats->pixels += rc->bh * (size_t)(rc->sx1 - rc->sx0);
}

/* Frees every buffer of rc (allocated or NULL). */
static void recon_free(recon *rc)
{
    free(rc->seen);
    free(rc->zmip);
    free(rc->probe_z);
    free(rc->probe_done);
    free(rc->probe_mirror);
    free(rc->sat);
    free(rc->cidx);
    free(rc->cfo);
    free(rc->sp);
    free(rc->cweighted);
    free(rc->spx);
    free(rc->shift);
    free(rc->vshift);
    free(rc->csp);
    free(rc->cspx);
    free(rc->ccweighted);
    free(rc->cfrs);
    free(rc->cbks);
    free(rc->rowmax);
    free(rc->crange);
    free(rc->zrange);
    free(rc->needed);
    free(rc->fos);
    free(rc->frs);
    free(rc->bks);
    free(rc->b2s);
    free(rc->three);
    free(rc->nlist);
    free(rc->plist);
    free(rc->own);
    free(rc->blur);
    free(rc->tier);
    free(rc->vlens);
    free(rc->ofr);
    free(rc->acc);
    free(rc->nviews);
    free(rc->cover);
    free(rc->vcov);
    free(rc->fallback);
    free(rc->bt);
    free(rc->vpart);
    free(rc->qlens);
}

dof_status dof_reconstruct_rows(const dof_camera *cam, const dof_lf_sample *samples, int spp,
                                const dof_reconstruct_options *opt, int y0, int y1, float *rgbz,
                                size_t stride, dof_reconstruct_stats *stats)
{
    dof_reconstruct_options o;
    recon rc = {0};
    dof_status status;
    int t;
    if (!cam || !samples || !rgbz)
        return DOF_ERR_NULL;
    if (dof_reconstruct_defaults(opt, &o) != DOF_OK || (o.first && o.first[0] != 0) || spp < 1 || spp > DOF_MAX_SAMPLES ||
        y0 < 0 || y1 > cam->height || y0 > y1 || stride < (size_t)cam->width ||
        o.stats_x0 < 0 || o.stats_x0 > o.stats_x1 || o.stats_x1 > cam->width)
        return DOF_ERR_OUT_OF_RANGE;
    if (y0 == y1)
        return DOF_OK;
    recon_params(&rc, cam, samples, spp, &o, y0, y1, rgbz, stride, stats);
    status = dof__recon_prepare(&rc);
    for (t = 0; t < rc.ntiers && status == DOF_OK; t++)
        status = tier_pass(&rc, t);
    if (status == DOF_OK)
        write_pixels(&rc);
    recon_free(&rc);
    return status;
}
