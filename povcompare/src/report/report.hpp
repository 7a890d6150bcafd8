// The pieces of `povcompare report DIR` (report.cpp, the command): it turns
// the output of `povcompare compare` (table.json or table.csv, scenes.json,
// images/*.exr) into one self-contained page, DIR/index.html, and its
// Markdown twin, DIR/report.md, with PNG previews (images.cpp), difference
// images, gnuplot SVG plots (plot.cpp) and the pages' text (page.cpp).
#pragma once

#include "scenes_json.hpp"
#include "table.hpp"

#include <opencv2/core.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace pc {
namespace report {

// ------------------------------------------------------------ images.cpp

// An EXR render as linear BGR CV_32F (grey and alpha images converted, NaN
// read as 0); throws std::runtime_error naming the file.
cv::Mat read_rgb(const std::string &path);

// linear -> clamp to [0, 1] -> sRGB encoding -> 8 bit
cv::Mat tone_map(const cv::Mat &lin);

// Writes a PNG whole or not at all; throws std::runtime_error naming it.
void write_png(const std::string &path, const cv::Mat &m);

struct DiffStats {
    bool done = false;
    std::string why;                  // why there is no difference image
    double max = 0, mean = 0, saturated = 0;   // of sum |a - b| over R, G, B
    int max_x = 0, max_y = 0;
};

// The grey image min(1, scale x sum |a - b|), written to path when the two
// renders have one size.
DiffStats write_diff(const cv::Mat &a, const cv::Mat &b, double scale, const std::string &path);

// ------------------------------------------------------------ one scene label

// One renderer's results over some rows.
struct Stats {
    bool present = false;
    int cards = 0, ok = 0;
    double worst = NAN, mean = NAN, worst_expected = NAN;   // |error|, px
    double seconds = NAN, cpu = NAN;                        // render times, s
    std::string worst_target;
};

// One scene label's rows, lens, statistics and image files.
struct Section {
    std::string label;
    std::vector<Row> rows;
    SceneMeta meta;
    Stats lib, pov;
    std::string png[2];       // relative paths, "" when that renderer was not run
    std::string diff_png, svg;
    DiffStats diff;
    double scale = 4;
};

// plot.cpp: DIR/<svg> of measured against predicted CoC over depth, and the
// residuals, drawn by gnuplot; throws std::runtime_error (keeping the
// script) when gnuplot fails.
void plot(const std::string &gnuplot, const std::string &dir, const Section &sec);

// ------------------------------------------------------------ page.cpp

struct Page {
    std::string title, when, source;   // source: table.json or table.csv
    std::vector<Section> secs;
    Stats all_lib, all_pov;            // over every label; seconds summed
    int n_cards = 0, n_images = 0, n_tables = 0;
};

std::string index_html(const Page &p);
std::string report_md(const Page &p);

// "4.2 m", "∞" (focus distances)
std::string metres(double m);
// "1 scene label", "3 cards"
std::string count(size_t n, const char *what);

} // namespace report
} // namespace pc
