/* The reconstruction's work on a band before its views: every sample's
 * shift, the band's buffers, each pixel's kind (whether it keeps its own
 * mean) and own front, the tiers' views, the shares of the lens near the
 * border and each pixel's tier (dof_scene.h; docs/reconstruction.md). */
#include "reconstruct_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y;
}

/* Sorts n depths ascending: by insertion for a pixel's usual few (the
 * depths are > 0 and not NaN, so equal ones are alike and any order of
 * them gives the same array as qsort's). */
static void sort_floats(float *z, int n)
{
    int k, q;
    if (n > 32) {
        qsort(z, (size_t)n, sizeof *z, cmp_float);
        return;
    }
    for (k = 1; k < n; k++) {
        float v = z[k];
        for (q = k; q > 0 && z[q - 1] > v; q--)
            z[q] = z[q - 1];
        z[q] = v;
    }
}

/* Every sample's shift per metre of lens offset, each pixel's range of
 * them (crange), and the largest: how
 * far (pixels) any sample can move, which bounds the source rows that
 * can reach [y0, y1).  A lens point lies within sqrt 2 lens radii of the
 * centre (a square's corner), so two differ by at most 2 sqrt 2 radii.
 * DOF_ERR_OUT_OF_RANGE for a sample that is not valid. */
static dof_status sample_shifts(recon *rc)
{
    const dof_camera *cam = rc->cam;
    const size_t w = rc->w;
    const int y0 = rc->y0, y1 = rc->y1;
    float *shift, *vshift, *rowmax, *crange;
    double cmax = 0, reach;
    size_t i, gp;
    /* every pixel has from 1 to DOF_MAX_SAMPLES samples (checked before
     * their count sizes anything) */
    if (rc->first)
        for (gp = 0; gp < rc->npx; gp++)
            if (!(rc->first[gp + 1] > rc->first[gp] &&
                  rc->first[gp + 1] - rc->first[gp] <= DOF_MAX_SAMPLES))
                return DOF_ERR_OUT_OF_RANGE;
    shift = rc->shift = malloc(rc->ns * sizeof *rc->shift);
    vshift = rc->vshift = malloc(rc->ns * sizeof *rc->vshift);
    rowmax = rc->rowmax = calloc((size_t)cam->height, sizeof *rc->rowmax);
    crange = rc->crange = malloc(2 * rc->npx * sizeof *rc->crange);
    rc->zrange = malloc(2 * rc->npx * sizeof *rc->zrange);
    if (!shift || !vshift || !rowmax || !crange || !rc->zrange)
        return DOF_ERR_NO_MEMORY;
    for (gp = 0; gp < rc->npx; gp++) {
        size_t i0 = pix_first(rc, gp), i1 = i0 + (size_t)pix_count(rc, gp);
        float *r = crange + 2 * gp, *rm = rowmax + gp / w;
        for (i = i0; i < i1; i++) {
            const dof_lf_sample *s = &rc->samples[i];
            double c;
            int q;
            if (!dof__recon_sample_ok(s))
                return DOF_ERR_OUT_OF_RANGE;
            c = depth_shift(rc, s->z);
            shift[i] = dof__recon_fixed(s) ? 0.0f : (float)c;
            if (fabs(c) > cmax && !dof__recon_fixed(s))
                cmax = fabs(c);
            /* what a flat mirror shows moves by its own depth */
            vshift[i] = shift[i];
            if (dof__recon_mirror(s)) {
                double cv = depth_shift(rc, s->zv);
                vshift[i] = (float)cv;
                cmax = fabs(cv) > cmax ? fabs(cv) : cmax;
            }
            for (q = 0; q < 2; q++) {
                const float sh = q ? vshift[i] : shift[i];
                if (fabsf(sh) > *rm)
                    *rm = fabsf(sh);
                if ((i == i0 && !q) || sh < r[0])
                    r[0] = sh;
                if ((i == i0 && !q) || sh > r[1])
                    r[1] = sh;
            }
            if (i == i0 || s->z < rc->zrange[2 * gp])
                rc->zrange[2 * gp] = s->z;
            if (i == i0 || s->z > rc->zrange[2 * gp + 1])
                rc->zrange[2 * gp + 1] = s->z;
        }
    }
    reach = cmax * 2.0 * sqrt(2.0) * cam->lens_radius + 2.0;
    rc->sy0 = reach >= y0 ? 0 : (int)floor(y0 - reach);
    rc->sy1 = reach >= cam->height - y1 ? cam->height : (int)ceil(y1 + reach);
    if (rc->sy1 > cam->height)
        rc->sy1 = cam->height;
    return DOF_OK;
}

/* Fewer views a pass (rc->ngrid, from its current count down to 1) until
 * their grids of `layers` layers a cell, and two more for what flat
 * mirrors show where the band has any, take at most GRID_BYTES (no bit
 * depends on how many views a pass splats). */
static void fit_grids(recon *rc, int layers)
{
    const size_t per = (size_t)(layers + (rc->ncmax ? 2 : 0)) * sizeof(layer);
    while (rc->ngrid > 1 && (size_t)rc->ngrid * rc->nc * per > GRID_BYTES)
        rc->ngrid--;
}

/* The band's rows and cells, and the buffers kept for them. */
static dof_status band_buffers(recon *rc)
{
    const size_t w = rc->w;
    const int cells = rc->cells;
    size_t bh, nc, nown, nsrc, gp;
    bh = rc->bh = (size_t)(rc->y1 - rc->y0);
    /* the band's cells and a ring of one cell around it, so that hole
     * filling sees the same neighbours whatever the band */
    nc = rc->nc = (bh * (size_t)cells + 2) * (w * (size_t)cells + 2);
    /* the splat indexes cells and samples with 32 bits: a band past that
     * would need more than 100 GB of cells or samples anyway */
    nown = pix_first(rc, (size_t)rc->y1 * w) - rc->own0;
    /* the splat list's most (and the stride of its arrays): the source
     * rows' samples, a pixel of fewer than spp as spp stand-ins
     * (splat_list) */
    nsrc = 0;
    rc->ncmax = 0;
    for (gp = (size_t)rc->sy0 * w; gp < (size_t)rc->sy1 * w; gp++) {
        int n = pix_count(rc, gp), k;
        const dof_lf_sample *s = rc->samples + pix_first(rc, gp);
        nsrc += (size_t)(n > rc->spp ? n : rc->spp);
        /* and the content list's: its pixels with a flat mirror's sample */
        for (k = 0; k < n && !dof__recon_mirror(&s[k]); k++)
            ;
        if (k < n)
            rc->ncmax += (size_t)(n > rc->spp ? n : rc->spp);
    }
    rc->nmax = nsrc;
    if (nc >= (size_t)INT32_MAX || nsrc >= (size_t)UINT32_MAX)
        return DOF_ERR_NO_MEMORY;
    rc->ngrid = VIEW_BLOCK;
    fit_grids(rc, 2);
    rc->fr = rc->frs = malloc((size_t)rc->ngrid * nc * sizeof *rc->frs);
    rc->bk = rc->bks = malloc((size_t)rc->ngrid * nc * sizeof *rc->bks);
    rc->three = calloc(bh * w, 1);
    if (rc->o.first_order) {
        rc->fo = rc->fos = malloc((size_t)rc->ngrid * nc * 2 * sizeof *rc->fos);
        if (!rc->fos)
            return DOF_ERR_NO_MEMORY;
    }
    if (rc->ncmax) {
        rc->cfr = rc->cfrs = malloc((size_t)rc->ngrid * nc * sizeof *rc->cfrs);
        rc->cbk = rc->cbks = malloc((size_t)rc->ngrid * nc * sizeof *rc->cbks);
        if (!rc->cfrs || !rc->cbks)
            return DOF_ERR_NO_MEMORY;
    }
    rc->own = malloc((nown ? nown : 1) * sizeof *rc->own);
    rc->ofr = calloc(bh * w, sizeof *rc->ofr);
    rc->blur = calloc(bh * w, sizeof *rc->blur);
    rc->tier = calloc(bh * w, 1);
    rc->acc = calloc(bh * w, sizeof *rc->acc);
    rc->nviews = calloc(bh * w, sizeof *rc->nviews);
    rc->cover = calloc(bh * w, 1);
    rc->vcov = calloc(bh * w, sizeof *rc->vcov);
    rc->fallback = calloc(bh * w, 1);
    rc->needed = calloc(nc + 1, 1);   /* and the dump cell, never needed */
    rc->plist = malloc(bh * w * sizeof *rc->plist);
    rc->nlist = malloc(nc * sizeof *rc->nlist);
    rc->bt = calloc(bh * w, sizeof *rc->bt);
    rc->vpart = calloc(bh * w, sizeof *rc->vpart);
    rc->qlens = malloc(2 * BORDER_Q * BORDER_Q * sizeof *rc->qlens);
    if (!rc->frs || !rc->bks || !rc->three || !rc->own || !rc->blur || !rc->tier || !rc->ofr || !rc->acc || !rc->nviews ||
        !rc->cover || !rc->vcov || !rc->fallback || !rc->needed || !rc->plist || !rc->nlist || !rc->bt || !rc->vpart || !rc->qlens)
        return DOF_ERR_NO_MEMORY;
    return DOF_OK;
}

/* The gradient of the radiance of a surface (the depths [z, zfar], or the
 * same surface as either end) over image position seen from the lens
 * centre, u = p + c (l_x, -l_y) for a sample at p through lens point l
 * moving c px per metre (each view sees the surface's radiance at u
 * shifted by its own lens point's move), about the centre of pixel gp: a
 * least squares plane through the radiance of the samples of the pixel
 * and its eight neighbours on that surface, into gr (d/dx, d/dy of R, G,
 * B), the least and greatest radiance among them into lo and hi, and
 * the share of the radiance's variance the plane leaves unexplained into
 * fit (each may be NULL).  0 where fewer than GRAD_MIN samples or a degenerate
 * spread leave it undetermined.  Pooled over nine pixels the fit is steady
 * at 4 spp, where a pixel's own four samples gave noise
 * (docs/reconstruction.md, "Smooth shading"). */
#define GRAD_MIN 8
int dof__recon_plane(const recon *rc, size_t gp, float z, float zfar, float gr[6], float lo[3], float hi[3],
                     float fit[3])
{
    const int w = (int)rc->w, h = rc->cam->height;
    const int x = (int)(gp % rc->w), y = (int)(gp / rc->w);
    double n = 0, su[2] = {0, 0}, sl[3] = {0, 0, 0}, suu[3] = {0, 0, 0}, sul[2][3], sll[3] = {0, 0, 0};
    float lo3[3] = {FLT_MAX, FLT_MAX, FLT_MAX}, hi3[3] = {-FLT_MAX, -FLT_MAX, -FLT_MAX};
    int dx, dy, q;
    memset(sul, 0, sizeof sul);
    /* sums about the pixel's centre, so that the squares stay small */
    for (dy = -1; dy <= 1; dy++)
        for (dx = -1; dx <= 1; dx++) {
            const int xx = x + dx, yy = y + dy;
            size_t np, f;
            int m, k;
            const dof_lf_sample *s;
            const float *sh;
            if (xx < 0 || xx >= w || yy < 0 || yy >= h)
                continue;
            np = (size_t)yy * rc->w + (size_t)xx;
            f = pix_first(rc, np);
            m = pix_count(rc, np);
            s = rc->samples + f;
            sh = rc->shift + f;
            for (k = 0; k < m; k++) {
                double u[2], ux, uy;
                if (dof__recon_fixed(&s[k]) || dof__recon_mirror(&s[k]) ||
                    !((s[k].z >= z && s[k].z <= zfar) || same_surface(&rc->rule, s[k].z, z) ||
                      same_surface(&rc->rule, s[k].z, zfar)))
                    continue;
                centre_view(&s[k], sh[k], u);
                ux = u[0] - (x + 0.5);
                uy = u[1] - (y + 0.5);
                n++;
                su[0] += ux;
                su[1] += uy;
                suu[0] += ux * ux;
                suu[1] += ux * uy;
                suu[2] += uy * uy;
                sl[0] += s[k].r;
                sl[1] += s[k].g;
                sl[2] += s[k].b;
                sll[0] += (double)s[k].r * s[k].r;
                sll[1] += (double)s[k].g * s[k].g;
                sll[2] += (double)s[k].b * s[k].b;
                sul[0][0] += ux * s[k].r;
                sul[0][1] += ux * s[k].g;
                sul[0][2] += ux * s[k].b;
                sul[1][0] += uy * s[k].r;
                sul[1][1] += uy * s[k].g;
                sul[1][2] += uy * s[k].b;
                lo3[0] = s[k].r < lo3[0] ? s[k].r : lo3[0];
                lo3[1] = s[k].g < lo3[1] ? s[k].g : lo3[1];
                lo3[2] = s[k].b < lo3[2] ? s[k].b : lo3[2];
                hi3[0] = s[k].r > hi3[0] ? s[k].r : hi3[0];
                hi3[1] = s[k].g > hi3[1] ? s[k].g : hi3[1];
                hi3[2] = s[k].b > hi3[2] ? s[k].b : hi3[2];
            }
        }
    if (n < GRAD_MIN)
        return 0;
    {
        /* centred second moments */
        const double mx = su[0] / n, my = su[1] / n;
        const double sxx = suu[0] - n * mx * mx, sxy = suu[1] - n * mx * my,
                     syy = suu[2] - n * my * my, det = sxx * syy - sxy * sxy;
        /* a spread of at least a tenth of a pixel's (1/12 a side) */
        if (!(det > 1e-2 * (n / 12) * (n / 12)))
            return 0;
        for (q = 0; q < 3; q++) {
            const double cx = sul[0][q] - mx * sl[q], cy = sul[1][q] - my * sl[q];
            gr[2 * q] = (float)((syy * cx - sxy * cy) / det);
            gr[2 * q + 1] = (float)((sxx * cy - sxy * cx) / det);
            if (lo)
                lo[q] = lo3[q];
            if (hi)
                hi[q] = hi3[q];
            if (fit) {
                /* the share of the radiance's variance about its mean the
                 * plane leaves: 0 on a plane, 1 where it explains nothing */
                const double sst = sll[q] - sl[q] * sl[q] / n;
                const double rss = sst - (gr[2 * q] * cx + gr[2 * q + 1] * cy);
                fit[q] = sst > 0 ? (float)(rss > 0 ? rss / sst : 0) : 0.0f;
            }
        }
        return 1;
    }
}

/* The nearest surface of pixel p, whose own samples s (their depths
 * sorted in own) see at most two surfaces: its own_front, and its blur. */
static void own_front_of(recon *rc, size_t p, const dof_lf_sample *s)
{
    const size_t gp = p + (size_t)rc->y0 * rc->w;
    const int spp = pix_count(rc, gp);
    const double sharp_px = rc->sharp_px;
    const float *z = own_depths(rc, gp);
    own_front *of = &rc->ofr[p];
    double zfar = z[0];
    int k, m = 1, nr = 0, windows = 0, plain = 0;
    for (; m < spp; m++) {
        if (!(z[m] <= zfar || same_surface(&rc->rule, z[m], zfar)))
            break;
        zfar = z[m];
    }
    of->z = z[0];
    of->zfar = (float)zfar;
    of->sharp = edge_blur(rc, z[0]) < sharp_px && edge_blur(rc, zfar) < sharp_px;
    rc->cover[p] = !of->sharp && edge_blur(rc, z[0]) <= COVER_PX && edge_blur(rc, zfar) <= COVER_PX;
    of->a = (double)m / spp;
    for (k = 0; k < spp; k++) {
        double *t = s[k].z <= of->zfar ? of->f : of->rest;
        if (dof__recon_mirror(&s[k])) {
            /* what a flat mirror shows has edges of its own, which move
             * by its depth */
            double e = edge_blur(rc, s[k].zv);
            if (e > rc->blur[p])
                rc->blur[p] = (float)e;
        }
        if (s[k].z <= of->zfar) {
            windows += dof__recon_mirror(&s[k]);
            plain += !dof__recon_mirror(&s[k]);
        }
        t[0] += s[k].r;
        t[1] += s[k].g;
        t[2] += s[k].b;
        nr += s[k].z > of->zfar;
    }
    for (k = 0; k < 3; k++) {
        of->f[k] /= spp - nr;
        of->rest[k] = nr ? of->rest[k] / nr : 0;
    }
    of->has_rest = nr > 0;
    of->hasg = 0;
    if (rc->o.first_order && !of->sharp)   /* a sharp front keeps its own samples */
        of->hasg = dof__recon_plane(rc, gp, of->z, of->zfar, of->gr, NULL, NULL, NULL);
    /* a front all window shows in each view what reaches it through the
     * window; one that is part window keeps its own samples' radiance */
    of->portal = windows > 0 && plain == 0;
    /* two surfaces: the front's edge moves between views */
    if (nr > 0)
        rc->blur[p] = (float)fmax(rc->blur[p], fmax(edge_blur(rc, z[0]), edge_blur(rc, zfar)));
}

/* The kind pixel's own n samples s give it (dof_reconstruct_own_kind):
 * a pixel with a sample that cannot move keeps its own samples; so does a
 * sharp pixel, whose every sample moves less than sharp_px in any view:
 * other pixels' samples tell it nothing its own do not, and the coverage
 * of a front that barely moves is better counted among its own stratified
 * samples than among the few that cross its border.  shift[k] is sample
 * k's shift (0 where it cannot move); complex where they see more than
 * most surfaces; own has room for n depths and holds them sorted where
 * the kind is resolved or complex. */
unsigned char dof__recon_own_kind(const dof_lf_sample *s, const float *shift, const float *vshift,
                                  int n, double lmax, double sharp_px, const same_rule *rule, int most,
                                  float *own)
{
    int k, sharp = 1, fixed = 0, surfaces = 1;
    for (k = 0; k < n; k++) {
        double c = fabs(shift[k]) > fabs(vshift[k]) ? shift[k] : vshift[k];
        double move = fabs(c) * (sqrt((double)s[k].lx * s[k].lx + (double)s[k].ly * s[k].ly) + lmax);
        if (dof__recon_fixed(&s[k]))
            fixed = 1;
        if (!(move < sharp_px))
            sharp = 0;
    }
    if (fixed)
        return DOF_RECON_FIXED;
    if (sharp)
        return DOF_RECON_SHARP;
    /* more than most surfaces: a cell keeps three layers, so a fourth
     * would be lost in every view (the rows ask for two, then join the
     * neighbours' depths and count up to three: classify_pixel) */
    for (k = 0; k < n; k++)
        own[k] = s[k].z;
    sort_floats(own, n);
    for (k = 1; k < n; k++)
        if (!same_surface(rule, own[k], own[k - 1]))
            surfaces++;
    return surfaces > most ? DOF_RECON_COMPLEX : DOF_RECON_RESOLVED;
}

/* How many surfaces pixel (x, y)'s own depths (sorted, n of them), which
 * see more than two, fall into once its eight neighbours' depths join
 * them, counted up to most + 1: a slanted or receding surface whose few
 * own samples lie farther apart in depth than one surface's
 * (same_surface) is one surface where the samples around fill the gaps,
 * as the cells' layers grow along it (layer_join).  buf has room for the
 * nine pixels' samples. */
static int surfaces_around(const recon *rc, int x, int y, const float *own, int n, int most, float *buf)
{
    const int w = rc->cam->width, h = rc->cam->height;
    int dx, dy, m = 0, k, i, cluster = 0, last = -1, seen = 0;
    for (dy = -1; dy <= 1; dy++)
        for (dx = -1; dx <= 1; dx++) {
            size_t gq;
            const dof_lf_sample *q;
            int c;
            if (x + dx < 0 || x + dx >= w || y + dy < 0 || y + dy >= h)
                continue;
            gq = (size_t)(y + dy) * (size_t)w + (size_t)(x + dx);
            q = rc->samples + pix_first(rc, gq);
            c = pix_count(rc, gq);
            for (k = 0; k < c; k++)
                buf[m++] = q[k].z;
        }
    sort_floats(buf, m);
    /* each own depth's surface: the chain of the joined depths it lies
     * in, walked once (both lists ascending) */
    for (i = 0, k = 0; k < n; k++) {
        while (i < m && buf[i] < own[k]) {
            i++;
            if (i < m && !same_surface(&rc->rule, buf[i], buf[i - 1]))
                cluster++;
        }
        if (cluster != last) {
            last = cluster;
            if (++seen > most)
                return seen;
        }
    }
    return seen;
}

/* Pixel (x, y) of the image: its own kind (dof__recon_own_kind, the
 * fallback's 1, 2 or 4, a 4 resolved where its neighbours' depths join
 * its own into two surfaces, or into three, where its cells then read
 * their third layer: rc->three), its border_test, its own depths sorted,
 * and its own_front. */
static void classify_pixel(recon *rc, int x, int y, float *buf)
{
    const dof_camera *cam = rc->cam;
    const dof_lf_sample *samples = rc->samples;
    const size_t w = rc->w, gp = (size_t)y * w + (size_t)x;
    const int spp = pix_count(rc, gp);
    const double lmax = rc->lmax;
    border_test *bt = rc->bt;
    const dof_lf_sample *s = samples + pix_first(rc, gp);
    size_t p = (size_t)(y - rc->y0) * w + (size_t)x;
    /* its own shift range, which its neighbours' replace below but in a
     * one-pixel image */
    double c0 = rc->crange[2 * ((size_t)y * w + (size_t)x)], c1 = rc->crange[2 * ((size_t)y * w + (size_t)x) + 1];
    rc->fallback[p] = dof__recon_own_kind(s, rc->shift + (size_t)(s - samples),
                                          rc->vshift + (size_t)(s - samples), spp, lmax, rc->sharp_px,
                                          &rc->rule, 2, own_depths(rc, gp));
    if (rc->fallback[p] == DOF_RECON_COMPLEX && buf) {
        const int m = surfaces_around(rc, x, y, own_depths(rc, gp), spp, 3, buf);
        if (m <= 3)
            rc->fallback[p] = DOF_RECON_RESOLVED;
        if (m == 3) {
            /* three surfaces: its cells read the third layer */
            rc->three[p] = 1;
        }
    }
    /* Near the border some views would show what lies outside the image,
     * where nothing was traced: such a pixel takes those views' share of
     * the lens from its own samples (border_shares, write_pixel).  Which
     * views those are is judged by the shift range of its eight
     * neighbours' samples (the means of their ranges' ends), not its own:
     * a pixel judged by its own samples and then given their mean is
     * biased towards what they happened to see (a bright blurred card's
     * sample makes its pixel look past the border and keep it: +0.056 % of
     * ladder-square's light at 160 x 120, docs/reconstruction.md). */
    dof__recon_neighbour_shifts(rc->crange, cam->width, cam->height, x, y, &c0, &c1);
    bt[p].px = x + 0.5;
    bt[p].py = y + 0.5;
    bt[p].c[0] = c0;
    bt[p].c[1] = c1;
    bt[p].rad[0] = fabs(c0) * lmax + BORDER_SLACK;
    bt[p].rad[1] = fabs(c1) * lmax + BORDER_SLACK;
    bt[p].w = cam->width;
    bt[p].h = cam->height;
    if (!rc->fallback[p])
        own_front_of(rc, p, s);
}

/* Every pixel of the band through classify_pixel, with room for nine
 * pixels' samples (the most any pixel of the rows around has). */
static dof_status classify_pixels(recon *rc)
{
    int x, y, most = 0;
    const int ya = rc->y0 > 0 ? rc->y0 - 1 : 0;
    const int yb = rc->y1 < rc->cam->height ? rc->y1 + 1 : rc->cam->height;
    float *buf;
    for (y = ya; y < yb; y++)
        for (x = 0; x < rc->cam->width; x++) {
            int c = pix_count(rc, (size_t)y * (size_t)rc->cam->width + (size_t)x);
            most = c > most ? c : most;
        }
    buf = malloc(9 * (size_t)most * sizeof *buf + 1);
    if (!buf)
        return DOF_ERR_NO_MEMORY;
    for (y = rc->y0; y < rc->y1; y++)
        for (x = 0; x < rc->cam->width; x++)
            classify_pixel(rc, x, y, buf);
    free(buf);
    if (memchr(rc->three, 1, (size_t)(rc->y1 - rc->y0) * rc->w)) {
        /* the third layers, within the grids' bytes */
        fit_grids(rc, 3);
        rc->b2 = rc->b2s = malloc((size_t)rc->ngrid * rc->nc * sizeof *rc->b2s);
        if (!rc->b2s)
            return DOF_ERR_NO_MEMORY;
    }
    return DOF_OK;
}

/* The tiers' views: tier t has views x 4^t (at most max_views) of its
 * own; a pixel takes the views of its tier (choose_tiers). */
static dof_status tier_views(recon *rc)
{
    int j, t, ntiers = 0;
    for (j = rc->views; ntiers < MAX_TIERS; j = j * TIER_STEP > rc->maxv ? rc->maxv : j * TIER_STEP) {
        rc->tcount[ntiers] = j;
        rc->toff[ntiers] = ntiers ? rc->toff[ntiers - 1] + rc->tcount[ntiers - 1] : 0;
        ntiers++;
        if (j >= rc->maxv)
            break;
    }
    rc->ntiers = ntiers;
    rc->vlens = malloc(2 * (size_t)(rc->toff[ntiers - 1] + rc->tcount[ntiers - 1]) * sizeof *rc->vlens);
    if (!rc->vlens)
        return DOF_ERR_NO_MEMORY;
    for (t = 0; t < ntiers; t++)
        dof__recon_view_points(rc->cam, rc->tcount[t],
                    t ? dof_hash64(rc->o.seed ^ (0x9e3779b97f4a7c15ull * (uint64_t)t)) : rc->o.seed,
                    rc->vlens + 2 * (size_t)rc->toff[t]);
    return DOF_OK;
}

/* The pixels near the border: one whose every view (and every lens
 * point: the views' farthest, vreach, from the centre) shows only
 * traced content is resolved as any other; else the share of the lens
 * whose view does, fV, is measured on a BORDER_Q^2 midpoint grid of
 * the area-uniform map, and a pixel with none keeps its own mean. */
static void border_shares(recon *rc)
{
    const double *vlens = rc->vlens;
    double *qlens = rc->qlens;
    const int last = rc->ntiers - 1;
    double vreach = rc->lmax;
    int a, b, j, x, y;
    for (j = 0; j < rc->toff[last] + rc->tcount[last]; j++) {
        double d = sqrt(vlens[2 * j] * vlens[2 * j] + vlens[2 * j + 1] * vlens[2 * j + 1]);
        vreach = d > vreach ? d : vreach;
    }
    for (b = 0; b < BORDER_Q; b++)
        for (a = 0; a < BORDER_Q; a++)
            dof_camera_lens_point(rc->cam, (a + 0.5) / BORDER_Q, (b + 0.5) / BORDER_Q,
                                  qlens + 2 * (b * BORDER_Q + a));
    for (y = 0; y < (int)rc->bh; y++)
        for (x = 0; x < rc->cam->width; x++) {
            size_t p = (size_t)y * rc->w + (size_t)x;
            const border_test *t = &rc->bt[p];
            double room = t->px < t->py ? t->px : t->py, need;
            int in = 0, q;
            if (t->w - t->px < room)
                room = t->w - t->px;
            if (t->h - t->py < room)
                room = t->h - t->py;
            need = (fabs(t->c[0]) > fabs(t->c[1]) ? fabs(t->c[0]) : fabs(t->c[1])) * (vreach + rc->lmax) +
                   BORDER_SLACK;
            rc->vpart[p] = 1.0;
            if (rc->fallback[p] || need <= room)
                continue;
            for (q = 0; q < BORDER_Q * BORDER_Q; q++)
                in += sees_traced(t, qlens[2 * q], qlens[2 * q + 1]);
            rc->vpart[p] = (double)in / (BORDER_Q * BORDER_Q);
            if (in == 0)
                rc->fallback[p] = 3;
        }
}

/* Each pixel's tier: the views its blur needs.  A pixel whose own
 * samples see two surfaces has an edge in its lens integral, which
 * moves by the front's blur D (px, over the lens) between views; V
 * views sample it D / sqrt V px apart, and its value is their mean: a
 * sum of V shifted copies of a sharp edge, stepped where that spacing
 * exceeds the pixel (docs/reconstruction.md, "Views for large blurs").
 * So a pixel takes the first tier whose views are at most TIER_PX
 * apart; one surface alone looks the same in every view. */
static void choose_tiers(recon *rc)
{
    int x, y;
    for (y = 0; y < (int)rc->bh; y++)
        for (x = 0; x < rc->cam->width; x++) {
            size_t p = (size_t)y * rc->w + (size_t)x;
            int k = 0;
            while (k + 1 < rc->ntiers && rc->blur[p] > TIER_PX * sqrt((double)rc->tcount[k]))
                k++;
            rc->tier[p] = (unsigned char)k;
        }
}

dof_status dof__recon_prepare(recon *rc)
{
    dof_status status = sample_shifts(rc);
    if (status == DOF_OK)
        status = band_buffers(rc);
    if (status == DOF_OK)
        status = classify_pixels(rc);
    if (status == DOF_OK)
        status = tier_views(rc);
    if (status == DOF_OK) {
        border_shares(rc);
        choose_tiers(rc);
    }
    return status;
}
