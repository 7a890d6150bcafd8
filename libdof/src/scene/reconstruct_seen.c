/* A sample's coverage factor: 1 over the share of the lens that sees its
 * point, probed through the traced samples (docs/reconstruction.md, rule
 * 3, "Coverage where a surface is hidden from part of the lens"). */
#include "reconstruct_internal.h"

#include <math.h>
#include <stdlib.h>

/* The nearest depth in the image's blocks of 2^L x 2^L pixels, L = 1 ..
 * while a block is smaller than the image (level 0: the pixels' own,
 * zrange): what rules out a nearer surface over a region at once. */
static dof_status build_nearest(recon *rc)
{
    int L, bw = rc->cam->width, bh = rc->cam->height;
    size_t total = 0;
    for (L = 1; L < MAX_LEVELS && (bw > 1 || bh > 1); L++) {
        bw = (bw + 1) / 2;
        bh = (bh + 1) / 2;
        rc->lw[L] = bw;
        rc->lh[L] = bh;
        rc->loff[L] = total;
        total += (size_t)bw * (size_t)bh;
    }
    rc->nlevels = L;
    rc->lw[0] = rc->cam->width;
    rc->lh[0] = rc->cam->height;
    rc->zmip = malloc((total ? total : 1) * sizeof *rc->zmip);
    if (!rc->zmip)
        return DOF_ERR_NO_MEMORY;
    for (L = 1; L < rc->nlevels; L++) {
        int x, y;
        for (y = 0; y < rc->lh[L]; y++)
            for (x = 0; x < rc->lw[L]; x++) {
                float m = INFINITY;
                int dx, dy;
                for (dy = 0; dy < 2; dy++)
                    for (dx = 0; dx < 2; dx++) {
                        int sx = 2 * x + dx, sy = 2 * y + dy;
                        float z;
                        if (sx >= rc->lw[L - 1] || sy >= rc->lh[L - 1])
                            continue;
                        z = L == 1 ? rc->zrange[2 * ((size_t)sy * rc->w + (size_t)sx)]
                                   : rc->zmip[rc->loff[L - 1] + (size_t)sy * (size_t)rc->lw[L - 1] + (size_t)sx];
                        m = z < m ? z : m;
                    }
                rc->zmip[rc->loff[L] + (size_t)y * (size_t)rc->lw[L] + (size_t)x] = m;
            }
    }
    return DOF_OK;
}

/* A depth at most the nearest of pixels [x0, x1] x [y0, y1] (within the
 * image): the blocks of the coarsest level at which the box spans at
 * most two blocks each way. */
static float nearest_in(const recon *rc, int x0, int x1, int y0, int y1)
{
    int L = 0, x, y;
    float m = INFINITY;
    while (L + 1 < rc->nlevels && ((x1 >> L) - (x0 >> L) > 1 || (y1 >> L) - (y0 >> L) > 1))
        L++;
    for (y = y0 >> L; y <= y1 >> L; y++)
        for (x = x0 >> L; x <= x1 >> L; x++) {
            float z = L == 0 ? rc->zrange[2 * ((size_t)y * rc->w + (size_t)x)]
                             : rc->zmip[rc->loff[L] + (size_t)y * (size_t)rc->lw[L] + (size_t)x];
            m = z < m ? z : m;
        }
    return m;
}

/* The depths pixel q's samples nearest each of dof__recon_seen_weight's probes see
 * (SEEN_PROBES of them), worked out when first asked for. */
static const float *probe_depths(recon *rc, size_t q)
{
    float *pz = rc->probe_z + q * SEEN_PROBES;
    if (!rc->probe_done[q]) {
        /* and which of those samples meet a flat mirror (probe_mirrors) */
        const dof_lf_sample *t = rc->samples + pix_first(rc, q);
        const int n = pix_count(rc, q);
        int k;
        probe_bits m = 0;
        for (k = 0; k < SEEN_PROBES; k++) {
            const dof_lf_sample *nearest = &t[nearest_lens(t, n, rc->probe[k])];
            pz[k] = nearest->z;
            m |= (probe_bits)((probe_bits)dof__recon_mirror(nearest) << k);
        }
        rc->probe_mirror[q] = m;
        rc->probe_done[q] = 1;
    }
    return pz;
}

/* Bit k: pixel q's sample nearest probe k meets a flat mirror (kept with
 * probe_depths). */
static probe_bits probe_mirrors(recon *rc, size_t q)
{
    (void)probe_depths(rc, q);
    return rc->probe_mirror[q];
}

/* Probe k of sample s (its shift c): the pixel q where s's point shows
 * from the probe's lens point l', p + (l - l') c by the rule; 0 when it
 * lies outside the image. */
static int probe_pixel(const recon *rc, const dof_lf_sample *s, double c, int k, size_t *q)
{
    const double *l = rc->probe[k];
    double qx = (double)s->px + ((double)s->lx - l[0]) * c;
    double qy = (double)s->py + (l[1] - (double)s->ly) * c;
    if (!(qx >= 0 && qx < rc->cam->width && qy >= 0 && qy < rc->cam->height))
        return 0;
    *q = (size_t)(int)qy * rc->w + (size_t)(int)qx;
    return 1;
}

/* The coverage factor from seen of probed probes: 1 over the share
 * v = (seen + 1) / (probed + 1) (the sample's own lens point sees its
 * point: one more probe that does; SEEN_PRIOR, 1, for that one), at most
 * SEEN_CAP. */
static float share_weight(int seen, int probed)
{
    double v;
    if (seen == probed)
        return 1.0f;
    v = (seen + SEEN_PRIOR) / (probed + SEEN_PRIOR);
    return v * SEEN_CAP > 1.0 ? (float)(1.0 / v) : (float)SEEN_CAP;
}

/* The factor sample s's coverage is weighted by, its shift c: 1 over
 * the share of the lens that sees its point, at most SEEN_CAP.  Its point
 * X lies at p + (l - l') c seen from lens point l' (the rule), so the
 * traced ray through that image position from l' (the sample of that
 * pixel whose lens point lies nearest l') tells whether something nearer
 * hides X from l'.  Every traced sample of X's surface lands on X's
 * position in every view, but only those from the lens points that see
 * X exist: a surface hidden from part of the lens by a nearer one's blur
 * reaches the cells of each view where it shows with that share of the
 * samples an unoccluded one brings, and its coverage counted so reads
 * low by as much (docs/reconstruction.md, rule 3).  The probes that land
 * outside the image tell nothing; the sample's own lens point sees X, so
 * it counts as one more probe that does.  Fixed samples do not move:
 * 1. */
float dof__recon_seen_weight(recon *rc, const dof_lf_sample *s, double c)
{
    const double W = rc->cam->width, H = rc->cam->height;
    /* a depth below zt is nearer than s and another surface: the depths
     * z1 < z2 = s->z that same_surface does not join, by its two rules
     * solved for z1 */
    const double z2 = s->z, zt = fmin(z2 * (1.0 - rc->rule.tol), 1.0 / (1.0 / z2 + MERGE_PX / rc->rule.k));
    int k, probed = 0, seen = 0;
    /* nothing lies behind what no ray hit, so its coverage is counted
     * only where the layers' growth has joined it to a nearer front
     * (depths that move alike, chained: at 160 x 120 `dense`'s spheres
     * from 12 m on move alike with its background), and there it
     * counts 1: `dense` at 160 x 120 read the same mean to 1e-6
     * relative, RMSE within 3e-5, probing it or not */
    if (dof__recon_fixed(s) || isinf(s->z))
        return 1.0f;
    {
        /* the pixels the probes can land on: nothing nearer there, and
         * every probe sees X */
        double x0 = (double)s->px + ((double)s->lx - rc->probe_box[1]) * c;
        double x1 = (double)s->px + ((double)s->lx - rc->probe_box[0]) * c;
        double y0 = (double)s->py + (rc->probe_box[2] - (double)s->ly) * c;
        double y1 = (double)s->py + (rc->probe_box[3] - (double)s->ly) * c;
        double xa = fmax(fmin(x0, x1), 0), xb = fmin(fmax(x0, x1), W - 1);
        double ya = fmax(fmin(y0, y1), 0), yb = fmin(fmax(y0, y1), H - 1);
        if (!(xa <= xb && ya <= yb) || !(nearest_in(rc, (int)xa, (int)xb, (int)ya, (int)yb) < zt))
            return 1.0f;
    }
    for (k = 0; k < SEEN_PROBES; k++) {
        size_t q;
        if (!probe_pixel(rc, s, c, k, &q))
            continue;
        probed++;
        /* something nearer in that pixel: the depth its sample nearest
         * l' sees */
        if (rc->zrange[2 * q] < zt && probe_depths(rc, q)[k] < zt)
            continue;
        seen++;
    }
    return share_weight(seen, probed);
}

/* The factor what flat mirror's sample s shows (its point X', moved by
 * vc) counts in its coverage: 1 over the share of the lens that sees X'
 * through a mirror, at most SEEN_CAP.  X' lies at p + (l - l') vc seen
 * from lens point l', and is seen there when the traced sample of that
 * pixel whose lens point lies nearest l' meets a flat mirror; past the
 * mirror's edge (or behind something nearer) it is not.  Near the
 * window's outline what the mirror shows reaches each view's cells with
 * that share of the samples it would bring through a larger mirror, and
 * its coverage counted so would read low (as rule 3's, for a surface
 * hidden from part of the lens).  Probes outside the image tell nothing;
 * the sample's own lens point sees X' through the mirror. */
float dof__recon_window_weight(recon *rc, const dof_lf_sample *s, double vc)
{
    int k, probed = 0, seen = 0;
    for (k = 0; k < SEEN_PROBES; k++) {
        size_t q;
        if (!probe_pixel(rc, s, vc, k, &q))
            continue;
        probed++;
        seen += (probe_mirrors(rc, q) >> k) & 1;
    }
    return share_weight(seen, probed);
}

dof_status dof__recon_seen_init(recon *rc)
{
    int k;
    /* the probes: a rank-1 lattice over the lens, as the views
     * (reconstruct_views.c) but unshifted, and their box */
    for (k = 0; k < SEEN_PROBES; k++) {
        const double *l = rc->probe[k];
        dof_camera_lens_point(rc->cam, (k + 0.5) / SEEN_PROBES, fmod(k * 0.61803398874989485 + 0.5, 1.0),
                              rc->probe[k]);
        rc->probe_box[0] = k ? fmin(rc->probe_box[0], l[0]) : l[0];
        rc->probe_box[1] = k ? fmax(rc->probe_box[1], l[0]) : l[0];
        rc->probe_box[2] = k ? fmin(rc->probe_box[2], l[1]) : l[1];
        rc->probe_box[3] = k ? fmax(rc->probe_box[3], l[1]) : l[1];
    }
    if (build_nearest(rc) != DOF_OK)
        return DOF_ERR_NO_MEMORY;
    rc->seen0 = pix_first(rc, (size_t)rc->sy0 * rc->w);
    rc->seen = calloc(pix_first(rc, (size_t)rc->sy1 * rc->w) - rc->seen0 + 1, sizeof *rc->seen);
    rc->probe_z = malloc(rc->npx * SEEN_PROBES * sizeof *rc->probe_z);
    rc->probe_done = calloc(rc->npx, 1);
    rc->probe_mirror = malloc(rc->npx * sizeof *rc->probe_mirror);
    return rc->seen && rc->probe_z && rc->probe_done && rc->probe_mirror ? DOF_OK : DOF_ERR_NO_MEMORY;
}
