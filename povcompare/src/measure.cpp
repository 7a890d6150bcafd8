// povcompare measure: measure every card of a scene in an image rendered by
// any renderer from the scene's camera, against the predicted CoC, and say
// what looks wrong (diagnose.hpp).
#include "card_rows.hpp"
#include "commands.hpp"
#include "exr_channels.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

namespace pc {

namespace {

// The default tolerance: the README's accuracy promise, A = 0.1 px and
// B = 1 % of the predicted CoC.
constexpr double kDefaultA = 0.1, kDefaultB = 0.01;

struct MeasureRow {
    Row row;
    std::array<EdgeCheck, 4> edges;
    bool agrees = false;
    std::string cause;
};

std::string spp_text(double spp) { return std::isfinite(spp) ? fmt(spp, 0) : "unknown"; }

// DIR/table.csv, .json, .md: one row a card, the measured columns named
// after the renderer (NAME_coc_px, ...), the per-edge readings, the verdict.
void write_measure_tables(const std::string &dir, const std::string &name, const std::vector<MeasureRow> &rows,
                          double spp, const std::string &filter, const std::string &geometry,
                          const std::string &rotation)
{
    std::ostringstream c, j, m;
    c << "scene,target,depth_m,predicted_coc_px," << name << "_coc_px," << name << "_err_px," << name
      << "_se_px," << name << "_z," << name << "_coc_sq_se_px2,spp,side,aperture,f_number,focus_m,width,height,"
      << "filter,edge1_coc_px,edge2_coc_px,edge3_coc_px,edge4_coc_px,agrees," << name << "_note\n";
    j << "{\"renderer\": " << json_string(name) << ", \"spp\": " << (std::isfinite(spp) ? fmt(spp, 0) : "null")
      << ", \"filter\": " << json_string(filter) << ", \"geometry\": " << json_string(geometry)
      << ", \"rotation\": " << json_string(rotation) << ",\n \"cards\": [\n";
    m << "| target | depth (m) | predicted CoC (px) | " << name << " (px) | error | ± se | z | edges (px) | agrees |\n"
      << "|---|---:|---:|---:|---:|---:|---:|---|---|\n";
    for (size_t i = 0; i < rows.size(); i++) {
        const Row &r = rows[i].row;
        const Measured &x = r.libdof;
        auto v = [&](double d, int k) { return x.ok ? fmt(d, k) : std::string(); };
        auto q = [](const std::string &s) {
            std::string o = "\"";
            for (char ch : s)
                o += ch == '"' ? std::string("\"\"") : std::string(1, ch);
            return o + "\"";
        };
        std::string edges_md;
        c << q(r.scene) << "," << q(r.target) << "," << fmt(r.depth_m, 6) << "," << fmt(r.predicted_coc_px, 4) << ","
          << v(x.coc_px, 4) << "," << v(x.err_px, 4) << "," << v(x.se_px, 4) << "," << v(x.z, 3) << ","
          << v(x.coc_sq_se_px2, 6) << "," << (std::isfinite(spp) ? fmt(spp, 0) : "unknown") << ","
          << (r.side < 0 ? "near" : r.side > 0 ? "far" : "focus") << "," << r.aperture << "," << fmt(r.f_number, 4)
          << "," << (r.focus_m > 0 ? fmt(r.focus_m, 6) : "inf") << "," << r.width << "," << r.height << ","
          << q(filter);
        j << "  {\"scene\": " << json_string(r.scene) << ", \"target\": " << json_string(r.target)
          << ", \"depth_m\": " << json_number(r.depth_m) << ", \"predicted_coc_px\": "
          << json_number(r.predicted_coc_px) << ", \"coc_px\": " << (x.ok ? json_number(x.coc_px) : "null")
          << ", \"err_px\": " << (x.ok ? json_number(x.err_px) : "null") << ", \"se_px\": "
          << (x.ok ? json_number(x.se_px) : "null") << ", \"z\": " << (x.ok ? json_number(x.z) : "null")
          << ", \"edges_coc_px\": [";
        for (int k = 0; k < 4; k++) {
            const EdgeCheck &e = rows[i].edges[k];
            c << "," << (e.ok ? fmt(e.coc_px, 4) : "");
            j << (k ? ", " : "") << (e.ok ? json_number(e.coc_px) : "null");
            edges_md += (k ? " " : "") + (e.ok ? fmt(e.coc_px, 2) : std::string("–")) + (e.ok && !e.agrees ? "*" : "");
        }
        c << "," << (rows[i].agrees ? "yes" : "no") << "," << q(rows[i].cause) << "\n";
        j << "], \"agrees\": " << (rows[i].agrees ? "true" : "false") << ", \"note\": " << json_string(rows[i].cause)
          << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
        m << "| " << r.target << " | " << fmt(r.depth_m, 4) << " | " << fmt(r.predicted_coc_px, 3) << " | "
          << (x.ok ? fmt(x.coc_px, 3) : "fit failed: " + rows[i].cause) << " | " << v(x.err_px, 3) << " | "
          << v(x.se_px, 3) << " | " << v(x.z, 2) << " | " << edges_md << " | " << (rows[i].agrees ? "yes" : "no")
          << " |\n";
    }
    j << " ]}\n";
    make_dirs(dir);
    write_file(dir + "/table.csv", c.str());
    write_file(dir + "/table.json", j.str());
    write_file(dir + "/table.md", m.str());
}

} // namespace

int cmd_measure(int argc, char **argv)
{
    CardOptions o = read_card_options(argc, argv);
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
    if (!o.tol.set) {
        o.tol.set = true;
        o.tol.a = kDefaultA;
        o.tol.b = kDefaultB;
    }
    // The samples per pixel actually rendered: --spp, else what doftrace
    // records in the EXR; another renderer's file says nothing, and the
    // scene's DOF_Samples is not what it rendered.
    double spp = o.spp > 0 ? o.spp : read_exr_double_attr(image, "libdofSamplesPerPixel");
    if (!(spp >= 1))
        spp = NAN;
    std::unique_ptr<SceneInfo> s = load_cards(scene, w, h, o.declares, include_dirs_for(o, scene));
    const cv::Mat lum = read_luminance(image, w, h);
    const Diagnosis d = diagnose(lum, card_specs(*s), filter, o.filter, o.tol.a, o.tol.b);
    std::vector<MeasureRow> rows;
    bool ok = d.geometry.empty() && d.rotation.empty();
    for (size_t i = 0; i < s->targets.size(); i++) {
        MeasureRow mr;
        mr.row = card_row(*s, s->targets[i], s->name, std::isfinite(spp) ? (int)spp : 0);
        const CardFit &f = d.cards[i].fit;
        CardMeasurement cm;
        cm.ok = f.ok();
        cm.R = f.R;
        cm.coc_px = 2 * f.R;
        cm.se_px = 2 * f.R_se;
        cm.coc_sq_se_px2 = 4 * f.R2_se;
        cm.note = d.cards[i].cause;
        mr.row.libdof = measured_from(cm, mr.row.predicted_coc_px, mr.row.predicted_coc_px, RunResult());
        mr.edges = d.cards[i].edges;
        mr.agrees = cm.ok && within(o.tol, mr.row.libdof, mr.row.predicted_coc_px, mr.row.predicted_coc_px);
        mr.cause = d.cards[i].cause;
        ok = ok && mr.agrees;
        rows.push_back(mr);
    }
    if (!o.out.empty())
        write_measure_tables(o.out, o.renderer, rows, spp, filter.str(), d.geometry, d.rotation);
    std::cout << "renderer " << o.renderer << ", " << spp_text(spp) << " spp, pixel filter " << filter.str()
              << ", tolerance " << fmt(o.tol.a, 3) << " px + " << fmt(100 * o.tol.b, 2) << " % or |z| <= 3\n\n"
              << "| target | depth (m) | predicted CoC (px) | " << o.renderer
              << " (px) | error | ± se | z | edges 1-4 (px) | agrees |\n"
              << "|---|---:|---:|---:|---:|---:|---:|---|---|\n";
    for (auto &mr : rows) {
        const Row &r = mr.row;
        std::string edges;
        for (int k = 0; k < 4; k++)
            edges += (k ? " " : "") + (mr.edges[k].ok ? fmt(mr.edges[k].coc_px, 2) : std::string("–")) +
                     (mr.edges[k].ok && !mr.edges[k].agrees ? "*" : "");
        std::cout << "| " << r.target << " | " << fmt(r.depth_m, 4) << " | " << fmt(r.predicted_coc_px, 3) << " | "
                  << (r.libdof.ok ? fmt(r.libdof.coc_px, 3) : "fit failed: " + mr.cause) << " | "
                  << (r.libdof.ok ? fmt(r.libdof.err_px, 3) : "") << " | "
                  << (r.libdof.ok ? fmt(r.libdof.se_px, 3) : "") << " | "
                  << (r.libdof.ok ? fmt(r.libdof.z, 2) : "") << " | " << edges << " | "
                  << (mr.agrees ? "yes" : "no") << " |\n";
    }
    std::cout << "\n(* an edge off the prediction on its own)\n";
    if (!d.geometry.empty())
        std::cout << "geometry: " << d.geometry << "\n";
    if (!d.rotation.empty())
        std::cout << "aperture: " << d.rotation << "\n";
    for (auto &hnt : d.hints)
        std::cout << "hint: " << hnt << "\n";
    std::cout << "verdict: " << (ok ? "pass" : "FAIL") << (o.report_only ? " (--report-only: exit 0)" : "") << "\n";
    return ok || o.report_only ? 0 : 1;
}

} // namespace pc
