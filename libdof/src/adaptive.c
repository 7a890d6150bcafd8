/* The adaptive sampling plan (see dof.h, dof_adaptive_plan). */
#include "dof.h"
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Blur radius below which a contributor counts as in focus, px. */
#define IN_FOCUS_R 0.25
/* Fewest samples for a blurred pixel. */
#define MIN_BLURRED 4

/* Running maximum over a window of half-size r along rows (dir 0) or
 * columns (dir 1) of a w x h float image, in place, by the van Herk /
 * Gil-Werman prefix-suffix method: O(1) per pixel for any r. */
static void max_filter(float *img, int w, int h, int r, int dir, float *tmp, float *pre,
                       float *suf)
{
    int n = dir ? h : w, lines = dir ? w : h, line, i, win = 2 * r + 1;
    for (line = 0; line < lines; line++) {
        for (i = 0; i < n; i++)
            tmp[i] = dir ? img[(size_t)i * w + line] : img[(size_t)line * w + i];
        for (i = 0; i < n; i++)
            pre[i] = i % win == 0 ? tmp[i] : (tmp[i] > pre[i - 1] ? tmp[i] : pre[i - 1]);
        for (i = n - 1; i >= 0; i--)
            suf[i] = (i % win == win - 1 || i == n - 1) ? tmp[i]
                                                        : (tmp[i] > suf[i + 1] ? tmp[i] : suf[i + 1]);
        for (i = 0; i < n; i++) {
            int lo = i - r < 0 ? 0 : i - r, hi = i + r >= n ? n - 1 : i + r;
            float m = suf[lo] > pre[hi] ? suf[lo] : pre[hi];
            /* [lo, hi] spans at most two windows: suffix of lo's window and
             * prefix of hi's window cover it exactly */
            if (dir)
                img[(size_t)i * w + line] = m;
            else
                img[(size_t)line * w + i] = m;
        }
    }
}

dof_status dof_adaptive_plan(const dof_scene *scene, const dof_camera *cam,
                             const dof_render_options *opt, uint32_t *map)
{
    int w, h, x, y, spp, cap, lvl;
    size_t n, i;
    float *R = NULL, *need = NULL, *mask = NULL, *tmp = NULL, *pre = NULL, *suf = NULL;
    uint32_t *id = NULL;
    double ref;
    dof_status st = DOF_OK;
    if (!scene || !cam || !opt || !map)
        return DOF_ERR_NULL;
    w = cam->width;
    h = cam->height;
    spp = opt->spp > 0 ? opt->spp : (scene->camera.samples > 0 ? scene->camera.samples : 1);
    cap = opt->max_spp > 0 ? opt->max_spp : 4 * spp;
    if (spp > DOF_MAX_SAMPLES || cap > DOF_MAX_SAMPLES || opt->spp < 0 || opt->max_spp < 0)
        return DOF_ERR_LIMIT;
    ref = opt->ref_radius > 0 ? opt->ref_radius : 4.0;
    if (!isfinite(ref))
        return DOF_ERR_OUT_OF_RANGE;
    n = (size_t)w * (size_t)h;
    R = malloc(n * sizeof *R);
    need = malloc(n * sizeof *need);
    mask = malloc(n * sizeof *mask);
    id = malloc(n * sizeof *id);
    tmp = malloc((size_t)(w > h ? w : h) * sizeof *tmp);
    pre = malloc((size_t)(w > h ? w : h) * sizeof *pre);
    suf = malloc((size_t)(w > h ? w : h) * sizeof *suf);
    if (!R || !need || !mask || !id || !tmp || !pre || !suf) {
        st = DOF_ERR_NO_MEMORY;
        goto done;
    }
    /* the probe: what each pixel centre sees, and how blurred it is */
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            dof_ray r = dof_camera_pinhole_ray(cam, x + 0.5, y + 0.5);
            dof_hit_info hit;
            size_t k = (size_t)y * w + x;
            if (dof_scene_intersect(scene, &r, 0.0, &hit)) {
                double depth = hit.t * (r.dir.x * cam->forward.x + r.dir.y * cam->forward.y +
                                        r.dir.z * cam->forward.z);
                double c = depth > 0 ? dof_coc_px(&cam->lens, depth, w, h) : 0;
                R[k] = isfinite(c) ? (float)(0.5 * c) : 0.0f;
                id[k] = (uint32_t)(1 + 8 * hit.object + (size_t)hit.face);
            } else {
                R[k] = 0;
                id[k] = 0;
            }
            need[k] = 0;
        }
    /* splat each blur over its reach, level by level (radii in steps of
     * sqrt 2, each level dilated by the top of its range plus one pixel, so
     * the result can only err on the side of more samples) */
    for (lvl = 0; lvl < 64; lvl++) {
        double lo = IN_FOCUS_R * pow(2.0, lvl / 2.0), hi = IN_FOCUS_R * pow(2.0, (lvl + 1) / 2.0);
        int any = 0, rad;
        if (lo > 2.0 * (w > h ? w : h))
            break;
        for (i = 0; i < n; i++) {
            mask[i] = R[i] >= lo && R[i] < hi ? 1.0f : 0.0f;
            any |= mask[i] != 0;
        }
        if (!any)
            continue;
        rad = (int)ceil(hi) + 1;
        if (rad > w + h)
            rad = w + h;
        max_filter(mask, w, h, rad, 0, tmp, pre, suf);
        max_filter(mask, w, h, rad, 1, tmp, pre, suf);
        for (i = 0; i < n; i++)
            if (mask[i] != 0 && need[i] < (float)hi)
                need[i] = (float)hi;
    }
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            size_t k = (size_t)y * w + x;
            int dx, dy, edge = 0;
            double m;
            for (dy = -1; dy <= 1 && !edge; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int xx = x + dx, yy = y + dy;
                    if (xx >= 0 && yy >= 0 && xx < w && yy < h && id[(size_t)yy * w + xx] != id[k]) {
                        edge = 1;
                        break;
                    }
                }
            if (need[k] < IN_FOCUS_R) {
                map[k] = edge ? (uint32_t)spp : 1u;
                continue;
            }
            m = ceil(spp * (need[k] / ref) * (need[k] / ref));
            if (m < MIN_BLURRED)
                m = MIN_BLURRED;
            if (edge && m < spp)
                m = spp;
            if (m > cap)
                m = cap;
            map[k] = (uint32_t)m;
        }
done:
    free(R);
    free(need);
    free(mask);
    free(id);
    free(tmp);
    free(pre);
    free(suf);
    return st;
}
