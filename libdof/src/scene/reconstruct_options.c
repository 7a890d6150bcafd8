/* The reconstruction's public helpers beside dof_reconstruct_rows: a
 * depth's shift, the options it uses, and the kept pixels' share of the
 * samples' variance (dof_scene.h). */
#include "reconstruct_internal.h"

#include <float.h>
#include <math.h>

#define DEFAULT_VIEWS DOF_RECONSTRUCT_DEFAULT_VIEWS
#define MAX_VIEWS 4096
#define MAX_CELLS 4
#define DEFAULT_MAX_VIEWS DOF_RECONSTRUCT_DEFAULT_MAX_VIEWS
#define DEFAULT_TOLERANCE 0.02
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

/* The kept pixels' share of the samples' variance: pixel p's n samples
 * from samples + (first ? first[p] : p spp). */
static double kept_share(const dof_lf_sample *samples, int spp, const size_t *first,
                         const unsigned char *kinds, size_t npixels)
{
    double kept = 0, all = 0;
    size_t p;
    for (p = 0; p < npixels; p++) {
        const dof_lf_sample *s = samples + (first ? first[p] : p * (size_t)spp);
        const int n = first ? (int)(first[p + 1] - first[p]) : spp;
        double m[3] = {0, 0, 0}, q = 0, v;
        int k, c, saturated = 0;
        if (n < 2)
            continue;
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
            continue;
        v = q / (3.0 * (n - 1) * n);
        all += v;
        if (kinds[p] >= DOF_RECON_FIXED && kinds[p] <= DOF_RECON_COMPLEX)
            kept += v;
    }
    return all > 0 ? kept / all : 0;
}

double dof_reconstruct_kept_share(const dof_lf_sample *samples, int spp,
                                  const unsigned char *kinds, size_t npixels)
{
    if (!samples || !kinds || spp < 1)
        return -1;
    if (spp < 2)
        return 0;
    return kept_share(samples, spp, NULL, kinds, npixels);
}

double dof_reconstruct_kept_share_counts(const dof_lf_sample *samples, const size_t *first,
                                         const unsigned char *kinds, size_t npixels)
{
    size_t p;
    if (!samples || !first || !kinds)
        return -1;
    for (p = 0; p < npixels; p++)
        if (!(first[p + 1] > first[p]))
            return -1;
    return kept_share(samples, 0, first, kinds, npixels);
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
        !(o.sharp_px >= 0 && o.sharp_px <= 1e6))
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
