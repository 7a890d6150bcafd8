// Tests of povcompare's model of POV-Ray 3.7's focal-blur lens samples
// (povcompare/src/povray_blur.hpp).  Standalone: one line a check, then
// "povray-blur tests: N passed, M failed"; exit status 1 on any failure.
// Built by make (build/tests/test_povray_blur) with povray_blur.cpp,
// lens_kernel.cpp and kernel.cpp.
#include "../povcompare/src/lens_kernel.hpp"
#include "../povcompare/src/povray_blur.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>

#include "tally.hpp"

namespace {

const double kPi = 3.14159265358979323846;

// A libdof polygon lens (DOF_Blades, DOF_Rotation in radians) as povcompare
// images it on `side` of focus: the model its fit uses.
std::vector<cv::Point2d> polygon_kernel(int blades, double rotation_rad, int side)
{
    dof_lens lens{};
    lens.aperture = DOF_APERTURE_POLYGON;
    lens.blades = blades;
    lens.rotation = rotation_rad;
    return pc::imaged_kernel(lens, side).vertices;
}

double radius(const cv::Point2d& p) { return std::hypot(p.x, p.y); }
double cheb(const cv::Point2d& p) { return std::max(std::fabs(p.x), std::fabs(p.y)); }

const int kCounts[] = {1, 3, 4, 6, 7, 8, 18, 19, 20, 36, 37, 38, 64, 100, 256, 512};

void test_counts()
{
    bool ok = true;
    int bad = 0;
    for (int n : kCounts) {
        const bool this_ok = pc::povray_sample_grid(n).size() == std::size_t(n) &&
                             pc::povray_bokeh_grid(n).size() == std::size_t(n) &&
                             pc::povray_lens_samples(n, 1).size() == std::size_t(n) &&
                             pc::povray_lens_samples_square(n, 1).size() == std::size_t(n);
        if (!this_ok && !bad)
            bad = n;
        ok = ok && this_ok;
    }
    ok = ok && pc::povray_lens_samples(0, 1).empty() && pc::povray_lens_samples(-3, 1).empty() &&
         pc::povray_blur_ratio(0) == 0;
    report(ok, "sample_count_is_blur_samples", "n samples for n in 1..512 (first bad: %d); none for n <= 0", bad);
}

// TraceRayWithFocalBlur picks the grid by blur_samples max: 4 below 7, then
// the 7-, 19- and 37-point hexagons.
void test_grid_choice()
{
    const std::pair<int, int> cases[] = {{1, 4}, {6, 4}, {7, 7}, {18, 7}, {19, 19}, {36, 19}, {37, 37}, {1000, 37}};
    bool ok = true;
    for (auto c : cases)
        ok = ok && pc::povray_standard_grid_size(c.first) == c.second;
    report(ok, "fixed_grid_by_sample_count", "4 / 7 / 19 / 37 points from n = 1 / 7 / 19 / 37");
}

// The hexagons' geometry (POV-Ray units, lens radius 0.5): a centre, rings at
// spacing 0.5/sqrt(3)/k for the k-ring hexagon, outer radius 0.2887, 0.3849,
// 0.4330 -- i.e. 0.577, 0.770, 0.866 of the lens radius.
void test_hex_geometry()
{
    const int sizes[] = {7, 19, 37};
    const double outer[] = {1 / (2 * std::sqrt(3.0)), 2 / (3 * std::sqrt(3.0)), std::sqrt(3.0) / 4};
    bool ok = true;
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
        const std::vector<cv::Point2d> g = pc::povray_sample_grid(sizes[k]);
        double rmax = 0, mx = 0, my = 0;
        std::set<std::pair<long, long>> distinct;
        for (const cv::Point2d& p : g) {
            rmax = std::max(rmax, radius(p));
            mx += p.x;
            my += p.y;
            distinct.insert({std::lround(p.x * 1e5), std::lround(p.y * 1e5)});
        }
        worst = std::max(worst, std::fabs(rmax - outer[k]));
        ok = ok && std::fabs(rmax - outer[k]) < 2e-6 && distinct.size() == g.size() && std::fabs(mx) < 1e-9 &&
             std::fabs(my) < 1e-9;
    }
    report(ok, "hexagon_outer_radius", "outer rings at 0.2887 / 0.3849 / 0.4330 (worst |error| %.2g), centred, distinct",
           worst);
}

void test_max_jitter()
{
    const bool ok = std::fabs(pc::povray_max_jitter(7) - 0.144338) < 1e-9 &&
                    std::fabs(pc::povray_max_jitter(19) - 0.096225) < 1e-9 &&
                    std::fabs(pc::povray_max_jitter(37) - 0.0721688) < 1e-9 &&
                    std::fabs(pc::povray_max_jitter(64) - 0.0625) < 1e-12 &&
                    std::fabs(pc::povray_max_jitter(8) - 0.5 / std::sqrt(8.0)) < 1e-12 &&
                    std::fabs(pc::povray_max_jitter(7, true) - 0.5 / std::sqrt(7.0)) < 1e-12;
    report(ok, "max_jitter", "half the hex spacing at n = 7, 19, 37; 0.5/sqrt(n) otherwise and with a bokeh");
}

// The unjittered grids lie inside the lens (disk radius 0.5, square half-side
// 0.5); the Halton fill of n = 64 takes distinct cells of the 11 x 11 grid.
void test_grids_inside()
{
    double rmax = 0, cmax = 0;
    for (int n : kCounts) {
        for (const cv::Point2d& p : pc::povray_sample_grid(n))
            rmax = std::max(rmax, radius(p));
        for (const cv::Point2d& p : pc::povray_bokeh_grid(n))
            cmax = std::max(cmax, cheb(p));
    }
    report(rmax < 0.5 && cmax < 0.5, "grids_inside_aperture", "max |g| = %.4f < 0.5 (disk), max |g|_inf = %.4f < 0.5 (square)",
           rmax, cmax);

    const std::vector<cv::Point2d> g = pc::povray_sample_grid(64);
    std::set<std::pair<int, int>> cells;
    for (std::size_t i = 37; i < g.size(); ++i)
        cells.insert({int((g[i].x + 0.5) * 11), int((g[i].y + 0.5) * 11)});
    report(cells.size() == 27, "halton_fill_stratified", "n = 64: the 27 Halton points occupy %zu distinct cells of 11 x 11",
           cells.size());
}

// Jittered samples in lens radii: the grid times 2 plus a jitter of at most
// 2 J per axis.  They are NOT all inside the unit disk (POV-Ray's jitter
// pushes rim samples out); they are inside the disk for the 7-hexagon
// (0.577 + sqrt 2 * 0.289 = 0.985) and within 1 + 2 sqrt(2) J otherwise
// (sqrt(1/2) + 2 sqrt(2) J for n <= 4, the bare 2 x 2 grid).
void test_samples_bounds()
{
    bool ok = true;
    double worst_excess = -1, hex7_max = 0, sq_excess = -1;
    for (int n : kCounts) {
        const double J = pc::povray_max_jitter(n), Jb = pc::povray_max_jitter(n, true);
        for (unsigned seed = 0; seed < 200; ++seed) {
            for (const cv::Point2d& p : pc::povray_lens_samples(n, seed)) {
                const double bound = (n <= 4 ? std::sqrt(0.5) : 1.0) + 2 * std::sqrt(2.0) * J;
                worst_excess = std::max(worst_excess, radius(p) - bound);
                if (n == 7)
                    hex7_max = std::max(hex7_max, radius(p));
            }
            for (const cv::Point2d& p : pc::povray_lens_samples_square(n, seed))
                sq_excess = std::max(sq_excess, cheb(p) - (1 + 2 * Jb));
        }
    }
    ok = worst_excess <= 1e-12 && sq_excess <= 1e-12 && hex7_max < 1.0;
    report(ok, "samples_within_jitter_bound",
           "disk: |p| - (grid bound + 2 sqrt2 J) <= %.2g; n = 7 max |p| = %.4f < 1; square: |p|_inf - (1 + 2J) <= %.2g",
           worst_excess, hex7_max, sq_excess);
}

void test_samples_deterministic()
{
    const std::vector<cv::Point2d> a = pc::povray_lens_samples(64, 42), b = pc::povray_lens_samples(64, 42),
                              c = pc::povray_lens_samples(64, 43);
    bool same = true, differ = false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        same = same && a[i].x == b[i].x && a[i].y == b[i].y;
        differ = differ || a[i].x != c[i].x;
    }
    // The grid is shared: the mean of a sample over pixels is its grid point.
    const std::vector<cv::Point2d> g = pc::povray_sample_grid(64);
    double ex = 0, ey = 0;
    const int pixels = 4000;
    for (int s = 0; s < pixels; ++s) {
        const std::vector<cv::Point2d> v = pc::povray_lens_samples(64, unsigned(s));
        ex += v[40].x;
        ey += v[40].y;
    }
    const double err = std::hypot(ex / pixels - 2 * g[40].x, ey / pixels - 2 * g[40].y);
    report(same && differ && err < 0.01, "samples_per_pixel_jitter",
           "same seed same samples, new seed new jitter; sample 40 averages to its grid point (error %.4f)", err);
}

// The fit itself on known shapes: a uniform disk reads 1 with the disk model;
// a uniform square reads 1 with the square model and 1.173 with the disk
// model (docs/blur-estimator.md: +17..20 %).
void test_fit_on_uniform_shapes()
{
    std::vector<cv::Point2d> disk, square;
    const int m = 400;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            const cv::Point2d p{-1 + (i + 0.5) * 2.0 / m, -1 + (j + 0.5) * 2.0 / m};
            square.push_back(p);
            if (radius(p) <= 1)
                disk.push_back(p);
        }
    const double rd = pc::fit_samples_esf(disk, false, -5).R;
    const double rs = pc::fit_samples_esf(square, true, -5).R;
    const double rsd = pc::fit_samples_esf(square, false, -5).R;
    report(std::fabs(rd - 1) < 2e-3 && std::fabs(rs - 1) < 2e-3 && rsd > 1.16 && rsd < 1.19, "fit_reads_uniform_shapes",
           "disk %.4f, square %.4f, square with disk model %.4f", rd, rs, rsd);
}

// The analytic jitter average equals pooling many pixels' samples.
void test_monte_carlo_agrees()
{
    bool ok = true;
    char buf[256] = "";
    int len = 0;
    for (int n : {7, 64}) {
        std::vector<cv::Point2d> all, allsq;
        for (unsigned s = 0; s < 20000; ++s) {
            const std::vector<cv::Point2d> v = pc::povray_lens_samples(n, s), w = pc::povray_lens_samples_square(n, s);
            all.insert(all.end(), v.begin(), v.end());
            allsq.insert(allsq.end(), w.begin(), w.end());
        }
        const double mc = 0.5 * (pc::fit_samples_esf(all, false, -5).R + pc::fit_samples_esf(all, false, 85).R);
        const double mcs = 0.5 * (pc::fit_samples_esf(allsq, true, -5).R + pc::fit_samples_esf(allsq, true, 85).R);
        const double an = pc::povray_blur_ratio(n), ans = pc::povray_blur_ratio_square(n);
        ok = ok && std::fabs(mc / an - 1) < 3e-3 && std::fabs(mcs / ans - 1) < 3e-3;
        len += std::snprintf(buf + len, sizeof buf - len, "n=%d disk %.4f/%.4f square %.4f/%.4f; ", n, mc, an, mcs, ans);
    }
    report(ok, "monte_carlo_matches_analytic", "%s(MC/analytic, within 0.3 %%)", buf);
}

void test_ratio_approaches_one()
{
    const int ns[] = {7, 19, 37, 64, 256};
    double prev = 0, prevs = 0;
    bool ok = true;
    for (int n : ns) {
        const double r = pc::povray_blur_ratio(n), s = pc::povray_blur_ratio_square(n);
        ok = ok && r > prev && s > prevs;
        prev = r;
        prevs = s;
    }
    // Not monotone beyond: cells cut by the rim still get one sample each, so
    // large n overshoots slightly (1.015 at n = 512, measured too); it stays
    // within 2 %.
    double worst = 0;
    for (int n : {256, 512, 1024, 2048})
        worst = std::max({worst, std::fabs(pc::povray_blur_ratio(n) - 1), std::fabs(pc::povray_blur_ratio_square(n) - 1)});
    report(ok && worst < 0.02, "ratio_approaches_one", "rises over n = 7..256 (disk and square); |ratio - 1| <= %.4f for n >= 256",
           worst);
}

// Measured ratios.  POV-Ray 3.7.0.10 (Debian), 640x480, scenes/ladder-disk.pov
// and ladder-square.pov, `povcompare compare SCENE --only povray --spp N`:
// measured / predicted CoC of cards 01-04 (predicted radii 30, 16, 6.25 and
// 8 px), mean of the four.  The disk values at 7..256 are the project's
// finding (0.822, 0.887, 0.925, 0.968, 1.001; a re-run gave 0.8236, 0.8871,
// 0.9247, 0.9677, 1.0009); the rest were measured for this test.  The
// card-to-card spread is about 0.6 % for the disk at n = 7 and 0.3 % above,
// 1.5 % for the square below n = 37 and 0.2 % above; the tolerances follow it.
struct Measured {
    int n;
    double ratio, tol;
};

void test_measured(bool square, const Measured* m, std::size_t count)
{
    for (std::size_t i = 0; i < count; ++i) {
        const double r = square ? pc::povray_blur_ratio_square(m[i].n) : pc::povray_blur_ratio(m[i].n);
        const double rel = r / m[i].ratio - 1;
        char name[64];
        std::snprintf(name, sizeof name, "%s_ratio_n%d", square ? "square" : "disk", m[i].n);
        report(std::fabs(rel) <= m[i].tol, name, "model %.4f, measured %.4f (%+.2f %%, tolerance %.1f %%)", r, m[i].ratio,
               100 * rel, 100 * m[i].tol);
    }
}


// --- Bokeh pigments other than rgb 1 (FocalBlurData's rejection loop) -------

bool same_points(const std::vector<cv::Point2d>& a, const std::vector<cv::Point2d>& b)
{
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].x != b[i].x || a[i].y != b[i].y)
            return false;
    return true;
}

// rgb 1 (grey 1): u < 1 <= weight, so every candidate is kept and the
// general loop gives exactly the plain Halton list, with no leak.  A black
// pigment still ends: the weight tries / n^2 reaches 1 after n^2 tries.
void test_bokeh_rejection_limits()
{
    bool ok = true;
    for (int n : kCounts) {
        pc::BokehStats st;
        const std::vector<cv::Point2d> g = pc::povray_bokeh_grid(n, [](double, double) { return 1.0; }, &st);
        ok = ok && same_points(g, pc::povray_bokeh_grid(n)) && st.candidates == n && st.leaked == 0;
    }
    pc::BokehStats black;
    const int n = 16;
    const std::vector<cv::Point2d> b = pc::povray_bokeh_grid(n, [](double, double) { return 0.0; }, &black);
    ok = ok && b.size() == std::size_t(n) && black.leaked == n && black.candidates <= n * n + n;
    ok = ok && pc::povray_bokeh_grid(0, [](double, double) { return 1.0; }).empty() &&
         pc::povray_bokeh_grid_polygon(64, 2, 0).empty() && pc::povray_blur_ratio_polygon(64, 2, 0) == 0 &&
         pc::povray_blur_ratio_polygon(0, 5, 0) == 0;
    report(ok, "bokeh_rejection_limits",
           "grey 1 keeps every Halton point (= povray_bokeh_grid(n), n in 1..512); grey 0, n = 16: %d candidates "
           "(<= n^2 + n), all %d leaked",
           black.candidates, black.leaked);
}

// libdof.inc's prism: vertex k at rotation + 2 pi k / blades on the circle of
// radius 0.5 about (0.5, 0.5), counter-clockwise from +x in the pigment's x-y
// plane.  A triangle at 90 deg has a tip at pigment (0.5, 1) and its base at
// y = 0.25; a pentagon at 0 deg a tip at (1, 0.5) and a side at x = 0.5 -
// 0.5 cos 36 deg = 0.095; a pentagon's area is (5/2) 0.25 sin 72 deg = 0.5944.
void test_polygon_pigment()
{
    auto in = [](double x, double y, int blades, double rot) { return pc::povray_polygon_bokeh_inside(x, y, blades, rot); };
    bool ok = in(0.5, 0.5, 3, kPi / 2) && in(0.5, 0.97, 3, kPi / 2) && !in(0.5, 0.2, 3, kPi / 2) && in(0.5, 0.3, 3, kPi / 2) &&
              in(0.98, 0.5, 5, 0) && !in(0.08, 0.5, 5, 0) && in(0.11, 0.5, 5, 0) && !in(0.5, 0.5, 2, 0);
    int inside = 0;
    const int m = 1000;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
            inside += pc::povray_polygon_bokeh_inside((i + 0.5) / m, (j + 0.5) / m, 5, 0.3);
    const double area = double(inside) / (double(m) * m), want = 2.5 * 0.25 * std::sin(2 * kPi / 5);
    ok = ok && std::fabs(area - want) < 2e-3;
    report(ok, "polygon_pigment_geometry", "triangle at 90 deg: tip at +y; pentagon area %.4f (exact %.4f)", area, want);
}

// The polygon lists: n samples, a subsequence of the Halton candidates, all
// inside the polygon but the leaked ones.  The leaks are POV-Ray's: with its
// MT19937 sequence candidate 30, pigment (31/32, 37/81) = lens (0.469, -0.043),
// just outside the pentagon, gets u = 0.0048 < 30/64^2 and is kept at
// n = 64 for 5 blades at 0..45 deg (measured: the bright sphere's image has a
// spot there, and ignoring the leak would move the ratios by 0.5-0.9 %);
// none of 256 leak for 5 blades; the hexagon at 0 deg holds candidate 30 and
// has no leak at n = 64; a 90-deg triangle at n = 64 has 4.
void test_polygon_grid()
{
    struct Case {
        int n, blades;
        double rot_deg;
        int leaks;
    };
    const Case cases[] = {{64, 5, 0, 1}, {64, 5, 10, 1}, {64, 5, 18, 1}, {64, 5, 36, 1}, {64, 6, 0, 0},
                          {64, 3, 90, 4}, {256, 5, 0, 0}, {256, 5, 18, 0}, {7, 5, 0, -1},  {37, 8, 11, -1}};
    bool ok = true;
    char buf[256] = "";
    int len = 0;
    for (const Case& c : cases) {
        const double rot = c.rot_deg * kPi / 180;
        pc::BokehStats st;
        const std::vector<cv::Point2d> g = pc::povray_bokeh_grid_polygon(c.n, c.blades, rot, &st);
        const std::vector<cv::Point2d> h = pc::povray_bokeh_grid(st.candidates);
        int outside = 0;
        std::size_t k = 0;
        for (const cv::Point2d& p : g) {
            outside += !pc::povray_polygon_bokeh_inside(p.x + 0.5, p.y + 0.5, c.blades, rot);
            while (k < h.size() && (h[k].x != p.x || h[k].y != p.y))
                ++k;
            ok = ok && k < h.size();
            ++k;
        }
        ok = ok && g.size() == std::size_t(c.n) && outside == st.leaked && (c.leaks < 0 || st.leaked == c.leaks) &&
             pc::povray_lens_samples_polygon(c.n, c.blades, rot, 3).size() == std::size_t(c.n);
        if (c.n == 64 && c.blades == 5 && c.rot_deg == 18) {
            bool found = false;
            for (const cv::Point2d& p : g)
                found = found || (std::fabs(p.x - (31.0 / 32 - 0.5)) < 1e-12 && std::fabs(p.y - (37.0 / 81 - 0.5)) < 1e-12);
            ok = ok && found;
        }
        if (c.leaks >= 0)
            len += std::snprintf(buf + len, sizeof buf - len, "%d/%d/%g: %d; ", c.n, c.blades, c.rot_deg, st.leaked);
    }
    report(ok, "polygon_grid_and_leaks", "n samples, Halton subsequence, outside = leaked (n/blades/deg: leaks %s)", buf);
}

// The polygon ESF model: a dense uniform polygon fitted with its own shape
// reads 1 at every edge normal; for a square it is the trapezoid model.
void test_polygon_fit_uniform()
{
    const std::vector<cv::Point2d> k5 = polygon_kernel(5, 0.3, 1);
    std::vector<cv::Point2d> pent, square;
    const int m = 200;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            const double x = (i + 0.5) / m, y = (j + 0.5) / m;
            square.push_back({2 * x - 1, 2 * y - 1});
            // libdof's far-side kernel is the lens mirrored in y
            if (pc::povray_polygon_bokeh_inside(x, y, 5, 0.3))
                pent.push_back({2 * x - 1, -(2 * y - 1)});
        }
    double worst = 0;
    for (int e = 0; e < 4; ++e)
        worst = std::max(worst, std::fabs(pc::fit_pattern_esf_kernel(pent, 0, k5, -5 + 90 * e).R - 1));
    const std::vector<cv::Point2d> ksq = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
    std::vector<cv::Point2d> g = pc::povray_bokeh_grid(64);
    for (cv::Point2d& p : g)
        p = {2 * p.x, 2 * p.y};
    const double J = 2 * pc::povray_max_jitter(64, true);
    const double rp = pc::fit_pattern_esf_kernel(g, J, ksq, -5).R, rt = pc::fit_pattern_esf(g, J, true, -5).R;
    const double rsq = pc::fit_pattern_esf_kernel(square, 0, ksq, 85).R;
    report(worst < 2e-3 && std::fabs(rp - rt) < 1e-4 && std::fabs(rsq - 1) < 2e-3, "polygon_esf_model",
           "uniform pentagon reads 1 (worst |R - 1| %.4f); square: polygon model %.5f = trapezoid model %.5f; uniform "
           "square %.4f",
           worst, rp, rt, rsq);
}

// libdof's kernel (the model povcompare fits): (cos a, -sin a) behind focus,
// turned by 180 deg in front.  In front of focus POV-Ray's samples turn too;
// that only swaps each edge normal n for -n, and the fit reads the same R
// along n and -n even for an odd polygon, so the ratio has no side.
void test_polygon_sides()
{
    const std::vector<cv::Point2d> f = polygon_kernel(3, kPi / 2, 1), n = polygon_kernel(3, kPi / 2, -1);
    bool ok = f.size() == 3 && n.size() == 3 && std::fabs(f[0].x) < 1e-12 && std::fabs(f[0].y + 1) < 1e-12 &&
              std::fabs(n[0].y - 1) < 1e-12;
    std::vector<cv::Point2d> far = pc::povray_bokeh_grid_polygon(64, 3, kPi / 2), near;
    for (cv::Point2d& p : far) {
        p = {2 * p.x, 2 * p.y};
        near.push_back({-p.x, -p.y});
    }
    const double J = 2 * pc::povray_max_jitter(64, true);
    double worst = 0, spread = 0;
    for (int e = 0; e < 4; ++e) {
        const double rf = pc::fit_pattern_esf_kernel(far, J, f, -5 + 90 * e).R;
        const double rn = pc::fit_pattern_esf_kernel(near, J, n, -5 + 90 * e).R;
        const double ro = pc::fit_pattern_esf_kernel(far, J, f, 175 + 90 * e).R;
        worst = std::max({worst, std::fabs(rf - rn), std::fabs(rf - ro)});
        spread = std::max(spread, std::fabs(rf - pc::fit_pattern_esf_kernel(far, J, f, -5).R));
    }
    ok = ok && worst < 1e-6 && spread > 0.01;
    report(ok, "polygon_side_and_opposite_edges",
           "triangle at 90 deg: model tip up behind focus, down in front; far = near = opposite edge (worst %.1e) though the "
           "two edge directions differ by %.3f",
           worst, spread);
}

// Measured, POV-Ray 3.7.0.10 (Debian), 640x480, for this model:
// `povcompare compare scenes/ladder-polygon.pov --only povray --no-variants
// --declare DOF_Blades=B --declare DOF_Rotation=DEG --spp N`, measured /
// predicted CoC, mean of cards 01-04 (radii 30, 16, 8 px in front of focus,
// 6.25 px behind).  The card-to-card spread is 0.2-0.7 % (1.0 % at N = 37,
// 0.8-1.4 % for the triangle); card 01 alone read 0.989, 1.024, 1.024 and
// 1.013 for 5 blades at 0, 10, 18 and 36 deg.  The model stays within
// 0.30 % of every mean; taking the leak in expectation instead of through
// POV-Ray's random sequence misses by up to 1.8 % (triangle) and 0.7 %
// (hexagon at 0 deg).
struct MeasuredPolygon {
    int n, blades;
    double rot_deg, ratio, tol;
};

void test_polygon_measured()
{
    const MeasuredPolygon m[] = {
        {64, 5, 0, 0.9898, 0.005},  {64, 5, 10, 1.0266, 0.005}, {64, 5, 18, 1.0251, 0.005}, {64, 5, 36, 1.0161, 0.005},
        {64, 5, 25, 0.9995, 0.005}, {64, 5, 45, 1.0281, 0.005}, {64, 6, 0, 1.0085, 0.005},  {64, 6, 15, 0.9980, 0.005},
        {64, 6, 30, 0.9953, 0.005}, {64, 4, 20, 1.0679, 0.005}, {64, 8, 11, 1.0161, 0.005}, {64, 3, 0, 1.0627, 0.01},
        {64, 3, 90, 1.0463, 0.01},  {37, 5, 18, 1.0374, 0.005}, {100, 5, 18, 0.9960, 0.005}, {256, 5, 0, 1.0042, 0.005},
        {256, 5, 10, 1.0093, 0.005}, {256, 5, 18, 0.9943, 0.005}, {256, 6, 15, 1.0033, 0.005}};
    for (const MeasuredPolygon& c : m) {
        const double r = pc::povray_blur_ratio_polygon(c.n, c.blades, c.rot_deg * kPi / 180);
        const double rel = r / c.ratio - 1;
        char name[64];
        std::snprintf(name, sizeof name, "polygon_ratio_n%d_b%d_r%g", c.n, c.blades, c.rot_deg);
        report(std::fabs(rel) <= c.tol, name, "model %.4f, measured %.4f (%+.2f %%, tolerance %.1f %%)", r, c.ratio, 100 * rel,
               100 * c.tol);
    }
}
}  // namespace

int main()
{
    test_counts();
    test_grid_choice();
    test_hex_geometry();
    test_max_jitter();
    test_grids_inside();
    test_samples_bounds();
    test_samples_deterministic();
    test_fit_on_uniform_shapes();
    test_monte_carlo_agrees();
    test_ratio_approaches_one();

    const Measured disk[] = {{7, 0.822, 0.005},   {19, 0.887, 0.005},  {37, 0.925, 0.005}, {64, 0.968, 0.005},
                             {256, 1.001, 0.005}, {4, 1.1779, 0.006},  {8, 0.8674, 0.005}, {12, 0.9695, 0.006},
                             {100, 1.0032, 0.005}, {512, 1.0153, 0.005}};
    const Measured square[] = {{4, 0.8636, 0.015},  {7, 0.8722, 0.015},   {8, 0.9642, 0.015},  {12, 0.9549, 0.015},
                               {19, 0.9617, 0.015}, {37, 0.9813, 0.005},  {64, 0.9977, 0.005}, {100, 0.9960, 0.005},
                               {256, 0.9991, 0.005}, {512, 0.9996, 0.005}};
    test_measured(false, disk, sizeof disk / sizeof disk[0]);
    test_measured(true, square, sizeof square / sizeof square[0]);

    test_bokeh_rejection_limits();
    test_polygon_pigment();
    test_polygon_grid();
    test_polygon_fit_uniform();
    test_polygon_sides();
    test_polygon_measured();

    std::printf("povray-blur tests: %d passed, %d failed\n", g_passed, g_failed);
    return g_failed ? 1 : 0;
}
