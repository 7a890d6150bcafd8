// Blur-radius estimation from the straight edges of flat cards: the
// pixel-integrated edge-spread fit of docs/blur-estimator.md.
//
// Do this:
//     pc::Kernel k = pc::Kernel::square(0);            // the aperture as imaged
//     pc::PixelFilter f = pc::PixelFilter::box();      // the renderer's filter
//     pc::CardFit c = pc::measure_card(img, corners, k, f, R_predicted);
//     if (c.ok()) use(c.R, c.R_se);
// with `corners` the card's four corners projected by the same camera (the
// region of interest comes from geometry, not segmentation).  For accuracy,
// cards are rotated ~5 deg about the view axis, >= 2R + 40 px wide and
// >= 2R + 110 px tall, on a uniform background, with >= R_i + R_j + 16 px
// between neighbouring cards.
//
// Model: each pixel of a band around the edge reads lo + (hi - lo) Ebar(s; R)
// (kernel.hpp: EdgeModel) with s the signed distance of its centre from the
// edge line after a fitted rotation dtheta about the segment midpoint and a
// fitted shift delta.  delta, dtheta, v = R^2, lo and hi are found by
// Levenberg-Marquardt least squares, with analytic derivatives.  v (not R)
// is the fitted parameter: dEbar/dR vanishes at R = 0.  v is not held at 0:
// below it the model is the blurred profile reflected about the unblurred
// one (sharper than the pixel filter), so that noise moves v to either side
// of 0 and an in-focus edge reads v ~ 0 on average -- clamping at 0 biased
// in-focus readings upward by several hundredths of a pixel.  The reading is
// the signed radius R = sign(v) sqrt(|v|), which is < 0 where noise made the
// edge look sharper than the filter.  A card's v is the mean of its edges'
// weighted by their lengths in the fit (CardFit).  The statistical
// comparison with a prediction is made on v; see docs/blur-estimator.md.
//
// Near v = 0 an edge still reads slightly sharper than it is under
// Monte-Carlo noise (z = v / se(v) averages about -0.15 per edge at 64
// stratified samples a pixel): with a box filter the model is not regular
// at 0 (a small blur changes only the few pixels whose footprint corners
// touch the edge) and those pixels' noise is skewed.  docs/blur-estimator.md
// gives the figures, and why smoothing the fit across the edge, which
// removes most of it but doubles the in-focus scatter of v, is not used.
//
// DOES NOT: find cards, correct lens distortion, handle curved edges or
// spatially varying blur, or weight pixels by a noise model.
#pragma once

#include "kernel.hpp"

#include <opencv2/core.hpp>

#include <array>
#include <string>

namespace pc {

// The nominal edge from geometry.  The bright side (the card) is on the left
// of the direction p0 -> p1 as seen on screen: toward n = (d.y, -d.x), d the
// unit vector p0 -> p1 (x right, y down).  For a card whose corners run
// counter-clockwise on screen, each edge (corner k -> corner k+1) has the card
// on this side; measure_card orients the edges itself.
struct EdgeSpec {
    cv::Point2d p0, p1;         // px, pixel coordinates
    // Defaults follow docs/blur-estimator.md, with R_guess scaled by the kernel's
    // reach e along the edge (margin) or across it (band): e = 1 for the disk,
    // cos 5 + sin 5 = 1.08 for an axis-aligned square under a 5-deg edge.
    double corner_margin = -1;  // px dropped at each end; < 0: 1.2 e R_guess + 10
    double band = -1;           // px half-width of the band around the line; <= 0: 1.5 e R_guess + 8
    // Caps on the band's extent on each side (px, <= 0: none).  measure_card
    // caps the bright side at half the card's width across the edge, so the
    // opposite edge's blur never enters the band, and the dark side at its
    // dark_band argument.
    double band_bright = -1;
    double band_dark = -1;
    int max_iterations = 100;   // Levenberg-Marquardt iterations
};

enum class FitStatus {
    ok,
    bad_input,       // empty or multi-channel image, invalid kernel/filter, NaN or negative R_guess, p0 == p1
    too_few_pixels,  // fewer than 40 usable pixels (band off the image, segment shorter than 2 margins)
    flat,            // no edge: the two sides of the band do not differ beyond their noise
    singular,        // the fit's normal equations are singular (no information on some parameter)
    not_converged,   // iteration limit reached; the values are the last iterate
};
const char* status_string(FitStatus s);

struct EdgeFit {
    FitStatus status = FitStatus::bad_input;
    std::string message;  // why, when status != ok
    bool ok() const { return status == FitStatus::ok; }

    bool converged = false;
    double R = 0;          // signed blur radius sign(R2) sqrt(|R2|), px (< 0: sharper than the filter)
    // Standard errors of R, px: half the width of R2 +- se(R2) mapped to R
    // (se(R2) / 2R for R^2 >> se(R2), sqrt(se(R2)) at R2 = 0), from the
    // classic sigma^2 (J^T J)^-1, sigma^2 = RSS/(n - 5), or the
    // heteroscedasticity-consistent sandwich (HC1) standard error of R2.
    double R_se = 0;
    double R_se_hc = 0;
    double R2 = 0, R2_se = 0, R2_se_hc = 0;  // the fitted R^2 (signed) and its standard errors, px^2
    double delta = 0, delta_se = 0;          // shift of the edge toward the bright side, px
    double dtheta = 0, dtheta_se = 0;        // rotation of the edge about the segment midpoint, rad
    double lo = 0, hi = 0;                   // dark-side and bright-side levels
    double rms = 0;                          // residual RMS, image units
    int pixels = 0;                          // pixels in the fit
    double length = 0;                       // px along the edge in the fit: its length less both corner margins
    int iterations = 0;
    cv::Point2d normal{0, 0};                // fitted unit normal toward the bright side
};

// Fits one edge.  image: single-channel CV_32F (CV_64F also accepted);
// pixels that are NaN or infinite are left out.  R_guess (px, >= 0) is the
// predicted radius: it sets the default margin and band and the start of the
// fit.  Never throws; on failure status says why and the numbers are finite.
EdgeFit fit_edge(const cv::Mat& image, const EdgeSpec& spec, const Kernel& kernel, const PixelFilter& filter,
                 double R_guess);

struct CardFit {
    FitStatus status = FitStatus::bad_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }

    // Combined blur: R2 is the mean of the used edges' R2 weighted by their
    // lengths in the fit (EdgeFit::length) -- taken per pair of opposite
    // edges, then over the two pairs with each pair's total length -- with
    // its standard error propagated from the per-edge R2_se_hc; R =
    // sign(R2) sqrt(|R2|) and R_se as for an edge.  The weights are the
    // inverse variances where the edges see the same profile (R2's variance
    // goes as 1 / length), taken from geometry rather than from the fits'
    // error bars, so that a noisy error bar cannot steer the mean.  A failed
    // edge drops out of its pair, a failed pair out of the card.
    double R = 0, R_se = 0;
    double R2 = 0, R2_se = 0;
    std::array<double, 2> pair_R{{0, 0}}, pair_se{{0, 0}};  // pairs (edge 0, 2) and (1, 3)
    int edges_used = 0;
    // sum over used edges of ((R2_e - R2) / R2_se_hc_e)^2: ~ edges_used - 1
    // when the edges agree within their errors, much larger when they do not.
    double chi2 = 0;
    std::array<EdgeFit, 4> edges;  // edge k runs from corner k to corner k+1
};

// Fits the four edges of a convex quadrilateral card.  corners: in order
// around the card, either winding.  Each edge gets the default margin and
// band, the band capped at half the card's width across the edge on the
// inside, and at dark_band (px, if > 0) outside.  dark_band is the free
// background around the card: the gap to the nearest other card minus that
// card's blur reach.  It matters: with the spacing of docs/blur-estimator.md
// (R_i + R_j + 16 px between sharp images) the default band 1.5 R_i + 8
// reaches into a neighbour's blur once R_i > 16 px.
CardFit measure_card(const cv::Mat& image, const std::array<cv::Point2d, 4>& corners, const Kernel& kernel,
                     const PixelFilter& filter, double R_guess, double dark_band = -1);

}  // namespace pc
