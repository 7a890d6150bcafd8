// povcompare measure: measure every card of a scene in an image rendered by
// any renderer from the scene's camera, against the predicted CoC.
#include "card_rows.hpp"
#include "commands.hpp"

#include <cmath>
#include <iostream>

namespace pc {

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
    std::unique_ptr<SceneInfo> s = load_cards(scene, w, h, o.declares, include_dirs_for(o, scene));
    std::vector<CardMeasurement> m = measure_image(*s, image, filter);
    std::vector<Row> rows;
    bool ok = true;
    for (size_t i = 0; i < s->targets.size(); i++) {
        Row r = card_row(*s, s->targets[i], s->name, dof_scene_declared_camera(s->scene)->samples);
        r.libdof = measured_from(m[i], r.predicted_coc_px, r.predicted_coc_px, RunResult());
        r.libdof.seconds = NAN;   // not rendered here: no time to report
        r.libdof.cpu_seconds = NAN;
        if (!m[i].ok || !within(o.tol, r.libdof, r.predicted_coc_px, r.predicted_coc_px))
            ok = false;
        rows.push_back(r);
    }
    if (!o.out.empty()) {
        make_dirs(o.out);
        write_tables(o.out, rows);
    }
    std::cout << "| target | depth (m) | predicted CoC (px) | measured (px) | error | ± se | z |\n"
              << "|---|---:|---:|---:|---:|---:|---:|\n";
    for (auto &r : rows)
        std::cout << "| " << r.target << " | " << fmt(r.depth_m, 4) << " | "
                  << fmt(r.predicted_coc_px, 3) << " | "
                  << (r.libdof.ok ? fmt(r.libdof.coc_px, 3) : "fit failed: " + r.libdof.note) << " | "
                  << (r.libdof.ok ? fmt(r.libdof.err_px, 3) : "") << " | "
                  << (r.libdof.ok ? fmt(r.libdof.se_px, 3) : "") << " | "
                  << (r.libdof.ok ? fmt(r.libdof.z, 2) : "") << " |\n";
    return ok ? 0 : 1;
}

} // namespace pc
