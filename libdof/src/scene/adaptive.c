/* The adaptive sampling plan (see dof_scene.h, dof_adaptive_plan). */
#include "scene_internal.h"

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
    int n = dir ? h : w, lines = dir ? w : h, line, i, b, win = 2 * r + 1;
    for (line = 0; line < lines; line++) {
        int any = 0;
        for (i = 0; i < n; i++) {
            tmp[i] = dir ? img[(size_t)i * w + line] : img[(size_t)line * w + i];
            any |= tmp[i] != 0;
        }
        if (!any)
            continue;   /* nothing to spread: the line stays zero */
        /* running maxima within blocks of win samples, forwards and back */
        for (b = 0; b < n; b += win) {
            int e = b + win < n ? b + win : n;
            pre[b] = tmp[b];
            for (i = b + 1; i < e; i++)
                pre[i] = tmp[i] > pre[i - 1] ? tmp[i] : pre[i - 1];
            suf[e - 1] = tmp[e - 1];
            for (i = e - 2; i >= b; i--)
                suf[i] = tmp[i] > suf[i + 1] ? tmp[i] : suf[i + 1];
        }
        for (i = 0; i < n; i++) {
            int lo = i - r < 0 ? 0 : i - r, hi = i + r >= n ? n - 1 : i + r;
            /* [lo, hi] spans at most two blocks: the suffix of lo's block
             * and the prefix of hi's cover it exactly */
            float m = suf[lo] > pre[hi] ? suf[lo] : pre[hi];
            if (dir)
                img[(size_t)i * w + line] = m;
            else
                img[(size_t)line * w + i] = m;
        }
    }
}

/* Whether an object's radiance can vary across its surface: lit by a
 * point light, reflecting or transmitting.  Otherwise it is a constant
 * (ambient and emission only) and a blurred view of its interior is too. */
static int varies(const dof_scene *sc, const dof_object *o)
{
    return (o->finish.diffuse != 0 && sc->n_lights > 0) || o->finish.reflection.r != 0 ||
           o->finish.reflection.g != 0 || o->finish.reflection.b != 0 || o->filter != 0 ||
           o->transmit != 0;
}

/* The level of a radius r >= IN_FOCUS_R: floor(2 log2(r / IN_FOCUS_R)),
 * from its binary exponent (no log2 per pixel); levels step by sqrt 2. */
static int level_of(double r)
{
    int e;
    double m = frexp(r / IN_FOCUS_R, &e);   /* r / IN_FOCUS_R = m 2^e, m in [0.5, 1) */
    int l = 2 * (e - 1) + (m >= 0.70710678118654752440 ? 1 : 0);
    return l < 0 ? 0 : l > 63 ? 63 : l;
}

/* dst[x] = the largest val[y] (or, without val, the largest radius src[y],
 * rounded up to the largest radius of its level) over the y whose reach,
 * the square of half-size src[y] + sqrt(1/2) px around y (the blur's reach
 * and half the diagonal of the 1-px box filter), covers x.  Radii go in
 * levels of sqrt 2, each dilated by the largest radius it holds, so the
 * result only errs towards larger radii (more samples, never fewer), and
 * not at all where a level holds one radius (a card's edges all blur
 * alike); every level costs O(pixels) whatever its radius, and rows and
 * columns with nothing to spread are skipped. */
static void splat_values(const float *src, const float *val, float *dst, int w, int h,
                         float *mask, float *tmp, float *pre, float *suf)
{
    size_t n = (size_t)w * (size_t)h, i;
    int lvl;
    uint64_t present = 0;
    float top[64] = {0};
    for (i = 0; i < n; i++)
        dst[i] = 0;
    for (i = 0; i < n; i++)
        if (src[i] >= IN_FOCUS_R) {
            int l = level_of(src[i]);
            present |= (uint64_t)1 << l;
            top[l] = src[i] > top[l] ? src[i] : top[l];
        }
    for (lvl = 0; lvl < 64; lvl++) {
        double hi = top[lvl];
        int rad;
        if (!(present >> lvl & 1))
            continue;
        for (i = 0; i < n; i++)
            mask[i] = src[i] >= IN_FOCUS_R && level_of(src[i]) == lvl ? (val ? val[i] : 1.0f)
                                                                       : 0.0f;
        rad = hi + 1.0 < (double)(w + h) ? (int)ceil(hi + 0.70710678118654752440) : w + h;
        max_filter(mask, w, h, rad, 0, tmp, pre, suf);
        max_filter(mask, w, h, rad, 1, tmp, pre, suf);
        for (i = 0; i < n; i++)
            if (mask[i] != 0) {
                float v = val ? mask[i] : (float)hi;
                if (dst[i] < v)
                    dst[i] = v;
            }
    }
}

/* dst[x] = the largest radius src[y] whose reach covers x. */
static void splat(const float *src, float *dst, int w, int h, float *mask, float *tmp,
                  float *pre, float *suf)
{
    splat_values(src, NULL, dst, w, h, mask, tmp, pre, suf);
}

/* The contrast a band pixel's lens can see: the range (max - min) of the
 * probe's radiance L over the square of half-size band + 1 around it, the
 * region its blurred view mixes.  The step across the edge alone misses
 * what lies behind it: a lit sphere's dark limb against the background is
 * a small step, but a pixel blurred across it also sees the bright face.
 * Pixels go in groups by their band level (one radius each); each group's
 * max and min filters run over the group's bounding box grown by that
 * radius, so the cost is about the area the bands cover. */
static dof_status band_range(const float *band, const float *L, float *out, int w, int h,
                             float *tmp, float *pre, float *suf)
{
    size_t n = (size_t)w * (size_t)h, i;
    uint64_t present = 0;
    int lvl;
    float *mx = NULL, *mn = NULL;
    for (i = 0; i < n; i++) {
        out[i] = 0;
        if (band[i] >= IN_FOCUS_R)
            present |= (uint64_t)1 << level_of(band[i]);
    }
    if (!present)
        return DOF_OK;
    mx = malloc(n * sizeof *mx);
    mn = malloc(n * sizeof *mn);
    if (!mx || !mn) {
        free(mx);
        free(mn);
        return DOF_ERR_NO_MEMORY;
    }
    for (lvl = 0; lvl < 64; lvl++) {
        int x, y, x0 = w, y0 = h, x1 = -1, y1 = -1, rad, bw, bh;
        float top = 0;
        if (!(present >> lvl & 1))
            continue;
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                float b = band[(size_t)y * w + x];
                if (b >= IN_FOCUS_R && level_of(b) == lvl) {
                    x0 = x < x0 ? x : x0;
                    x1 = x > x1 ? x : x1;
                    y0 = y < y0 ? y : y0;
                    y1 = y > y1 ? y : y1;
                    top = b > top ? b : top;
                }
            }
        rad = top + 1.0 < (double)(w + h) ? (int)ceil(top) + 1 : w + h;
        /* the box, grown by rad and clipped to the image */
        x0 = x0 - rad > 0 ? x0 - rad : 0;
        y0 = y0 - rad > 0 ? y0 - rad : 0;
        x1 = x1 + rad < w - 1 ? x1 + rad : w - 1;
        y1 = y1 + rad < h - 1 ? y1 + rad : h - 1;
        bw = x1 - x0 + 1;
        bh = y1 - y0 + 1;
        for (y = 0; y < bh; y++)
            for (x = 0; x < bw; x++) {
                float v = L[(size_t)(y0 + y) * w + (size_t)(x0 + x)];
                mx[(size_t)y * bw + x] = v;
                mn[(size_t)y * bw + x] = -v;
            }
        max_filter(mx, bw, bh, rad, 0, tmp, pre, suf);
        max_filter(mx, bw, bh, rad, 1, tmp, pre, suf);
        max_filter(mn, bw, bh, rad, 0, tmp, pre, suf);
        max_filter(mn, bw, bh, rad, 1, tmp, pre, suf);
        for (y = 0; y < bh; y++)
            for (x = 0; x < bw; x++) {
                size_t k = (size_t)(y0 + y) * w + (size_t)(x0 + x), kb = (size_t)y * bw + x;
                if (band[k] >= IN_FOCUS_R && level_of(band[k]) == lvl)
                    out[k] = mx[kb] + mn[kb];   /* max - min */
            }
    }
    free(mx);
    free(mn);
    return DOF_OK;
}

dof_status dof_adaptive_plan(const dof_scene *scene, const dof_camera *cam,
                             const dof_render_options *opt, uint32_t *map)
{
    int w, h, x, y, spp, cap;
    size_t n, i;
    float *R = NULL, *edgeR = NULL, *litR = NULL, *band = NULL, *lit = NULL, *mask = NULL;
    float *L = NULL, *edgeC = NULL, *bandC = NULL, *rangeC = NULL;
    double cmax = 0;
    int transparency = dof__scene_has_transparency(scene);
    float *tmp = NULL, *pre = NULL, *suf = NULL;
    uint32_t *id = NULL;
    unsigned char *isedge = NULL;
    double ref;
    dof_status st = DOF_OK;
    if (!scene || !cam || !opt || !map)
        return DOF_ERR_NULL;
    w = cam->width;
    h = cam->height;
    spp = opt->spp > 0 ? opt->spp : dof_scene_default_spp(scene, cam);
    cap = opt->max_spp > 0 ? opt->max_spp : 4 * spp;
    if (spp > DOF_MAX_SAMPLES || cap > DOF_MAX_SAMPLES || opt->spp < 0 || opt->max_spp < 0)
        return DOF_ERR_LIMIT;
    if (cap > DOF_MAX_SAMPLES / 4 && opt->max_spp <= 0)
        cap = DOF_MAX_SAMPLES;
    ref = opt->ref_radius;
    if (!isfinite(ref) || ref < 0)
        return DOF_ERR_OUT_OF_RANGE;
    n = (size_t)w * (size_t)h;
    R = calloc(n, sizeof *R);
    edgeR = calloc(n, sizeof *edgeR);
    litR = calloc(n, sizeof *litR);
    band = calloc(n, sizeof *band);
    lit = calloc(n, sizeof *lit);
    mask = calloc(n, sizeof *mask);
    id = calloc(n, sizeof *id);
    isedge = calloc(n, 1);
    L = calloc(n, sizeof *L);
    edgeC = calloc(n, sizeof *edgeC);
    bandC = calloc(n, sizeof *bandC);
    rangeC = calloc(n, sizeof *rangeC);
    tmp = malloc((size_t)(w > h ? w : h) * sizeof *tmp);
    pre = malloc((size_t)(w > h ? w : h) * sizeof *pre);
    suf = malloc((size_t)(w > h ? w : h) * sizeof *suf);
    if (!R || !edgeR || !litR || !band || !lit || !mask || !id || !isedge || !tmp || !pre ||
        !suf || !L || !edgeC || !bandC || !rangeC) {
        st = DOF_ERR_NO_MEMORY;
        goto done;
    }
    /* The probe: what each pixel centre sees, and how blurred it is; tile
     * by tile, each pinhole ray among the tile's camera-ray candidates. */
    {
        int tx, ty;
        uint32_t cand[256];
        for (ty = 0; ty < h; ty += 16)
            for (tx = 0; tx < w; tx += 16) {
                int x1 = tx + 16 < w ? tx + 16 : w, y1 = ty + 16 < h ? ty + 16 : h;
                int nc = dof__camera_candidates(scene, cam, tx, ty, x1, y1, cand, 256);
                for (y = ty; y < y1; y++)
                    for (x = tx; x < x1; x++) {
                        dof_ray r = dof_camera_pinhole_ray(cam, x + 0.5, y + 0.5);
                        dof_hit_info hit;
                        size_t k = (size_t)y * w + x;
                        dof_rgb c3 = dof__trace_camera(scene, &r, transparency, cand, nc);
                        R[k] = 0;
                        litR[k] = 0;
                        id[k] = 0;
                        /* the radiance the pinhole sees there, for edge contrasts */
                        L[k] = (float)((fabs(c3.r) + fabs(c3.g) + fabs(c3.b)) / 3.0);
                        /* contrasts are ratios to the strongest: saturated
                         * radiance (up to 1e200) is capped where the
                         * differences and sums of two stay finite floats */
                        if (!(L[k] < 1e30f))
                            L[k] = isnan(L[k]) ? 0.0f : 1e30f;
                        if (dof__nearest_among(scene, &r, cand, nc, &hit)) {
                            double depth = hit.t * (r.dir.x * cam->forward.x +
                                                    r.dir.y * cam->forward.y +
                                                    r.dir.z * cam->forward.z);
                            double c = depth > 0 ? dof_coc_px(&cam->lens, depth, w, h) : 0;
                            /* a square's blur reaches sqrt 2 times its half-side */
                            c *= cam->lens.aperture == DOF_APERTURE_SQUARE ? 1.4142135623730951 : 1.0;
                            /* a blur past the image's size reaches all of it:
                             * capped there, it stays a finite float */
                            R[k] = 0.5 * c < (double)(w + h) ? (float)(0.5 * c) : (float)(w + h);
                            id[k] = (uint32_t)(1 + 8 * hit.object + (size_t)hit.face);
                            if (varies(scene, &scene->objects[hit.object]))
                                litR[k] = R[k];
                        }
                    }
            }
    }
    /* Edges: another surface in the 3 x 3 neighbourhood; an edge blurs by
     * the larger radius of the surfaces that meet there. */
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            size_t k = (size_t)y * w + x;
            int dx, dy;
            float m = R[k], con = 0;
            isedge[k] = 0;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int xx = x + dx, yy = y + dy;
                    size_t kk;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h)
                        continue;
                    kk = (size_t)yy * w + xx;
                    if (id[kk] != id[k]) {
                        float d = (float)fabs(L[kk] - L[k]);
                        isedge[k] = 1;
                        if (R[kk] > m)
                            m = R[kk];
                        if (d > con)
                            con = d;
                    }
                }
            edgeR[k] = isedge[k] ? m : 0;
            edgeC[k] = isedge[k] ? con : 0;
        }
    /* The band each blurred edge spreads over, and the reach of every
     * blurred surface whose radiance varies. */
    splat(edgeR, band, w, h, mask, tmp, pre, suf);
    splat_values(edgeR, edgeC, bandC, w, h, mask, tmp, pre, suf);
    splat(litR, lit, w, h, mask, tmp, pre, suf);
    st = band_range(band, L, rangeC, w, h, tmp, pre, suf);
    if (st != DOF_OK)
        goto done;
    /* each pixel's contrast, the largest of its edge's step (0 off edges),
     * the splatted steps and the range its blurred view mixes, kept in
     * rangeC; and the strongest of a band or edge, which gets the full
     * count */
    for (i = 0; i < n; i++) {
        float c = edgeC[i] > bandC[i] ? edgeC[i] : bandC[i];
        rangeC[i] = rangeC[i] > c ? rangeC[i] : c;
        if ((band[i] >= IN_FOCUS_R || isedge[i]) && rangeC[i] > cmax)
            cmax = rangeC[i];
    }
    if (ref == 0) {
        /* by default the most blurred varying surface gets spp, the rest
         * less in proportion to their blur area */
        for (i = 0; i < n; i++)
            if (lit[i] > ref)
                ref = lit[i];
        if (ref < IN_FOCUS_R)
            ref = IN_FOCUS_R;
    }
    for (i = 0; i < n; i++) {
        double m;
        if (band[i] >= IN_FOCUS_R || isedge[i]) {
            /* a partly covered lens (or pixel).  With k x k strata the
             * edge cuts about k of them, so the variance goes as
             * contrast^2 x chord / n^1.5 whatever the blur's size; the
             * counts that minimise the image's squared error for a given
             * total then go as (contrast^2 x chord)^0.4: nearly flat across
             * the band (the chord only falls near its rim), and as
             * contrast^0.8 -- the full count at the image's strongest
             * edge */
            m = cmax > 0 ? ceil(spp * pow(rangeC[i] / cmax, 0.8)) : spp;
            if (isnan(m))
                m = spp;   /* no input should give it; the safe side */
            if (m < MIN_BLURRED)
                m = MIN_BLURRED;
            if (m > spp)
                m = spp;
            map[i] = (uint32_t)m;
            continue;
        }
        if (lit[i] < IN_FOCUS_R) {
            map[i] = 1u;   /* constant radiance over the lens and the pixel */
            continue;
        }
        /* a blurred view of a varying surface: in proportion to blur area */
        m = ceil(spp * ((double)lit[i] / ref) * ((double)lit[i] / ref));
        if (isnan(m))
            m = cap;
        if (m < MIN_BLURRED)
            m = MIN_BLURRED;
        if (m > cap)
            m = cap;
        map[i] = (uint32_t)m;
    }
done:
    free(R);
    free(edgeR);
    free(litR);
    free(band);
    free(lit);
    free(mask);
    free(id);
    free(isedge);
    free(L);
    free(edgeC);
    free(bandC);
    free(rangeC);
    free(tmp);
    free(pre);
    free(suf);
    return st;
}
