/* test_adaptive: the adaptive plan's two promises, on every scene given.
 *
 *   1. Pixels given one sample see one value: two uniform renders at
 *      different seeds agree bit for bit at every pixel the plan gives one
 *      sample (at nominal 16 spp).
 *   2. It is never much worse than uniform: at nominal spp S = 16, 64 and
 *      256, the adaptive render's RMSE against a reference is at most
 *      --max-ratio (1.1) times the uniform render's at S, both at seed 0.
 *      The reference is a uniform render at --reference-spp (4096) at a
 *      seed no scored render uses; its own noise is the same for both
 *      renders it scores, so it adds to both errors alike.
 *
 * Prints, per scene and S, the camera rays (the plan's probe included) and
 * the RMSE of both, and exits 1 if a promise fails.  Renders on two
 * threads, rows split between them (pixels depend on nothing else, so
 * the split changes no bit). */
#include "dof_scene.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct job {
    const dof_scene *sc;
    const dof_camera *cam;
    const dof_render_options *o;
    float *px;
    int y0, y1;
    dof_status st;
} job;

static void *run_rows(void *arg)
{
    job *j = arg;
    j->st = dof_render_tile(j->sc, j->cam, j->o, 0, j->y0, j->cam->width, j->y1,
                            j->px + 4 * (size_t)j->y0 * (size_t)j->cam->width,
                            (size_t)j->cam->width);
    return NULL;
}

static int render(const dof_scene *sc, const dof_camera *cam, const dof_render_options *o,
                  float *px)
{
    pthread_t t;
    job a = {sc, cam, o, px, 0, cam->height / 2, DOF_OK};
    job b = {sc, cam, o, px, cam->height / 2, cam->height, DOF_OK};
    if (pthread_create(&t, NULL, run_rows, &b) != 0) {
        run_rows(&b);
        run_rows(&a);
    } else {
        run_rows(&a);
        pthread_join(t, NULL);
    }
    if (a.st != DOF_OK || b.st != DOF_OK) {
        fprintf(stderr, "test_adaptive: render failed: %s\n",
                dof_status_string(a.st != DOF_OK ? a.st : b.st));
        return 0;
    }
    return 1;
}

static double rmse(const float *a, const float *b, size_t n)
{
    double s = 0;
    size_t i;
    int c;
    for (i = 0; i < n; i++)
        for (c = 0; c < 3; c++) {
            double d = (double)a[4 * i + c] - b[4 * i + c];
            s += d * d;
        }
    return sqrt(s / (3.0 * (double)n));
}

int main(int argc, char **argv)
{
    static const char *dirs[] = {"scenes"};
    int w = 96, h = 72, ref_spp = 4096, i, failed = 0, scenes = 0;
    static const int counts[] = {16, 64, 256};
    double max_ratio = 1.1;
    for (i = 1; i < argc && argv[i][0] == '-'; i++) {
        if (!strcmp(argv[i], "--size") && i + 1 < argc &&
            sscanf(argv[i + 1], "%dx%d", &w, &h) == 2 && w > 0 && h > 0 && w <= 4096 && h <= 4096)
            i++;
        else if (!strcmp(argv[i], "--reference-spp") && i + 1 < argc &&
                 (ref_spp = atoi(argv[i + 1])) > 0)
            i++;
        else if (!strcmp(argv[i], "--max-ratio") && i + 1 < argc &&
                 (max_ratio = atof(argv[i + 1])) > 0)
            i++;
        else {
            fprintf(stderr,
                    "usage: test_adaptive [--size WxH] [--reference-spp N] [--max-ratio R] "
                    "SCENE.pov...\n");
            return 2;
        }
    }
    if (i >= argc) {
        fprintf(stderr, "test_adaptive: no scenes\n");
        return 2;
    }
    for (; i < argc; i++) {
        dof_scene_options so;
        dof_scene *sc = NULL;
        dof_error err;
        dof_camera cam;
        dof_render_options o;
        size_t n = (size_t)w * (size_t)h, k;
        float *ref, *u, *a, *b;
        uint32_t *map;
        int c, ones = 0, bad = 0;
        memset(&so, 0, sizeof so);
        so.width = w;
        so.height = h;
        so.include_dirs = dirs;
        so.n_include_dirs = 1;
        if (dof_scene_load(argv[i], &so, &sc, &err) != DOF_OK) {
            char line[1100];
            dof_error_format(&err, line, sizeof line);
            fprintf(stderr, "test_adaptive: %s\n", line);
            return 2;
        }
        scenes++;
        if (dof_scene_make_camera(sc, w, h, &cam) != DOF_OK) {
            fprintf(stderr, "test_adaptive: %s: no camera\n", argv[i]);
            return 2;
        }
        ref = malloc(4 * n * sizeof *ref);
        u = malloc(4 * n * sizeof *u);
        a = malloc(4 * n * sizeof *a);
        b = malloc(4 * n * sizeof *b);
        map = malloc(n * sizeof *map);
        if (!ref || !u || !a || !b || !map) {
            fprintf(stderr, "test_adaptive: out of memory\n");
            return 2;
        }
        memset(&o, 0, sizeof o);
        /* promise 1 */
        o.spp = 16;
        if (dof_adaptive_plan(sc, &cam, &o, map) != DOF_OK)
            return 2;
        o.seed = 1;
        if (!render(sc, &cam, &o, a))
            return 2;
        o.seed = 2;
        if (!render(sc, &cam, &o, b))
            return 2;
        for (k = 0; k < n; k++)
            if (map[k] == 1) {
                ones++;
                if (memcmp(a + 4 * k, b + 4 * k, 3 * sizeof *a) != 0)
                    bad++;
            }
        printf("%s: %dx%d: %d of %zu pixels given one sample, %d of them see more than one "
               "value\n",
               argv[i], w, h, ones, n, bad);
        if (bad) {
            printf("FAIL %s: one-sample pixels that vary\n", argv[i]);
            failed++;
        }
        /* promise 2 */
        o.spp = ref_spp;
        o.seed = 0x5eed;
        if (!render(sc, &cam, &o, ref))
            return 2;
        for (c = 0; c < 3; c++) {
            int S = counts[c];
            double rays_u = (double)n * S, rays_a = (double)n, eu, ea;
            memset(&o, 0, sizeof o);
            o.spp = S;
            if (!render(sc, &cam, &o, u))
                return 2;
            if (dof_adaptive_plan(sc, &cam, &o, map) != DOF_OK)
                return 2;
            for (k = 0; k < n; k++)
                rays_a += map[k];
            o.adaptive = 1;
            o.spp_map = map;
            if (!render(sc, &cam, &o, a))
                return 2;
            eu = rmse(u, ref, n);
            ea = rmse(a, ref, n);
            printf("  S %3d: uniform %.3g rays RMSE %.3e; adaptive %.3g rays RMSE %.3e: "
                   "RMSE ratio %.3f, rays %.2fx fewer\n",
                   S, rays_u, eu, rays_a, ea, eu > 0 ? ea / eu : 1.0, rays_u / rays_a);
            if (!(ea <= max_ratio * eu)) {
                printf("FAIL %s: adaptive RMSE above %.2f x uniform's at %d spp\n", argv[i],
                       max_ratio, S);
                failed++;
            }
        }
        free(ref);
        free(u);
        free(a);
        free(b);
        free(map);
        dof_scene_free(sc);
        fflush(stdout);
    }
    printf("adaptive: %d scenes, %d failures\n", scenes, failed);
    return failed ? 1 : 0;
}
