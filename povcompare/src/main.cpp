// povcompare: render a scene in libdof and POV-Ray, measure the blur of every
// card at every depth, and compare both with the predicted circle of confusion.
#include "cli.hpp"
#include "measure.hpp"
#include "povray_blur.hpp"
#include "report.hpp"
#include "run.hpp"
#include "scene_info.hpp"
#include "table.hpp"

#include "dof.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <tuple>
#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace pc {
int cmd_parity(int argc, char **argv);  // parity.cpp
int cmd_sweep(int argc, char **argv);   // sweep.cpp
}

using namespace pc;

static const char *usage_text =
    "usage: povcompare compare SCENE.pov... --out DIR [options]\n"
    "       povcompare measure SCENE.pov IMAGE.exr [options]\n"
    "       povcompare parity SCENE.pov... [--blur] [--min-psnr DB] [--size WxH]\n"
    "       povcompare report DIR [--title TEXT] [--diff-scale K]\n"
    "       povcompare sweep SCENE.pov... --out DIR [--spp 4,16,...] [--povray-spp ...]\n"
    "                  [--methods a,b] [--reference-spp N] [--adaptive-goal] [--repeat N]\n"
    "       povcompare --help | --version\n"
    "\n"
    "compare: renders each scene (and each variant its header lists as\n"
    "  `// variant: NAME Decl=value ...`) in libdof (doftrace) and POV-Ray 3.7,\n"
    "  measures the blur of every card by a pixel-integrated edge-spread fit, and\n"
    "  writes DIR/table.csv, DIR/table.md, DIR/table.json and DIR/images/*.exr.\n"
    "measure: measures IMAGE.exr, rendered by any renderer from SCENE.pov's camera,\n"
    "  against the prediction; prints the table (or writes it with --out DIR).\n"
    "sweep: renders each scene with every method (libdof: the seed's random square\n"
    "  aperture, jittered square, concentric disk with strata, adaptive disk and\n"
    "  square; POV-Ray: disk and square at blur_samples N,N, and the disk with its\n"
    "  adaptive stop) over sample counts, times each, and\n"
    "  writes DIR/sweep.csv, sweep.md and a log-log plot sweep.svg of RMSE against\n"
    "  wall time; the reference is exact for card scenes, else a libdof render at\n"
    "  --reference-spp samples; times are the median of --repeat runs (3).\n"
    "parity: renders each scene with a pinhole in both renderers (the same ray\n"
    "  through every pixel centre) and prints the PSNR away from silhouettes\n"
    "  (exit 1 below --min-psnr); with --blur, renders with focal blur and\n"
    "  compares image means (--mean-tolerance REL) and card blurs (--blur-tolerance\n"
    "  Z,B: within Z standard errors of the difference plus B x predicted CoC).\n"
    "report: turns compare's DIR into DIR/index.html (one self-contained page)\n"
    "  and DIR/report.md: summary, PNG previews, difference images, per-card\n"
    "  tables and gnuplot plots of measured vs predicted CoC over depth.\n"
    "\n"
    "options:\n"
    "  --out DIR              output directory (created)\n"
    "  --size WxH             image size (default 640x480; measure: the image's)\n"
    "  --spp N                samples per pixel in both renderers (default: DOF_Samples)\n"
    "  --threads N            threads for each renderer (default 2)\n"
    "  --declare Name=value   override a scene identifier in both renderers (repeatable;\n"
    "                         decimal literals only: POV-Ray misreads expressions)\n"
    "  --no-variants          render only the scene as written\n"
    "  --variant NAME         render only the named variant (repeatable)\n"
    "  --only libdof|povray   run one renderer\n"
    "  --povray PATH          the POV-Ray executable (default: povray on PATH)\n"
    "  --doftrace PATH        libdof's renderer (default: doftrace next to povcompare)\n"
    "  --libdof-args \"...\"    extra doftrace arguments, e.g. \"--sampler random\"\n"
    "  --filter F             measure: the image's pixel filter (default box):\n"
    "                         box | box:W | box+gauss:S | point\n"
    "  -L DIR                 include directory for both renderers (default: the\n"
    "                         scene's directory and scenes/)\n"
    "  --tolerance A[,B]      fail (exit 1) when a libdof CoC is off by more than\n"
    "                         A px + B x predicted (default: no check)\n"
    "  --povray-tolerance A[,B]  the same for POV-Ray, around the blur its finite\n"
    "                         lens-sample pattern is expected to show (the\n"
    "                         povray_expected_coc_px column; README, POV-Ray's sampling)\n"
    "  --quiet                no progress on stderr\n"
    "\n"
    "Exit status: 0 success (and within tolerance); 1 a target is off tolerance or\n"
    "a measurement failed; 2 bad command line, bad scene or a renderer failed.\n";

static bool quiet = false;

static void progress(const std::string &s)
{
    if (!quiet)
        std::cerr << "povcompare: " << s << std::endl;
}

[[noreturn]] static void usage_error(const std::string &msg)
{
    std::cerr << "povcompare: " << msg << " (see --help)" << std::endl;
    std::exit(2);
}

struct Tolerance {
    bool set = false;
    double px = 0, rel = 0;
};

static Tolerance parse_tolerance(const std::string &opt, const std::string &v)
{
    Tolerance t;
    char *end = nullptr;
    t.px = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || !(t.px >= 0))
        usage_error(opt + " expects A or A,B with A, B >= 0, got '" + v + "'");
    if (*end == ',') {
        const char *s = end + 1;
        t.rel = std::strtod(s, &end);
        if (end == s || !(t.rel >= 0))
            usage_error(opt + " expects A or A,B with A, B >= 0, got '" + v + "'");
    }
    if (*end)
        usage_error(opt + " expects A or A,B, got '" + v + "'");
    t.set = true;
    return t;
}

// Within A + B x predicted of `expected` (the prediction itself for libdof;
// for POV-Ray, what its sample pattern should show).
static bool within(const Tolerance &t, const Measured &m, double predicted, double expected)
{
    return !t.set || !m.present ||
           (m.ok && std::fabs(m.coc_px - expected) <= t.px + t.rel * predicted);
}

// Name=decimal-number: POV-Ray reads only a leading number from Declare=
// (1/10 reads as 1), so anything else would make the renderers disagree.
static bool is_decimal(const std::string &v)
{
    size_t i = 0, digits = 0;
    if (i < v.size() && (v[i] == '+' || v[i] == '-'))
        i++;
    while (i < v.size() && std::isdigit((unsigned char)v[i]))
        i++, digits++;
    if (i < v.size() && v[i] == '.') {
        i++;
        while (i < v.size() && std::isdigit((unsigned char)v[i]))
            i++, digits++;
    }
    if (!digits)
        return false;
    if (i < v.size() && (v[i] == 'e' || v[i] == 'E')) {
        size_t e = 0;
        i++;
        if (i < v.size() && (v[i] == '+' || v[i] == '-'))
            i++;
        while (i < v.size() && std::isdigit((unsigned char)v[i]))
            i++, e++;
        if (!e)
            return false;
    }
    return i == v.size();
}

static void check_declare(const std::string &d)
{
    size_t eq = d.find('=');
    bool ok = eq != std::string::npos && eq > 0 &&
              (std::isalpha((unsigned char)d[0]) || d[0] == '_') && is_decimal(d.substr(eq + 1));
    for (size_t i = 0; ok && i < eq; i++)
        ok = std::isalnum((unsigned char)d[i]) || d[i] == '_';
    if (!ok)
        usage_error("--declare expects Name=decimal-number (POV-Ray reads expressions like 1/10 as 1), got '" + d + "'");
}

static std::string dir_of(const std::string &p)
{
    auto k = p.find_last_of('/');
    return k == std::string::npos ? "." : p.substr(0, k);
}


static void make_dirs(const std::string &path)
{
    std::string cur;
    std::stringstream ss(path);
    std::string part;
    if (!path.empty() && path[0] == '/')
        cur = "/";
    while (std::getline(ss, part, '/')) {
        if (part.empty())
            continue;
        cur += part + "/";
        if (mkdir(cur.c_str(), 0777) != 0 && errno != EEXIST)
            throw std::runtime_error(path + ": cannot create directory: " + std::strerror(errno));
    }
    struct stat st;
    if (stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || access(path.c_str(), W_OK) != 0)
        throw std::runtime_error(path + ": not a writable directory");
}

// `// variant: NAME Decl=value ...` lines in the scene's leading comments.
struct Variant {
    std::string name;
    std::vector<std::string> declares;
};

static std::vector<Variant> read_variants(const std::string &path)
{
    std::vector<Variant> v;
    std::ifstream f(path);
    std::string line;
    while (std::getline(f, line)) {
        if (line.rfind("//", 0) != 0)
            break;
        auto k = line.find("variant:");
        if (k == std::string::npos)
            continue;
        std::stringstream ss(line.substr(k + 8));
        Variant var;
        ss >> var.name;
        std::string d;
        while (ss >> d) {
            check_declare(d);
            var.declares.push_back(d);
        }
        if (!var.name.empty())
            v.push_back(var);
    }
    return v;
}

struct Options {
    std::vector<std::string> scenes;
    std::string out;
    int width = 640, height = 480;
    bool size_given = false;
    int spp = 0, threads = 2;
    std::vector<std::string> declares, include_dirs, only_variants;
    bool variants = true, run_libdof = true, run_povray = true;
    std::string povray = "povray", doftrace, libdof_args, filter = "box";
    Tolerance tol, pov_tol;
};

static Options parse(int argc, char **argv, int first)
{
    Options o;
    for (int i = first; i < argc; i++) {
        std::string a = argv[i];
        auto val = [&](const char *what) -> std::string {
            if (i + 1 >= argc)
                usage_error(a + " needs " + what);
            return argv[++i];
        };
        if (a == "--out")
            o.out = val("a directory");
        else if (a == "--size") {
            std::string s = val("WxH");
            if (!parse_size(s, o.width, o.height))
                usage_error("--size expects WxH with sides 1..65536, got '" + s + "'");
            o.size_given = true;
        } else if (a == "--spp") {
            o.spp = std::atoi(val("a number").c_str());
            if (o.spp < 1 || o.spp > DOF_MAX_SAMPLES)
                usage_error("--spp expects 1..1048576");
        } else if (a == "--threads") {
            o.threads = std::atoi(val("a number").c_str());
            if (o.threads < 1 || o.threads > 256)
                usage_error("--threads expects 1..256");
        } else if (a == "--declare") {
            std::string d = val("Name=value");
            check_declare(d);
            o.declares.push_back(d);
        } else if (a == "--no-variants")
            o.variants = false;
        else if (a == "--variant")
            o.only_variants.push_back(val("a name"));
        else if (a == "--only") {
            std::string w = val("libdof or povray");
            if (w == "libdof")
                o.run_povray = false;
            else if (w == "povray")
                o.run_libdof = false;
            else
                usage_error("--only expects libdof or povray");
        } else if (a == "--povray")
            o.povray = val("a path");
        else if (a == "--doftrace")
            o.doftrace = val("a path");
        else if (a == "--libdof-args")
            o.libdof_args = val("arguments");
        else if (a == "--filter")
            o.filter = val("a filter");
        else if (a == "-L")
            o.include_dirs.push_back(val("a directory"));
        else if (a == "--tolerance")
            o.tol = parse_tolerance(a, val("A[,B]"));
        else if (a == "--povray-tolerance")
            o.pov_tol = parse_tolerance(a, val("A[,B]"));
        else if (a == "--quiet" || a == "-q")
            quiet = true;
        else if (!a.empty() && a[0] == '-')
            usage_error("unknown option '" + a + "'");
        else
            o.scenes.push_back(a);
    }
    return o;
}

static std::vector<std::string> include_dirs_for(const Options &o, const std::string &scene)
{
    std::vector<std::string> d = o.include_dirs;
    d.push_back(dir_of(scene));
    return d;
}

static std::string aperture_name(const dof_lens &l)
{
    switch (l.aperture) {
    case DOF_APERTURE_SQUARE: return "square";
    case DOF_APERTURE_POLYGON: return "polygon-" + std::to_string(l.blades);
    default: return "disk";
    }
}

// The factor by which POV-Ray's lens-sample pattern of N samples makes its
// blur read small or large (povray_blur.hpp); 1 for a pinhole.
static double povray_ratio(const dof_lens &lens, int spp)
{
    static std::map<std::tuple<int, int, int, double>, double> cache;
    if (dof_is_pinhole(&lens))
        return 1.0;
    int shape = (int)lens.aperture;
    int blades = shape == DOF_APERTURE_POLYGON ? lens.blades : 0;
    double rot = shape == DOF_APERTURE_POLYGON ? lens.rotation : 0.0;
    auto key = std::make_tuple(shape, spp, blades, rot);
    auto it = cache.find(key);
    if (it != cache.end())
        return it->second;
    double r = shape == DOF_APERTURE_DISK     ? povray_blur_ratio(spp)
               : shape == DOF_APERTURE_SQUARE ? povray_blur_ratio_square(spp)
                                              : povray_blur_ratio_polygon(spp, blades, rot);
    cache[key] = r;
    return r;
}

static Row base_row(const SceneInfo &s, const Target &t, const std::string &label, int spp)
{
    Row r;
    r.scene = label;
    r.target = t.name;
    r.depth_m = t.depth_m;
    r.side = t.side;
    r.aperture = aperture_name(s.camera.lens);
    r.f_number = std::isinf(s.camera.lens.f_number) ? 0 : s.camera.lens.f_number;
    r.focus_m = std::isinf(s.camera.focus) ? 0 : s.camera.focus;
    r.predicted_coc_px = t.predicted_coc_px;
    r.povray_expected_coc_px = t.predicted_coc_px * povray_ratio(s.camera.lens, spp);
    r.spp = spp;
    r.width = s.width;
    r.height = s.height;
    return r;
}

static void fill(Measured &m, const CardMeasurement &c, double predicted, const RunResult &run)
{
    m.present = true;
    m.ok = c.ok;
    m.coc_px = c.coc_px;
    m.err_px = c.coc_px - predicted;
    m.se_px = c.se_px;
    m.seconds = run.wall_s;
    m.cpu_seconds = run.cpu_s;
    m.note = c.note;
}

static void write_tables(const std::string &dir, const std::vector<Row> &rows)
{
    write_file(dir + "/table.csv", to_csv(rows));
    write_file(dir + "/table.md", to_markdown(rows));
    write_file(dir + "/table.json", to_json(rows));
}

static int cmd_compare(int argc, char **argv)
{
    Options o = parse(argc, argv, 2);
    if (o.scenes.empty())
        usage_error("compare needs at least one scene");
    if (o.out.empty())
        usage_error("compare needs --out DIR");
    std::string doftrace = o.doftrace.empty() ? program_dir() + "/doftrace" : o.doftrace;
    if (o.run_libdof && find_executable(doftrace).empty())
        usage_error("libdof's renderer '" + doftrace + "' was not found; build it (make all) or pass --doftrace PATH");
    std::string povray = find_executable(o.povray);
    if (o.run_povray && povray.empty())
        usage_error("POV-Ray ('" + o.povray + "') was not found; install Debian's povray "
                    "(scripts/deps.sh compare), pass --povray PATH, or use --only libdof");
    make_dirs(o.out + "/images");

    std::vector<Row> rows;
    std::vector<std::string> scene_entries;   // DIR/scenes.json, for `report` (report.hpp)
    bool all_ok = true;
    int renders = 0;
    for (auto &scene : o.scenes) {
        std::vector<Variant> vars;
        if (o.variants)
            vars = read_variants(scene);
        if (vars.empty())
            vars.push_back({"", {}});
        for (auto &var : vars) {
            if (!o.only_variants.empty() && var.name != "" &&
                std::find(o.only_variants.begin(), o.only_variants.end(), var.name) ==
                    o.only_variants.end())
                continue;
            std::vector<std::string> decl = var.declares;
            decl.insert(decl.end(), o.declares.begin(), o.declares.end());
            auto incs = include_dirs_for(o, scene);
            std::unique_ptr<SceneInfo> s;
            try {
                s = load_scene(scene, o.width, o.height,
                               o.spp ? [&] { auto d = decl; d.push_back("DOF_Samples=" + std::to_string(o.spp)); return d; }() : decl,
                               incs);
            } catch (const std::exception &e) {
                std::cerr << "povcompare: " << e.what() << std::endl;
                return 2;
            }
            for (auto &p : check_targets(*s)) {
                std::cerr << "povcompare: " << p << std::endl;
                return 2;
            }
            std::string label = s->name + (var.name.empty() ? "" : "@" + var.name);
            int spp = o.spp ? o.spp : dof_scene_declared_camera(s->scene)->samples;
            if (dof_is_pinhole(&s->camera.lens))
                spp = 1;
            RenderSpec rs;
            rs.scene = scene;
            rs.width = o.width;
            rs.height = o.height;
            rs.spp = spp;
            rs.threads = o.threads;
            rs.declares = decl;
            rs.include_dirs = incs;
            rs.extra = o.libdof_args;

            std::vector<CardMeasurement> ml, mp;
            RunResult rl, rp;
            // renders with one renderer and measures its image; false if it failed
            auto render = [&](bool pov, RunResult &r, std::vector<CardMeasurement> &m) {
                rs.out_exr = o.out + "/images/" + label + (pov ? "-povray.exr" : "-libdof.exr");
                progress("[" + std::to_string(++renders) + "] " + label + ": rendering in " +
                         (pov ? "POV-Ray" : "libdof") + " (" + std::to_string(spp) + " spp)");
                r = pov ? render_povray(povray, rs) : render_libdof(doftrace, rs);
                if (r.status != 0) {
                    std::cerr << "povcompare: " << (pov ? "POV-Ray" : "doftrace") << " failed on " << label
                              << ":\n" << r.log << std::endl;
                    return false;
                }
                m = measure_image(*s, rs.out_exr, PixelFilter::box());
                return true;
            };
            if (o.run_libdof && !render(false, rl, ml))
                return 2;
            if (o.run_povray && !render(true, rp, mp))
                return 2;
            for (size_t i = 0; i < s->targets.size(); i++) {
                Row r = base_row(*s, s->targets[i], label, spp);
                if (o.run_libdof)
                    fill(r.libdof, ml[i], r.predicted_coc_px, rl);
                if (o.run_povray)
                    fill(r.povray, mp[i], r.predicted_coc_px, rp);
                if (!within(o.tol, r.libdof, r.predicted_coc_px, r.predicted_coc_px) ||
                    !within(o.pov_tol, r.povray, r.predicted_coc_px, r.povray_expected_coc_px))
                    all_ok = false;
                rows.push_back(r);
            }
            write_tables(o.out, rows);   // partial tables survive an interruption
            // scenes.json: lenses and predicted curves for `povcompare report`
            scene_entries.push_back(scene_json(*s, label, spp, povray_ratio(s->camera.lens, spp)));
            write_file(o.out + "/scenes.json", scenes_json(scene_entries));
        }
    }
    write_tables(o.out, rows);
    write_file(o.out + "/scenes.json", scenes_json(scene_entries));
    std::cout << to_markdown(rows);
    if (!all_ok)
        std::cerr << "povcompare: some targets are off tolerance (see table)" << std::endl;
    return all_ok ? 0 : 1;
}

static int cmd_measure(int argc, char **argv)
{
    Options o = parse(argc, argv, 2);
    if (o.scenes.size() != 2)
        usage_error("measure needs SCENE.pov and IMAGE.exr");
    const std::string scene = o.scenes[0], image = o.scenes[1];
    int w = 0, h = 0;
    std::string why;
    if (!exr_size(image, w, h, why)) {
        std::cerr << "povcompare: " << image << ": " << why << std::endl;
        return 2;
    }
    if (o.size_given && (w != o.width || h != o.height)) {
        std::cerr << "povcompare: " << image << " is " << w << "x" << h << " but --size says "
                  << o.width << "x" << o.height << std::endl;
        return 2;
    }
    PixelFilter filter;
    try {
        filter = parse_filter(o.filter);
    } catch (const std::exception &e) {
        usage_error(e.what());
    }
    std::unique_ptr<SceneInfo> s;
    try {
        s = load_scene(scene, w, h, o.declares, include_dirs_for(o, scene));
    } catch (const std::exception &e) {
        std::cerr << "povcompare: " << e.what() << std::endl;
        return 2;
    }
    for (auto &p : check_targets(*s)) {
        std::cerr << "povcompare: " << p << std::endl;
        return 2;
    }
    std::vector<CardMeasurement> m;
    try {
        m = measure_image(*s, image, filter);
    } catch (const std::exception &e) {
        std::cerr << "povcompare: " << e.what() << std::endl;
        return 2;
    }
    std::vector<Row> rows;
    bool ok = true;
    RunResult none;
    for (size_t i = 0; i < s->targets.size(); i++) {
        Row r = base_row(*s, s->targets[i], s->name, dof_scene_declared_camera(s->scene)->samples);
        fill(r.libdof, m[i], r.predicted_coc_px, none);
        r.libdof.seconds = NAN;
        r.libdof.cpu_seconds = NAN;
        if (!m[i].ok || !within(o.tol, r.libdof, r.predicted_coc_px, r.predicted_coc_px))
            ok = false;
        rows.push_back(r);
    }
    if (!o.out.empty()) {
        make_dirs(o.out);
        write_tables(o.out, rows);
    }
    std::cout << "| target | depth (m) | predicted CoC (px) | measured (px) | error | ± se |\n"
              << "|---|---:|---:|---:|---:|---:|\n";
    for (auto &r : rows)
        std::cout << "| " << r.target << " | " << fmt(r.depth_m, 4) << " | "
                  << fmt(r.predicted_coc_px, 3) << " | "
                  << (r.libdof.ok ? fmt(r.libdof.coc_px, 3) : "fit failed: " + r.libdof.note) << " | "
                  << (r.libdof.ok ? fmt(r.libdof.err_px, 3) : "") << " | "
                  << (r.libdof.ok ? fmt(r.libdof.se_px, 3) : "") << " |\n";
    return ok ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc < 2)
        usage_error("no command given");
    std::string c = argv[1];
    if (c == "--help" || c == "-h" || c == "help") {
        std::cout << usage_text;
        return 0;
    }
    if (c == "--version") {
        std::cout << "povcompare (libdof) " << dof_version() << std::endl;
        return 0;
    }
    for (int i = 2; i < argc; i++)
        if (!std::strcmp(argv[i], "--help")) {
            std::cout << usage_text;
            return 0;
        }
    try {
        if (c == "compare")
            return cmd_compare(argc, argv);
        if (c == "measure")
            return cmd_measure(argc, argv);
        if (c == "parity")
            return pc::cmd_parity(argc, argv);
        if (c == "sweep")
            return pc::cmd_sweep(argc, argv);
        if (c == "report")
            return pc::cmd_report(argc, argv);
    } catch (const std::exception &e) {
        std::cerr << "povcompare: " << e.what() << std::endl;
        return 2;
    }
    usage_error("unknown command '" + c + "'");
}
