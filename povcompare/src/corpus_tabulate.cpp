// povcompare corpus, its tables: points.csv, the summaries (summary.csv,
// summary.md) and the plots, from every job's points and summary row
// (corpus.cpp runs the jobs; docs/jobs.md has the result format).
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

using namespace corpus_detail;

namespace {

// A break-even factor (pc::breakeven_factor) for summary.csv: empty where
// unreached, "inf" where it never pays, "<=" before a bound.
std::string breakeven_csv(const Reading &r)
{
    if (r.reach == Reach::unreached)
        return "";
    if (std::isinf(r.v))
        return "inf";
    return (r.reach == Reach::bound ? "<=" : "") + sig(r.v, 4);
}

// ... and for summary.md: the factor and the ray cost it stands for.
std::string breakeven_md(const Reading &r, double ray_s)
{
    if (r.reach == Reach::unreached)
        return "—";
    if (std::isinf(r.v))
        return "never";
    return (r.reach == Reach::bound ? "≤ " : "") + fmt(r.v, r.v < 10 ? 2 : 0) + "× (" +
           sig(r.v * ray_s * 1e6, 2) + " µs)";
}

} // namespace

// points.csv, the summaries, summary.md and the plots, from every job's
// points and summary row.
int corpus_tabulate(const Plan &plan, const std::vector<Json> &results)
{
    const std::string &out = plan.out;
    const Json &st = plan.settings;
    std::vector<std::pair<int, int>> sizes;
    std::vector<int> counts, adaptive_counts, reconstruct_counts, ar_counts, pov_counts;
    Grid grid;
    int threads = 0, repeat = 0, ref_spp = 0, extend = 0;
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
        extend = st.contains("extend") ? jint(st, "extend") : 0;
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
           "wall_s,wall_s_without_startup,cpu_s,rmse,rmse_corrected,ref_noise,on_front,startup_s,render_s,"
           "reconstruct_s\n";
    for (auto &p : points) {
        bool ad = p.renderer == "povray" && p.method == "adaptive";
        csv << p.scene << "," << p.size << "," << p.renderer << "," << p.method << "," << csv_field(p.setting) << ","
            << p.spp << "," << (ad ? std::to_string(p.grid.min) : "") << ","
            << (ad ? std::to_string(p.grid.max) : "") << "," << (ad ? short_num(p.grid.conf) : "") << ","
            << (ad ? short_num(p.grid.var) : "") << "," << fmt(p.rays, 0) << "," << fmt(p.wall, 3) << ","
            << fmt(p.wall_ns, 3) << "," << fmt(p.cpu, 3) << "," << sig(p.rmse) << "," << sig(p.rmse_corr) << ","
            << sig(p.ref_noise) << "," << (p.on_front ? 1 : 0) << "," << fmt(p.startup, 3) << ","
            << fmt(p.render_s, 3) << "," << fmt(p.recon_s, 3) << "\n";
    }
    write_file(out + "/points.csv", csv.str());

    // summary.csv (the first size), summary-WxH.csv (each other), summary.md
    std::ostringstream md;
    // a list of sample counts, each after a space
    auto spaced = [](const std::vector<int> &v) {
        std::string t;
        for (int n : v)
            t += " " + std::to_string(n);
        return t;
    };
    md << "# The speed/accuracy trade on the corpus, front against front\n\n"
       << "Generated by `povcompare corpus`.  Every figure is measured in this run, side by side on one "
          "machine: " << threads << " threads in both renderers; each time the median of " << repeat
       << (repeat == 1 ? " run" : " runs") << " (start-up renders: of " << std::max(3, repeat)
       << "); RMSE of luminance against the scene's reference.\n\n"
       << "- libdof: `--sampler jittered`, uniform at" << spaced(counts) << " spp, `--adaptive` at"
       << spaced(adaptive_counts) << " spp, `--reconstruct` at" << spaced(reconstruct_counts)
       << " spp and `--adaptive --reconstruct --reconstruction-plan` at" << spaced(ar_counts)
       << " spp"
       << (extend > 0 ? "; a libdof method none of whose renders reached uniform's " + std::to_string(kSummarySpp) +
                            "-spp RMSE rendered again at 4× its largest count, up to " + std::to_string(extend) + (extend == 1 ? " time" : " times") +
                            " (`--extend`; `points.csv` lists those renders)"
                      : std::string())
       << ".\n- POV-Ray: `blur_samples N,N` for N =" << spaced(pov_counts);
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
              "reconstruct_time_ratio,adaptive_reconstruct_ray_ratio,adaptive_reconstruct_time_ratio,ray_us,"
              "reconstruct_breakeven,adaptive_reconstruct_breakeven,reconstruct_reach_cap\n";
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
        std::vector<double> ray_ratios, time_ratios, time_ratios_ns, recon_ratios, recon_caps, reach_caps;
        std::ostringstream rc;
        rc << "Reconstruction (`--reconstruct`): uniform's camera rays over reconstruction's at that RMSE; the most "
              "that ratio can be, from the pixels reconstruction keeps as their own mean (a mirror or glass, sharp, "
              "blurred past the border, more than three surfaces: there it is uniform's estimator, so it carries "
              "uniform's error at its spp; `reconstruct_ray_cap`); and those pixels' share of uniform's squared "
              "error at " << kSummarySpp << " spp, the reference's noise taken out (`reconstruct_kept_share`). "
              "\"extended\": the cap lies below uniform's spp list, read on the line through its two lowest "
              "(its slope at least 1: below the list the kept pixels' error rises at least as one over the samples).  "
              "\"Within reach\": the most any reconstruction by the thin-lens rule could reach with those "
              "fallbacks, each pixel drawing on the samples within its blur (the `reach` channel: the image "
              "area its lens integral sees, through the nearest surface where it sees two) and its error "
              "falling as one over them: uniform's squared error at " << kSummarySpp << " spp summed, over the "
              "same divided pixel by pixel by the reach (`reconstruct_reach_cap`).  "
              "And at equal wall time: uniform's at " << kSummarySpp << " spp over reconstruction's at that RMSE "
              "(its own front, start-up included; `reconstruct_time_ratio`).  The last two columns: the same "
              "ratios for reconstruction from adaptive's samples (`--adaptive --reconstruct --reconstruction-plan`: the plan for reconstruction; "
              "`adaptive_reconstruct_ray_ratio` and `adaptive_reconstruct_time_ratio`).  \"Pays once rays cost\": "
              "how many times dearer than doftrace's own (its render's wall time over its camera rays at "
           << kSummarySpp << " spp, `ray_us`) a camera ray must be for reconstruction to reach that RMSE in "
              "less time than uniform: the seconds it spends beside its rays (the reconstruction and the "
              "recording of its samples) over the rays it saves at doftrace's cost a ray "
              "(`reconstruct_breakeven`, `adaptive_reconstruct_breakeven`; \"never\" where it saves no "
              "rays).  A renderer whose camera rays (with all they trace) cost more than that gains time "
              "too.\n\n"
           << "| scene | reconstruct ray ratio | at most | within reach | kept pixels' share of uniform's error | "
              "uniform time / reconstruction time | pays once rays cost | from adaptive's samples: ray ratio | "
              "time ratio | pays once rays cost |\n"
           << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
        std::vector<double> recon_time_ratios, recon_best_time, recon_best_rays, ar_ratios;
        int recon_slower = 0, recon_unreached = 0;
        std::vector<double> recon_own_rays;   // the better ratios of scenes where reconstruction did not fall back
        std::vector<std::string> fell_back_scenes;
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
               << (s.ar_s.reach != Reach::unreached ? sig(s.ar_time_ratio, 4) : "") << ","
               << (std::isfinite(s.ray_s) ? sig(s.ray_s * 1e6, 4) : "") << "," << breakeven_csv(s.recon_breakeven)
               << "," << breakeven_csv(s.ar_breakeven) << ","
               << (std::isfinite(s.reach_cap) ? sig(s.reach_cap, 4) : "") << "\n";
            rc << "| " << s.scene << " | "
               << (s.reconstruct_rays.reach != Reach::unreached ? md_ratio({s.uniform_rays, Reach::exact}, s.reconstruct_rays, s.reconstruct_ratio, 2) : "not reached")
               << " | " << (std::isfinite(s.recon_cap) ? fmt(s.recon_cap, 2) + (s.cap_extended ? " (extended)" : "") : "—")
               << " | " << (std::isfinite(s.reach_cap) ? fmt(s.reach_cap, 2) : "—")
               << " | " << (std::isfinite(s.kept_share) ? fmt(100 * s.kept_share, 1) + " %" : "—") << " | "
               << (s.reconstruct_s.reach != Reach::unreached
                       ? md_ratio({s.uniform_s, Reach::exact}, s.reconstruct_s, s.reconstruct_time_ratio, 2)
                       : "not reached")
               << " | " << breakeven_md(s.recon_breakeven, s.ray_s) << " | "
               << (s.ar_rays.reach != Reach::unreached ? md_ratio({s.uniform_rays, Reach::exact}, s.ar_rays, s.ar_ratio, 2)
                                                       : "not reached")
               << " | "
               << (s.ar_s.reach != Reach::unreached ? md_ratio({s.uniform_s, Reach::exact}, s.ar_s, s.ar_time_ratio, 2)
                                                    : "not reached")
               << " | " << breakeven_md(s.ar_breakeven, s.ray_s) << " |\n";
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
                if (r.first != Reach::unreached) {
                    recon_best_rays.push_back(r.second);
                    // the better way's renders all fell back: its ratio
                    // is uniform's (1) or adaptive's, not reconstruction's
                    bool from_a = r.second == s.reconstruct_ratio && s.reconstruct_rays.reach != Reach::unreached;
                    if (from_a ? s.recon_fell == s.recon_n : s.ar_fell == s.ar_n)
                        fell_back_scenes.push_back(s.scene);
                    else
                        recon_own_rays.push_back(r.second);
                }
                if (s.ar_rays.reach != Reach::unreached)
                    ar_ratios.push_back(s.ar_ratio);
            }
            if (std::isfinite(s.recon_cap))
                recon_caps.push_back(s.recon_cap);
            if (std::isfinite(s.reach_cap))
                reach_caps.push_back(s.reach_cap);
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
            if (s.recon_fell > 0 || s.ar_fell > 0)
                notes << "- " << s.scene << ": reconstruction fell back (the pilot found too little to gain: "
                         "uniform's or adaptive's image) in " << s.recon_fell << " of " << s.recon_n
                      << " renders from uniform's samples and " << s.ar_fell << " of " << s.ar_n
                      << " from adaptive's.\n";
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
           << " scenes; of the cap within reach " << fmt(geometric_mean(reach_caps), 2) << " over "
           << reach_caps.size() << " of " << summaries[si].size()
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
               << (recon_best_rays.size() < summaries[si].size() ? ", not every scene has a ratio" : "") << ")";
            if (!fell_back_scenes.empty()) {
                md << "; on " << fell_back_scenes.size() << " of them (";
                for (size_t k = 0; k < fell_back_scenes.size(); k++)
                    md << (k ? ", " : "") << fell_back_scenes[k];
                md << ") every render of the better way fell back, so its ratio is uniform's or adaptive's; "
                      "over the other "
                   << recon_own_rays.size() << ": "
                   << (recon_own_rays.empty() ? std::string("none") : fmt(geometric_mean(recon_own_rays), 2));
            }
            if (!reach_caps.empty()) {
                double gm_reach = geometric_mean(reach_caps);
                md << "; the samples within each pixel's reach allow at most " << fmt(gm_reach, 2) << " over "
                   << reach_caps.size() << " of " << summaries[si].size() << " scenes ("
                   << (gm_reach < 16 ? "below the goal: no reconstruction by the thin-lens rule with these fallbacks "
                                       "reaches it on these scenes"
                                     : "the goal lies within it")
                   << ")";
            }
            md << "\n"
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
            // one panel's plot command, none for a panel with nothing in it
            auto plot = [&script](const std::vector<std::string> &lines) {
                if (lines.empty())
                    return;
                script << "plot ";
                for (size_t i = 0; i < lines.size(); i++)
                    script << (i ? ", " : "") << lines[i];
                script << "\n";
            };
            plot(wall_plots);
            script << "set xlabel 'camera rays (POV-Ray: from its statistics)'\n";
            plot(ray_plots);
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
