// The comparison table: one row a target, written as CSV, Markdown and JSON.
#pragma once

#include <string>
#include <vector>

namespace pc {

struct Measured {
    bool present = false;     // this renderer was run and measured
    bool ok = false;          // the fit converged
    double coc_px = 0;        // measured CoC diameter (2 R)
    double err_px = 0;        // measured - predicted
    double se_px = 0;         // standard error of coc_px
    double seconds = 0;       // render wall time (the whole image)
    double cpu_seconds = 0;
    std::string note;         // why not ok
};

struct Row {
    std::string scene;        // scene name plus variant, e.g. "seed-spheres@focus-0.25"
    std::string target;
    double depth_m = 0;
    int side = 0;
    std::string aperture;
    double f_number = 0, focus_m = 0;
    double predicted_coc_px = 0;
    // What POV-Ray's finite lens-sample pattern is expected to show: the
    // prediction times povray_blur_ratio(spp) (povray_blur.hpp).
    double povray_expected_coc_px = 0;
    int spp = 0;
    int width = 0, height = 0;
    Measured libdof, povray;
};

// Column names of the CSV, in order; the first eleven are the documented,
// stable ones.
const std::vector<std::string> &csv_columns();

std::string to_csv(const std::vector<Row> &rows);
std::string to_markdown(const std::vector<Row> &rows);
std::string to_json(const std::vector<Row> &rows);

// Writes text to path atomically (a temporary file, then rename); throws
// std::runtime_error naming the path on failure.
void write_file(const std::string &path, const std::string &text);

// Formats a number with `digits` decimals; "" for NaN.
std::string fmt(double v, int digits);

// A JSON string literal (quoted, escaped).
std::string json_string(const std::string &s);

} // namespace pc
