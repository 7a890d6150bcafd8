// The neutral JSON export (docs/export.md): what libdof's reader made of a
// scene, the camera built for one image size, and the cards measure finds.
#include "export.hpp"

#include "json_read.hpp"
#include "table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pc {

namespace {

using OJson = nlohmann::ordered_json;

Vec3 v3(dof_vec3 v) { return {v.x, v.y, v.z}; }
Vec3 v3(dof_rgb c) { return {c.r, c.g, c.b}; }

Vec3 apply(const dof_object &o, Vec3 p)
{
    if (!o.transformed)
        return p;
    const double (*m)[4] = o.to_world.m;
    Vec3 w;
    for (int i = 0; i < 3; i++)
        w[i] = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    return w;
}

double dot(const Vec3 &a, const Vec3 &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 sub(const Vec3 &a, const Vec3 &b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

Vec3 cross(const Vec3 &a, const Vec3 &b)
{
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

const char *aperture_name(const dof_lens &l)
{
    if (dof_is_pinhole(&l))
        return "pinhole";
    return l.aperture == DOF_APERTURE_SQUARE ? "square" : l.aperture == DOF_APERTURE_POLYGON ? "polygon" : "disk";
}

// The card's front face: the four box corners at the smallest axial depth,
// in the order scene_info gives the projected corners (increasing angle
// about their centroid in image coordinates, y down).
void card_face(const SceneInfo &s, const Target &t, const dof_object &o, ExportCard &c)
{
    const dof_camera &cam = s.camera;
    const Vec3 eye = v3(cam.eye), fwd = v3(cam.forward);
    std::vector<Vec3> all;
    for (int b = 0; b < 8; b++)
        all.push_back(apply(o, {b & 1 ? o.q.x : o.p.x, b & 2 ? o.q.y : o.p.y, b & 4 ? o.q.z : o.p.z}));
    double zmin = INFINITY, zmax = -INFINITY;
    for (auto &p : all) {
        zmin = std::min(zmin, dot(sub(p, eye), fwd));
        zmax = std::max(zmax, dot(sub(p, eye), fwd));
    }
    std::vector<std::pair<Vec3, std::array<double, 2>>> front;
    for (auto &p : all)
        if (dot(sub(p, eye), fwd) - zmin <= 1e-6 * (zmax - zmin) + 1e-12 * zmin) {
            double px = 0, py = 0;
            if (!dof_camera_project(&cam, {p[0], p[1], p[2]}, &px, &py, nullptr))
                throw std::runtime_error(s.path + ": " + t.name + " cannot be projected");
            front.push_back({p, {px, py}});
        }
    if (front.size() != 4)
        throw std::runtime_error(s.path + ": " + t.name + ": no four-cornered front face");
    double cx = 0, cy = 0;
    for (auto &f : front) {
        cx += f.second[0] / 4;
        cy += f.second[1] / 4;
    }
    std::sort(front.begin(), front.end(), [&](const auto &a, const auto &b) {
        return std::atan2(a.second[1] - cy, a.second[0] - cx) < std::atan2(b.second[1] - cy, b.second[0] - cx);
    });
    for (int j = 0; j < 4; j++) {
        c.corners[j] = front[j].first;
        c.corners_px[j] = front[j].second;
    }
}

OJson jv(const Vec3 &v) { return OJson::array({v[0], v[1], v[2]}); }

// A number that may be infinite: JSON has no infinity, so null stands for it.
OJson jinf(double v) { return std::isinf(v) ? OJson(nullptr) : OJson(v); }

[[noreturn]] void bad(const std::string &name, const std::string &field, const std::string &what)
{
    throw std::runtime_error(name + ": " + field + ": " + what);
}

const Json &at(const Json &o, const char *k, const std::string &name, const std::string &where)
{
    if (!o.is_object() || !o.contains(k))
        bad(name, where + k, "missing");
    return o[k];
}

double num(const Json &o, const char *k, const std::string &name, const std::string &where)
{
    const Json &v = at(o, k, name, where);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
        bad(name, where + k, "expected a finite number");
    return v.get<double>();
}

double num_or_inf(const Json &o, const char *k, const std::string &name, const std::string &where)
{
    const Json &v = at(o, k, name, where);
    return v.is_null() ? INFINITY : num(o, k, name, where);
}

int integer(const Json &o, const char *k, const std::string &name, const std::string &where)
{
    const Json &v = at(o, k, name, where);
    if (!v.is_number_integer())
        bad(name, where + k, "expected an integer");
    return v.get<int>();
}

std::string text(const Json &o, const char *k, const std::string &name, const std::string &where)
{
    const Json &v = at(o, k, name, where);
    if (!v.is_string())
        bad(name, where + k, "expected a string");
    return v.get<std::string>();
}

Vec3 vec(const Json &o, const char *k, const std::string &name, const std::string &where)
{
    const Json &v = at(o, k, name, where);
    if (!v.is_array() || v.size() != 3)
        bad(name, where + k, "expected [x, y, z]");
    Vec3 r;
    for (int i = 0; i < 3; i++) {
        if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
            bad(name, where + k, "expected three finite numbers");
        r[i] = v[i].get<double>();
    }
    return r;
}

} // namespace

ExportScene export_scene(const SceneInfo &s)
{
    ExportScene e;
    e.source = s.path;
    const dof_camera &cam = s.camera;
    const dof_scene_camera *dc = dof_scene_declared_camera(s.scene);
    ExportCamera &c = e.camera;
    if (dc && dc->present) {
        c.eye = v3(dc->eye);
        c.look_at = v3(dc->look_at);
        c.sky = v3(dc->up);
        c.samples = dc->samples;
    } else {
        c.eye = v3(cam.eye);
        c.look_at = {cam.eye.x + cam.forward.x, cam.eye.y + cam.forward.y, cam.eye.z + cam.forward.z};
        c.sky = v3(cam.up);
    }
    c.right = v3(cam.right);
    c.up = v3(cam.up);
    c.forward = v3(cam.forward);
    c.right_handed = dot(cross(c.forward, c.up), c.right) > 0;
    const dof_lens &l = cam.lens;
    c.focal_length_m = l.focal_length;
    c.film_width_m = l.film_width;
    c.film_height_m = l.film_height;
    c.fit = l.fit == DOF_FIT_HORIZONTAL ? "horizontal" : "vertical";
    c.fov_model = l.fov_model == DOF_FOV_BREATHING ? "breathing" : "fixed";
    c.film_distance_m = dof_film_distance(&l);
    c.tan_half_width = cam.tan_half_w;
    c.tan_half_height = cam.tan_half_h;
    c.aperture = aperture_name(l);
    c.f_number = dof_is_pinhole(&l) ? 0 : l.f_number;
    c.aperture_diameter_m = dof_aperture_diameter(&l);
    c.blades = l.aperture == DOF_APERTURE_POLYGON ? l.blades : 0;
    c.rotation_deg = l.rotation * 180 / M_PI;
    c.focus_distance_m = cam.focus;
    c.width = s.width;
    c.height = s.height;

    e.background = v3(dof_scene_background(s.scene));
    e.ambient_light = v3(dof_scene_ambient_light(s.scene));
    e.max_trace_level = dof_scene_max_trace_level(s.scene);
    for (size_t i = 0; i < dof_scene_light_count(s.scene); i++) {
        const dof_light &L = *dof_scene_light(s.scene, i);
        e.lights.push_back({v3(L.position), v3(L.color)});
    }
    for (size_t i = 0; i < dof_scene_object_count(s.scene); i++) {
        const dof_object &o = *dof_scene_object(s.scene, i);
        ExportObject x;
        x.kind = o.kind == DOF_SPHERE ? "sphere" : o.kind == DOF_BOX ? "box" : "plane";
        x.p = v3(o.p);
        x.q = o.kind == DOF_BOX ? v3(o.q) : Vec3{0, 0, 0};
        x.r = o.kind == DOF_BOX ? 0 : o.r;
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 4; b++)
                x.to_world[a][b] = o.transformed ? o.to_world.m[a][b] : (a == b ? 1 : 0);
        x.pigment = v3(o.pigment);
        x.filter = o.filter;
        x.transmit = o.transmit;
        x.ior = o.ior;
        x.finish = {v3(o.finish.ambient), v3(o.finish.emission), v3(o.finish.reflection), o.finish.diffuse};
        x.line = o.line;
        for (auto &t : s.targets)
            if (t.object == i) {
                x.is_card = true;
                x.card.name = t.name;
                x.card.depth_m = t.depth_m;
                x.card.predicted_coc_px = t.predicted_coc_px;
                // POV-Ray's colour of an unlit surface: pigment x (emission
                // + ambient x ambient_light), the plateau measure reads.
                for (int k = 0; k < 3; k++)
                    x.card.radiance[k] = x.pigment[k] * (x.finish.emission[k] + x.finish.ambient[k] * e.ambient_light[k]);
                card_face(s, t, o, x.card);
            }
        e.objects.push_back(x);
    }
    return e;
}

std::string export_json(const ExportScene &e)
{
    const ExportCamera &c = e.camera;
    OJson j;
    j["format"] = "libdof-export";
    j["version"] = 1;
    j["source"] = e.source;
    j["units"] = "m";
    j["coordinates"] = "left-handed (POV-Ray's): see camera.right_handed";
    OJson cam;
    cam["eye"] = jv(c.eye);
    cam["look_at"] = jv(c.look_at);
    cam["sky"] = jv(c.sky);
    cam["right"] = jv(c.right);
    cam["up"] = jv(c.up);
    cam["forward"] = jv(c.forward);
    cam["right_handed"] = c.right_handed;
    cam["focal_length_m"] = c.focal_length_m;
    cam["film_width_m"] = c.film_width_m;
    cam["film_height_m"] = c.film_height_m;
    cam["fit"] = c.fit;
    cam["fov_model"] = c.fov_model;
    cam["film_distance_m"] = c.film_distance_m;
    cam["tan_half_width"] = c.tan_half_width;
    cam["tan_half_height"] = c.tan_half_height;
    cam["hfov_deg"] = 2 * std::atan(c.tan_half_width) * 180 / M_PI;
    cam["vfov_deg"] = 2 * std::atan(c.tan_half_height) * 180 / M_PI;
    cam["aperture"] = c.aperture;
    cam["f_number"] = c.f_number;
    cam["aperture_diameter_m"] = c.aperture_diameter_m;
    cam["aperture_radius_m"] = c.aperture_diameter_m / 2;
    cam["blades"] = c.blades;
    cam["rotation_deg"] = c.rotation_deg;
    cam["rotation_convention"] = "a blade tip (square: a corner at 45 deg) from image-right toward image-up";
    cam["focus_distance_m"] = jinf(c.focus_distance_m);
    cam["focus"] = "axial: the plane perpendicular to forward at focus_distance_m from the eye";
    cam["width"] = c.width;
    cam["height"] = c.height;
    cam["image_origin"] = "top-left, x right, y down";
    cam["samples"] = c.samples;
    j["camera"] = cam;
    j["background"] = jv(e.background);
    j["ambient_light"] = jv(e.ambient_light);
    j["max_trace_level"] = e.max_trace_level;
    OJson lights = OJson::array();
    for (auto &L : e.lights)
        lights.push_back({{"position", jv(L.position)}, {"color", jv(L.color)}});
    j["lights"] = lights;
    OJson objs = OJson::array();
    for (auto &x : e.objects) {
        OJson o;
        o["kind"] = x.kind;
        if (x.kind == "sphere") {
            o["center"] = jv(x.p);
            o["radius"] = x.r;
        } else if (x.kind == "box") {
            o["min"] = jv(x.p);
            o["max"] = jv(x.q);
        } else {
            o["normal"] = jv(x.p);
            o["offset"] = x.r;
        }
        OJson m = OJson::array();
        for (auto &row : x.to_world)
            m.push_back(OJson::array({row[0], row[1], row[2], row[3]}));
        o["to_world"] = m;
        o["pigment"] = jv(x.pigment);
        o["filter"] = x.filter;
        o["transmit"] = x.transmit;
        o["ior"] = x.ior;
        o["finish"] = {{"ambient", jv(x.finish.ambient)},
                       {"emission", jv(x.finish.emission)},
                       {"diffuse", x.finish.diffuse},
                       {"reflection", jv(x.finish.reflection)}};
        o["line"] = x.line;
        if (x.is_card) {
            OJson cd;
            cd["name"] = x.card.name;
            OJson cs = OJson::array(), cp = OJson::array();
            for (int k = 0; k < 4; k++) {
                cs.push_back(jv(x.card.corners[k]));
                cp.push_back(OJson::array({x.card.corners_px[k][0], x.card.corners_px[k][1]}));
            }
            cd["corners"] = cs;
            cd["corners_px"] = cp;
            cd["radiance"] = jv(x.card.radiance);
            cd["depth_m"] = x.card.depth_m;
            cd["predicted_coc_px"] = x.card.predicted_coc_px;
            o["card"] = cd;
        } else {
            o["card"] = nullptr;
        }
        objs.push_back(o);
    }
    j["objects"] = objs;
    return j.dump(1) + "\n";
}

ExportScene parse_export_json(const std::string &t, const std::string &name)
{
    Json j;
    try {
        j = Json::parse(t);
    } catch (const Json::parse_error &err) {
        throw std::runtime_error(name + ": invalid JSON at byte " + std::to_string(err.byte));
    }
    if (!j.is_object() || json_text(j, "format") != "libdof-export")
        bad(name, "format", "not \"libdof-export\"");
    if (integer(j, "version", name, "") != 1)
        bad(name, "version", "only version 1 is known");
    ExportScene e;
    e.source = text(j, "source", name, "");
    const Json &cj = at(j, "camera", name, "");
    const std::string w = "camera.";
    ExportCamera &c = e.camera;
    c.eye = vec(cj, "eye", name, w);
    c.look_at = vec(cj, "look_at", name, w);
    c.sky = vec(cj, "sky", name, w);
    c.right = vec(cj, "right", name, w);
    c.up = vec(cj, "up", name, w);
    c.forward = vec(cj, "forward", name, w);
    const Json &rh = at(cj, "right_handed", name, w);
    if (!rh.is_boolean())
        bad(name, w + "right_handed", "expected true or false");
    c.right_handed = rh.get<bool>();
    c.focal_length_m = num(cj, "focal_length_m", name, w);
    c.film_width_m = num(cj, "film_width_m", name, w);
    c.film_height_m = num(cj, "film_height_m", name, w);
    c.fit = text(cj, "fit", name, w);
    if (c.fit != "vertical" && c.fit != "horizontal")
        bad(name, w + "fit", "expected \"vertical\" or \"horizontal\"");
    c.fov_model = text(cj, "fov_model", name, w);
    if (c.fov_model != "fixed" && c.fov_model != "breathing")
        bad(name, w + "fov_model", "expected \"fixed\" or \"breathing\"");
    c.film_distance_m = num(cj, "film_distance_m", name, w);
    c.tan_half_width = num(cj, "tan_half_width", name, w);
    c.tan_half_height = num(cj, "tan_half_height", name, w);
    c.aperture = text(cj, "aperture", name, w);
    if (c.aperture != "pinhole" && c.aperture != "disk" && c.aperture != "square" && c.aperture != "polygon")
        bad(name, w + "aperture", "expected \"pinhole\", \"disk\", \"square\" or \"polygon\"");
    c.f_number = num(cj, "f_number", name, w);
    c.aperture_diameter_m = num(cj, "aperture_diameter_m", name, w);
    c.blades = integer(cj, "blades", name, w);
    c.rotation_deg = num(cj, "rotation_deg", name, w);
    c.focus_distance_m = num_or_inf(cj, "focus_distance_m", name, w);
    c.width = integer(cj, "width", name, w);
    c.height = integer(cj, "height", name, w);
    if (c.width < 1 || c.height < 1 || c.width > DOF_MAX_IMAGE_SIDE || c.height > DOF_MAX_IMAGE_SIDE)
        bad(name, w + "width/height", "outside 1.." + std::to_string(DOF_MAX_IMAGE_SIDE));
    c.samples = integer(cj, "samples", name, w);
    e.background = vec(j, "background", name, "");
    e.ambient_light = vec(j, "ambient_light", name, "");
    e.max_trace_level = integer(j, "max_trace_level", name, "");
    const Json &lj = at(j, "lights", name, "");
    if (!lj.is_array())
        bad(name, "lights", "expected an array");
    for (size_t i = 0; i < lj.size(); i++) {
        std::string lw = "lights[" + std::to_string(i) + "].";
        e.lights.push_back({vec(lj[i], "position", name, lw), vec(lj[i], "color", name, lw)});
    }
    const Json &oj = at(j, "objects", name, "");
    if (!oj.is_array())
        bad(name, "objects", "expected an array");
    for (size_t i = 0; i < oj.size(); i++) {
        const Json &o = oj[i];
        std::string ow = "objects[" + std::to_string(i) + "].";
        ExportObject x;
        x.kind = text(o, "kind", name, ow);
        if (x.kind == "sphere") {
            x.p = vec(o, "center", name, ow);
            x.r = num(o, "radius", name, ow);
        } else if (x.kind == "box") {
            x.p = vec(o, "min", name, ow);
            x.q = vec(o, "max", name, ow);
        } else if (x.kind == "plane") {
            x.p = vec(o, "normal", name, ow);
            x.r = num(o, "offset", name, ow);
        } else {
            bad(name, ow + "kind", "expected \"sphere\", \"box\" or \"plane\"");
        }
        const Json &m = at(o, "to_world", name, ow);
        if (!m.is_array() || m.size() != 3)
            bad(name, ow + "to_world", "expected three rows of four numbers");
        for (int a = 0; a < 3; a++) {
            if (!m[a].is_array() || m[a].size() != 4)
                bad(name, ow + "to_world", "expected three rows of four numbers");
            for (int b = 0; b < 4; b++) {
                if (!m[a][b].is_number() || !std::isfinite(m[a][b].get<double>()))
                    bad(name, ow + "to_world", "expected finite numbers");
                x.to_world[a][b] = m[a][b].get<double>();
            }
        }
        x.pigment = vec(o, "pigment", name, ow);
        x.filter = num(o, "filter", name, ow);
        x.transmit = num(o, "transmit", name, ow);
        x.ior = num(o, "ior", name, ow);
        const Json &f = at(o, "finish", name, ow);
        const std::string fw = ow + "finish.";
        x.finish = {vec(f, "ambient", name, fw), vec(f, "emission", name, fw), vec(f, "reflection", name, fw),
                    num(f, "diffuse", name, fw)};
        x.line = integer(o, "line", name, ow);
        const Json &cd = at(o, "card", name, ow);
        if (!cd.is_null()) {
            const std::string cw = ow + "card.";
            x.is_card = true;
            x.card.name = text(cd, "name", name, cw);
            const Json &cs = at(cd, "corners", name, cw), &cp = at(cd, "corners_px", name, cw);
            if (!cs.is_array() || cs.size() != 4 || !cp.is_array() || cp.size() != 4)
                bad(name, cw + "corners", "expected four corners");
            for (int k = 0; k < 4; k++) {
                Json wrap = {{"c", cs[k]}};
                x.card.corners[k] = vec(wrap, "c", name, cw + "corners");
                if (!cp[k].is_array() || cp[k].size() != 2 || !cp[k][0].is_number() || !cp[k][1].is_number())
                    bad(name, cw + "corners_px", "expected [x, y]");
                x.card.corners_px[k] = {cp[k][0].get<double>(), cp[k][1].get<double>()};
            }
            x.card.radiance = vec(cd, "radiance", name, cw);
            x.card.depth_m = num(cd, "depth_m", name, cw);
            x.card.predicted_coc_px = num(cd, "predicted_coc_px", name, cw);
        }
        e.objects.push_back(x);
    }
    return e;
}

ExportScene read_export_json(const std::string &path) { return parse_export_json(read_file(path), path); }

} // namespace pc
