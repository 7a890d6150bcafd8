// References the speed/accuracy commands (sweep, corpus) score renders
// against, in luminance (the mean of R, G, B, as read_luminance reads a
// render), and the RMSE between two images.
#pragma once

#include "scene_info.hpp"

#include <opencv2/core.hpp>

namespace pc {

// The sampler seed of a rendered reference; the scored renders use seed 0,
// so a reference never shares their samples (at the same seed its first
// samples would be theirs, and flatter their RMSE).  corpus renders its
// reference in two halves, at this seed and the next.
constexpr unsigned kReferenceSeed = 0x5eed;

// The exact image of a scene of fronto-parallel emissive cards whose blurs
// do not overlap: each card's pinhole image convolved with its aperture
// kernel at its CoC and the 1-px box filter (synth.hpp), card by card over
// its own region, on a black background.  Throws std::runtime_error when a
// card's image cannot be built.
cv::Mat exact_reference(const SceneInfo &s);

// True when exact_reference is the scene's exact image: every object is a
// card (SceneInfo's targets), no light, a black background, and the cards
// pass check_targets (on-screen, blurs apart).
bool has_exact_reference(const SceneInfo &s);

// The root-mean-square difference of two same-size single-channel images.
double rmse(const cv::Mat &a, const cv::Mat &b);

// (a - b)^2 per pixel, in doubles: what rmse averages.
cv::Mat squared_error(const cv::Mat &a, const cv::Mat &b);

} // namespace pc
