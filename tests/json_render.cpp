// Renders a ladder from povcompare export's JSON alone: libdof's camera
// built from the JSON's lens and pose, the cards as emissive quads from
// their corners and radiance, on the background.  What `povcompare measure`
// then reads against the original scene shows the JSON carries everything
// a renderer needs.  With --roundtrip, reads the JSON and writes it again
// (the test compares the two texts).
//   json_render SCENE.json -o OUT.exr [-s SPP]
//   json_render --roundtrip SCENE.json -o OUT.json
#include "export.hpp"
#include "table.hpp"

extern "C" {
#include "../libdof/tools/exr_write.h"
}

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <vector>

using namespace pc;

namespace {

struct Quad {
    std::array<Vec3, 4> c;   // relative to the eye
    Vec3 n;
    Vec3 radiance;
    double x0, y0, x1, y1;   // pixels its blurred image can reach
};

Vec3 sub(const Vec3 &a, const Vec3 &b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3 &a, const Vec3 &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3 &a, const Vec3 &b)
{
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Distance along d (from o) to the convex quad, or INFINITY.
double hit(const Quad &q, const Vec3 &o, const Vec3 &d)
{
    double den = dot(q.n, d);
    if (den == 0)
        return INFINITY;
    double t = dot(q.n, sub(q.c[0], o)) / den;
    if (!(t > 0))
        return INFINITY;
    Vec3 p = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
    for (int i = 0; i < 4; i++)
        if (dot(cross(sub(q.c[(i + 1) % 4], q.c[i]), sub(p, q.c[i])), q.n) < 0)
            return INFINITY;
    return t;
}

int fail(const std::string &m)
{
    std::cerr << "json_render: " << m << std::endl;
    return 2;
}

} // namespace

int main(int argc, char **argv)
{
    std::string in, out;
    bool roundtrip = false;
    int spp = 0;
    for (int i = 1; i < argc; i++) {
        std::string a = argv[i];
        if (a == "--roundtrip")
            roundtrip = true;
        else if (a == "-o" && i + 1 < argc)
            out = argv[++i];
        else if (a == "-s" && i + 1 < argc)
            spp = std::atoi(argv[++i]);
        else if (in.empty() && a[0] != '-')
            in = a;
        else
            return fail("usage: json_render [--roundtrip] SCENE.json -o OUT [-s SPP]");
    }
    if (in.empty() || out.empty())
        return fail("usage: json_render [--roundtrip] SCENE.json -o OUT [-s SPP]");
    ExportScene e;
    try {
        e = read_export_json(in);
        if (roundtrip) {
            write_file(out, export_json(e));
            return 0;
        }
    } catch (const std::exception &x) {
        return fail(x.what());
    }
    const ExportCamera &c = e.camera;
    dof_camera_desc desc{};
    desc.width = c.width;
    desc.height = c.height;
    desc.eye = {c.eye[0], c.eye[1], c.eye[2]};
    desc.look_at = {c.look_at[0], c.look_at[1], c.look_at[2]};
    desc.up = {c.sky[0], c.sky[1], c.sky[2]};
    desc.handedness = c.right_handed ? DOF_RIGHT_HANDED : DOF_LEFT_HANDED;
    dof_lens &l = desc.lens;
    l.focal_length = c.focal_length_m;
    l.film_width = c.film_width_m;
    l.film_height = c.film_height_m;
    l.f_number = c.aperture == "pinhole" ? 0 : c.f_number;
    l.focus_distance = c.focus_distance_m;
    l.aperture = c.aperture == "square" ? DOF_APERTURE_SQUARE : c.aperture == "polygon" ? DOF_APERTURE_POLYGON
                                                                                          : DOF_APERTURE_DISK;
    l.blades = c.aperture == "polygon" ? c.blades : 0;
    l.rotation = c.rotation_deg * M_PI / 180;
    l.fov_model = c.fov_model == "breathing" ? DOF_FOV_BREATHING : DOF_FOV_FIXED;
    l.fit = c.fit == "horizontal" ? DOF_FIT_HORIZONTAL : DOF_FIT_VERTICAL;
    dof_camera cam;
    dof_status st = dof_camera_init(&cam, &desc);
    if (st != DOF_OK)
        return fail(in + ": the JSON's camera: " + dof_status_string(st));
    std::vector<Quad> quads;
    for (auto &o : e.objects)
        if (o.is_card) {
            Quad q;
            for (int k = 0; k < 4; k++)
                q.c[k] = sub(o.card.corners[k], c.eye);
            q.n = cross(sub(q.c[1], q.c[0]), sub(q.c[2], q.c[1]));
            q.radiance = o.card.radiance;
            // A lens ray lands within the blur radius (a square's: its
            // half-diagonal) of the pinhole image, plus a pixel's footprint.
            double reach = 0.5 * std::sqrt(2.0) * std::fabs(o.card.predicted_coc_px) + 2;
            q.x0 = q.y0 = INFINITY;
            q.x1 = q.y1 = -INFINITY;
            for (auto &p : o.card.corners_px) {
                q.x0 = std::min(q.x0, p[0] - reach);
                q.x1 = std::max(q.x1, p[0] + reach);
                q.y0 = std::min(q.y0, p[1] - reach);
                q.y1 = std::max(q.y1, p[1] + reach);
            }
            quads.push_back(q);
        }
    if (quads.empty())
        return fail(in + ": no card");
    const int n = spp > 0 ? spp : c.samples;
    const int k = (int)std::lround(std::sqrt((double)n));
    if (n < 1 || k * k != n)
        return fail("the samples per pixel must be a square (jittered k x k strata), got " + std::to_string(n));
    std::vector<float> rgb((size_t)c.width * c.height * 3);
    for (int y = 0; y < c.height; y++)
        for (int x = 0; x < c.width; x++) {
            double sum[3] = {0, 0, 0};
            std::vector<const Quad *> near;
            for (auto &q : quads)
                if (x + 1 >= q.x0 && x <= q.x1 && y + 1 >= q.y0 && y <= q.y1)
                    near.push_back(&q);
            for (int s = 0; s < n; s++) {
                double p[2], u[2];
                dof_sample_jittered(1, x, y, s, k, DOF_DIM_PIXEL, p);
                dof_sample_jittered(1, x, y, s, k, DOF_DIM_LENS, u);
                dof_ray r = dof_camera_ray(&cam, x + p[0], y + p[1], u[0], u[1]);
                Vec3 o = sub({r.origin.x, r.origin.y, r.origin.z}, c.eye), d = {r.dir.x, r.dir.y, r.dir.z};
                double best = INFINITY;
                const Vec3 *rad = &e.background;
                for (const Quad *q : near) {
                    double t = hit(*q, o, d);
                    if (t < best) {
                        best = t;
                        rad = &q->radiance;
                    }
                }
                for (int ch = 0; ch < 3; ch++)
                    sum[ch] += (*rad)[ch];
            }
            for (int ch = 0; ch < 3; ch++)
                rgb[((size_t)y * c.width + x) * 3 + ch] = (float)(sum[ch] / n);
        }
    exr_plane planes[3] = {{"R", rgb.data(), 3}, {"G", rgb.data() + 1, 3}, {"B", rgb.data() + 2, 3}};
    exr_meta meta = {"libdofSamplesPerPixel", 0, (double)n, nullptr};
    char err[512];
    if (exr_write_planes(out.c_str(), c.width, c.height, planes, 3, &meta, 1, err, sizeof err) != 0)
        return fail(out + ": " + err);
    return 0;
}
