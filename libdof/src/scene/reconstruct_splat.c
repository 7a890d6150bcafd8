/* Reconstruction's splat: the cells' layers (a sample joins the surface
 * it belongs to, or becomes a nearer front, or goes behind), the cells a
 * tier must fill, the band's splat list (the samples that can land in
 * them, the stand-ins of pixels with fewer samples than spp, what flat
 * mirrors show) and each pass's splat of that list into the views' grids.
 * reconstruct.c resolves the grids into the pixels' values. */
#include "reconstruct_internal.h"

#include <math.h>
#include <stdlib.h>

/* the cells a view's splat fetches ahead of the sample it joins */
#if defined(__GNUC__) || defined(__clang__)
#define PREFETCH(p) __builtin_prefetch((p), 1)
#else
#define PREFETCH(p) ((void)0)
#endif
#define PREFETCH_AHEAD 24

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

/* A sample's sums added to a layer of its surface (whose depth range
 * holds it). */
static ALWAYS_INLINE void layer_add(layer *l, const splat *s)
{
    l->r += s->r * s->w;
    l->g += s->g * s->w;
    l->b += s->b * s->w;
    l->w += s->w;
    l->cover += s->cover;
    l->n = (l->n + 1) | s->fixed;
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
    layer_add(l, s);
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
        layer_add(f, s);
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

/* The cells a view of tier t must fill: those of the pixels that are
 * resolved (not kept at their own mean; marked 2) and, for the surface
 * around a cell, a ring of one cell around them (1).  Samples landing
 * elsewhere are never read, so dropping them changes no bit.  Those pixels
 * (plist, in the pixels' order) and those cells (nlist, in the cells'
 * order) are listed too: each view clears and resolves them alone, so a
 * tier of few pixels costs a view a few cells, not the band's every cell.
 * 0 when the tier has no such pixel. */
int dof__recon_mark_needed(recon *rc, int t)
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
 * Only such pixels take stand-ins (dof__recon_splat_list): where the
 * radiance steps across what the depths call one surface (a far card's
 * edge over the background, a shadow, a texture), a stand-in copying the
 * sample nearest its lens point shows the step at the wrong lens points,
 * and the pixel's own samples are splatted as squares of their share
 * instead. */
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

/* fmod(x, 1.0) for x >= 0, the same bits inline: x - floor(x) is exact
 * there (the integer part is 0, or at least half of x) */
static double frac_part(double x)
{
    return x - floor(x);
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
    dof_camera_lens_point(rc->cam, frac_part((k + 0.5) / spp + s1), frac_part(k * 0.61803398874989485 + s2), l);
    nearest = nearest_lens(s, n, l);
    *out = s[nearest];
    out->lx = (float)l[0];
    out->ly = (float)l[1];
    out->px = (float)((double)(gp % rc->w) + frac_part(k * 0.75487766624669276 + s3));
    out->py = (float)((double)(gp / rc->w) + frac_part(k * 0.56984029099805327 + s4));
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
dof_status dof__recon_splat_list(recon *rc, const double *vl, int tv)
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
    const unsigned char *needed = rc->needed;
    const double ss = side * side;
    double fx, iy;
    if (!(hx > lx && hy > ly))
        return;
    /* row by row, in the order the cells are joined; a row or cell the
     * square does not overlap, or outside the grid, skipped */
    fx = floor(lx);
    for (iy = floor(ly); iy < hy; iy++) {
        const double oy = (y1 < iy + 1 ? y1 : iy + 1) - (y0 > iy ? y0 : iy);
        double ix;
        size_t row;
        if (!(oy > 0) || iy - gy < 0 || iy - gy >= ch)
            continue;
        row = (size_t)(iy - gy) * (size_t)cwn;
        for (ix = fx; ix < hx; ix++) {
            const double ox = (x1 < ix + 1 ? x1 : ix + 1) - (x0 > ix ? x0 : ix);
            size_t ci;
            splat part;
            int how;
            if (!(ox > 0) || ix + 1 < 0 || ix + 1 >= cw)
                continue;
            ci = row + (size_t)(ix + 1);
            if (!needed[ci])
                continue;
            part = *sp;
            part.w = (float)((double)sp->w * ox * oy / ss);
            part.cover = (float)((double)sp->cover * ox * oy / ss);
            if (side >= 0.5)
                part.fixed |= HEAVY_BIT;
            how = cell_add(&fr[ci], &bk[ci], b2 ? &b2[ci] : NULL, &part, &rc->rule);
            if (fo)   /* the part's centre, from the cell's */
                front_offset(fo + 2 * ci, how, part.w,
                             (float)(((x1 < ix + 1 ? x1 : ix + 1) + (x0 > ix ? x0 : ix)) * 0.5 - (ix + 0.5)),
                             (float)(((y1 < iy + 1 ? y1 : iy + 1) + (y0 > iy ? y0 : iy)) * 0.5 - (iy + 0.5)));
        }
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
void dof__recon_views_splat(recon *rc, const splat_src *src, const double (*lv)[2], int nv)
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
