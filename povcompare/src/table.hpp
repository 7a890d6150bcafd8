// The comparison table: one row a card, written as CSV, Markdown and JSON
// (DIR/table.csv, table.md, table.json) and read back from the CSV or JSON.
// The Markdown is for people; nothing reads it back.
#pragma once

#include <string>
#include <vector>

namespace pc {

struct Measured {
    bool present = false;     // this renderer was run and measured
    bool ok = false;          // the fit converged
    double coc_px = 0;        // measured CoC diameter (2 R), signed: < 0 reads sharper than the filter
    double err_px = 0;        // measured - predicted
    double se_px = 0;         // standard error of coc_px
    // Standard error of the signed square coc_px |coc_px|, the quantity the
    // fit estimates without bias (docs/blur-estimator.md); NaN if unknown.
    double coc_sq_se_px2 = 0;
    // The reading's distance from the row's reference (the prediction for
    // libdof, the expected value for POV-Ray) in standard errors of the
    // signed square: z_score() below; NaN if unknown.
    double z = 0;
    double seconds = 0;       // render wall time (the whole image)
    double cpu_seconds = 0;
    std::string note;         // why not ok
};

struct Row {
    std::string scene;        // scene name plus variant, e.g. "seed-spheres@focus-0.25"
    std::string target;
    double depth_m = 0;
    int side = 0;             // -1 in front of focus, +1 behind, 0 on it
    std::string aperture;
    double f_number = 0, focus_m = 0;   // 0: pinhole, focus at infinity
    double predicted_coc_px = 0;
    // What POV-Ray's finite lens-sample pattern is expected to show: the
    // prediction times povray_blur_ratio(spp) (povray_blur.hpp).
    double povray_expected_coc_px = 0;
    int spp = 0;
    int width = 0, height = 0;
    Measured libdof, povray;
};

// z of a reading c with standard error se_sq of c |c| against a reference
// CoC r: (c |c| - r |r|) / se_sq; NaN without a standard error.
double z_score(double coc_px, double coc_sq_se_px2, double reference_px);

// Column names of the CSV, in order; the first eleven are the documented,
// stable ones.
const std::vector<std::string> &csv_columns();

std::string to_csv(const std::vector<Row> &rows);
std::string to_markdown(const std::vector<Row> &rows);
std::string to_json(const std::vector<Row> &rows);

// The per-card table as table.md shows it, cell by cell: its header, which
// columns are numbers (right-aligned), and one line of cells a row.
struct CellTable {
    std::vector<std::string> head;
    std::vector<bool> right;
    std::vector<std::vector<std::string>> body;
};
// With the scene column or without it (where a section already names it).
CellTable card_cells(const std::vector<Row> &rows, bool scene_column);
// The cells as a Markdown table.
std::string markdown_table(const CellTable &t);

// The rows of a table.json or table.csv written by to_json or to_csv (or an
// older run's, with columns missing); throws std::runtime_error naming the
// file when it cannot be read or is not such a table.
std::vector<Row> read_table_json(const std::string &path);
std::vector<Row> read_table_csv(const std::string &path);

// Writes text to path atomically (a temporary file, then rename); throws
// std::runtime_error naming the path on failure.
void write_file(const std::string &path, const std::string &text);
// The whole file; throws std::runtime_error naming it.
std::string read_file(const std::string &path);

// Formats a number with `digits` decimals; "" for NaN.
std::string fmt(double v, int digits);

// A JSON string literal (quoted, escaped).
std::string json_string(const std::string &s);
// A JSON number to 9 significant digits, or null when not finite.
std::string json_number(double v);

} // namespace pc
