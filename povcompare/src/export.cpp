// povcompare export: a scene for another renderer (export.hpp).
#include "args.hpp"
#include "commands.hpp"
#include "export.hpp"
#include "share_dir.hpp"
#include "table.hpp"

#include <iostream>

namespace pc {

int cmd_export(int argc, char **argv)
{
    Args a(argc, argv);
    std::string scene, out, format;
    int w = 640, h = 480, spp = 0;
    std::vector<std::string> declares, incs;
    while (a.next()) {
        if (a.is("--format"))
            format = a.choice({"json", "mitsuba", "pbrt", "cycles"});
        else if (a.is("-o") || a.is("--out"))
            out = a.text("an output file");
        else if (a.is("--size"))
            a.size(w, h);
        else if (a.is("--spp"))
            spp = a.integer(1, DOF_MAX_SAMPLES);
        else if (a.is("--declare"))
            declares.push_back(a.declare());
        else if (a.is("-L"))
            incs.push_back(a.text("a directory"));
        else if (a.is_option())
            a.unknown();
        else if (scene.empty())
            scene = a.arg();
        else
            usage_error("export takes one scene, got '" + scene + "' and '" + a.arg() + "'");
    }
    if (scene.empty())
        usage_error("export needs SCENE.pov");
    if (format.empty())
        usage_error("export needs --format json, mitsuba, pbrt or cycles");
    if (out.empty())
        usage_error("export needs -o FILE");
    std::unique_ptr<SceneInfo> s;
    try {
        s = load_scene(scene, w, h, declares, incs);
    } catch (const std::exception &e) {
        std::cerr << "povcompare: " << e.what() << std::endl;
        return 2;
    }
    ExportScene e = export_scene(*s);
    if (spp > 0)
        e.camera.samples = spp;
    // The image each renderer writes: the export's name with .exr.
    std::string base = out.substr(out.find_last_of('/') == std::string::npos ? 0 : out.find_last_of('/') + 1);
    std::string image = (base.find('.') == std::string::npos ? base : base.substr(0, base.rfind('.'))) + ".exr";
    std::string text;
    try {
        text = format == "json"      ? export_json(e)
               : format == "pbrt"    ? export_pbrt(e, image)
               : format == "mitsuba" ? export_mitsuba(e, image)
                                     : export_cycles(e, image);
    } catch (const std::exception &x) {
        std::cerr << "povcompare: " << scene << ": " << x.what() << std::endl;
        return 2;
    }
    write_file(out, text);
    size_t cards = 0;
    for (auto &o : e.objects)
        cards += o.is_card;
    std::cout << out << ": " << format << ", " << e.objects.size() << " objects (" << cards << " cards), "
              << w << "x" << h << ", " << e.camera.samples << " spp\n";
    return 0;
}

} // namespace pc
