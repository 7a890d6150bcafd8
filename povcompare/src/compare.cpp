// povcompare compare: render each scene (and each variant its header lists)
// in libdof and POV-Ray, measure every card in both images, and write the
// table (table.csv, table.md, table.json) and scenes.json for report.
#include "card_rows.hpp"
#include "commands.hpp"
#include "scenes_json.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>

namespace pc {

namespace {

// `// variant: NAME Decl=value ...` lines in the scene's leading comments.
struct Variant {
    std::string name;
    std::vector<std::string> declares;
};

std::vector<Variant> read_variants(const std::string &path)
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

} // namespace

int cmd_compare(int argc, char **argv)
{
    CardOptions o = read_card_options(argc, argv);
    if (o.scenes.empty())
        usage_error("compare needs at least one scene");
    if (o.out.empty())
        usage_error("compare needs --out DIR");
    auto progress = [&](const std::string &s) {
        if (!o.quiet)
            std::cerr << "povcompare: " << s << std::endl;
    };
    std::string doftrace = o.doftrace.empty() ? program_dir() + "/doftrace" : o.doftrace;
    if (o.run_libdof && find_executable(doftrace).empty())
        usage_error("libdof's renderer '" + doftrace + "' was not found; build it (make all) or pass --doftrace PATH");
    std::string povray = find_executable(o.povray);
    if (o.run_povray && povray.empty())
        usage_error("POV-Ray ('" + o.povray + "') was not found; install Debian's povray "
                    "(scripts/deps.sh compare), pass --povray PATH, or use --only libdof");
    make_dirs(o.out + "/images");

    std::vector<Row> rows;
    std::vector<std::string> scene_entries;   // DIR/scenes.json, for report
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
            std::vector<std::string> scene_decl = decl;   // as the renders read it: --spp is DOF_Samples
            if (o.spp)
                scene_decl.push_back("DOF_Samples=" + std::to_string(o.spp));
            std::unique_ptr<SceneInfo> s = load_cards(scene, o.width, o.height, scene_decl, incs);
            std::string label = s->name + (var.name.empty() ? "" : "@" + var.name);
            // --spp, else the scene's default (its DOF_Samples; 1 for a pinhole)
            int spp = o.spp ? o.spp : dof_scene_default_spp(s->scene, nullptr);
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
                Row r = card_row(*s, s->targets[i], label, spp);
                if (o.run_libdof)
                    r.libdof = measured_from(ml[i], r.predicted_coc_px, r.predicted_coc_px, rl);
                if (o.run_povray)
                    r.povray = measured_from(mp[i], r.predicted_coc_px, r.povray_expected_coc_px, rp);
                if (!within(o.tol, r.libdof, r.predicted_coc_px, r.predicted_coc_px) ||
                    !within(o.pov_tol, r.povray, r.predicted_coc_px, r.povray_expected_coc_px))
                    all_ok = false;
                rows.push_back(r);
            }
            write_tables(o.out, rows);   // partial tables survive an interruption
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

} // namespace pc
