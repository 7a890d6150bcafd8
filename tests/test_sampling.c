/* Aperture warps and samplers: area-uniformity, moments, stratification,
 * determinism (docs/optics.md, "Sampling the aperture"). */
#include "check.h"
#include "dof.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* See sample_stream_is_the_same_on_every_machine. */
#define SAMPLE_STREAM_DIGEST 0x2ac3db8bdb5563feULL

/* Area of the axis-aligned cell [x0,x1]x[y0,y1] inside the convex polygon
 * (px, py, n vertices counter-clockwise), by clipping the polygon against
 * the cell's four sides (Sutherland-Hodgman) and the shoelace formula. */
static double clip_area(const double *px, const double *py, int n, double x0,
                        double x1, double y0, double y1)
{
    double ax[4200], ay[4200], bx[4200], by[4200];
    int m = n, side, i;
    memcpy(ax, px, sizeof(double) * n);
    memcpy(ay, py, sizeof(double) * n);
    for (side = 0; side < 4; side++) {
        int k = 0;
        for (i = 0; i < m; i++) {
            double cx = ax[i], cy = ay[i], nx = ax[(i + 1) % m], ny = ay[(i + 1) % m];
            double dc, dn;
            switch (side) {
            case 0: dc = cx - x0; dn = nx - x0; break;
            case 1: dc = x1 - cx; dn = x1 - nx; break;
            case 2: dc = cy - y0; dn = ny - y0; break;
            default: dc = y1 - cy; dn = y1 - ny; break;
            }
            if (dc >= 0) { bx[k] = cx; by[k] = cy; k++; }
            if ((dc >= 0) != (dn >= 0)) {
                double t = dc / (dc - dn);
                bx[k] = cx + t * (nx - cx);
                by[k] = cy + t * (ny - cy);
                k++;
            }
        }
        m = k;
        memcpy(ax, bx, sizeof(double) * m);
        memcpy(ay, by, sizeof(double) * m);
    }
    {
        double a = 0;
        for (i = 0; i < m; i++)
            a += ax[i] * ay[(i + 1) % m] - ax[(i + 1) % m] * ay[i];
        return 0.5 * a;
    }
}

typedef void (*warp_fn)(double u, double v, double out[2], int n, double rot);
static void w_square(double u, double v, double o[2], int n, double r) { (void)n; (void)r; dof_warp_square(u, v, o); }
static void w_disk(double u, double v, double o[2], int n, double r) { (void)n; (void)r; dof_warp_disk(u, v, o); }
static void w_poly(double u, double v, double o[2], int n, double r) { dof_warp_polygon(u, v, n, r, o); }

/* Chi-square statistic of `samples` warped points over a G x G grid on
 * [-1,1]^2, against expected counts from the exact cell areas of the shape
 * (a polygon with `nv` vertices; the disk as a 4096-gon, whose area differs
 * from the disk's by 4e-7 relative).  Cells with expected count < 5 are
 * merged into one. */
static double chi_square(warp_fn w, int n, double rot, const double *vx,
                         const double *vy, int nv, int samples, int *dof_out)
{
    enum { G = 16 };
    static double expected[G * G];
    static int count[G * G];
    double total = 0, chi = 0, small_e = 0;
    int i, j, small_n = 0, cells = 0;
    unsigned long long s = 12345;
    memset(count, 0, sizeof count);
    for (j = 0; j < G; j++)
        for (i = 0; i < G; i++) {
            expected[j * G + i] = clip_area(vx, vy, nv, -1 + 2.0 * i / G, -1 + 2.0 * (i + 1) / G,
                                            -1 + 2.0 * j / G, -1 + 2.0 * (j + 1) / G);
            total += expected[j * G + i];
        }
    for (i = 0; i < samples; i++) {
        double o[2], u, v;
        int cx, cy;
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        u = (double)(s >> 11) * 0x1.0p-53;
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        v = (double)(s >> 11) * 0x1.0p-53;
        w(u, v, o, n, rot);
        cx = (int)floor((o[0] + 1) * G / 2);
        cy = (int)floor((o[1] + 1) * G / 2);
        if (cx < 0 || cy < 0 || cx >= G || cy >= G) {
            chi = 1e300;   /* outside [-1,1]^2: certainly not uniform */
            continue;
        }
        count[cy * G + cx]++;
    }
    for (i = 0; i < G * G; i++) {
        double e = expected[i] / total * samples;
        if (e < 5) {
            small_e += e;
            small_n += count[i];
            continue;
        }
        chi += (count[i] - e) * (count[i] - e) / e;
        cells++;
    }
    if (small_e > 0) {
        chi += (small_n - small_e) * (small_n - small_e) / small_e;
        cells++;
    }
    *dof_out = cells - 1;
    return chi;
}

/* Upper 0.1 % point of chi-square with k degrees of freedom
 * (Wilson-Hilferty), about k + 4.4 sqrt(k) for large k. */
static double chi_limit(int k)
{
    double z = 3.0902, a = 2.0 / (9.0 * k);
    return k * pow(1 - a + z * sqrt(a), 3);
}

static void warps_are_area_uniform_by_chi_square(void)
{
    static double vx[4200], vy[4200];
    int i, k, n;
    double chi;
    /* square */
    double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    chi = chi_square(w_square, 0, 0, sx, sy, 4, 200000, &k);
    CHECK(chi < chi_limit(k));
    /* disk */
    for (i = 0; i < 4096; i++) {
        vx[i] = cos(2 * PI * i / 4096);
        vy[i] = sin(2 * PI * i / 4096);
    }
    chi = chi_square(w_disk, 0, 0, vx, vy, 4096, 200000, &k);
    CHECK(chi < chi_limit(k));
    /* polygons, rotated */
    for (n = 3; n <= 9; n += 2) {
        for (i = 0; i < n; i++) {
            vx[i] = cos(0.2 + 2 * PI * i / n);
            vy[i] = sin(0.2 + 2 * PI * i / n);
        }
        chi = chi_square(w_poly, n, 0.2, vx, vy, n, 200000, &k);
        CHECK(chi < chi_limit(k));
    }
}

static void w_naive_polar(double u, double v, double o[2], int n, double r)
{
    (void)n;
    (void)r;
    o[0] = u * cos(2 * PI * v);
    o[1] = u * sin(2 * PI * v);
}

static void chi_square_rejects_the_naive_polar_map(void)
{
    /* r = u is not area-uniform (docs/optics.md): the same test must reject it,
     * or passing it would prove nothing. */
    static double vx[4096], vy[4096];
    int i, k;
    for (i = 0; i < 4096; i++) {
        vx[i] = cos(2 * PI * i / 4096);
        vy[i] = sin(2 * PI * i / 4096);
    }
    CHECK(chi_square(w_naive_polar, 0, 0, vx, vy, 4096, 200000, &k) > chi_limit(k));
}

/* Mean of x^2 + y^2 and of x^2 over a jittered k x k set. */
static void moments(warp_fn w, int n, double rot, double *r2, double *x2)
{
    const int k = 256;
    double sr = 0, sx = 0;
    int i, j;
    for (j = 0; j < k; j++)
        for (i = 0; i < k; i++) {
            double o[2], p[2];
            dof_sample_jittered(99, 0, 0, (uint32_t)(j * k + i), k, 0, p);
            w(p[0], p[1], o, n, rot);
            sr += o[0] * o[0] + o[1] * o[1];
            sx += o[0] * o[0];
        }
    *r2 = sr / (k * k);
    *x2 = sx / (k * k);
}

static void second_moments_match_the_shapes(void)
{
    double r2, x2;
    int n;
    /* disk of diameter c: E[r^2] = c^2 / 8 (c = 2: 1/2) */
    moments(w_disk, 0, 0, &r2, &x2);
    CHECK_NEAR(r2, 0.5, 1e-4);
    CHECK_NEAR(x2, 0.25, 1e-4);
    /* square of side s: E[x^2] = s^2 / 12 (s = 2: 1/3) */
    moments(w_square, 0, 0, &r2, &x2);
    CHECK_NEAR(x2, 1.0 / 3.0, 1e-4);
    /* regular n-gon of circumradius 1: E[r^2] = (2 + cos(2 pi / n)) / 6 */
    for (n = 3; n <= 12; n++) {
        moments(w_poly, n, 0.1 * n, &r2, &x2);
        CHECK_NEAR(r2, (2 + cos(2 * PI / n)) / 6, 1e-4);
    }
}

static void warps_stay_inside_their_shapes(void)
{
    int i, j, n, bad = 0;
    for (j = 0; j <= 64; j++)
        for (i = 0; i <= 64; i++) {
            double u = i / 64.0, v = j / 64.0, o[2];
            dof_warp_disk(u, v, o);
            if (o[0] * o[0] + o[1] * o[1] > 1 + 1e-15)
                bad++;
            dof_warp_square(u, v, o);
            if (fabs(o[0]) > 1 || fabs(o[1]) > 1)
                bad++;
            for (n = 3; n <= 8; n++) {
                int e;
                dof_warp_polygon(u, v, n, 0.5, o);
                for (e = 0; e < n; e++) {
                    double mid = 0.5 + (2 * e + 1) * PI / n;
                    if (o[0] * cos(mid) + o[1] * sin(mid) > cos(PI / n) + 1e-15)
                        bad++;
                }
            }
        }
    CHECK_INT(bad, 0);
    /* the concentric map sends the square's boundary to the unit circle */
    for (i = 0; i < 64; i++) {
        double o[2];
        dof_warp_disk(0, i / 64.0, o);
        CHECK_NEAR(o[0] * o[0] + o[1] * o[1], 1, 1e-15);
    }
}

static void jittered_puts_one_sample_in_each_stratum(void)
{
    static int seen[17 * 17];
    uint32_t k, i, set;
    for (k = 1; k <= 17; k++)
        for (set = 0; set < 3; set++) {
            memset(seen, 0, sizeof seen);
            for (i = 0; i < k * k; i++) {
                double p[2];
                int sx, sy;
                dof_sample_jittered(5, 3, 4, set * k * k + i, k, DOF_DIM_LENS, p);
                CHECK(p[0] >= 0 && p[0] < 1 && p[1] >= 0 && p[1] < 1);
                sx = (int)(p[0] * k);
                sy = (int)(p[1] * k);
                seen[sy * (int)k + sx]++;
            }
            for (i = 0; i < k * k; i++)
                CHECK_INT(seen[i], 1);
        }
}

static void permute_is_a_bijection(void)
{
    static unsigned char hit[70000];
    uint32_t n, i;
    uint64_t key;
    static const uint32_t big[] = {1000, 4096, 4097, 65536, 69999};
    for (key = 0; key < 5; key++) {
        for (n = 1; n <= 300; n++) {
            memset(hit, 0, n);
            for (i = 0; i < n; i++)
                hit[dof_permute(i, n, dof_hash64(key))]++;
            for (i = 0; i < n; i++)
                CHECK_INT(hit[i], 1);
        }
        for (n = 0; n < 5; n++) {
            memset(hit, 0, big[n]);
            for (i = 0; i < big[n]; i++)
                hit[dof_permute(i, big[n], key * 77)]++;
            for (i = 0; i < big[n]; i++)
                CHECK_INT(hit[i], 1);
        }
    }
}

static void pixel_and_lens_strata_are_independent(void)
{
    /* Over many pixels, the joint (pixel stratum, lens stratum) of sample i
     * of a 2 x 2 set should be uniform over the 16 pairs. */
    int count[16] = {0}, x, i;
    double chi = 0;
    for (x = 0; x < 20000; x++)
        for (i = 0; i < 4; i++) {
            double p[2], l[2];
            dof_sample_jittered(1, (uint32_t)x, 7, (uint32_t)i, 2, DOF_DIM_PIXEL, p);
            dof_sample_jittered(1, (uint32_t)x, 7, (uint32_t)i, 2, DOF_DIM_LENS, l);
            count[((int)(p[0] * 2) + 2 * (int)(p[1] * 2)) * 4 +
                  (int)(l[0] * 2) + 2 * (int)(l[1] * 2)]++;
        }
    for (i = 0; i < 16; i++)
        chi += (count[i] - 5000.0) * (count[i] - 5000.0) / 5000.0;
    CHECK(chi < chi_limit(15));
}

static void random_square_is_uniform(void)
{
    int count[100] = {0}, i;
    double chi = 0;
    for (i = 0; i < 100000; i++) {
        double p[2];
        dof_sample_random(42, (uint32_t)i % 317, (uint32_t)i / 317, (uint32_t)i, 1, p);
        CHECK(p[0] >= 0 && p[0] < 1 && p[1] >= 0 && p[1] < 1);
        count[(int)(p[0] * 10) * 10 + (int)(p[1] * 10)]++;
    }
    for (i = 0; i < 100; i++)
        chi += (count[i] - 1000.0) * (count[i] - 1000.0) / 1000.0;
    CHECK(chi < chi_limit(99));
}

static void samples_depend_only_on_their_counters(void)
{
    /* Computing a pixel's samples in a different order, or interleaved with
     * other pixels', gives the same numbers: no hidden state. */
    double a[64][2], b[2];
    int i;
    for (i = 0; i < 64; i++)
        dof_sample_jittered(9, 10, 20, (uint32_t)i, 8, 1, a[i]);
    for (i = 63; i >= 0; i--) {
        double junk[2];
        dof_sample_jittered(9, 11, 20, (uint32_t)i, 8, 1, junk);
        dof_sample_jittered(9, 10, 20, (uint32_t)i, 8, 1, b);
        CHECK(b[0] == a[i][0] && b[1] == a[i][1]);
    }
    /* and the seed, pixel and dimension all matter */
    dof_sample_jittered(10, 10, 20, 0, 8, 1, b);
    CHECK(b[0] != a[0][0]);
    dof_sample_jittered(9, 10, 21, 0, 8, 1, b);
    CHECK(b[0] != a[0][0]);
    dof_sample_jittered(9, 10, 20, 0, 8, 0, b);
    CHECK(b[0] != a[0][0]);
}

static void sample_stream_is_the_same_on_every_machine(void)
{
    /* The samplers use only integer arithmetic and one exact int-to-double
     * conversion, so their bits are fixed by the algorithm: this digest of
     * 10^5 numbers pins them.  It changes only if the algorithm changes
     * (then every rendered image changes too, and the digest with it). */
    uint64_t h = 0;
    int i;
    for (i = 0; i < 50000; i++) {
        double p[2], q[2];
        uint64_t bits[2];
        dof_sample_jittered(2026, (uint32_t)i % 640, (uint32_t)i / 640, (uint32_t)i % 100, 10,
                            DOF_DIM_LENS, p);
        dof_sample_random(2026, (uint32_t)i, 3, 1, 0, q);
        memcpy(bits, p, sizeof bits);
        h = dof_hash64(h ^ bits[0]) ^ bits[1];
        memcpy(bits, q, sizeof bits);
        h = dof_hash64(h ^ bits[0]) ^ bits[1];
    }
    if (h != SAMPLE_STREAM_DIGEST) check_fail(__FILE__, __LINE__, "digest %#llx", (unsigned long long)h);
}

static void pixel_sampler_gives_the_stateless_numbers(void)
{
    int x, i, k;
    for (x = 0; x < 50; x++)
        for (k = 1; k <= 9; k += 4)
            for (i = 0; i < 100; i++) {
                dof_pixel_sampler ps;
                double a[2], b[2];
                dof_pixel_sampler_init(&ps, 77, (uint32_t)x, 3);
                dof_pixel_jittered(&ps, (uint32_t)i, (uint32_t)k, 1, a);
                dof_sample_jittered(77, (uint32_t)x, 3, (uint32_t)i, (uint32_t)k, 1, b);
                CHECK(a[0] == b[0] && a[1] == b[1]);
                dof_pixel_random(&ps, (uint32_t)i, 0, a);
                dof_sample_random(77, (uint32_t)x, 3, (uint32_t)i, 0, b);
                CHECK(a[0] == b[0] && a[1] == b[1]);
            }
}

void suite_sampling(void)
{
    CHECK_CASES(T(warps_are_area_uniform_by_chi_square),
                T(chi_square_rejects_the_naive_polar_map),
                T(second_moments_match_the_shapes),
                T(warps_stay_inside_their_shapes),
                T(jittered_puts_one_sample_in_each_stratum),
                T(permute_is_a_bijection),
                T(pixel_and_lens_strata_are_independent),
                T(random_square_is_uniform),
                T(samples_depend_only_on_their_counters),
                T(sample_stream_is_the_same_on_every_machine),
                T(pixel_sampler_gives_the_stateless_numbers));
    RUN_SUITE("sampling");
}
