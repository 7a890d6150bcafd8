#include "scene_info.hpp"

#include "share_dir.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pc {

SceneInfo::~SceneInfo() { dof_scene_free(scene); }

static dof_vec3 apply(const dof_object &o, dof_vec3 p)
{
    if (!o.transformed)
        return p;
    const double (*m)[4] = o.to_world.m;
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
}

static double axial(const dof_camera &c, dof_vec3 p)
{
    return (p.x - c.eye.x) * c.forward.x + (p.y - c.eye.y) * c.forward.y +
           (p.z - c.eye.z) * c.forward.z;
}

// Luminance the card emits on black with no lights (the scenes' cards use
// `emission`; ambient counts too when ambient_light is on).
static double card_value(const dof_scene &s, const dof_object &o)
{
    auto lum = [](double r, double g, double b) { return (r + g + b) / 3.0; };
    const dof_rgb al = dof_scene_ambient_light(&s);
    double e = lum(o.pigment.r * (o.finish.emission.r + o.finish.ambient.r * al.r),
                   o.pigment.g * (o.finish.emission.g + o.finish.ambient.g * al.g),
                   o.pigment.b * (o.finish.emission.b + o.finish.ambient.b * al.b));
    return e;
}

// Distance between two convex quads (0 if they overlap), by checking every
// vertex against every edge segment of the other.
static double seg_dist(cv::Point2d p, cv::Point2d a, cv::Point2d b)
{
    double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    double ex = a.x + t * dx - p.x, ey = a.y + t * dy - p.y;
    return std::sqrt(ex * ex + ey * ey);
}

static bool inside(const std::array<cv::Point2d, 4> &q, cv::Point2d p)
{
    int sgn = 0;
    for (int i = 0; i < 4; i++) {
        const cv::Point2d &a = q[i], &b = q[(i + 1) % 4];
        double c = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        int s = c > 0 ? 1 : c < 0 ? -1 : 0;
        if (s && sgn && s != sgn)
            return false;
        if (s)
            sgn = s;
    }
    return true;
}

static double quad_dist(const std::array<cv::Point2d, 4> &a, const std::array<cv::Point2d, 4> &b)
{
    double d = INFINITY;
    for (int i = 0; i < 4; i++) {
        if (inside(b, a[i]) || inside(a, b[i]))
            return 0;
        for (int j = 0; j < 4; j++) {
            d = std::min(d, seg_dist(a[i], b[j], b[(j + 1) % 4]));
            d = std::min(d, seg_dist(b[i], a[j], a[(j + 1) % 4]));
        }
    }
    return d;
}

std::unique_ptr<SceneInfo> load_scene(const std::string &path, int width, int height,
                                      const std::vector<std::string> &declares,
                                      const std::vector<std::string> &include_dirs)
{
    auto info = std::make_unique<SceneInfo>();
    info->path = path;
    std::string base = path.substr(path.find_last_of('/') == std::string::npos
                                       ? 0 : path.find_last_of('/') + 1);
    if (base.size() > 4 && base.compare(base.size() - 4, 4, ".pov") == 0)
        base.resize(base.size() - 4);
    info->name = base;
    info->width = width;
    info->height = height;

    std::vector<const char *> decl, incs;
    for (auto &d : declares)
        decl.push_back(d.c_str());
    // -L directories, then the installed share directory, so that a scene
    // anywhere finds libdof.inc once the tools are installed.
    const std::vector<std::string> dirs = with_share_dir(include_dirs);
    for (auto &d : dirs)
        incs.push_back(d.c_str());
    dof_scene_options opt{};
    opt.width = width;
    opt.height = height;
    opt.declares = decl.data();
    opt.n_declares = decl.size();
    opt.include_dirs = incs.data();
    opt.n_include_dirs = incs.size();
    dof_error err{};
    if (dof_scene_load(path.c_str(), &opt, &info->scene, &err) != DOF_OK) {
        char buf[1200];
        dof_error_format(&err, buf, sizeof buf);
        throw std::runtime_error(buf);
    }
    dof_status st = dof_scene_make_camera(info->scene, width, height, &info->camera);
    if (st != DOF_OK)
        throw std::runtime_error(path + ": cannot build the camera: " + dof_status_string(st));

    const dof_camera &cam = info->camera;
    const dof_scene &s = *info->scene;
    int k = 0;
    for (size_t i = 0; i < dof_scene_object_count(&s); i++) {
        const dof_object &o = *dof_scene_object(&s, i);
        if (o.kind != DOF_BOX)
            continue;
        dof_vec3 c[8];
        for (int b = 0; b < 8; b++)
            c[b] = apply(o, {b & 1 ? o.q.x : o.p.x, b & 2 ? o.q.y : o.p.y,
                             b & 4 ? o.q.z : o.p.z});
        double zmin = INFINITY, zmax = -INFINITY;
        for (auto &p : c) {
            zmin = std::min(zmin, axial(cam, p));
            zmax = std::max(zmax, axial(cam, p));
        }
        // A card: thin along the view axis and in front of the camera, with
        // a front face of four corners at one depth.
        if (!(zmin > 0) || (zmax - zmin) > 1e-3 * zmin)
            continue;
        std::vector<dof_vec3> front;
        for (auto &p : c)
            if (axial(cam, p) - zmin <= 1e-6 * (zmax - zmin) + 1e-12 * zmin)
                front.push_back(p);
        if (front.size() != 4)
            continue;
        double v = card_value(s, o);
        if (!(v > 0))
            continue;
        Target t;
        t.name = (k + 1 < 10 ? "card0" : "card") + std::to_string(k + 1);
        k++;
        t.object = i;
        t.line = o.line;
        t.depth_m = zmin;
        t.value = v;
        std::vector<cv::Point2d> q;
        for (auto &p : front) {
            double px, py;
            if (!dof_camera_project(&cam, p, &px, &py, nullptr))
                throw std::runtime_error(path + ": " + t.name + " cannot be projected");
            q.push_back({px, py});
        }
        // order counter-clockwise on screen around the centroid
        double cx = 0, cy = 0;
        for (auto &p : q) { cx += p.x / 4; cy += p.y / 4; }
        std::sort(q.begin(), q.end(), [&](const cv::Point2d &a, const cv::Point2d &b) {
            return std::atan2(a.y - cy, a.x - cx) < std::atan2(b.y - cy, b.x - cx);
        });
        for (int j = 0; j < 4; j++)
            t.corners[j] = q[j];
        double fd = cam.focus;
        t.side = std::fabs(t.depth_m - fd) <= 1e-9 * fd ? 0 : (t.depth_m < fd ? -1 : 1);
        t.predicted_coc_px = dof_coc_px(&cam.lens, t.depth_m, width, height);
        info->targets.push_back(t);
    }
    // Gap to the nearest other card, less both blur radii; and the band of
    // clean background the edge fit may use (edgefit.hpp, measure_card).  A
    // square's or polygon's blur reaches up to its circumradius (sqrt 2 R for
    // a square) from the sharp edge.
    double reach = info->camera.lens.aperture == DOF_APERTURE_SQUARE ? std::sqrt(2.0) : 1.0;
    for (auto &a : info->targets) {
        a.margin_px = INFINITY;
        a.dark_band_px = -1;
        for (auto &b : info->targets)
            if (&a != &b) {
                double gap = quad_dist(a.corners, b.corners);
                a.margin_px = std::min(a.margin_px,
                                       gap - 0.5 * (a.predicted_coc_px + b.predicted_coc_px));
                double band = gap - 1.2 * reach * 0.5 * b.predicted_coc_px;
                a.dark_band_px = a.dark_band_px < 0 ? band : std::min(a.dark_band_px, band);
            }
        if (a.dark_band_px == 0)
            a.dark_band_px = -1;
    }
    return info;
}

std::vector<std::string> check_targets(const SceneInfo &s)
{
    std::vector<std::string> bad;
    if (s.targets.empty())
        bad.push_back(s.path + ": no measurable card (a thin emissive box facing the camera)");
    for (auto &t : s.targets) {
        double r = 0.5 * t.predicted_coc_px;
        for (auto &c : t.corners)
            if (c.x < r + 2 || c.y < r + 2 || c.x > s.width - r - 2 || c.y > s.height - r - 2) {
                bad.push_back(s.path + ":" + std::to_string(t.line) + ": " + t.name +
                              " (its blur) reaches past the image border");
                break;
            }
        if (t.margin_px < 16)
            bad.push_back(s.path + ":" + std::to_string(t.line) + ": " + t.name +
                          " is too close to another card: blurs must keep 16 px apart, gap " +
                          std::to_string(t.margin_px) + " px");
    }
    return bad;
}

} // namespace pc
