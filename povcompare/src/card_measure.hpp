// Measuring a rendered image of a scene: read the EXR, fit every card with
// the kernel its lens images (lens_kernel.hpp) and the renderer's pixel
// filter (docs/blur-estimator.md).
#pragma once

#include "diagnose.hpp"
#include "edgefit.hpp"
#include "kernel.hpp"
#include "scene_info.hpp"

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pc {

struct CardMeasurement {
    bool ok = false;
    double coc_px = 0;        // 2 R, signed (edgefit.hpp: < 0 where noise made the edge sharper than the filter)
    double se_px = 0;         // 2 se(R)
    double coc_sq_se_px2 = 0; // standard error of the signed square sign(R) (2 R)^2 = 4 R2
    double R = 0;
    int edges_used = 0;
    double chi2 = 0;
    std::string note;         // why not ok
};

// A pixel filter from text ("box", "box:1.5", "box+gauss:0.5", "point");
// throws std::invalid_argument with the reason.
PixelFilter parse_filter(const std::string &text);

// The size of an OpenEXR image, or false and a reason (not a file, not an
// OpenEXR file, truncated or unreadable).
bool exr_size(const std::string &path, int &w, int &h, std::string &why);

// The image's luminance (mean of R, G, B) as CV_32F; throws
// std::runtime_error naming the file when it cannot be read, is not an EXR,
// or is not width x height.
cv::Mat read_luminance(const std::string &path, int width, int height);

// The scene's targets as the checks of diagnose.hpp take them: projected
// corners, the kernel its lens images at each, and for a polygon aperture
// the same turned by 180/N deg.
std::vector<CardSpec> card_specs(const SceneInfo &s);

// Fits every target of the scene in the image at `path`.
std::vector<CardMeasurement> measure_image(const SceneInfo &s, const std::string &path,
                                           const PixelFilter &filter);
std::vector<CardMeasurement> measure_image(const SceneInfo &s, const cv::Mat &lum,
                                           const PixelFilter &filter);

} // namespace pc
