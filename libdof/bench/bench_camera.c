/* Camera rays per second on one core, for each aperture shape, for a
 * 640 x 480 image with 16 samples a pixel: dof_camera_ray and the batch
 * dof_camera_rays from a precomputed table of samples (ray generation
 * alone), single calls with the jittered sampler (sampler + warp + ray),
 * and the render loop's path (the batch sampler, then the batch call).  The
 * shapes run interleaved, several rounds, so that they see the same machine
 * load; the median round is reported. */
#define _POSIX_C_SOURCE 199309L
#include "dof.h"
#include "../src/camera/camera_internal.h"   /* which build of the batch loop runs */

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static volatile double sink;

/* Full path: sampler + warp + ray, for every pixel and sample. */
static double run_full(const dof_camera *cam, int spp_k)
{
    double acc = 0, t0 = now();
    uint32_t x, y, s, n = (uint32_t)(spp_k * spp_k);
    for (y = 0; y < (uint32_t)cam->height; y++)
        for (x = 0; x < (uint32_t)cam->width; x++)
            for (s = 0; s < n; s++) {
                double p[2], l[2];
                dof_ray r;
                dof_sample_jittered(1, x, y, s, (uint32_t)spp_k, DOF_DIM_PIXEL, p);
                dof_sample_jittered(1, x, y, s, (uint32_t)spp_k, DOF_DIM_LENS, l);
                r = dof_camera_ray(cam, x + p[0], y + p[1], l[0], l[1]);
                acc += r.dir.x + r.origin.y;
            }
    sink = acc;
    return (double)cam->width * cam->height * n / (now() - t0);
}

/* The render loop's path: each pixel's 16 jittered pixel and lens samples
 * from the batch sampler, then one dof_camera_rays call for them. */
static double run_render(const dof_camera *cam, int spp_k)
{
    double smp[4 * 64], acc = 0, t0 = now();
    dof_ray out[64];
    dof__strata S;
    int x, y, i, n = spp_k * spp_k;
    dof__strata_init(&S, (uint32_t)spp_k);
    for (y = 0; y < cam->height; y++)
        for (x = 0; x < cam->width; x++) {
            dof_pixel_sampler ps;
            dof_pixel_sampler_init(&ps, 1, (uint32_t)x, (uint32_t)y);
            dof__pixel_jittered_batch(&ps, 0, (uint32_t)n, &S, smp);
            for (i = 0; i < n; i++) {
                smp[4 * i] += x;
                smp[4 * i + 1] += y;
            }
            dof_camera_rays(cam, (size_t)n, smp, out);
            acc += out[x % n].dir.x;
        }
    sink = acc;
    return (double)cam->width * cam->height * n / (now() - t0);
}

/* The batch call, from the same table. */
static double run_batch(const dof_camera *cam, const double *uv, int nuv)
{
    static double smp[4 * 640];
    static dof_ray out[640];
    double acc = 0, t0 = now();
    long count = 0;
    int x, y, i;
    for (y = 0; y < cam->height; y++)
        for (i = 0; i < nuv; i++) {
            for (x = 0; x < cam->width; x++) {
                smp[4 * x] = x + uv[4 * i];
                smp[4 * x + 1] = y + uv[4 * i + 1];
                smp[4 * x + 2] = uv[4 * i + 2];
                smp[4 * x + 3] = uv[4 * i + 3];
            }
            dof_camera_rays(cam, (size_t)cam->width, smp, out);
            acc += out[y % cam->width].dir.x;
            count += cam->width;
        }
    sink = acc;
    return count / (now() - t0);
}

/* Ray generation alone, from a table of samples. */
static double run_rays(const dof_camera *cam, const double *uv, int nuv)
{
    double acc = 0, t0 = now();
    long count = 0;
    int x, y, i;
    for (y = 0; y < cam->height; y++)
        for (x = 0; x < cam->width; x++)
            for (i = 0; i < nuv; i++) {
                dof_ray r = dof_camera_ray(cam, x + uv[4 * i], y + uv[4 * i + 1],
                                           uv[4 * i + 2], uv[4 * i + 3]);
                acc += r.dir.x + r.origin.y;
                count++;
            }
    sink = acc;
    return count / (now() - t0);
}

int main(int argc, char **argv)
{
    enum { ROUNDS = 5, NUV = 16 };
    static const char *names[] = {"disk", "square", "polygon-6"};
    double full[3][ROUNDS], rays[3][ROUNDS], batch[3][ROUNDS], rend[3][ROUNDS], uv[4 * NUV];
    dof_camera cam[3];
    int s, r, i;
    int rounds = argc > 1 ? atoi(argv[1]) : ROUNDS;
    if (rounds < 1 || rounds > ROUNDS)
        rounds = ROUNDS;
    for (i = 0; i < 4 * NUV; i++)
        uv[i] = dof_u01(dof_hash64((uint64_t)i));
    for (s = 0; s < 3; s++) {
        dof_camera_desc d = {0};
        d.lens.focal_length = 0.05;
        d.lens.f_number = 2.8;
        d.lens.focus_distance = 2.0;
        d.lens.aperture = (dof_aperture_shape)s;
        d.lens.blades = 6;
        d.width = 640;
        d.height = 480;
        d.look_at.z = 1;
        if (dof_camera_init(&cam[s], &d) != DOF_OK)
            return 1;
    }
    for (r = 0; r < rounds; r++)
        for (s = 0; s < 3; s++) {
            full[s][r] = run_full(&cam[s], 4);
            rays[s][r] = run_rays(&cam[s], uv, NUV);
            batch[s][r] = run_batch(&cam[s], uv, NUV);
            rend[s][r] = run_render(&cam[s], 4);
        }
    printf("camera rays per second, one core, 640x480 x 16 samples, median of %d rounds; "
           "batch loop built for %s\n",
           rounds, dof__cpu_has_avx2() ? "AVX2" : "the baseline instruction set");
    printf("%-10s %12s %12s %22s %24s\n", "aperture", "ray (M/s)", "batch (M/s)",
           "sampler+warp+ray (M/s)", "render loop's path (M/s)");
    for (s = 0; s < 3; s++) {
        qsort(full[s], (size_t)rounds, sizeof(double), cmp);
        qsort(rays[s], (size_t)rounds, sizeof(double), cmp);
        qsort(batch[s], (size_t)rounds, sizeof(double), cmp);
        qsort(rend[s], (size_t)rounds, sizeof(double), cmp);
        printf("%-10s %12.1f %12.1f %22.1f %24.1f\n", names[s], rays[s][rounds / 2] / 1e6,
               batch[s][rounds / 2] / 1e6, full[s][rounds / 2] / 1e6,
               rend[s][rounds / 2] / 1e6);
    }
    return 0;
}
