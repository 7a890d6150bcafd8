// The renderer-specific exports, written from the neutral form (export.hpp).
// Every convention each target differs in is converted here; the reasons
// and the sources are in docs/export.md.
#include "export.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace pc {

namespace {

using Aff = std::array<std::array<double, 4>, 3>;   // rows of [M | t]

Aff mul(const Aff &a, const Aff &b)
{
    Aff r{};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++) {
            double s = j == 3 ? a[i][3] : 0;
            for (int k = 0; k < 3; k++)
                s += a[i][k] * b[k][j];
            r[i][j] = s;
        }
    return r;
}

Vec3 point(const Aff &a, const Vec3 &p)
{
    Vec3 w;
    for (int i = 0; i < 3; i++)
        w[i] = a[i][0] * p[0] + a[i][1] * p[1] + a[i][2] * p[2] + a[i][3];
    return w;
}

Aff diag(double x, double y, double z, Vec3 t = {0, 0, 0})
{
    return Aff{{{x, 0, 0, t[0]}, {0, y, 0, t[1]}, {0, 0, z, t[2]}}};
}

// 17 significant digits: the renderer reads the double the JSON holds (and
// rounds it to its own float).
std::string g(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

std::string g3(const Vec3 &v, const char *sep = " ") { return g(v[0]) + sep + g(v[1]) + sep + g(v[2]); }

// The target's world: the scene moved so that the eye is at the origin
// (float32 renderers would lose ladder-far-origin's geometry 1.7e6 m out:
// an ulp there is 0.125 m), and for a right-handed target x mirrored
// (x -> -x), which keeps image-right on the same side of the scene.
struct Frame {
    double sx = 1;
    Vec3 eye{};
    Aff world() const { return mul(diag(sx, 1, 1), diag(1, 1, 1, {-eye[0], -eye[1], -eye[2]})); }
    // Object space -> target world for an object: the mirror applied on both
    // sides of its transform keeps the determinant's sign, so face windings
    // (and a one-sided emitter's side) survive; the object's own geometry
    // is then given mirrored (mirror_obj).
    Aff object(const ExportObject &o) const { return mul(mul(world(), o.to_world), diag(sx, 1, 1)); }
    Vec3 mirror_obj(Vec3 p) const { return {sx * p[0], p[1], p[2]}; }
};

Frame frame_for(const ExportScene &e, bool right_handed) { return {right_handed ? -1.0 : 1.0, e.camera.eye}; }

// A box's corners in mirrored object space, as [c + h u] with u in [-1,1]^3.
void box_centre(const Frame &f, const ExportObject &o, Vec3 &c, Vec3 &h)
{
    Vec3 a = f.mirror_obj(o.p), b = f.mirror_obj(o.q);
    for (int i = 0; i < 3; i++) {
        c[i] = 0.5 * (a[i] + b[i]);
        h[i] = 0.5 * std::fabs(b[i] - a[i]);
    }
}

// A plane as a square: centred on the foot of the eye's perpendicular,
// half-side `half` (the renderers have no infinite plane); axes e1, e2, n.
Aff plane_square(const Frame &f, const ExportObject &o, double half)
{
    Vec3 n = f.mirror_obj(o.p);
    double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (auto &x : n)
        x /= len;
    Vec3 a = std::fabs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    Vec3 e1 = {a[1] * n[2] - a[2] * n[1], a[2] * n[0] - a[0] * n[2], a[0] * n[1] - a[1] * n[0]};
    double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (auto &x : e1)
        x /= l1;
    Vec3 e2 = {n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]};
    double d = o.r / len;
    Aff local{{{half * e1[0], half * e2[0], n[0], d * n[0]},
               {half * e1[1], half * e2[1], n[1], d * n[1]},
               {half * e1[2], half * e2[2], n[2], d * n[2]}}};
    return mul(f.object(o), local);
}

// The plane's half-side: far beyond everything else in the scene.
// The world-space vertices of a box (its eight corners, bit b of the index
// choosing the max side of axis b) or of a plane's square (four corners),
// as the pbrt and Cycles meshes index them.
std::vector<Vec3> mesh_vertices(const Frame &f, const ExportObject &o, double half)
{
    std::vector<Vec3> v;
    if (o.kind == "box") {
        Vec3 cen, h;
        box_centre(f, o, cen, h);
        Aff m = mul(f.object(o), diag(h[0], h[1], h[2], cen));
        for (int b = 0; b < 8; b++)
            v.push_back(point(m, {b & 1 ? 1.0 : -1.0, b & 2 ? 1.0 : -1.0, b & 4 ? 1.0 : -1.0}));
    } else {
        Aff m = plane_square(f, o, half);
        for (int b = 0; b < 4; b++)
            v.push_back(point(m, {b & 1 ? 1.0 : -1.0, b & 2 ? 1.0 : -1.0, 0}));
    }
    return v;
}

double plane_half(const ExportScene &e)
{
    double far = std::isfinite(e.camera.focus_distance_m) ? e.camera.focus_distance_m : 1;
    for (auto &o : e.objects)
        if (o.kind != "plane")
            for (int i = 0; i < 3; i++)
                far = std::max(far, std::fabs(o.to_world[i][3] - e.camera.eye[i]) +
                                        std::fabs(o.p[i]) + std::fabs(o.q[i]) + o.r);
    return 1e3 * far;
}

double nearest_card(const ExportScene &e)
{
    double d = INFINITY;
    for (auto &o : e.objects)
        if (o.is_card)
            d = std::min(d, o.card.depth_m);
    return d;
}

// What the surface shows unlit, as an emitter (POV-Ray's pigment x
// (emission + ambient x ambient_light)), and its diffuse albedo.
Vec3 glow(const ExportScene &e, const ExportObject &o)
{
    Vec3 r;
    for (int k = 0; k < 3; k++)
        r[k] = o.pigment[k] * (o.finish.emission[k] + o.finish.ambient[k] * e.ambient_light[k]);
    return r;
}

Vec3 albedo(const ExportObject &o)
{
    Vec3 r;
    for (int k = 0; k < 3; k++)
        r[k] = std::min(1.0, o.pigment[k] * o.finish.diffuse);
    return r;
}

bool nonzero(const Vec3 &v) { return v[0] > 0 || v[1] > 0 || v[2] > 0; }

void need_disk(const ExportCamera &c, const char *who)
{
    if (c.aperture == "square" || c.aperture == "polygon")
        throw std::runtime_error(std::string(who) + "'s thin-lens camera has a disk aperture only; this scene's is a " +
                                 c.aperture + " (export it for cycles, or declare DOF_Aperture=0)");
}

// Field of view of the image's shorter side (pbrt's "fov"), degrees.
double shorter_fov_deg(const ExportCamera &c)
{
    double t = c.width < c.height ? c.tan_half_width : c.tan_half_height;
    return 2 * std::atan(t) * 180 / M_PI;
}

double focus_or_far(double f) { return std::isfinite(f) ? f : 1e30; }

} // namespace

// pbrt-v4's scene format.  pbrt's world and camera are left-handed like
// POV-Ray's (LookAt puts image-right along up x forward), so nothing is
// mirrored; its perspective camera focuses on the plane z = focaldistance
// of camera space (axial) and samples a disk of radius lensradius.
std::string export_pbrt(const ExportScene &e, const std::string &image)
{
    const ExportCamera &c = e.camera;
    need_disk(c, "pbrt-v4");
    Frame f = frame_for(e, false);
    std::ostringstream s;
    s << "# pbrt-v4 scene written by povcompare export from " << e.source << "\n"
      << "# " << c.width << " x " << c.height << ", " << c.aperture << " aperture, f/" << g(c.f_number)
      << ", focus " << (std::isfinite(c.focus_distance_m) ? g(c.focus_distance_m) + " m" : "infinity")
      << " (axial); the scene is moved so that the eye is at the origin.\n"
      << "LookAt 0 0 0  " << g3(c.forward) << "  " << g3(c.up) << "\n"
      << "Camera \"perspective\" \"float fov\" [ " << g(shorter_fov_deg(c)) << " ]\n"
      << "    \"float lensradius\" [ " << g(c.aperture == "pinhole" ? 0 : c.aperture_diameter_m / 2) << " ]\n"
      << "    \"float focaldistance\" [ " << g(focus_or_far(c.focus_distance_m)) << " ]\n"
      << "Sampler \"independent\" \"integer pixelsamples\" [ " << c.samples << " ]\n"
      << "PixelFilter \"box\" \"float xradius\" [ 0.5 ] \"float yradius\" [ 0.5 ]\n"
      << "Film \"rgb\" \"integer xresolution\" [ " << c.width << " ] \"integer yresolution\" [ " << c.height
      << " ]\n    \"string filename\" [ \"" << image << "\" ]\n"
      << "Integrator \"path\" \"integer maxdepth\" [ " << e.max_trace_level << " ]\n"
      << "WorldBegin\n";
    if (nonzero(e.background))
        s << "LightSource \"infinite\" \"rgb L\" [ " << g3(e.background) << " ]\n";
    for (auto &L : e.lights)
        s << "LightSource \"point\" \"point3 from\" [ " << g3(point(f.world(), L.position)) << " ] \"rgb I\" [ "
          << g3(L.color) << " ]\n";
    const double half = plane_half(e);
    for (auto &o : e.objects) {
        Vec3 em = glow(e, o), al = albedo(o);
        s << "AttributeBegin  # line " << o.line << (o.is_card ? " " + o.card.name : "") << "\n";
        if (nonzero(em))
            s << "  AreaLightSource \"diffuse\" \"rgb L\" [ " << g3(em) << " ] \"bool twosided\" [ true ]\n";
        s << "  Material \"diffuse\" \"rgb reflectance\" [ " << g3(al) << " ]\n";
        if (o.kind == "sphere") {
            Aff m = f.object(o);
            Vec3 cen = f.mirror_obj(o.p);
            m = mul(m, diag(o.r, o.r, o.r, cen));
            // pbrt's Transform lists the matrix column by column
            s << "  ConcatTransform [";
            for (int j = 0; j < 4; j++)
                for (int i = 0; i < 4; i++)
                    s << " " << (i < 3 ? g(m[i][j]) : (j == 3 ? "1" : "0"));
            s << " ]\n  Shape \"sphere\" \"float radius\" [ 1 ]\n";
        } else {
            const std::vector<Vec3> v = mesh_vertices(f, o, half);
            const char *idx = o.kind == "box" ? "0 2 3 0 3 1  4 5 7 4 7 6  0 1 5 0 5 4  2 6 7 2 7 3  0 4 6 0 6 2  1 3 7 1 7 5"
                                              : "0 1 3 0 3 2";
            s << "  Shape \"trianglemesh\" \"integer indices\" [ " << idx << " ]\n    \"point3 P\" [";
            for (auto &p : v)
                s << " " << g3(p);
            s << " ]\n";
        }
        s << "AttributeEnd\n";
    }
    return s.str();
}

// Mitsuba 3's XML scene.  Mitsuba is right-handed (look_at puts image-right
// along forward x up), so x is mirrored.  Its thinlens sensor focuses on the
// plane z = focus_distance of camera space (axial) and samples a disk of
// radius aperture_radius; fov with fov_axis "y" is the image's vertical
// field of view.
std::string export_mitsuba(const ExportScene &e, const std::string &image)
{
    const ExportCamera &c = e.camera;
    need_disk(c, "Mitsuba 3");
    Frame f = frame_for(e, true);
    Vec3 fw = f.mirror_obj(c.forward), up = f.mirror_obj(c.up);
    auto mat = [](const Aff &m) {
        std::string t;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                t += (t.empty() ? "" : " ") + (i < 3 ? g(m[i][j]) : std::string(j == 3 ? "1" : "0"));
        return "<transform name=\"to_world\"><matrix value=\"" + t + "\"/></transform>";
    };
    double near = std::min(0.01, 0.5 * nearest_card(e));
    std::ostringstream s;
    s << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<!-- Mitsuba 3 scene written by povcompare export from " << e.source << ": " << c.width << " x "
      << c.height << ", x mirrored (Mitsuba is right-handed), the eye moved to the origin.\n"
      << "     Render: mitsuba -m scalar_rgb -o " << image << " THIS.xml -->\n"
      << "<scene version=\"3.0.0\">\n"
      << "  <integrator type=\"path\"><integer name=\"max_depth\" value=\"" << e.max_trace_level + 1
      << "\"/></integrator>\n"
      << "  <sensor type=\"" << (c.aperture == "pinhole" ? "perspective" : "thinlens") << "\">\n";
    if (c.aperture != "pinhole")
        s << "    <float name=\"aperture_radius\" value=\"" << g(c.aperture_diameter_m / 2) << "\"/>\n"
          << "    <float name=\"focus_distance\" value=\"" << g(focus_or_far(c.focus_distance_m)) << "\"/>\n";
    s << "    <float name=\"fov\" value=\"" << g(2 * std::atan(c.tan_half_height) * 180 / M_PI) << "\"/>\n"
      << "    <string name=\"fov_axis\" value=\"y\"/>\n"
      << "    <float name=\"near_clip\" value=\"" << g(near) << "\"/>\n"
      << "    <float name=\"far_clip\" value=\"" << g(1e3 * plane_half(e)) << "\"/>\n"
      << "    <transform name=\"to_world\"><lookat origin=\"0, 0, 0\" target=\"" << g3(fw, ", ") << "\" up=\""
      << g3(up, ", ") << "\"/></transform>\n"
      << "    <sampler type=\"independent\"><integer name=\"sample_count\" value=\"" << c.samples
      << "\"/></sampler>\n"
      << "    <film type=\"hdrfilm\">\n"
      << "      <integer name=\"width\" value=\"" << c.width << "\"/>\n"
      << "      <integer name=\"height\" value=\"" << c.height << "\"/>\n"
      << "      <string name=\"file_format\" value=\"openexr\"/>\n"
      << "      <string name=\"pixel_format\" value=\"rgb\"/>\n"
      << "      <string name=\"component_format\" value=\"float32\"/>\n"
      << "      <rfilter type=\"box\"/>\n"
      << "    </film>\n"
      << "  </sensor>\n";
    if (nonzero(e.background))
        s << "  <emitter type=\"constant\"><rgb name=\"radiance\" value=\"" << g3(e.background, ", ")
          << "\"/></emitter>\n";
    for (auto &L : e.lights)
        s << "  <emitter type=\"point\"><point name=\"position\" value=\"" << g3(point(f.world(), L.position), ", ")
          << "\"/><rgb name=\"intensity\" value=\"" << g3(L.color, ", ") << "\"/></emitter>\n";
    const double half = plane_half(e);
    for (auto &o : e.objects) {
        Vec3 em = glow(e, o), al = albedo(o);
        Aff m;
        std::string type;
        if (o.kind == "sphere") {
            type = "sphere";
            m = mul(f.object(o), diag(o.r, o.r, o.r, f.mirror_obj(o.p)));
        } else if (o.kind == "box") {
            type = "cube";
            Vec3 cen, h;
            box_centre(f, o, cen, h);
            m = mul(f.object(o), diag(h[0], h[1], h[2], cen));
        } else {
            type = "rectangle";
            m = plane_square(f, o, half);
        }
        s << "  <!-- line " << o.line << (o.is_card ? " " + o.card.name : "") << " -->\n"
          << "  <shape type=\"" << type << "\">\n    " << mat(m) << "\n"
          << "    <bsdf type=\"twosided\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\""
          << g3(al, ", ") << "\"/></bsdf></bsdf>\n";
        if (nonzero(em))
            s << "    <emitter type=\"area\"><rgb name=\"radiance\" value=\"" << g3(em, ", ") << "\"/></emitter>\n";
        s << "  </shape>\n";
    }
    s << "</scene>\n";
    return s.str();
}

// A Python script for Blender's bpy that builds the scene and renders it
// with Cycles.  Blender is right-handed, so x is mirrored.  Cycles focuses
// on the plane at focus_distance along the view axis, samples a disk or a
// polygon of `aperture_blades` whose tips lie on the circle of radius
// lens / (2 fstop), the first tip at aperture_rotation + pi/blades from
// image-right toward image-up.
std::string export_cycles(const ExportScene &e, const std::string &image)
{
    const ExportCamera &c = e.camera;
    Frame f = frame_for(e, true);
    Vec3 fw = f.mirror_obj(c.forward), up = f.mirror_obj(c.up);
    Vec3 rt = {fw[1] * up[2] - fw[2] * up[1], fw[2] * up[0] - fw[0] * up[2], fw[0] * up[1] - fw[1] * up[0]};
    const double lens_mm = 1e3 * c.focal_length_m;
    const double sensor_h_mm = 2 * lens_mm * c.tan_half_height;
    const double sensor_w_mm = 2 * lens_mm * c.tan_half_width;
    // Cycles' polygon has its tips on radius lens / (2 fstop): libdof's disk
    // and polygon have them on A/2, its square (side A) on A/sqrt(2).
    const double tip_radius = c.aperture == "square" ? c.aperture_diameter_m / std::sqrt(2.0) : c.aperture_diameter_m / 2;
    const double fstop = c.aperture == "pinhole" ? 0 : c.focal_length_m / (2 * tip_radius);
    const int blades = c.aperture == "square" ? 4 : c.aperture == "polygon" ? c.blades : 0;
    const double rot_rad = blades ? c.rotation_deg * M_PI / 180 + (c.aperture == "square" ? M_PI / 4 : 0) - M_PI / blades : 0;
    double near = std::min(0.1, 0.5 * nearest_card(e));
    std::ostringstream s;
    s << "# Blender Cycles scene written by povcompare export from " << e.source << "\n"
      << "# Render: blender -b -noaudio --python-exit-code 1 -P THIS.py  (writes " << image << ")\n"
      << "# x is mirrored (Blender is right-handed) and the eye moved to the origin.\n"
      << "import math\n\nimport bpy\nfrom mathutils import Matrix\n\n"
      << "IMAGE = " << "\"" << image << "\"\n"
      << "scene = bpy.context.scene\n"
      << "for ob in list(bpy.data.objects):\n    bpy.data.objects.remove(ob, do_unlink=True)\n\n\n"
      << "def put(owner, name, value):\n"
      << "    # settings some Blender versions lack are reported, not fatal\n"
      << "    if hasattr(owner, name):\n        setattr(owner, name, value)\n"
      << "    else:\n        print('povcompare export: this Blender has no', type(owner).__name__ + '.' + name)\n\n\n"
      << "scene.render.engine = 'CYCLES'\n"
      << "scene.unit_settings.system = 'METRIC'\nscene.unit_settings.scale_length = 1.0\n"
      << "cy = scene.cycles\n"
      << "cy.samples = " << c.samples << "\n"
      << "put(cy, 'use_adaptive_sampling', False)\nput(cy, 'use_denoising', False)\n"
      << "put(cy, 'pixel_filter_type', 'BOX')\ncy.filter_width = 1.0\n"
      << "put(cy, 'seed', 0)\nput(cy, 'sample_clamp_direct', 0.0)\nput(cy, 'sample_clamp_indirect', 0.0)\n"
      << "cy.max_bounces = " << e.max_trace_level << "\n"
      << "scene.render.resolution_x = " << c.width << "\nscene.render.resolution_y = " << c.height << "\n"
      << "scene.render.resolution_percentage = 100\n"
      << "scene.render.pixel_aspect_x = 1.0\nscene.render.pixel_aspect_y = 1.0\n"
      << "scene.render.film_transparent = False\n"
      << "scene.view_settings.view_transform = 'Standard'\nscene.view_settings.exposure = 0.0\n"
      << "scene.view_settings.gamma = 1.0\n"
      << "st = scene.render.image_settings\nst.file_format = 'OPEN_EXR'\nst.color_depth = '32'\n"
      << "st.color_mode = 'RGB'\nst.exr_codec = 'ZIP'\n"
      << "scene.render.filepath = IMAGE\n\n"
      << "world = bpy.data.worlds.new('background')\nworld.use_nodes = True\n"
      << "bg = world.node_tree.nodes['Background']\n"
      << "bg.inputs['Color'].default_value = (" << g3(e.background, ", ") << ", 1.0)\n"
      << "bg.inputs['Strength'].default_value = 1.0\nscene.world = world\n\n\n"
      << "def material(name, emit, albedo):\n"
      << "    m = bpy.data.materials.new(name)\n    m.use_nodes = True\n    nt = m.node_tree\n"
      << "    nt.nodes.clear()\n    out = nt.nodes.new('ShaderNodeOutputMaterial')\n"
      << "    d = nt.nodes.new('ShaderNodeBsdfDiffuse')\n    d.inputs['Color'].default_value = albedo + (1.0,)\n"
      << "    if max(emit) > 0:\n        e = nt.nodes.new('ShaderNodeEmission')\n"
      << "        e.inputs['Color'].default_value = emit + (1.0,)\n        e.inputs['Strength'].default_value = 1.0\n"
      << "        add = nt.nodes.new('ShaderNodeAddShader')\n"
      << "        nt.links.new(e.outputs[0], add.inputs[0])\n        nt.links.new(d.outputs[0], add.inputs[1])\n"
      << "        nt.links.new(add.outputs[0], out.inputs['Surface'])\n"
      << "    else:\n        nt.links.new(d.outputs[0], out.inputs['Surface'])\n    return m\n\n\n"
      << "def mesh(name, verts, faces, mat, smooth=False):\n"
      << "    me = bpy.data.meshes.new(name)\n    me.from_pydata(verts, [], faces)\n    me.update()\n"
      << "    if smooth:\n        for p in me.polygons:\n            p.use_smooth = True\n"
      << "    me.materials.append(mat)\n    ob = bpy.data.objects.new(name, me)\n"
      << "    scene.collection.objects.link(ob)\n    return ob\n\n\n"
      << "def sphere(name, matrix, mat, rings=64, segments=128):\n"
      << "    # a unit sphere as a mesh (Cycles has no analytic sphere), placed by matrix\n"
      << "    verts = [(0.0, 0.0, -1.0)]\n"
      << "    for i in range(1, rings):\n        t = math.pi * i / rings - math.pi / 2\n"
      << "        for j in range(segments):\n            a = 2 * math.pi * j / segments\n"
      << "            verts.append((math.cos(t) * math.cos(a), math.cos(t) * math.sin(a), math.sin(t)))\n"
      << "    verts.append((0.0, 0.0, 1.0))\n    top = len(verts) - 1\n    faces = []\n"
      << "    for j in range(segments):\n        faces.append((0, 1 + (j + 1) % segments, 1 + j))\n"
      << "    for i in range(rings - 2):\n        for j in range(segments):\n"
      << "            a = 1 + i * segments + j\n            b = 1 + i * segments + (j + 1) % segments\n"
      << "            faces.append((a, b, b + segments, a + segments))\n"
      << "    for j in range(segments):\n        b = 1 + (rings - 2) * segments\n"
      << "        faces.append((b + j, b + (j + 1) % segments, top))\n"
      << "    ob = mesh(name, verts, faces, mat, smooth=True)\n    ob.matrix_world = Matrix(matrix)\n    return ob\n\n\n"
      << "cam = bpy.data.cameras.new('camera')\ncam.type = 'PERSP'\ncam.lens_unit = 'MILLIMETERS'\n"
      << "cam.lens = " << g(lens_mm) << "\n"
      << "# the sensor that gives the image's own field of view at this lens\n"
      << "cam.sensor_fit = 'VERTICAL'\ncam.sensor_height = " << g(sensor_h_mm) << "\ncam.sensor_width = "
      << g(sensor_w_mm) << "\n"
      << "cam.shift_x = 0.0\ncam.shift_y = 0.0\n"
      << "cam.clip_start = " << g(near) << "\ncam.clip_end = " << g(1e3 * plane_half(e)) << "\n"
      << "cam.dof.use_dof = " << (c.aperture == "pinhole" ? "False" : "True") << "\n";
    if (c.aperture != "pinhole")
        s << "cam.dof.focus_distance = " << g(std::isfinite(c.focus_distance_m) ? c.focus_distance_m : 1e10) << "\n"
          << "cam.dof.aperture_fstop = " << g(fstop) << "\n"
          << "cam.dof.aperture_blades = " << blades << "\n"
          << "cam.dof.aperture_rotation = " << g(rot_rad) << "\n"
          << "cam.dof.aperture_ratio = 1.0\n";
    s << "cam_ob = bpy.data.objects.new('camera', cam)\nscene.collection.objects.link(cam_ob)\n"
      << "# columns: image-right, image-up, backwards (a camera looks along its -z)\n"
      << "cam_ob.matrix_world = Matrix(((" << g(rt[0]) << ", " << g(up[0]) << ", " << g(-fw[0]) << ", 0.0), ("
      << g(rt[1]) << ", " << g(up[1]) << ", " << g(-fw[1]) << ", 0.0), (" << g(rt[2]) << ", " << g(up[2]) << ", "
      << g(-fw[2]) << ", 0.0), (0.0, 0.0, 0.0, 1.0)))\n"
      << "scene.camera = cam_ob\n\n";
    const double half = plane_half(e);
    int k = 0;
    auto mat4 = [](const Aff &m) {
        std::string t = "(";
        for (int i = 0; i < 3; i++)
            t += "(" + g(m[i][0]) + ", " + g(m[i][1]) + ", " + g(m[i][2]) + ", " + g(m[i][3]) + "), ";
        return t + "(0.0, 0.0, 0.0, 1.0))";
    };
    for (auto &o : e.objects) {
        std::string name = o.is_card ? o.card.name : o.kind + std::to_string(++k);
        s << "# line " << o.line << "\nm = material('" << name << "', (" << g3(glow(e, o), ", ") << "), ("
          << g3(albedo(o), ", ") << "))\n";
        if (o.kind == "sphere") {
            s << "sphere('" << name << "', " << mat4(mul(f.object(o), diag(o.r, o.r, o.r, f.mirror_obj(o.p))))
              << ", m)\n";
            continue;
        }
        const std::vector<Vec3> v = mesh_vertices(f, o, half);
        const char *faces = o.kind == "box"
                                ? "[(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]"
                                : "[(0, 1, 3, 2)]";
        s << "mesh('" << name << "', [";
        for (size_t i = 0; i < v.size(); i++)
            s << (i ? ", " : "") << "(" << g3(v[i], ", ") << ")";
        s << "], " << faces << ", m)\n";
    }
    for (auto &L : e.lights) {
        s << "ld = bpy.data.lights.new('light', 'POINT')\nld.color = (1.0, 1.0, 1.0)\n"
          << "ld.energy = 4 * math.pi * " << g((L.color[0] + L.color[1] + L.color[2]) / 3) << "\n"
          << "ld.shadow_soft_size = 0.0\nlo = bpy.data.objects.new('light', ld)\n"
          << "lo.location = (" << g3(point(f.world(), L.position), ", ") << ")\nscene.collection.objects.link(lo)\n";
    }
    s << "\nbpy.ops.render.render(write_still=True)\n";
    return s.str();
}

} // namespace pc
