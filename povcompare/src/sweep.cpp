// povcompare sweep: the speed/accuracy trade, measured.
//
// For each method (a renderer with a sampler and an aperture) and each
// sample count, render the scene, time it (wall and CPU, fixed threads, the
// same size), and measure two errors: the RMSE of the image against a
// reference, and the cards' blur errors.  The reference is exact for scenes
// of fronto-parallel emissive cards whose blurs do not overlap: each card's
// pinhole image convolved with its aperture kernel at its CoC and the 1-px
// box filter (synth.hpp: a finely supersampled card mask, cv::filter2D),
// rendered card by card over its own region.  For other scenes (lit spheres)
// it is a uniform libdof render at many samples (--reference-spp).
#include "args.hpp"
#include "card_measure.hpp"
#include "commands.hpp"
#include "exr_channels.hpp"
#include "fronts.hpp"
#include "jobs.hpp"
#include "card_rows.hpp"
#include "povray_blur.hpp"
#include "reference.hpp"
#include "run.hpp"
#include "scene_info.hpp"
#include "table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace pc {

namespace {

struct Method {
    std::string name;       // e.g. "libdof-disk-jittered"
    bool povray = false;
    std::string aperture;   // "disk" or "square"
    std::string libdof_args;
    bool povray_adaptive = false;
};

// One render's row; a job's result carries every field (point_json,
// point_from).
struct SweepPoint {
    std::string method, scene;
    int spp = 0;
    double rays = 0, wall = 0, cpu = 0, rmse = 0, coc_mean = 0, coc_max = 0;
    int cards = 0;
};

// a method's sweep as a curve of camera rays (or seconds) against RMSE
std::vector<CostError> curve(const std::vector<SweepPoint> &pts, bool rays)
{
    std::vector<CostError> v;
    for (auto &p : pts)
        v.push_back({rays ? p.rays : p.wall, p.rmse});
    return v;
}

std::string scene_name(const std::string &scene)
{
    std::string sname = scene.substr(scene.find_last_of('/') + 1);
    if (sname.size() > 4)
        sname.resize(sname.size() - 4);
    return sname;
}

Json point_json(const SweepPoint &p)
{
    return {{"method", p.method}, {"scene", p.scene}, {"spp", p.spp},     {"camera_rays", jval(p.rays)},
            {"wall_s", jval(p.wall)}, {"cpu_s", jval(p.cpu)}, {"rmse", jval(p.rmse)},
            {"coc_mean_abs_err_px", jval(p.coc_mean)}, {"coc_max_abs_err_px", jval(p.coc_max)}, {"cards", p.cards}};
}

SweepPoint point_from(const Json &j)
{
    SweepPoint p;
    p.method = jstr(j, "method");
    p.scene = jstr(j, "scene");
    p.spp = jint(j, "spp");
    p.rays = jnum(j, "camera_rays");
    p.wall = jnum(j, "wall_s");
    p.cpu = jnum(j, "cpu_s");
    p.rmse = jnum(j, "rmse");
    p.coc_mean = jnum(j, "coc_mean_abs_err_px");
    p.coc_max = jnum(j, "coc_max_abs_err_px");
    p.cards = jint(j, "cards");
    return p;
}

// What every job of a sweep shares, as its command line gave it.
struct SweepSettings {
    std::vector<std::string> include_dirs;
    std::string povray, doftrace;   // resolved paths ("" for a POV-Ray not found)
    int w = 640, h = 480, threads = 2, ref_spp = 0, repeat = 3;
    std::vector<int> counts, pov_counts;
    bool quiet = false;
    std::vector<Method> methods;
};

// One job: every method at every count on one scene (so that the goals'
// POV-Ray/libdof time ratios compare renders of one host); its points.
std::vector<SweepPoint> sweep_scene(const SweepSettings &o, const std::string &scene, const std::string &out)
{
    const int w = o.w, h = o.h;
    const bool quiet = o.quiet;
    const int ref_spp = o.ref_spp;
    const std::string &doftrace = o.doftrace, &pov = o.povray;
    make_dirs(out + "/images");
    std::vector<SweepPoint> points;
    std::vector<std::string> incs = o.include_dirs;
    std::string dir = scene.find('/') == std::string::npos ? "." : scene.substr(0, scene.find_last_of('/'));
    incs.push_back(dir);
    std::string sname = scene_name(scene);
    std::map<std::string, cv::Mat> refs;   // by aperture
    for (auto &m : o.methods) {
        if (m.povray && pov.empty()) {
            std::cerr << "povcompare: POV-Ray not found; skipping " << m.name << "\n";
            continue;
        }
        std::vector<std::string> decl;
        if (m.aperture == "square")
            decl.push_back("DOF_Aperture=1");
        else if (m.aperture == "disk")
            decl.push_back("DOF_Aperture=0");
        std::unique_ptr<SceneInfo> s = load_scene(scene, w, h, decl, incs);
        // what every render of this method shares
        RenderSpec base;
        base.scene = scene;
        base.width = w;
        base.height = h;
        base.threads = o.threads;
        base.declares = decl;
        base.include_dirs = incs;
        if (!refs.count(m.aperture)) {
            if (ref_spp > 0) {
                RenderSpec rs = base;
                rs.out_exr = out + "/images/" + sname + "-" + m.aperture + "-reference.exr";
                rs.spp = ref_spp;
                // Another seed than the renders it scores (seed 0): at the
                // same seed the reference's first samples are theirs, so
                // it would share their noise and flatter their RMSE.
                rs.extra = "--seed " + std::to_string(kReferenceSeed);
                if (!quiet)
                    std::cerr << "povcompare: " << sname << ": reference, libdof at " << ref_spp << " spp\n";
                RunResult r = render_libdof(doftrace, rs);
                if (r.status != 0)
                    throw JobFailed("doftrace failed:\n" + r.log);
                refs[m.aperture] = read_luminance(rs.out_exr, w, h);
            } else {
                if (s->targets.empty())
                    throw JobFailed(scene + ": no cards for an exact reference; use --reference-spp");
                refs[m.aperture] = exact_reference(*s);
            }
        }
        const cv::Mat &ref = refs[m.aperture];
        if (m.povray_adaptive) {
            // POV-Ray's own adaptive stop: at least 4 rays, at most n,
            // its default confidence 0.9 and variance 1/10000.
            base.declares.push_back("DOF_MinSamples=4");
            base.declares.push_back("DOF_Confidence=0.9");
            base.declares.push_back("DOF_Variance=0.0001");
        }
        if (!m.povray)
            base.extra = m.libdof_args;
        for (int n : m.povray ? o.pov_counts : o.counts) {
            RenderSpec rs = base;
            rs.spp = n;
            rs.out_exr = out + "/images/" + sname + "-" + m.name + "-" + std::to_string(n) + ".exr";
            if (!quiet)
                std::cerr << "povcompare: " << sname << ": " << m.name << " at " << n << " spp\n";
            // each render `repeat` times: the median wall time (and its
            // run's CPU time); the images are the same bits every time
            std::vector<RunResult> runs;
            RunResult r;
            for (int rep = 0; rep < o.repeat; rep++) {
                r = m.povray ? render_povray(pov, rs) : render_libdof(doftrace, rs);
                if (r.status != 0)
                    throw JobFailed(m.name + " failed:\n" + r.log);
                runs.push_back(r);
            }
            std::sort(runs.begin(), runs.end(),
                      [](const RunResult &x, const RunResult &y) { return x.wall_s < y.wall_s; });
            r = runs[runs.size() / 2];
            cv::Mat img = read_luminance(rs.out_exr, w, h);
            SweepPoint p;
            p.method = m.name;
            p.scene = sname;
            p.spp = n;
            p.wall = r.wall_s;
            p.cpu = r.cpu_s;
            double rays = m.povray ? NAN : read_exr_double_attr(rs.out_exr, "libdofCameraRays");
            p.rays = std::isfinite(rays) ? rays : (double)w * h * n;
            p.rmse = rmse(img, ref);
            auto ms = measure_image(*s, img, PixelFilter::box());
            double sum = 0, mx = 0;
            int k = 0;
            for (size_t i = 0; i < ms.size(); i++) {
                if (!ms[i].ok)
                    continue;
                double e = std::fabs(ms[i].coc_px - s->targets[i].predicted_coc_px);
                sum += e;
                mx = std::max(mx, e);
                k++;
            }
            p.cards = k;
            p.coc_mean = k ? sum / k : NAN;
            p.coc_max = k ? mx : NAN;
            points.push_back(p);
        }
    }
    return points;
}

} // namespace

int cmd_sweep(int argc, char **argv)
{
    JobOptions jo = take_job_options(argc, argv);
    std::vector<std::string> scenes, include_dirs, only;
    std::string out, povray = "povray", doftrace = program_dir() + "/doftrace";
    int w = 640, h = 480, threads = 2, ref_spp = 0;   // ref_spp 0: the exact reference
    std::vector<int> counts = {4, 16, 64, 256};
    std::vector<int> pov_counts = {4, 16, 37, 64, 100, 256};
    bool quiet = false, adaptive_goal = false;
    int repeat = 3;   // renders of each point: the median's wall time is kept
    Args a(argc, argv);
    while (a.next()) {
        if (a.is("--out"))
            out = a.text("a directory");
        else if (a.is("--size"))
            a.size(w, h);
        else if (a.is("--spp"))
            counts = a.integers(1, DOF_MAX_SAMPLES);
        else if (a.is("--povray-spp"))
            pov_counts = a.integers(1, DOF_MAX_SAMPLES);
        else if (a.is("--threads"))
            threads = a.integer(1, 256);
        else if (a.is("--repeat"))
            repeat = a.integer(1, 15);
        else if (a.is("--reference-spp"))
            ref_spp = a.integer(0, DOF_MAX_SAMPLES);
        else if (a.is("--methods")) {
            for (auto &m : a.names("method names"))
                only.push_back(m);
        } else if (a.is("--adaptive-goal"))
            adaptive_goal = true;
        else if (a.is("--povray"))
            povray = a.text("a path");
        else if (a.is("--doftrace"))
            doftrace = a.text("a path");
        else if (a.is("-L"))
            include_dirs.push_back(a.text("a directory"));
        else if (a.is("--quiet") || a.is("-q"))
            quiet = true;
        else if (a.is_option())
            a.unknown();
        else
            scenes.push_back(a.arg());
    }
    if (scenes.empty() || out.empty()) {
        std::cerr << "povcompare: sweep needs scenes and --out DIR\n";
        return 2;
    }
    std::string pov = find_executable(povray);

    std::vector<Method> methods = {
        {"libdof-random-square", false, "square", "--sampler random", false},
        {"libdof-jittered-square", false, "square", "--sampler jittered", false},
        {"libdof-disk-jittered", false, "disk", "--sampler jittered", false},
        {"libdof-disk-adaptive", false, "disk", "--sampler jittered --adaptive", false},
        {"libdof-square-adaptive", false, "square", "--sampler jittered --adaptive", false},
        {"libdof-disk-reconstruct", false, "disk", "--sampler jittered --reconstruct", false},
        {"libdof-disk-adaptive-reconstruct", false, "disk", "--sampler jittered --adaptive --reconstruct", false},
        {"povray-disk", true, "disk", "", false},
        {"povray-disk-adaptive", true, "disk", "", true},
        {"povray-square", true, "square", "", false},
    };
    if (adaptive_goal)
        methods = {{"libdof-uniform", false, "", "--sampler jittered", false},
                   {"libdof-adaptive", false, "", "--sampler jittered --adaptive", false},
                   {"libdof-reconstruct", false, "", "--sampler jittered --reconstruct", false},
                   {"libdof-adaptive-reconstruct", false, "", "--sampler jittered --adaptive --reconstruct", false}};
    if (!only.empty()) {
        // every name must be a method of this sweep: a misspelt one would
        // otherwise drop out without a word
        for (auto &name : only)
            if (std::none_of(methods.begin(), methods.end(), [&](const Method &m) { return m.name == name; })) {
                std::cerr << "povcompare: --methods: no method '" << name << "'; this sweep has";
                for (auto &m : methods)
                    std::cerr << " " << m.name;
                std::cerr << "\n";
                return 2;
            }
        std::vector<Method> keep;
        for (auto &m : methods)
            if (std::find(only.begin(), only.end(), m.name) != only.end())
                keep.push_back(m);
        methods = keep;
    }
    // the plan: one job a scene
    SweepSettings o;
    o.include_dirs = include_dirs;
    o.povray = pov;
    o.doftrace = doftrace;
    o.w = w;
    o.h = h;
    o.threads = threads;
    o.ref_spp = ref_spp;
    o.repeat = repeat;
    o.counts = counts;
    o.pov_counts = pov_counts;
    o.quiet = quiet;
    o.methods = methods;
    Plan plan;
    plan.command = "sweep";
    plan.out = out;
    Json names = Json::array();
    for (auto &m : methods)
        names.push_back(m.name);
    plan.settings = {{"size", {w, h}},           {"spp", counts},         {"povray_spp", pov_counts},
                     {"threads", threads},       {"repeat", repeat},      {"reference_spp", ref_spp},
                     {"methods", names},         {"adaptive_goal", adaptive_goal},
                     {"include_dirs", include_dirs}, {"povray_found", !pov.empty()}};
    for (size_t i = 0; i < scenes.size(); i++)
        plan.jobs.push_back({job_id(i, scene_name(scenes[i])), {{"scene", scenes[i]}}});
    bool need_pov = std::any_of(methods.begin(), methods.end(), [](const Method &m) { return m.povray; });
    auto tools = [&] { return tool_versions(doftrace, need_pov ? pov : ""); };
    return run_plan(plan, jo, argc, argv, tools, [&](const JobSpec &job) {
        Json pts = Json::array();
        for (auto &p : sweep_scene(o, jstr(job.what, "scene"), out))
            pts.push_back(point_json(p));
        return Json{{"points", pts}};
    });
}

// The tables, the goals and the plot, from every scene's points.
int sweep_tabulate(const Plan &plan, const std::vector<Json> &results)
{
    const std::string &out = plan.out;
    const Json &st = plan.settings;
    int w = 0, h = 0, threads = 0;
    bool adaptive_goal = false;
    std::vector<std::string> snames, method_names;
    std::vector<SweepPoint> points;
    try {
        const Json &size = jarr(st, "size");
        w = size.at(0).get<int>();
        h = size.at(1).get<int>();
        threads = jint(st, "threads");
        adaptive_goal = jbool(st, "adaptive_goal");
        for (auto &m : jarr(st, "methods"))
            method_names.push_back(m.get<std::string>());
    } catch (const std::exception &e) {
        throw std::runtime_error(out + "/jobs/plan.json: settings: " + e.what());
    }
    for (size_t i = 0; i < results.size(); i++) {
        snames.push_back(scene_name(jstr(plan.jobs[i].what, "scene")));
        try {
            for (auto &p : jarr(results[i], "points"))
                points.push_back(point_from(p));
        } catch (const std::exception &e) {
            throw std::runtime_error(out + "/jobs/" + plan.jobs[i].id + ".json: result: " + e.what());
        }
    }
    std::ostringstream md;
    // the table
    std::ostringstream csv;
    csv << "scene,method,spp,camera_rays,wall_s,cpu_s,rmse,coc_mean_abs_err_px,coc_max_abs_err_px,cards\n";
    md << "| scene | method | spp | camera rays | wall s | CPU s | RMSE | mean \\|CoC err\\| px | max \\|CoC err\\| px |\n"
       << "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (auto &p : points) {
        csv << p.scene << "," << p.method << "," << p.spp << "," << fmt(p.rays, 0) << "," << fmt(p.wall, 3)
            << "," << fmt(p.cpu, 3) << "," << fmt(p.rmse, 6) << "," << fmt(p.coc_mean, 4) << ","
            << fmt(p.coc_max, 4) << "," << p.cards << "\n";
        md << "| " << p.scene << " | " << p.method << " | " << p.spp << " | " << fmt(p.rays, 0) << " | "
           << fmt(p.wall, 2) << " | " << fmt(p.cpu, 2) << " | " << fmt(p.rmse, 5) << " | "
           << fmt(p.coc_mean, 3) << " | " << fmt(p.coc_max, 3) << " |\n";
    }
    // the ratios the project aims at
    std::ostringstream goals;
    for (auto &sname : snames) {
        auto of = [&](const std::string &m) {
            std::vector<SweepPoint> v;
            for (auto &p : points)
                if (p.scene == sname && p.method == m)
                    v.push_back(p);
            return v;
        };
        if (adaptive_goal) {
            auto u = of("libdof-uniform"), a = of("libdof-adaptive");
            for (auto &p : a) {
                Reach reach;
                double ru = cost_at(curve(u, true), p.rmse, &reach);
                bool below = reach == Reach::bound;
                goals << "- " << sname << ": adaptive at " << p.spp << " spp: RMSE " << fmt(p.rmse, 5) << " with "
                      << fmt(p.rays, 0) << " camera rays; uniform needs "
                      << (std::isfinite(ru) ? (below ? "at most " : "") + fmt(ru, 0) : std::string("(outside the sweep)"))
                      << " for that RMSE: ratio "
                      << (std::isfinite(ru) ? (below ? "<= " : "") + fmt(ru / p.rays, 2) : std::string("n/a")) << "\n";
            }
        } else {
            // each POV-Ray aperture against libdof's methods for that aperture
            static const std::vector<std::pair<std::string, std::vector<std::string>>> pairs = {
                {"povray-disk", {"libdof-disk-jittered", "libdof-disk-adaptive"}},
                {"povray-square", {"libdof-random-square", "libdof-jittered-square", "libdof-square-adaptive"}}};
            for (auto &pair : pairs)
            for (auto &p : of(pair.first)) {
                if (p.spp != 100)
                    continue;
                for (auto &lm : pair.second) {
                    auto lib = of(lm);
                    if (lib.empty())
                        continue;
                    Reach reach;
                    double tl = cost_at(curve(lib, false), p.rmse, &reach);
                    bool below = reach == Reach::bound;
                    goals << "- " << sname << ": " << pair.first << " blur_samples 100,100: RMSE " << fmt(p.rmse, 5)
                          << " in " << fmt(p.wall, 2) << " s wall; " << lm << " reaches it in "
                          << (std::isfinite(tl) ? (below ? "at most " : "") + fmt(tl, 2) + " s"
                                                : std::string("(outside the sweep)"))
                          << ": POV-Ray/libdof time ratio "
                          << (std::isfinite(tl) ? (below ? ">= " : "") + fmt(p.wall / tl, 1)
                                                : std::string("n/a"))
                          << "\n";
                }
            }
        }
    }
    write_file(out + "/sweep.csv", csv.str());
    write_file(out + "/sweep.md", md.str() + "\n" + goals.str());
    std::cout << md.str() << "\n" << goals.str();
    // the log-log plot: RMSE against wall time, one line a method
    std::string gp = find_executable("gnuplot");
    if (!gp.empty()) {
        std::ostringstream script;
        script << "set terminal svg size 900,600 dynamic enhanced font 'sans,12'\n"
               << "set output '" << out << "/sweep.svg'\n"
               << "set logscale xy\nset grid\nset key outside right\n"
               << "set xlabel 'wall time (s), " << threads << " threads, " << w << "x" << h << "'\n"
               << "set ylabel 'RMSE against the reference'\n"
               << "set title 'Speed against accuracy'\n"
               << "set datafile separator ','\n";
        std::vector<std::string> series;
        for (auto &sname : snames)
            for (auto &m : method_names)
                series.push_back(sname + "," + m);
        script << "plot ";
        for (size_t i = 0; i < series.size(); i++) {
            std::string sc = series[i].substr(0, series[i].find(','));
            std::string mt = series[i].substr(series[i].find(',') + 1);
            script << (i ? ", " : "") << "'" << out << "/sweep.csv' using "
                   << "(strcol(1) eq '" << sc << "' && strcol(2) eq '" << mt << "' ? $5 : 1/0):7 "
                   << "with linespoints title '" << sc << " " << mt << "'";
        }
        script << "\n";
        write_file(out + "/sweep.gp", script.str());
        RunResult r = run_command({gp, out + "/sweep.gp"});
        if (r.status != 0)
            std::cerr << "povcompare: gnuplot failed: " << r.log << "\n";
    } else {
        std::cerr << "povcompare: gnuplot (Debian gnuplot-nox) not found: no plot\n";
    }
    return 0;
}

} // namespace pc
