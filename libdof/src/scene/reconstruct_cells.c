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
                                           int32_t *cid, float *fx, float *fy, const int offsets)
{
    const float *restrict px = spx, *restrict py = spx + nmax, *restrict lx = spx + 2 * nmax,
                          *restrict ly = spx + 3 * nmax, *restrict sc = spx + 4 * nmax;
    int32_t *restrict out = cid;
    float *restrict ox = fx, *restrict oy = fy;
    size_t i;
    for (i = 0; i < n; i++) {
        double c = sc[i];
        /* the sample's image position seen from lens point lv, in cells */
        double qx = ((double)px[i] + ((double)lx[i] - lv0) * c) * cells - cx0;
        double qy = ((double)py[i] + (lv1 - (double)ly[i]) * c) * cells - cy0;
        int in = (qx >= 0) & (qx < cw) & (qy >= 0) & (qy < ch);
        int32_t xi = (int32_t)(in ? qx : 0.0), yi = (int32_t)(in ? qy : 0.0);
        out[i] = in ? yi * cwn + xi : dump;
        if (offsets) {
            /* where in the cell it landed, from the cell's centre */
            ox[i] = in ? (float)(qx - xi - 0.5) : 0.0f;
            oy[i] = in ? (float)(qy - yi - 0.5) : 0.0f;
        }
    }
}

/* The loop compiled for the baseline instruction set and, where the
 * camera's rays are (camera_internal.h), for AVX2 too, picked at run time.
 * Neither contracts a*b+c into a fused multiply-add (ISO C mode; AVX2 does
 * not include FMA) and conversions are correctly rounded in both, so the
 * two give the same cells. */
static void splat_cells_generic(size_t n, size_t nmax, const float *spx, double lv0, double lv1,
                                int cells, double cx0, double cy0, double cw, double ch,
                                int32_t cwn, int32_t dump, int32_t *cid, float *fx, float *fy)
{
    if (fx)
        splat_cells_loop(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid, fx, fy, 1);
    else
        splat_cells_loop(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid, NULL, NULL, 0);
}

#if DOF__AVX2_DISPATCH
__attribute__((target("avx2")))
static void splat_cells_avx2(size_t n, size_t nmax, const float *spx, double lv0, double lv1,
                             int cells, double cx0, double cy0, double cw, double ch, int32_t cwn,
                             int32_t dump, int32_t *cid, float *fx, float *fy)
{
    if (fx)
        splat_cells_loop(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid, fx, fy, 1);
    else
        splat_cells_loop(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid, NULL, NULL, 0);
}
#endif

void dof__recon_splat_cells(size_t n, size_t nmax, const float *spx, double lv0, double lv1,
                            int cells, double cx0, double cy0, double cw, double ch, int32_t cwn,
                            int32_t dump, int32_t *cid, float *fx, float *fy)
{
#if DOF__AVX2_DISPATCH
    if (dof__cpu_has_avx2()) {
        splat_cells_avx2(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid, fx, fy);
        return;
    }
#endif
    splat_cells_generic(n, nmax, spx, lv0, lv1, cells, cx0, cy0, cw, ch, cwn, dump, cid, fx, fy);
}
