// POV-Ray 3.7 focal-blur lens samples and the blur ratio they cause.
// Sources (POV-Ray/povray, 3.7 tree): backend/render/tracepixel.cpp
// (FocalBlurData::FocalBlurData, TraceRayWithFocalBlur, JitterCameraRay),
// backend/support/randomsequences.cpp (HaltonGenerator, HaltonOnDiscGenerator,
// Halton2dGenerator, GetRandomDoubleGenerator), backend/support/jitter.h
// (Jitter2d).  The tables below
// are POV-Ray's values, written here as the geometry they encode.
#include "povray_blur.hpp"

#include "lens_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace pc {

namespace {

constexpr double kPi = 3.14159265358979323846;

// --- Fixed grids (POV-Ray units: the lens is the disk of radius 0.5) --------

// Grid1: the 2x2 square grid at (+-1/4, +-1/4), in POV-Ray's order.
std::vector<cv::Point2d> square_grid4()
{
    return {{-0.25, 0.25}, {0.25, 0.25}, {-0.25, -0.25}, {0.25, -0.25}};
}

// POV-Ray writes its hexagons with six decimals; these are those numbers.
// HexGrid2: centre and one ring of 6 at radius 1/(2 sqrt 3) = 0.288675,
// spacing 0.288675, two points on the x axis.
std::vector<cv::Point2d> hex_grid7()
{
    const double a = 0.288675, h = 0.144338, v = 0.25;
    return {{-a, 0}, {0, 0}, {a, 0}, {-h, v}, {-h, -v}, {h, v}, {h, -v}};
}

// HexGrid3: the hexagonal lattice of spacing 0.19245 (= 1/(3 sqrt 3)) out to
// its second ring (outer radius 0.3849), in POV-Ray's batch order 7, 6, 6.
std::vector<cv::Point2d> hex_grid19()
{
    const double a = 0.192450, b = 0.333333, c = 0.384900, d = 0.288675, e = 0.166667,
                 f = 0.096225;
    return {{-a, b}, {-a, -b}, {a, b}, {a, -b}, {c, 0}, {-c, 0}, {0, 0},
            {0, b},  {0, -b},  {-d, e}, {-d, -e}, {d, e}, {d, -e},
            {-f, e}, {-f, -e}, {f, e},  {f, -e},  {-a, 0}, {a, 0}};
}

// HexGrid4: the lattice of spacing 0.144338 (= 1/(4 sqrt 3)) out to its
// third ring (outer radius 0.433013), in POV-Ray's batch order
// 7, 6, 6, 4, 4, 4, 4, 2.
std::vector<cv::Point2d> hex_grid37()
{
    const double a = 0.216506, b = 0.375, c = 0.433013, d = 0.144338, e = 0.25, f = 0.288675,
                 g = 0.072169, h = 0.125, k = 0.360844;
    return {{0, 0},    {-a, b},  {a, -b},  {-a, -b}, {a, b},   {-c, 0},  {c, 0},
            {-d, e},   {d, -e},  {-d, -e}, {d, e},   {-f, 0},  {f, 0},
            {-g, h},   {g, -h},  {-g, -h}, {g, h},   {-d, 0},  {d, 0},
            {-k, h},   {-k, -h}, {k, h},   {k, -h},
            {-f, e},   {-f, -e}, {f, e},   {f, -e},
            {-g, b},   {-g, -b}, {g, b},   {g, -b},
            {-a, h},   {-a, -h}, {a, h},   {a, -h},
            {0, e},    {0, -e}};
}

// Radical inverse of i in `base` (POV-Ray's HaltonGenerator evaluates it at
// i = index + 1, so the sequence starts at 1/base).
double radical_inverse(std::uint64_t i, unsigned base)
{
    double h = 0, q = 1.0 / base;
    while (i > 0) {
        h += double(i % base) * q;
        i /= base;
        q /= base;
    }
    return h;
}

// HaltonOnDiscGenerator(bases 2, 3, radius 0.5), element `index`:
// r^2 = 0.25 h2, theta = 2 pi h3.
cv::Point2d halton_disc(std::uint64_t index)
{
    const double r = std::sqrt(0.25 * radical_inverse(index + 1, 2));
    const double t = 2 * kPi * radical_inverse(index + 1, 3);
    return {r * std::cos(t), r * std::sin(t)};
}

// Halton2dGenerator(bases 2, 3) on [-0.5, 0.5]^2, element `index`.
cv::Point2d halton_square(std::uint64_t index)
{
    return {-0.5 + radical_inverse(index + 1, 2), -0.5 + radical_inverse(index + 1, 3)};
}

// Deterministic uniform numbers for the jitter emulation (splitmix64).
struct Rng {
    std::uint64_t s;
    explicit Rng(std::uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
    double uniform()  // [0, 1)
    {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        return double(z >> 11) * (1.0 / 9007199254740992.0);
    }
};

// --- Edge-spread functions ------------------------------------------------

// CDF of U(-a, a) + U(-b, b), a, b >= 0: the ESF of a uniform axis-aligned
// rectangle of half-sides a/|nx|, b/|ny| along n (the square's ESF of
// docs/blur-estimator.md with w1 = 2a, w2 = 2b).
double trapezoid_cdf(double s, double a, double b)
{
    if (a < b)
        std::swap(a, b);
    const double p = a + b, q = a - b;
    if (s <= -p)
        return 0;
    if (s >= p)
        return 1;
    if (b < 1e-12 * a || b <= 0) {
        if (a <= 0)
            return s < 0 ? 0 : 1;
        return 0.5 + s / (2 * a);
    }
    if (s < -q)
        return (s + p) * (s + p) / (8 * a * b);
    if (s > q)
        return 1 - (p - s) * (p - s) / (8 * a * b);
    return 0.5 + s / (2 * a);
}

// Disk ESF at unit radius.
double disk_esf(double u)
{
    u = std::clamp(u, -1.0, 1.0);
    return 0.5 + (u * std::sqrt(1 - u * u) + std::asin(u)) / kPi;
}

// ESF of a uniform convex polygon (vertices at unit size) along the unit
// normal n: the fraction of its area with p.n <= u.  The chord length across
// n is linear between consecutive vertex projections, so the ESF is
// piecewise quadratic; it is tabulated at the breakpoints and evaluated
// exactly in between.
class PolygonEsf {
public:
    PolygonEsf(const std::vector<cv::Point2d>& v, double nx, double ny)
    {
        const std::size_t m = v.size();
        std::vector<double> proj(m), tang(m);
        for (std::size_t i = 0; i < m; ++i) {
            proj[i] = v[i].x * nx + v[i].y * ny;
            tang[i] = -v[i].x * ny + v[i].y * nx;
        }
        std::vector<double> lev(proj);
        std::sort(lev.begin(), lev.end());
        for (double x : lev)
            if (h_.empty() || x - h_.back() > 1e-12)
                h_.push_back(x);
        // Chord length at t strictly inside (h_0, h_K): the two edges crossing
        // the line p.n = t.
        auto chord = [&](double t) {
            double c[2] = {0, 0};
            int found = 0;
            for (std::size_t i = 0; i < m && found < 2; ++i) {
                const std::size_t j = (i + 1) % m;
                if ((proj[i] - t) * (proj[j] - t) >= 0)
                    continue;
                c[found++] = tang[i] + (t - proj[i]) / (proj[j] - proj[i]) * (tang[j] - tang[i]);
            }
            return found == 2 ? std::fabs(c[0] - c[1]) : 0.0;
        };
        const std::size_t K = h_.size() > 1 ? h_.size() - 1 : 0;
        cl_.assign(K, 0);
        cr_.assign(K, 0);
        E_.assign(K + 1, 0);
        for (std::size_t k = 0; k < K; ++k) {
            const double d = h_[k + 1] - h_[k];
            const double c1 = chord(h_[k] + d / 3), c2 = chord(h_[k] + 2 * d / 3);
            cl_[k] = 2 * c1 - c2;
            cr_[k] = 2 * c2 - c1;
            E_[k + 1] = E_[k] + 0.5 * (cl_[k] + cr_[k]) * d;
        }
        const double total = K ? E_[K] : 0;
        if (total > 0)
            for (std::size_t k = 0; k <= K; ++k) {
                E_[k] /= total;
                if (k < K) {
                    cl_[k] /= total;
                    cr_[k] /= total;
                }
            }
    }

    double operator()(double u) const
    {
        if (h_.size() < 2 || u <= h_.front())
            return 0;
        if (u >= h_.back())
            return 1;
        const std::size_t k = std::size_t(std::upper_bound(h_.begin(), h_.end(), u) - h_.begin()) - 1;
        const double d = h_[k + 1] - h_[k], x = u - h_[k];
        return E_[k] + cl_[k] * x + (cr_[k] - cl_[k]) * x * x / (2 * d);
    }

private:
    std::vector<double> h_, cl_, cr_, E_;
};

struct Resolved {
    double angle;  // rad
    double band;
    int points;
    double pixel;
};

Resolved resolve(const BlurFitOptions& o, double angle_deg)
{
    Resolved r;
    r.angle = angle_deg * kPi / 180;
    r.band = o.band > 0 ? o.band : 2.0;
    r.points = o.points > 0 ? std::max(o.points, 11) : 1201;
    r.pixel = o.pixel > 0 ? o.pixel : 0.0;
    return r;
}

// Sub-positions of the optional 1-D pixel box (midpoint rule).
std::vector<double> box_offsets(double width)
{
    if (width <= 0)
        return {0.0};
    const int k = 16;
    std::vector<double> o(k);
    for (int i = 0; i < k; ++i)
        o[i] = width * ((i + 0.5) / k - 0.5);
    return o;
}

// Least squares of data F(s_i) against lo + (hi - lo) M(s_i; R, delta).
//
// For fixed (R, delta) the best lo and c = hi - lo are a linear regression of
// F on M; the residual is then minimised over delta (golden section, inner)
// and R (golden section, outer).  Both are unimodal here: the data are a
// smooth monotone ESF and the model family is a scale-shift family.
//
// `model(t, R)` is the model ESF at distance t from the edge for size R.
template <class Model>
BlurFit fit_esf_model(const std::vector<double>& s, const std::vector<double>& F, const Model& model,
                      const Resolved& r)
{
    const std::vector<double> box = box_offsets(r.pixel);
    const std::size_t n = s.size();
    std::vector<double> m(n);

    struct Eval {
        double rss, lo, c;
    };
    auto evaluate = [&](double R, double delta) {
        double sm = 0, sf = 0, smm = 0, smf = 0;
        for (std::size_t i = 0; i < n; ++i) {
            double v = 0;
            for (double o : box) {
                v += model(s[i] + o - delta, R);
            }
            v /= double(box.size());
            m[i] = v;
            sm += v;
            sf += F[i];
            smm += v * v;
            smf += v * F[i];
        }
        const double N = double(n);
        const double var = smm - sm * sm / N;
        Eval e;
        e.c = var > 0 ? (smf - sm * sf / N) / var : 0;
        e.lo = (sf - e.c * sm) / N;
        double rss = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double d = F[i] - e.lo - e.c * m[i];
            rss += d * d;
        }
        e.rss = rss;
        return e;
    };

    const double g = (std::sqrt(5.0) - 1) / 2;
    auto golden = [g](double a, double b, int iters, auto&& f) {
        double x1 = b - g * (b - a), x2 = a + g * (b - a);
        double f1 = f(x1), f2 = f(x2);
        for (int it = 0; it < iters; ++it) {
            if (f1 < f2) {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - g * (b - a);
                f1 = f(x1);
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + g * (b - a);
                f2 = f(x2);
            }
        }
        return 0.5 * (a + b);
    };
    auto best_delta = [&](double R) { return golden(-0.6, 0.6, 45, [&](double d) { return evaluate(R, d).rss; }); };
    const double R = golden(0.02, 2.5, 45, [&](double R) { return evaluate(R, best_delta(R)).rss; });
    const double delta = best_delta(R);
    const Eval e = evaluate(R, delta);

    BlurFit out;
    out.R = R;
    out.delta = delta;
    out.lo = e.lo;
    out.hi = e.lo + e.c;
    out.rms = std::sqrt(e.rss / double(n));
    return out;
}

// The disk or the axis-aligned square model.
BlurFit fit_esf(const std::vector<double>& s, const std::vector<double>& F, bool square_model,
                const Resolved& r)
{
    const double nx = std::fabs(std::cos(r.angle)), ny = std::fabs(std::sin(r.angle));
    if (square_model)
        return fit_esf_model(s, F, [nx, ny](double t, double R) { return trapezoid_cdf(t, R * nx, R * ny); }, r);
    return fit_esf_model(s, F, [](double t, double R) { return disk_esf(t / R); }, r);
}

std::vector<double> band_positions(const Resolved& r)
{
    std::vector<double> s(r.points);
    for (int i = 0; i < r.points; ++i)
        s[i] = -r.band + 2 * r.band * i / (r.points - 1);
    return s;
}

std::vector<cv::Point2d> scaled(std::vector<cv::Point2d> v, double k)
{
    for (cv::Point2d& p : v) {
        p.x *= k;
        p.y *= k;
    }
    return v;
}

double edge_angle(const BlurFitOptions& opt) { return opt.edge_angle_deg != 0 ? opt.edge_angle_deg : -5.0; }

}  // namespace

int povray_standard_grid_size(int n)
{
    if (n >= 37)
        return 37;
    if (n >= 19)
        return 19;
    if (n >= 7)
        return 7;
    return 4;
}

std::vector<cv::Point2d> povray_sample_grid(int n)
{
    if (n <= 0)
        return {};
    const int size = povray_standard_grid_size(n);
    const std::vector<cv::Point2d> fixed = size == 37 ? hex_grid37() : size == 19 ? hex_grid19() : size == 7 ? hex_grid7()
                                                                                                   : square_grid4();
    std::vector<cv::Point2d> out(fixed.begin(), fixed.begin() + std::min(size, n));
    if (n <= size)
        return out;

    // The rest: Halton points on the disk, each rejected while it falls in an
    // occupied cell of a G x G grid over [-0.5, 0.5]^2 (G = 2 ceil(sqrt(n/pi))
    // + 1, odd, so about n cells lie in the disk), or outside the disk (never,
    // for this generator).  The fixed grid's cells start occupied.  POV-Ray
    // allows 10 n draws in all and accepts whatever comes once the draws left
    // equal the samples left.
    const int G = 2 * int(std::ceil(std::sqrt(n / kPi))) + 1;
    std::vector<int> occ(std::size_t(G) * G, 0);
    auto cell = [G](double v) { return std::min(int((v + 0.5) * G), G - 1); };
    for (const cv::Point2d& p : out)
        occ[std::size_t(cell(p.y)) * G + cell(p.x)]++;
    long long remain = 10LL * n;
    std::uint64_t next = 0;
    for (int i = size; i < n; ++i) {
        cv::Point2d v = halton_disc(next++);
        int xi = cell(v.x), yi = cell(v.y);
        --remain;
        while ((occ[std::size_t(yi) * G + xi] || v.x * v.x + v.y * v.y > 0.25) && remain > n - i) {
            v = halton_disc(next++);
            xi = cell(v.x);
            yi = cell(v.y);
            --remain;
        }
        out.push_back(v);
        occ[std::size_t(yi) * G + xi]++;
    }
    return out;
}

std::vector<cv::Point2d> povray_bokeh_grid(int n)
{
    std::vector<cv::Point2d> out;
    for (int i = 0; i < n; ++i)
        out.push_back(halton_square(std::uint64_t(i)));
    return out;
}

// FocalBlurData's bokeh branch.  Candidate j (j = 0, 1, ... over the whole
// list, never restarted) is Halton point j on [-0.5, 0.5]^2; its weight is
// the pigment's grey value at (v.x + 0.5, v.y + 0.5) plus j / n^2 (POV-Ray
// adds tries / max_tries before counting the try); it is kept unless
// u_j > weight.  u_j comes from GetRandomDoubleGenerator(0, 1): a
// boost::variate_generator of boost::mt19937 (default seed 5489, the same
// engine as std::mt19937) and uniform_real<double>(0, 1), i.e. one 32-bit
// output over 2^32 per value, with the first value thrown away when the
// generator is made.  So u_j is the (j + 2)-th output.
std::vector<cv::Point2d> povray_bokeh_grid(int n, const BokehGrey& grey, BokehStats* stats)
{
    std::vector<cv::Point2d> out;
    BokehStats st;
    if (n > 0 && grey) {
        std::mt19937 mt;
        mt();
        const double max_tries = double(n) * double(n);
        std::uint64_t tries = 0;
        for (int i = 0; i < n; ++i) {
            cv::Point2d v;
            double g = 0, u = 0, w = 0;
            do {
                v = halton_square(tries);
                g = grey(v.x + 0.5, v.y + 0.5);
                w = g + double(tries) / max_tries;  // w >= 1 after n^2 tries: the loop ends
                ++tries;
                u = double(mt()) / 4294967296.0;
            } while (u > w);
            if (u > g)
                ++st.leaked;
            out.push_back(v);
        }
        st.candidates = int(tries);
    }
    if (stats)
        *stats = st;
    return out;
}

bool povray_polygon_bokeh_inside(double px, double py, int blades, double rotation_rad)
{
    if (blades < 3)
        return false;
    const double x = px - 0.5, y = py - 0.5;
    for (int k = 0; k < blades; ++k) {
        const double a0 = rotation_rad + 2 * kPi * k / blades, a1 = rotation_rad + 2 * kPi * (k + 1) / blades;
        const double x0 = 0.5 * std::cos(a0), y0 = 0.5 * std::sin(a0);
        const double x1 = 0.5 * std::cos(a1), y1 = 0.5 * std::sin(a1);
        if ((x1 - x0) * (y - y0) - (y1 - y0) * (x - x0) < 0)
            return false;
    }
    return true;
}

std::vector<cv::Point2d> povray_bokeh_grid_polygon(int n, int blades, double rotation_rad, BokehStats* stats)
{
    if (blades < 3) {
        if (stats)
            *stats = BokehStats();
        return {};
    }
    auto grey = [blades, rotation_rad](double x, double y) {
        return povray_polygon_bokeh_inside(x, y, blades, rotation_rad) ? 1.0 : 0.0;
    };
    return povray_bokeh_grid(n, grey, stats);
}

double povray_max_jitter(int n, bool bokeh)
{
    if (n <= 0)
        return 0;
    if (!bokeh) {
        if (n == 7)
            return 0.144338;
        if (n == 19)
            return 0.096225;
        if (n == 37)
            return 0.0721688;
    }
    return 0.5 / std::sqrt(double(n));
}

// JitterCameraRay: offset = aperture/2 * (grid[k] + 2 J (jx, jy)) with jx, jy
// from POV-Ray's 256-entry jitter table in [-0.5, 0.5], indexed by a hash of
// the ray's sub-pixel position: a fresh value for every ray.  In lens radii
// (aperture/4) that is 2 grid[k] + 2 J u, u uniform on [-1, 1]^2.
static std::vector<cv::Point2d> jittered(const std::vector<cv::Point2d>& grid, double J, unsigned seed)
{
    Rng rng(seed);
    std::vector<cv::Point2d> out;
    out.reserve(grid.size());
    for (const cv::Point2d& g : grid) {
        const double jx = rng.uniform() - 0.5, jy = rng.uniform() - 0.5;
        out.push_back({2 * (g.x + 2 * J * jx), 2 * (g.y + 2 * J * jy)});
    }
    return out;
}

std::vector<cv::Point2d> povray_lens_samples(int n, unsigned seed)
{
    return jittered(povray_sample_grid(n), povray_max_jitter(n, false), seed);
}

std::vector<cv::Point2d> povray_lens_samples_square(int n, unsigned seed)
{
    return jittered(povray_bokeh_grid(n), povray_max_jitter(n, true), seed);
}

std::vector<cv::Point2d> povray_lens_samples_polygon(int n, int blades, double rotation_rad, unsigned seed)
{
    return jittered(povray_bokeh_grid_polygon(n, blades, rotation_rad), povray_max_jitter(n, true), seed);
}

// Method.  A flat card's defocused edge, seen by many pixels, is the edge
// convolved with the kernel averaged over the jitter: every grid point g
// smeared uniformly over the square g + [-J, J]^2.  Its ESF along the edge
// normal n is the mean over g of the trapezoid CDF of U(-J|nx|, J|nx|) +
// U(-J|ny|, J|ny|) centred on g.n -- exact, no sampling.  It is evaluated at
// `points` positions evenly spaced across the band [-band, band] (pixels of
// a slanted edge sample s uniformly), and the uniform model ESF (disk: E(s) =
// 1/2 + (u sqrt(1-u^2) + asin u)/pi, u = clamp((s - delta)/R, -1, 1); square:
// the trapezoid CDF of half-side R) is fitted by least squares over R, the
// shift delta and the levels lo and hi, as povcompare's edgefit does per edge
// (its rotation parameter has nothing to fit: the ESF is the same all along
// the edge).  A point reflection of the kernel (near side of focus) or the
// choice of the card's bright side mirrors the ESF, which a symmetric model
// fits with the same R, so one fit per edge direction suffices.
static std::vector<double> pattern_esf(const std::vector<cv::Point2d>& grid, double jitter, const Resolved& r,
                                       const std::vector<double>& s)
{
    const double nx = std::cos(r.angle), ny = std::sin(r.angle);
    const double a = std::fabs(jitter * nx), b = std::fabs(jitter * ny);
    const std::vector<double> box = box_offsets(r.pixel);
    std::vector<double> F(s.size(), 0.0);
    for (std::size_t i = 0; i < s.size(); ++i) {
        double acc = 0;
        for (double o : box)
            for (const cv::Point2d& g : grid)
                acc += trapezoid_cdf(s[i] + o - (g.x * nx + g.y * ny), a, b);
        F[i] = acc / double(grid.size() * box.size());
    }
    return F;
}

BlurFit fit_pattern_esf(const std::vector<cv::Point2d>& grid, double jitter, bool square_model, double angle_deg,
                        const BlurFitOptions& opt)
{
    if (grid.empty())
        return BlurFit();
    const Resolved r = resolve(opt, angle_deg);
    const std::vector<double> s = band_positions(r);
    return fit_esf(s, pattern_esf(grid, jitter, r, s), square_model, r);
}

BlurFit fit_pattern_esf_kernel(const std::vector<cv::Point2d>& grid, double jitter, const std::vector<cv::Point2d>& kernel,
                               double angle_deg, const BlurFitOptions& opt)
{
    if (grid.empty() || kernel.size() < 3)
        return BlurFit();
    const Resolved r = resolve(opt, angle_deg);
    const std::vector<double> s = band_positions(r);
    const PolygonEsf esf(kernel, std::cos(r.angle), std::sin(r.angle));
    return fit_esf_model(s, pattern_esf(grid, jitter, r, s), [&esf](double t, double R) { return esf(t / R); }, r);
}

BlurFit fit_samples_esf(const std::vector<cv::Point2d>& samples, bool square_model, double angle_deg,
                        const BlurFitOptions& opt)
{
    const Resolved r = resolve(opt, angle_deg);
    const double nx = std::cos(r.angle), ny = std::sin(r.angle);
    if (samples.empty())
        return BlurFit();
    std::vector<double> t(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i)
        t[i] = samples[i].x * nx + samples[i].y * ny;
    std::sort(t.begin(), t.end());
    const std::vector<double> s = band_positions(r);
    const std::vector<double> box = box_offsets(r.pixel);
    std::vector<double> F(s.size(), 0.0);
    for (std::size_t i = 0; i < s.size(); ++i) {
        double acc = 0;
        for (double o : box)
            acc += double(std::upper_bound(t.begin(), t.end(), s[i] + o) - t.begin());
        F[i] = acc / double(t.size() * box.size());
    }
    return fit_esf(s, F, square_model, r);
}

double povray_blur_ratio(int n, const BlurFitOptions& opt)
{
    if (n <= 0)
        return 0;
    const std::vector<cv::Point2d> grid = scaled(povray_sample_grid(n), 2.0);
    const double J = 2 * povray_max_jitter(n, false);
    const double a = edge_angle(opt);
    return 0.5 * (fit_pattern_esf(grid, J, false, a, opt).R + fit_pattern_esf(grid, J, false, a + 90, opt).R);
}

double povray_blur_ratio_square(int n, const BlurFitOptions& opt)
{
    if (n <= 0)
        return 0;
    const std::vector<cv::Point2d> grid = scaled(povray_bokeh_grid(n), 2.0);
    const double J = 2 * povray_max_jitter(n, true);
    const double a = edge_angle(opt);
    return 0.5 * (fit_pattern_esf(grid, J, true, a, opt).R + fit_pattern_esf(grid, J, true, a + 90, opt).R);
}

// Behind focus POV-Ray's kernel is its lens offsets as they are (x right, y
// image-down: JitterCameraRay moves the eye by x right - y up, and a point
// behind focus images to +offset), and povcompare fits libdof's far-side
// kernel.  In front of focus both are turned by 180 degrees, which maps the
// fit along n to the fit along -n; that fit is the same one (s -> -s and
// F -> 1 - F with lo and hi swapped, over a symmetric band), so one side
// and two normals suffice.
double povray_blur_ratio_polygon(int n, int blades, double rotation_rad, const BlurFitOptions& opt)
{
    if (n <= 0 || blades < 3)
        return 0;
    const std::vector<cv::Point2d> grid = scaled(povray_bokeh_grid_polygon(n, blades, rotation_rad), 2.0);
    const double J = 2 * povray_max_jitter(n, true);
    dof_lens lens{};
    lens.aperture = DOF_APERTURE_POLYGON;
    lens.blades = blades;
    lens.rotation = rotation_rad;
    const std::vector<cv::Point2d> kernel = imaged_kernel(lens, 1).vertices;
    const double a = edge_angle(opt);
    return 0.5 * (fit_pattern_esf_kernel(grid, J, kernel, a, opt).R + fit_pattern_esf_kernel(grid, J, kernel, a + 90, opt).R);
}

}  // namespace pc
