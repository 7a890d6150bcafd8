#include "edgefit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pc {

namespace {

constexpr int kParams = 5;      // delta, dtheta, R^2, lo, hi
constexpr int kMinPixels = 40;  // a band narrower than this cannot constrain 5 parameters
// dEbar/d(R^2) = dEbar/dR / 2R is taken at R >= kRfloor: at R = 0 it is the
// limit, a finite curvature term, and 1e-3 px is indistinguishable from it.
constexpr double kRfloor = 1e-3;

struct Pixel {
    double x, y;  // centre minus segment midpoint, px
    double v;     // value
};

bool finite(double x) { return std::isfinite(x); }

double median(std::vector<double> v)
{
    if (v.empty()) return 0;
    const size_t h = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + h, v.end());
    return v[h];
}

double mad(const std::vector<double>& v, double m)
{
    std::vector<double> d;
    d.reserve(v.size());
    for (double x : v) d.push_back(std::fabs(x - m));
    return median(d);
}

// The parameter vector and its derived quantities.
struct Params {
    double x[kParams];
    double delta() const { return x[0]; }
    double dtheta() const { return x[1]; }
    double v() const { return x[2]; }
    double lo() const { return x[3]; }
    double hi() const { return x[4]; }
};

cv::Point2d rotate(cv::Point2d n, double a)
{
    const double c = std::cos(a), s = std::sin(a);
    return {c * n.x - s * n.y, s * n.x + c * n.y};
}

// The signed square root: the radius whose square, with v's sign, is v.
double signed_root(double v) { return std::copysign(std::sqrt(std::fabs(v)), v); }

// The model and its Jacobian at one pixel.  v = x[2] is the blur's R^2 and
// is not held at 0: for v < 0 the profile is the reflection of the blurred
// one about the unblurred one, Ebar(s; v) = 2 Ebar(s; 0) - Ebar(s; sqrt(-v)),
// an edge sharper than the pixel filter alone.  No image shows that, but
// noise does: with it, symmetric noise moves v to either side of 0 alike,
// so an in-focus edge reads v ~ 0 on average instead of piling up above 0
// (docs/blur-estimator.md: how skewed render noise still shifts it a little).  The model is continuous in v, and dEbar/dv at
// -v equals that at v.
struct PixelModel {
    double m;                // model value
    double r;                // residual, data - model
    double J[kParams];       // d model / d params
};

struct Problem {
    const std::vector<Pixel>* px;
    const Kernel* kernel;
    const PixelFilter* filter;
    cv::Point2d n0;

    template <class F>
    void for_each_pixel(const Params& p, bool jacobian, F&& f) const
    {
        const cv::Point2d n = rotate(n0, p.dtheta());
        const cv::Point2d nt(-n.y, n.x);  // dn/dtheta
        const EdgeModel model(*kernel, *filter, n);
        const bool sharper = p.v() < 0;
        const double R = std::sqrt(std::fabs(p.v()));
        const double Rd = std::max(R, kRfloor);
        const double c = p.hi() - p.lo();
        for (const Pixel& q : *px) {
            const double s = q.x * n.x + q.y * n.y - p.delta();
            EdgeModel::Value e = model.eval(s, R);
            if (sharper) {
                const EdgeModel::Value e0 = model.eval(s, 0);
                e.E = 2 * e0.E - e.E;
                e.dE_ds = 2 * e0.dE_ds - e.dE_ds;
            }
            PixelModel pm;
            pm.m = p.lo() + c * e.E;
            pm.r = q.v - pm.m;
            if (jacobian) {
                const double dER = Rd == R ? e.dE_dR : model.eval(s, Rd).dE_dR;
                pm.J[0] = -c * e.dE_ds;
                pm.J[1] = c * e.dE_ds * (q.x * nt.x + q.y * nt.y);
                pm.J[2] = c * dER / (2 * Rd);
                pm.J[3] = 1 - e.E;
                pm.J[4] = e.E;
            }
            f(pm);
        }
    }

    // RSS at p; with A, g: J^T J and J^T r (J = d model / d params, r = data - model).
    double evaluate(const Params& p, cv::Matx<double, kParams, kParams>* A, cv::Vec<double, kParams>* g) const
    {
        if (A) *A = cv::Matx<double, kParams, kParams>::zeros();
        if (g) *g = cv::Vec<double, kParams>::all(0);
        double rss = 0;
        for_each_pixel(p, A != nullptr, [&](const PixelModel& pm) {
            rss += pm.r * pm.r;
            if (!A) return;
            for (int a = 0; a < kParams; ++a) {
                (*g)[a] += pm.J[a] * pm.r;
                for (int b = 0; b <= a; ++b) (*A)(a, b) += pm.J[a] * pm.J[b];
            }
        });
        if (A)
            for (int a = 0; a < kParams; ++a)
                for (int b = a + 1; b < kParams; ++b) (*A)(a, b) = (*A)(b, a);
        return rss;
    }

    // Meat of the sandwich covariance: sum r_i^2 J_i^T J_i.
    cv::Matx<double, kParams, kParams> meat(const Params& p) const
    {
        cv::Matx<double, kParams, kParams> M = cv::Matx<double, kParams, kParams>::zeros();
        for_each_pixel(p, true, [&](const PixelModel& pm) {
            for (int a = 0; a < kParams; ++a)
                for (int b = 0; b < kParams; ++b) M(a, b) += pm.r * pm.r * pm.J[a] * pm.J[b];
        });
        return M;
    }
};

// Standard error of the signed radius g(v) = sign(v) sqrt(|v|) from that of
// v: half the width of the interval v +- se_v mapped through g.  It is
// se_v / 2R while R^2 >> se_v, and sqrt(se_v) at v = 0, where g is not
// differentiable and the delta method would say infinity.
double se_radius(double v, double se_v)
{
    if (!(se_v > 0)) return 0;
    return 0.5 * (signed_root(v + se_v) - signed_root(v - se_v));
}

EdgeFit failure(FitStatus s, const std::string& why)
{
    EdgeFit f;
    f.status = s;
    f.message = why;
    return f;
}

}  // namespace

const char* status_string(FitStatus s)
{
    switch (s) {
    case FitStatus::ok: return "ok";
    case FitStatus::bad_input: return "bad input";
    case FitStatus::too_few_pixels: return "too few pixels";
    case FitStatus::flat: return "flat band (no edge)";
    case FitStatus::singular: return "singular fit";
    case FitStatus::not_converged: return "not converged";
    }
    return "unknown";
}

EdgeFit fit_edge(const cv::Mat& image, const EdgeSpec& spec, const Kernel& kernel, const PixelFilter& filter,
                 double R_guess)
{
    if (image.empty()) return failure(FitStatus::bad_input, "empty image");
    if (image.channels() != 1 || (image.depth() != CV_32F && image.depth() != CV_64F))
        return failure(FitStatus::bad_input, "image must be single-channel CV_32F or CV_64F");
    if (!kernel.valid()) return failure(FitStatus::bad_input, "invalid kernel");
    if (!filter.valid()) return failure(FitStatus::bad_input, "invalid pixel filter");
    if (!finite(R_guess) || R_guess < 0) return failure(FitStatus::bad_input, "R_guess must be finite and >= 0");
    if (!finite(spec.p0.x) || !finite(spec.p0.y) || !finite(spec.p1.x) || !finite(spec.p1.y))
        return failure(FitStatus::bad_input, "edge end points must be finite");
    if (!finite(spec.corner_margin) || !finite(spec.band) || !finite(spec.band_bright) ||
        !finite(spec.band_dark))
        return failure(FitStatus::bad_input, "margin and band must be finite");
    const cv::Point2d dp = spec.p1 - spec.p0;
    const double L = std::hypot(dp.x, dp.y);
    if (!(L > 0)) return failure(FitStatus::bad_input, "edge end points coincide");
    const cv::Point2d d = dp * (1 / L);
    const cv::Point2d n0(d.y, -d.x);
    const cv::Point2d mid = 0.5 * (spec.p0 + spec.p1);
    // the kernel's reach along the edge and across it, in units of R
    const double e_t = std::max(kernel.extent(d), kernel.extent(-d));
    const double e_n = std::max(kernel.extent(n0), kernel.extent(-n0));
    const double margin = spec.corner_margin >= 0 ? spec.corner_margin : 1.2 * e_t * R_guess + 10;
    const double band = spec.band > 0 ? spec.band : 1.5 * e_n * R_guess + 8;
    const double band_b = spec.band_bright > 0 ? std::min(band, spec.band_bright) : band;
    const double band_d = spec.band_dark > 0 ? std::min(band, spec.band_dark) : band;
    const double t0 = margin, t1 = L - margin;
    if (!(t1 > t0)) return failure(FitStatus::too_few_pixels, "edge shorter than twice the corner margin");

    // The band's pixels: projection on the edge within [t0, t1], distance from
    // the line within band.
    std::vector<Pixel> px;
    {
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
        for (double t : {t0, t1})
            for (double o : {-band_d, band_b}) {
                const cv::Point2d c = spec.p0 + d * t + n0 * o;
                xmin = std::min(xmin, c.x);
                xmax = std::max(xmax, c.x);
                ymin = std::min(ymin, c.y);
                ymax = std::max(ymax, c.y);
            }
        // clamped in double before the cast: a card far off the image must not overflow an int
        auto clampi = [](double x, int hi) { return static_cast<int>(std::max(-1.0, std::min(static_cast<double>(hi), x))); };
        const int i0 = clampi(std::floor(xmin - 0.5), image.cols), i1 = clampi(std::ceil(xmax), image.cols - 1);
        const int j0 = clampi(std::floor(ymin - 0.5), image.rows), j1 = clampi(std::ceil(ymax), image.rows - 1);
        for (int j = std::max(j0, 0); j <= j1; ++j)
            for (int i = std::max(i0, 0); i <= i1; ++i) {
                const cv::Point2d c(i + 0.5, j + 0.5);
                const double t = (c - spec.p0).dot(d);
                const double o = (c - mid).dot(n0);
                if (t < t0 || t > t1 || o < -band_d || o > band_b) continue;
                const double v = image.depth() == CV_32F ? image.at<float>(j, i) : image.at<double>(j, i);
                if (!finite(v)) continue;
                px.push_back({c.x - mid.x, c.y - mid.y, v});
            }
    }
    if (static_cast<int>(px.size()) < kMinPixels)
        return failure(FitStatus::too_few_pixels,
                       std::to_string(px.size()) + " usable pixels in the band (need " +
                           std::to_string(kMinPixels) + ")");

    // Start: levels from the flat parts of the band, offset from the area
    // identity int (Ebar(s) - step(s)) ds = 0 (kernel and filter have zero mean).
    const EdgeModel start_model(kernel, filter, n0);
    const double reach0 = start_model.reach(R_guess) + 1;
    std::vector<double> dark, bright, all_dark, all_bright;
    double omin = 1e300, omax = -1e300;
    for (const Pixel& q : px) {
        const double o = q.x * n0.x + q.y * n0.y;
        omin = std::min(omin, o);
        omax = std::max(omax, o);
        (o < 0 ? all_dark : all_bright).push_back(q.v);
        if (o < -reach0) dark.push_back(q.v);
        if (o > reach0) bright.push_back(q.v);
    }
    if (dark.size() < 5) dark = all_dark;
    if (bright.size() < 5) bright = all_bright;
    if (dark.empty() || bright.empty())
        return failure(FitStatus::too_few_pixels, "the band does not reach both sides of the edge");
    const double lo0 = median(dark), hi0 = median(bright);
    const double noise = 1.4826 * std::max(mad(dark, lo0), mad(bright, hi0));
    const double contrast = hi0 - lo0;
    const double level = std::max(std::fabs(lo0), std::fabs(hi0));
    const double contrast_se = 1.25 * noise * std::sqrt(1.0 / dark.size() + 1.0 / bright.size());
    if (!(std::fabs(contrast) > 1e-9 * level) || !(std::fabs(contrast) > 5 * contrast_se) ||
        !(std::fabs(contrast) > 1e-300))
        return failure(FitStatus::flat, "no edge: the two sides of the band differ by " + std::to_string(contrast));

    double area = 0;
    for (const Pixel& q : px) {
        const double o = q.x * n0.x + q.y * n0.y;
        area += (q.v - lo0) / contrast - (o > 0 ? 1.0 : (o < 0 ? 0.0 : 0.5));
    }
    const double density = px.size() / std::max(1e-9, omax - omin);  // pixels per px of s
    double delta0 = -area / density;
    delta0 = std::max(-0.5 * band_d, std::min(0.5 * band_b, delta0));

    const Problem prob{&px, &kernel, &filter, n0};
    Params p{{delta0, 0.0, std::max(R_guess, 0.25) * std::max(R_guess, 0.25), lo0, hi0}};
    cv::Matx<double, kParams, kParams> A;
    cv::Vec<double, kParams> g;
    double rss = prob.evaluate(p, &A, &g);
    double lambda = 1e-3;
    const double half_len = 0.5 * (t1 - t0);
    bool converged = false;
    int it = 0;
    // Converged when the undamped (Gauss-Newton) step is negligible: < 1e-7 px
    // in delta, R and the edge ends' positions, < 1e-8 of the contrast in levels.
    auto negligible = [&](const cv::Vec<double, kParams>& st) {
        const double Rp = signed_root(p.v());
        const double Rq = signed_root(p.v() + st[2]);
        const double c = std::fabs(p.hi() - p.lo());
        return std::fabs(st[0]) < 1e-7 && std::fabs(st[1]) * half_len < 1e-7 && std::fabs(Rq - Rp) < 1e-7 * (1 + std::fabs(Rp)) &&
               std::fabs(st[3]) < 1e-8 * c && std::fabs(st[4]) < 1e-8 * c;
    };
    for (; it < spec.max_iterations && !converged; ++it) {
        {
            cv::Vec<double, kParams> gn;
            if (cv::solve(A, g, gn, cv::DECOMP_CHOLESKY) && negligible(gn)) {
                converged = true;
                break;
            }
        }
        bool accepted = false;
        for (int tries = 0; tries < 30 && !accepted; ++tries) {
            cv::Matx<double, kParams, kParams> Al = A;
            for (int a = 0; a < kParams; ++a) Al(a, a) += lambda * A(a, a) + 1e-300;
            cv::Vec<double, kParams> step;
            if (!cv::solve(Al, g, step, cv::DECOMP_CHOLESKY)) cv::solve(Al, g, step, cv::DECOMP_SVD);
            Params q = p;
            for (int a = 0; a < kParams; ++a) q.x[a] += step[a];
            bool finite_step = true;
            for (int a = 0; a < kParams; ++a) finite_step = finite_step && finite(q.x[a]);
            if (!finite_step) {
                lambda *= 10;
                continue;
            }
            const double rss_q = prob.evaluate(q, nullptr, nullptr);
            if (finite(rss_q) && rss_q < rss) {
                const bool flat_rss = rss - rss_q <= 1e-12 * rss && lambda <= 1e-2;
                p = q;
                rss = prob.evaluate(p, &A, &g);
                lambda = std::max(lambda / 10, 1e-9);
                accepted = true;
                converged = flat_rss;
            } else {
                lambda *= 10;
                if (lambda > 1e12) break;
            }
        }
        // No step lowers the RSS even when tiny: at the minimum to rounding.
        if (!accepted) converged = true;
    }

    EdgeFit f;
    f.converged = converged;
    f.iterations = it;
    f.pixels = static_cast<int>(px.size());
    f.length = t1 - t0;
    f.R2 = p.v();
    f.R = signed_root(p.v());
    f.delta = p.delta();
    f.dtheta = p.dtheta();
    f.lo = p.lo();
    f.hi = p.hi();
    f.rms = std::sqrt(rss / px.size());
    f.normal = rotate(n0, p.dtheta());

    // Covariances: sigma^2 (J^T J)^-1 and the sandwich (J^T J)^-1 M (J^T J)^-1 n/(n-p).
    bool singular = false;
    {
        cv::Matx<double, kParams, kParams> S;  // Jacobi-scaled, to judge the conditioning
        cv::Vec<double, kParams> dsc;
        for (int a = 0; a < kParams; ++a) {
            dsc[a] = A(a, a) > 0 ? 1 / std::sqrt(A(a, a)) : 0;
            if (!(A(a, a) > 0)) singular = true;
        }
        for (int a = 0; a < kParams; ++a)
            for (int b = 0; b < kParams; ++b) S(a, b) = A(a, b) * dsc[a] * dsc[b];
        cv::Matx<double, kParams, 1> ev;
        cv::eigen(S, ev);
        if (!(ev(kParams - 1) > 1e-12 * ev(0))) singular = true;
    }
    const int n = f.pixels;
    if (!singular) {
        cv::Matx<double, kParams, kParams> Ai;
        cv::invert(A, Ai, cv::DECOMP_SVD);
        const double s2 = rss / (n - kParams);
        const cv::Matx<double, kParams, kParams> M = prob.meat(p);
        const cv::Matx<double, kParams, kParams> H = Ai * M * Ai * (static_cast<double>(n) / (n - kParams));
        auto se = [](double var) { return var > 0 && finite(var) ? std::sqrt(var) : 0.0; };
        f.delta_se = se(s2 * Ai(0, 0));
        f.dtheta_se = se(s2 * Ai(1, 1));
        f.R2_se = se(s2 * Ai(2, 2));
        f.R2_se_hc = se(H(2, 2));
        f.R_se = se_radius(f.R2, f.R2_se);
        f.R_se_hc = se_radius(f.R2, f.R2_se_hc);
    }

    bool all_finite = true;
    for (double x : {f.R, f.R_se, f.R_se_hc, f.R2, f.R2_se, f.R2_se_hc, f.delta, f.delta_se, f.dtheta, f.dtheta_se,
                     f.lo, f.hi, f.rms, f.normal.x, f.normal.y})
        all_finite = all_finite && finite(x);
    if (!all_finite) return failure(FitStatus::singular, "the fit produced non-finite numbers");
    if (singular) {
        f.status = FitStatus::singular;
        f.message = "singular normal equations: the band does not constrain every parameter";
    } else if (!converged) {
        f.status = FitStatus::not_converged;
        f.message = "no convergence in " + std::to_string(spec.max_iterations) + " iterations";
    } else {
        f.status = FitStatus::ok;
    }
    return f;
}

CardFit measure_card(const cv::Mat& image, const std::array<cv::Point2d, 4>& corners, const Kernel& kernel,
                     const PixelFilter& filter, double R_guess, double dark_band)
{
    CardFit cf;
    double a2 = 0;
    bool fin = true;
    for (int k = 0; k < 4; ++k) {  // shoelace about corner 0, free of cancellation far from the origin
        const cv::Point2d p = corners[k] - corners[0], q = corners[(k + 1) % 4] - corners[0];
        fin = fin && finite(corners[k].x) && finite(corners[k].y);
        a2 += p.x * q.y - q.x * p.y;
    }
    if (!fin || !(std::fabs(a2) > 0)) {
        cf.message = "card corners must be finite and enclose an area";
        for (EdgeFit& e : cf.edges) e = failure(FitStatus::bad_input, cf.message);
        return cf;
    }
    // EdgeSpec wants the card on the side of (d.y, -d.x): a negative shoelace
    // sum (counter-clockwise on screen) gives that for corner k -> k+1.
    const bool keep = a2 < 0;
    for (int k = 0; k < 4; ++k) {
        EdgeSpec es;
        es.p0 = keep ? corners[k] : corners[(k + 1) % 4];
        es.p1 = keep ? corners[(k + 1) % 4] : corners[k];
        // half the card's width across this edge: the opposite edge's midpoint's distance
        const cv::Point2d d = es.p1 - es.p0;
        const double len = std::hypot(d.x, d.y);
        const cv::Point2d mo = 0.5 * (corners[(k + 2) % 4] + corners[(k + 3) % 4]);
        if (len > 0) es.band_bright = 0.5 * std::fabs((mo - es.p0).dot(cv::Point2d(d.y, -d.x))) / len;
        if (dark_band > 0 && std::isfinite(dark_band)) es.band_dark = dark_band;
        cf.edges[k] = fit_edge(image, es, kernel, filter, R_guess);
    }
    // Pairs of opposite edges, then the two pairs: means of the signed R^2
    // weighted by the edges' lengths in the fit, errors propagated.  An
    // edge's variance of R^2 goes as 1 / length where the edges see the same
    // profile and noise, so these are inverse-variance weights that do not
    // use the fits' own error bars, which are noisy and near R^2 = 0 vary
    // with the reading itself.  Equal weights let the short sides of a tall
    // card (a quarter of the long sides' rows or fewer on the ladder)
    // dominate its noise.  Averaging R^2
    // rather than R keeps the card's reading unbiased where R^2 is, at 0 too
    // (docs/blur-estimator.md).
    double sumW = 0, sumV = 0, sumVar = 0;
    int pairs = 0;
    for (int pr = 0; pr < 2; ++pr) {
        double w = 0, wv = 0, wvar = 0;
        for (const EdgeFit* e : {&cf.edges[pr], &cf.edges[pr + 2]})
            if (e->ok()) {
                w += e->length;
                wv += e->length * e->R2;
                wvar += e->length * e->length * e->R2_se_hc * e->R2_se_hc;
            }
        if (!(w > 0)) continue;
        const double v = wv / w, se = std::sqrt(wvar) / w;
        cf.pair_R[pr] = signed_root(v);
        cf.pair_se[pr] = se_radius(v, se);
        ++pairs;
        sumW += w;
        sumV += w * v;
        sumVar += w * w * se * se;
    }
    for (const EdgeFit& e : cf.edges) cf.edges_used += e.ok() ? 1 : 0;
    if (pairs == 0) {
        cf.status = cf.edges[0].status;
        cf.message = "no edge could be fitted; edge 0: " + cf.edges[0].message;
        return cf;
    }
    cf.R2 = sumV / sumW;
    cf.R2_se = std::sqrt(sumVar) / sumW;
    cf.R = signed_root(cf.R2);
    cf.R_se = se_radius(cf.R2, cf.R2_se);
    for (const EdgeFit& e : cf.edges)
        if (e.ok() && e.R2_se_hc > 0)
            cf.chi2 += (e.R2 - cf.R2) * (e.R2 - cf.R2) / (e.R2_se_hc * e.R2_se_hc);
    cf.status = FitStatus::ok;
    return cf;
}

}  // namespace pc
