// povcompare compare: render each scene (and each variant its header lists)
// in libdof and POV-Ray, measure every card in both images, and write the
// table (table.csv, table.md, table.json) and scenes.json for report.  One
// job a scene variant: its libdof and POV-Ray renders run on one host, so
// the report's time ratio compares renders of one machine.
#include "card_rows.hpp"
#include "commands.hpp"
#include "jobs.hpp"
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

Json measured_json(const Measured &m)
{
    return {{"present", m.present}, {"ok", m.ok},           {"coc_px", jval(m.coc_px)},
            {"err_px", jval(m.err_px)}, {"se_px", jval(m.se_px)}, {"coc_sq_se_px2", jval(m.coc_sq_se_px2)},
            {"z", jval(m.z)},           {"seconds", jval(m.seconds)}, {"cpu_seconds", jval(m.cpu_seconds)},
            {"note", m.note}};
}

Measured measured_of(const Json &j)
{
    Measured m;
    m.present = jbool(j, "present");
    m.ok = jbool(j, "ok");
    m.coc_px = jnum(j, "coc_px");
    m.err_px = jnum(j, "err_px");
    m.se_px = jnum(j, "se_px");
    m.coc_sq_se_px2 = jnum(j, "coc_sq_se_px2");
    m.z = jnum(j, "z");
    m.seconds = jnum(j, "seconds");
    m.cpu_seconds = jnum(j, "cpu_seconds");
    m.note = jstr(j, "note");
    return m;
}

Json row_json(const Row &r)
{
    return {{"scene", r.scene},
            {"target", r.target},
            {"depth_m", jval(r.depth_m)},
            {"side", r.side},
            {"aperture", r.aperture},
            {"f_number", jval(r.f_number)},
            {"focus_m", jval(r.focus_m)},
            {"predicted_coc_px", jval(r.predicted_coc_px)},
            {"povray_expected_coc_px", jval(r.povray_expected_coc_px)},
            {"spp", r.spp},
            {"width", r.width},
            {"height", r.height},
            {"libdof", measured_json(r.libdof)},
            {"povray", measured_json(r.povray)}};
}

Row row_of(const Json &j)
{
    Row r;
    r.scene = jstr(j, "scene");
    r.target = jstr(j, "target");
    r.depth_m = jnum(j, "depth_m");
    r.side = jint(j, "side");
    r.aperture = jstr(j, "aperture");
    r.f_number = jnum(j, "f_number");
    r.focus_m = jnum(j, "focus_m");
    r.predicted_coc_px = jnum(j, "predicted_coc_px");
    r.povray_expected_coc_px = jnum(j, "povray_expected_coc_px");
    r.spp = jint(j, "spp");
    r.width = jint(j, "width");
    r.height = jint(j, "height");
    r.libdof = measured_of(jobj(j, "libdof"));
    r.povray = measured_of(jobj(j, "povray"));
    return r;
}

std::string base_name(const std::string &scene)
{
    std::string n = scene.substr(scene.find_last_of('/') + 1);
    if (n.size() > 4 && n.compare(n.size() - 4, 4, ".pov") == 0)
        n.resize(n.size() - 4);
    return n;
}

struct CompareTools {
    std::string doftrace, povray;
};

// One job: a scene's variant rendered in both renderers and measured; its
// rows, its scenes.json entry and whether every row is within tolerance.
Json compare_job(const CardOptions &o, const CompareTools &t, const std::string &scene, const Variant &var)
{
    auto progress = [&](const std::string &s) {
        if (!o.quiet)
            std::cerr << "povcompare: " << s << std::endl;
    };
    make_dirs(o.out + "/images");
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
    // renders with one renderer and measures its image
    auto render = [&](bool pov, RunResult &r, std::vector<CardMeasurement> &m) {
        rs.out_exr = o.out + "/images/" + label + (pov ? "-povray.exr" : "-libdof.exr");
        progress(label + ": rendering in " + (pov ? "POV-Ray" : "libdof") + " (" + std::to_string(spp) + " spp)");
        r = pov ? render_povray(t.povray, rs) : render_libdof(t.doftrace, rs);
        if (r.status != 0)
            throw JobFailed(std::string(pov ? "POV-Ray" : "doftrace") + " failed on " + label + ":\n" + r.log);
        m = measure_image(*s, rs.out_exr, PixelFilter::box());
    };
    if (o.run_libdof)
        render(false, rl, ml);
    if (o.run_povray)
        render(true, rp, mp);
    bool all_ok = true;
    Json rows = Json::array();
    for (size_t i = 0; i < s->targets.size(); i++) {
        Row r = card_row(*s, s->targets[i], label, spp);
        if (o.run_libdof)
            r.libdof = measured_from(ml[i], r.predicted_coc_px, r.predicted_coc_px, rl);
        if (o.run_povray)
            r.povray = measured_from(mp[i], r.predicted_coc_px, r.povray_expected_coc_px, rp);
        if (!within(o.tol, r.libdof, r.predicted_coc_px, r.predicted_coc_px) ||
            !within(o.pov_tol, r.povray, r.predicted_coc_px, r.povray_expected_coc_px))
            all_ok = false;
        rows.push_back(row_json(r));
    }
    // scenes.json's entry as its writer formats it, so the merged file is
    // the one a single run writes
    return {{"rows", rows},
            {"scene_entry", scene_json(*s, label, spp, povray_ratio(s->camera.lens, spp))},
            {"within_tolerance", all_ok}};
}

} // namespace

int cmd_compare(int argc, char **argv)
{
    JobOptions jo = take_job_options(argc, argv);
    CardOptions o = read_card_options(argc, argv);
    if (o.scenes.empty())
        usage_error("compare needs at least one scene");
    if (o.out.empty())
        usage_error("compare needs --out DIR");
    CompareTools t;
    t.doftrace = o.doftrace.empty() ? program_dir() + "/doftrace" : o.doftrace;
    if (o.run_libdof && find_executable(t.doftrace).empty())
        usage_error("libdof's renderer '" + t.doftrace + "' was not found; build it (make all) or pass --doftrace PATH");
    t.povray = find_executable(o.povray);
    if (o.run_povray && t.povray.empty())
        usage_error("POV-Ray ('" + o.povray + "') was not found; install Debian's povray "
                    "(scripts/deps.sh compare), pass --povray PATH, or use --only libdof");

    // the plan: one job a scene and variant
    Plan plan;
    plan.command = "compare";
    plan.out = o.out;
    auto tol = [](const Tolerance &x) { return x.set ? Json{x.a, x.b} : Json(nullptr); };
    plan.settings = {{"size", {o.width, o.height}},
                     {"spp", o.spp},
                     {"threads", o.threads},
                     {"declares", o.declares},
                     {"include_dirs", o.include_dirs},
                     {"variants", o.variants},
                     {"only_variants", o.only_variants},
                     {"libdof", o.run_libdof},
                     {"povray", o.run_povray},
                     {"libdof_args", o.libdof_args},
                     {"tolerance", tol(o.tol)},
                     {"povray_tolerance", tol(o.pov_tol)}};
    std::vector<std::pair<std::string, Variant>> what;
    for (auto &scene : o.scenes) {
        std::vector<Variant> vars;
        if (o.variants)
            vars = read_variants(scene);
        if (vars.empty())
            vars.push_back({"", {}});
        for (auto &var : vars) {
            if (!o.only_variants.empty() && var.name != "" &&
                std::find(o.only_variants.begin(), o.only_variants.end(), var.name) == o.only_variants.end())
                continue;
            std::string name = base_name(scene) + (var.name.empty() ? "" : "@" + var.name);
            plan.jobs.push_back({job_id(plan.jobs.size(), name),
                                 {{"scene", scene}, {"variant", var.name}, {"declares", var.declares}}});
            what.push_back({scene, var});
        }
    }
    auto tools = [&] { return tool_versions(o.run_libdof ? t.doftrace : "", o.run_povray ? t.povray : ""); };
    return run_plan(plan, jo, argc, argv, tools, [&](const JobSpec &job) {
        size_t k = 0;
        while (plan.jobs[k].id != job.id)
            k++;
        return compare_job(o, t, what[k].first, what[k].second);
    });
}

// table.csv, table.md, table.json and scenes.json from every job's rows, the
// table on stdout; exit 1 when a row is off tolerance.
int compare_tabulate(const Plan &plan, const std::vector<Json> &results)
{
    std::vector<Row> rows;
    std::vector<std::string> scene_entries;
    bool all_ok = true;
    for (size_t i = 0; i < results.size(); i++)
        try {
            for (auto &r : jarr(results[i], "rows"))
                rows.push_back(row_of(r));
            scene_entries.push_back(jstr(results[i], "scene_entry"));
            all_ok = jbool(results[i], "within_tolerance") && all_ok;
        } catch (const std::exception &e) {
            throw std::runtime_error(plan.out + "/jobs/" + plan.jobs[i].id + ".json: result: " + e.what());
        }
    make_dirs(plan.out);
    write_tables(plan.out, rows);
    write_file(plan.out + "/scenes.json", scenes_json(scene_entries));
    std::cout << to_markdown(rows);
    if (!all_ok)
        std::cerr << "povcompare: some targets are off tolerance (see table)" << std::endl;
    return all_ok ? 0 : 1;
}

} // namespace pc
