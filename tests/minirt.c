/* A small right-handed, float-based renderer that takes its camera from
 * libdof: x right, y up, the camera looking along -z, a few lit spheres
 * and two emissive discs facing the camera, out of focus.  It measures the
 * discs' blur in its own image and compares it with dof_coc_px: exit 0 when
 * every disc is within 0.1 px + 1 % of the prediction.  Written in the
 * common subset of C99 and C++17; built against the single-file dof.h
 * (MINIRT_DROPIN: the implementation in this file) and against the
 * installed library (tests/integration.sh).  Its vector functions have
 * the names of the library's private ones (v3, vsub, vdot): the drop-in
 * renames those, so both live in this one translation unit. */
#ifdef MINIRT_DROPIN
#define DOF_IMPLEMENTATION
#endif
#include "dof.h"
#include <math.h>
#include <stdio.h>

typedef struct vec { float x, y, z; } vec;
static vec v3(float x, float y, float z) { vec v; v.x = x; v.y = y; v.z = z; return v; }
static vec vsub(vec a, vec b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static float vdot(vec a, vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static dof_vec3 to_dof(vec a) { dof_vec3 d; d.x = a.x; d.y = a.y; d.z = a.z; return d; }

enum { W = 192, H = 128, SPP = 120, NS = 3, ND = 2 };
static const float sphere[NS][4] = {{0, 0, -1, 0.12f}, {0.35f, -0.25f, -2.5f, 0.3f},
                                    {-0.2f, 0.3f, -1.6f, 0.1f}};
/* discs: centre x, y, z (normal +z, towards the camera), radius */
static const float disc[ND][4] = {{-1.2f, -0.3f, -4, 0.15f}, {0.12f, 0.08f, -0.5f, 0.02f}};
static float image[H][W], cover[ND][H][W];

/* Nearest hit along the ray: the object (spheres 0.., discs NS..) or -1. */
static int trace(vec o, vec d, float *t_hit)
{
    int k, best = -1;
    float tb = INFINITY;
    for (k = 0; k < NS; k++) {
        vec f = vsub(o, v3(sphere[k][0], sphere[k][1], sphere[k][2]));
        float b = vdot(f, d), c = vdot(f, f) - sphere[k][3] * sphere[k][3], h = b * b - c;
        if (h >= 0 && -b - sqrtf(h) > 0 && -b - sqrtf(h) < tb) {
            tb = -b - sqrtf(h);
            best = k;
        }
    }
    for (k = 0; k < ND; k++) {
        float t = (disc[k][2] - o.z) / d.z, x = o.x + t * d.x - disc[k][0];
        float y = o.y + t * d.y - disc[k][1];
        if (t > 0 && t < tb && x * x + y * y < disc[k][3] * disc[k][3]) {
            tb = t;
            best = NS + k;
        }
    }
    *t_hit = tb;
    return best;
}

/* The blur diameter of disc k, measured: the second moment of its light
 * about its centroid is a^2/2 (the sharp disc of image radius a) + b^2/2
 * (the blur disk of radius b) + 1/6 (the 1-px box of each pixel). */
static double measured_blur(int k, double a)
{
    double s = 0, sx = 0, sy = 0, m2 = 0, cx, cy;
    int i, j;
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++) {
            s += cover[k][j][i];
            sx += cover[k][j][i] * (i + 0.5);
            sy += cover[k][j][i] * (j + 0.5);
        }
    cx = sx / s;
    cy = sy / s;
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++)
            m2 += cover[k][j][i] * ((i + 0.5 - cx) * (i + 0.5 - cx) + (j + 0.5 - cy) * (j + 0.5 - cy));
    m2 = m2 / s - a * a / 2 - 1.0 / 6;
    return 2 * sqrt(m2 > 0 ? 2 * m2 : 0);
}

int main(void)
{
    dof_camera cam;
    dof_camera_desc desc;
    dof_vec3 right = {1, 0, -1};  /* look_at + this renderer's right (+x) */
    vec light = v3(0.48f, 0.64f, 0.6f);
    double px, cx, cy, depth;
    int i, j, s, k, fails = 0;
    desc.lens.focal_length = 0;   /* every field set: C and C++ alike */
    desc.lens.film_width = desc.lens.film_height = 0;
    desc.lens.focus_distance = desc.lens.rotation = 0;
    desc.lens.f_number = 1.0;
    desc.lens.aperture = DOF_APERTURE_DISK;
    desc.lens.blades = 0;
    desc.lens.fov_model = DOF_FOV_FIXED;
    desc.lens.fit = DOF_FIT_VERTICAL;
    desc.width = W;
    desc.height = H;
    desc.eye = desc.up = desc.look_at = to_dof(v3(0, 0, 0));
    desc.look_at.z = -1;
    desc.up.y = 1;
    desc.handedness = DOF_RIGHT_HANDED;
    if (dof_focal_length_for_fov(&desc.lens, 30 * 3.14159265358979 / 180, DOF_FIT_VERTICAL,
                                 &desc.lens.focal_length) != DOF_OK ||
        dof_focus_on(&desc, to_dof(v3(sphere[0][0], sphere[0][1], sphere[0][2]))) != DOF_OK ||
        dof_camera_init(&cam, &desc) != DOF_OK)
        return fprintf(stderr, "minirt: camera rejected\n"), 1;
    /* handedness, in one line: a point right of the view axis lands right of centre */
    if (!dof_camera_project(&cam, right, &px, NULL, NULL) || !(px > W / 2.0))
        return fprintf(stderr, "minirt: the image is mirrored (handedness)\n"), 1;
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++) {
            dof_pixel_sampler ps;
            dof_pixel_sampler_init(&ps, 1, (uint32_t)i, (uint32_t)j);
            for (s = 0; s < SPP; s++) {
                double p[2], l[2];
                float o[3], d[3], t;
                int hit;
                dof_pixel_stratified(&ps, (uint32_t)s, SPP, DOF_DIM_PIXEL, p);
                dof_pixel_stratified(&ps, (uint32_t)s, SPP, DOF_DIM_LENS, l);
                dof_camera_ray_f(&cam, i + p[0], j + p[1], l[0], l[1], o, d);
                hit = trace(v3(o[0], o[1], o[2]), v3(d[0], d[1], d[2]), &t);
                if (hit >= NS) {
                    image[j][i] += 1.0f / SPP;
                    cover[hit - NS][j][i] += 1.0f / SPP;
                } else if (hit >= 0) {   /* Lambert under a distant light */
                    vec n = vsub(v3(o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]),
                                v3(sphere[hit][0], sphere[hit][1], sphere[hit][2]));
                    image[j][i] += fmaxf(0, vdot(n, light) / sphere[hit][3]) / SPP;
                }
            }
        }
    for (k = 0; k < ND; k++) {
        dof_vec3 c = to_dof(v3(disc[k][0], disc[k][1], disc[k][2])), e = c;
        double want, got, a;
        e.x += disc[k][3];
        dof_camera_project(&cam, c, &cx, &cy, &depth);
        dof_camera_project(&cam, e, &a, NULL, NULL);
        a -= cx;   /* the sharp disc's image radius, px */
        want = dof_coc_px(&cam.lens, depth, W, H);
        got = measured_blur(k, a);
        printf("disc at depth %.2f: blur %.3f px, dof_coc_px %.3f px\n", depth, got, want);
        fails += !(fabs(got - want) <= 0.1 + 0.01 * want);
    }
    return fails ? fprintf(stderr, "minirt: blur off the prediction\n"), 1 : 0;
}
