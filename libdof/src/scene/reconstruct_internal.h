/* What the reconstruction's files (reconstruct*.c) share: the views'
 * lens points (reconstruct_views.c), the geometry of the image border
 * (reconstruct_border.c) and each sample's cell in a view
 * (reconstruct_cells.c).  reconstruct.c holds the stages that use them;
 * docs/reconstruction.md gives the rule and the choices. */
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
/* two depths whose motions over the lens differ by less than this (px)
 * are one surface (same_surface) */
#define MERGE_PX 0.5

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

/* The views' lens points, views of them from the seed, into out (x, y
 * pairs, metres on the lens). */
void dof__recon_view_points(const dof_camera *cam, int views, uint64_t seed, double *out);

/* The means over the neighbours of pixel (x, y) of their least and
 * greatest shifts (crange: two a pixel), into c0 and c1. */
void dof__recon_neighbour_shifts(const float *crange, int w, int h, int x, int y, double *c0,
                                 double *c1);

/* A pixel's spp samples' radiance summed into sum, all of them or (t not
 * NULL) those whose lens points would show what was not traced; how many. */
int dof__recon_own_sum(const dof_lf_sample *s, int spp, const border_test *t, double sum[3]);

/* dof__recon_own_sum over the pixels at Chebyshev distance ring from
 * (x, y) (pixel p's samples from first[p], or p spp when first is NULL);
 * how many. */
int dof__recon_ring_sum(const dof_lf_sample *samples, const size_t *first, int w, int h, int spp,
                        int x, int y, int ring, const border_test *t, double sum[3]);

/* The cell of each of the splat list's n samples in the view from lens
 * point (lv0, lv1), into cid (dump where it lands outside the grid). */
void dof__recon_splat_cells(size_t n, size_t nmax, const float *spx, double lv0, double lv1,
                            int cells, double cx0, double cy0, double cw, double ch, int32_t cwn,
                            int32_t dump, int32_t *cid);

#endif
