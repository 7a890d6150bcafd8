#include "synth.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace pc {

namespace {

constexpr double kMaxSamples = 1.2e8;  // super-sampled pixels in render_exact

double cross(cv::Point2d a, cv::Point2d b) { return a.x * b.y - a.y * b.x; }

double signed_area2(const std::vector<cv::Point2d>& p)
{
    double a = 0;
    for (size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
    return a;
}

// A convex polygon as half-planes n.x <= o with outward unit normals n.
struct HalfPlanes {
    std::vector<cv::Point2d> n;
    std::vector<double> o;
    bool ok = false;

    explicit HalfPlanes(const std::vector<cv::Point2d>& poly)
    {
        const size_t m = poly.size();
        if (m < 3) return;
        const double sg = signed_area2(poly) >= 0 ? 1 : -1;
        for (size_t i = 0; i < m; ++i) {
            const cv::Point2d d = poly[(i + 1) % m] - poly[i];
            const double len = std::hypot(d.x, d.y);
            if (!(len > 0)) continue;
            const cv::Point2d nn(sg * d.y / len, -sg * d.x / len);
            n.push_back(nn);
            o.push_back(nn.dot(poly[i]));
        }
        ok = n.size() >= 3;
    }
    // max over edges of the signed distance to the edge line: <= 0 inside;
    // |value| is the distance to the boundary inside, a lower bound outside.
    double depth(cv::Point2d p) const
    {
        double d = -1e300;
        for (size_t i = 0; i < n.size(); ++i) d = std::max(d, n[i].dot(p) - o[i]);
        return d;
    }
    bool inside(cv::Point2d p) const
    {
        for (size_t i = 0; i < n.size(); ++i)
            if (n[i].dot(p) > o[i]) return false;
        return true;
    }
};

// Clip `in` against a.x <= b style half-plane given as (keep if f(p) <= 0).
template <class F>
void clip(const std::vector<cv::Point2d>& in, std::vector<cv::Point2d>* out, F f)
{
    out->clear();
    const size_t m = in.size();
    for (size_t i = 0; i < m; ++i) {
        const cv::Point2d a = in[i], b = in[(i + 1) % m];
        const double fa = f(a), fb = f(b);
        if (fa <= 0) out->push_back(a);
        if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) out->push_back(a + (b - a) * (fa / (fa - fb)));
    }
}

double clipped_area(const std::vector<cv::Point2d>& poly, double x0, double y0, double x1, double y1,
                    std::vector<cv::Point2d>* t0, std::vector<cv::Point2d>* t1)
{
    clip(poly, t0, [x0](cv::Point2d p) { return x0 - p.x; });
    clip(*t0, t1, [x1](cv::Point2d p) { return p.x - x1; });
    clip(*t1, t0, [y0](cv::Point2d p) { return y0 - p.y; });
    clip(*t0, t1, [y1](cv::Point2d p) { return p.y - y1; });
    return t1->size() < 3 ? 0.0 : 0.5 * std::fabs(signed_area2(*t1));
}

// Adds value * (area of the cell covered by poly) to every cell of m
// (CV_64F); cell (i, j) is [i, i+1) x [j, j+1) in the polygon's units.
void add_convex_coverage(cv::Mat& m, const std::vector<cv::Point2d>& poly, double value)
{
    const HalfPlanes hp(poly);
    if (!hp.ok) return;
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const cv::Point2d& p : poly) {
        xmin = std::min(xmin, p.x);
        xmax = std::max(xmax, p.x);
        ymin = std::min(ymin, p.y);
        ymax = std::max(ymax, p.y);
    }
    const int i0 = std::max(0, static_cast<int>(std::floor(xmin)));
    const int i1 = std::min(m.cols - 1, static_cast<int>(std::floor(xmax)));
    const int j0 = std::max(0, static_cast<int>(std::floor(ymin)));
    const int j1 = std::min(m.rows - 1, static_cast<int>(std::floor(ymax)));
    const double hd = 0.70710678118654752 + 1e-9;  // half the cell diagonal
    std::vector<cv::Point2d> t0, t1;
    t0.reserve(poly.size() + 8);
    t1.reserve(poly.size() + 8);
    for (int j = j0; j <= j1; ++j) {
        double* row = m.ptr<double>(j);
        for (int i = i0; i <= i1; ++i) {
            const double d = hp.depth(cv::Point2d(i + 0.5, j + 0.5));
            if (d >= hd) continue;
            if (d <= -hd)
                row[i] += value;
            else
                row[i] += value * clipped_area(poly, i, j, i + 1, j + 1, &t0, &t1);
        }
    }
}

void add_disk_coverage(cv::Mat& m, cv::Point2d c, double r, double value)
{
    const int i0 = std::max(0, static_cast<int>(std::floor(c.x - r)));
    const int i1 = std::min(m.cols - 1, static_cast<int>(std::floor(c.x + r)));
    const int j0 = std::max(0, static_cast<int>(std::floor(c.y - r)));
    const int j1 = std::min(m.rows - 1, static_cast<int>(std::floor(c.y + r)));
    const double hd = 0.70710678118654752 + 1e-9;
    for (int j = j0; j <= j1; ++j) {
        double* row = m.ptr<double>(j);
        for (int i = i0; i <= i1; ++i) {
            const double d = std::hypot(i + 0.5 - c.x, j + 0.5 - c.y);
            if (d >= r + hd) continue;
            if (d <= r - hd)
                row[i] += value;
            else
                row[i] += value * disk_rect_area(c, r, i, j, i + 1, j + 1);
        }
    }
}

// Counter-based generator: SplitMix64 (Steele, Lea, Flood 2014), one stream a pixel.
struct SplitMix {
    std::uint64_t s;
    std::uint64_t next()
    {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

bool scene_ok(const SynthScene& sc)
{
    if (sc.size.width <= 0 || sc.size.height <= 0 || !std::isfinite(sc.background)) return false;
    for (const Card& c : sc.cards) {
        if (c.corners.size() < 3 || !std::isfinite(c.value)) return false;
        for (const cv::Point2d& p : c.corners)
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    }
    return true;
}

}  // namespace

std::vector<cv::Point2d> slanted_rect(cv::Point2d centre, double width, double height, double angle)
{
    const double c = std::cos(angle), s = std::sin(angle);
    const double hw = 0.5 * width, hh = 0.5 * height;
    // (-,-) top-left, (-,+) bottom-left, (+,+), (+,-): counter-clockwise on screen
    const cv::Point2d local[4] = {{-hw, -hh}, {-hw, hh}, {hw, hh}, {hw, -hh}};
    std::vector<cv::Point2d> out;
    for (const cv::Point2d& p : local) out.emplace_back(centre.x + c * p.x - s * p.y, centre.y + s * p.x + c * p.y);
    return out;
}

double polygon_rect_area(const std::vector<cv::Point2d>& poly, double x0, double y0, double x1, double y1)
{
    std::vector<cv::Point2d> t0, t1;
    return clipped_area(poly, x0, y0, x1, y1, &t0, &t1);
}

double disk_rect_area(cv::Point2d centre, double r, double x0, double y0, double x1, double y1)
{
    if (!(r > 0)) return 0;
    x0 -= centre.x;
    x1 -= centre.x;
    y0 -= centre.y;
    y1 -= centre.y;
    const double a = std::max(x0, -r), b = std::min(x1, r);
    if (!(b > a) || !(y1 > y0)) return 0;
    // int_a^b len([y0, y1] n [-h(x), h(x)]) dx, h = sqrt(r^2 - x^2), split
    // where h crosses |y0| or |y1|; H = int h dx.
    auto H = [r](double x) {
        const double u = std::max(-1.0, std::min(1.0, x / r));
        return 0.5 * (x * std::sqrt(std::max(0.0, r * r - x * x)) + r * r * std::asin(u));
    };
    double bp[6] = {a, b, 0, 0, 0, 0};
    int nb = 2;
    for (double y : {y0, y1}) {
        if (std::fabs(y) >= r) continue;
        const double xs = std::sqrt(r * r - y * y);
        for (double x : {-xs, xs})
            if (x > a && x < b) bp[nb++] = x;
    }
    for (int k = 1; k < nb; ++k)  // insertion sort of <= 6 values
        for (int m = k; m > 0 && bp[m - 1] > bp[m]; --m) std::swap(bp[m - 1], bp[m]);
    double area = 0;
    for (int k = 0; k + 1 < nb; ++k) {
        const double xa = bp[k], xb = bp[k + 1];
        if (!(xb > xa)) continue;
        const double xm = 0.5 * (xa + xb);
        const double h = std::sqrt(std::max(0.0, r * r - xm * xm));
        const bool top_h = h < y1, bot_h = -h > y0;
        if (std::min(y1, h) <= std::max(y0, -h)) continue;
        const double dH = H(xb) - H(xa);
        area += (top_h ? dH : y1 * (xb - xa)) - (bot_h ? -dH : y0 * (xb - xa));
    }
    return area;
}

int default_supersample(double R)
{
    if (!(R > 1)) return 16;
    return std::max(4, std::min(16, static_cast<int>(std::lround(16 / std::sqrt(R)))));
}

cv::Mat render_exact(const SynthScene& scene, const Kernel& kernel, double R, int supersample, double gauss_sigma)
{
    if (!scene_ok(scene) || !kernel.valid() || !std::isfinite(R) || R < 0 || !std::isfinite(gauss_sigma) ||
        gauss_sigma < 0)
        return cv::Mat();
    const int S = supersample == 0 ? default_supersample(R) : supersample;
    if (S < 1 || S > 64) return cv::Mat();
    if (static_cast<double>(scene.size.width) * S * scene.size.height * S > kMaxSamples) return cv::Mat();

    cv::Mat sharp(scene.size.height * S, scene.size.width * S, CV_64F, cv::Scalar(0));
    for (const Card& c : scene.cards) {
        std::vector<cv::Point2d> p;
        for (const cv::Point2d& q : c.corners) p.push_back(q * S);
        add_convex_coverage(sharp, p, c.value - scene.background);
    }

    // Kernel raster: cell (i, j) holds the kernel's area in [i, i+1) x [j, j+1)
    // around the centre (c + 1/2, c + 1/2); flipped because filter2D correlates.
    const double rs = R * S;
    cv::Mat k;
    if (rs * kernel.max_radius() < 1e-9) {
        k = cv::Mat::ones(1, 1, CV_64F);
    } else {
        const int c = static_cast<int>(std::ceil(rs * kernel.max_radius())) + 1;
        k = cv::Mat::zeros(2 * c + 1, 2 * c + 1, CV_64F);
        const cv::Point2d centre(c + 0.5, c + 0.5);
        if (kernel.type == Kernel::Type::disk) {
            add_disk_coverage(k, centre, rs, 1.0);
        } else {
            std::vector<cv::Point2d> p;
            for (const cv::Point2d& v : kernel.vertices) p.push_back(centre + v * rs);
            add_convex_coverage(k, p, 1.0);
        }
        const double sum = cv::sum(k)[0];
        if (!(sum > 0)) return cv::Mat();
        k /= sum;
        cv::flip(k, k, -1);
    }
    cv::Mat blurred;
    cv::filter2D(sharp, blurred, CV_64F, k, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
    if (gauss_sigma > 0) {
        const double sg = gauss_sigma * S;
        const int half = static_cast<int>(std::ceil(7 * sg));
        cv::GaussianBlur(blurred, blurred, cv::Size(2 * half + 1, 2 * half + 1), sg, sg, cv::BORDER_CONSTANT);
    }
    cv::Mat small;
    cv::resize(blurred, small, scene.size, 0, 0, cv::INTER_AREA);
    small += scene.background;
    cv::Mat out;
    small.convertTo(out, CV_32F);
    return out;
}

// Rows (along x) of a sub-pixel image sampled at the pixel centres through a
// separable filter's 1-D density: out(j, i) = sum_k w_k in(j, S i + k), w_k
// the filter's mass over sub-pixel S i + k (cells outside are 0).
static cv::Mat filter_rows(const cv::Mat& in, int S, int out_width, const PixelFilter& f)
{
    const int k0 = static_cast<int>(std::floor(S * (0.5 - f.radius))) - 1;
    const int k1 = static_cast<int>(std::ceil(S * (0.5 + f.radius))) + 1;
    std::vector<double> w;
    for (int k = k0; k <= k1; ++k)
        w.push_back(f.cdf1((k + 1 - 0.5 * S) / S) - f.cdf1((k - 0.5 * S) / S));
    cv::Mat out(in.rows, out_width, CV_64F, cv::Scalar(0));
    for (int j = 0; j < in.rows; ++j) {
        const double* src = in.ptr<double>(j);
        double* dst = out.ptr<double>(j);
        for (int i = 0; i < out_width; ++i) {
            double acc = 0;
            for (int k = k0; k <= k1; ++k) {
                const int m = S * i + k;
                if (m >= 0 && m < in.cols) acc += w[k - k0] * src[m];
            }
            dst[i] = acc;
        }
    }
    return out;
}

cv::Mat render_exact(const SynthScene& scene, const Kernel& kernel, double R, const PixelFilter& filter,
                     int supersample)
{
    if (!filter.valid()) return cv::Mat();
    if (!filter.separable()) {
        if (filter.box_width != 1) return cv::Mat();
        return render_exact(scene, kernel, R, supersample, filter.gauss_sigma);
    }
    if (!scene_ok(scene) || !kernel.valid() || !std::isfinite(R) || R < 0) return cv::Mat();
    const int S = supersample == 0 ? default_supersample(R) : supersample;
    if (S < 1 || S > 64) return cv::Mat();
    if (static_cast<double>(scene.size.width) * S * scene.size.height * S > kMaxSamples) return cv::Mat();
    // The kernel-blurred sub-pixel image (no pixel filter), then the
    // filter's rows and columns: render_exact at S x S with a box of one
    // sub-pixel is that image averaged, so take it at full resolution.
    SynthScene big = scene;
    big.size = cv::Size(scene.size.width * S, scene.size.height * S);
    big.background = 0;
    for (Card& c : big.cards)
        for (cv::Point2d& q : c.corners) q *= S;
    for (size_t n = 0; n < big.cards.size(); ++n) big.cards[n].value = scene.cards[n].value - scene.background;
    cv::Mat fine32 = render_exact(big, kernel, R * S, 1, 0);
    if (fine32.empty()) return cv::Mat();
    cv::Mat fine;
    fine32.convertTo(fine, CV_64F);
    cv::Mat rows = filter_rows(fine, S, scene.size.width, filter);
    cv::Mat t = filter_rows(rows.t(), S, scene.size.height, filter);
    cv::Mat small = t.t();
    small += scene.background;
    cv::Mat out;
    small.convertTo(out, CV_32F);
    return out;
}

cv::Mat render_mc(const SynthScene& scene, const Kernel& kernel, double R, const PixelFilter& filter, int spp,
                  std::uint64_t seed)
{
    if (!scene_ok(scene) || !kernel.valid() || !filter.valid() || !std::isfinite(R) || R < 0 || spp < 1)
        return cv::Mat();
    std::vector<HalfPlanes> cards;
    for (const Card& c : scene.cards) {
        cards.emplace_back(c.corners);
        if (!cards.back().ok) return cv::Mat();
    }
    // Bounding box of the unit kernel for rejection sampling.
    double kx0 = -1, kx1 = 1, ky0 = -1, ky1 = 1;
    if (kernel.type == Kernel::Type::polygon) {
        kx0 = ky0 = 1e300;
        kx1 = ky1 = -1e300;
        for (const cv::Point2d& v : kernel.vertices) {
            kx0 = std::min(kx0, v.x);
            kx1 = std::max(kx1, v.x);
            ky0 = std::min(ky0, v.y);
            ky1 = std::max(ky1, v.y);
        }
    }
    const bool sep = filter.separable();
    const double w = sep ? 0 : filter.box_width, sg = sep ? 0 : filter.gauss_sigma;
    const double reach = R * kernel.max_radius() + w * 0.70710678118654752 + 9 * sg +
                         (sep ? filter.radius * 1.41421356237309505 : 0) + 1e-9;
    // A separable filter's offsets by inverting its distribution function
    // (bisection to 1e-12 px).
    auto inverse_cdf = [&](double u) {
        double lo = -filter.radius, hi = filter.radius;
        for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
            const double m = 0.5 * (lo + hi);
            (filter.cdf1(m) < u ? lo : hi) = m;
        }
        return 0.5 * (lo + hi);
    };

    cv::Mat out(scene.size, CV_32F);
    for (int j = 0; j < scene.size.height; ++j) {
        float* row = out.ptr<float>(j);
        for (int i = 0; i < scene.size.width; ++i) {
            const cv::Point2d c(i + 0.5, j + 0.5);
            double fixed = scene.background;
            bool sample = false;
            for (size_t n = 0; n < cards.size(); ++n) {
                const double d = cards[n].depth(c);
                if (d < -reach)
                    fixed += scene.cards[n].value - scene.background;
                else if (d <= reach)
                    sample = true;
            }
            if (!sample) {
                row[i] = static_cast<float>(fixed);
                continue;
            }
            SplitMix rng{seed * 0xD1B54A32D192ED03ULL ^
                         (static_cast<std::uint64_t>(j) * scene.size.width + i + 1) * 0x9E3779B97F4A7C15ULL};
            rng.next();
            double acc = 0;
            for (int k = 0; k < spp; ++k) {
                cv::Point2d p = c;
                if (w > 0) {
                    p.x += (rng.uniform() - 0.5) * w;
                    p.y += (rng.uniform() - 0.5) * w;
                }
                if (sep) {
                    p.x += inverse_cdf(rng.uniform());
                    p.y += inverse_cdf(rng.uniform());
                }
                if (sg > 0) {
                    const double u1 = 1 - rng.uniform(), u2 = rng.uniform();
                    const double rad = sg * std::sqrt(-2 * std::log(u1));
                    p.x += rad * std::cos(2 * 3.14159265358979323846 * u2);
                    p.y += rad * std::sin(2 * 3.14159265358979323846 * u2);
                }
                cv::Point2d kk;
                do {
                    kk.x = kx0 + (kx1 - kx0) * rng.uniform();
                    kk.y = ky0 + (ky1 - ky0) * rng.uniform();
                } while (!kernel.contains(kk));
                const cv::Point2d q = p - kk * R;
                double v = scene.background;
                for (size_t n = 0; n < cards.size(); ++n)
                    if (cards[n].inside(q)) v += scene.cards[n].value - scene.background;
                acc += v;
            }
            row[i] = static_cast<float>(acc / spp);
        }
    }
    return out;
}

}  // namespace pc
