// Tests of povcompare's blur-radius estimator (kernel, edgefit, synth) on
// synthetic images whose true radius is known.  Standalone: one line a test,
// then "estimator tests: N passed, M failed"; exit status 1 on any failure.
//
// Cards follow docs/blur-estimator.md: rotated 5 deg, 2R + 40 px wide,
// 2R + 110 px tall, on a uniform background; the fit is told R_guess = 1.1 R
// (a 10 % prediction error) unless a test says otherwise.
#include "edgefit.hpp"
#include "kernel.hpp"
#include "lens_kernel.hpp"
#include "synth.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tally.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSlant = 5 * kPi / 180;

bool all_finite(const pc::EdgeFit& e)
{
    for (double x : {e.R, e.R_se, e.R_se_hc, e.R2, e.R2_se, e.delta, e.dtheta, e.lo, e.hi, e.rms})
        if (!std::isfinite(x)) return false;
    return true;
}

bool all_finite(const pc::CardFit& c)
{
    if (!std::isfinite(c.R) || !std::isfinite(c.R_se) || !std::isfinite(c.chi2)) return false;
    for (const pc::EdgeFit& e : c.edges)
        if (!all_finite(e)) return false;
    return true;
}

// One slanted card sized for radius R, centred (off the pixel grid) in an
// image with room for the band on every side.
struct TestCard {
    pc::SynthScene scene;
    std::array<cv::Point2d, 4> corners;
};

double mean_of(const std::vector<double>& v)
{
    double m = 0;
    for (double x : v) m += x;
    return m / v.size();
}

// Sample standard deviation (n - 1).
double sd_of(const std::vector<double>& v)
{
    const double m = mean_of(v);
    double q = 0;
    for (double x : v) q += (x - m) * (x - m);
    return std::sqrt(q / (v.size() - 1));
}

TestCard make_card(double R, double lo = 0.0, double hi = 1.0)
{
    const double w = 2 * R + 40, h = 2 * R + 110;
    const double bw = w * std::cos(kSlant) + h * std::sin(kSlant);
    const double bh = w * std::sin(kSlant) + h * std::cos(kSlant);
    const double room = 1.5 * 1.2 * R + 8 + 1.1 * R + 4;  // band at R_guess up to 1.2 R, plus the blur
    TestCard t;
    t.scene.size = cv::Size(static_cast<int>(std::ceil(bw + 2 * room)), static_cast<int>(std::ceil(bh + 2 * room)));
    t.scene.background = lo;
    const std::vector<cv::Point2d> c =
        pc::slanted_rect(cv::Point2d(0.5 * t.scene.size.width + 0.137, 0.5 * t.scene.size.height - 0.291), w, h, kSlant);
    t.scene.cards.push_back({c, hi});
    for (int k = 0; k < 4; ++k) t.corners[k] = c[k];
    return t;
}

const char* shape_name(int s) { return s == 0 ? "disk" : s == 1 ? "square" : "hexagon"; }

pc::Kernel shape_kernel(int s)
{
    // The square aperture is axis-aligned: the 5-deg card edges sit at 5 deg
    // to its sides, where its ESF is a trapezoid, not a ramp.
    return s == 0 ? pc::Kernel::disk() : s == 1 ? pc::Kernel::square(0) : pc::Kernel::polygon(6, 0);
}

// ------------------------------------------------------------ model references

// 10-point Gauss-Legendre.
const double kGx[10] = {-0.9739065285171717, -0.8650633666889845, -0.6794095682990244, -0.4333953941292472,
                        -0.1488743389816312, 0.1488743389816312,  0.4333953941292472,  0.6794095682990244,
                        0.8650633666889845,  0.9739065285171717};
const double kGw[10] = {0.0666713443086881, 0.1494513491505806, 0.2190863625159820, 0.2692667193099963,
                        0.2955242247147529, 0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                        0.1494513491505806, 0.0666713443086881};

// int_a^b g, split at bps, each piece in nsub parts of 10-point Gauss-Legendre.
template <class G>
double integrate(G g, double a, double b, std::vector<double> bps, int nsub)
{
    bps.push_back(a);
    bps.push_back(b);
    std::sort(bps.begin(), bps.end());
    double sum = 0;
    for (size_t i = 0; i + 1 < bps.size(); ++i) {
        const double lo = std::max(a, bps[i]), hi = std::min(b, bps[i + 1]);
        if (!(hi > lo)) continue;
        for (int j = 0; j < nsub; ++j) {
            const double x0 = lo + (hi - lo) * j / nsub, x1 = lo + (hi - lo) * (j + 1) / nsub;
            const double m = 0.5 * (x0 + x1), h = 0.5 * (x1 - x0);
            for (int q = 0; q < 10; ++q) sum += h * kGw[q] * g(m + h * kGx[q]);
        }
    }
    return sum;
}

// Kernel ESF straight from the definition: the area fraction with p.n <= s,
// by clipping the polygon (independent of EdgeModel's projection tables);
// the disk by its closed form.
double reference_esf(const pc::Kernel& k, cv::Point2d n, double s, double R)
{
    if (R == 0) return s > 0 ? 1 : (s < 0 ? 0 : 0.5);
    const double u = s / R;
    if (k.type == pc::Kernel::Type::disk) {
        if (u <= -1) return 0;
        if (u >= 1) return 1;
        return 0.5 + (u * std::sqrt(1 - u * u) + std::asin(u)) / kPi;
    }
    std::vector<cv::Point2d> out;
    const size_t m = k.vertices.size();
    for (size_t i = 0; i < m; ++i) {
        const cv::Point2d a = k.vertices[i], b = k.vertices[(i + 1) % m];
        const double da = a.dot(n) - u, db = b.dot(n) - u;
        if (da <= 0) out.push_back(a);
        if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    double A = 0;
    for (size_t i = 0; i < out.size(); ++i) {
        const cv::Point2d a = out[i], b = out[(i + 1) % out.size()];
        A += a.x * b.y - b.x * a.y;
    }
    return 0.5 * std::fabs(A) / k.area();
}

std::vector<double> kernel_breaks(const pc::Kernel& k, cv::Point2d n, double R)
{
    if (R == 0) return {0.0};
    if (k.type == pc::Kernel::Type::disk) return {-R, R};
    std::vector<double> v;
    for (const cv::Point2d& p : k.vertices) v.push_back(R * p.dot(n));
    return v;
}

// Ebar for the 1-px box as the 2-D average over the pixel square of the
// kernel ESF, both integrals split where the integrand has kinks.
double reference_box(const pc::Kernel& k, cv::Point2d n, double s, double R)
{
    const std::vector<double> kb = kernel_breaks(k, n, R);
    auto inner = [&](double uy) {
        const double c = s + uy * n.y;
        std::vector<double> bp;
        if (std::fabs(n.x) > 1e-15)
            for (double b : kb) bp.push_back((b - c) / n.x);
        return integrate([&](double ux) { return reference_esf(k, n, c + ux * n.x, R); }, -0.5, 0.5, bp, 4);
    };
    std::vector<double> obp;
    if (std::fabs(n.y) > 1e-15)
        for (double b : kb)
            for (double ux : {-0.5, 0.5}) obp.push_back((b - s - ux * n.x) / n.y);
    return integrate(inner, -0.5, 0.5, obp, 8);
}

// ------------------------------------------------------------ tests: model

void test_filter_parse()
{
    struct Case {
        const char* text;
        bool ok;
        double w, s;
    };
    const Case cases[] = {{"box", true, 1, 0},          {"point", true, 0, 0},       {"box:1.5", true, 1.5, 0},
                          {"box+gauss:0.5", true, 1, 0.5}, {"gauss:0.7", true, 0, 0.7}, {"box:2+gauss:0.25", true, 2, 0.25},
                          {"", false, 0, 0},             {"box:", false, 0, 0},       {"box:-1", false, 0, 0},
                          {"gauss", false, 0, 0},        {"box+box", false, 0, 0},    {"point+box", false, 0, 0},
                          {"tent", false, 0, 0},         {"box:nan", false, 0, 0}};
    int bad = 0;
    std::string first;
    for (const Case& c : cases) {
        pc::PixelFilter f;
        std::string err;
        const bool ok = pc::PixelFilter::parse(c.text, &f, &err);
        bool good = ok == c.ok;
        if (ok && good) {
            good = f.box_width == c.w && f.gauss_sigma == c.s;
            pc::PixelFilter g;  // str() must parse back to the same filter
            good = good && pc::PixelFilter::parse(f.str(), &g) && g.box_width == f.box_width &&
                   g.gauss_sigma == f.gauss_sigma;
        }
        if (!ok && good) good = !err.empty();
        if (!good && bad++ == 0) first = c.text;
    }
    report(bad == 0, "pixel_filter_parse", "%d of %zu cases wrong%s%s", bad, sizeof cases / sizeof cases[0],
           bad ? ", first: " : "", first.c_str());
}

void test_square_esf_closed_form()
{
    // docs/blur-estimator.md's square ESF at angle phi to its sides; the polygon
    // path must reproduce it to rounding (both are exact).
    double worst = 0;
    for (double phi : {0.0, 0.0873, 0.5, kPi / 4}) {
        const cv::Point2d n(std::cos(phi), std::sin(phi));
        const pc::EdgeModel m(pc::Kernel::square(0), pc::PixelFilter::point(), n);
        const double a = 3.0;  // half-side
        const double w1 = 2 * a * std::max(std::fabs(n.x), std::fabs(n.y)), w2 = 2 * a * std::min(std::fabs(n.x), std::fabs(n.y));
        const double p = 0.5 * (w1 + w2), q = 0.5 * (w1 - w2);
        for (int i = 0; i <= 200; ++i) {
            const double s = -p - 0.5 + (2 * p + 1) * i / 200.0;
            double E;
            if (s <= -p) E = 0;
            else if (s >= p) E = 1;
            else if (s < -q) E = (s + p) * (s + p) / (2 * w1 * w2);
            else if (s <= q) E = 0.5 + s / w1;
            else E = 1 - (p - s) * (p - s) / (2 * w1 * w2);
            worst = std::max(worst, std::fabs(m(s, a) - E));
        }
    }
    // 1e-12: both are closed forms; only rounding differs.
    report(worst < 1e-12, "square_esf_matches_closed_form", "max |difference| %.2g", worst);
}

void test_lsf_variance()
{
    // Disk R^2/4, square a^2/3 at any angle (docs/blur-estimator.md); the regular
    // hexagon of circumradius 1: 5/24 in every direction.
    double err = 0;
    err = std::max(err, std::fabs(pc::Kernel::disk().lsf_variance({1, 0}) - 0.25));
    for (double a : {0.0, 0.3, 1.0}) {
        err = std::max(err, std::fabs(pc::Kernel::square(0).lsf_variance({std::cos(a), std::sin(a)}) - 1.0 / 3));
        err = std::max(err, std::fabs(pc::Kernel::polygon(6, 0.2).lsf_variance({std::cos(a), std::sin(a)}) - 5.0 / 24));
    }
    report(err < 1e-12, "lsf_variance", "max error %.2g (disk 1/4, square 1/3, hexagon 5/24)", err);
}

void test_model_box_exact()
{
    // Ebar for the 1-px box against a brute-force 2-D pixel average, over
    // shapes, edge angles (5 deg, axis-aligned, 45 deg, 1e-7 rad) and radii
    // including 0 and 80 px.  The claim is 1e-6; the reference itself is good
    // to ~3e-8 (disk rim singularity), so 1e-6 is a fair bound.
    dof_lens pentagon{};   // five blades imaged behind focus: the lens polygon mirrored in y
    pentagon.aperture = DOF_APERTURE_POLYGON;
    pentagon.blades = 5;
    pentagon.rotation = 0.1;
    const pc::Kernel ks[] = {pc::Kernel::disk(), pc::Kernel::square(0), pc::Kernel::polygon(6, 0.3),
                             pc::imaged_kernel(pentagon, 1)};
    double worst = 0;
    for (const pc::Kernel& k : ks)
        for (double an : {kSlant, 0.0, kPi / 4, 1e-7}) {
            const cv::Point2d n(std::cos(an), std::sin(an));
            const pc::EdgeModel m(k, pc::PixelFilter::box(), n);
            for (double R : {0.0, 0.5, 2.7, 80.0}) {
                const double reach = m.reach(R);
                for (int i = 0; i <= 20; ++i) {
                    const double s = -reach - 0.2 + (2 * reach + 0.4) * (i + 0.3) / 20.5;
                    worst = std::max(worst, std::fabs(m(s, R) - reference_box(k, n, s, R)));
                }
            }
        }
    report(worst < 1e-6, "model_box_matches_pixel_average", "max |Ebar - reference| %.2g (bound 1e-6)", worst);
}

void test_model_gauss()
{
    // box (x) Gaussian: Ebar against int Ebar_box(s - y) g(y) dy with dense
    // quadrature split at every kink of Ebar_box (verified above).  Bound 1e-6,
    // the accuracy claimed in kernel.hpp.
    double worst = 0;
    for (int sh = 0; sh < 3; ++sh)
        for (double an : {kSlant, 0.6}) {
            const cv::Point2d n(std::cos(an), std::sin(an));
            const pc::Kernel k = shape_kernel(sh);
            const pc::EdgeModel mb(k, pc::PixelFilter::box(), n);
            const double pp = 0.5 * (std::fabs(n.x) + std::fabs(n.y)), qq = 0.5 * std::fabs(std::fabs(n.x) - std::fabs(n.y));
            for (double sg : {0.5, 0.2}) {
                const pc::EdgeModel m(k, pc::PixelFilter::box_gauss(sg), n);
                for (double R : {0.0, 0.5, 20.0, 80.0}) {
                    const double reach = m.reach(R);
                    const std::vector<double> kb = kernel_breaks(k, n, R);
                    for (int i = 0; i <= 12; ++i) {
                        const double s = -reach + 2 * reach * (i + 0.21) / 12.5;
                        std::vector<double> bp;
                        for (double b : kb)
                            for (double o : {-pp, -qq, qq, pp}) bp.push_back(s - b - o);
                        const double ref = integrate(
                            [&](double y) { return mb(s - y, R) * std::exp(-0.5 * y * y / (sg * sg)) / (sg * std::sqrt(2 * kPi)); },
                            -10 * sg, 10 * sg, bp, 6);
                        worst = std::max(worst, std::fabs(m(s, R) - ref));
                    }
                }
            }
        }
    report(worst < 1e-6, "model_gauss_matches_convolution", "max |Ebar - reference| %.2g (bound 1e-6)", worst);
}

void test_model_derivatives()
{
    // Analytic dEbar/ds and dEbar/dR against central differences with
    // h = 2e-4 max(1, R): truncation h^2 E'''/6 and rounding ~1e-12/h keep the
    // difference well under 2e-5 where Ebar is smooth enough (box filters
    // make it C1 at least).
    double worst = 0;
    for (int sh = 0; sh < 3; ++sh)
        for (const char* fs : {"box", "box+gauss:0.5"}) {
            pc::PixelFilter f;
            pc::PixelFilter::parse(fs, &f);
            const pc::EdgeModel m(shape_kernel(sh), f, {std::cos(kSlant), std::sin(kSlant)});
            for (double R : {0.3, 1.0, 7.0, 60.0}) {
                const double reach = m.reach(R), h = 2e-4 * std::max(1.0, R);
                for (int i = 0; i < 25; ++i) {
                    const double s = -reach + 2 * reach * (i + 0.37) / 25;
                    const pc::EdgeModel::Value v = m.eval(s, R);
                    const double ds = (m(s + h, R) - m(s - h, R)) / (2 * h);
                    const double dR = (m(s, R + h) - m(s, R - h)) / (2 * h);
                    worst = std::max({worst, std::fabs(ds - v.dE_ds), std::fabs(dR - v.dE_dR)});
                }
            }
        }
    report(worst < 2e-5, "model_derivatives", "max |analytic - central difference| %.2g", worst);
}

// ------------------------------------------------------------ tests: synth

void test_synth_exact_geometry()
{
    // At R = 0 the exact render is the pixel coverage of the card: compare
    // with the clipping area per pixel.  Float32 output: bound 1e-6.
    TestCard t = make_card(0.0, 0.25, 2.0);
    const cv::Mat img = pc::render_exact(t.scene, pc::Kernel::disk(), 0.0, 4);
    double worst = 0;
    for (int j = 0; j < img.rows; ++j)
        for (int i = 0; i < img.cols; ++i) {
            const double cov = pc::polygon_rect_area(t.scene.cards[0].corners, i, j, i + 1, j + 1);
            worst = std::max(worst, std::fabs(img.at<float>(j, i) - (0.25 + 1.75 * cov)));
        }
    // disk-rectangle areas must tile the disk exactly
    double tiled = 0;
    const cv::Point2d c(3.3, -1.7);
    for (int j = -12; j < 12; ++j)
        for (int i = -12; i < 12; ++i) tiled += pc::disk_rect_area(c, 7.25, i + 0.1, j + 0.1, i + 1.1, j + 1.1);
    const double derr = std::fabs(tiled - kPi * 7.25 * 7.25);
    report(worst < 1e-6 && derr < 1e-9, "synth_exact_geometry", "R=0 pixel coverage max error %.2g; disk tiling error %.2g",
           worst, derr);
}

void test_synth_flux()
{
    // Blurring conserves flux: sum(image - lo) = card area (hi - lo) when the
    // blur stays inside the image; relative bound 1e-5 (float32 pixels, ~2e4 of them at 1e-7 each,
    // summed in double).
    bool ok = true;
    double worst = 0;
    for (int sh = 0; sh < 3; ++sh) {
        TestCard t = make_card(10.0);
        const cv::Mat img = pc::render_exact(t.scene, shape_kernel(sh), 10.0);
        double area = 0;
        for (int c = 0; c < 4; ++c) area += t.corners[c].cross(t.corners[(c + 1) % 4]);
        area = 0.5 * std::fabs(area);
        double sum = 0;
        for (int j = 0; j < img.rows; ++j)
            for (int i = 0; i < img.cols; ++i) sum += img.at<float>(j, i);
        const double rel = std::fabs(sum - area) / area;
        worst = std::max(worst, rel);
        ok = ok && rel < 1e-5;  // see above
    }
    report(ok, "synth_conserves_flux", "max relative flux error %.2g (R = 10, three shapes)", worst);
}

// ------------------------------------------------------------ tests: estimator

void test_exact_recovery()
{
    // Spec 1: recovered R within 0.02 px on exact images.  The images carry
    // their own error, ~+1/(6 S^2 R) px from super-sampling (S = 16 at
    // R <= 1), about 0.0015 px at R = 0.5, so 0.02 leaves a wide margin for the
    // estimator; what the fit adds on exact data is rounding.
    const double Rs[] = {0.5, 1, 2, 5, 10, 25, 50};
    for (int sh = 0; sh < 3; ++sh) {
        const pc::Kernel k = shape_kernel(sh);
        std::string line;
        double worst = 0;
        bool ok = true;
        for (double R : Rs) {
            TestCard t = make_card(R, 0.05, 1.0);
            const cv::Mat img = pc::render_exact(t.scene, k, R);
            const pc::CardFit f = pc::measure_card(img, t.corners, k, pc::PixelFilter::box(), 1.1 * R);
            const double err = f.R - R;
            char buf[64];
            std::snprintf(buf, sizeof buf, "%s%g:%+.4f", line.empty() ? "" : " ", R, err);
            line += buf;
            worst = std::max(worst, std::fabs(err));
            ok = ok && f.ok() && all_finite(f) && std::fabs(err) < 0.02;
        }
        const std::string name = std::string("exact_recovery_") + shape_name(sh);
        report(ok, name.c_str(), "R err (px) %s; max %.4f (bound 0.02)", line.c_str(), worst);
    }
}

void test_shape_matters()
{
    // Spec 2a: a disk model on a square-aperture image.  The square's LSF
    // variance is a^2/3 against R^2/4 for the disk, so a variance match alone
    // would read 2/sqrt(3) - 1 = +15 %; docs/blur-estimator.md measured +17..20 %.
    // 10 % is a floor well clear of the exact-fit error (< 0.1 %).
    const double R = 10;
    TestCard t = make_card(R);
    const cv::Mat img = pc::render_exact(t.scene, pc::Kernel::square(0), R);
    const pc::CardFit wrong = pc::measure_card(img, t.corners, pc::Kernel::disk(), pc::PixelFilter::box(), 1.1 * R);
    const pc::CardFit right = pc::measure_card(img, t.corners, pc::Kernel::square(0), pc::PixelFilter::box(), 1.1 * R);
    const double over = wrong.R / R - 1;
    report(wrong.ok() && right.ok() && over >= 0.10 && std::fabs(right.R - R) < 0.02, "disk_model_on_square_overestimates",
           "disk model reads %.3f px (%+.1f %%), square model %.4f px, truth %.0f", wrong.R, 100 * over, right.R, R);
}

void test_filter_matters()
{
    // Spec 2b: leaving the 1-px box out of the model at R = 0.5.  The box adds
    // variance 1/12 px^2; a disk absorbing it reads sqrt(0.25 + 4/12) = 0.76,
    // i.e. about +0.26 (docs/blur-estimator.md: +0.23).  Bound: >= +0.1 px.
    const double R = 0.5;
    TestCard t = make_card(R);
    const cv::Mat img = pc::render_exact(t.scene, pc::Kernel::disk(), R);
    const pc::CardFit point = pc::measure_card(img, t.corners, pc::Kernel::disk(), pc::PixelFilter::point(), 1.1 * R);
    const pc::CardFit box = pc::measure_card(img, t.corners, pc::Kernel::disk(), pc::PixelFilter::box(), 1.1 * R);
    report(point.ok() && box.ok() && point.R - R >= 0.1 && std::fabs(box.R - R) < 0.02, "model_without_box_filter_biased",
           "no filter: %.3f px (%+.3f), box filter: %.4f px, truth %.1f", point.R, point.R - R, box.R, R);
}

void test_gauss_filter()
{
    // A renderer with box (x) Gaussian(0.5 px): box-only model is biased by
    // ~+0.55 px at R = 0.5 (docs/blur-estimator.md); modelling the Gaussian
    // removes it.  Bounds: bias >= 0.3 px without, |error| < 0.02 px with (the
    // exact image's own error is ~0.002 px).
    const double R = 0.5;
    TestCard t = make_card(R);
    const cv::Mat img = pc::render_exact(t.scene, pc::Kernel::disk(), R, 16, 0.5);
    const pc::CardFit box = pc::measure_card(img, t.corners, pc::Kernel::disk(), pc::PixelFilter::box(), 1.1 * R);
    const auto t0 = std::chrono::steady_clock::now();
    const pc::CardFit full =
        pc::measure_card(img, t.corners, pc::Kernel::disk(), pc::PixelFilter::box_gauss(0.5), 1.1 * R);
    const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report(box.ok() && full.ok() && box.R - R >= 0.3 && std::fabs(full.R - R) < 0.02, "gauss_filter_modelled",
           "box-only model %.3f px (%+.3f), box+gauss:0.5 model %.4f px (%.0f ms for 4 edges)", box.R, box.R - R,
           full.R, ms);
}

void test_separable_filters()
{
    // The pixel filters renderers ship by default (docs/pixel-filters.md),
    // on exact images (the filter applied to the 16x (R <= 1) to 4x
    // super-sampled image): R within 0.02 px from 0.5 to 50 px for the disk
    // and for a five-blade polygon, and the box model's error on pbrt's
    // filter at R = 0.5 beside it (it must be large, or the test shows nothing).
    const char* filters[] = {"pbrt", "mitsuba", "cycles", "gaussian:0.7,2.1", "blackman-harris:1"};
    double worst = 0, box_bias = 0;
    std::string where;
    int bad = 0;
    for (const char* ft : filters) {
        pc::PixelFilter f;
        pc::PixelFilter::parse(ft, &f);
        for (int shape = 0; shape < 2; ++shape) {
            const pc::Kernel k = shape == 0 ? pc::Kernel::disk() : pc::Kernel::polygon(5, 0.3);
            for (double R : {0.5, 2.0, 10.0, 50.0}) {
                TestCard t = make_card(R);
                const cv::Mat img = pc::render_exact(t.scene, k, R, f);
                const pc::CardFit c = pc::measure_card(img, t.corners, k, f, 1.1 * R);
                const double e = c.ok() ? std::fabs(c.R - R) : 1e9;
                if (e > worst) {
                    worst = e;
                    where = std::string(ft) + (shape ? " polygon(5)" : " disk") + " R=" + std::to_string(R);
                }
                if (!(e < 0.02)) ++bad;
                if (R == 0.5 && shape == 0 && std::string(ft) == "pbrt") {
                    const pc::CardFit b = pc::measure_card(img, t.corners, k, pc::PixelFilter::box(), 1.1 * R);
                    box_bias = b.ok() ? std::fabs(b.R - R) : 1e9;
                }
            }
        }
    }
    report(bad == 0 && box_bias > 0.1, "default_filters_modelled",
           "worst |R - truth| %.4f px (%s; bound 0.02), %d off; pbrt's filter read with the box model at R = 0.5: off by %.3f px", worst,
           where.c_str(), bad, box_bias);
}

void test_separable_filter_model()
{
    // The tabulated separable ESF against a direct 2-D quadrature of the
    // filter (midpoint rule on 2000 x 2000 cells) at R = 0: 1e-5.
    double worst = 0;
    for (const char* ft : {"pbrt", "cycles"}) {
        pc::PixelFilter f;
        pc::PixelFilter::parse(ft, &f);
        const cv::Point2d n(std::cos(kSlant), std::sin(kSlant));
        const pc::EdgeModel m(pc::Kernel::disk(), f, n);
        for (double s : {-1.2, -0.6, -0.2, 0.0, 0.3, 0.9}) {
            const int N = 2000;
            const double r = f.radius, h = 2 * r / N;
            double acc = 0;
            for (int i = 0; i < N; ++i) {
                const double x = -r + (i + 0.5) * h;
                // mass of y with x nx + y ny <= s: cdf1((s - x nx) / ny)
                acc += f.pdf1(x) * h * f.cdf1((s - x * n.x) / n.y);
            }
            worst = std::max(worst, std::fabs(m(s, 0) - acc));
        }
    }
    report(worst < 1e-5, "separable_filter_esf", "max |table - quadrature| %.2g (bound 1e-5)", worst);
}

void test_two_cards()
{
    // Several cards per image: two cards (radiance 1 and 0.6) at R = 25 px
    // whose sharp images are R_i + R_j + 16 px apart (docs/blur-estimator.md).
    // With dark_band = gap - 1.2 R_neighbour both read R within 0.02 px (as
    // a lone card); with the default band the neighbour's blur enters the
    // band and the reading moves by more (shown, not required).
    const double R = 25, gap = 2 * R + 16;
    TestCard a = make_card(R);
    const double w = 2 * R + 40;
    pc::SynthScene sc = a.scene;
    sc.size.width += static_cast<int>(std::ceil(w + gap));
    std::vector<cv::Point2d> c2 = sc.cards[0].corners;
    const cv::Point2d shift(std::cos(kSlant) * (w + gap), std::sin(kSlant) * (w + gap));
    for (cv::Point2d& p : c2) p += shift;
    sc.cards.push_back({c2, 0.6});
    const pc::Kernel k = pc::Kernel::disk();
    const cv::Mat img = pc::render_exact(sc, k, R);
    std::array<cv::Point2d, 4> b;
    for (int i = 0; i < 4; ++i) b[i] = c2[i];
    const double dark = gap - 1.2 * R;
    const pc::CardFit fa = pc::measure_card(img, a.corners, k, pc::PixelFilter::box(), 1.1 * R, dark);
    const pc::CardFit fb = pc::measure_card(img, b, k, pc::PixelFilter::box(), 1.1 * R, dark);
    const pc::CardFit fd = pc::measure_card(img, a.corners, k, pc::PixelFilter::box(), 1.1 * R);
    report(fa.ok() && fb.ok() && std::fabs(fa.R - R) < 0.02 && std::fabs(fb.R - R) < 0.02, "two_cards_one_image",
           "card 1 %.4f px, card 2 %.4f px (truth %.0f); default band near the neighbour: %.4f px", fa.R, fb.R, R, fd.R);
}

void test_robust_start()
{
    // The start matters little: R_guess from 0.6 R to 1.6 R, the card's
    // geometry off by 0.7 px, and a dark card on a bright background all give
    // R within 0.02 px (exact image, R = 10).
    const double R = 10;
    TestCard t = make_card(R, 0.8, 0.1);
    const pc::Kernel k = pc::Kernel::polygon(6, 0);
    const cv::Mat img = pc::render_exact(t.scene, k, R);
    std::array<cv::Point2d, 4> off = t.corners;
    for (cv::Point2d& p : off) p += cv::Point2d(0.7, -0.4);
    double worst = 0;
    bool ok = true;
    for (double g : {0.6, 1.0, 1.6}) {
        const pc::CardFit a = pc::measure_card(img, t.corners, k, pc::PixelFilter::box(), g * R);
        const pc::CardFit b = pc::measure_card(img, off, k, pc::PixelFilter::box(), g * R);
        ok = ok && a.ok() && b.ok();
        worst = std::max({worst, std::fabs(a.R - R), std::fabs(b.R - R)});
    }
    report(ok && worst < 0.02, "robust_to_start_and_geometry", "max |R err| %.4f px over guesses 0.6R..1.6R, 0.7 px offset, dark card",
           worst);
}

void test_in_focus()
{
    // An in-focus card (R = 0) measures the filter alone: R2 near 0.  The
    // exact image is exact at R = 0, so R stays below 0.05 px (R is biased
    // upward near 0; R2 is the quantity to compare).
    TestCard t = make_card(0.0);
    const cv::Mat img = pc::render_exact(t.scene, pc::Kernel::disk(), 0.0);
    const pc::CardFit f = pc::measure_card(img, t.corners, pc::Kernel::disk(), pc::PixelFilter::box(), 0.0);
    report(f.ok() && all_finite(f) && f.R < 0.05, "in_focus_card", "R = %.4f px, R2 = %.2g px^2", f.R, f.edges[0].R2);
}

void test_unbiased_at_zero()
{
    // Monte-Carlo images of an in-focus card (R = 0) and of two slightly
    // blurred ones, 48 seeds each at 4 spp (noisy on purpose).  The fit does
    // not hold R^2 at 0, so:
    //  * the mean signed reading at R = 0 is within 3 standard errors of the
    //    mean of 0 (a fit clamped at R^2 >= 0 reads every noisy edge >= 0,
    //    and its mean sits many standard errors above 0);
    //  * z = (R2 - R^2) / R2_se, the reading's distance from the truth in its
    //    own standard errors, has spread 1 within the sampling error of 48
    //    seeds (0.75 .. 1.35) and |z| <= 3 for at least 46 of 48 (99.7 %
    //    expected for a normal z): the standard error is honest at 0 too.
    const int seeds = 48;
    bool ok = true;
    std::string detail;
    for (double R : {0.0, 0.5, 2.0}) {
        TestCard t = make_card(R);
        const pc::Kernel k = pc::Kernel::disk();
        std::vector<double> readings;
        double zsum2 = 0;
        int within3 = 0;
        for (int s = 0; s < seeds; ++s) {
            const cv::Mat img = pc::render_mc(t.scene, k, R, pc::PixelFilter::box(), 4, 7000 + s);
            const pc::CardFit f = pc::measure_card(img, t.corners, k, pc::PixelFilter::box(), R);
            if (!f.ok() || !all_finite(f) || !(f.R2_se > 0)) continue;
            readings.push_back(f.R);
            const double z = (f.R2 - R * R) / f.R2_se;
            zsum2 += z * z;
            within3 += std::fabs(z) <= 3;
        }
        const int fits = static_cast<int>(readings.size());
        const double mean = fits ? mean_of(readings) : NAN, sd = fits > 1 ? sd_of(readings) : NAN;
        const double zsd = std::sqrt(zsum2 / fits);
        const bool this_ok = fits == seeds && zsd > 0.75 && zsd < 1.35 && within3 >= seeds - 2 &&
                             (R > 0 || std::fabs(mean) < 3 * sd / std::sqrt(fits));
        ok = ok && this_ok;
        char buf[200];
        std::snprintf(buf, sizeof buf, "%sR=%.1f: mean %+.4f (sd %.4f), z spread %.2f, |z|<=3 %d/%d", detail.empty() ? "" : "; ",
                      R, mean, sd, zsd, within3, fits);
        detail += buf;
    }
    report(ok, "unbiased_at_zero_and_honest_errors", "%s", detail.c_str());
}

void test_card_weights()
{
    // A card's R^2 weighs its edges by their lengths in the fit.  The cards
    // here (2R + 40 px wide, 2R + 110 px tall, 1.2 R_guess + 10 px dropped
    // at each corner) keep about 20 rows on each short side against 90 on
    // each long one, and an edge's variance of R^2 goes at least as 1 /
    // length, so equal weights make the card noisier than its long pair
    // alone: (s_L^2 + s_S^2) / 8 = 0.69 s_L^2 for s_S^2 = 4.5 s_L^2, against
    // s_L^2 / 2; the length weights give 1 / (2 / s_L^2 + 2 / s_S^2) =
    // 0.41 s_L^2.  Over 48 Monte-Carlo images (16 spp) at R = 0, 0.5 and 2:
    //  * the card's R^2 scatters less than 0.9 times the equal-weight mean of
    //    the same four fits (measured 0.48, 0.68, 0.83; equal weights are 1);
    //  * at R > 0 its reported standard error is below the long pair's
    //    (0.90, 0.91; equal weights 1.15, 1.18) and its scatter within 1.1
    //    times the long pair's (0.97, 0.86; equal weights 1.43, 1.03).
    // At R = 0 the short sides are worse than 1 / length says (variance 8 to
    // 19 times the long sides') and the long pair alone scatters less than
    // the card (1.27); the weights do not follow that, since the fits' own
    // error bars move with the reading there (weighting by them reads
    // -0.057 px of CoC on average at 16 spp).  The same images give every
    // figure, so the ratios are far steadier than the scatters.
    const int seeds = 48;
    bool ok = true;
    std::string detail;
    for (double R : {0.0, 0.5, 2.0}) {
        TestCard t = make_card(R);
        const pc::Kernel k = pc::Kernel::disk();
        std::vector<double> card, equal, pair;
        double card_se = 0, pair_se = 0;
        for (int s = 0; s < seeds; ++s) {
            const cv::Mat img = pc::render_mc(t.scene, k, R, pc::PixelFilter::box(), 16, 11000 + s);
            const pc::CardFit f = pc::measure_card(img, t.corners, k, pc::PixelFilter::box(), 1.1 * R);
            ok = ok && f.ok();
            // the comparisons need all four edges; at R = 0 a short edge now
            // and then stops at the iteration limit (4 of these 48 images)
            if (!f.ok() || f.edges_used != 4) continue;
            // the long pair: the one whose edges keep more pixels
            const int lp = f.edges[0].pixels > f.edges[1].pixels ? 0 : 1;
            const pc::EdgeFit &a = f.edges[lp], &b = f.edges[lp + 2];
            card.push_back(f.R2);
            equal.push_back(0.25 * (f.edges[0].R2 + f.edges[1].R2 + f.edges[2].R2 + f.edges[3].R2));
            pair.push_back(0.5 * (a.R2 + b.R2));
            card_se += f.R2_se;
            pair_se += 0.5 * std::sqrt(a.R2_se_hc * a.R2_se_hc + b.R2_se_hc * b.R2_se_hc);
        }
        if (card.size() < 3) {
            ok = false;
            continue;
        }
        const double to_equal = sd_of(card) / sd_of(equal), to_pair = sd_of(card) / sd_of(pair), se_ratio = card_se / pair_se;
        ok = ok && card.size() >= static_cast<size_t>(seeds) - 6 && to_equal < 0.9 &&
             (R == 0 || (to_pair < 1.1 && se_ratio < 1));
        char buf[200];
        std::snprintf(buf, sizeof buf, "%sR=%.1f: %.2f, %.2f, se %.2f (%zu fits)", detail.empty() ? "" : "; ", R, to_equal,
                      to_pair, se_ratio, card.size());
        detail += buf;
    }
    report(ok, "card_weights_edges_by_length", "card scatter against equal weights, against the long pair, se against the long pair's: %s",
           detail.c_str());
}

void test_monte_carlo_errors()
{
    // Spec 3: 16-spp Monte-Carlo images, R = 5, ten seeds.  The scatter of the
    // card's R over seeds against the reported standard error, and the mean
    // against the truth.
    //  * sqrt(R/(L N)) from docs/blur-estimator.md predicts ~0.07 px per long edge.
    //  * With ten seeds the sample sd is itself uncertain by ~25 %, so "within
    //    a factor 2" has room; the sandwich error (used by CardFit) should sit
    //    near 1, the classic sigma^2 (J^T J)^-1 lower: Monte-Carlo noise lives
    //    only where 0 < Ebar < 1, the flat pixels of the band carry none, and
    //    RSS/(n - p) averages over both.  (Over 400 seeds the ratios to the
    //    scatter were 1.00 for the sandwich and 0.69 for the classic error.)
    //  * Mean within 3 standard errors of the mean (sd / sqrt(10)).
    const double R = 5;
    const int seeds = 10;
    TestCard t = make_card(R);
    const pc::Kernel k = pc::Kernel::disk();
    std::vector<double> card_R, card_se;
    std::vector<double> edge_dev[4];
    double classic_se = 0, hc_se = 0;
    int edges = 0;
    bool ok = true;
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < seeds; ++s) {
        const cv::Mat img = pc::render_mc(t.scene, k, R, pc::PixelFilter::box(), 16, 9000 + s);
        const pc::CardFit f = pc::measure_card(img, t.corners, k, pc::PixelFilter::box(), 1.1 * R);
        ok = ok && f.ok() && all_finite(f);
        card_R.push_back(f.R);
        card_se.push_back(f.R_se);
        for (int e = 0; e < 4; ++e) {
            edge_dev[e].push_back(f.edges[e].R);
            if (e % 2 == 0) {  // the long edges (64+ rows), where the statistics are best
                classic_se += f.edges[e].R_se;
                hc_se += f.edges[e].R_se_hc;
                ++edges;
            }
        }
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double m = mean_of(card_R), scatter = sd_of(card_R), se = mean_of(card_se);
    // pooled per-edge scatter of the two long edges (18 degrees of freedom)
    const double edge_scatter = std::sqrt(0.5 * (sd_of(edge_dev[0]) * sd_of(edge_dev[0]) + sd_of(edge_dev[2]) * sd_of(edge_dev[2])));
    const double r_card = se / scatter, r_hc = hc_se / edges / edge_scatter, r_classic = classic_se / edges / edge_scatter;
    const double se_mean = scatter / std::sqrt(seeds);
    ok = ok && r_card > 0.5 && r_card < 2 && r_hc > 0.5 && r_hc < 2 && r_classic > 0.5 && r_classic < 2 &&
         std::fabs(m - R) < 3 * se_mean;
    report(ok, "monte_carlo_standard_errors",
           "card: mean %.4f (err %+.4f, 3 se_mean %.4f), scatter %.4f, reported se %.4f (ratio %.2f); long edges: "
           "scatter %.4f, se_hc ratio %.2f, classic se ratio %.2f; %.1f s",
           m, m - R, 3 * se_mean, scatter, se, r_card, edge_scatter, r_hc, r_classic, sec);
}

void test_degenerate()
{
    // Spec 4: degenerate inputs give an error status and finite numbers.
    TestCard t = make_card(5);
    const pc::Kernel k = pc::Kernel::disk();
    const pc::PixelFilter f = pc::PixelFilter::box();
    const cv::Mat good = pc::render_exact(t.scene, k, 5);
    struct Case {
        const char* name;
        pc::CardFit fit;
        pc::FitStatus want;
    };
    std::vector<Case> cases;
    cases.push_back({"empty image", pc::measure_card(cv::Mat(), t.corners, k, f, 5), pc::FitStatus::bad_input});
    std::array<cv::Point2d, 4> away = t.corners;
    for (cv::Point2d& p : away) p += cv::Point2d(5000, 0);
    cases.push_back({"card off-image", pc::measure_card(good, away, k, f, 5), pc::FitStatus::too_few_pixels});
    for (cv::Point2d& p : away) p += cv::Point2d(-4e12, 3e12);
    cases.push_back({"card far off-image", pc::measure_card(good, away, k, f, 5), pc::FitStatus::too_few_pixels});
    cases.push_back({"flat image", pc::measure_card(cv::Mat(good.size(), CV_32F, cv::Scalar(0.3)), t.corners, k, f, 5),
                     pc::FitStatus::flat});
    cv::Mat noise(good.size(), CV_32F);
    cv::RNG rng(12345);
    rng.fill(noise, cv::RNG::NORMAL, 0.5, 0.05);
    cases.push_back({"noise only", pc::measure_card(noise, t.corners, k, f, 5), pc::FitStatus::flat});
    cases.push_back({"all NaN", pc::measure_card(cv::Mat(good.size(), CV_32F, cv::Scalar(NAN)), t.corners, k, f, 5),
                     pc::FitStatus::too_few_pixels});
    cases.push_back({"3-channel image", pc::measure_card(cv::Mat(good.size(), CV_32FC3, cv::Scalar::all(0)), t.corners, k, f, 5),
                     pc::FitStatus::bad_input});
    cases.push_back({"2-gon kernel", pc::measure_card(good, t.corners, pc::Kernel::polygon(2), f, 5), pc::FitStatus::bad_input});
    cases.push_back({"NaN R_guess", pc::measure_card(good, t.corners, k, f, NAN), pc::FitStatus::bad_input});
    std::array<cv::Point2d, 4> collapsed;
    collapsed.fill(t.corners[0]);
    cases.push_back({"collapsed corners", pc::measure_card(good, collapsed, k, f, 5), pc::FitStatus::bad_input});
    int bad = 0;
    std::string which;
    for (const Case& c : cases) {
        const bool good_case = c.fit.status == c.want && !c.fit.ok() && !c.fit.message.empty() && all_finite(c.fit);
        if (!good_case) {
            ++bad;
            which += std::string(" ") + c.name + "->" + pc::status_string(c.fit.status);
        }
    }
    // A single edge with too little image under it.
    pc::EdgeSpec es;
    es.p0 = {10, 10};
    es.p1 = {10, 12};
    const pc::EdgeFit e = pc::fit_edge(good, es, k, f, 5);
    if (e.ok() || !all_finite(e)) {
        ++bad;
        which += " short edge";
    }
    report(bad == 0, "degenerate_inputs", "%zu cases, %d wrong%s", cases.size() + 1, bad, which.c_str());
}

}  // namespace

int main()
{
    const auto t0 = std::chrono::steady_clock::now();
    test_filter_parse();
    test_square_esf_closed_form();
    test_lsf_variance();
    test_model_box_exact();
    test_model_gauss();
    test_model_derivatives();
    test_synth_exact_geometry();
    test_synth_flux();
    test_exact_recovery();
    test_shape_matters();
    test_filter_matters();
    test_gauss_filter();
    test_separable_filter_model();
    test_separable_filters();
    test_two_cards();
    test_robust_start();
    test_in_focus();
    test_unbiased_at_zero();
    test_card_weights();
    test_monte_carlo_errors();
    test_degenerate();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("estimator tests: %d passed, %d failed (%.1f s)\n", g_passed, g_failed, sec);
    return g_failed == 0 ? 0 : 1;
}
