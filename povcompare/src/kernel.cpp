#include "kernel.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace pc {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxVertices = 256;
// R at or below this is treated as 0: Ebar then differs from the filter's ESF
// by O(R^2) < 1e-24.
constexpr double kTinyR = 1e-12;
// A projected box side below kThinBox * (other side) is treated as 0; Ebar
// moves by at most kThinBox / 8 (see kernel.hpp).
constexpr double kThinBox = 4e-6;
// Gaussians narrower than this (px) are ignored (header: PixelFilter).
constexpr double kMinSigma = 1e-3;
// Gaussian filter window half-width beyond the box: 6 sigma, tail < 1e-9.
constexpr double kGaussWindow = 6.0;

// 6-point Gauss-Legendre on [-1, 1].
constexpr double kGL6x[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                             0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
constexpr double kGL6w[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                             0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
// 2-point Gauss-Legendre: exact for cubics.
constexpr double kGL2x = 0.57735026918962576451;

bool finite(double x) { return std::isfinite(x); }

// Unit disk: ESF E1, its first and second antiderivatives g1, g2 (all zero
// for u <= -1).  Derivation: int v sqrt(1-v^2) = -(1-v^2)^1.5/3,
// int asin v = v asin v + sqrt(1-v^2), and so on; g1(1) = 1, g2(1) = 5/8, and
// beyond u = 1 they continue as u and u^2/2 + 1/8 (1/8 = half the LSF
// variance 1/4).
double disk_E1(double u)
{
    if (u <= -1) return 0;
    if (u >= 1) return 1;
    return 0.5 + (u * std::sqrt(1 - u * u) + std::asin(u)) / kPi;
}

double disk_L1(double u)
{
    if (u <= -1 || u >= 1) return 0;
    return (2 / kPi) * std::sqrt(1 - u * u);
}

double disk_g1(double u)
{
    if (u <= -1) return 0;
    if (u >= 1) return u;
    const double r = std::sqrt(1 - u * u);
    return 0.5 * u + (u * std::asin(u) + r * (2 + u * u) / 3) / kPi;
}

double disk_g2(double u)
{
    if (u <= -1) return 0;
    if (u >= 1) return 0.5 * u * u + 0.125;
    const double r = std::sqrt(1 - u * u);
    return 0.25 * u * u +
           ((4 * u * u + 1) * 0.125 * std::asin(u) + u * r * (13 + 2 * u * u) / 24) / kPi +
           0.0625;
}

// Standard normal CDF and density.
double Phi(double z) { return 0.5 * std::erfc(-z * 0.70710678118654752440); }
double phi(double z) { return 0.39894228040143267794 * std::exp(-0.5 * z * z); }

double cross(cv::Point2d a, cv::Point2d b) { return a.x * b.y - a.y * b.x; }

}  // namespace

// ---------------------------------------------------------------- Kernel

Kernel Kernel::disk() { return Kernel{}; }

Kernel Kernel::square(double angle)
{
    Kernel k;
    k.type = Type::polygon;
    const double c = std::cos(angle), s = std::sin(angle);
    const cv::Point2d unit[4] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
    for (const cv::Point2d& p : unit) k.vertices.emplace_back(c * p.x - s * p.y, s * p.x + c * p.y);
    return k;
}

Kernel Kernel::polygon(int n, double angle)
{
    Kernel k;
    k.type = Type::polygon;
    for (int i = 0; i < n && i <= kMaxVertices; ++i) {
        const double a = angle + 2 * kPi * i / n;
        k.vertices.emplace_back(std::cos(a), std::sin(a));
    }
    return k;
}

Kernel Kernel::convex(std::vector<cv::Point2d> v)
{
    Kernel k;
    k.type = Type::polygon;
    k.vertices = std::move(v);
    return k;
}

bool Kernel::valid() const
{
    if (type == Type::disk) return true;
    const size_t n = vertices.size();
    if (n < 3 || n > static_cast<size_t>(kMaxVertices)) return false;
    double scale = 0;
    for (const cv::Point2d& p : vertices) {
        if (!finite(p.x) || !finite(p.y)) return false;
        scale = std::max(scale, std::hypot(p.x, p.y));
    }
    if (!(scale > 0)) return false;
    // Convex and simple: every turn has the same sign and the turns add up to
    // one full revolution.
    int sign = 0;
    double turning = 0;
    for (size_t i = 0; i < n; ++i) {
        const cv::Point2d e0 = vertices[(i + 1) % n] - vertices[i];
        const cv::Point2d e1 = vertices[(i + 2) % n] - vertices[(i + 1) % n];
        if (std::hypot(e0.x, e0.y) <= 1e-12 * scale) return false;
        const double c = cross(e0, e1);
        if (std::fabs(c) > 1e-14 * scale * scale) {
            const int sg = c > 0 ? 1 : -1;
            if (sign != 0 && sg != sign) return false;
            sign = sg;
        }
        turning += std::atan2(c, e0.dot(e1));
    }
    return sign != 0 && std::fabs(std::fabs(turning) - 2 * kPi) < 1e-6;
}

double Kernel::area() const
{
    if (type == Type::disk) return kPi;
    double a = 0;
    for (size_t i = 0; i < vertices.size(); ++i)
        a += cross(vertices[i], vertices[(i + 1) % vertices.size()]);
    return 0.5 * std::fabs(a);
}

double Kernel::max_radius() const
{
    if (type == Type::disk) return 1;
    double r = 0;
    for (const cv::Point2d& p : vertices) r = std::max(r, std::hypot(p.x, p.y));
    return r;
}

double Kernel::extent(cv::Point2d n) const
{
    const double len = std::hypot(n.x, n.y);
    if (type == Type::disk) return len;
    double e = -1e300;
    for (const cv::Point2d& p : vertices) e = std::max(e, p.dot(n));
    return e;
}

bool Kernel::contains(cv::Point2d p) const
{
    if (type == Type::disk) return p.x * p.x + p.y * p.y <= 1;
    const size_t n = vertices.size();
    int sign = 0;
    for (size_t i = 0; i < n; ++i) {
        const double c = cross(vertices[(i + 1) % n] - vertices[i], p - vertices[i]);
        if (c == 0) continue;
        const int sg = c > 0 ? 1 : -1;
        if (sign != 0 && sg != sign) return false;
        sign = sg;
    }
    return true;
}

double Kernel::lsf_variance(cv::Point2d n) const
{
    const double len = std::hypot(n.x, n.y);
    if (!(len > 0)) return 0;
    n *= 1 / len;
    if (type == Type::disk) return 0.25;
    // Area moments by Green's theorem (signed; the winding cancels).
    double A2 = 0, cx = 0, cy = 0, xx = 0, yy = 0, xy = 0;
    const size_t m = vertices.size();
    for (size_t i = 0; i < m; ++i) {
        const cv::Point2d a = vertices[i], b = vertices[(i + 1) % m];
        const double c = cross(a, b);
        A2 += c;
        cx += (a.x + b.x) * c;
        cy += (a.y + b.y) * c;
        xx += (a.x * a.x + a.x * b.x + b.x * b.x) * c;
        yy += (a.y * a.y + a.y * b.y + b.y * b.y) * c;
        xy += (a.x * b.y + 2 * a.x * a.y + 2 * b.x * b.y + b.x * a.y) * c;
    }
    const double A = 0.5 * A2;
    const double mx = cx / (6 * A), my = cy / (6 * A);
    const double Exx = xx / (12 * A) - mx * mx;
    const double Eyy = yy / (12 * A) - my * my;
    const double Exy = xy / (24 * A) - mx * my;
    return n.x * n.x * Exx + 2 * n.x * n.y * Exy + n.y * n.y * Eyy;
}

std::string Kernel::describe() const
{
    if (type == Type::disk) return "disk";
    return "polygon(" + std::to_string(vertices.size()) + ")";
}

// ---------------------------------------------------------------- PixelFilter

PixelFilter PixelFilter::box(double width)
{
    PixelFilter f;
    f.box_width = width;
    f.gauss_sigma = 0;
    return f;
}

PixelFilter PixelFilter::point() { return box(0); }

PixelFilter PixelFilter::box_gauss(double sigma, double width)
{
    PixelFilter f;
    f.box_width = width;
    f.gauss_sigma = sigma;
    return f;
}

PixelFilter PixelFilter::truncated_gaussian(double sigma, double radius)
{
    PixelFilter f;
    f.shape = Shape::gaussian;
    f.box_width = 0;
    f.gauss_sigma = sigma;
    f.radius = radius;
    return f;
}

PixelFilter PixelFilter::blackman_harris(double half_width)
{
    PixelFilter f;
    f.shape = Shape::blackman_harris;
    f.box_width = 0;
    f.gauss_sigma = 0;
    f.radius = half_width;
    return f;
}

namespace {

// Largest separable filter radius, px: the support of every filter a
// renderer ships is a few pixels; this bounds the tables' size.
constexpr double kMaxFilterRadius = 64;

// Blackman-Harris coefficients (Cycles' filter_func_blackman_harris).
constexpr double kBH[4] = {0.35875, 0.48829, 0.14128, 0.01168};

}  // namespace

bool PixelFilter::valid() const
{
    switch (shape) {
    case Shape::box_gauss:
        return finite(box_width) && finite(gauss_sigma) && box_width >= 0 && gauss_sigma >= 0;
    case Shape::gaussian:
        return finite(gauss_sigma) && finite(radius) && gauss_sigma > 0 && radius <= kMaxFilterRadius &&
               radius >= 0.25 * gauss_sigma;
    case Shape::blackman_harris:
        return finite(radius) && radius > 0 && radius <= kMaxFilterRadius;
    }
    return false;
}

double PixelFilter::pdf1(double x) const
{
    if (!separable() || !(std::fabs(x) < radius)) return 0;
    if (shape == Shape::gaussian) {
        const double sg = gauss_sigma, er = std::exp(-0.5 * radius * radius / (sg * sg));
        const double Z = sg * std::sqrt(2 * kPi) * (2 * Phi(radius / sg) - 1) - 2 * radius * er;
        return (std::exp(-0.5 * x * x / (sg * sg)) - er) / Z;
    }
    const double u = 2 * kPi * (x / (2 * radius) + 0.5);
    return (kBH[0] - kBH[1] * std::cos(u) + kBH[2] * std::cos(2 * u) - kBH[3] * std::cos(3 * u)) /
           (2 * radius * kBH[0]);
}

double PixelFilter::cdf1(double x) const
{
    if (!separable()) return 0;
    if (x <= -radius) return 0;
    if (x >= radius) return 1;
    if (shape == Shape::gaussian) {
        // Evaluated on the lower half and mirrored, where the terms are small.
        if (x > 0) return 1 - cdf1(-x);
        const double sg = gauss_sigma, er = std::exp(-0.5 * radius * radius / (sg * sg));
        const double g = sg * std::sqrt(2 * kPi);
        const double Z = g * (2 * Phi(radius / sg) - 1) - 2 * radius * er;
        return (g * (Phi(x / sg) - Phi(-radius / sg)) - er * (x + radius)) / Z;
    }
    const double u = 2 * kPi * (x / (2 * radius) + 0.5);
    const double I = kBH[0] * u - kBH[1] * std::sin(u) + kBH[2] * std::sin(2 * u) / 2 - kBH[3] * std::sin(3 * u) / 3;
    return I / (2 * kPi * kBH[0]);
}

double PixelFilter::variance() const
{
    if (!separable()) return box_width * box_width / 12 + gauss_sigma * gauss_sigma;
    // Midpoint rule on 4000 cells: the density is smooth inside its support.
    const int n = 4000;
    double v = 0;
    for (int i = 0; i < n; ++i) {
        const double x = -radius + (i + 0.5) * 2 * radius / n;
        v += x * x * pdf1(x) * 2 * radius / n;
    }
    return v;
}

namespace {

bool parse_positive(const std::string& s, double* out)
{
    if (s.empty()) return false;
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v) || !(v > 0)) return false;
    *out = v;
    return true;
}

std::string trim(const std::string& s)
{
    const size_t b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    const size_t e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

}  // namespace

bool PixelFilter::parse(const std::string& text, PixelFilter* out, std::string* error)
{
    auto fail = [&](const std::string& why) {
        if (error) *error = "pixel filter \"" + text + "\": " + why;
        return false;
    };
    const std::string t = trim(text);
    if (t.empty())
        return fail("empty; expected point, box, box:W, gauss:S, box+gauss:S, gaussian:S,R, "
                    "blackman-harris:W, pbrt, mitsuba or cycles");
    if (t == "point") {
        if (out) *out = point();
        return true;
    }
    if (t == "pbrt" || t == "mitsuba" || t == "cycles") {
        if (out)
            *out = t == "pbrt" ? truncated_gaussian(0.5, 1.5)
                   : t == "mitsuba" ? truncated_gaussian(0.5, 2.0)
                                    : blackman_harris(1.5);
        return true;
    }
    {
        const size_t colon = t.find(':');
        const std::string name = trim(t.substr(0, colon));
        const std::string arg = colon == std::string::npos ? "" : trim(t.substr(colon + 1));
        if (name == "gaussian") {
            if (t.find('+') != std::string::npos) return fail("gaussian cannot be combined");
            if (colon == std::string::npos) return fail("gaussian needs a sigma, e.g. gaussian:0.5,1.5");
            const size_t comma = arg.find(',');
            double sg = 0, r = 0;
            if (!parse_positive(trim(arg.substr(0, comma)), &sg))
                return fail("gaussian sigma \"" + trim(arg.substr(0, comma)) + "\" is not a number > 0");
            r = 4 * sg;
            if (comma != std::string::npos && !parse_positive(trim(arg.substr(comma + 1)), &r))
                return fail("gaussian radius \"" + trim(arg.substr(comma + 1)) + "\" is not a number > 0");
            const PixelFilter f = truncated_gaussian(sg, r);
            if (!f.valid()) return fail("gaussian radius must be between sigma / 4 and 64 px");
            if (out) *out = f;
            return true;
        }
        if (name == "blackman-harris") {
            if (t.find('+') != std::string::npos) return fail("blackman-harris cannot be combined");
            double w = 1.5;
            if (colon != std::string::npos && !parse_positive(arg, &w))
                return fail("blackman-harris width \"" + arg + "\" is not a number > 0");
            const PixelFilter f = blackman_harris(w);
            if (!f.valid()) return fail("blackman-harris width must be at most 64 px");
            if (out) *out = f;
            return true;
        }
    }
    PixelFilter f;
    f.box_width = 0;
    f.gauss_sigma = 0;
    bool have_box = false, have_gauss = false;
    size_t start = 0;
    while (start <= t.size()) {
        const size_t plus = t.find('+', start);
        const std::string tok = trim(t.substr(start, plus == std::string::npos ? std::string::npos : plus - start));
        const size_t colon = tok.find(':');
        const std::string name = trim(tok.substr(0, colon));
        const std::string arg = colon == std::string::npos ? "" : trim(tok.substr(colon + 1));
        if (name == "box") {
            if (have_box) return fail("box given twice");
            have_box = true;
            f.box_width = 1;
            if (colon != std::string::npos && !parse_positive(arg, &f.box_width))
                return fail("box width \"" + arg + "\" is not a number > 0");
        } else if (name == "gauss") {
            if (have_gauss) return fail("gauss given twice");
            have_gauss = true;
            if (colon == std::string::npos) return fail("gauss needs a sigma, e.g. gauss:0.5");
            if (!parse_positive(arg, &f.gauss_sigma))
                return fail("gauss sigma \"" + arg + "\" is not a number > 0");
        } else if (name == "point") {
            return fail("point cannot be combined");
        } else {
            return fail("unknown part \"" + tok +
                        "\"; expected box, box:W, gauss:S, gaussian:S,R, blackman-harris:W, pbrt, mitsuba or cycles");
        }
        if (plus == std::string::npos) break;
        start = plus + 1;
    }
    if (out) *out = f;
    return true;
}

std::string PixelFilter::str() const
{
    if (shape != Shape::box_gauss) {
        std::ostringstream o;
        o.precision(12);
        if (shape == Shape::gaussian)
            o << "gaussian:" << gauss_sigma << ',' << radius;
        else
            o << "blackman-harris:" << radius;
        return o.str();
    }
    if (!(box_width > 0) && !(gauss_sigma > 0)) return "point";
    std::ostringstream o;
    o.precision(12);
    if (box_width > 0) {
        o << "box";
        if (box_width != 1) o << ':' << box_width;
    }
    if (gauss_sigma > 0) {
        if (box_width > 0) o << '+';
        o << "gauss:" << gauss_sigma;
    }
    return o.str();
}

// ---------------------------------------------------------------- EdgeModel

EdgeModel::EdgeModel(const Kernel& kernel, const PixelFilter& filter, cv::Point2d normal)
{
    const double len = std::hypot(normal.x, normal.y);
    if (!kernel.valid() || !filter.valid() || !finite(len) || !(len > 0)) return;
    n_ = normal * (1 / len);
    disk_ = kernel.type == Kernel::Type::disk;

    const double w = filter.box_width;
    a_ = w * std::max(std::fabs(n_.x), std::fabs(n_.y));
    b_ = w * std::min(std::fabs(n_.x), std::fabs(n_.y));
    if (a_ < 1e-12) a_ = b_ = 0;
    if (b_ < kThinBox * a_) b_ = 0;
    p_ = 0.5 * (a_ + b_);
    q_ = 0.5 * (a_ - b_);
    sigma_ = !filter.separable() && filter.gauss_sigma >= kMinSigma ? filter.gauss_sigma : 0;
    tab_ = sigma_ > 0 || filter.separable();
    chunk_ = sigma_;

    if (!disk_) {
        // Unit polygon projected on n: its chord length is linear between
        // consecutive vertex projections; evaluate the two edges crossing each
        // interval at the interval's ends.
        const std::vector<cv::Point2d>& v = kernel.vertices;
        const size_t m = v.size();
        std::vector<double> proj(m);
        for (size_t i = 0; i < m; ++i) proj[i] = v[i].dot(n_);
        std::vector<double> lev(proj);
        std::sort(lev.begin(), lev.end());
        const double tol = 1e-12 * kernel.max_radius();
        h_.clear();
        for (double x : lev)
            if (h_.empty() || x - h_.back() > tol) h_.push_back(x);
        if (h_.size() < 2) return;
        const cv::Point2d tang(-n_.y, n_.x);
        const size_t K = h_.size() - 1;
        Ll_.assign(K, 0);
        Lr_.assign(K, 0);
        Eh_.assign(K + 1, 0);
        for (size_t k = 0; k < K; ++k) {
            const double mid = 0.5 * (h_[k] + h_[k + 1]);
            double c0[2] = {0, 0}, c1[2] = {0, 0};
            int found = 0;
            for (size_t i = 0; i < m && found <= 2; ++i) {
                const size_t j = (i + 1) % m;
                const double pa = proj[i], pb = proj[j];
                if ((pa - mid) * (pb - mid) >= 0) continue;
                if (found < 2) {
                    const double slope = (v[j] - v[i]).dot(tang) / (pb - pa);
                    const double base = v[i].dot(tang);
                    c0[found] = base + (h_[k] - pa) * slope;
                    c1[found] = base + (h_[k + 1] - pa) * slope;
                }
                ++found;
            }
            if (found != 2) return;
            Ll_[k] = std::fabs(c0[0] - c0[1]);
            Lr_[k] = std::fabs(c1[0] - c1[1]);
            Eh_[k + 1] = Eh_[k] + 0.5 * (Ll_[k] + Lr_[k]) * (h_[k + 1] - h_[k]);
        }
        const double total = Eh_[K];
        if (!(total > 0)) return;
        for (size_t k = 0; k < K; ++k) {
            Ll_[k] /= total;
            Lr_[k] /= total;
            Eh_[k] /= total;
        }
        Eh_[K] = 1;
    }

    if (sigma_ > 0) {
        // Filter ESF F_G, density f_G and its slope, closed form: second
        // divided differences of Psi2 = int int Phi(./sigma), Psi1 = int
        // Phi, Psi0 = Phi.  Evaluated for x <= 0 (small values, little
        // cancellation) and mirrored: F(x) = 1 - F(-x).
        const double sg = sigma_;
        W_ = p_ + kGaussWindow * sg;
        const int M = static_cast<int>(std::ceil(W_ / (sg / 20)));
        th_ = W_ / M;
        tF_.assign(2 * M + 1, 0);
        tf_.assign(2 * M + 1, 0);
        tdf_.assign(2 * M + 1, 0);
        auto Psi0 = [&](double y) { return Phi(y / sg); };
        auto psi0 = [&](double y) { return phi(y / sg) / sg; };
        auto Psi1 = [&](double y) { return y * Phi(y / sg) + sg * phi(y / sg); };
        auto Psi2 = [&](double y) {
            return 0.5 * ((y * y + sg * sg) * Phi(y / sg) + y * sg * phi(y / sg));
        };
        for (int i = 0; i <= M; ++i) {
            const double x = -W_ + i * th_;
            double F, f, df;
            if (a_ == 0) {
                F = Psi0(x);
                f = psi0(x);
                df = -x / (sg * sg) * psi0(x);
            } else if (b_ == 0) {
                const double al = 0.5 * a_;
                F = (Psi1(x + al) - Psi1(x - al)) / a_;
                f = (Psi0(x + al) - Psi0(x - al)) / a_;
                df = (psi0(x + al) - psi0(x - al)) / a_;
            } else {
                const double ab = a_ * b_;
                F = (Psi2(x + p_) - Psi2(x + q_) - Psi2(x - q_) + Psi2(x - p_)) / ab;
                f = (Psi1(x + p_) - Psi1(x + q_) - Psi1(x - q_) + Psi1(x - p_)) / ab;
                df = (Psi0(x + p_) - Psi0(x + q_) - Psi0(x - q_) + Psi0(x - p_)) / ab;
            }
            tF_[i] = F;
            tf_[i] = f;
            tdf_[i] = df;
            tF_[2 * M - i] = 1 - F;
            tf_[2 * M - i] = f;
            tdf_[2 * M - i] = -df;
        }
        tF_[M] = 0.5;
        tdf_[M] = 0;
    } else if (filter.separable()) {
        separable_table(filter);
    }
    valid_ = true;
}

void EdgeModel::separable_table(const PixelFilter& filter)
{
    // Offset X = a U + b V along n (a >= b >= 0 the normal's components, U
    // and V independent of the 1-D density p1, support [-r, r]):
    //   F(x) = P(U <= u1) + int_{u1}^{u2} p1(u) C1((x - a u) / b) du,
    //   f(x) = int_{u1}^{u2} p1(u) p1((x - a u) / b) / b du,
    // with u1, u2 = (x -+ b r) / a clipped to [-r, r], where C1 leaves 0 and
    // 1.  Both integrands are smooth between u1 and u2; 6-point
    // Gauss-Legendre on pieces of at most r / 8.  The slope of f, used only
    // for the Hermite interpolation of f, is a central difference.
    const double r = filter.radius;
    const double a = std::max(std::fabs(n_.x), std::fabs(n_.y));
    const double b = std::min(std::fabs(n_.x), std::fabs(n_.y)) < kThinBox * a
                         ? 0.0
                         : std::min(std::fabs(n_.x), std::fabs(n_.y));
    chunk_ = filter.shape == PixelFilter::Shape::gaussian ? std::min(filter.gauss_sigma, r / 3) : r / 4;
    W_ = r * (a + b);
    const int M = static_cast<int>(std::ceil(W_ / (chunk_ / 20)));
    th_ = W_ / M;
    tF_.assign(2 * M + 1, 0);
    tf_.assign(2 * M + 1, 0);
    tdf_.assign(2 * M + 1, 0);
    for (int i = 0; i <= 2 * M; ++i) {
        const double x = -W_ + i * th_;
        if (b == 0) {
            tF_[i] = filter.cdf1(x / a);
            tf_[i] = filter.pdf1(x / a) / a;
            continue;
        }
        const double u1 = std::max(-r, std::min(r, (x - b * r) / a));
        const double u2 = std::max(-r, std::min(r, (x + b * r) / a));
        double F = filter.cdf1(u1), f = 0;
        if (u2 > u1) {
            const int n = std::max(1, static_cast<int>(std::ceil((u2 - u1) / (r / 8))));
            for (int c = 0; c < n; ++c) {
                const double lo = u1 + (u2 - u1) * c / n, hi = u1 + (u2 - u1) * (c + 1) / n;
                const double m = 0.5 * (lo + hi), hr = 0.5 * (hi - lo);
                for (int q = 0; q < 6; ++q) {
                    const double u = m + hr * kGL6x[q];
                    const double w = hr * kGL6w[q] * filter.pdf1(u);
                    F += w * filter.cdf1((x - a * u) / b);
                    f += w * filter.pdf1((x - a * u) / b) / b;
                }
            }
        }
        tF_[i] = F;
        tf_[i] = f;
    }
    tF_[0] = 0;
    tF_[2 * M] = 1;
    for (int i = 1; i < 2 * M; ++i) tdf_[i] = (tf_[i + 1] - tf_[i - 1]) / (2 * th_);
}

double EdgeModel::esf1(double u) const
{
    if (disk_) return disk_E1(u);
    if (u <= h_.front()) return 0;
    if (u >= h_.back()) return 1;
    const size_t k = std::upper_bound(h_.begin(), h_.end(), u) - h_.begin() - 1;
    const double t = u - h_[k], d = h_[k + 1] - h_[k];
    return Eh_[k] + t * (Ll_[k] + (Lr_[k] - Ll_[k]) * t / (2 * d));
}

double EdgeModel::lsf1(double u) const
{
    if (disk_) return disk_L1(u);
    if (u <= h_.front() || u >= h_.back()) return 0;
    const size_t k = std::upper_bound(h_.begin(), h_.end(), u) - h_.begin() - 1;
    const double t = u - h_[k], d = h_[k + 1] - h_[k];
    return Ll_[k] + (Lr_[k] - Ll_[k]) * t / d;
}

double EdgeModel::kernel_esf(double s, double R) const
{
    if (!valid_) return 0;
    if (!(R > kTinyR)) return s > 0 ? 1 : (s < 0 ? 0 : 0.5);
    return esf1(s / R);
}

double EdgeModel::kernel_lsf(double s, double R) const
{
    if (!valid_ || !(R > kTinyR)) return 0;
    return lsf1(s / R) / R;
}

void EdgeModel::filter_box(double x, double* F, double* f) const
{
    if (a_ == 0) {
        *F = x > 0 ? 1 : (x < 0 ? 0 : 0.5);
        *f = 0;
        return;
    }
    if (x <= -p_) {
        *F = 0;
        *f = 0;
    } else if (x >= p_) {
        *F = 1;
        *f = 0;
    } else if (b_ == 0) {
        *F = (x + p_) / a_;
        *f = 1 / a_;
    } else if (x < -q_) {
        const double y = x + p_;
        *F = y * y / (2 * a_ * b_);
        *f = y / (a_ * b_);
    } else if (x <= q_) {
        *F = 0.5 + x / a_;
        *f = 1 / a_;
    } else {
        const double y = p_ - x;
        *F = 1 - y * y / (2 * a_ * b_);
        *f = y / (a_ * b_);
    }
}

void EdgeModel::filter_gauss(double x, double* F, double* f) const
{
    if (x <= -W_) {
        *F = 0;
        *f = 0;
        return;
    }
    if (x >= W_) {
        *F = 1;
        *f = 0;
        return;
    }
    const double u = (x + W_) / th_;
    const int last = static_cast<int>(tF_.size()) - 2;
    const int i = std::min(static_cast<int>(u), last);
    const double t = u - i, t2 = t * t, t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t;
    const double h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    *F = h00 * tF_[i] + h10 * th_ * tf_[i] + h01 * tF_[i + 1] + h11 * th_ * tf_[i + 1];
    *f = h00 * tf_[i] + h10 * th_ * tdf_[i] + h01 * tf_[i + 1] + h11 * th_ * tdf_[i + 1];
}

void EdgeModel::filter(double x, double* F, double* f) const
{
    if (tab_)
        filter_gauss(x, F, f);
    else
        filter_box(x, F, f);
}

double EdgeModel::filter_esf(double x) const
{
    if (!valid_) return 0;
    double F, f;
    filter(x, &F, &f);
    return F;
}

double EdgeModel::filter_pdf(double x) const
{
    if (!valid_) return 0;
    double F, f;
    filter(x, &F, &f);
    return f;
}

double EdgeModel::reach(double R) const
{
    if (!valid_) return 0;
    const double ext = disk_ ? 1.0 : std::max(-h_.front(), h_.back());
    return std::max(R, 0.0) * ext + (tab_ ? W_ : p_);
}

EdgeModel::Value EdgeModel::eval(double s, double R) const
{
    Value v;
    if (!valid_ || !finite(s) || !finite(R)) return v;
    R = std::max(R, 0.0);
    const double r = reach(R);
    if (s < -r) return v;
    if (s > r) {
        v.E = 1;
        return v;
    }
    if (R <= kTinyR) {
        filter(s, &v.E, &v.dE_ds);
        return v;
    }
    if (tab_) return eval_gauss(s, R);
    if (a_ == 0) return eval_point(s, R);
    return disk_ ? eval_disk_box(s, R) : eval_poly_box(s, R);
}

EdgeModel::Value EdgeModel::eval_point(double s, double R) const
{
    Value v;
    const double L = lsf1(s / R) / R;
    v.E = esf1(s / R);
    v.dE_ds = L;
    v.dE_dR = -(s / R) * L;
    return v;
}

EdgeModel::Value EdgeModel::eval_disk_box(double s, double R) const
{
    // Work on the dark side, x = -|s|, where G1, G2 are small; the disk and
    // the box are symmetric, so Ebar(s) = 1 - Ebar(-s).
    const bool flip = s > 0;
    const double x = flip ? -s : s;
    auto G1 = [R](double y) { return R * disk_g1(y / R); };
    auto G2 = [R](double y) { return R * R * disk_g2(y / R); };
    // d/dR of R g1(y/R) and of R^2 g2(y/R)
    auto G1R = [R](double y) {
        const double u = y / R;
        return disk_g1(u) - u * disk_E1(u);
    };
    auto G2R = [R](double y) {
        const double u = y / R;
        return 2 * R * disk_g2(u) - y * disk_g1(u);
    };
    Value v;
    if (b_ > 0) {
        const double ab = a_ * b_;
        v.E = (G2(x + p_) - G2(x + q_) - G2(x - q_) + G2(x - p_)) / ab;
        v.dE_ds = (G1(x + p_) - G1(x + q_) - G1(x - q_) + G1(x - p_)) / ab;
        v.dE_dR = (G2R(x + p_) - G2R(x + q_) - G2R(x - q_) + G2R(x - p_)) / ab;
    } else {
        const double al = 0.5 * a_;
        v.E = (G1(x + al) - G1(x - al)) / a_;
        v.dE_ds = (disk_E1((x + al) / R) - disk_E1((x - al) / R)) / a_;
        v.dE_dR = (G1R(x + al) - G1R(x - al)) / a_;
    }
    if (flip) {
        v.E = 1 - v.E;
        v.dE_dR = -v.dE_dR;
    }
    return v;
}

EdgeModel::Value EdgeModel::eval_poly_box(double s, double R) const
{
    // Ebar(s) = E_R(s - p) + int_{s-p}^{s+p} L_R(t) F(s - t) dt, split where
    // L_R (kernel vertices) or F (trapezoid corners) changes formula.
    Value v;
    v.E = esf1((s - p_) / R);
    const double lo = std::max(s - p_, R * h_.front());
    const double hi = std::min(s + p_, R * h_.back());
    if (!(hi > lo)) return v;
    const double fb[2] = {s - q_, s + q_};
    // k, j: the next kernel and filter breakpoints beyond ta
    double ta = lo;
    size_t k = std::upper_bound(h_.begin(), h_.end(), lo / R) - h_.begin();
    while (k < h_.size() && R * h_[k] <= ta) ++k;
    int j = 0;
    while (j < 2 && fb[j] <= ta) ++j;
    double E = 0, Es = 0, ER = 0;
    while (ta < hi) {
        double tb = hi;
        if (k < h_.size()) tb = std::min(tb, R * h_[k]);
        if (j < 2) tb = std::min(tb, fb[j]);
        {
            const double tm = 0.5 * (ta + tb), hr = 0.5 * (tb - ta);
            const double um = tm / R;
            size_t kk = std::upper_bound(h_.begin(), h_.end(), um) - h_.begin();
            kk = std::min(std::max<size_t>(kk, 1), h_.size() - 1) - 1;
            const double d = h_[kk + 1] - h_[kk];
            for (int side = -1; side <= 1; side += 2) {
                const double t = tm + side * hr * kGL2x;
                const double L = (Ll_[kk] + (Lr_[kk] - Ll_[kk]) * (t / R - h_[kk]) / d) / R;
                double F, f;
                filter_box(s - t, &F, &f);
                E += hr * L * F;
                Es += hr * L * f;
                ER += hr * t * L * f;
            }
        }
        ta = tb;
        while (k < h_.size() && R * h_[k] <= ta) ++k;
        while (j < 2 && fb[j] <= ta) ++j;
    }
    v.E += E;
    v.dE_ds = Es;
    v.dE_dR = -ER / R;
    return v;
}

EdgeModel::Value EdgeModel::eval_gauss(double s, double R) const
{
    // Ebar(s) = E_R(s - W) + int_{s-W}^{s+W} L_R(t) F_G(s - t) dt with
    // 6-point Gauss-Legendre on chunks of at most chunk_ (sigma for a
    // Gaussian part).
    Value v;
    v.E = esf1((s - W_) / R);
    const double chunk = chunk_;
    double E = 0, Es = 0, ER = 0;
    if (disk_) {
        const double lo = std::max(s - W_, -R), hi = std::min(s + W_, R);
        if (!(hi > lo)) return v;
        const int nc = std::max(1, static_cast<int>(std::ceil((hi - lo) / chunk)));
        double th0 = std::asin(std::max(-1.0, std::min(1.0, lo / R)));
        for (int c = 1; c <= nc; ++c) {
            const double tb = c == nc ? hi : lo + (hi - lo) * c / nc;
            const double th1 = std::asin(std::max(-1.0, std::min(1.0, tb / R)));
            // t = R sin(theta): L_R dt = (2/pi) cos^2(theta) dtheta, smooth
            const int ns = std::max(1, static_cast<int>(std::ceil((th1 - th0) / 0.5)));
            for (int q = 0; q < ns; ++q) {
                const double a = th0 + (th1 - th0) * q / ns;
                const double b = th0 + (th1 - th0) * (q + 1) / ns;
                const double m = 0.5 * (a + b), hr = 0.5 * (b - a);
                for (int i = 0; i < 6; ++i) {
                    const double th = m + hr * kGL6x[i];
                    const double ct = std::cos(th);
                    const double t = R * std::sin(th);
                    const double w = hr * kGL6w[i] * (2 / kPi) * ct * ct;
                    double F, f;
                    filter_gauss(s - t, &F, &f);
                    E += w * F;
                    Es += w * f;
                    ER += w * t * f;
                }
            }
            th0 = th1;
        }
    } else {
        const double lo = std::max(s - W_, R * h_.front());
        const double hi = std::min(s + W_, R * h_.back());
        if (!(hi > lo)) return v;
        double ta = lo;
        size_t k = std::upper_bound(h_.begin(), h_.end(), lo / R) - h_.begin();
        while (k < h_.size() && R * h_[k] <= ta) ++k;
        while (ta < hi) {
            double tb = hi;
            if (k < h_.size()) tb = std::min(tb, R * h_[k]);
            {
                const double um = 0.5 * (ta + tb) / R;
                size_t kk = std::upper_bound(h_.begin(), h_.end(), um) - h_.begin();
                kk = std::min(std::max<size_t>(kk, 1), h_.size() - 1) - 1;
                const double d = h_[kk + 1] - h_[kk];
                const int nc = std::max(1, static_cast<int>(std::ceil((tb - ta) / chunk)));
                for (int c = 0; c < nc; ++c) {
                    const double a = ta + (tb - ta) * c / nc;
                    const double b = ta + (tb - ta) * (c + 1) / nc;
                    const double m = 0.5 * (a + b), hr = 0.5 * (b - a);
                    for (int i = 0; i < 6; ++i) {
                        const double t = m + hr * kGL6x[i];
                        const double L = (Ll_[kk] + (Lr_[kk] - Ll_[kk]) * (t / R - h_[kk]) / d) / R;
                        double F, f;
                        filter_gauss(s - t, &F, &f);
                        const double w = hr * kGL6w[i] * L;
                        E += w * F;
                        Es += w * f;
                        ER += w * t * f;
                    }
                }
            }
            ta = tb;
            while (k < h_.size() && R * h_[k] <= ta) ++k;
        }
    }
    v.E += E;
    v.dE_ds = Es;
    v.dE_dR = -ER / R;
    return v;
}

}  // namespace pc
