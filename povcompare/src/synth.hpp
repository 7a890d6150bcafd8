// Synthetic reference images of defocused flat cards: the ground truth for
// the estimator's tests and for povcompare's RMSE reference.
//
// A scene is a background radiance and a few convex cards (each a polygon in
// pixel coordinates with a uniform radiance inside).  The defocused image of
// a card at one depth is the sharp image convolved with the kernel of radius R
// (kernel.hpp: the kernel is the point-spread function), integrated over each
// pixel by the pixel filter.
//
//  * render_exact: area-exact rasterisation of the cards and of the kernel at
//    S x S sub-pixels, cv::filter2D, then cv::resize(INTER_AREA) by 1/S,
//    which is exactly the 1-px box filter.  Remaining error: the kernel's mass
//    sits at sub-pixel centres, an O(1/S^2) change of its second moment
//    (~1/(12 S^2) px^2), i.e. a radius error of order 1/(S^2 R) px for small R.
//  * render_mc: a thin-lens Monte-Carlo emulation, per pixel `spp` samples:
//    a position drawn from the pixel filter, a kernel offset k drawn
//    uniformly in the kernel shape, value = the scene at position - R k.
//    Deterministic: every pixel has its own counter-based random stream
//    derived from (seed, pixel index).
//
// Cards must not overlap (their images add).  DOES NOT: shade, occlude, or
// model depth differences between cards (give each card its own R by
// rendering it alone and summing if needed).
#pragma once

#include "kernel.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace pc {

struct Card {
    std::vector<cv::Point2d> corners;  // convex polygon, pixel coordinates, either winding
    double value = 1;                  // radiance inside
};

struct SynthScene {
    cv::Size size;            // image size, px
    double background = 0;    // radiance outside every card
    std::vector<Card> cards;  // non-overlapping
};

// The four corners of a width x height rectangle centred on `centre`, rotated
// by `angle` rad (from +x toward +y: clockwise on screen).  Order: counter-
// clockwise on screen, i.e. the inside is on the left of each edge as seen on
// screen (the EdgeSpec convention of edgefit.hpp).
std::vector<cv::Point2d> slanted_rect(cv::Point2d centre, double width, double height, double angle);

// Default super-sampling factor for render_exact at radius R: 16 for R <= 1
// falling to 4 for R >= 16 (radius error below ~1e-3 px, see above).
int default_supersample(double R);

// Exact-as-possible image, CV_32F, of the scene convolved with `kernel` at
// radius R (px) and the 1-px box filter; with gauss_sigma > 0 also with an
// isotropic Gaussian of that sigma (px), i.e. PixelFilter "box+gauss:sigma".
// supersample 0 means default_supersample(R).  Returns an empty Mat for an
// invalid kernel, R < 0, an empty size, supersample outside 1..64, or a
// super-sampled image over 1.2e8 samples (~1 GB of doubles).
cv::Mat render_exact(const SynthScene& scene, const Kernel& kernel, double R, int supersample = 0,
                     double gauss_sigma = 0);

// The same for any pixel filter: box_gauss with a 1-px box as above; a
// separable filter (gaussian, blackman_harris) applied exactly to the
// S x S sub-pixel image, each sub-pixel weighted by the filter's mass over
// it.  Empty, as above, or for a box of another width.
cv::Mat render_exact(const SynthScene& scene, const Kernel& kernel, double R, const PixelFilter& filter,
                     int supersample = 0);

// Monte-Carlo image, CV_32F: spp >= 1 samples a pixel, positions drawn from
// `filter` (box: uniform over its square; Gaussian: normal offsets;
// separable filters: each axis by its inverse distribution; point: the
// centre), kernel offsets uniform in the shape.  Pixels whose every
// sample is certain to land on one side of all card edges skip sampling.
// Returns an empty Mat on invalid input.
cv::Mat render_mc(const SynthScene& scene, const Kernel& kernel, double R, const PixelFilter& filter,
                  int spp, std::uint64_t seed);

// Area of the intersection of the convex polygon `poly` with the axis-aligned
// rectangle [x0, x1] x [y0, y1] (exact, by clipping).
double polygon_rect_area(const std::vector<cv::Point2d>& poly, double x0, double y0, double x1, double y1);

// Area of the intersection of the disk (centre, radius) with the rectangle
// (exact, closed form).
double disk_rect_area(cv::Point2d centre, double radius, double x0, double y0, double x1, double y1);

}  // namespace pc
