// DIR/scenes.json: what compare knows of each rendered label beyond the
// table -- the lens, the image and the predicted CoC over depth -- written
// by compare for report, which draws its curves and captions from it.
#pragma once

#include "scene_info.hpp"

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace pc {

// One entry of DIR/scenes.json for a rendered label: the lens and image
// parameters and the predicted CoC sampled over depth (about 200 depths,
// log-spaced over [0.5 x nearest card, 2 x farthest card], widened to take in
// the focus, plus the focus itself), and POV-Ray's expected factor
// (povray_expected_coc_px / predicted_coc_px).  A JSON object, no newline.
std::string scene_json(const SceneInfo &s, const std::string &label, int spp,
                       double povray_factor);

// The whole file from the entries above: {"scenes": [ ... ]}.
std::string scenes_json(const std::vector<std::string> &entries);

// An entry as read back.
struct SceneMeta {
    std::string label;
    double focal_length = NAN, f_number = 0, focus = INFINITY, film_w = NAN, film_h = NAN;  // m
    std::string aperture, fov_model, fit;
    int blades = 0, width = 0, height = 0, spp = 0;
    double povray_factor = 1;
    std::vector<std::pair<double, double>> curve;   // (depth m, predicted CoC px)
};

// The entries of a scenes.json by label; throws std::runtime_error naming
// the file when it is not one, or an entry lacks its label or curve.
std::map<std::string, SceneMeta> read_scenes_json(const std::string &path);

} // namespace pc
