/* The render loop: lens and pixel samples from libdof's samplers, a 1-pixel
 * box filter, and pixels that depend on nothing but their own counters. */
#include "scene_internal.h"

#include <float.h>
#include <math.h>

/* A double into a float pixel, saturated at the float range (radiance or a
 * depth beyond FLT_MAX must not become inf). */
static float to_float(double v)
{
    return v > FLT_MAX ? FLT_MAX : v < -FLT_MAX ? -FLT_MAX : (float)v;
}

/* A camera ray traced for the reconstruction: its radiance, and the sample
 * as dof_lf_sample records it (smp: image position and lens sample; l: its
 * lens point, from dof_camera_rays_lens).  A first hit that reflects or
 * transmits shows light from elsewhere, at another depth and blur, so that
 * sample cannot move; but a flat mirror's shows the point it reflects at
 * that point's depth unfolded through it (DOF_LF_MIRROR, zv). */
static dof_rgb lf_trace(const dof_scene *scene, const dof_camera *cam, const dof_ray *ray,
                        const double *smp, const double *l, int transparency,
                        const uint32_t *cand, int ncand, dof_lf_sample *ls)
{
    dof_hit_info hit;
    dof_rgb c = dof__trace_camera_hit(scene, ray, transparency, cand, ncand, &hit);
    double tv;
    ls->px = (float)smp[0];
    ls->py = (float)smp[1];
    ls->lx = (float)l[0];
    ls->ly = (float)l[1];
    ls->r = to_float(c.r);
    ls->g = to_float(c.g);
    ls->b = to_float(c.b);
    ls->fixed = 0;
    ls->zv = 0;
    if (hit.t < INFINITY) {
        double z = hit.t * vdot(ray->dir, cam->forward);
        /* a grazing hit at the lens plane still needs a depth > 0 */
        ls->z = z > FLT_MIN ? to_float(z) : FLT_MIN;
        ls->fixed = (uint32_t)dof_object_fixed(&scene->objects[hit.object]);
        /* a flat mirror is a window onto the point it shows, which moves
         * by that point's depth */
        if (ls->fixed && dof_scene_mirror_unfold(scene, ray, &hit, &tv)) {
            double zv = tv * vdot(ray->dir, cam->forward);
            ls->fixed = DOF_LF_MIRROR;
            ls->zv = isinf(tv) ? INFINITY : zv > ls->z ? to_float(zv) : ls->z;
        }
    } else {
        ls->z = INFINITY;
    }
    return c;
}

/* Samples whose camera rays are made together. */
#define CHUNK 32

/* The side k of the k x k strata a pixel's n jittered samples use: the
 * largest k with k^2 <= n. */
static int strata_side(int n)
{
    int k = (int)floor(sqrt((double)n));
    while ((k + 1) * (k + 1) <= n)
        k++;
    while (k * k > n)
        k--;
    return k;
}

/* The samples an adaptive render takes for a pixel whose plan says m:
 * 1 .. DOF_MAX_SAMPLES. */
static int plan_count(uint32_t m)
{
    return m < 1 ? 1 : m > DOF_MAX_SAMPLES ? DOF_MAX_SAMPLES : (int)m;
}

size_t dof_sample_offsets(const uint32_t *spp_map, size_t npixels, size_t *first)
{
    size_t p;
    first[0] = 0;
    for (p = 0; p < npixels; p++)
        first[p + 1] = first[p] + (size_t)plan_count(spp_map[p]);
    return first[npixels];
}

dof_status dof_render_tile(const dof_scene *scene, const dof_camera *cam,
                           const dof_render_options *opt, int x0, int y0,
                           int x1, int y1, float *rgbz, size_t stride)
{
    int spp, k, x, y, transparency, ncand;
    uint32_t cand[256];
    dof_render_options o = {0};
    if (!scene || !cam || !rgbz)
        return DOF_ERR_NULL;
    if (opt)
        o = *opt;
    spp = o.spp > 0 ? o.spp : dof_scene_default_spp(scene, cam);
    if (spp > DOF_MAX_SAMPLES || o.spp < 0)
        return DOF_ERR_LIMIT;
    if (x0 < 0 || y0 < 0 || x1 > cam->width || y1 > cam->height || x0 > x1 ||
        y0 > y1 || stride < (size_t)(x1 - x0))
        return DOF_ERR_OUT_OF_RANGE;
    if (o.adaptive && !o.spp_map)
        return DOF_ERR_NULL;
    if (o.adaptive && o.samples && !o.sample_first)
        return DOF_ERR_NULL;
    /* an adaptive render's samples go where the offsets say: every pixel of
     * the tile must have room for exactly its count, checked before any
     * is written */
    if (o.adaptive && o.samples)
        for (y = y0; y < y1; y++)
            for (x = x0; x < x1; x++) {
                size_t p = (size_t)y * (size_t)cam->width + (size_t)x;
                size_t n = (size_t)plan_count(o.spp_map[p]);
                if (!(o.sample_first[p + 1] >= o.sample_first[p] &&
                      o.sample_first[p + 1] - o.sample_first[p] == n))
                    return DOF_ERR_OUT_OF_RANGE;
            }
    if ((unsigned)o.sampler > (unsigned)DOF_SAMPLER_RANDOM ||
        (unsigned)o.filter > (unsigned)DOF_FILTER_POINT)
        return DOF_ERR_OUT_OF_RANGE;
    transparency = dof__scene_has_transparency(scene);
    /* Camera rays of this tile test only the objects their blurred view can
     * reach (all of them when there are too many to list). */
    ncand = dof__camera_candidates(scene, cam, x0, y0, x1, y1, cand, 256);
    k = strata_side(spp);
    for (y = y0; y < y1; y++)
        for (x = x0; x < x1; x++) {
            float *px = rgbz + 4 * ((size_t)(y - y0) * stride + (size_t)(x - x0));
            double sr = 0, sg = 0, sb = 0;
            dof_ray pin = dof_camera_pinhole_ray(cam, x + 0.5, y + 0.5);
            dof_hit_info hit;
            int s, n = spp, kk = k;
            if (o.adaptive) {
                /* this pixel's own count; its jittered strata from it */
                n = plan_count(o.spp_map[(size_t)y * (size_t)cam->width + (size_t)x]);
                kk = strata_side(n);
            }
            dof_pixel_sampler ps;
            dof__strata strata;
            dof_pixel_sampler_init(&ps, o.seed, (uint32_t)x - (uint32_t)o.sample_dx,
                                   (uint32_t)y - (uint32_t)o.sample_dy);
            dof__strata_init(&strata, (uint32_t)kk);
            /* Rays a chunk at a time: dof_camera_rays overlaps their long
             * arithmetic (it gives the same bits as one call a ray). */
            for (s = 0; s < n; s += CHUNK) {
                double smp[4 * CHUNK], lens[2 * CHUNK];
                dof_ray rays[CHUNK];
                int m = n - s < CHUNK ? n - s : CHUNK, i;
                if (o.sampler != DOF_SAMPLER_RANDOM)
                    dof__pixel_jittered_batch(&ps, (uint32_t)s, (uint32_t)m, &strata, smp);
                for (i = 0; i < m; i++) {
                    double *p = smp + 4 * i, *l = smp + 4 * i + 2;
                    if (o.sampler == DOF_SAMPLER_RANDOM) {
                        dof_pixel_random(&ps, (uint32_t)(s + i), DOF_DIM_PIXEL, p);
                        dof_pixel_random(&ps, (uint32_t)(s + i), DOF_DIM_LENS, l);
                    }
                    if (o.filter == DOF_FILTER_POINT)
                        p[0] = p[1] = 0.5;
                    p[0] += x;
                    p[1] += y;
                }
                /* the lens points too where the samples are kept */
                dof_camera_rays_lens(cam, (size_t)m, smp, rays, o.samples ? lens : NULL);
                for (i = 0; i < m; i++) {
                    dof_rgb c;
                    if (o.samples) {
                        size_t gp = (size_t)y * (size_t)cam->width + (size_t)x;
                        dof_lf_sample *ls = o.samples + (size_t)(s + i) +
                                            (o.adaptive ? o.sample_first[gp] : gp * (size_t)spp);
                        c = lf_trace(scene, cam, &rays[i], smp + 4 * i, lens + 2 * i,
                                     transparency, cand, ncand, ls);
                    } else {
                        c = dof__trace_camera(scene, &rays[i], transparency, cand, ncand);
                    }
                    sr += c.r;
                    sg += c.g;
                    sb += c.b;
                }
            }
            px[0] = to_float(sr / n);
            px[1] = to_float(sg / n);
            px[2] = to_float(sb / n);
            /* the pinhole probe, among the tile's candidates like any camera
             * ray: Z, and the surface id when asked for */
            if (dof__nearest_among(scene, &pin, cand, ncand, &hit)) {
                px[3] = to_float(hit.t * (pin.dir.x * cam->forward.x + pin.dir.y * cam->forward.y +
                                          pin.dir.z * cam->forward.z));
                if (o.ids)
                    o.ids[(size_t)y * (size_t)cam->width + (size_t)x] =
                        (float)(1 + 8 * hit.object + (size_t)hit.face);
            } else {
                px[3] = 0.0f;
                if (o.ids)
                    o.ids[(size_t)y * (size_t)cam->width + (size_t)x] = 0.0f;
            }
        }
    return DOF_OK;
}
