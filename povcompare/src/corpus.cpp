// povcompare corpus: the speed/accuracy trade on a corpus of scenes, front
// against front.
//
// Per scene and image size: a reference (exact for scenes of emissive cards
// alone, else a uniform libdof render in two halves at seeds no scored
// render uses, whose difference measures the reference's own noise); libdof
// uniform (jittered) and adaptive at each --spp; POV-Ray at blur_samples
// N,N for each --povray-spp and with its adaptive stop over a grid of
// settings; every render timed (median of --repeat runs, the same threads
// in both renderers) beside a tiny render of the same scene that measures
// the renderer's start-up.  A renderer's front is the lower-left Pareto set
// of (wall time, RMSE) over all its renders; the summary reads both fronts,
// and adaptive's curve of camera rays, at the RMSE uniform libdof reaches
// at 64 spp (fronts.hpp: log-log interpolation).
#include "args.hpp"
#include "card_measure.hpp"
#include "commands.hpp"
#include "exr_channels.hpp"
#include "fronts.hpp"
#include "card_rows.hpp"
#include "jobs.hpp"
#include "reference.hpp"
#include "run.hpp"
#include "scene_info.hpp"
#include "table.hpp"

#include "dof_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace pc {

namespace {

// The RMSE the summary is read at: uniform libdof's at this many spp.
constexpr int kSummarySpp = 64;
// The start-up render: parse, build and process start, with almost no
// rendering (8 x 6 pixels, 1 sample).
constexpr int kStartupW = 8, kStartupH = 6;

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
    bool on_front = false;
};

struct Failed {
    std::string what, log;
};

// A number as a short text: "0.9", "1e-4", "256".
std::string short_num(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    std::string s = b;
    size_t e = s.find("e-0");
    if (e != std::string::npos)
        s.erase(e + 2, 1);
    return s;
}

// A number as a plain decimal literal, no exponent: what POV-Ray's
// Declare= reads whole (args.hpp, check_declare).
std::string decimal(double v)
{
    char b[64];
    std::snprintf(b, sizeof b, "%.12f", v);
    std::string s = b;
    while (s.size() > 1 && s.back() == '0')
        s.pop_back();
    if (s.back() == '.')
        s.pop_back();
    return s;
}

// Significant digits for the CSV files; "" for NaN.
std::string sig(double v, int digits = 6)
{
    if (!std::isfinite(v))
        return "";
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    return b;
}

// A CSV field: quoted when it holds a comma or a quote ("blur_samples 64,64").
std::string csv_field(const std::string &s)
{
    if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string setting_name(const Setting &s)
{
    return "adaptive min " + std::to_string(s.min) + " max " + std::to_string(s.max) + " conf " +
           short_num(s.conf) + " var " + short_num(s.var);
}

std::string grid_text(const Grid &g)
{
    auto list = [](auto &v) {
        std::string s;
        for (auto &x : v)
            s += (s.empty() ? "" : ",") + short_num((double)x);
        return "{" + s + "}";
    };
    return "min " + list(g.mins) + " x max " + list(g.maxs) + " x confidence " + list(g.confs) +
           " x variance " + list(g.vars);
}

// "min=4,16:max=64,256:conf=0.9,0.99:var=1e-3,1e-4,1e-5" (any of the four
// left out keeps its default), or "none" for no adaptive POV-Ray renders.
Grid parse_grid(Args &a, const std::string &text)
{
    Grid g;
    if (text == "none") {
        g.mins.clear();
        return g;
    }
    std::stringstream ss(text);
    std::string part;
    auto bad = [&](const std::string &why) {
        a.fail("--povray-grid expects min=A,B:max=C,D:conf=E,F:var=G,H (" + why + "), got '" + text + "'");
    };
    while (std::getline(ss, part, ':')) {
        size_t eq = part.find('=');
        if (eq == std::string::npos)
            bad("no '=' in '" + part + "'");
        std::string key = part.substr(0, eq);
        std::vector<double> vals;
        std::stringstream vs(part.substr(eq + 1));
        std::string v;
        while (std::getline(vs, v, ',')) {
            char *end = nullptr;
            double x = std::strtod(v.c_str(), &end);
            if (v.empty() || *end || !std::isfinite(x))
                bad("'" + v + "' is not a number");
            vals.push_back(x);
        }
        if (vals.empty())
            bad("no values for " + key);
        if (key == "min" || key == "max") {
            std::vector<int> ints;
            for (double x : vals) {
                if (x != std::floor(x) || x < 1 || x > DOF_MAX_SAMPLES)
                    bad(key + " takes whole sample counts 1.." + std::to_string(DOF_MAX_SAMPLES));
                ints.push_back((int)x);
            }
            (key == "min" ? g.mins : g.maxs) = ints;
        } else if (key == "conf") {
            for (double x : vals)
                if (!(x > 0 && x < 1))
                    bad("a confidence is between 0 and 1");
            g.confs = vals;
        } else if (key == "var") {
            for (double x : vals)
                if (!(x > 0))
                    bad("a variance is > 0");
            g.vars = vals;
        } else {
            bad("unknown key '" + key + "'");
        }
    }
    return g;
}

// The grid's settings, those with min <= max (POV-Ray refuses the others).
std::vector<Setting> settings_of(const Grid &g)
{
    std::vector<Setting> v;
    for (int mn : g.mins)
        for (int mx : g.maxs)
            for (double c : g.confs)
                for (double var : g.vars)
                    if (mn <= mx)
                        v.push_back({mn, mx, c, var});
    return v;
}

// POV-Ray's camera rays from its statistics (+GS): "Rays:" counts every ray
// it traced but shadow rays, "Reflected Rays:", "Refracted Rays:" and
// "Transmitted Rays:" the secondary ones among them (docs/povray-focal-blur.md,
// "Counting camera rays").
// NaN when the file has no "Rays:" line.
double povray_camera_rays(const std::string &path)
{
    std::ifstream in(path);
    std::string line;
    double total = NAN, secondary = 0;
    while (std::getline(in, line)) {
        size_t i = line.find_first_not_of(" \t");
        if (i == std::string::npos)
            continue;
        std::string l = line.substr(i);
        auto value = [&](const char *key) {
            size_t n = std::strlen(key);
            return l.compare(0, n, key) == 0 ? std::strtod(l.c_str() + n, nullptr) : NAN;
        };
        double v;
        if (std::isfinite(v = value("Rays:")))
            total = v;
        else if (std::isfinite(v = value("Reflected Rays:")) || std::isfinite(v = value("Refracted Rays:")) ||
                 std::isfinite(v = value("Transmitted Rays:")))
            secondary += v;
    }
    double cam = total - secondary;
    return std::isfinite(cam) && cam > 0 ? cam : NAN;
}

// Runs `render` `repeat` times; the run of median wall time.
template <class F> RunResult timed(F render, int repeat, const std::string &what)
{
    std::vector<RunResult> runs;
    for (int i = 0; i < repeat; i++) {
        RunResult r = render();
        if (r.status != 0)
            throw Failed{what, r.log};
        runs.push_back(r);
    }
    std::sort(runs.begin(), runs.end(), [](const RunResult &x, const RunResult &y) { return x.wall_s < y.wall_s; });
    return runs[runs.size() / 2];
}

std::vector<CostError> wall_curve(const std::vector<const Point *> &v, bool with_startup)
{
    std::vector<CostError> c;
    for (auto *p : v)
        c.push_back({with_startup ? p->wall : p->wall_ns, p->rmse});
    return c;
}

std::vector<CostError> rays_curve(const std::vector<const Point *> &v)
{
    std::vector<CostError> c;
    for (auto *p : v)
        c.push_back({p->rays, p->rmse});
    return c;
}

// One value read off a curve or front, and where it stands.
struct Reading {
    double v = NAN;
    Reach reach = Reach::unreached;
};

Reading read_at(const std::vector<CostError> &c, double target, bool front)
{
    Reading r;
    r.v = front ? front_cost_at(c, target, &r.reach) : cost_at(c, target, &r.reach);
    return r;
}

// A reading for the Markdown table: "<= 1.23" for a bound, "not reached".
std::string md_reading(const Reading &r, int digits)
{
    if (r.reach == Reach::unreached)
        return "not reached";
    return (r.reach == Reach::bound ? "≤ " : "") + fmt(r.v, digits);
}

// The ratio a / b of two readings, with the direction a bound gives it.
std::string md_ratio(const Reading &a, const Reading &b, double ratio, int digits)
{
    if (a.reach == Reach::unreached || b.reach == Reach::unreached || !std::isfinite(ratio))
        return "—";
    bool a_bound = a.reach == Reach::bound, b_bound = b.reach == Reach::bound;
    if (a_bound && b_bound)
        return fmt(ratio, digits) + " (both bounds)";
    return (a_bound ? "≤ " : b_bound ? "≥ " : "") + fmt(ratio, digits);
}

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
    // reconstruction at equal wall time: uniform's at kSummarySpp (its wall
    // time, start-up included) over reconstruction's front read at the
    // target RMSE
    double uniform_s = NAN, reconstruct_time_ratio = NAN;
    Reading reconstruct_s;
    // reconstruction from adaptive's samples (--adaptive --reconstruct):
    // the same two ratios
    Reading ar_rays, ar_s;
    double ar_ratio = NAN, ar_time_ratio = NAN;
    std::string povray_setting, libdof_setting;
};

// What every job of a corpus run shares.
struct CorpusSettings {
    std::vector<std::string> include_dirs;
    std::string doftrace, pov, img_dir;
    std::vector<int> counts, adaptive_counts, reconstruct_counts, ar_counts, pov_counts;
    std::vector<Setting> settings;
    int threads = 2, repeat = 1, ref_spp = 0;
    bool quiet = false, keep = false;
};

struct CorpusJob {
    std::vector<Point> points;
    Summary summary;
};

std::string base_name(const std::string &scene)
{
    std::string n = scene.substr(scene.find_last_of('/') + 1);
    if (n.size() > 4 && n.compare(n.size() - 4, 4, ".pov") == 0)
        n.resize(n.size() - 4);
    return n;
}

// One job: a scene at one size, every render of both renderers, its start-up
// renders and its reference (so that every time ratio of its summary row
// compares renders of one host); its points and its summary row.
CorpusJob corpus_job(const CorpusSettings &o, const std::string &scene, int w, int h)
{
    const std::string &doftrace = o.doftrace, &pov = o.pov, &img_dir = o.img_dir;
    const std::vector<int> &counts = o.counts, &adaptive_counts = o.adaptive_counts,
                           &reconstruct_counts = o.reconstruct_counts, &ar_counts = o.ar_counts,
                           &pov_counts = o.pov_counts;
    const std::vector<Setting> &settings = o.settings;
    const int threads = o.threads, repeat = o.repeat, ref_spp = o.ref_spp;
    const bool keep = o.keep;
    auto say = [&](const std::string &m) {
        if (!o.quiet)
            std::cerr << "povcompare: corpus: " << m << "\n";
    };
    auto drop = [&](const std::string &path) {
        if (!keep)
            unlink(path.c_str());
    };
    make_dirs(img_dir);
    std::vector<Point> points;
    std::vector<std::string> incs = o.include_dirs;
    incs.push_back(scene.find('/') == std::string::npos ? "." : scene.substr(0, scene.find_last_of('/')));
    std::string sname = base_name(scene);
    try {
        std::string size = std::to_string(w) + "x" + std::to_string(h);
        std::string tag = sname + " " + size;
        auto t_scene = std::chrono::steady_clock::now();
        std::unique_ptr<SceneInfo> info = load_scene(scene, w, h, {}, incs);
        RenderSpec base;
        base.scene = scene;
        base.width = w;
        base.height = h;
        base.threads = threads;
        base.include_dirs = incs;
        std::string stem = img_dir + "/" + sname + "-" + size;

        // start-up: cheap, so never fewer than 3 runs
        int startup_repeat = std::max(3, repeat);
        RenderSpec tiny = base;
        tiny.width = kStartupW;
        tiny.height = kStartupH;
        tiny.spp = 1;
        tiny.out_exr = stem + "-startup-libdof.exr";
        say(tag + ": start-up, doftrace at 8x6, 1 spp");
        double su_lib = timed([&] { return render_libdof(doftrace, tiny); }, startup_repeat,
                              "doftrace (start-up render)").wall_s;
        unlink(tiny.out_exr.c_str());
        tiny.out_exr = stem + "-startup-povray.exr";
        say(tag + ": start-up, POV-Ray at 8x6, 1 spp");
        double su_pov = timed([&] { return render_povray(pov, tiny); }, startup_repeat,
                              "POV-Ray (start-up render)").wall_s;
        unlink(tiny.out_exr.c_str());

        // the reference
        cv::Mat ref, noise2;   // noise2: the reference's noise variance per pixel (0 if exact)
        double noise = 0, ref_wall = 0;
        std::string ref_kind;
        if (has_exact_reference(*info)) {
            say(tag + ": reference, exact (emissive cards only)");
            ref = exact_reference(*info);
            ref_kind = "exact";
        } else {
            cv::Mat half[2];
            for (int k = 0; k < 2; k++) {
                RenderSpec rs = base;
                rs.spp = ref_spp / 2;
                rs.extra = "--sampler jittered --seed " + std::to_string(kReferenceSeed + k);
                rs.out_exr = stem + "-reference-" + std::to_string(k + 1) + ".exr";
                say(tag + ": reference half " + std::to_string(k + 1) + ", libdof uniform at " +
                    std::to_string(rs.spp) + " spp");
                ref_wall += timed([&] { return render_libdof(doftrace, rs); }, 1, "doftrace (reference)").wall_s;
                half[k] = read_luminance(rs.out_exr, w, h);
                drop(rs.out_exr);
            }
            // two independent halves of per-pixel noise variance s2 each:
            // their mean has s2 / 2, their difference 2 s2
            noise = rmse(half[0], half[1]) / 2;
            ref = (half[0] + half[1]) * 0.5;
            // per pixel: E[(h0 - h1)^2] / 4 is the variance of their mean
            noise2 = squared_error(half[0], half[1]) * 0.25;
            ref_kind = "libdof uniform " + std::to_string(ref_spp) + " spp, two halves at seeds " +
                       std::to_string(kReferenceSeed) + " and " + std::to_string(kReferenceSeed + 1);
        }

        // uniform's squared error per pixel at each spp, the reference's
        // noise in it; the reconstruct render's `kind` channel at each spp
        std::vector<std::pair<int, cv::Mat>> uniform_err2, recon_kinds;
        auto score = [&](Point p, const RunResult &r, const std::string &exr) {
            p.scene = sname;
            p.size = size;
            p.wall = r.wall_s;
            p.cpu = r.cpu_s;
            p.startup = p.renderer == "libdof" ? su_lib : su_pov;
            p.wall_ns = p.wall - p.startup > 0 ? p.wall - p.startup : NAN;
            cv::Mat img = read_luminance(exr, w, h);
            p.rmse = rmse(img, ref);
            if (p.renderer == "libdof" && p.method == "uniform")
                uniform_err2.push_back({p.spp, squared_error(img, ref)});
            if (p.renderer == "libdof" && p.method == "reconstruct") {
                std::string why;
                cv::Mat k = read_exr_channel(exr, "kind", why);
                if (k.empty() || k.rows != h || k.cols != w)
                    throw std::runtime_error(exr + ": no channel `kind` of " + std::to_string(w) + " x " +
                                             std::to_string(h) + (why.empty() ? "" : ": " + why));
                recon_kinds.push_back({p.spp, k});
            }
            p.ref_noise = noise;
            p.rmse_corr = std::sqrt(std::max(0.0, p.rmse * p.rmse - noise * noise));
            if (!std::isfinite(p.rmse))
                throw std::runtime_error(exr + ": the RMSE is not finite");
            drop(exr);
            points.push_back(p);
        };
        // uniform, adaptive, reconstruct (every sample reused by every
        // pixel that sees it) and reconstruct from adaptive's samples, each
        // at its spp list
        for (int method = 0; method < 4; method++)
            for (int n : method == 1   ? adaptive_counts
                         : method == 2 ? reconstruct_counts
                         : method == 3 ? ar_counts
                                       : counts) {
                static const char *const names[] = {"uniform", "adaptive", "reconstruct", "adaptive-reconstruct"};
                static const char *const flags[] = {"--sampler jittered", "--sampler jittered --adaptive",
                                                    "--sampler jittered --reconstruct",
                                                    "--sampler jittered --adaptive --reconstruct"};
                Point p;
                p.renderer = "libdof";
                p.method = names[method];
                p.setting = "libdof " + p.method + " " + std::to_string(n) + " spp";
                p.spp = n;
                RenderSpec rs = base;
                rs.spp = n;
                rs.extra = flags[method];
                rs.out_exr = stem + "-libdof-" + p.method + "-" + std::to_string(n) + ".exr";
                say(tag + ": libdof " + p.method + " at " + std::to_string(n) + " spp");
                RunResult r = timed([&] { return render_libdof(doftrace, rs); }, repeat,
                                    "doftrace (" + p.setting + ")");
                p.rays = read_exr_double_attr(rs.out_exr, "libdofCameraRays");
                score(p, r, rs.out_exr);
            }
        bool pov_rays_trusted = true;
        auto povray_point = [&](Point p, RenderSpec rs) {
            rs.povray_stats = rs.out_exr.substr(rs.out_exr.find_last_of('/') + 1) + ".stats.txt";
            std::string stats = img_dir + "/" + rs.povray_stats;
            say(tag + ": POV-Ray " + p.setting);
            RunResult r = timed([&] { return render_povray(pov, rs); }, repeat, "POV-Ray (" + p.setting + ")");
            p.rays = povray_camera_rays(stats);
            unlink(stats.c_str());
            score(p, r, rs.out_exr);
        };
        for (int n : pov_counts) {
            Point p;
            p.renderer = "povray";
            p.method = "uniform";
            p.setting = "blur_samples " + std::to_string(n) + "," + std::to_string(n);
            p.spp = n;
            RenderSpec rs = base;
            rs.spp = n;
            rs.out_exr = stem + "-povray-uniform-" + std::to_string(n) + ".exr";
            povray_point(p, rs);
            // at N,N the count is known: a statistics reading that
            // misses it is not trusted for any render
            Point &q = points.back();
            if (std::isfinite(q.rays) && q.rays != (double)w * h * n) {
                std::cerr << "povcompare: corpus: " << tag << ": POV-Ray's statistics give " << q.rays
                          << " camera rays at " << q.setting << ", not " << (double)w * h * n
                          << ": its counts are left empty\n";
                pov_rays_trusted = false;
            }
        }
        for (auto &g : settings) {
            Point p;
            p.renderer = "povray";
            p.method = "adaptive";
            p.setting = setting_name(g);
            p.spp = g.max;
            p.grid = g;
            RenderSpec rs = base;
            rs.spp = g.max;
            rs.declares = {"DOF_MinSamples=" + std::to_string(g.min), "DOF_Confidence=" + decimal(g.conf),
                           "DOF_Variance=" + decimal(g.var)};
            rs.out_exr = stem + "-povray-adaptive-" + std::to_string(g.min) + "-" + std::to_string(g.max) +
                         "-" + short_num(g.conf) + "-" + short_num(g.var) + ".exr";
            povray_point(p, rs);
        }

        if (!pov_rays_trusted)
            for (auto &p : points)
                if (p.scene == sname && p.size == size && p.renderer == "povray")
                    p.rays = NAN;

        // fronts and the summary row
        std::vector<Point *> lib, povp;
        for (auto &p : points)
            if (p.scene == sname && p.size == size)
                (p.renderer == "libdof" ? lib : povp).push_back(&p);
        auto cview = [](const std::vector<Point *> &v) {
            return std::vector<const Point *>(v.begin(), v.end());
        };
        for (auto *set : {&lib, &povp}) {
            auto c = wall_curve(cview(*set), true);
            for (size_t i : pareto_front(c))
                (*set)[i]->on_front = true;
        }
        Summary s;
        s.scene = sname;
        s.ref_kind = ref_kind;
        s.ref_noise = noise;
        s.startup_libdof = su_lib;
        s.startup_povray = su_pov;
        s.ref_wall = ref_wall;
        s.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_scene).count();
        std::vector<const Point *> adaptive, reconstruct, adaptive_reconstruct;
        for (auto *p : lib) {
            if (p->method == "uniform" && p->spp == kSummarySpp) {
                s.target = p->rmse;
                s.target_corr = p->rmse_corr;
                s.uniform_rays = p->rays;
                s.uniform_s = p->wall;
            }
            if (p->method == "adaptive")
                adaptive.push_back(p);
            if (p->method == "reconstruct")
                reconstruct.push_back(p);
            if (p->method == "adaptive-reconstruct")
                adaptive_reconstruct.push_back(p);
        }
        s.ar_rays = read_at(rays_curve(adaptive_reconstruct), s.target, false);
        s.ar_ratio = s.uniform_rays / s.ar_rays.v;
        s.ar_s = read_at(wall_curve(adaptive_reconstruct, true), s.target, true);
        s.ar_time_ratio = s.uniform_s / s.ar_s.v;
        s.reconstruct_rays = read_at(rays_curve(reconstruct), s.target, false);
        s.reconstruct_ratio = s.uniform_rays / s.reconstruct_rays.v;
        s.reconstruct_s = read_at(wall_curve(reconstruct, true), s.target, true);
        s.reconstruct_time_ratio = s.uniform_s / s.reconstruct_s.v;
        {
            // the kept pixels of the reconstruct render at the largest spp
            // up to kSummarySpp (the sharp test depends on the samples)
            const cv::Mat *kinds = nullptr;
            int kinds_spp = 0;
            for (auto &k : recon_kinds)
                if (k.first <= kSummarySpp && k.first > kinds_spp) {
                    kinds = &k.second;
                    kinds_spp = k.first;
                }
            if (noise2.empty())
                noise2 = cv::Mat::zeros(h, w, CV_64F);
            if (kinds) {
                cv::Mat kept = (*kinds >= DOF_RECON_FIXED) & (*kinds <= DOF_RECON_COMPLEX);
                double nkept = cv::countNonZero(kept);
                std::vector<std::pair<int, double>> ks;
                double all = NAN;
                std::sort(uniform_err2.begin(), uniform_err2.end(),
                          [](const auto &a, const auto &b) { return a.first < b.first; });
                for (auto &e : uniform_err2) {
                    // the render's own squared error: the reference's
                    // noise taken out pixel by pixel
                    cv::Mat own = e.second - noise2;
                    double in_kept = nkept > 0 ? cv::mean(own, kept)[0] * nkept : 0.0;
                    ks.push_back({e.first, std::max(0.0, in_kept)});
                    if (e.first == kSummarySpp) {
                        all = std::max(0.0, cv::sum(own)[0]);
                        s.kept_share = all > 0 ? ks.back().second / all : NAN;
                    }
                }
                s.recon_cap = pc::reconstruct_cap(ks, all, kSummarySpp, s.cap_extended);
            }
        }
        s.adaptive_rays = read_at(rays_curve(adaptive), s.target, false);
        s.ray_ratio = s.uniform_rays / s.adaptive_rays.v;
        s.libdof_s = read_at(wall_curve(cview(lib), true), s.target, true);
        s.povray_s = read_at(wall_curve(cview(povp), true), s.target, true);
        s.libdof_ns = read_at(wall_curve(cview(lib), false), s.target, true);
        s.povray_ns = read_at(wall_curve(cview(povp), false), s.target, true);
        s.time_ratio = s.povray_s.v / s.libdof_s.v;
        s.time_ratio_ns = s.povray_ns.v / s.libdof_ns.v;
        size_t k = front_nearest(wall_curve(cview(povp), true), s.target);
        if (k < povp.size())
            s.povray_setting = povp[k]->setting;
        k = front_nearest(wall_curve(cview(lib), true), s.target);
        if (k < lib.size())
            s.libdof_setting = lib[k]->setting;
        return {points, s};
    } catch (const Failed &f) {
        throw JobFailed("corpus: " + f.what + " failed:\n" + f.log);
    }
}

Json reading_json(const Reading &r)
{
    return {{"value", jval(r.v)},
            {"reach", r.reach == Reach::exact ? "exact" : r.reach == Reach::bound ? "bound" : "unreached"}};
}

Reading reading_of(const Json &j)
{
    Reading r;
    r.v = jnum(j, "value");
    std::string k = jstr(j, "reach");
    if (k != "exact" && k != "bound" && k != "unreached")
        throw std::runtime_error("expected reach exact, bound or unreached, got '" + k + "'");
    r.reach = k == "exact" ? Reach::exact : k == "bound" ? Reach::bound : Reach::unreached;
    return r;
}

Json point_json(const Point &p)
{
    return {{"scene", p.scene},       {"size", p.size},         {"renderer", p.renderer},
            {"method", p.method},     {"setting", p.setting},   {"spp", p.spp},
            {"min_samples", p.grid.min}, {"max_samples", p.grid.max}, {"confidence", jval(p.grid.conf)},
            {"variance", jval(p.grid.var)}, {"camera_rays", jval(p.rays)}, {"wall_s", jval(p.wall)},
            {"wall_s_without_startup", jval(p.wall_ns)}, {"cpu_s", jval(p.cpu)}, {"startup_s", jval(p.startup)},
            {"rmse", jval(p.rmse)},   {"rmse_corrected", jval(p.rmse_corr)}, {"ref_noise", jval(p.ref_noise)},
            {"on_front", p.on_front}};
}

Point point_of(const Json &j)
{
    Point p;
    p.scene = jstr(j, "scene");
    p.size = jstr(j, "size");
    p.renderer = jstr(j, "renderer");
    p.method = jstr(j, "method");
    p.setting = jstr(j, "setting");
    p.spp = jint(j, "spp");
    p.grid.min = jint(j, "min_samples");
    p.grid.max = jint(j, "max_samples");
    p.grid.conf = jnum(j, "confidence");
    p.grid.var = jnum(j, "variance");
    p.rays = jnum(j, "camera_rays");
    p.wall = jnum(j, "wall_s");
    p.wall_ns = jnum(j, "wall_s_without_startup");
    p.cpu = jnum(j, "cpu_s");
    p.startup = jnum(j, "startup_s");
    p.rmse = jnum(j, "rmse");
    p.rmse_corr = jnum(j, "rmse_corrected");
    p.ref_noise = jnum(j, "ref_noise");
    p.on_front = jbool(j, "on_front");
    return p;
}

Json summary_json(const Summary &s)
{
    return {{"scene", s.scene},
            {"ref_kind", s.ref_kind},
            {"target", jval(s.target)},
            {"target_corrected", jval(s.target_corr)},
            {"ref_noise", jval(s.ref_noise)},
            {"uniform_rays", jval(s.uniform_rays)},
            {"startup_libdof", jval(s.startup_libdof)},
            {"startup_povray", jval(s.startup_povray)},
            {"ref_wall", jval(s.ref_wall)},
            {"elapsed", jval(s.elapsed)},
            {"adaptive_rays", reading_json(s.adaptive_rays)},
            {"reconstruct_rays", reading_json(s.reconstruct_rays)},
            {"libdof_s", reading_json(s.libdof_s)},
            {"povray_s", reading_json(s.povray_s)},
            {"libdof_ns", reading_json(s.libdof_ns)},
            {"povray_ns", reading_json(s.povray_ns)},
            {"ray_ratio", jval(s.ray_ratio)},
            {"reconstruct_ratio", jval(s.reconstruct_ratio)},
            {"reconstruct_kept_share", jval(s.kept_share)},
            {"reconstruct_cap", jval(s.recon_cap)},
            {"reconstruct_cap_extended", s.cap_extended},
            {"uniform_s", jval(s.uniform_s)},
            {"reconstruct_s", reading_json(s.reconstruct_s)},
            {"reconstruct_time_ratio", jval(s.reconstruct_time_ratio)},
            {"adaptive_reconstruct_rays", reading_json(s.ar_rays)},
            {"adaptive_reconstruct_ratio", jval(s.ar_ratio)},
            {"adaptive_reconstruct_s", reading_json(s.ar_s)},
            {"adaptive_reconstruct_time_ratio", jval(s.ar_time_ratio)},
            {"time_ratio", jval(s.time_ratio)},
            {"time_ratio_ns", jval(s.time_ratio_ns)},
            {"povray_setting", s.povray_setting},
            {"libdof_setting", s.libdof_setting}};
}

Summary summary_of(const Json &j)
{
    Summary s;
    s.scene = jstr(j, "scene");
    s.ref_kind = jstr(j, "ref_kind");
    s.target = jnum(j, "target");
    s.target_corr = jnum(j, "target_corrected");
    s.ref_noise = jnum(j, "ref_noise");
    s.uniform_rays = jnum(j, "uniform_rays");
    s.startup_libdof = jnum(j, "startup_libdof");
    s.startup_povray = jnum(j, "startup_povray");
    s.ref_wall = jnum(j, "ref_wall");
    s.elapsed = jnum(j, "elapsed");
    s.adaptive_rays = reading_of(jobj(j, "adaptive_rays"));
    s.reconstruct_rays = reading_of(jobj(j, "reconstruct_rays"));
    s.libdof_s = reading_of(jobj(j, "libdof_s"));
    s.povray_s = reading_of(jobj(j, "povray_s"));
    s.libdof_ns = reading_of(jobj(j, "libdof_ns"));
    s.povray_ns = reading_of(jobj(j, "povray_ns"));
    s.ray_ratio = jnum(j, "ray_ratio");
    s.reconstruct_ratio = jnum(j, "reconstruct_ratio");
    s.kept_share = jnum(j, "reconstruct_kept_share");
    s.recon_cap = jnum(j, "reconstruct_cap");
    s.cap_extended = jbool(j, "reconstruct_cap_extended");
    s.uniform_s = jnum(j, "uniform_s");
    s.reconstruct_s = reading_of(jobj(j, "reconstruct_s"));
    s.reconstruct_time_ratio = jnum(j, "reconstruct_time_ratio");
    s.ar_rays = reading_of(jobj(j, "adaptive_reconstruct_rays"));
    s.ar_ratio = jnum(j, "adaptive_reconstruct_ratio");
    s.ar_s = reading_of(jobj(j, "adaptive_reconstruct_s"));
    s.ar_time_ratio = jnum(j, "adaptive_reconstruct_time_ratio");
    s.time_ratio = jnum(j, "time_ratio");
    s.time_ratio_ns = jnum(j, "time_ratio_ns");
    s.povray_setting = jstr(j, "povray_setting");
    s.libdof_setting = jstr(j, "libdof_setting");
    return s;
}

} // namespace

int cmd_corpus(int argc, char **argv)
{
    JobOptions jo = take_job_options(argc, argv);
    std::vector<std::string> scenes, include_dirs;
    std::vector<std::pair<int, int>> sizes;
    std::vector<std::vector<std::string>> size_only;   // per size: its scenes, or empty for all
    std::string out, povray = "povray", doftrace = program_dir() + "/doftrace";
    std::vector<int> counts = {4, 16, 64, 256}, pov_counts = {4, 16, 64, 100, 256};
    std::vector<int> adaptive_counts;   // empty: the --spp list
    std::vector<int> reconstruct_counts;   // empty: the --spp list
    std::vector<int> ar_counts;            // empty: the --reconstruct-spp list
    Grid grid;
    int threads = 2, repeat = 1, ref_spp = 0;   // ref_spp 0: 16 x the largest --spp
    bool quiet = false, keep = false;
    std::vector<std::string> notes_text;   // --note: paragraphs for summary.md (what a run trimmed)
    Args a(argc, argv);
    while (a.next()) {
        if (a.is("--out"))
            out = a.text("a directory");
        else if (a.is("--size")) {
            // WxH, or WxH:NAME,NAME for those scenes only (file names
            // without directory and .pov)
            std::string t = a.text("WxH[:SCENE,...]");
            size_t colon = t.find(':');
            int w = 0, h = 0;
            if (!parse_size(t.substr(0, colon), w, h) || (colon != std::string::npos && colon + 1 == t.size()))
                a.fail("--size expects WxH or WxH:SCENE,SCENE, got '" + t + "'");
            sizes.push_back({w, h});
            std::vector<std::string> only;
            if (colon != std::string::npos) {
                std::stringstream ss(t.substr(colon + 1));
                std::string one;
                while (std::getline(ss, one, ','))
                    if (!one.empty())
                        only.push_back(one);
            }
            size_only.push_back(only);
        } else if (a.is("--spp"))
            counts = a.integers(1, DOF_MAX_SAMPLES);
        else if (a.is("--adaptive-spp"))
            adaptive_counts = a.integers(1, DOF_MAX_SAMPLES);
        else if (a.is("--reconstruct-spp"))
            reconstruct_counts = a.integers(1, DOF_MAX_SAMPLES);
        else if (a.is("--adaptive-reconstruct-spp"))
            ar_counts = a.integers(1, DOF_MAX_SAMPLES);
        else if (a.is("--povray-spp"))
            pov_counts = a.integers(1, DOF_MAX_SAMPLES);
        else if (a.is("--povray-grid"))
            grid = parse_grid(a, a.text("a grid"));
        else if (a.is("--reference-spp"))
            ref_spp = a.integer(2, DOF_MAX_SAMPLES);
        else if (a.is("--repeat"))
            repeat = a.integer(1, 15);
        else if (a.is("--threads"))
            threads = a.integer(1, 256);
        else if (a.is("--povray"))
            povray = a.text("a path");
        else if (a.is("--doftrace"))
            doftrace = a.text("a path");
        else if (a.is("-L"))
            include_dirs.push_back(a.text("a directory"));
        else if (a.is("--note"))
            notes_text.push_back(a.text("a sentence"));
        else if (a.is("--keep-images"))
            keep = true;
        else if (a.is("--quiet") || a.is("-q"))
            quiet = true;
        else if (a.is_option())
            a.unknown();
        else
            scenes.push_back(a.arg());
    }
    if (scenes.empty() || out.empty())
        usage_error("corpus needs scenes and --out DIR");
    if (std::find(counts.begin(), counts.end(), kSummarySpp) == counts.end())
        usage_error("corpus: --spp must hold " + std::to_string(kSummarySpp) +
                    ": the summary is read at uniform libdof's RMSE there");
    if (sizes.empty()) {
        sizes.push_back({640, 480});
        size_only.push_back({});
    }
    if (ref_spp == 0)
        ref_spp = std::min(DOF_MAX_SAMPLES, 16 * *std::max_element(counts.begin(), counts.end()));
    if (ref_spp % 2)
        usage_error("corpus: --reference-spp must be even: the reference is two halves");
    std::sort(counts.begin(), counts.end());
    counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
    if (adaptive_counts.empty())
        adaptive_counts = counts;
    if (reconstruct_counts.empty())
        reconstruct_counts = counts;
    std::sort(reconstruct_counts.begin(), reconstruct_counts.end());
    reconstruct_counts.erase(std::unique(reconstruct_counts.begin(), reconstruct_counts.end()),
                             reconstruct_counts.end());
    if (ar_counts.empty())
        ar_counts = reconstruct_counts;
    std::sort(ar_counts.begin(), ar_counts.end());
    ar_counts.erase(std::unique(ar_counts.begin(), ar_counts.end()), ar_counts.end());
    std::sort(adaptive_counts.begin(), adaptive_counts.end());
    adaptive_counts.erase(std::unique(adaptive_counts.begin(), adaptive_counts.end()), adaptive_counts.end());
    std::sort(pov_counts.begin(), pov_counts.end());
    pov_counts.erase(std::unique(pov_counts.begin(), pov_counts.end()), pov_counts.end());
    std::string pov = find_executable(povray);
    if (pov.empty()) {
        std::cerr << "povcompare: corpus: POV-Ray '" << povray << "' not found (--povray PATH)\n";
        return 2;
    }
    if (access(doftrace.c_str(), X_OK) != 0) {
        std::cerr << "povcompare: corpus: doftrace '" << doftrace << "' not found (--doftrace PATH)\n";
        return 2;
    }
    // a size's scenes must be scenes of the run: a misspelt name would
    // otherwise drop out without a word
    for (size_t i = 0; i < scenes.size(); i++)
        for (size_t j = 0; j < i; j++)
            if (base_name(scenes[i]) == base_name(scenes[j]))
                usage_error("corpus: two scenes named '" + base_name(scenes[i]) + "' (" + scenes[j] + ", " +
                            scenes[i] + "): the tables tell scenes by name");
    for (auto &only : size_only)
        for (auto &n : only)
            if (std::none_of(scenes.begin(), scenes.end(), [&](const std::string &sc) { return base_name(sc) == n; }))
                usage_error("corpus: --size names scene '" + n + "', which is not among the scenes given");
    CorpusSettings o;
    o.include_dirs = include_dirs;
    o.doftrace = doftrace;
    o.pov = pov;
    o.img_dir = out + "/images";
    o.counts = counts;
    o.adaptive_counts = adaptive_counts;
    o.reconstruct_counts = reconstruct_counts;
    o.ar_counts = ar_counts;
    o.pov_counts = pov_counts;
    o.settings = settings_of(grid);
    o.threads = threads;
    o.repeat = repeat;
    o.ref_spp = ref_spp;
    o.quiet = quiet;
    o.keep = keep;

    // the plan: one job a scene and size
    Plan plan;
    plan.command = "corpus";
    plan.out = out;
    plan.quiet = quiet;
    Json jsizes = Json::array(), jonly = Json::array();
    for (size_t si = 0; si < sizes.size(); si++) {
        jsizes.push_back({sizes[si].first, sizes[si].second});
        jonly.push_back(size_only[si]);
    }
    plan.settings = {{"sizes", jsizes},
                     {"size_scenes", jonly},
                     {"spp", counts},
                     {"adaptive_spp", adaptive_counts},
                     {"reconstruct_spp", reconstruct_counts},
                     {"adaptive_reconstruct_spp", ar_counts},
                     {"povray_spp", pov_counts},
                     {"povray_grid", {{"min", grid.mins}, {"max", grid.maxs}, {"conf", grid.confs}, {"var", grid.vars}}},
                     {"reference_spp", ref_spp},
                     {"repeat", repeat},
                     {"threads", threads},
                     {"include_dirs", include_dirs},
                     {"keep_images", keep},
                     {"notes", notes_text}};
    for (auto &scene : scenes) {
        std::string sname = base_name(scene);
        for (size_t si = 0; si < sizes.size(); si++) {
            auto &only = size_only[si];
            if (!only.empty() && std::find(only.begin(), only.end(), sname) == only.end())
                continue;
            std::string size = std::to_string(sizes[si].first) + "x" + std::to_string(sizes[si].second);
            plan.jobs.push_back({job_id(plan.jobs.size(), sname + "-" + size),
                                 {{"scene", scene}, {"size_index", si}, {"size", {sizes[si].first, sizes[si].second}}}});
        }
    }
    auto tools = [&] { return tool_versions(doftrace, pov); };
    return run_plan(plan, jo, argc, argv, tools, [&](const JobSpec &job) {
        const Json &sz = jarr(job.what, "size");
        CorpusJob cj = corpus_job(o, jstr(job.what, "scene"), sz.at(0).get<int>(), sz.at(1).get<int>());
        Json pts = Json::array();
        for (auto &p : cj.points)
            pts.push_back(point_json(p));
        return Json{{"points", pts}, {"summary", summary_json(cj.summary)}};
    });
}

// points.csv, the summaries, summary.md and the plots, from every job's
// points and summary row.
int corpus_tabulate(const Plan &plan, const std::vector<Json> &results)
{
    const std::string &out = plan.out;
    const Json &st = plan.settings;
    std::vector<std::pair<int, int>> sizes;
    std::vector<int> counts, adaptive_counts, reconstruct_counts, ar_counts, pov_counts;
    Grid grid;
    int threads = 0, repeat = 0, ref_spp = 0;
    bool keep = false, quiet = plan.quiet;
    std::vector<std::string> notes_text;
    try {
        for (auto &sz : jarr(st, "sizes"))
            sizes.push_back({sz.at(0).get<int>(), sz.at(1).get<int>()});
        counts = jarr(st, "spp").get<std::vector<int>>();
        adaptive_counts = jarr(st, "adaptive_spp").get<std::vector<int>>();
        reconstruct_counts = jarr(st, "reconstruct_spp").get<std::vector<int>>();
        ar_counts = jarr(st, "adaptive_reconstruct_spp").get<std::vector<int>>();
        pov_counts = jarr(st, "povray_spp").get<std::vector<int>>();
        const Json &g = jobj(st, "povray_grid");
        grid.mins = jarr(g, "min").get<std::vector<int>>();
        grid.maxs = jarr(g, "max").get<std::vector<int>>();
        grid.confs = jarr(g, "conf").get<std::vector<double>>();
        grid.vars = jarr(g, "var").get<std::vector<double>>();
        threads = jint(st, "threads");
        repeat = jint(st, "repeat");
        ref_spp = jint(st, "reference_spp");
        keep = jbool(st, "keep_images");
        notes_text = jarr(st, "notes").get<std::vector<std::string>>();
    } catch (const std::exception &e) {
        throw std::runtime_error(out + "/jobs/plan.json: settings: " + e.what());
    }
    std::vector<Setting> settings = settings_of(grid);
    std::vector<Point> points;
    std::vector<std::vector<Summary>> summaries(sizes.size());
    std::vector<std::string> names;
    for (size_t i = 0; i < results.size(); i++)
        try {
            size_t si = (size_t)jint(plan.jobs[i].what, "size_index");
            if (si >= sizes.size())
                throw std::runtime_error("size_index " + std::to_string(si) + " out of range");
            std::string sname = base_name(jstr(plan.jobs[i].what, "scene"));
            if (std::find(names.begin(), names.end(), sname) == names.end())
                names.push_back(sname);
            for (auto &p : jarr(results[i], "points"))
                points.push_back(point_of(p));
            summaries[si].push_back(summary_of(jobj(results[i], "summary")));
        } catch (const std::exception &e) {
            throw std::runtime_error(out + "/jobs/" + plan.jobs[i].id + ".json: result: " + e.what());
        }
    std::string img_dir = out + "/images";
    if (!keep)
        rmdir(img_dir.c_str());   // every render was scored and dropped

    // points.csv: every render
    std::ostringstream csv;
    csv << "scene,size,renderer,method,setting,spp,min_samples,max_samples,confidence,variance,camera_rays,"
           "wall_s,wall_s_without_startup,cpu_s,rmse,rmse_corrected,ref_noise,on_front,startup_s\n";
    for (auto &p : points) {
        bool ad = p.renderer == "povray" && p.method == "adaptive";
        csv << p.scene << "," << p.size << "," << p.renderer << "," << p.method << "," << csv_field(p.setting) << ","
            << p.spp << "," << (ad ? std::to_string(p.grid.min) : "") << ","
            << (ad ? std::to_string(p.grid.max) : "") << "," << (ad ? short_num(p.grid.conf) : "") << ","
            << (ad ? short_num(p.grid.var) : "") << "," << fmt(p.rays, 0) << "," << fmt(p.wall, 3) << ","
            << fmt(p.wall_ns, 3) << "," << fmt(p.cpu, 3) << "," << sig(p.rmse) << "," << sig(p.rmse_corr) << ","
            << sig(p.ref_noise) << "," << (p.on_front ? 1 : 0) << "," << fmt(p.startup, 3) << "\n";
    }
    write_file(out + "/points.csv", csv.str());

    // summary.csv (the first size), summary-WxH.csv (each other), summary.md
    std::ostringstream md;
    md << "# The speed/accuracy trade on the corpus, front against front\n\n"
       << "Generated by `povcompare corpus`.  Every figure is measured in this run, side by side on one "
          "machine: " << threads << " threads in both renderers; each time the median of " << repeat
       << (repeat == 1 ? " run" : " runs") << " (start-up renders: of " << std::max(3, repeat)
       << "); RMSE of luminance against the scene's reference.\n\n"
       << "- libdof: `--sampler jittered`, uniform at";
    for (int n : counts)
        md << " " << n;
    md << " spp, `--adaptive` at";
    for (int n : adaptive_counts)
        md << " " << n;
    md << " spp, `--reconstruct` at";
    for (int n : reconstruct_counts)
        md << " " << n;
    md << " spp and `--adaptive --reconstruct` at";
    for (int n : ar_counts)
        md << " " << n;
    md << " spp.\n- POV-Ray: `blur_samples N,N` for N =";
    for (int n : pov_counts)
        md << " " << n;
    md << "; its adaptive stop (`blur_samples MIN,MAX`, `confidence`, `variance`) "
       << (settings.empty() ? std::string("not run (`--povray-grid none`)")
                            : "over the grid " + grid_text(grid) + " (" + std::to_string(settings.size()) +
                                  " settings with MIN ≤ MAX)")
       << ".\n- References: exact for scenes of emissive cards alone (noise 0); else a uniform libdof render at "
       << ref_spp << " spp made of two halves at seeds " << kReferenceSeed << " and " << kReferenceSeed + 1
       << " (scored renders use seed 0), whose own noise is rms(half 1 − half 2) / 2.\n"
       << "- Start-up: the median wall time of a " << kStartupW << "×" << kStartupH
       << " render at 1 sample of the same scene (process start, parse, build).\n"
       << "- A renderer's front: the lower-left Pareto set of (wall time, RMSE) over all its renders; "
          "readings at an RMSE are interpolated along it in log–log.  `≤` marks a bound: the cheapest "
          "point already does better than the target, so the cost there is at most that point's.  Fronts and "
          "readings use the RMSE as measured: a rendered reference's noise adds the same square to every "
          "render's, so the corrected RMSE orders and crosses the same way.\n\n";
    for (auto &n : notes_text)
        md << n << "\n\n";
    for (size_t si = 0; si < sizes.size(); si++) {
        std::string size = std::to_string(sizes[si].first) + "x" + std::to_string(sizes[si].second);
        std::ostringstream sc;
        sc << "scene,rmse,uniform_rays,adaptive_rays,adaptive_ray_ratio,libdof_s,povray_s,povray_best_time_ratio,"
              "povray_best_setting,reconstruct_ray_ratio,reconstruct_ray_cap,reconstruct_kept_share,"
              "reconstruct_time_ratio,adaptive_reconstruct_ray_ratio,adaptive_reconstruct_time_ratio\n";
        md << "## " << sizes[si].first << " × " << sizes[si].second << "\n\n"
           << "At the RMSE uniform libdof reaches at " << kSummarySpp << " spp"
           << (si == 0 ? " (`summary.csv`)" : " (`summary-" + size + ".csv`)") << ":\n\n"
           << "| scene | RMSE | ref noise | RMSE corrected | uniform rays | adaptive rays | adaptive ray ratio | "
              "libdof s | POV-Ray s | POV-Ray / libdof time | POV-Ray's best setting there | libdof's |\n"
           << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
        std::ostringstream ns, notes;
        ns << "Without start-up (each renderer's measured start-up subtracted from every time):\n\n"
           << "| scene | libdof start-up s | POV-Ray start-up s | libdof s | POV-Ray s | POV-Ray / libdof time | "
              "reference renders s | the scene's whole run s |\n"
           << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
        std::vector<double> ray_ratios, time_ratios, time_ratios_ns, recon_ratios, recon_caps;
        std::ostringstream rc;
        rc << "Reconstruction (`--reconstruct`): uniform's camera rays over reconstruction's at that RMSE; the most "
              "that ratio can be, from the pixels reconstruction keeps as their own mean (a mirror or glass, sharp, "
              "blurred past the border, more than two surfaces: there it is uniform's estimator, so it carries "
              "uniform's error at its spp; `reconstruct_ray_cap`); and those pixels' share of uniform's squared "
              "error at " << kSummarySpp << " spp, the reference's noise taken out (`reconstruct_kept_share`). "
              "\"extended\": the cap lies below uniform's spp list, read on the line through its two lowest.  "
              "And at equal wall time: uniform's at " << kSummarySpp << " spp over reconstruction's at that RMSE "
              "(its own front, start-up included; `reconstruct_time_ratio`).  The last two columns: the same "
              "ratios for reconstruction from adaptive's samples (`--adaptive --reconstruct`, "
              "`adaptive_reconstruct_ray_ratio` and `adaptive_reconstruct_time_ratio`).\n\n"
           << "| scene | reconstruct ray ratio | at most | kept pixels' share of uniform's error | "
              "uniform time / reconstruction time | from adaptive's samples: ray ratio | time ratio |\n"
           << "|---|---:|---:|---:|---:|---:|---:|\n";
        std::vector<double> recon_time_ratios, recon_best_time, recon_best_rays, ar_ratios;
        int recon_slower = 0, recon_unreached = 0;
        bool every_ray_ratio = true;
        for (auto &s : summaries[si]) {
            bool pov_ok = s.povray_s.reach != Reach::unreached && s.libdof_s.reach != Reach::unreached;
            bool ad_ok = s.adaptive_rays.reach != Reach::unreached;
            sc << s.scene << "," << sig(s.target) << "," << fmt(s.uniform_rays, 0) << ","
               << (ad_ok ? fmt(s.adaptive_rays.v, 0) : "") << "," << (ad_ok ? sig(s.ray_ratio, 4) : "") << ","
               << (s.libdof_s.reach != Reach::unreached ? sig(s.libdof_s.v, 4) : "") << ","
               << (s.povray_s.reach != Reach::unreached ? sig(s.povray_s.v, 4) : "") << ","
               << (pov_ok ? sig(s.time_ratio, 4) : "") << "," << csv_field(s.povray_setting) << ","
               << (s.reconstruct_rays.reach != Reach::unreached ? sig(s.reconstruct_ratio, 4) : "") << ","
               << (std::isfinite(s.recon_cap) ? sig(s.recon_cap, 4) : "") << ","
               << (std::isfinite(s.kept_share) ? sig(s.kept_share, 4) : "") << ","
               << (s.reconstruct_s.reach != Reach::unreached ? sig(s.reconstruct_time_ratio, 4) : "") << ","
               << (s.ar_rays.reach != Reach::unreached ? sig(s.ar_ratio, 4) : "") << ","
               << (s.ar_s.reach != Reach::unreached ? sig(s.ar_time_ratio, 4) : "") << "\n";
            rc << "| " << s.scene << " | "
               << (s.reconstruct_rays.reach != Reach::unreached ? md_ratio({s.uniform_rays, Reach::exact}, s.reconstruct_rays, s.reconstruct_ratio, 2) : "not reached")
               << " | " << (std::isfinite(s.recon_cap) ? fmt(s.recon_cap, 2) + (s.cap_extended ? " (extended)" : "") : "—")
               << " | " << (std::isfinite(s.kept_share) ? fmt(100 * s.kept_share, 1) + " %" : "—") << " | "
               << (s.reconstruct_s.reach != Reach::unreached
                       ? md_ratio({s.uniform_s, Reach::exact}, s.reconstruct_s, s.reconstruct_time_ratio, 2)
                       : "not reached")
               << " | "
               << (s.ar_rays.reach != Reach::unreached ? md_ratio({s.uniform_rays, Reach::exact}, s.ar_rays, s.ar_ratio, 2)
                                                       : "not reached")
               << " | "
               << (s.ar_s.reach != Reach::unreached ? md_ratio({s.uniform_s, Reach::exact}, s.ar_s, s.ar_time_ratio, 2)
                                                    : "not reached")
               << " |\n";
            {
                // the goals take reconstruction's better way per scene: from
                // uniform's samples (a) or from adaptive's (b); the better
                // reading of the two, unreached when neither reaches
                auto better = [](const Reading &a, double ra, const Reading &b, double rb) {
                    bool a_ok = a.reach != Reach::unreached, b_ok = b.reach != Reach::unreached;
                    return a_ok && (!b_ok || ra >= rb) ? std::make_pair(a.reach, ra)
                                                       : std::make_pair(b.reach, rb);
                };
                auto t = better(s.reconstruct_s, s.reconstruct_time_ratio, s.ar_s, s.ar_time_ratio);
                auto r = better(s.reconstruct_rays, s.reconstruct_ratio, s.ar_rays, s.ar_ratio);
                if (t.first == Reach::unreached)
                    recon_unreached++;
                else if (!(t.second >= 1) && t.first == Reach::exact)
                    recon_slower++;
                if (t.first != Reach::unreached)
                    recon_best_time.push_back(t.second);
                if (s.reconstruct_s.reach != Reach::unreached)
                    recon_time_ratios.push_back(s.reconstruct_time_ratio);
                if (r.first != Reach::unreached)
                    recon_best_rays.push_back(r.second);
                if (s.ar_rays.reach != Reach::unreached)
                    ar_ratios.push_back(s.ar_ratio);
            }
            if (std::isfinite(s.recon_cap))
                recon_caps.push_back(s.recon_cap);
            md << "| " << s.scene << " | " << sig(s.target, 4) << " | " << sig(s.ref_noise, 3) << " | "
               << sig(s.target_corr, 4) << " | " << fmt(s.uniform_rays, 0) << " | "
               << (s.adaptive_rays.reach == Reach::bound ? "≤ " : "") << (ad_ok ? fmt(s.adaptive_rays.v, 0) : "not reached")
               << " | " << md_ratio({s.uniform_rays, Reach::exact}, s.adaptive_rays, s.ray_ratio, 2) << " | "
               << md_reading(s.libdof_s, 2) << " | " << md_reading(s.povray_s, 2) << " | "
               << md_ratio(s.povray_s, s.libdof_s, s.time_ratio, 1) << " | " << s.povray_setting << " | "
               << s.libdof_setting << " |\n";
            ns << "| " << s.scene << " | " << fmt(s.startup_libdof, 3) << " | " << fmt(s.startup_povray, 3) << " | "
               << md_reading(s.libdof_ns, 2) << " | " << md_reading(s.povray_ns, 2) << " | "
               << md_ratio(s.povray_ns, s.libdof_ns, s.time_ratio_ns, 1) << " | " << fmt(s.ref_wall, 1) << " | "
               << fmt(s.elapsed, 1) << " |\n";
            if (ad_ok)
                ray_ratios.push_back(s.ray_ratio);
            if (s.reconstruct_rays.reach != Reach::unreached)
                recon_ratios.push_back(s.reconstruct_ratio);
            if (!ad_ok || !(s.ray_ratio >= 1))
                every_ray_ratio = false;
            if (pov_ok)
                time_ratios.push_back(s.time_ratio);
            if (s.povray_ns.reach != Reach::unreached && s.libdof_ns.reach != Reach::unreached)
                time_ratios_ns.push_back(s.time_ratio_ns);
            if (s.adaptive_rays.reach == Reach::bound)
                notes << "- " << s.scene << ": adaptive at its lowest spp already has a lower RMSE; its rays are "
                         "an upper bound, the ratio a lower bound.\n";
            if (!ad_ok)
                notes << "- " << s.scene << ": adaptive's curve does not reach the RMSE: no ray ratio.\n";
            if (s.povray_s.reach == Reach::unreached)
                notes << "- " << s.scene << ": POV-Ray's front does not reach the RMSE (its best render has more "
                         "error): no time ratio; the setting given is its front's nearest.\n";
            if (s.povray_s.reach == Reach::bound)
                notes << "- " << s.scene << ": POV-Ray's cheapest render already does better: its time is an upper "
                         "bound.\n";
            if (s.ref_kind != "exact")
                notes << "- " << s.scene << ": reference " << s.ref_kind << "; its noise " << sig(s.ref_noise, 3)
                      << " is in every RMSE (corrected: sqrt(max(0, RMSE² − noise²))).\n";
        }
        write_file(out + (si == 0 ? "/summary.csv" : "/summary-" + size + ".csv"), sc.str());
        double gm_ray = geometric_mean(ray_ratios), gm_time = geometric_mean(time_ratios);
        md << "\nGeometric means: adaptive ray ratio " << fmt(gm_ray, 2) << " over " << ray_ratios.size()
           << " of " << summaries[si].size() << " scenes; POV-Ray / libdof time " << fmt(gm_time, 2) << " over "
           << time_ratios.size() << " of " << summaries[si].size() << " scenes; reconstruct ray ratio "
           << fmt(geometric_mean(recon_ratios), 2) << " over " << recon_ratios.size() << " of "
           << summaries[si].size() << " scenes (`reconstruct_ray_ratio` in the CSV).\n\n"
           << rc.str() << "\nGeometric mean of the reconstruct ray cap: " << fmt(geometric_mean(recon_caps), 2)
           << " over " << recon_caps.size() << " of " << summaries[si].size()
           << " scenes; of uniform time / reconstruction time " << fmt(geometric_mean(recon_time_ratios), 2)
           << " over " << recon_time_ratios.size() << " of " << summaries[si].size()
           << " scenes; of the ray ratio from adaptive's samples " << fmt(geometric_mean(ar_ratios), 2) << " over "
           << ar_ratios.size() << " of " << summaries[si].size() << " scenes; of the better ray ratio of the two "
           << fmt(geometric_mean(recon_best_rays), 2) << " over " << recon_best_rays.size() << " of "
           << summaries[si].size() << " scenes, of the better time ratio " << fmt(geometric_mean(recon_best_time), 2)
           << " over " << recon_best_time.size() << ".\n\n"
           << ns.str() << "\nGeometric mean of POV-Ray / libdof time without start-up: "
           << fmt(geometric_mean(time_ratios_ns), 2) << " over " << time_ratios_ns.size() << " of "
           << summaries[si].size() << " scenes.\n\n";
        if (!notes.str().empty())
            md << "Notes:\n\n" << notes.str() << "\n";
        md << "Goals:\n\n"
           << "- adaptive ray ratio ≥ 1 on every scene: " << (every_ray_ratio ? "met" : "not met") << "\n"
           << "- geometric mean of the adaptive ray ratio ≥ 4: "
           << (gm_ray >= 4 ? "met" : "not met") << " ("
           << (std::isfinite(gm_ray) ? fmt(gm_ray, 2) : std::string("no scene has a ratio")) << ")\n";
        if (!recon_best_rays.empty() || recon_unreached) {
            double gm_recon = geometric_mean(recon_best_rays);
            md << "- geometric mean of the reconstruct ray ratio ≥ 16 (per scene the better of reconstruction from "
                  "uniform's samples and from adaptive's): "
               << (gm_recon >= 16 && recon_best_rays.size() == summaries[si].size() ? "met" : "not met") << " ("
               << (std::isfinite(gm_recon) ? fmt(gm_recon, 2) : std::string("no scene has a ratio"))
               << (recon_best_rays.size() < summaries[si].size() ? ", not every scene has a ratio" : "") << ")\n"
               << "- reconstruction never slower than uniform at equal RMSE (its better way per scene): "
               << (recon_slower == 0 && recon_unreached == 0 ? "met" : "not met") << " (slower on "
               << recon_slower << ", not reached on " << recon_unreached << " of " << summaries[si].size()
               << " scenes)\n";
        }
        if (sizes[si] == std::make_pair(640, 480))
            md << "- libdof ≥ 10× less wall time than POV-Ray's best setting, geometric mean at 640 × 480, start-up "
                  "included: "
               << (gm_time >= 10 && time_ratios.size() == summaries[si].size() ? "met" : "not met") << " ("
               << fmt(gm_time, 2) << (time_ratios.size() < summaries[si].size() ? ", not every scene has a ratio" : "")
               << ")\n";
        md << "\n";
    }
    md << "Every render is in `points.csv`; `SCENE-WxH.svg` plots each scene's renders and fronts.\n";
    write_file(out + "/summary.md", md.str());
    if (!quiet)
        std::cout << md.str();

    // the plots: RMSE against wall time and against camera rays, log-log
    std::string gp = find_executable("gnuplot");
    if (gp.empty()) {
        std::cerr << "povcompare: corpus: gnuplot (Debian gnuplot-nox) not found: no plots\n";
        return 0;
    }
    for (auto &sname : names)
        for (auto &sz : sizes) {
            std::string size = std::to_string(sz.first) + "x" + std::to_string(sz.second);
            std::vector<const Point *> v;
            for (auto &p : points)
                if (p.scene == sname && p.size == size)
                    v.push_back(&p);
            if (v.empty())
                continue;   // a size for other scenes
            // gnuplot data: one block a series, blocks two blank lines apart
            std::ostringstream dat;
            int block = 0;
            std::vector<std::string> wall_plots, ray_plots;
            auto add = [&](std::vector<const Point *> pts, bool rays, bool front, const std::string &title,
                           const std::string &style, std::vector<std::string> &plots) {
                std::vector<CostError> c;
                for (auto *p : pts)
                    c.push_back({rays ? p->rays : p->wall, p->rmse});
                std::vector<size_t> idx;
                if (front)
                    idx = pareto_front(c);
                else
                    for (size_t i = 0; i < c.size(); i++)
                        if (std::isfinite(c[i].cost) && c[i].cost > 0 && c[i].error > 0)
                            idx.push_back(i);
                if (idx.empty())
                    return;
                for (size_t i : idx)
                    dat << sig(c[i].cost, 8) << " " << sig(c[i].error, 8) << "\n";
                dat << "\n\n";
                plots.push_back("'" + out + "/plots/" + sname + "-" + size + ".dat' index " +
                                std::to_string(block++) + " using 1:2 " + style + " title '" + title + "'");
            };
            auto select = [&](const std::string &r, const std::string &m) {
                std::vector<const Point *> s;
                for (auto *p : v)
                    if (p->renderer == r && (m.empty() || p->method == m))
                        s.push_back(p);
                return s;
            };
            for (int rays = 0; rays < 2; rays++) {
                auto &plots = rays ? ray_plots : wall_plots;
                add(select("libdof", ""), rays, true, "libdof front", "with lines lw 2 lc rgb '#1f77b4'", plots);
                add(select("povray", ""), rays, true, "POV-Ray front", "with lines lw 2 lc rgb '#d62728'", plots);
                add(select("libdof", "uniform"), rays, false, "libdof uniform", "with points pt 7 lc rgb '#1f77b4'", plots);
                add(select("libdof", "adaptive"), rays, false, "libdof adaptive", "with points pt 5 lc rgb '#17becf'", plots);
                add(select("libdof", "reconstruct"), rays, false, "libdof reconstruct", "with points pt 13 lc rgb '#2ca02c'", plots);
                add(select("libdof", "adaptive-reconstruct"), rays, false, "libdof adaptive + reconstruct",
                    "with points pt 11 lc rgb '#8c564b'", plots);
                add(select("povray", "uniform"), rays, false, "POV-Ray blur\\_samples N,N", "with points pt 9 lc rgb '#d62728'", plots);
                add(select("povray", "adaptive"), rays, false, "POV-Ray adaptive grid", "with points pt 6 lc rgb '#ff7f0e'", plots);
            }
            mkdir((out + "/plots").c_str(), 0777);
            write_file(out + "/plots/" + sname + "-" + size + ".dat", dat.str());
            std::ostringstream script;
            script << "set terminal svg size 1400,600 dynamic enhanced font 'sans,12'\n"
                   << "set output '" << out << "/" << sname << "-" << size << ".svg'\n"
                   << "set multiplot layout 1,2 title '" << sname << ", " << sz.first << "x" << sz.second
                   << ": RMSE against cost'\n"
                   << "set logscale xy\nset grid\nset key bottom left\nset ylabel 'RMSE against the reference'\n"
                   << "set xlabel 'wall time (s), " << threads << " threads, start-up included'\n";
            if (!wall_plots.empty()) {
                script << "plot ";
                for (size_t i = 0; i < wall_plots.size(); i++)
                    script << (i ? ", " : "") << wall_plots[i];
                script << "\n";
            }
            script << "set xlabel 'camera rays (POV-Ray: from its statistics)'\n";
            if (!ray_plots.empty()) {
                script << "plot ";
                for (size_t i = 0; i < ray_plots.size(); i++)
                    script << (i ? ", " : "") << ray_plots[i];
                script << "\n";
            }
            script << "unset multiplot\n";
            std::string gpfile = out + "/plots/" + sname + "-" + size + ".gp";
            write_file(gpfile, script.str());
            RunResult r = run_command({gp, gpfile});
            if (r.status != 0)
                std::cerr << "povcompare: corpus: gnuplot failed on " << gpfile << ": " << r.log << "\n";
        }
    return 0;
}

} // namespace pc
