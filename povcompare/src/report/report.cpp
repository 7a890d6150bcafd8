// povcompare report DIR: the page and its Markdown twin from compare's
// output (report.hpp).
#include "report.hpp"

#include "args.hpp"
#include "commands.hpp"
#include "run.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <map>
#include <stdexcept>
#include <sys/stat.h>
#include <utility>

namespace pc {

using namespace report;

namespace {

bool is_file(const std::string &p)
{
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool is_dir(const std::string &p)
{
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// One renderer's results over rows (the worst, mean and POV-Ray's
// worst-against-expected |error| of the fits that succeeded; the times of
// the last row, the label's render).
Stats stats_of(const std::vector<Row> &rows, bool povray)
{
    Stats s;
    double sum = 0;
    for (auto &r : rows) {
        const Measured &m = povray ? r.povray : r.libdof;
        if (!m.present)
            continue;
        s.present = true;
        s.cards++;
        s.seconds = m.seconds;
        s.cpu = m.cpu_seconds;
        if (!m.ok)
            continue;
        s.ok++;
        double e = std::fabs(m.err_px);
        sum += e;
        if (!(e <= s.worst)) {
            s.worst = e;
            s.worst_target = r.target;
        }
        if (povray) {
            double x = std::fabs(m.coc_px - r.povray_expected_coc_px);
            if (!(x <= s.worst_expected))
                s.worst_expected = x;
        }
    }
    if (s.ok)
        s.mean = sum / s.ok;
    return s;
}

std::string now_text()
{
    std::time_t t = std::time(nullptr);
    char b[64];
    std::strftime(b, sizeof b, "%Y-%m-%d %H:%M %Z", std::localtime(&t));
    return b;
}

[[noreturn]] void report_usage(const std::string &m)
{
    std::cerr << "povcompare report: " << m
              << "\nusage: povcompare report DIR [--title TEXT] [--diff-scale K]" << std::endl;
    std::exit(2);
}

} // namespace

int cmd_report(int argc, char **argv)
{
    std::string dir, title = "povcompare: libdof and POV-Ray 3.7 depth of field";
    double scale = 4;
    Args a(argc, argv, 2, report_usage);
    while (a.next()) {
        if (a.is("--title"))
            title = a.text("a text");
        else if (a.is("--diff-scale"))
            scale = a.number(0, true);
        else if (a.is_option())
            a.unknown();
        else if (dir.empty())
            dir = a.arg();
        else
            a.fail("one directory only (got '" + dir + "' and '" + a.arg() + "')");
    }
    if (dir.empty())
        report_usage("needs the directory written by `povcompare compare --out DIR`");
    while (dir.size() > 1 && dir.back() == '/')
        dir.pop_back();
    auto fail = [&](const std::string &m) {
        std::cerr << "povcompare report: " << m << std::endl;
        return 2;
    };
    if (!is_dir(dir))
        return fail(dir + ": not a directory");

    std::string gnuplot = find_executable("gnuplot");
    if (gnuplot.empty())
        return fail("gnuplot was not found on PATH; the plots are drawn with it: install "
                    "Debian's gnuplot-nox (apt-get install gnuplot-nox, or scripts/deps.sh compare)");

    std::vector<Row> rows;
    std::string source;
    if (is_file(dir + "/table.json")) {
        source = "table.json";
        rows = read_table_json(dir + "/table.json");
    } else if (is_file(dir + "/table.csv")) {
        source = "table.csv";
        rows = read_table_csv(dir + "/table.csv");
    } else
        return fail(dir + " has neither table.json nor table.csv: run `povcompare compare "
                    "SCENE.pov... --out " + dir + "` first");
    if (rows.empty())
        return fail(dir + "/" + source + " has no rows");
    if (!is_file(dir + "/scenes.json"))
        return fail(dir + "/scenes.json is missing: it holds the lenses and predicted curves "
                    "and is written by `povcompare compare`; rerun compare into " + dir);
    std::map<std::string, SceneMeta> metas = read_scenes_json(dir + "/scenes.json");

    // sections in the order of the table
    std::vector<Section> secs;
    std::map<std::string, size_t> at;
    for (auto &r : rows) {
        if (!at.count(r.scene)) {
            at[r.scene] = secs.size();
            secs.emplace_back();
            secs.back().label = r.scene;
        }
        secs[at[r.scene]].rows.push_back(r);
    }
    for (auto &s : secs) {
        auto it = metas.find(s.label);
        if (it == metas.end())
            return fail(dir + "/scenes.json has no entry for '" + s.label + "' (" + source +
                        " and scenes.json come from different runs? rerun compare)");
        s.meta = it->second;
        s.lib = stats_of(s.rows, false);
        s.pov = stats_of(s.rows, true);
        s.scale = scale;
        if (!s.lib.present && !s.pov.present)
            return fail(dir + "/" + source + ": '" + s.label + "' has no measurement from either renderer");
        for (int k = 0; k < 2; k++) {
            bool present = k ? s.pov.present : s.lib.present;
            std::string exr = "images/" + s.label + (k ? "-povray.exr" : "-libdof.exr");
            if (present && !is_file(dir + "/" + exr))
                return fail(dir + "/" + exr + " is missing (the table has " +
                            (k ? "POV-Ray" : "libdof") + " results for " + s.label + ")");
        }
    }

    int n_images = 0;
    for (auto &s : secs) {
        cv::Mat lin[2];
        for (int k = 0; k < 2; k++) {
            if (!(k ? s.pov.present : s.lib.present))
                continue;
            std::string base = "images/" + s.label + (k ? "-povray" : "-libdof");
            lin[k] = read_rgb(dir + "/" + base + ".exr");
            write_png(dir + "/" + base + ".png", tone_map(lin[k]));
            s.png[k] = base + ".png";
            n_images++;
        }
        if (!lin[0].empty() && !lin[1].empty()) {
            s.diff_png = "images/" + s.label + "-diff.png";
            s.diff = write_diff(lin[0], lin[1], scale, dir + "/" + s.diff_png);
            if (s.diff.done)
                n_images++;
            else
                s.diff_png.clear();
        } else
            s.diff.why = "only one renderer was run";
        s.svg = s.label + "-coc.svg";
        plot(gnuplot, dir, s);
        n_images++;
    }

    // the summary, over every label and in total
    Stats all_lib, all_pov;
    {
        all_lib = stats_of(rows, false);
        all_pov = stats_of(rows, true);
        double tl = 0, tp = 0;
        for (auto &s : secs) {
            if (s.lib.present && std::isfinite(s.lib.seconds))
                tl += s.lib.seconds;
            if (s.pov.present && std::isfinite(s.pov.seconds))
                tp += s.pov.seconds;
        }
        all_lib.seconds = tl;
        all_pov.seconds = tp;
    }
    Page page;
    page.title = title;
    page.when = now_text();
    page.source = source;
    page.all_lib = all_lib;
    page.all_pov = all_pov;
    page.n_cards = (int)rows.size();
    page.n_images = n_images;
    page.n_tables = 1 + (int)secs.size();   // the summary and one a label
    page.secs = std::move(secs);
    write_file(dir + "/index.html", index_html(page));
    write_file(dir + "/report.md", report_md(page));
    std::cerr << "povcompare report: wrote " << dir << "/index.html and " << dir << "/report.md ("
              << count(page.secs.size(), "scene label") << ", " << count(page.n_images, "image")
              << ", " << count(page.n_tables, "table") << ")" << std::endl;
    return 0;
}

} // namespace pc
