/* The views' lens points: a rank-1 lattice matched to the aperture's
 * moments (docs/reconstruction.md, rule 1). */
#include "reconstruct_internal.h"

#include <math.h>

/* The symmetric square root of a symmetric positive definite 2 x 2
 * matrix {a, b; b, c} (r = {a, b, c}): (M + sqrt(det M) I) / sqrt(tr M +
 * 2 sqrt(det M)); 0 when M is not positive definite. */
static int sqrt2x2(const double m[3], double r[3])
{
    double det = m[0] * m[2] - m[1] * m[1], s, t;
    if (!(det > 0 && m[0] > 0))
        return 0;
    s = sqrt(det);
    t = sqrt(m[0] + m[2] + 2 * s);
    r[0] = (m[0] + s) / t;
    r[1] = m[1] / t;
    r[2] = (m[2] + s) / t;
    return 1;
}

/* The views' lens points: a rank-1 lattice over the unit square (point j
 * at ((j + 1/2) / views, j / golden ratio), both mod 1, the whole set
 * shifted mod 1 by two numbers from the seed) mapped to the aperture,
 * then moved and linearly transformed so that their mean is the lens
 * centre and their second moments (x^2, xy, y^2) are the aperture's (a
 * 128 x 128 midpoint quadrature of the area-uniform map).  Every pixel
 * shares these points, so they are the blur kernel of every pixel: their
 * mean would shift every blur, a second moment off would stretch every
 * blur along its axis, and a skew of the set would turn a polygon's blur.
 * A lattice's projections on every direction are even, which stratified
 * points' are not: with jittered 8 x 8 strata the x and y second moments
 * differed from the aperture's by -3.7 % and +3.7 % (ladder-wide's lens),
 * and the polygon ladder's edges matched the aperture turned by half a
 * blade better than the scene's (docs/reconstruction.md). */
void dof__recon_view_points(const dof_camera *cam, int views, uint64_t seed, double *out)
{
    enum { Q = 128 };
    double mx = 0, my = 0, v[3] = {0, 0, 0}, e[3] = {0, 0, 0}, sv[3], se[3], t[4];
    int j, a, b;
    double s1 = (double)(dof_hash64(seed * 2 + 1) >> 11) * 0x1p-53;
    double s2 = (double)(dof_hash64(seed * 2 + 2) >> 11) * 0x1p-53;
    for (j = 0; j < views; j++) {
        double uv[2];
        uv[0] = fmod((j + 0.5) / views + s1, 1.0);
        uv[1] = fmod(j * 0.61803398874989485 + s2, 1.0);
        dof_camera_lens_point(cam, uv[0], uv[1], out + 2 * j);
        mx += out[2 * j] / views;
        my += out[2 * j + 1] / views;
    }
    for (j = 0; j < views; j++) {
        double x = out[2 * j] -= mx, y = out[2 * j + 1] -= my;
        v[0] += x * x / views;
        v[1] += x * y / views;
        v[2] += y * y / views;
    }
    for (b = 0; b < Q; b++)
        for (a = 0; a < Q; a++) {
            double l[2];
            dof_camera_lens_point(cam, (a + 0.5) / Q, (b + 0.5) / Q, l);
            e[0] += l[0] * l[0] / ((double)Q * Q);
            e[1] += l[0] * l[1] / ((double)Q * Q);
            e[2] += l[1] * l[1] / ((double)Q * Q);
        }
    /* T = sqrt(E) sqrt(V)^-1 takes the views' moments V to the aperture's
     * E (T V T' = E); with too few views for V to be invertible, the
     * views are only scaled to E's trace */
    if (sqrt2x2(v, sv) && sqrt2x2(e, se)) {
        double det = sv[0] * sv[2] - sv[1] * sv[1];
        double i0 = sv[2] / det, i1 = -sv[1] / det, i2 = sv[0] / det;
        t[0] = se[0] * i0 + se[1] * i1;
        t[1] = se[0] * i1 + se[1] * i2;
        t[2] = se[1] * i0 + se[2] * i1;
        t[3] = se[1] * i1 + se[2] * i2;
    } else {
        double k = v[0] + v[2] > 0 ? sqrt((e[0] + e[2]) / (v[0] + v[2])) : 1.0;
        t[0] = t[3] = k;
        t[1] = t[2] = 0;
    }
    for (j = 0; j < views; j++) {
        double x = out[2 * j], y = out[2 * j + 1];
        out[2 * j] = t[0] * x + t[1] * y;
        out[2 * j + 1] = t[2] * x + t[3] * y;
    }
}
