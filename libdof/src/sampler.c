/* Counter-based samplers: every number is a hash of (seed, pixel, sample
 * index, dimension), so any pixel's samples can be computed in any order,
 * on any thread, with the same result everywhere. */
#include "dof.h"
#include "internal.h"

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

/* The hash of one (seed, pixel, index, dimension) counter. */
static uint64_t key(uint64_t seed, uint32_t x, uint32_t y, uint32_t index,
                    uint32_t dim)
{
    uint64_t h = dof_hash64(seed);
    h = dof_hash64(h ^ (((uint64_t)y << 32) | x));
    return dof_hash64(h ^ (((uint64_t)dim << 32) | index));
}

void dof_sample_random(uint64_t seed, uint32_t x, uint32_t y, uint32_t index,
                       uint32_t dim, double out[2])
{
    uint64_t h = key(seed, x, y, index, dim);
    out[0] = dof_u01(h);
    out[1] = dof_u01(dof_hash64(h));
}

uint32_t dof_permute(uint32_t i, uint32_t n, uint64_t k)
{
    /* Cycle-walking over a keyed bijection of [0, 2^b), 2^b >= n: the cycle
     * through i must come back below n, so the walk ends (in under two steps
     * on average) and restricts the bijection to [0, n). */
    uint32_t mask, k0 = (uint32_t)k, k1 = (uint32_t)(k >> 32) | 1u;
    unsigned b = 0, h;
    if (n <= 1)
        return 0;
    while (b < 32 && ((n - 1) >> b) != 0)
        b++;
    mask = b >= 32 ? 0xffffffffu : (1u << b) - 1u;
    h = (b + 1) / 2;   /* shifts relative to the width mix high bits down */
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

void dof_sample_jittered(uint64_t seed, uint32_t x, uint32_t y, uint32_t index,
                         uint32_t k, uint32_t dim, double out[2])
{
    uint32_t n, set, j, s;
    double j2[2];
    if (k == 0)
        k = 1;
    if (k > 65535)
        k = 65535;   /* k*k must fit in 32 bits */
    n = k * k;
    set = index / n;
    j = index % n;
    /* The permutation key depends on the set, so the strata of each group of
     * k*k samples are visited in a fresh order; the dimension bit in the key
     * keeps pixel and lens strata independent. */
    s = dof_permute(j, n, key(seed, x, y, set, dim ^ 0x80000000u));
    dof_sample_random(seed, x, y, index, dim, j2);
    out[0] = ((double)(s % k) + j2[0]) / k;
    out[1] = ((double)(s / k) + j2[1]) / k;
    /* (k-1) + (1 - 2^-53) can round up to k. */
    if (out[0] >= 1)
        out[0] = DOF_ONE_MINUS_ULP;
    if (out[1] >= 1)
        out[1] = DOF_ONE_MINUS_ULP;
}
