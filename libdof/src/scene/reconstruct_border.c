/* Near the image border: which neighbours' shifts judge a pixel, and the
 * sums of the samples that stand for the part of its lens the views
 * cannot show (docs/reconstruction.md, rule 6). */
#include "reconstruct_internal.h"

#include <stdlib.h>

/* The means over the (up to) eight neighbours of pixel (x, y) of the
 * least and of the greatest shift among each one's samples (crange: two
 * a pixel, the image's), into c0 and c1; left as they are if it has none
 * (a one-pixel image). */
void dof__recon_neighbour_shifts(const float *crange, int w, int h, int x, int y, double *c0, double *c1)
{
    double lo = 0, hi = 0;
    int nx, ny, any = 0;
    for (ny = y - 1; ny <= y + 1; ny++)
        for (nx = x - 1; nx <= x + 1; nx++) {
            const float *c;
            if ((nx == x && ny == y) || nx < 0 || ny < 0 || nx >= w || ny >= h)
                continue;
            c = crange + 2 * ((size_t)ny * (size_t)w + (size_t)nx);
            lo += c[0];
            hi += c[1];
            any++;
        }
    if (any) {
        *c0 = lo / any;
        *c1 = hi / any;
    }
}

/* The radiance of a pixel's spp samples summed into sum (added to it):
 * all of them, or with t only those whose lens points would show what was
 * not traced.  Returns how many were summed. */
int dof__recon_own_sum(const dof_lf_sample *s, int spp, const border_test *t, double sum[3])
{
    int k, n = 0;
    for (k = 0; k < spp; k++)
        if (!t || !sees_traced(t, s[k].lx, s[k].ly)) {
            sum[0] += s[k].r;
            sum[1] += s[k].g;
            sum[2] += s[k].b;
            n++;
        }
    return n;
}

/* The samples of the pixels at Chebyshev distance `ring` from (x, y)
 * whose lens points would show, at the pixel of t, what was not traced,
 * summed into sum (added to it; dof__recon_own_sum for each; pixel p's
 * samples from first[p], or p spp where first is NULL).  Returns how many were
 * summed. */
int dof__recon_ring_sum(const dof_lf_sample *samples, const size_t *first, int w, int h, int spp,
                        int x, int y, int ring, const border_test *t, double sum[3])
{
    int nx, ny, n = 0;
    for (ny = y - ring; ny <= y + ring; ny++)
        for (nx = x - ring; nx <= x + ring; nx++)
            if (nx >= 0 && ny >= 0 && nx < w && ny < h && (abs(nx - x) == ring || abs(ny - y) == ring)) {
                size_t gp = (size_t)ny * (size_t)w + (size_t)nx;
                n += first ? dof__recon_own_sum(samples + first[gp], (int)(first[gp + 1] - first[gp]), t, sum)
                           : dof__recon_own_sum(samples + gp * (size_t)spp, spp, t, sum);
            }
    return n;
}
