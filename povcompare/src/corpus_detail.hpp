// What povcompare corpus's two halves share: the renders' points and the
// scenes' summary rows that corpus.cpp forms in its jobs and carries in
// their results, and that corpus_tabulate.cpp reads back and writes as
// points.csv, the summaries, summary.md and the plots.
#pragma once

#include "fronts.hpp"
#include "json_read.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace pc {
namespace corpus_detail {

// The RMSE the summary is read at: uniform libdof's at this many spp.
constexpr int kSummarySpp = 64;

// POV-Ray's adaptive stop: blur_samples MIN, MAX with a confidence and a
// variance (scenes/libdof.inc: DOF_MinSamples, DOF_Samples, DOF_Confidence,
// DOF_Variance).
struct Grid {
    std::vector<int> mins = {4, 16}, maxs = {64, 256};
    std::vector<double> confs = {0.9, 0.99}, vars = {1e-3, 1e-4, 1e-5};
};

struct Setting {
    int min = 0, max = 0;
    double conf = NAN, var = NAN;
};

// One render.  A job's result carries every field (point_json, point_of):
// a new column is a field here, there and in corpus_tabulate's writer.
struct Point {
    std::string scene, size, renderer, method, setting;
    int spp = 0;              // samples per pixel (POV-Ray adaptive: its maximum)
    Setting grid;             // POV-Ray adaptive only
    double rays = NAN;        // camera rays; NaN where the renderer does not tell
    double wall = 0, wall_ns = NAN, cpu = 0, startup = 0;
    double rmse = 0, rmse_corr = 0, ref_noise = 0;
    // libdof's own timings (its EXR's libdofRenderSeconds and
    // libdofReconstructSeconds; NaN where it does not reconstruct, and for
    // POV-Ray)
    double render_s = NAN, recon_s = NAN;
    bool on_front = false;
    // a reconstruct render whose pilot fell back (its EXR's
    // libdofReconstructFellBack): uniform's or adaptive's image
    bool fell_back = false;
};

// One value read off a curve or front, and where it stands.
struct Reading {
    double v = NAN;
    Reach reach = Reach::unreached;
};

// A scene's summary row, formed within its job (summary_json, summary_of
// carry it to the merge).
struct Summary {
    std::string scene, ref_kind;
    double target = NAN, target_corr = NAN, ref_noise = 0;
    double uniform_rays = NAN, startup_libdof = NAN, startup_povray = NAN;
    double ref_wall = 0, elapsed = 0;   // s: the reference's renders; everything for the scene
    Reading adaptive_rays, reconstruct_rays, libdof_s, povray_s, libdof_ns, povray_ns;
    double ray_ratio = NAN, reconstruct_ratio = NAN, time_ratio = NAN, time_ratio_ns = NAN;
    // reconstruction's cap (pc::reconstruct_cap): the share of uniform's
    // squared error at kSummarySpp in the pixels reconstruction keeps as
    // their own mean, the ray ratio that share allows, and whether that
    // ratio lies beyond uniform's spp list (read on the extended line)
    double kept_share = NAN, recon_cap = NAN;
    bool cap_extended = false;
    // the cap from the samples within each pixel's reach (pc::reach_cap):
    // it takes in the kept pixels as well
    double reach_cap = NAN;
    // reconstruction at equal wall time: uniform's at kSummarySpp (its wall
    // time, start-up included) over reconstruction's front read at the
    // target RMSE
    double uniform_s = NAN, reconstruct_time_ratio = NAN;
    Reading reconstruct_s;
    // reconstruction from adaptive's samples (--adaptive --reconstruct):
    // the same two ratios
    Reading ar_rays, ar_s;
    double ar_ratio = NAN, ar_time_ratio = NAN;
    // how many of each way's renders fell back, of how many
    int recon_fell = 0, recon_n = 0, ar_fell = 0, ar_n = 0;
    // where reconstruction pays at equal wall time (pc::breakeven_factor):
    // doftrace's own wall seconds a camera ray at kSummarySpp, and how many
    // times dearer a ray must be for each way of reconstructing to take
    // less time than uniform at the target
    double ray_s = NAN;
    Reading recon_breakeven, ar_breakeven;
    std::string povray_setting, libdof_setting;
};

// The start-up render: parse, build and process start, with almost no
// rendering (8 x 6 pixels, 1 sample).
constexpr int kStartupW = 8, kStartupH = 6;

// A scene's name: its file's, without the directory and ".pov".
std::string base_name(const std::string &scene);

// Formatting for the tables.
std::string short_num(double v);                 // "0.9", "1e-4", "256"
std::string decimal(double v);
std::string sig(double v, int digits = 6);
std::string csv_field(const std::string &s);
std::string setting_name(const Setting &s);
std::string grid_text(const Grid &g);
std::vector<Setting> settings_of(const Grid &g);

// The curves a summary reads, and its readings.
std::vector<CostError> wall_curve(const std::vector<const Point *> &v, bool with_startup);
std::vector<CostError> rays_curve(const std::vector<const Point *> &v);
Reading read_at(const std::vector<CostError> &c, double target, bool front);
std::string md_reading(const Reading &r, int digits);
std::string md_ratio(const Reading &a, const Reading &b, double ratio, int digits);

// A job's result, back from its JSON.
Point point_of(const Json &j);
Summary summary_of(const Json &j);

} // namespace corpus_detail
} // namespace pc
