// What the compare and measure commands share: their command line, a card's
// row of the table, and the tolerance a measurement is held to.
#pragma once

#include "args.hpp"
#include "card_measure.hpp"
#include "run.hpp"
#include "scene_info.hpp"
#include "table.hpp"

#include "dof.h"

#include <memory>
#include <string>
#include <vector>

namespace pc {

struct CardOptions {
    std::vector<std::string> scenes;   // compare: scenes; measure: scene and image
    std::string out;
    int width = 640, height = 480;
    bool size_given = false;
    int spp = 0, threads = 2;          // spp 0: the scene's DOF_Samples
    std::vector<std::string> declares, include_dirs, only_variants;
    bool variants = true, run_libdof = true, run_povray = true, quiet = false;
    std::string povray = "povray", doftrace, libdof_args, filter = "box";
    std::string renderer = "measured";  // measure: the owner of the measured columns
    bool report_only = false;           // measure: no verdict in the exit status
    Tolerance tol, pov_tol;
};

// argv[2 ..] of compare or measure (one option set for both: each ignores
// what does not concern it).
CardOptions read_card_options(int argc, char **argv);

// The scene read for a width x height image with every card measurable;
// throws std::runtime_error with the reader's "file:line:column: message" or
// the first problem check_targets finds.
std::unique_ptr<SceneInfo> load_cards(const std::string &path, int width, int height,
                                      const std::vector<std::string> &declares,
                                      const std::vector<std::string> &include_dirs);

// -L directories, then the scene's own directory.
std::vector<std::string> include_dirs_for(const CardOptions &o, const std::string &scene);

// Makes path and its parents; throws std::runtime_error naming it unless it
// ends up a writable directory.
void make_dirs(const std::string &path);

// The factor by which POV-Ray's lens-sample pattern of spp samples makes its
// blur read small or large (povray_blur.hpp); 1 for a pinhole.
double povray_ratio(const dof_lens &lens, int spp);

// A target's row, before any measurement: scene label, depth, lens,
// predicted and POV-Ray-expected CoC.
Row card_row(const SceneInfo &s, const Target &t, const std::string &label, int spp);

// A renderer's columns of a row from its measurement of the card
// (predicted: the row's predicted CoC, px; reference: what this renderer
// should show, the prediction for libdof and the expected CoC for POV-Ray,
// the reference of the row's z) and its render's times.
Measured measured_from(const CardMeasurement &c, double predicted, double reference,
                       const RunResult &run);

// The accuracy promise (README, "The accuracy promise"): a reading agrees
// with `expected` (the prediction itself for libdof; for POV-Ray, what its
// sample pattern should show) when
//     |measured - expected| <= A + B x predicted
// or when it is within kAgreementZ standard errors of it, measured on the
// signed square that the fit estimates without bias:
//     |z| = |measured |measured| - expected |expected|| / se <= 3,
// a 99.7 % interval for a normal z.  The first bounds the error where the
// measurement is precise, the second where its own noise is larger.  An
// unset tolerance or a renderer not run passes; a failed fit does not.  z
// is m.z, so `expected` must be the reference m was made with.
constexpr double kAgreementZ = 3;
bool within(const Tolerance &t, const Measured &m, double predicted, double expected);

// DIR/table.csv, table.md and table.json.
void write_tables(const std::string &dir, const std::vector<Row> &rows);

} // namespace pc
