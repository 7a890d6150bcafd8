// povcompare export: a scene as libdof reads it, written out for other
// renderers.  The neutral form is JSON (docs/export.md defines every field);
// the Mitsuba 3, pbrt-v4 and Blender Cycles writers start from it, so each
// export says exactly what the JSON says.
#pragma once

#include "scene_info.hpp"

#include <array>
#include <string>
#include <vector>

namespace pc {

using Vec3 = std::array<double, 3>;

struct ExportCamera {
    Vec3 eye{}, look_at{}, sky{};             // as declared (DOF_Eye, DOF_LookAt, DOF_Up), m
    Vec3 right{}, up{}, forward{};            // the camera's orthonormal basis, world space
    bool right_handed = false;                // false: image-right = up x forward (POV-Ray's)
    double focal_length_m = 0, film_width_m = 0, film_height_m = 0;
    std::string fit;                          // "vertical" | "horizontal"
    std::string fov_model;                    // "fixed" | "breathing"
    double film_distance_m = 0;               // lens to film under the model
    double tan_half_width = 0, tan_half_height = 0;  // of the image, at the film
    double f_number = 0;                      // 0: pinhole
    double aperture_diameter_m = 0;           // A = f/N (square: side; polygon: tips' circle)
    std::string aperture;                     // "pinhole" | "disk" | "square" | "polygon"
    int blades = 0;                           // polygon only, else 0
    double rotation_deg = 0;                  // from image-right toward image-up
    double focus_distance_m = 0;              // axial; INFINITY at infinity
    int width = 0, height = 0;                // pixels
    int samples = 0;                          // DOF_Samples
};

struct ExportFinish {
    Vec3 ambient{}, emission{}, reflection{};
    double diffuse = 0;
};

struct ExportCard {
    std::string name;                         // "card01", ... as measure names them
    std::array<Vec3, 4> corners{};            // the front face, world, m
    std::array<std::array<double, 2>, 4> corners_px{};  // the same, projected, px
    Vec3 radiance{};                          // what the face emits, linear RGB
    double depth_m = 0, predicted_coc_px = 0;
};

struct ExportObject {
    std::string kind;                         // "sphere" | "box" | "plane"
    Vec3 p{}, q{};                            // sphere: centre, -; box: min, max; plane: normal, -
    double r = 0;                             // sphere: radius; plane: offset
    std::array<std::array<double, 4>, 3> to_world{};  // rows of [M | t]; identity if none
    Vec3 pigment{};
    double filter = 0, transmit = 0, ior = 1;
    ExportFinish finish;
    int line = 0;
    bool is_card = false;
    ExportCard card;
};

struct ExportLight {
    Vec3 position{}, color{};
};

struct ExportScene {
    std::string source;                       // the scene file as given
    ExportCamera camera;
    Vec3 background{}, ambient_light{};
    int max_trace_level = 5;
    std::vector<ExportObject> objects;
    std::vector<ExportLight> lights;
};

// What libdof read, in the export's terms.
ExportScene export_scene(const SceneInfo &s);

// The JSON text (numbers with 17 significant digits: a reader gets the
// same doubles back) and its reader; read_export_json throws
// std::runtime_error naming the file and the field that is missing or wrong.
std::string export_json(const ExportScene &e);
ExportScene read_export_json(const std::string &path);
ExportScene parse_export_json(const std::string &text, const std::string &name);

// The ready-to-render scenes.  `image` is the EXR file name the scene tells
// the renderer to write.  Throw std::runtime_error for what the target
// cannot express (pbrt-v4's and Mitsuba 3's thin lenses have a disk
// aperture only).
std::string export_pbrt(const ExportScene &e, const std::string &image);
std::string export_mitsuba(const ExportScene &e, const std::string &image);
std::string export_cycles(const ExportScene &e, const std::string &image);

} // namespace pc
