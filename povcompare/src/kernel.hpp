// Defocus kernels, pixel filters and the model edge profile of povcompare.
//
// Image conventions (as in README.md): pixel (i, j) is column i, row j, row 0
// at the top; it covers [i, i+1) x [j, j+1) and its centre is (i+0.5, j+0.5).
// x grows to the right, y downwards.  All lengths are in pixels.
//
// Blur "radius" R is half the circle of confusion: the kernel is the aperture
// shape scaled so that its size parameter is 2R -- a disk of radius R, a
// square of half-side R (side = CoC), a regular n-gon of circumradius R.
// Kernels have unit integral.
//
// The kernel is the point-spread function as it appears in the image: a point
// source at q images to the shape scaled by R and centred on q, and the
// defocused image is the sharp image convolved with it.  (Its relation to the
// lens aperture -- a point reflection on one side of focus, none on the other
// -- is lens_kernel.hpp's; disks, squares and even-sided polygons do not
// care.)
//
// The model edge profile (EdgeModel): a straight edge with unit normal n, the
// bright side toward +n, seen by a pixel whose centre lies at signed distance
// s from the edge line, reads
//     Ebar(s) = (E_R (x) P_n)(s)
// where E_R is the kernel's edge-spread function along n (the fraction of the
// kernel's area with p.n <= s) and P_n the pixel filter's footprint projected
// on n.  Ebar rises from 0 (s -> -inf) to 1 (s -> +inf).
//
// This module DOES NOT: fit anything (edgefit.hpp), render images (synth.hpp),
// or model anisotropic or spatially varying blur.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace pc {

// Aperture shape in image coordinates at unit size.
struct Kernel {
    enum class Type { disk, polygon };

    Type type = Type::disk;
    // Polygon only: convex, at unit size (circumradius 1 for regular n-gons,
    // half-side 1 for the square), either winding, no repeated first vertex.
    std::vector<cv::Point2d> vertices;

    // Disk of unit radius.
    static Kernel disk();
    // Square (+-1, +-1) rotated by `angle` rad from +x toward +y (clockwise on
    // screen, y pointing down).
    static Kernel square(double angle = 0.0);
    // Regular n-gon: vertex k at (cos a_k, sin a_k), a_k = angle + 2 pi k / n
    // (clockwise on screen).  n < 3 gives an invalid kernel.  A lens's
    // polygon as imaged is imaged_kernel's (lens_kernel.hpp).
    static Kernel polygon(int n, double angle = 0.0);
    // Any convex polygon (checked by valid()).
    static Kernel convex(std::vector<cv::Point2d> vertices);

    // Disk, or a simple convex polygon of 3..256 finite vertices with non-zero
    // area.  (An off-centre polygon only shifts the edge, which the fit's
    // offset absorbs; its start guess assumes a centred one.)
    bool valid() const;
    // Area at unit size (pi for the disk).
    double area() const;
    // Largest |p| over the shape at unit size.
    double max_radius() const;
    // Support function: max p.n over the shape at unit size (n unit).
    double extent(cv::Point2d n) const;
    // p inside the shape at unit size (boundary counts as inside).
    bool contains(cv::Point2d p) const;
    // Variance of p.n over the shape at unit size (disk 1/4, square 1/3 at any
    // angle): the line-spread function of radius R has variance R^2 times this.
    double lsf_variance(cv::Point2d n) const;
    // "disk", "polygon(6)", ...
    std::string describe() const;
};

// How a renderer integrates over a pixel.  Two families:
//
//  * box_gauss: an axis-aligned box of width box_width (px) centred on the
//    pixel centre, convolved with an isotropic Gaussian of standard deviation
//    gauss_sigma (px).  Zero switches a part off; both zero is point
//    sampling at the pixel centre.
//  * separable filters f(x) f(y), as renderers ship them by default
//    (docs/pixel-filters.md has the formulas and where they come from), each
//    the normalised density of a sample's offset from the pixel centre:
//      gaussian         pbrt-v4's and Mitsuba 3's truncated Gaussian:
//                       f(x) ~ max(0, exp(-x^2 / (2 sigma^2)) - exp(-r^2 / (2 sigma^2)))
//                       on |x| < r (gauss_sigma = sigma, radius = r);
//      blackman_harris  Cycles' Blackman-Harris window over |x| <= W
//                       (radius = W, Cycles' filter_width):
//                       f(x) ~ 0.35875 - 0.48829 cos u + 0.14128 cos 2u - 0.01168 cos 3u,
//                       u = 2 pi (x / (2 W) + 1/2).
//
// Text form (parse / str):
//     "point"              point sampling (no filter)
//     "box"                box of width 1 px: libdof's and POV-Ray's filter
//                          without anti-aliasing (POV-Ray's 1/32 px sub-pixel
//                          shift only moves the edge; the fitted offset takes it)
//     "box:W"              box of width W px
//     "gauss:S"            Gaussian of sigma S px alone (not truncated)
//     "box+gauss:S"        1-px box convolved with a Gaussian of sigma S px
//     "box:W+gauss:S"      both, general
//     "gaussian:S,R"       truncated Gaussian, sigma S px, radius R px
//     "gaussian:S"         the same with R = 4 S (Mitsuba 3's radius)
//     "blackman-harris:W"  Blackman-Harris over |x| <= W px ("blackman-harris": W = 1.5)
//     "pbrt"               pbrt-v4's default, gaussian:0.5,1.5
//     "mitsuba"            Mitsuba 3's default, gaussian:0.5,2
//     "cycles"             Cycles' default, blackman-harris:1.5
// W, S and R are decimal numbers > 0 (R at most 64 px, and R >= S / 4 so
// that the truncated Gaussian is not a box).  EdgeModel ignores a box+gauss
// sigma < 0.001 px (its cost grows as 1/sigma; such a Gaussian changes Ebar
// by < 1e-3 / W).
struct PixelFilter {
    enum class Shape { box_gauss, gaussian, blackman_harris };

    Shape shape = Shape::box_gauss;
    double box_width = 1.0;    // px, >= 0 (box_gauss only)
    double gauss_sigma = 0.0;  // px, >= 0 (box_gauss, gaussian)
    double radius = 0.0;       // px: gaussian's truncation radius, blackman_harris' half-width

    static PixelFilter box(double width = 1.0);
    static PixelFilter point();
    static PixelFilter box_gauss(double sigma, double width = 1.0);
    static PixelFilter truncated_gaussian(double sigma, double radius);
    static PixelFilter blackman_harris(double half_width);
    // Returns false (out untouched, *error set when given) on bad text.
    static bool parse(const std::string& text, PixelFilter* out, std::string* error = nullptr);

    bool valid() const;  // finite and in range
    std::string str() const;
    // Variance of the filter projected on any direction: W^2/12 + S^2 for
    // box_gauss, the 1-D density's variance for the separable filters.
    double variance() const;
    bool separable() const { return shape != Shape::box_gauss; }
    // Separable filters: the normalised 1-D density and its distribution
    // function (0 below -radius, 1 above radius); 0 for box_gauss.
    double pdf1(double x) const;
    double cdf1(double x) const;
};

// Ebar(s; R) for one kernel, one pixel filter and one edge normal.
//
// How it is computed (exact where it can be, 1e-6 or better everywhere, and
// cheap enough to evaluate ~1e5 times in a fit):
//  * The box filter projected on n = (nx, ny) is box(a) (x) box(b), a
//    trapezoid, with a = W max(|nx|,|ny|), b = W min(|nx|,|ny|).
//  * Disk (x) box: closed form.  Ebar is the second divided difference of
//    G2(x) = R^2 g2(x/R), the second antiderivative of the disk ESF:
//    Ebar(s) = [G2(s+p) - G2(s+q) - G2(s-q) + G2(s-p)] / (a b), p = (a+b)/2,
//    q = (a-b)/2 (one difference of G1 when b ~ 0).  Evaluated on the dark
//    side (s <= 0, Ebar(s) = 1 - Ebar(-s)) where G2 is small: the rounding,
//    ~1e-15 R^2 / (a b), stays below 2e-7 for R <= 80 px down to b = 4e-6 a
//    (an edge 4e-6 rad off the pixel axes) and near 1e-12 at a 5-deg slant;
//    below that b is treated as 0, which moves Ebar by at most b / 8a.
//  * Polygon (x) box: exact piecewise-polynomial convolution.  The polygon's
//    line-spread function L (chord length / area, from the vertex
//    projections; E by integrating it) is piecewise linear and the
//    trapezoid's ESF F piecewise quadratic, so Ebar(s) = E_R(s-p) +
//    int L_R(t) F(s-t) dt is a sum over the pieces between breakpoints of
//    cubics, which 2-point Gauss-Legendre integrates exactly.
//  * With a Gaussian: the filter's ESF F_G = trapezoid (x) Gaussian has a
//    closed form (second divided differences of the second antiderivative of
//    the normal CDF); it does not depend on R, so it is tabulated once per
//    edge model (cubic Hermite on a grid of sigma/20, error < 1e-8) and
//    Ebar(s) = E_R(s-W) + int_{s-W}^{s+W} L_R(t) F_G(s-t) dt is integrated by
//    6-point Gauss-Legendre on chunks of <= sigma (W = p + 6 sigma, the tail
//    beyond is < 1e-9).  For the disk t = R sin(theta) removes the
//    square-root end points of L_R.  Cost grows like (2p + 12 sigma)/sigma
//    nodes per value: ~2 us at sigma = 0.5 px, against ~0.1 us for box filters.
//  * Separable filters f(x) f(y): projected on n the offset is
//    |nx| U + |ny| V with U, V independent of density f, whose ESF is
//    tabulated the same way (by Gauss-Legendre quadrature of the 1-D density
//    and distribution function between their break points), and Ebar is
//    integrated as with a Gaussian on chunks of at most sigma (truncated
//    Gaussian) or W / 4 (Blackman-Harris).
//  * R = 0 gives the filter's own ESF.  Derivatives are analytic:
//    dEbar/ds = int L_R(t) f(s-t) dt and, as E_R(s) = E_1(s/R),
//    dEbar/dR = -(1/R) int t L_R(t) f(s-t) dt (f: the filter's density).
class EdgeModel {
public:
    struct Value {
        double E = 0;      // Ebar
        double dE_ds = 0;  // px^-1
        double dE_dR = 0;  // px^-1
    };

    // normal: any non-zero vector; it is normalised.
    EdgeModel(const Kernel& kernel, const PixelFilter& filter, cv::Point2d normal);

    // False for an invalid kernel or filter or a zero normal: eval() then returns 0s.
    bool valid() const { return valid_; }
    cv::Point2d normal() const { return n_; }

    Value eval(double s, double R) const;
    double operator()(double s, double R) const { return eval(s, R).E; }
    // Ebar is 0 for s <= -reach(R) and 1 for s >= reach(R) (Gaussian tails: < 1e-9).
    double reach(double R) const;
    // The kernel's own ESF and LSF along n (no pixel filter).
    double kernel_esf(double s, double R) const;
    double kernel_lsf(double s, double R) const;
    // The filter's own ESF and density along n.
    double filter_esf(double x) const;
    double filter_pdf(double x) const;

private:
    double esf1(double u) const;  // unit kernel ESF
    double lsf1(double u) const;  // unit kernel LSF
    void filter_box(double x, double* F, double* f) const;  // trapezoid (no Gaussian)
    void filter_gauss(double x, double* F, double* f) const;  // tabulated trapezoid (x) Gaussian
    void filter(double x, double* F, double* f) const;  // whichever of the two the model has
    Value eval_disk_box(double s, double R) const;
    Value eval_poly_box(double s, double R) const;
    Value eval_gauss(double s, double R) const;
    Value eval_point(double s, double R) const;
    void separable_table(const PixelFilter& filter);

    bool valid_ = false;
    bool disk_ = true;
    cv::Point2d n_{1, 0};
    // projected box: widths a >= b, p = (a+b)/2, q = (a-b)/2
    double a_ = 0, b_ = 0, p_ = 0, q_ = 0;
    double sigma_ = 0;
    // The filter is tabulated (tF_ ...): a Gaussian part, or a separable
    // filter; chunk_ is the integration step its smoothness allows (px).
    bool tab_ = false;
    double chunk_ = 0;
    // unit polygon along n: breakpoints h_[0..K], LSF at both ends of each
    // interval (Ll_, Lr_), ESF at the breakpoints (Eh_)
    std::vector<double> h_, Ll_, Lr_, Eh_;
    // Gaussian filter table over [-W_, W_] with step th_
    double W_ = 0, th_ = 0;
    std::vector<double> tF_, tf_, tdf_;
};

}  // namespace pc
