/* Each sample's cell in a view, in vector registers: the branch-free
 * loop built for the baseline instruction set and for AVX2, picked at run
 * time (docs/reconstruction.md, "Costs"). */
#include "reconstruct_internal.h"

/* The cell of each of the n samples of the splat list (arrays px, py, lx,
 * ly, c at strides of nmax floats in spx) seen from lens point (lv0, lv1),
 * into cid: the cell of a grid cw cells wide and ch high whose corner is at
 * image position (cx0, cy0) cells, or dump where it lands outside.  Without
 * branches, so that it runs in vector registers; inlined into both builds
 * below, each in its own instruction set. */
static ALWAYS_INLINE void splat_cells_loop(size_t n, size_t nmax, const float *spx, double lv0,
                                           double lv1, int cells, double cx0, double cy0,
                                           double cw, double ch, int32_t cwn, int32_t dump,
                                           int32_t *cid)
{
    const float *restrict px = spx, *restrict py = spx + nmax, *restrict lx = spx + 2 * nmax,
                          *restrict ly = spx + 3 * nmax, *restrict sc = spx + 4 * nmax;
    int32_t *restrict out = cid;
    size_t i;
    for (i = 0; i < n; i++) {
        double c = sc[i];
        /* the sample's image position seen from lens point lv, in cells */
        double qx = ((double)px[i] + ((double)lx[i] - lv0) * c) * cells - cx0;
        double qy = ((double)py[i] + (lv1 - (double)ly[i]) * c) * cells - cy0;
        int in = (qx >= 0) & (qx < cw) & (qy >= 0) & (qy < ch);
        int32_t xi = (int32_t)(in ? qx : 0.0), yi = (int32_t)(in ? qy : 0.0);
        out[i] = in ? yi * cwn + xi : dump;
    }
}

/* First order: where in its cell each of the n samples landed, from the
 * cell's centre, in cells, into fo (x) and fo + SPLAT_CHUNK (y): the
 * position splat_cells_loop finds, in single precision (eight samples to
 * an AVX2 register; good to 1e-4 cell on a grid of 2000 cells, and a
 * sample within that of a cell's edge, one in some thousands, may take
 * the offset of the cell beside: a correction's noise, no bias).  Outside
 * [0, 2^24) cells (the ring of cells left of or above the image, and
 * outside the grid: never a pixel's own cell) a product with the
 * mask makes the position 0 rather than convert what cannot be converted:
 * a product, not a choice, and one output array, so that GCC keeps the
 * loop in vector registers (with a choice, or two arrays, it did not). */
static ALWAYS_INLINE void splat_offsets_loop(size_t n, size_t nmax, const float *spx, double lv0,
                                             double lv1, int cells, float *fo)
{
    const float *restrict px = spx, *restrict py = spx + nmax, *restrict lx = spx + 2 * nmax,
                          *restrict ly = spx + 3 * nmax, *restrict sc = spx + 4 * nmax;
    float *restrict o = fo;
    const float l0 = (float)lv0, l1 = (float)lv1, fc = (float)cells;
    size_t i;
    for (i = 0; i < n; i++) {
        /* in cells of the whole image, not of the band's grid (whose
         * corner, an integer, leaves the part past a cell's corner as it
         * is): the grid's origin would enter the roundings, and the band
         * must change no bit */
        float qx = (px[i] + (lx[i] - l0) * sc[i]) * fc;
        float qy = (py[i] + (l1 - ly[i]) * sc[i]) * fc;
        float mx = qx * (float)((qx >= 0.0f) & (qx < 16777216.0f));
        float my = qy * (float)((qy >= 0.0f) & (qy < 16777216.0f));
        o[i] = mx - (float)(int32_t)mx - 0.5f;
        o[i + SPLAT_CHUNK] = my - (float)(int32_t)my - 0.5f;
    }
}

/* The loop compiled for the baseline instruction set and, where the
 * camera's rays are (camera_internal.h), for AVX2 too, picked at run time.
 * Neither contracts a*b+c into a fused multiply-add (ISO C mode; AVX2 does
 * not include FMA) and conversions are correctly rounded in both, so the
 * two give the same cells. */
static void splat_cells_generic(size_t n, size_t nmax, const float *spx, double lv0, double lv1,
                                int cells, double cx0, double cy0, double cw, double ch,
                                int32_t cwn, int32_t dump, int32_t *cid, float *fo)
{
    splat_cells_loop(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid);
    if (fo)
        splat_offsets_loop(n, nmax, spx, lv0, lv1, cells, fo);
}

#if DOF__AVX2_DISPATCH
__attribute__((target("avx2")))
static void splat_cells_avx2(size_t n, size_t nmax, const float *spx, double lv0, double lv1,
                             int cells, double cx0, double cy0, double cw, double ch, int32_t cwn,
                             int32_t dump, int32_t *cid, float *fo)
{
    splat_cells_loop(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid);
    if (fo)
        splat_offsets_loop(n, nmax, spx, lv0, lv1, cells, fo);
}
#endif

void dof__recon_splat_cells(size_t n, size_t nmax, const float *spx, double lv0, double lv1,
                            int cells, double cx0, double cy0, double cw, double ch, int32_t cwn,
                            int32_t dump, int32_t *cid, float *fo)
{
#if DOF__AVX2_DISPATCH
    if (dof__cpu_has_avx2()) {
        splat_cells_avx2(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid, fo);
        return;
    }
#endif
    splat_cells_generic(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid, fo);
}
