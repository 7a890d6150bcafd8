#include "scenes_json.hpp"

#include "json_read.hpp"
#include "table.hpp"

#include "dof.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pc {

std::string scene_json(const SceneInfo &s, const std::string &label, int spp, double povray_factor)
{
    const dof_lens &L = s.camera.lens;
    const bool pinhole = dof_is_pinhole(&L) != 0;
    const double focus = s.camera.focus;
    double dmin = INFINITY, dmax = 0;
    for (auto &t : s.targets) {
        dmin = std::min(dmin, t.depth_m);
        dmax = std::max(dmax, t.depth_m);
    }
    if (!(dmax > 0))   // no card: around the focus, or 1 m
        dmin = dmax = std::isfinite(focus) ? focus : 1.0;
    double lo = 0.5 * dmin, hi = 2 * dmax;
    if (std::isfinite(focus)) {
        lo = std::min(lo, 0.8 * focus);
        hi = std::max(hi, 1.25 * focus);
    }
    std::vector<double> depths;
    const int n = 200;
    for (int i = 0; i < n; i++)
        depths.push_back(lo * std::pow(hi / lo, i / double(n - 1)));
    if (std::isfinite(focus))
        depths.push_back(focus);   // the curve reaches zero at the focus
    std::sort(depths.begin(), depths.end());

    const char *aperture = L.aperture == DOF_APERTURE_SQUARE    ? "square"
                           : L.aperture == DOF_APERTURE_POLYGON ? "polygon"
                                                                : "disk";
    std::ostringstream o;
    o << "{\"label\": " << json_string(label) << ", \"scene\": " << json_string(s.name)
      << ", \"path\": " << json_string(s.path) << ",\n   \"focal_length_m\": " << json_number(L.focal_length)
      << ", \"f_number\": " << json_number(pinhole ? 0 : L.f_number)
      << ", \"focus_m\": " << json_number(focus) << ", \"film_width_m\": " << json_number(L.film_width)
      << ", \"film_height_m\": " << json_number(L.film_height) << ", \"aperture\": \"" << aperture
      << "\", \"blades\": " << L.blades << ", \"rotation_rad\": " << json_number(L.rotation)
      << ", \"fov_model\": \"" << (L.fov_model == DOF_FOV_BREATHING ? "breathing" : "fixed")
      << "\", \"fit\": \"" << (L.fit == DOF_FIT_HORIZONTAL ? "horizontal" : "vertical")
      << "\", \"width\": " << s.width << ", \"height\": " << s.height << ", \"spp\": " << spp
      << ", \"povray_expected_factor\": " << json_number(povray_factor) << ",\n   \"cards\": [";
    for (size_t i = 0; i < s.targets.size(); i++)
        o << (i ? ", " : "") << "{\"target\": " << json_string(s.targets[i].name)
          << ", \"depth_m\": " << json_number(s.targets[i].depth_m)
          << ", \"predicted_coc_px\": " << json_number(s.targets[i].predicted_coc_px) << "}";
    o << "],\n   \"curve\": [";
    for (size_t i = 0; i < depths.size(); i++)
        o << (i ? ", " : "") << "[" << json_number(depths[i]) << ", "
          << json_number(dof_coc_px(&L, depths[i], s.width, s.height)) << "]";
    o << "]}";
    return o.str();
}

std::string scenes_json(const std::vector<std::string> &entries)
{
    std::string t = "{\"scenes\": [\n";
    for (size_t i = 0; i < entries.size(); i++)
        t += "  " + entries[i] + (i + 1 < entries.size() ? ",\n" : "\n");
    return t + "]}\n";
}

std::map<std::string, SceneMeta> read_scenes_json(const std::string &path)
{
    Json root = parse_json(path);
    const Json *list = root.is_object() && root.contains("scenes") ? &root["scenes"] : nullptr;
    if (!list || !list->is_array())
        throw std::runtime_error(path + ": expected {\"scenes\": [...]}");
    std::map<std::string, SceneMeta> m;
    for (auto &e : *list) {
        if (!e.is_object())
            throw std::runtime_error(path + ": a scene entry is not a JSON object");
        SceneMeta s;
        s.label = json_text(e, "label");
        s.focal_length = json_double(e, "focal_length_m", NAN);
        s.f_number = json_double(e, "f_number", 0);
        s.focus = json_double(e, "focus_m", INFINITY);
        s.film_w = json_double(e, "film_width_m", NAN);
        s.film_h = json_double(e, "film_height_m", NAN);
        s.aperture = json_text(e, "aperture");
        s.blades = (int)json_double(e, "blades", 0);
        s.fov_model = json_text(e, "fov_model");
        s.fit = json_text(e, "fit");
        s.width = (int)json_double(e, "width", 0);
        s.height = (int)json_double(e, "height", 0);
        s.spp = (int)json_double(e, "spp", 0);
        s.povray_factor = json_double(e, "povray_expected_factor", 1);
        if (!std::isfinite(s.povray_factor))
            s.povray_factor = 1;
        auto c = e.find("curve");
        if (c != e.end() && c->is_array())
            for (auto &p : *c)
                if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number() &&
                    p[0].get<double>() > 0 && std::isfinite(p[1].get<double>()))
                    s.curve.emplace_back(p[0].get<double>(), p[1].get<double>());
        if (s.label.empty())
            throw std::runtime_error(path + ": a scene entry has no label");
        if (s.curve.size() < 2)
            throw std::runtime_error(path + ": " + s.label + " has no predicted curve");
        m[s.label] = s;
    }
    return m;
}

} // namespace pc
