/* doftrace's parts: the command line, the render and its buffers
 * (doftrace.c), and the reconstruction's work around the library's, the
 * margin, the pilot and the reconstruction itself (doftrace_recon.c). */
#ifndef DOFTRACE_H
#define DOFTRACE_H

#include "dof_scene.h"

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>

#define MAX_PIXELS (1L << 28)
#define MAX_THREADS 256
#define TILE 16
/* --fallback-below's default: reconstruct only where the pilot allows at
 * least a tenth fewer rays (docs/reconstruction.md, "Falling back") */
#define DEFAULT_FALLBACK_BELOW 1.1

extern const char *prog;

double now(void);
int default_threads(void);

typedef struct job {
    const dof_scene *scene;
    const dof_camera *cam;
    dof_render_options opt;
    float *pixels;
    int tiles_x, tiles_y;
    pthread_mutex_t lock;
    pthread_cond_t progressed;   /* a tile finished */
    int next, done;
    const int *order;         /* the tiles to render, ntiles of them */
    int ntiles;
    int clip[4];              /* x0, y0, x1, y1: only these pixels of each
                                 tile (x1 = 0: the whole tile) */
    double rays;              /* the camera rays the tiles rendered traced */
    dof_status status;
} job;


/* The command line.  The argument lists live until exit (die() may exit
 * anywhere, and --help and --version exit at once). */
typedef struct options {
    const char *scene_path, *out_path;
    const char **declares, **incs;
    size_t n_decl, n_inc;
    long width, height, spp, threads, max_spp, views, max_views;
    long margin;              /* --margin N; -1: auto */
    double fallback_below;    /* --fallback-below X (0: never) */
    int fallback_given;
    int first_order;            /* --first-order */
    unsigned long long seed;
    int quiet, adaptive, no_accel, reconstruct;
    int recon_plan;           /* --reconstruction-plan: the plan for reconstruction */
    dof_sampler sampler;
    dof_pixel_filter filter;
    dof_reconstruct_options recon;   /* --reconstruct: what the library will use */
} options;

/* What a render owns; release() frees it, whatever was reached. */
typedef struct render {
    dof_scene *scene;
    dof_camera cam;           /* the camera traced: the image's, with --margin
                                 grown by the margin on every side */
    dof_camera cam0;          /* the image's */
    int margin;
    job j;
    float *ids;               /* the id channel (what each pixel's centre sees) */
    uint32_t *spp_map;        /* --adaptive: samples per pixel */
    uint32_t *plain_map;      /* --adaptive --reconstruct with the pilot: the
                                 plan's counts for a render not reconstructed,
                                 which the pilot's tiles take, and the rest
                                 where the pilot falls back */
    dof_lf_sample *samples;   /* --reconstruct: every traced sample */
    size_t *first;            /* --reconstruct --adaptive: where each pixel's
                                 samples start (width x height + 1) */
    unsigned char *kinds;     /* --reconstruct: how each pixel was formed */
    float *kind_plane;        /* the same as the EXR channel `kind` */
    float *reach_plane;       /* the EXR channel `reach`: dof_reconstruct_pixel_reach */
    dof_reconstruct_stats rstats;
    double kept_share;        /* dof_reconstruct_kept_share */
    double reach_bound;       /* dof_reconstruct_reach_sums: sums[1] / sums[0] */
    double camera_rays, seconds, recon_seconds;
    double margin_rays;       /* --margin: the rays of the margin's pixels */
    int *order;               /* --reconstruct: the pilot's tiles, then the rest */
    int fell_back;            /* the pilot found too little to gain: uniform */
    double pilot_bound;       /* the pilot's bound within reach (0: none) */
    size_t pilot_px;          /* the image's pixels in the pilot's tiles */
} render;

/* doftrace.c */
int scene_spp(const options *o, const render *r);
int render_tiles(const options *o, render *r);
void count_rays(const options *o, render *r);

/* doftrace_recon.c */
int in_margin(const render *r, size_t x, size_t y);
uint32_t margin_spp(int spp);
int set_margin(const options *o, render *r);
int keep_samples(render *r, double n);
int pilot_tile(const job *j, int tx, int ty);
int pilot(const options *o, render *r);
int reconstruct(const options *o, render *r);
void keep_every_pixel(render *r);
void crop_margin(render *r);

#endif
