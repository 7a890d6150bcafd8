#include "card_rows.hpp"

#include "povray_blur.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <tuple>
#include <unistd.h>

namespace pc {

CardOptions read_card_options(int argc, char **argv)
{
    CardOptions o;
    Args a(argc, argv);
    while (a.next()) {
        if (a.is("--out"))
            o.out = a.text("a directory");
        else if (a.is("--size")) {
            a.size(o.width, o.height);
            o.size_given = true;
        } else if (a.is("--spp"))
            o.spp = a.integer(1, DOF_MAX_SAMPLES);
        else if (a.is("--threads"))
            o.threads = a.integer(1, 256);
        else if (a.is("--declare"))
            o.declares.push_back(a.declare());
        else if (a.is("--no-variants"))
            o.variants = false;
        else if (a.is("--variant"))
            o.only_variants.push_back(a.text("a name"));
        else if (a.is("--only")) {
            if (a.choice({"libdof", "povray"}) == "libdof")
                o.run_povray = false;
            else
                o.run_libdof = false;
        } else if (a.is("--povray"))
            o.povray = a.text("a path");
        else if (a.is("--doftrace"))
            o.doftrace = a.text("a path");
        else if (a.is("--libdof-args"))
            o.libdof_args = a.text("arguments");
        else if (a.is("--filter"))
            o.filter = a.text("a filter");
        else if (a.is("--renderer")) {
            o.renderer = a.text("a name");
            bool good = !o.renderer.empty() && o.renderer.size() <= 32;
            for (char c : o.renderer)
                good = good && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-');
            if (!good || o.renderer == "predicted")
                usage_error("--renderer: \"" + o.renderer +
                            "\" is not a name of 1-32 lower-case letters, digits, _ or - (nor \"predicted\")");
        } else if (a.is("--report-only"))
            o.report_only = true;
        else if (a.is("-L"))
            o.include_dirs.push_back(a.text("a directory"));
        else if (a.is("--tolerance"))
            o.tol = a.tolerance();
        else if (a.is("--povray-tolerance"))
            o.pov_tol = a.tolerance();
        else if (a.is("--quiet") || a.is("-q"))
            o.quiet = true;
        else if (a.is_option())
            a.unknown();
        else
            o.scenes.push_back(a.arg());
    }
    return o;
}

std::unique_ptr<SceneInfo> load_cards(const std::string &path, int width, int height,
                                      const std::vector<std::string> &declares,
                                      const std::vector<std::string> &include_dirs)
{
    std::unique_ptr<SceneInfo> s = load_scene(path, width, height, declares, include_dirs);
    std::vector<std::string> problems = check_targets(*s);
    if (!problems.empty())
        throw std::runtime_error(problems.front());
    return s;
}

static std::string dir_of(const std::string &p)
{
    auto k = p.find_last_of('/');
    return k == std::string::npos ? "." : p.substr(0, k);
}

std::vector<std::string> include_dirs_for(const CardOptions &o, const std::string &scene)
{
    std::vector<std::string> d = o.include_dirs;
    d.push_back(dir_of(scene));
    return d;
}

void make_dirs(const std::string &path)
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

static std::string aperture_name(const dof_lens &l)
{
    switch (l.aperture) {
    case DOF_APERTURE_SQUARE: return "square";
    case DOF_APERTURE_POLYGON: return "polygon-" + std::to_string(l.blades);
    default: return "disk";
    }
}

double povray_ratio(const dof_lens &lens, int spp)
{
    // one pattern fit per aperture shape and sample count, however many scenes share it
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

Row card_row(const SceneInfo &s, const Target &t, const std::string &label, int spp)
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

Measured measured_from(const CardMeasurement &c, double predicted, double reference,
                       const RunResult &run)
{
    Measured m;
    m.present = true;
    m.ok = c.ok;
    m.coc_px = c.coc_px;
    m.err_px = c.coc_px - predicted;
    m.se_px = c.se_px;
    m.coc_sq_se_px2 = c.coc_sq_se_px2;
    m.z = z_score(c.coc_px, c.coc_sq_se_px2, reference);
    m.seconds = run.wall_s;
    m.cpu_seconds = run.cpu_s;
    m.note = c.note;
    return m;
}

bool within(const Tolerance &t, const Measured &m, double predicted, double expected)
{
    if (!t.set || !m.present)
        return true;
    if (!m.ok)
        return false;
    // m.z is against the same `expected` (measured_from's reference)
    return std::fabs(m.coc_px - expected) <= t.a + t.b * predicted || std::fabs(m.z) <= kAgreementZ;
}

void write_tables(const std::string &dir, const std::vector<Row> &rows)
{
    write_file(dir + "/table.csv", to_csv(rows));
    write_file(dir + "/table.md", to_markdown(rows));
    write_file(dir + "/table.json", to_json(rows));
}

} // namespace pc
