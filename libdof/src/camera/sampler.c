/* Counter-based samplers: every number is a hash of (seed, pixel, sample
 * index, dimension), so any pixel's samples can be computed in any order,
 * on any thread, with the same result everywhere. */
#include "dof.h"
#include "camera_internal.h"

uint64_t dof_hash64(uint64_t x)
{
    /* The SplitMix64 output function (Steele, Lea and Flood, "Fast
     * splittable pseudorandom number generators", 2014): each step is a
     * bijection of 64-bit words, so distinct counters never collide. */
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

double dof_u01(uint64_t h)
{
    return (double)(h >> 11) * 0x1.0p-53;
}

/* SplitMix64's mixer, inlined in the hot paths below. */
static inline uint64_t mix(uint64_t x)
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

/* One pixel's key: the seed and the pixel, hashed once per pixel. */
static inline uint64_t pixel_key(uint64_t seed, uint32_t x, uint32_t y)
{
    return mix(mix(seed) ^ (((uint64_t)y << 32) | x));
}

/* Two uniform numbers in [0,1), 32 bits each, from one sample's hash of
 * (pixel key, index, dimension): plenty for positions inside a pixel or a
 * stratum, and one hash per sample pair. */
static inline void uniform_pair(uint64_t pk, uint32_t index, uint32_t dim, double out[2])
{
    uint64_t h = mix(pk ^ (((uint64_t)dim << 32) | index));
    out[0] = (double)(h >> 32) * 0x1.0p-32;
    out[1] = (double)(h & 0xffffffffu) * 0x1.0p-32;
}

/* The key of the permutation that orders the strata of set `set` of
 * dimension `dim`; the flipped top bit of the dimension keeps it apart from
 * the jitter's hash, and the dimension itself keeps pixel and lens strata
 * independent. */
static inline uint64_t strata_key(uint64_t pk, uint32_t dim, uint32_t set)
{
    return mix(pk ^ (((uint64_t)(dim ^ 0x80000000u) << 32) | set));
}

void dof_pixel_sampler_init(dof_pixel_sampler *ps, uint64_t seed, uint32_t x, uint32_t y)
{
    ps->key = pixel_key(seed, x, y);
    ps->strata_key[0] = strata_key(ps->key, 0, 0);
    ps->strata_key[1] = strata_key(ps->key, 1, 0);
}

void dof_pixel_random(const dof_pixel_sampler *ps, uint32_t index, uint32_t dim,
                      double out[2])
{
    uniform_pair(ps->key, index, dim, out);
}

void dof_sample_random(uint64_t seed, uint32_t x, uint32_t y, uint32_t index,
                       uint32_t dim, double out[2])
{
    uniform_pair(pixel_key(seed, x, y), index, dim, out);
}

/* Bit length of a power of two minus one, by a de Bruijn multiplication. */
static unsigned bit_length(uint32_t mask)
{
    static const unsigned char pos[32] = {
        0, 1, 28, 2, 29, 14, 24, 3, 30, 22, 20, 15, 25, 17, 4, 8,
        31, 27, 13, 23, 21, 19, 16, 7, 26, 12, 18, 6, 11, 5, 10, 9};
    /* mask = 2^b - 1; mask + 1 = 2^b (0 for b = 32) */
    uint32_t p = mask + 1u;
    return p ? pos[(uint32_t)(p * 0x077CB531u) >> 27] : 32u;
}

static inline uint32_t permute(uint32_t i, uint32_t n, uint64_t k)
{
    /* Cycle-walking over a keyed bijection of [0, 2^b), 2^b >= n: the cycle
     * through i must come back below n, so the walk ends (in under two steps
     * on average) and restricts the bijection to [0, n). */
    uint32_t mask, k0 = (uint32_t)k, k1 = (uint32_t)(k >> 32) | 1u;
    unsigned h;
    if (n <= 1)
        return 0;
    mask = n - 1;
    mask |= mask >> 1;
    mask |= mask >> 2;
    mask |= mask >> 4;
    mask |= mask >> 8;
    mask |= mask >> 16;
    h = (bit_length(mask) + 1) / 2;   /* shifts relative to the width mix high bits down */
    do {
        /* xor with a constant, multiplication by an odd number and
         * x ^= x >> h are each invertible modulo 2^b. */
        i ^= k0 & mask;
        i = (i * 0x9e3779b1u) & mask;
        i ^= i >> h;
        i = (i * k1) & mask;
        i ^= i >> h;
        i ^= (k0 >> 16) & mask;
        i = (i * 0x85ebca6bu) & mask;
        i ^= i >> h;
    } while (i >= n);
    return i;
}

/* One jittered sample, with the per-k constants precomputed (the render
 * loop's path; dof_pixel_jittered computes them per call and gives the same
 * numbers). */
uint32_t dof_permute(uint32_t i, uint32_t n, uint64_t k)
{
    return permute(i, n, k);
}

static inline void jittered_k(const dof_pixel_sampler *ps, uint32_t index, const dof__strata *S,
                              uint32_t dim, double out[2])
{
    uint32_t set, j, st, row, col;
    double j2[2];
    if (index < S->n) {
        set = 0;
        j = index;
    } else {
        set = index / S->n;
        j = index - set * S->n;
    }
    /* The permutation key depends on the set, so the strata of each group of
     * k*k samples are visited in a fresh order (the first set's keys of the
     * pixel and lens dimensions are kept in the sampler). */
    st = permute(j, S->n, set == 0 && dim < 2 ? ps->strata_key[dim]
                                              : strata_key(ps->key, dim, set));
    uniform_pair(ps->key, index, dim, j2);
    /* row = st / k by a multiplication, corrected to the exact quotient */
    row = (uint32_t)((double)st * S->inv);
    if (row * S->k > st)
        row--;
    else if ((row + 1) * S->k <= st)
        row++;
    col = st - row * S->k;
    out[0] = ((double)col + j2[0]) * S->inv;
    out[1] = ((double)row + j2[1]) * S->inv;
    /* (k-1) + (1 - 2^-32) can round up to k for large k */
    if (out[0] >= 1)
        out[0] = DOF_ONE_MINUS_ULP;
    if (out[1] >= 1)
        out[1] = DOF_ONE_MINUS_ULP;
}

/* Samples first .. first + count - 1 of the pixel and lens dimensions into
 * out[4 i .. 4 i + 3] = (pixel u, v, lens u, v): the render loop's path, one
 * loop the processor can overlap. */
void dof__pixel_jittered_batch(const dof_pixel_sampler *ps, uint32_t first, uint32_t count,
                               const dof__strata *S, double *out)
{
    uint32_t i;
    for (i = 0; i < count; i++) {
        jittered_k(ps, first + i, S, DOF_DIM_PIXEL, out + 4 * i);
        jittered_k(ps, first + i, S, DOF_DIM_LENS, out + 4 * i + 2);
    }
}

void dof__pixel_jittered_k(const dof_pixel_sampler *ps, uint32_t index, const dof__strata *S,
                           uint32_t dim, double out[2])
{
    jittered_k(ps, index, S, dim, out);
}

void dof__strata_init(dof__strata *S, uint32_t k)
{
    if (k == 0)
        k = 1;
    if (k > 65535)
        k = 65535;   /* k*k must fit in 32 bits */
    S->k = k;
    S->n = k * k;
    S->inv = 1.0 / k;
}

void dof_pixel_jittered(const dof_pixel_sampler *ps, uint32_t index, uint32_t k,
                        uint32_t dim, double out[2])
{
    dof__strata S;
    dof__strata_init(&S, k);
    dof__pixel_jittered_k(ps, index, &S, dim, out);
}

void dof_sample_jittered(uint64_t seed, uint32_t x, uint32_t y, uint32_t index,
                         uint32_t k, uint32_t dim, double out[2])
{
    dof_pixel_sampler ps;
    dof_pixel_sampler_init(&ps, seed, x, y);
    dof_pixel_jittered(&ps, index, k, dim, out);
}

/* Stratified for any n: the k x k grid where n = k * k (through the
 * jittered sampler, so the numbers are the same), else r = round(sqrt(n))
 * rows of equal-area cells, the first n mod r rows one cell longer
 * (docs/samplers.md). */
void dof_pixel_stratified(const dof_pixel_sampler *ps, uint32_t index,
                          uint32_t n, uint32_t dim, double out[2])
{
    uint32_t k, r, q, e, set, j, st, row, col, c, first;
    uint64_t key;
    double j2[2];
    if (n == 0)
        n = 1;
    k = (uint32_t)sqrt((double)n);
    while ((uint64_t)k * k > n)
        k--;
    while ((uint64_t)(k + 1) * (k + 1) <= n)
        k++;
    if ((uint64_t)k * k == n) {
        dof__strata S;
        dof__strata_init(&S, k);
        jittered_k(ps, index, &S, dim, out);
        return;
    }
    /* sqrt(n) >= k + 1/2 exactly when n > k^2 + k (n is an integer) */
    r = n - k * k > k ? k + 1 : k;
    q = n / r;
    e = n - q * r;
    set = index / n;
    j = index - set * n;
    key = set == 0 && dim < 2 ? ps->strata_key[dim] : strata_key(ps->key, dim, set);
    /* The keyed bijection alone favours some cells for a given index when n
     * is not a power of two (docs/samplers.md); a rotation by a uniform
     * offset from an independent hash of the key makes every index's cell
     * uniform, and so the pixel and lens cells of a sample independent. */
    st = permute(j, n, key) + (uint32_t)(((mix(key) >> 32) * n) >> 32);
    st = st >= n ? st - n : st;
    uniform_pair(ps->key, index, dim, j2);
    if (st < e * (q + 1)) {
        row = st / (q + 1);
        c = q + 1;
        first = row * c;
    } else {
        row = e + (st - e * (q + 1)) / q;
        c = q;
        first = e * (q + 1) + (row - e) * q;
    }
    col = st - first;
    /* row `row` spans [first, first + c) / n in y; its cells 1/c in x */
    out[0] = ((double)col + j2[0]) / (double)c;
    out[1] = ((double)first + (double)c * j2[1]) / (double)n;
    if (out[0] >= 1)
        out[0] = DOF_ONE_MINUS_ULP;
    if (out[1] >= 1)
        out[1] = DOF_ONE_MINUS_ULP;
}

void dof_sample_stratified(uint64_t seed, uint32_t x, uint32_t y,
                           uint32_t index, uint32_t n, uint32_t dim,
                           double out[2])
{
    dof_pixel_sampler ps;
    dof_pixel_sampler_init(&ps, seed, x, y);
    dof_pixel_stratified(&ps, index, n, dim, out);
}
