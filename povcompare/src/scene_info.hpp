// A scene as povcompare sees it: libdof's reading of the file, the camera
// for one image size, and the measurable targets found from geometry.
#pragma once

#include "dof_scene.h"

#include <opencv2/core/types.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace pc {

// A flat emissive card facing the camera, found from the scene's geometry.
struct Target {
    std::string name;            // "card01" ... in file order
    size_t object = 0;           // index into dof_scene.objects
    int line = 0;                // where the card is declared
    double depth_m = 0;          // axial depth of its front face
    std::array<cv::Point2d, 4> corners;  // projected front-face corners, px, counter-clockwise on screen
    double value = 0;            // its emitted luminance (the plateau height)
    int side = 0;                // -1 in front of the plane of focus, +1 behind, 0 on it
    double predicted_coc_px = 0; // dof_coc_px for the lens and image size
    double margin_px = 0;        // smallest gap to another card's sharp image minus both blur radii
    double dark_band_px = -1;    // free background around it: gap to a neighbour minus 1.2x that
                                 // neighbour's blur reach (-1: no neighbour)
};

struct SceneInfo {
    std::string path;
    std::string name;            // file name without directory and .pov
    dof_scene *scene = nullptr;  // owned
    dof_camera camera{};
    int width = 0, height = 0;
    std::vector<Target> targets;
    ~SceneInfo();
    SceneInfo() = default;
    SceneInfo(const SceneInfo &) = delete;
    SceneInfo &operator=(const SceneInfo &) = delete;
};

// Reads `path` with libdof for a width x height image with the given
// Declare=Name=value overrides and finds its targets.  Throws
// std::runtime_error with a "file:line:column: message" text on failure.
std::unique_ptr<SceneInfo> load_scene(const std::string &path, int width, int height,
                                      const std::vector<std::string> &declares,
                                      const std::vector<std::string> &include_dirs);

// Problems that make a scene unmeasurable (no card, a card off-screen, cards
// whose blurs overlap): one sentence each, naming the target.
std::vector<std::string> check_targets(const SceneInfo &s);

} // namespace pc
