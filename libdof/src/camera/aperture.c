/* Aperture warps: the unit square [0,1)^2 onto the aperture's shape, each
 * area-uniform, so uniform samples stay uniform on the lens. */
#include "dof.h"
#include "camera_internal.h"

#include <math.h>

#define PI 3.14159265358979323846

void dof_warp_square(double u, double v, double out[2])
{
    out[0] = 2.0 * dof__clamp01(u) - 1.0;
    out[1] = 2.0 * dof__clamp01(v) - 1.0;
}

void dof_warp_disk(double u, double v, double out[2])
{
    dof__warp_disk(u, v, out);
}

void dof_warp_polygon(double u, double v, int n, double rotation,
                      double out[2])
{
    double vx[DOF_MAX_BLADES + 1], vy[DOF_MAX_BLADES + 1];
    int i;
    if (n < 3 || n > DOF_MAX_BLADES || !isfinite(rotation)) {
        out[0] = out[1] = 0;
        return;
    }
    for (i = 0; i < n; i++) {
        double a = rotation + 2.0 * PI * i / n;
        vx[i] = cos(a);
        vy[i] = sin(a);
    }
    vx[n] = vx[0];
    vy[n] = vy[0];
    dof__warp_polygon_table(u, v, n, vx, vy, out);
}
