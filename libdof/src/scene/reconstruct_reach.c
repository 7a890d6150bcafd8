/* The most any reconstruction by the thin-lens rule can gain: how many
 * traced samples lie within a pixel's reach (dof_scene.h,
 * dof_reconstruct_pixel_reach; its sums over an image are in
 * reconstruct_options.c; docs/reconstruction.md, "What the samples within
 * reach allow"). */
#include "reconstruct_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

/* The aperture's widths along the image's x and y and its area, in
 * metres of lens.  A disk is exact; a square or a polygon from its
 * vertices (rotated as the camera turns them). */
static void aperture_extent(const dof_camera *cam, double *wx, double *wy, double *area)
{
    const double R = cam->lens_radius;
    double vx[DOF_MAX_BLADES + 1], vy[DOF_MAX_BLADES + 1];
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, a = 0;
    int n, i;
    if (cam->lens.aperture == DOF_APERTURE_SQUARE) {
        static const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
        n = 4;
        for (i = 0; i < 4; i++) {
            vx[i] = cam->rot_c * sx[i] - cam->rot_s * sy[i];
            vy[i] = cam->rot_s * sx[i] + cam->rot_c * sy[i];
        }
    } else if (cam->lens.aperture == DOF_APERTURE_POLYGON) {
        n = cam->poly_n;
        for (i = 0; i < n; i++) {
            vx[i] = cam->poly_x[i];
            vy[i] = cam->poly_y[i];
        }
    } else {
        *wx = *wy = 2 * R;
        *area = 3.14159265358979323846 * R * R;
        return;
    }
    for (i = 0; i < n; i++) {
        int j = (i + 1) % n;
        x0 = vx[i] < x0 ? vx[i] : x0;
        x1 = vx[i] > x1 ? vx[i] : x1;
        y0 = vy[i] < y0 ? vy[i] : y0;
        y1 = vy[i] > y1 ? vy[i] : y1;
        a += vx[i] * vy[j] - vx[j] * vy[i];
    }
    *wx = (x1 - x0) * R;
    *wy = (y1 - y0) * R;
    *area = fabs(a) * 0.5 * R * R;
}

/* The image area (pixels) whose samples one surface of shift c can bring
 * into a pixel: the pixel (1 x 1) grown by the blur kernel, the aperture
 * scaled by |c|; for a convex kernel of widths kx, ky and area A that is
 * 1 + kx + ky + A. */
static double reach_area(double c, double wx, double wy, double area)
{
    c = fabs(c);
    return 1.0 + c * (wx + wy) + c * c * area;
}

double dof_reconstruct_pixel_reach(const dof_camera *cam, const dof_lf_sample *s, int n,
                                   unsigned char kind)
{
    double wx, wy, area, cmin = INFINITY, cmax = -INFINITY, zmin = INFINITY, zmax = 0, span, g;
    double cv = 0;   /* what flat mirrors show: the largest shift */
    int k, windows = 0, valid = 0;
    if (!cam || !s || n < 1)
        return -1;
    if (dof__recon_kept_kind(kind))
        return 1;
    if (cam->lens_radius == 0)
        return 1;
    for (k = 0; k < n; k++) {
        double z = s[k].z, c;
        if (!(z > 0))
            continue;
        c = dof_reconstruct_shift(cam, z);
        valid++;
        if (s[k].fixed == DOF_LF_MIRROR && s[k].zv > 0) {
            double v = dof_reconstruct_shift(cam, s[k].zv);
            cv = fabs(v) > fabs(cv) ? v : cv;
            windows++;
        }
        cmin = c < cmin ? c : cmin;
        cmax = c > cmax ? c : cmax;
        zmin = z < zmin ? z : zmin;
        zmax = z > zmax ? z : zmax;
    }
    if (!(cmin <= cmax))
        return 1;
    aperture_extent(cam, &wx, &wy, &area);
    span = 2.0 * lens_reach(cam);
    /* one surface (the larger area of its ends: a slanted surface's samples
     * reach as far as its most blurred part), else the nearest surface's:
     * it decides which lens points see it and which see what lies behind,
     * and only rays within its own blur of the pixel tell that */
    if ((cmax - cmin) * span < MERGE_PX ||
        (isfinite(zmax) && zmax <= zmin * (1.0 + DOF_RECON_DEFAULT_TOLERANCE))) {
        /* a flat mirror's window alone: the pixel sees what the mirror
         * shows, from within that content's blur, whatever the window's */
        if (windows == valid)
            return reach_area(cv, wx, wy, area);
        g = reach_area(fabs(cmin) > fabs(cmax) ? cmin : cmax, wx, wy, area);
    } else
        g = reach_area(cmax, wx, wy, area);
    /* where a window covers part of the pixel, what it shows reaches it
     * from within its own blur */
    if (cv != 0 && reach_area(cv, wx, wy, area) > g)
        g = reach_area(cv, wx, wy, area);
    return g;
}

int dof_reconstruct_own_kind(const dof_camera *cam, const dof_lf_sample *s, int n,
                             const dof_reconstruct_options *opt)
{
    dof_reconstruct_options o;
    float *sh, *own;
    same_rule rule;
    int k, kind;
    if (!cam || !s || n < 1 || n > DOF_MAX_SAMPLES || dof_reconstruct_defaults(opt, &o) != DOF_OK)
        return -1;
    for (k = 0; k < n; k++)
        if (!dof__recon_sample_ok(&s[k]))
            return -1;
    sh = malloc(3 * (size_t)n * sizeof *sh);
    if (!sh)
        return -1;
    own = sh + 2 * n;
    /* the shifts and the rule as dof_reconstruct_rows takes them */
    for (k = 0; k < n; k++) {
        sh[k] = dof__recon_fixed(&s[k]) ? 0.0f : (float)dof_reconstruct_shift(cam, s[k].z);
        sh[n + k] = dof__recon_mirror(&s[k]) ? (float)dof_reconstruct_shift(cam, s[k].zv) : sh[k];
    }
    rule = surface_rule(cam, o.depth_tolerance);
    kind = dof__recon_own_kind(s, sh, sh + n, n, lens_reach(cam), o.sharp_px, &rule, 3, own);
    free(sh);
    return kind;
}
