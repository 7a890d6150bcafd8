/* doftrace's reconstruction around the library's: the margin traced
 * beyond the border, room for the samples, the reconstruction in bands of
 * rows, and the margin cropped off again. */
#define _POSIX_C_SOURCE 200809L
#include "doftrace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* --margin: whether pixel (x, y) of the traced image lies in the margin. */
int in_margin(const render *r, size_t x, size_t y)
{
    const size_t m = (size_t)r->margin;
    return x < m || y < m || x >= (size_t)r->cam.width - m || y >= (size_t)r->cam.height - m;
}

/* --margin auto: the widest move over the lens (the blur's diameter in
 * pixels, sqrt 2 times it at a square aperture's corners) of what the
 * pinhole rays see within reach of the image border, outside it as well as
 * inside: a pixel near the border shows, from other lens points, what was
 * traced that far away.  Grown until it holds (at most 8 rounds); at most
 * a quarter of the image's longer side, at most as wide as a tenth more
 * camera rays than uniform sampling of the image at spp pays for (the
 * margin's pixels at margin_spp, and with --adaptive a probe ray each as
 * the image's pixels), and within the limits of an image's side and
 * pixels.  Hits on what cannot move (a mirror, glass) and moves below
 * sharp_px count as none: those pixels keep their own mean, and no view of
 * theirs looks past the border.  0 for a pinhole lens, or where nothing
 * near the border moves. */
static int auto_margin(const render *r, int spp, int adaptive, double sharp_px)
{
    const dof_camera *c0 = &r->cam0;
    const int w = c0->width, h = c0->height;
    const int longer = w > h ? w : h;
    int cap = longer / 4;
    const double k = c0->lens.aperture == DOF_APERTURE_SQUARE ? sqrt(2.0) : 1.0;
    const double per_px = (double)margin_spp(spp) + adaptive, image = (double)spp + adaptive;
    int m = 0, round;
    if (dof_is_pinhole(&c0->lens))
        return 0;
    if (cap > (DOF_MAX_IMAGE_SIDE - longer) / 2)
        cap = (DOF_MAX_IMAGE_SIDE - longer) / 2;
    /* and at most a tenth more rays than the image's own, and no more
     * pixels traced than an image may have */
    while (cap > 0 && (((double)(w + 2 * cap) * (h + 2 * cap) - (double)w * h) * per_px >
                           0.1 * (double)w * h * image ||
                       (double)(w + 2 * cap) * (h + 2 * cap) > (double)MAX_PIXELS))
        cap--;
    for (round = 0; round < 8; round++) {
        dof_camera ext;
        const int reach = m + 2;
        double worst = 0;
        int x, y, next;
        if (dof_camera_margin(c0, m, &ext) != DOF_OK)
            break;
        for (y = 0; y < ext.height; y++)
            for (x = 0; x < ext.width; x++) {
                int ix = x - m, iy = y - m, in;
                dof_ray ray;
                dof_hit_info hit;
                double depth = INFINITY, coc;
                in = ix < w - 1 - ix ? ix : w - 1 - ix;
                in = iy < in ? iy : in;
                in = h - 1 - iy < in ? h - 1 - iy : in;
                if (in >= reach) {
                    x = m + w - reach - 1;   /* across the interior of the row */
                    continue;
                }
                ray = dof_camera_pinhole_ray(&ext, x + 0.5, y + 0.5);
                /* what cannot move (glass, a mirror that is not flat) or
                 * moves less than sharp_px leaves its pixels their own
                 * mean: no view of theirs needs the margin; a flat mirror
                 * needs it for itself and for what it shows */
                double shown = 0, tv;
                if (dof_scene_intersect(r->scene, &ray, 0, &hit)) {
                    const double fwd = ray.dir.x * c0->forward.x + ray.dir.y * c0->forward.y +
                                       ray.dir.z * c0->forward.z;
                    if (dof_object_fixed(dof_scene_object(r->scene, hit.object))) {
                        if (!dof_scene_mirror_unfold(r->scene, &ray, &hit, &tv))
                            continue;
                        shown = tv * fwd;
                    }
                    /* axial, as the render takes a sample's depth */
                    depth = hit.t * fwd;
                }
                coc = depth > 0 ? dof_coc_px(&c0->lens, depth, w, h) * k : 0;
                if (shown > 0 && dof_coc_px(&c0->lens, shown, w, h) * k > coc)
                    coc = dof_coc_px(&c0->lens, shown, w, h) * k;
                if (coc > worst && !(coc < sharp_px))
                    worst = coc;
            }
        /* in double first: a hit at the eye blurs without bound */
        next = worst == 0 ? 0 : worst + 2 >= cap ? cap : (int)ceil(worst) + 2;
        if (next <= m)
            break;
        m = next;
    }
    return m;
}

/* --margin: the camera traced, grown by the margin.  Returns the exit
 * status. */
int set_margin(const options *o, render *r)
{
    dof_status st;
    if (!o->reconstruct || !o->margin)
        return 0;
    r->margin = o->margin < 0 ? auto_margin(r, scene_spp(o, r), o->adaptive, o->recon.sharp_px)
                              : (int)o->margin;
    if (!r->margin)
        return 0;
    st = dof_camera_margin(&r->cam0, r->margin, &r->cam);
    if (st != DOF_OK) {
        fprintf(stderr, "%s: --margin %d: %s\n", prog, r->margin, dof_status_string(st));
        return 1;
    }
    return 0;
}

/* --reconstruct: room for every traced sample, n of them.  Returns the
 * exit status. */
int keep_samples(render *r, double n)
{
    double bytes = n * (double)sizeof *r->samples;
    r->samples = bytes <= (double)SIZE_MAX ? malloc((size_t)bytes) : NULL;
    if (!r->samples) {
        fprintf(stderr, "%s: out of memory: --reconstruct keeps every sample, %.2f GiB "
                "for %d x %d at %.2f per pixel\n", prog, bytes / (1024.0 * 1024 * 1024), r->cam.width,
                r->cam.height, n / ((double)r->cam.width * (double)r->cam.height));
        return 1;
    }
    r->j.opt.samples = r->samples;
    return 0;
}

/* --margin: the samples a margin pixel takes, a quarter of spp (rounded
 * up): its samples only fill the views of the pixels near the border,
 * each standing for four (docs/reconstruction.md, "A margin beyond the
 * border"). */
uint32_t margin_spp(int spp)
{
    return (uint32_t)((spp + 3) / 4);
}

/* Pixel p of the traced image's samples, *n of them. */
static const dof_lf_sample *pixel_samples(const render *r, size_t p, int *n)
{
    *n = r->first ? (int)(r->first[p + 1] - r->first[p]) : r->j.opt.spp;
    return r->first ? r->samples + r->first[p] : r->samples + p * (size_t)r->j.opt.spp;
}

/* One band of rows of the reconstruction, on a thread of its own. */
typedef struct band {
    const render *r;
    dof_reconstruct_options opt;
    int y0, y1;
    dof_reconstruct_stats stats;
    dof_status status;
} band;

static void *band_worker(void *arg)
{
    band *b = arg;
    const render *r = b->r;
    b->status = dof_reconstruct_rows(&r->cam, r->samples, r->j.opt.spp, &b->opt, b->y0, b->y1,
                                     r->j.pixels + 4 * (size_t)b->y0 * (size_t)r->cam.width,
                                     (size_t)r->cam.width, &b->stats);
    return NULL;
}

/* --reconstruct: the image again from every traced sample, in bands of
 * rows of about equal work (dof_reconstruct_bands), one a thread (each
 * pixel depends only on the samples, so the image is the same for any
 * number of bands).  Returns the exit status. */
int reconstruct(const options *o, render *r)
{
    band bands[MAX_THREADS];
    pthread_t tids[MAX_THREADS];
    int started[MAX_THREADS], y[MAX_THREADS + 1];
    int n = o->threads ? (int)o->threads : default_threads(), i, status = 0;
    dof_reconstruct_options opt = o->recon;
    dof_status st;
    double t0 = now();
    if (n > r->cam0.height)
        n = r->cam0.height;
    opt.first = r->first;
    /* the image's pixels alone counted: the rows asked for are the
     * image's, the columns these (with a margin, its columns left out) */
    opt.stats_x0 = r->margin;
    opt.stats_x1 = r->margin + r->cam0.width;
    st = dof_reconstruct_bands(&r->cam, r->samples, r->j.opt.spp, &opt, r->margin,
                               r->margin + r->cam0.height, n, y);
    if (st != DOF_OK) {
        fprintf(stderr, "%s: reconstruction failed: %s\n", prog, dof_status_string(st));
        return 1;
    }
    for (i = 0; i < n; i++) {
        memset(&bands[i], 0, sizeof bands[i]);
        bands[i].r = r;
        bands[i].opt = opt;
        bands[i].y0 = y[i];
        bands[i].y1 = y[i + 1];
        bands[i].opt.kinds = r->kinds + (size_t)bands[i].y0 * (size_t)r->cam.width;
        started[i] = pthread_create(&tids[i], NULL, band_worker, &bands[i]) == 0;
        if (!started[i])
            band_worker(&bands[i]);
    }
    for (i = 0; i < n; i++) {
        if (started[i])
            pthread_join(tids[i], NULL);
        if (bands[i].status != DOF_OK && status == 0) {
            fprintf(stderr, "%s: reconstruction failed: %s\n", prog,
                    dof_status_string(bands[i].status));
            status = 1;
        }
        r->rstats.pixels += bands[i].stats.pixels;
        r->rstats.fallback_pixels += bands[i].stats.fallback_pixels;
        r->rstats.sharp_pixels += bands[i].stats.sharp_pixels;
        r->rstats.border_pixels += bands[i].stats.border_pixels;
        r->rstats.complex_pixels += bands[i].stats.complex_pixels;
        r->rstats.empty_views += bands[i].stats.empty_views;
        r->rstats.partial_pixels += bands[i].stats.partial_pixels;
        r->rstats.more_view_pixels += bands[i].stats.more_view_pixels;
    }
    r->recon_seconds += now() - t0;
    for (i = 0; i < r->cam.width * r->cam.height; i++) {
        int n;
        const dof_lf_sample *s = pixel_samples(r, (size_t)i, &n);
        r->kind_plane[i] = r->kinds[i];
        r->reach_plane[i] = (float)dof_reconstruct_pixel_reach(&r->cam, s, n, r->kinds[i]);
    }
    {
        /* over the image's pixels alone: each row's run of them (with a
         * margin, the rows' margin columns left out) */
        double sum[2] = {0, 0}, row[2], reach[2] = {0, 0}, rrow[2];
        int yy;
        for (yy = r->margin; yy < r->margin + r->cam0.height && status == 0; yy++) {
            /* the row's run: its samples and, with per-pixel counts, its offsets */
            const size_t p0 = (size_t)yy * (size_t)r->cam.width + (size_t)r->margin;
            const dof_lf_sample *rs = r->first ? r->samples : r->samples + p0 * (size_t)r->j.opt.spp;
            const size_t *rf = r->first ? r->first + p0 : NULL;
            const dof_status st = dof_reconstruct_kept_sums(rs, r->j.opt.spp, rf, r->kinds + p0,
                                                            (size_t)r->cam0.width, row);
            const dof_status rst = dof_reconstruct_reach_sums(&r->cam, rs, r->j.opt.spp, rf, r->kinds + p0,
                                                              (size_t)r->cam0.width, rrow);
            if (st != DOF_OK || rst != DOF_OK) {
                fprintf(stderr, "%s: %s: %s\n", prog,
                        st != DOF_OK ? "the kept pixels' share" : "the bound within reach",
                        dof_status_string(st != DOF_OK ? st : rst));
                status = 1;
                break;
            }
            sum[0] += row[0];
            sum[1] += row[1];
            reach[0] += rrow[0];
            reach[1] += rrow[1];
        }
        r->kept_share = sum[1] > 0 ? sum[0] / sum[1] : 0;
        r->reach_bound = reach[0] > 0 ? reach[1] / reach[0] : 0;
    }
    return status;
}

/* --margin: the image's pixels out of the traced ones (in place: each row
 * moves to an earlier place), and its camera back for the EXR. */
void crop_margin(render *r)
{
    const size_t tw = (size_t)r->cam.width, w = (size_t)r->cam0.width, m = (size_t)r->margin;
    size_t y;
    for (y = 0; y < (size_t)r->cam0.height; y++) {
        const size_t from = (y + m) * tw + m, to = y * w;
        memmove(r->j.pixels + 4 * to, r->j.pixels + 4 * from, 4 * w * sizeof *r->j.pixels);
        memmove(r->ids + to, r->ids + from, w * sizeof *r->ids);
        if (r->kind_plane) {
            memmove(r->kind_plane + to, r->kind_plane + from, w * sizeof *r->kind_plane);
            memmove(r->reach_plane + to, r->reach_plane + from, w * sizeof *r->reach_plane);
        }
    }
    r->cam = r->cam0;
}


/* --reconstruct: whether tile (tx, ty) is one of the pilot's: every fourth
 * along each axis, from the second (the first where there is one). */
int pilot_tile(const job *j, int tx, int ty)
{
    return tx % 4 == (j->tiles_x > 1) && ty % 4 == (j->tiles_y > 1);
}

/* The pilot's bound within reach: sums[0], sums[1] of
 * dof_reconstruct_reach_sums over the image's pixels of the pilot's
 * tiles, each pixel of the kind its own samples give it
 * (dof_reconstruct_own_kind).  Returns the exit status. */
static int pilot_sums(const options *o, render *r, double sums[2])
{
    const job *j = &r->j;
    const size_t w = (size_t)r->cam.width, h = (size_t)r->cam.height;
    size_t x, y;
    sums[0] = sums[1] = 0;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            const size_t p = y * w + x;
            double one[2];
            int kind, n;
            const dof_lf_sample *s;
            unsigned char k;
            dof_status st;
            if (!pilot_tile(j, (int)(x / TILE), (int)(y / TILE)) || in_margin(r, x, y))
                continue;
            s = pixel_samples(r, p, &n);
            kind = dof_reconstruct_own_kind(&r->cam, s, n, &o->recon);
            if (kind < 0) {
                fprintf(stderr, "%s: reconstruction failed: pixel (%zu, %zu) has a sample it "
                        "cannot take (a NaN radiance, or no valid depth or position)\n", prog,
                        x - (size_t)r->margin, y - (size_t)r->margin);
                return 1;
            }
            k = (unsigned char)kind;
            st = dof_reconstruct_reach_sums(&r->cam, r->first ? r->samples : s, j->opt.spp,
                                            r->first ? r->first + p : NULL, &k, 1, one);
            if (st != DOF_OK) {
                fprintf(stderr, "%s: the pilot's bound within reach: %s\n", prog, dof_status_string(st));
                return 1;
            }
            sums[0] += one[0];
            sums[1] += one[1];
            r->pilot_px++;
        }
    return 0;
}

/* --reconstruct: the pilot.  Every fourth tile along each axis (about a
 * sixteenth of the image) is traced first, its samples kept; from them
 * the bound within reach that dof_reconstruct_reach_sums gives, each pixel
 * of the kind its own samples give it.  Where that bound lies below
 * --fallback-below, reconstruction could save at most that share of the
 * rays, less than keeping and moving every sample costs: the rest is
 * traced without keeping samples (and without the margin beyond the
 * image's border), and the image is uniform sampling's (with --adaptive,
 * the plan's), every pixel its own samples' mean.  Otherwise the rest is
 * traced as before and reconstructed: the pilot's samples are the ones
 * the render would have taken, so no ray is traced twice and the bits are
 * those of a render without a pilot.  Leaves r->j.order at the rest.
 * Returns the exit status. */
int pilot(const options *o, render *r)
{
    job *j = &r->j;
    const int n = j->tiles_x * j->tiles_y;
    int t, np = 0, nr = 0, status;
    double sums[2], t0;
    if (o->fallback_below <= 0)
        return 0;
    r->order = malloc((size_t)n * sizeof *r->order);
    if (!r->order) {
        fprintf(stderr, "%s: out of memory\n", prog);
        return 1;
    }
    for (t = 0; t < n; t++)
        np += pilot_tile(j, t % j->tiles_x, t / j->tiles_x);
    for (t = 0; t < n; t++) {
        if (pilot_tile(j, t % j->tiles_x, t / j->tiles_x))
            r->order[nr++] = t;
        else
            r->order[np + t - nr] = t;
    }
    j->order = r->order;
    j->ntiles = np;
    status = render_tiles(o, r);
    if (status != 0)
        return status;
    t0 = now();
    status = pilot_sums(o, r, sums);
    if (status != 0)
        return status;
    r->pilot_bound = sums[0] > 0 ? sums[1] / sums[0] : 0;
    j->order = r->order + np;
    j->ntiles = n - np;
    /* no sample that varies tells nothing: reconstruct */
    if (sums[1] > 0 && r->pilot_bound < o->fallback_below) {
        r->fell_back = 1;
        if (r->plain_map)
            /* the rest takes the plain plan's counts: the image is --adaptive's */
            memcpy(r->spp_map, r->plain_map,
                   (size_t)r->cam.width * (size_t)r->cam.height * sizeof *r->spp_map);
        free(r->samples);
        r->samples = NULL;
        j->opt.samples = NULL;
        j->opt.sample_first = NULL;
        j->clip[0] = j->clip[1] = r->margin;
        j->clip[2] = r->margin + r->cam0.width;
        j->clip[3] = r->margin + r->cam0.height;
    }
    r->recon_seconds = now() - t0;
    return 0;
}

/* The pilot fell back, and the rest is traced: every pixel is its own
 * samples' mean (kind DOF_RECON_UNIFORM, reach 1). */
void keep_every_pixel(render *r)
{
    const size_t npx = (size_t)r->cam.width * (size_t)r->cam.height;
    size_t i;
    for (i = 0; i < npx; i++) {
        r->kinds[i] = DOF_RECON_UNIFORM;
        r->kind_plane[i] = DOF_RECON_UNIFORM;
        r->reach_plane[i] = 1;
    }
    r->rstats.pixels = (size_t)r->cam0.width * (size_t)r->cam0.height;
    r->kept_share = 1;
    r->reach_bound = 1;
}
