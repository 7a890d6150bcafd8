/* The adaptive sampling plan (see dof_scene.h, dof_adaptive_plan). */
#include "scene_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Blur radius below which a contributor counts as in focus, px. */
#define IN_FOCUS_R 0.25
/* Fewest samples for a blurred pixel. */
#define MIN_BLURRED 4
/* Fewest samples for a pixel of the edge class in the plan for
 * reconstruction, but one seen through a flat mirror (MIN_BLURRED): the
 * pixel's value draws on its neighbours' samples (docs/reconstruction.md,
 * "A plan for reconstruction") */
#ifndef MIN_RECONSTRUCTED
#define MIN_RECONSTRUCTED 2
#endif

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

/* What a pixel's pinhole probe sees, for the plan. */
enum {
    SEES_CONSTANT = 0,  /* background, or an unlit opaque surface that does not
                           reflect: ambient and emission only, the same value
                           from every lens point */
    SEES_SHADED,        /* a surface lit by point lights: smooth shading, with
                           shadow edges where the lights' signature changes */
    SEES_SECONDARY      /* a surface that reflects or transmits: its view moves
                           with the lens point (a virtual image with its own
                           depth and blur), so it is never assumed smooth */
};

static int what_it_sees(const dof_scene *sc, const dof_object *o)
{
    if (o->finish.reflection.r != 0 || o->finish.reflection.g != 0 || o->finish.reflection.b != 0 ||
        o->filter != 0 || o->transmit != 0)
        return SEES_SECONDARY;
    return o->finish.diffuse != 0 && sc->n_lights > 0 ? SEES_SHADED : SEES_CONSTANT;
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


/* Objects narrower than this, in pixels at their farthest depth, may lie
 * between pixel centres where the probe cannot see them. */
#define SMALL_PX 2.0
/* The variance models of the two classes whose counts the plan chooses
 * (dof_adaptive_plan): a pixel's variance at n samples is A n^-p. */
#define EDGE_P 1.5
#define SMOOTH_P 2.0

/* n^-p for the two exponents the plan uses, without pow in the loop. */
static double neg_pow(double n, double p)
{
    return p == 2.0 ? 1.0 / (n * n) : p == 1.5 ? 1.0 / (n * sqrt(n)) : pow(n, -p);
}

/* A count rounded up to a square k x k, within [lo, hi] (hi a square):
 * the jittered sampler stratifies n samples into floor(sqrt n)^2 strata and
 * a partial second set, whose few extra samples converge no faster than
 * random ones and would spoil the variance models below. */
static double square_up(double n, double lo, double hi)
{
    double k;
    if (n <= lo)
        return lo;
    if (n >= hi)
        return hi;
    k = ceil(sqrt(n) - 1e-9);
    return k * k < hi ? k * k : hi;
}

/* The counts n_i = c w_i, w_i = A_i^(1/(1+p)), rounded up to squares
 * within [lo, hi] (lo_i = lov[i] where lov is given, each at most lo),
 * written to map[idx[i]], c found by bisection on its
 * logarithm: with total 0, the smallest c whose counts keep sum A_i n_i^-p
 * within budget (they then minimise their sum subject to it: the Lagrange
 * condition); with total > 0, the largest c whose counts sum to at most
 * total (the same weights, the samples given instead of the modelled
 * error).  w is scratch of m. */
static void allocate(const double *A, const size_t *idx, size_t m, double p, double budget,
                     double total, double lo, const double *lov, double hi, double *w,
                     uint32_t *map)
{
    size_t i;
    int it;
    double clo, chi, wmin = INFINITY, wmax = 0, lmin = lo;
#define LO_OF(i) (lov ? lov[i] : lo)
    if (m == 0)
        return;
    for (i = 0; i < m; i++) {
        w[i] = A[i] > 0 ? pow(A[i], 1.0 / (1.0 + p)) : 0;
        if (w[i] > 0) {
            wmin = w[i] < wmin ? w[i] : wmin;
            wmax = w[i] > wmax ? w[i] : wmax;
        }
        lmin = LO_OF(i) < lmin ? LO_OF(i) : lmin;
    }
    if (!(wmax > 0) || !(total > 0 || budget > 0)) {
        for (i = 0; i < m; i++)
            map[idx[i]] = (uint32_t)LO_OF(i);
        return;
    }
    /* at c = lmin / wmax every n_i is its lo_i; at c = hi / wmin every
     * n_i is hi */
    clo = log(lmin / wmax);
    chi = log(hi / wmin);
    for (it = 0; it < 40; it++) {
        double cm = 0.5 * (clo + chi), c = exp(cm), v = 0;
        for (i = 0; i < m; i++) {
            double n;
            if (w[i] == 0) {
                v += total > 0 ? LO_OF(i) : 0;
                continue;
            }
            n = square_up(c * w[i], LO_OF(i), hi);
            v += total > 0 ? n : A[i] * neg_pow(n, p);
        }
        if (total > 0 ? v > total : v <= budget)
            chi = cm;
        else
            clo = cm;
    }
    {
        double c = exp(total > 0 ? clo : chi);
        for (i = 0; i < m; i++) {
            map[idx[i]] = (uint32_t)(w[i] > 0 ? square_up(c * w[i], LO_OF(i), hi) : LO_OF(i));
        }
    }
#undef LO_OF
}

/* The classes of dof_adaptive_plan. */
enum { CLASS_ONE = 0, CLASS_FULL, CLASS_EDGE, CLASS_SMOOTH };

/* The share of the edge class's modelled error (C^2 n^-1.5 summed) that
 * the smooth class may add to its own budget.  Measured on the corpus, a
 * uniform render's actual squared error in the edge class is 0.11-0.14 of
 * that model, and the smooth class's 0.5-1.7 of its own; at 0.002 the
 * smooth class adds at most ~3 % to the edges' squared error. */
#define SMOOTH_SLACK 0.002

/* The probe's margin beyond the image, px, at most: edges outside the
 * image blur into it by their radius, so the probe looks that far out. */
#define PAD_MAX 64

/* The image area (pixels) whose samples reconstruction can bring into a
 * pixel blurred by reach radius r (the band's: half the circle of
 * confusion, a square's sqrt 2 times its half-side), capped at the views
 * it averages: the pixel grown by the blur kernel, 1 + kx + ky + A for a
 * kernel of widths kx, ky and area A (dof_reconstruct_pixel_reach; a
 * polygon taken as its circumscribed disk). */
static double plan_reach(const dof_camera *cam, double r, int views)
{
    double g;
    if (cam->lens.aperture == DOF_APERTURE_SQUARE) {
        double side = 1.4142135623730951 * r;
        g = (1 + side) * (1 + side);
    } else {
        double d = 2 * r;
        g = 1 + 2 * d + 0.78539816339744830962 * d * d;
    }
    return g < views ? g : (double)views;
}

/* The classes' counts into map; when views > 0, the edge class's samples
 * are then redistributed with each pixel's error divided by the square
 * root of its reach (see dof_adaptive_plan_reconstruct), and plain, if
 * not NULL, receives the counts before that: dof_adaptive_plan's.  The
 * smooth class's entries follow the edge class's in A and idx, so the
 * edge class's are still there for the redistribution. */
static void plan_counts(const dof_camera *cam, int iw, int ih, int w, int pad, double spp,
                        double lo, double hi, int views, const unsigned char *cls,
                        const float *rangeC, const float *band, const float *lit,
                        const float *grad2, const uint32_t *via, double *A, size_t *idx,
                        double *scratch, double *lov, uint32_t *map, uint32_t *plain)
{
    size_t m = 0, ms = 0, j, i;
    double budget = 0, edge_budget;
    for (j = 0; j < (size_t)iw * ih; j++)
        map[j] = cls[j] == CLASS_ONE ? 1u : (uint32_t)spp;
    /* The edges' counts, then the smooth class's, each keeping its modelled
     * error at a uniform render's. */
    for (j = 0; j < (size_t)iw * ih; j++)
        if (cls[j] == CLASS_EDGE) {
            double a;
            i = (j / iw + pad) * (size_t)w + j % iw + pad;
            a = (double)rangeC[i] * rangeC[i];
            A[m] = a < 1e300 ? a : 1e300;
            idx[m++] = j;
            budget += A[m - 1] * neg_pow(spp, EDGE_P);
        }
    edge_budget = budget;
    allocate(A, idx, m, EDGE_P, budget, 0, lo, NULL, hi, scratch, map);
    budget = 0;
    for (j = 0; j < (size_t)iw * ih; j++)
        if (cls[j] == CLASS_SMOOTH) {
            double r, a;
            i = (j / iw + pad) * (size_t)w + j % iw + pad;
            r = lit[i] >= IN_FOCUS_R ? lit[i] : 0;
            a = (double)grad2[i] * (0.25 * r * r + 1.0 / 12.0);
            A[m + ms] = a < 1e300 ? a : 1e300;
            idx[m + ms] = j;
            budget += A[m + ms++] * neg_pow(spp, SMOOTH_P);
        }
    budget += SMOOTH_SLACK * edge_budget;
    allocate(A + m, idx + m, ms, SMOOTH_P, budget, 0, lo, NULL, hi, scratch, map);
    if (plain)
        memcpy(plain, map, (size_t)iw * ih * sizeof *map);
    if (views > 0) {
        /* the same samples, redistributed by the errors reconstruction
         * leaves: each blurred pixel's divided by sqrt of its reach, and
         * as few as MIN_RECONSTRUCTED samples where it draws on others'
         * (a reach above 1) and no flat mirror is seen */
        double total = 0;
        for (j = 0; j < m; j++) {
            total += map[idx[j]];
            i = (idx[j] / iw + pad) * (size_t)w + idx[j] % iw + pad;
            lov[j] = lo;
            if (band[i] >= IN_FOCUS_R) {
                double g = plan_reach(cam, band[i], views);
                A[j] /= sqrt(g);
                if (g > 1 && !via[i] && MIN_RECONSTRUCTED < lo)
                    lov[j] = MIN_RECONSTRUCTED;
            }
        }
        allocate(A, idx, m, EDGE_P, 0, total, lo, lov, hi, scratch, map);
    }
}

/* The probe's blur radius at axial depth `depth` (px): half the circle of
 * confusion, a square's sqrt 2 times that (its blur reaches its corners);
 * 0 behind the lens; a blur past the image's size (w + h) reaches all of
 * it, and capped there it stays a finite float. */
static float probe_radius(const dof_camera *cam, double depth, int cap)
{
    double c = depth > 0 ? dof_coc_px(&cam->lens, depth, cam->width, cam->height) : 0;
    c *= cam->lens.aperture == DOF_APERTURE_SQUARE ? 1.4142135623730951 : 1.0;
    return 0.5 * c < (double)cap ? (float)(0.5 * c) : (float)cap;
}

/* dof_adaptive_plan (views 0, plain NULL) and
 * dof_adaptive_plan_reconstruct, from one probe.  With views > 1 the
 * probe sees through flat mirrors (dof__mirror_unfold), and *unfolded is
 * set when it did: plain then holds this probe's counts, not
 * dof_adaptive_plan's. */
static dof_status plan(const dof_scene *scene, const dof_camera *cam,
                       const dof_render_options *opt, int views, uint32_t *map,
                       uint32_t *plain, int *unfolded)
{
    int w, h, iw, ih, pad = 0, x, y, spp, cap;
    size_t n, i;
    float *R = NULL, *edgeR = NULL, *litR = NULL, *band = NULL, *lit = NULL, *mask = NULL;
    float *dep = NULL, *nearR = NULL;
    float *L = NULL, *edgeC = NULL, *bandC = NULL, *rangeC = NULL, *secR = NULL, *sec = NULL;
    float *grad2 = NULL, *small = NULL;
    double *A = NULL, *scratch = NULL, *lov = NULL;
    size_t *idx = NULL;
    unsigned char *kind = NULL, *cls = NULL, *isedge = NULL;
    uint32_t *id = NULL, *sig = NULL, *via = NULL;
    int transparency, unfold = views > 1;
    float *tmp = NULL, *pre = NULL, *suf = NULL;
    double lo, hi;
    dof_status st = DOF_OK;
    if (!scene || !cam || !opt || !map)
        return DOF_ERR_NULL;
    iw = cam->width;
    ih = cam->height;
    spp = opt->spp > 0 ? opt->spp : dof_scene_default_spp(scene, cam);
    cap = opt->max_spp > 0 ? opt->max_spp : 4 * spp;
    if (spp > DOF_MAX_SAMPLES || cap > DOF_MAX_SAMPLES || opt->spp < 0 || opt->max_spp < 0)
        return DOF_ERR_LIMIT;
    if (cap > DOF_MAX_SAMPLES / 4 && opt->max_spp <= 0)
        cap = DOF_MAX_SAMPLES;
    if (cap < spp)
        return DOF_ERR_OUT_OF_RANGE;
    lo = spp < MIN_BLURRED ? spp : MIN_BLURRED;
    /* the largest square within the cap, at least spp */
    {
        double k = floor(sqrt((double)cap) + 1e-9);
        hi = k * k >= spp ? k * k : spp;
    }
    transparency = dof__scene_has_transparency(scene);
    /* The probe covers the image and a margin around it, as wide as the
     * largest blur of an object whose view crosses the image's border (an
     * edge outside blurs into it); objects blurred wider than PAD_MAX get
     * their whole footprint's samples below. */
    {
        size_t o;
        double most = 0;
        for (o = 0; o < scene->n_objects; o++) {
            double q[4], width, blur;
            if (!dof__object_footprint(scene, cam, o, q, &width, &blur))
                continue;
            if (q[1] >= 0 && q[0] <= iw && q[3] >= 0 && q[2] <= ih &&
                (q[0] < 0 || q[1] > iw || q[2] < 0 || q[3] > ih) && blur > most)
                most = blur;
        }
        pad = most + 2 < PAD_MAX ? (int)ceil(most + 2) : PAD_MAX;
    }
    w = iw + 2 * pad;
    h = ih + 2 * pad;
    n = (size_t)w * (size_t)h;
    R = calloc(n, sizeof *R);
    edgeR = calloc(n, sizeof *edgeR);
    litR = calloc(n, sizeof *litR);
    secR = calloc(n, sizeof *secR);
    band = calloc(n, sizeof *band);
    dep = calloc(n, sizeof *dep);
    nearR = calloc(n, sizeof *nearR);
    lit = calloc(n, sizeof *lit);
    sec = calloc(n, sizeof *sec);
    small = calloc(n + (size_t)w + 2, sizeof *small);
    mask = calloc(n, sizeof *mask);
    id = calloc(n, sizeof *id);
    sig = calloc(n, sizeof *sig);
    via = calloc(n, sizeof *via);
    kind = calloc(n, 1);
    cls = calloc(n, 1);
    isedge = calloc(n, 1);
    L = calloc(n, sizeof *L);
    grad2 = calloc(n, sizeof *grad2);
    edgeC = calloc(n, sizeof *edgeC);
    bandC = calloc(n, sizeof *bandC);
    rangeC = calloc(n, sizeof *rangeC);
    A = malloc(n * sizeof *A);
    lov = malloc(n * sizeof *lov);
    scratch = malloc(n * sizeof *scratch);
    idx = malloc(n * sizeof *idx);
    tmp = malloc((size_t)(w > h ? w : h) * sizeof *tmp);
    pre = malloc((size_t)(w > h ? w : h) * sizeof *pre);
    suf = malloc((size_t)(w > h ? w : h) * sizeof *suf);
    if (!R || !edgeR || !litR || !secR || !band || !dep || !nearR || !lit || !sec || !small || !mask || !id ||
        !sig || !via || !kind || !cls || !isedge || !L || !grad2 || !edgeC || !bandC || !rangeC || !A || !lov ||
        !scratch || !idx || !tmp || !pre || !suf) {
        st = DOF_ERR_NO_MEMORY;
        goto done;
    }
    /* The probe: what each pixel centre sees, how blurred it is, and which
     * lights reach it; tile by tile, each pinhole ray among the tile's
     * camera-ray candidates. */
    {
        int tx, ty;
        uint32_t cand[256];
        for (ty = 0; ty < h; ty += 16)
            for (tx = 0; tx < w; tx += 16) {
                int x1 = tx + 16 < w ? tx + 16 : w, y1 = ty + 16 < h ? ty + 16 : h;
                int nc = dof__camera_candidates(scene, cam, tx - pad, ty - pad, x1 - pad, y1 - pad,
                                                cand, 256);
                for (y = ty; y < y1; y++)
                    for (x = tx; x < x1; x++) {
                        dof_ray r = dof_camera_pinhole_ray(cam, x - pad + 0.5, y - pad + 0.5);
                        dof_hit_info hit;
                        size_t k = (size_t)y * w + x;
                        dep[k] = INFINITY;
                        dof_rgb c3 = dof__trace_camera(scene, &r, transparency, cand, nc);
                        /* the radiance the pinhole sees there, for contrasts
                         * and gradients */
                        L[k] = (float)((fabs(c3.r) + fabs(c3.g) + fabs(c3.b)) / 3.0);
                        /* contrasts are ratios to the strongest: saturated
                         * radiance (up to 1e200) is capped where the
                         * differences and sums of two stay finite floats */
                        if (!(L[k] < 1e30f))
                            L[k] = isnan(L[k]) ? 0.0f : 1e30f;
                        if (dof__nearest_among(scene, &r, cand, nc, &hit)) {
                            double fwd = r.dir.x * cam->forward.x + r.dir.y * cam->forward.y +
                                         r.dir.z * cam->forward.z;
                            dof_ray r2;
                            dof_hit_info seen;
                            double tv;
                            R[k] = probe_radius(cam, hit.t * fwd, w + h);
                            dep[k] = (float)(hit.t * fwd);
                            id[k] = (uint32_t)(1 + 8 * hit.object + (size_t)hit.face);
                            kind[k] = (unsigned char)what_it_sees(scene, &scene->objects[hit.object]);
                            if (kind[k] == SEES_SECONDARY && unfold &&
                                dof__mirror_unfold(scene, &r, &hit, &r2, &seen, &tv)) {
                                /* a flat mirror that shows only what it
                                 * reflects: the probe sees what it shows,
                                 * at the virtual point's depth, and the
                                 * mirror it is seen through; its blur the
                                 * larger of the window's and the content's */
                                float rv = probe_radius(cam, tv * fwd, w + h);
                                via[k] = id[k];
                                *unfolded = 1;
                                if (rv > R[k])
                                    R[k] = rv;
                                if (seen.t < INFINITY) {
                                    id[k] = (uint32_t)(1 + 8 * seen.object + (size_t)seen.face);
                                    kind[k] = (unsigned char)what_it_sees(scene, &scene->objects[seen.object]);
                                    if (kind[k] == SEES_SHADED) {
                                        sig[k] = dof__light_signature(scene, &r2, seen.t, seen.object,
                                                                      seen.face);
                                        litR[k] = R[k];
                                    }
                                } else {
                                    id[k] = 0;
                                    kind[k] = SEES_CONSTANT;
                                }
                            } else if (kind[k] == SEES_SHADED) {
                                sig[k] = dof__light_signature(scene, &r, hit.t, hit.object, hit.face);
                                litR[k] = R[k];
                            } else if (kind[k] == SEES_SECONDARY) {
                                /* its reach: at least the pixel filter's */
                                secR[k] = R[k] > IN_FOCUS_R ? R[k] : (float)IN_FOCUS_R;
                            }
                        }
                    }
            }
    }
    /* Edges: another surface, or another light signature (a shadow edge),
     * in the 3 x 3 neighbourhood; an edge blurs by the larger radius of the
     * two sides.  Smooth shading's gradient from the neighbours on the same
     * side (central differences, one-sided beside an edge). */
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            size_t k = (size_t)y * w + x;
            int dx, dy, ax;
            float m = R[k], con = 0, dn = INFINITY;
            double g2 = 0;
            isedge[k] = 0;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int xx = x + dx, yy = y + dy;
                    size_t kk;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h)
                        continue;
                    kk = (size_t)yy * w + xx;
                    if (id[kk] != id[k] || sig[kk] != sig[k] || via[kk] != via[k]) {
                        float d = (float)fabs(L[kk] - L[k]);
                        isedge[k] = 1;
                        if (R[kk] > m)
                            m = R[kk];
                        /* the nearer side's depth (a flat mirror's
                         * outline at the mirror's) */
                        if (dep[kk] < dn)
                            dn = dep[kk];
                        if (d > con)
                            con = d;
                    }
                }
            edgeR[k] = isedge[k] ? m : 0;
            /* the blur of the edge's nearer side, at its own depth */
            dn = isedge[k] && dep[k] < dn ? dep[k] : dn;
            nearR[k] = dn < INFINITY ? probe_radius(cam, dn, w + h) : 0;
            edgeC[k] = isedge[k] ? con : 0;
            for (ax = 0; ax < 2; ax++) {
                int xa = x - (ax == 0), ya = y - (ax == 1), xb = x + (ax == 0), yb = y + (ax == 1);
                size_t ka = (size_t)ya * w + xa, kb = (size_t)yb * w + xb;
                int ha = xa >= 0 && ya >= 0 && id[ka] == id[k] && sig[ka] == sig[k] && via[ka] == via[k];
                int hb = xb < w && yb < h && id[kb] == id[k] && sig[kb] == sig[k] && via[kb] == via[k];
                double d = ha && hb ? 0.5 * ((double)L[kb] - L[ka])
                           : ha     ? (double)L[k] - L[ka]
                           : hb     ? (double)L[kb] - L[k]
                                    : 0.0;
                g2 += d * d;
            }
            grad2[k] = g2 < 1e30 ? (float)g2 : 1e30f;
        }
    /* Objects the probe can miss: every object narrower than SMALL_PX marks
     * the pixels its blurred view can reach, and so does one blurred wider
     * than the probe's margin whose view crosses the image's border (a sum
     * of rectangles, by differences along rows, then a running sum). */
    {
        size_t o;
        for (o = 0; o < scene->n_objects; o++) {
            double q[4], width, blur;
            int xa, xb, ya, yb;
            if (!dof__object_footprint(scene, cam, o, q, &width, &blur))
                continue;
            if (!(q[1] >= 0 && q[0] <= iw && q[3] >= 0 && q[2] <= ih))
                continue;
            if (!(width < SMALL_PX) &&
                !(blur + 2 > pad && (q[0] < 0 || q[1] > iw || q[2] < 0 || q[3] > ih)))
                continue;
            /* in the probe's grid, clipped to it */
            xa = q[0] + pad > 0 ? (int)floor(q[0] + pad) : 0;
            xb = q[1] + pad < w ? (int)ceil(q[1] + pad) : w;   /* exclusive */
            ya = q[2] + pad > 0 ? (int)floor(q[2] + pad) : 0;
            yb = q[3] + pad < h ? (int)ceil(q[3] + pad) : h;
            for (y = ya; y < yb; y++) {
                small[(size_t)y * w + xa] += 1;
                if (xb < w)
                    small[(size_t)y * w + xb] -= 1;
            }
        }
        for (y = 0; y < h; y++) {
            float run = 0;
            for (x = 0; x < w; x++) {
                run += small[(size_t)y * w + x];
                small[(size_t)y * w + x] = run;
            }
        }
    }
    /* The band each blurred edge spreads over, and the reach of every
     * blurred surface that is shaded or shows a secondary view. */
    splat(edgeR, band, w, h, mask, tmp, pre, suf);
    splat_values(edgeR, edgeC, bandC, w, h, mask, tmp, pre, suf);
    splat(litR, lit, w, h, mask, tmp, pre, suf);
    splat(secR, sec, w, h, mask, tmp, pre, suf);
    st = band_range(band, L, rangeC, w, h, tmp, pre, suf);
    if (st != DOF_OK)
        goto done;
    /* The classes of the image's pixels (cls, by image index), and each
     * varying pixel's modelled variance per sample. */
    for (y = 0; y < ih; y++)
        for (x = 0; x < iw; x++) {
            size_t j = (size_t)y * iw + x;
            i = (size_t)(y + pad) * w + (size_t)(x + pad);
            {
                float c = edgeC[i] > bandC[i] ? edgeC[i] : bandC[i];
                rangeC[i] = rangeC[i] > c ? rangeC[i] : c;
            }
            if (small[i] > 0.5f || sec[i] >= IN_FOCUS_R)
                cls[j] = CLASS_FULL;
            else if (band[i] >= IN_FOCUS_R || isedge[i])
                cls[j] = CLASS_EDGE;
            else if (lit[i] >= IN_FOCUS_R || kind[i] == SEES_SHADED || via[i])
                /* what a flat mirror shows is never taken as constant:
                 * objects narrower than the probe seen through it are
                 * not looked for */
                cls[j] = CLASS_SMOOTH;
            else
                cls[j] = CLASS_ONE;
        }
    /* An edge's pixels draw on the samples within the blur of its nearer
     * side, which decides which lens points see it (as
     * dof_reconstruct_pixel_reach takes it): an edge in focus over a
     * blurred background gains nothing from its neighbours' samples.  Not
     * where a flat mirror is seen: what it shows keeps its blur (changing
     * those pixels' counts brightened bench/mirror-sharp's window at 64
     * spp, docs/reconstruction.md, "A plan for reconstruction"). */
    for (i = 0; views > 0 && i < n; i++)
        if (isedge[i] && !via[i] && nearR[i] < band[i])
            band[i] = nearR[i];
    plan_counts(cam, iw, ih, w, pad, spp, lo, hi, views, cls, rangeC, band, lit, grad2, via, A,
                idx, scratch, lov, map, plain);
done:
    free(R);
    free(edgeR);
    free(litR);
    free(secR);
    free(band);
    free(dep);
    free(nearR);
    free(lit);
    free(sec);
    free(small);
    free(mask);
    free(id);
    free(sig);
    free(via);
    free(kind);
    free(cls);
    free(isedge);
    free(L);
    free(grad2);
    free(edgeC);
    free(bandC);
    free(rangeC);
    free(A);
    free(lov);
    free(scratch);
    free(idx);
    free(tmp);
    free(pre);
    free(suf);
    return st;
}

dof_status dof_adaptive_plan(const dof_scene *scene, const dof_camera *cam,
                             const dof_render_options *opt, uint32_t *map)
{
    int unfolded = 0;
    return plan(scene, cam, opt, 0, map, NULL, &unfolded);
}

dof_status dof_adaptive_plan_reconstruct(const dof_scene *scene, const dof_camera *cam,
                                         const dof_render_options *opt, int views,
                                         uint32_t *map, uint32_t *plain)
{
    if (!scene || !cam || !opt || !map)
        return DOF_ERR_NULL;
    if (views < 1 || views > DOF_RECONSTRUCT_MAX_VIEWS || plain == map)
        return DOF_ERR_OUT_OF_RANGE;
    {
        int unfolded = 0;
        dof_status st = plan(scene, cam, opt, views, map, plain, &unfolded);
        /* the probe saw through a mirror, where dof_adaptive_plan's does
         * not: plain is that plan's own */
        if (st == DOF_OK && plain && unfolded)
            st = plan(scene, cam, opt, 0, plain, NULL, &unfolded);
        return st;
    }
}
