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
#include "corpus_detail.hpp"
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

namespace corpus_detail {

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
std::string sig(double v, int digits)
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

// What every job of a corpus run shares.
struct CorpusSettings {
    std::vector<std::string> include_dirs;
    std::string doftrace, pov, img_dir;
    std::vector<int> counts, adaptive_counts, reconstruct_counts, ar_counts, pov_counts;
    std::vector<Setting> settings;
    int threads = 2, repeat = 1, ref_spp = 0;
    int extend = 0;   // renders a method may add at 4x its largest count to reach the target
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
        // noise in it; the reconstruct render's `kind` and `reach` channels
        // at each spp
        struct ReconChannels {
            int spp;
            cv::Mat kind, reach;
        };
        std::vector<std::pair<int, cv::Mat>> uniform_err2;
        std::vector<ReconChannels> recon_channels;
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
                cv::Mat g = read_exr_channel(exr, "reach", why);
                if (g.empty() || g.rows != h || g.cols != w)
                    throw std::runtime_error(exr + ": no channel `reach` of " + std::to_string(w) + " x " +
                                             std::to_string(h) + (why.empty() ? "" : ": " + why));
                recon_channels.push_back({p.spp, k, g});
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
        static const char *const names[] = {"uniform", "adaptive", "reconstruct", "adaptive-reconstruct"};
        auto libdof_point = [&](int method, int n) {
            static const char *const flags[] = {"--sampler jittered", "--sampler jittered --adaptive",
                                                "--sampler jittered --reconstruct",
                                                "--sampler jittered --adaptive --reconstruct --reconstruction-plan"};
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
            p.render_s = read_exr_double_attr(rs.out_exr, "libdofRenderSeconds");
            if (method >= 2) {
                p.recon_s = read_exr_double_attr(rs.out_exr, "libdofReconstructSeconds");
                p.fell_back = read_exr_double_attr(rs.out_exr, "libdofReconstructFellBack") == 1;
            }
            score(p, r, rs.out_exr);
        };
        for (int method = 0; method < 4; method++)
            for (int n : method == 1   ? adaptive_counts
                         : method == 2 ? reconstruct_counts
                         : method == 3 ? ar_counts
                                       : counts)
                libdof_point(method, n);
        // --extend: a method none of whose renders reaches uniform's
        // 64-spp RMSE renders again at 4x its largest count, so that the
        // summary reads it between two renders instead of "not reached"
        {
            double target = NAN;
            for (auto &p : points)
                if (p.renderer == "libdof" && p.method == "uniform" && p.spp == kSummarySpp)
                    target = p.rmse;
            for (int method = 1; method < 4 && std::isfinite(target); method++)
                for (int k = 0; k < o.extend; k++) {
                    std::vector<const Point *> mine;
                    int most = 0;
                    for (auto &p : points)
                        if (p.renderer == "libdof" && p.method == names[method]) {
                            mine.push_back(&p);
                            most = std::max(most, p.spp);
                        }
                    if (read_at(rays_curve(mine), target, false).reach != Reach::unreached ||
                        most > DOF_MAX_SAMPLES / 4)
                        break;
                    say(tag + ": libdof " + names[method] + " does not reach uniform's " +
                        std::to_string(kSummarySpp) + "-spp RMSE: --extend renders it at " +
                        std::to_string(4 * most) + " spp");
                    libdof_point(method, 4 * most);
                }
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
                s.ray_s = p->render_s / p->rays;
            }
            if (p->method == "adaptive")
                adaptive.push_back(p);
            if (p->method == "reconstruct") {
                reconstruct.push_back(p);
                s.recon_n++;
                s.recon_fell += p->fell_back;
            }
            if (p->method == "adaptive-reconstruct") {
                adaptive_reconstruct.push_back(p);
                s.ar_n++;
                s.ar_fell += p->fell_back;
            }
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
            // the seconds reconstruction spends beside its rays: its own,
            // and its render's beyond its rays at uniform's cost a ray
            // (the samples' recording)
            auto extra = [&](const std::vector<const Point *> &v) {
                std::vector<pc::ExtraPoint> e;
                for (auto *p : v)
                    e.push_back({p->rays, p->recon_s + std::max(0.0, p->render_s - p->rays * s.ray_s), p->rmse});
                return e;
            };
            s.recon_breakeven.v = pc::breakeven_factor(extra(reconstruct), s.target, s.uniform_rays, s.ray_s,
                                                       &s.recon_breakeven.reach);
            s.ar_breakeven.v = pc::breakeven_factor(extra(adaptive_reconstruct), s.target, s.uniform_rays,
                                                    s.ray_s, &s.ar_breakeven.reach);
        }
        {
            // the kept pixels of the reconstruct render at the largest spp
            // up to kSummarySpp (the sharp test depends on the samples)
            const cv::Mat *kinds = nullptr, *reach = nullptr;
            int kinds_spp = 0;
            for (auto &c : recon_channels)
                if (c.spp <= kSummarySpp && c.spp > kinds_spp) {
                    kinds = &c.kind;
                    reach = &c.reach;
                    kinds_spp = c.spp;
                }
            if (noise2.empty())
                noise2 = cv::Mat::zeros(h, w, CV_64F);
            if (kinds) {
                // kinds 1-4, and 6 where the pilot fell back: every pixel its own mean
                cv::Mat kept = ((*kinds >= DOF_RECON_FIXED) & (*kinds <= DOF_RECON_COMPLEX)) |
                               (*kinds == DOF_RECON_UNIFORM);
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
                        // the samples within each pixel's reach: its error
                        // at most 1 / reach of uniform's at the same spp
                        // (pc::reach_cap)
                        std::vector<double> e2, g;
                        e2.reserve((size_t)w * h);
                        g.reserve((size_t)w * h);
                        for (int y = 0; y < h; y++)
                            for (int x = 0; x < w; x++) {
                                e2.push_back(own.at<double>(y, x));
                                g.push_back(reach->at<float>(y, x));
                            }
                        s.reach_cap = pc::reach_cap(e2, g);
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

// A break-even factor: a reading that may be infinite (no ray cost makes
// the method pay), which JSON's numbers cannot hold.
Json breakeven_json(const Reading &r)
{
    Json j = reading_json(r);
    j["infinite"] = std::isinf(r.v);
    return j;
}

Reading breakeven_of(const Json &j)
{
    Reading r = reading_of(j);
    if (jbool(j, "infinite"))
        r.v = INFINITY;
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
            {"render_s", jval(p.render_s)}, {"reconstruct_s", jval(p.recon_s)}, {"on_front", p.on_front},
            {"fell_back", p.fell_back}};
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
    p.render_s = jnum(j, "render_s");
    p.recon_s = jnum(j, "reconstruct_s");
    p.on_front = jbool(j, "on_front");
    p.fell_back = j.contains("fell_back") && jbool(j, "fell_back");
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
            {"reconstruct_reach_cap", jval(s.reach_cap)},
            {"uniform_s", jval(s.uniform_s)},
            {"reconstruct_s", reading_json(s.reconstruct_s)},
            {"reconstruct_time_ratio", jval(s.reconstruct_time_ratio)},
            {"adaptive_reconstruct_rays", reading_json(s.ar_rays)},
            {"adaptive_reconstruct_ratio", jval(s.ar_ratio)},
            {"adaptive_reconstruct_s", reading_json(s.ar_s)},
            {"adaptive_reconstruct_time_ratio", jval(s.ar_time_ratio)},
            {"fell_back", {s.recon_fell, s.recon_n, s.ar_fell, s.ar_n}},
            {"ray_s", jval(s.ray_s)},
            {"reconstruct_breakeven", breakeven_json(s.recon_breakeven)},
            {"adaptive_reconstruct_breakeven", breakeven_json(s.ar_breakeven)},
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
    s.reach_cap = jnum(j, "reconstruct_reach_cap");
    s.uniform_s = jnum(j, "uniform_s");
    s.reconstruct_s = reading_of(jobj(j, "reconstruct_s"));
    s.reconstruct_time_ratio = jnum(j, "reconstruct_time_ratio");
    s.ar_rays = reading_of(jobj(j, "adaptive_reconstruct_rays"));
    s.ar_ratio = jnum(j, "adaptive_reconstruct_ratio");
    s.ar_s = reading_of(jobj(j, "adaptive_reconstruct_s"));
    s.ar_time_ratio = jnum(j, "adaptive_reconstruct_time_ratio");
    if (j.contains("fell_back")) {
        const Json &f = jarr(j, "fell_back");
        s.recon_fell = f.at(0).get<int>();
        s.recon_n = f.at(1).get<int>();
        s.ar_fell = f.at(2).get<int>();
        s.ar_n = f.at(3).get<int>();
    }
    s.ray_s = jnum(j, "ray_s");
    s.recon_breakeven = breakeven_of(jobj(j, "reconstruct_breakeven"));
    s.ar_breakeven = breakeven_of(jobj(j, "adaptive_reconstruct_breakeven"));
    s.time_ratio = jnum(j, "time_ratio");
    s.time_ratio_ns = jnum(j, "time_ratio_ns");
    s.povray_setting = jstr(j, "povray_setting");
    s.libdof_setting = jstr(j, "libdof_setting");
    return s;
}

} // namespace corpus_detail

using namespace corpus_detail;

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
    int extend = 0;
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
        else if (a.is("--extend"))
            extend = a.integer(0, 4);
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
    o.extend = extend;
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
                     {"extend", extend},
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

} // namespace pc
