// What a measurement of another renderer's image says beyond the blur: the
// geometry check (is the image mirrored, flipped or shifted against the
// scene's camera?), the per-edge check (do the four edges agree with the
// aperture as oriented, or with it turned by 180/N deg?), and the likely
// cause of a failed fit.  From the edge fits' positions (EdgeFit::delta) and
// blurs against the projected card corners; no libdof, so the tests can
// feed it synthetic images (synth.hpp).  docs/blur-estimator.md, "Checking
// another renderer's image", has the rules and their thresholds.
#pragma once

#include "edgefit.hpp"
#include "kernel.hpp"

#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <vector>

namespace pc {

struct CardSpec {
    std::string name;
    std::array<cv::Point2d, 4> corners;  // projected, px
    Kernel kernel;                       // the aperture as the lens images it at this card
    // The same aperture turned by 180/N deg (a polygon of N blades); no
    // vertices when there is none to test (disk, square).
    Kernel turned;
    double predicted_coc_px = 0;         // 2 R predicted
    double dark_band = -1;               // measure_card's dark_band
};

// The agreement rule of the README's accuracy promise, for one reading c
// (px) with standard error se_sq of c |c| against p: |c - p| <= a + b p or
// |c |c| - p |p|| / se_sq <= 3.
bool reading_agrees(double c, double se_sq, double p, double a, double b);

struct EdgeCheck {
    bool ok = false;        // the edge's fit converged
    double coc_px = 0;      // 2 R of this edge alone, signed
    double coc_sq_se = 0;   // standard error of coc |coc| (4 se(R2), sandwich)
    bool agrees = false;    // reading_agrees against the card's prediction
};

struct CardCheck {
    CardFit fit;
    std::array<EdgeCheck, 4> edges;  // edge k: corner k to corner k+1
    std::string cause;               // failed fit: the likely cause, in words
};

struct Diagnosis {
    std::vector<CardCheck> cards;
    // Empty when the image's cards sit where the camera puts them; else one
    // of "the image looks mirrored left-right", "... flipped top-bottom",
    // "... turned by 180 deg (mirrored left-right and flipped top-bottom)",
    // "the image looks shifted by (dx, dy) px" or a sentence saying the
    // cards were not found.
    std::string geometry;
    double shift_x = 0, shift_y = 0;  // px, the fitted shift of the image content
    // Empty, or the per-edge blurs' verdict on the aperture's orientation.
    std::string rotation;
    // Other likely causes (a pixel filter mismatch), one sentence each.
    std::vector<std::string> hints;
};

// Fits every card of `cards` in `image` with `filter`, checks each edge
// against the prediction with the tolerance a + b p (px), and runs the
// geometry and orientation checks.  filter_text names the filter in hints.
Diagnosis diagnose(const cv::Mat& image, const std::vector<CardSpec>& cards, const PixelFilter& filter,
                   const std::string& filter_text, double a, double b);

}  // namespace pc
