/* Reconstruction: the traced samples forward-warped into a set of virtual
 * lens points by the thin-lens rule, depth-buffered per sub-pixel cell, and
 * averaged over the views (dof_scene.h; docs/reconstruction.md has the
 * derivation and the choices).  This file holds the views' passes (each
 * tier's splat, reconstruct_splat.c's, and each view's resolve) and the
 * pixels' values; reconstruct_classify.c the work before them. */
#include "reconstruct_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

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
    if (!dof__recon_mark_needed(rc, t))
        return DOF_OK;
    status = dof__recon_splat_list(rc, vl, tv);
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
        dof__recon_views_splat(rc, &own_list, (const double (*)[2])lv, nv);
        if (rc->cfrs) {
            const splat_src content = {rc->csp, rc->cspx, rc->ncsp, rc->ncmax, rc->ccweighted,
                                       rc->cfrs, rc->cbks, NULL, NULL};
            dof__recon_views_splat(rc, &content, (const double (*)[2])lv, nv);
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
