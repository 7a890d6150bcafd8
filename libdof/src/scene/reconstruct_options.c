/* The reconstruction's public helpers beside dof_reconstruct_rows: a
 * depth's shift, the options it uses, bands of equal work, and the sums
 * of the samples' variance behind the kept pixels' share and the bound
 * within reach (dof_scene.h). */
#include "reconstruct_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#define DEFAULT_VIEWS DOF_RECONSTRUCT_DEFAULT_VIEWS
#define MAX_VIEWS DOF_RECONSTRUCT_MAX_VIEWS
#define MAX_CELLS 4
#define DEFAULT_MAX_VIEWS DOF_RECONSTRUCT_DEFAULT_MAX_VIEWS
#define DEFAULT_TOLERANCE DOF_RECON_DEFAULT_TOLERANCE
#define DEFAULT_SHARP_PX 1.0

double dof_reconstruct_shift(const dof_camera *cam, double z)
{
    /* |dpx| is the pinhole direction's change per pixel at unit depth (its
     * forward component is 1), so a lens offset o (m) seen at depth z moves
     * the image by o (1/z - 1/F) / |dpx| pixels: dof_coc_px / 2 at o =
     * lens_radius. */
    double pitch = sqrt(vdot(cam->dpx, cam->dpx));
    return (1.0 / z - cam->inv_focus) / pitch;
}

int dof__recon_mean_variance(const dof_lf_sample *s, int n, double *v)
{
    double m[3] = {0, 0, 0}, q = 0;
    int k, c, saturated = 0;
    if (n < 2)
        return 0;
    dof__recon_own_sum(s, n, NULL, m);
    for (c = 0; c < 3; c++)
        m[c] /= n;
    /* squares about the mean, not the mean of squares: no cancellation */
    for (k = 0; k < n; k++) {
        double dr = s[k].r - m[0], dg = s[k].g - m[1], db = s[k].b - m[2];
        q += dr * dr + dg * dg + db * db;
        saturated |= !(s[k].r < FLT_MAX && s[k].g < FLT_MAX && s[k].b < FLT_MAX);
    }
    /* a radiance saturated to FLT_MAX (the renderer's float) or beyond
     * tells no variance, and would swamp every other pixel's */
    if (saturated)
        return 0;
    *v = q / (3.0 * (n - 1) * n);
    return 1;
}

/* Every pixel's variance of its mean, added to sums[1], and the same
 * weighted, to sums[0]: by 1 for a kept pixel and 0 for the others
 * (cam NULL: the kept sums), or by one over its reach (the reach sums).
 * Pixel p's n samples from samples + (first ? first[p] : p spp). */
static void variance_sums(const dof_camera *cam, const dof_lf_sample *samples, int spp,
                          const size_t *first, const unsigned char *kinds, size_t npixels,
                          double sums[2])
{
    double weighted = 0, all = 0;
    size_t p;
    for (p = 0; p < npixels; p++) {
        const dof_lf_sample *s = samples + (first ? first[p] : p * (size_t)spp);
        const int n = first ? (int)(first[p + 1] - first[p]) : spp;
        double v;
        if (!dof__recon_mean_variance(s, n, &v))
            continue;
        all += v;
        if (cam)
            weighted += v / dof_reconstruct_pixel_reach(cam, s, n, kinds[p]);
        else if (dof__recon_kept_kind(kinds[p]))
            weighted += v;
    }
    sums[0] += weighted;
    sums[1] += all;
}

/* The layout both sums refuse: a NULL array, spp < 1 without offsets, or
 * offsets that leave a pixel empty. */
static dof_status sums_layout(const dof_lf_sample *samples, int spp, const size_t *first,
                              const unsigned char *kinds, size_t npixels, const double *sums)
{
    size_t p;
    if (!samples || !kinds || !sums)
        return DOF_ERR_NULL;
    if (first) {
        for (p = 0; p < npixels; p++)
            if (!(first[p + 1] > first[p]))
                return DOF_ERR_OUT_OF_RANGE;
    } else if (spp < 1)
        return DOF_ERR_OUT_OF_RANGE;
    return DOF_OK;
}

dof_status dof_reconstruct_kept_sums(const dof_lf_sample *samples, int spp, const size_t *first,
                                     const unsigned char *kinds, size_t npixels, double sums[2])
{
    dof_status st = sums_layout(samples, spp, first, kinds, npixels, sums);
    if (st != DOF_OK)
        return st;
    sums[0] = sums[1] = 0;
    if (first || spp > 1)
        variance_sums(NULL, samples, spp, first, kinds, npixels, sums);
    return DOF_OK;
}

dof_status dof_reconstruct_reach_sums(const dof_camera *cam, const dof_lf_sample *samples, int spp,
                                      const size_t *first, const unsigned char *kinds,
                                      size_t npixels, double sums[2])
{
    dof_status st = cam ? sums_layout(samples, spp, first, kinds, npixels, sums) : DOF_ERR_NULL;
    if (st != DOF_OK)
        return st;
    sums[0] = sums[1] = 0;
    variance_sums(cam, samples, spp, first, kinds, npixels, sums);
    return DOF_OK;
}

/* The share from the two sums; -1 where they are refused. */
static double kept_share(const dof_lf_sample *samples, int spp, const size_t *first,
                         const unsigned char *kinds, size_t npixels)
{
    double sums[2];
    if (dof_reconstruct_kept_sums(samples, spp, first, kinds, npixels, sums) != DOF_OK)
        return -1;
    return sums[1] > 0 ? sums[0] / sums[1] : 0;
}

double dof_reconstruct_kept_share(const dof_lf_sample *samples, int spp,
                                  const unsigned char *kinds, size_t npixels)
{
    return kept_share(samples, spp, NULL, kinds, npixels);
}

double dof_reconstruct_kept_share_counts(const dof_lf_sample *samples, const size_t *first,
                                         const unsigned char *kinds, size_t npixels)
{
    return first ? kept_share(samples, 0, first, kinds, npixels) : -1;
}

dof_status dof_reconstruct_defaults(const dof_reconstruct_options *opt,
                                    dof_reconstruct_options *out)
{
    dof_reconstruct_options o = {0};
    if (!out)
        return DOF_ERR_NULL;
    if (opt)
        o = *opt;
    if (o.views < 0 || o.views > MAX_VIEWS || o.max_views < 0 || o.max_views > MAX_VIEWS ||
        o.cells < 0 || o.cells > MAX_CELLS ||
        !(o.depth_tolerance >= 0 && o.depth_tolerance <= 0.5) ||
        !(o.sharp_px >= 0 && o.sharp_px <= 1e6) || (o.first_order != 0 && o.first_order != 1))
        return DOF_ERR_OUT_OF_RANGE;
    if (!o.max_views)
        o.max_views = o.views ? o.views : DEFAULT_MAX_VIEWS;
    if (!o.views)
        o.views = DEFAULT_VIEWS;
    if (o.max_views < o.views)
        o.max_views = o.views;
    if (!o.cells)
        o.cells = 1;
    if (!(o.depth_tolerance > 0))
        o.depth_tolerance = DEFAULT_TOLERANCE;
    if (!(o.sharp_px > 0))
        o.sharp_px = DEFAULT_SHARP_PX;
    *out = o;
    return DOF_OK;
}

/* The work of reconstructing a pixel (its n samples s), in sample-views:
 * 1 for its classification, and where it is resolved about spp samples
 * landing in it in each of its views.  It is kept (little work) when one
 * of its samples cannot move or none moves sharp_px; it takes more views
 * when its nearest and farthest depths are two surfaces (the rule's
 * tolerance, and motions over the lens differing by MERGE_PX) and its
 * edge's motion needs them (as choose_tiers). */
static double pixel_work(const dof_camera *cam, const dof_lf_sample *s, int n, int spp,
                         const dof_reconstruct_options *o, double lmax, double pitch)
{
    double cmax = 0, izmin = INFINITY, izmax = -INFINITY, move, views = o->views;
    int k;
    for (k = 0; k < n; k++) {
        double iz, c;
        if (dof__recon_fixed(&s[k]))
            return 1;
        if (!(s[k].z > 0))
            continue;   /* left to dof_reconstruct_rows to refuse */
        iz = 1.0 / (double)s[k].z;
        c = fabs((iz - cam->inv_focus) / pitch);
        cmax = c > cmax ? c : cmax;
        if (dof__recon_mirror(&s[k]) && s[k].zv > 0) {
            /* and what a flat mirror shows, splatted apart */
            c = fabs((1.0 / (double)s[k].zv - cam->inv_focus) / pitch);
            cmax = c > cmax ? c : cmax;
        }
        izmin = iz < izmin ? iz : izmin;
        izmax = iz > izmax ? iz : izmax;
    }
    move = cmax * 2.0 * lmax;
    if (!(move >= o->sharp_px))
        return 1;
    if (izmax > izmin * (1.0 + o->depth_tolerance) && (izmax - izmin) / pitch * 2.0 * lmax >= MERGE_PX)
        while (views < o->max_views && move > TIER_PX * sqrt(views))
            views = views * TIER_STEP < o->max_views ? views * TIER_STEP : o->max_views;
    return 1 + (double)spp * views;
}

dof_status dof_reconstruct_bands(const dof_camera *cam, const dof_lf_sample *samples, int spp,
                                 const dof_reconstruct_options *opt, int y0, int y1, int bands,
                                 int *y)
{
    dof_reconstruct_options o;
    const size_t w = cam ? (size_t)cam->width : 0;
    double *row, total = 0, acc = 0, lmax, pitch;
    int r, k;
    if (!cam || !samples || !y)
        return DOF_ERR_NULL;
    if (bands < 1 || spp < 1 || spp > DOF_MAX_SAMPLES || dof_reconstruct_defaults(opt, &o) != DOF_OK ||
        (o.first && o.first[0] != 0) || y0 < 0 || y1 > cam->height || y0 > y1)
        return DOF_ERR_OUT_OF_RANGE;
    row = malloc((size_t)(y1 > y0 ? y1 - y0 : 1) * sizeof *row);
    if (!row)
        return DOF_ERR_NO_MEMORY;
    lmax = lens_reach(cam);
    pitch = sqrt(vdot(cam->dpx, cam->dpx));
    for (r = y0; r < y1; r++) {
        size_t gp;
        row[r - y0] = 0;
        for (gp = (size_t)r * w; gp < (size_t)(r + 1) * w; gp++) {
            size_t i0 = o.first ? o.first[gp] : gp * (size_t)spp;
            size_t n = o.first ? o.first[gp + 1] - o.first[gp] : (size_t)spp;
            if (o.first && !(o.first[gp + 1] > o.first[gp] && n <= DOF_MAX_SAMPLES)) {
                free(row);
                return DOF_ERR_OUT_OF_RANGE;
            }
            row[r - y0] += pixel_work(cam, samples + i0, (int)n, spp, &o, lmax, pitch);
        }
        total += row[r - y0];
    }
    /* band k ends at the first row whose work so far reaches k / bands of
     * the whole */
    y[0] = y0;
    for (r = y0, k = 1; r < y1 && k < bands; r++) {
        acc += row[r - y0];
        while (k < bands && acc >= total * k / bands)
            y[k++] = r + 1;
    }
    for (; k <= bands; k++)
        y[k] = y1;
    free(row);
    return DOF_OK;
}
