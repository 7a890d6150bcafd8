/* A slightly blurred surface's coverage from every ray within reach, hit
 * or miss (docs/reconstruction.md, "Coverage from hits and misses").
 *
 * In a view, the pixel's own nearest surface covers its cell by the count
 * of its samples that land there over the count expected: a count of a
 * few samples, noisier than the fraction of the pixel's own stratified
 * samples that hit it, since how many land varies as well as which.  But
 * every traced ray crossed that surface's depth, and says whether the
 * surface was there where it crossed: a ray that hit it, yes; one that hit
 * something farther, no.  Moved into the views by the surface's shift,
 * the crossings of the rays within reach land in the pixel in some share
 * of the views, and their hits over all of them, weighted by that share,
 * is the surface's coverage of the pixel over the lens: a ratio, free of
 * how many happened to land.  The pixel's value from its views then gains
 * (that coverage - the views' mean coverage) x (the surface's radiance -
 * the mean of what lay beside or behind it in the views). */
#include "reconstruct_internal.h"

#include <math.h>

/* The share of the crossings' effective number that must remain with the
 * samples' weights (docs/reconstruction.md, "Coverage from hits and
 * misses"): 0.9 kept the checkerboard's mean within 0.2 % (+0.112 %) and
 * the plan's gain on the card (RMSE 0.00542 against the views' counts'
 * 0.00658); at 0.5, +0.166 %. */
#define ESS_SHARE 0.9

void dof__recon_cover(const recon *rc, size_t p, int x, int y, double v[3])
{
    const own_front *of = &rc->ofr[p];
    const view_cover *vc = &rc->vcov[p];
    const int t = rc->tier[p], nv = rc->tcount[t];
    const double *vl = rc->vlens + 2 * (size_t)rc->toff[t];
    const double cf = depth_shift(rc, of->z), cfar = depth_shift(rc, of->zfar);
    const double x0 = x, x1 = x + 1.0, y0 = y, y1 = y + 1.0;
    double lx0 = INFINITY, lx1 = -INFINITY, ly0 = INFINITY, ly1 = -INFINITY;
    double w = 0, w2 = 0, m1 = 0, m2 = 0, hit = 0, a;
    int reach, qx, qy, j, k;
    for (j = 0; j < nv; j++) {
        lx0 = fmin(lx0, vl[2 * j]);
        lx1 = fmax(lx1, vl[2 * j]);
        ly0 = fmin(ly0, vl[2 * j + 1]);
        ly1 = fmax(ly1, vl[2 * j + 1]);
    }
    /* a crossing moves at most |c| 2 lmax between any two lens points: a
     * miss by cf, a hit by its own shift, at most the surface's farthest
     * end's */
    reach = (int)ceil(fmax(fabs(cf), fabs(cfar)) * 2.0 * rc->lmax) + 1;
    for (qy = y - reach; qy <= y + reach; qy++) {
        if (qy < 0 || qy >= rc->cam->height)
            continue;
        for (qx = x - reach; qx <= x + reach; qx++) {
            size_t gq, first;
            const dof_lf_sample *s;
            int n;
            double wq;
            if (qx < 0 || qx >= rc->cam->width)
                continue;
            gq = (size_t)qy * rc->w + (size_t)qx;
            first = pix_first(rc, gq);
            s = rc->samples + first;
            n = pix_count(rc, gq);
            /* Each pixel's samples stand for one pixel's rays, so with
             * per-pixel counts a sample weighs 1/n (the rule on their
             * spread is below). */
            wq = 1.0 / n;
            for (k = 0; k < n; k++) {
                const double z = s[k].z;
                double c, ax, bx, ay, by;
                int label, land = 0;
                if (on_own_front(&rc->rule, of, z, z)) {
                    label = 1;   /* it hit the surface: moved by its own shift */
                    c = rc->shift[first + (size_t)k];
                } else if (z > of->zfar) {
                    label = 0;   /* it passed where the surface is not */
                    c = cf;
                } else
                    continue;    /* something nearer stopped it first */
                /* where it lands over the views: skip it if never in the pixel */
                ax = s[k].px + (s[k].lx - lx0) * c;
                bx = s[k].px + (s[k].lx - lx1) * c;
                ay = s[k].py + (ly0 - s[k].ly) * c;
                by = s[k].py + (ly1 - s[k].ly) * c;
                if (fmax(ax, bx) < x0 || fmin(ax, bx) >= x1 || fmax(ay, by) < y0 || fmin(ay, by) >= y1)
                    continue;
                for (j = 0; j < nv; j++) {
                    const double mx = (double)s[k].px + ((double)s[k].lx - vl[2 * j]) * c;
                    const double my = (double)s[k].py + (vl[2 * j + 1] - (double)s[k].ly) * c;
                    land += mx >= x0 && mx < x1 && my >= y0 && my < y1;
                }
                w += land * wq;
                w2 += land * wq * land * wq;
                m1 += land;
                m2 += (double)land * land;
                hit += label ? land * wq : 0;
            }
        }
    }
    if (!(w > 0))
        return;
    /* Weights far apart make a few heavy crossings decide the ratio (a
     * checkerboard of 1 and 31 samples: +0.23 % on a card blurred by 2 px):
     * the views' counts stay unless the crossings' effective number,
     * (sum w)^2 / sum w^2, is at least ESS_SHARE of what it would be with
     * every sample weighing alike.  With equal counts the two agree. */
    if (w * w / w2 < ESS_SHARE * m1 * m1 / m2)
        return;
    a = hit / w - vc->a / vc->na;
    for (k = 0; k < 3; k++) {
        /* a radiance saturated to infinity makes no correction (0 x inf
         * would be NaN) */
        const double d = a * (of->f[k] - vc->beside[k] / vc->nb);
        if (isfinite(d))
            v[k] += d;
    }
}
