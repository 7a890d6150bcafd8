// The comparison report: `povcompare report DIR` turns the output of
// `povcompare compare` (table.json or table.csv, scenes.json, images/*.exr)
// into one self-contained page, DIR/index.html, and its Markdown twin,
// DIR/report.md, with PNG previews, difference images and gnuplot SVG plots.
#pragma once

#include "scene_info.hpp"

#include <string>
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

// `povcompare report DIR [--title T] [--diff-scale K]`; argv[1] is "report".
int cmd_report(int argc, char **argv);

} // namespace pc
