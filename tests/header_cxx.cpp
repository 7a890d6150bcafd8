// The public headers compile as C++17 and link against the C library.
#include "dof.h"
#include "dof_scene.h"

#include <cmath>
#include <cstdio>
#include <cstring>

int main()
{
    dof_lens lens{};
    lens.focal_length = 0.050;
    lens.f_number = 3.5;
    lens.focus_distance = 0.5;
    dof_camera_desc desc{};
    desc.lens = lens;
    desc.width = 64;
    desc.height = 48;
    desc.look_at.z = 1;
    dof_camera cam;
    if (dof_camera_init(&cam, &desc) != DOF_OK) {
        std::fprintf(stderr, "header_cxx: camera rejected\n");
        return 1;
    }
    dof_ray r = dof_camera_ray(&cam, 32, 24, 0.5, 0.5);
    double c = dof_coc_px(&lens, 1.0, 64, 48);
    if (!(std::fabs(r.dir.z - 1) < 1e-12) || !(c > 0)) {
        std::fprintf(stderr, "header_cxx: unexpected values\n");
        return 1;
    }

    static const char text[] = "sphere { <0, 0, 2>, 0.5 }";
    dof_scene *scene = nullptr;
    dof_error err{};
    if (dof_scene_parse("cxx.pov", text, std::strlen(text), nullptr, &scene, &err) != DOF_OK) {
        char line[1100];
        dof_error_format(&err, line, sizeof line);
        std::fprintf(stderr, "header_cxx: %s\n", line);
        return 1;
    }
    dof_hit_info hit{};
    dof_ray axis{};
    axis.dir.z = 1;
    bool ok = dof_scene_object_count(scene) == 1 && dof_scene_intersect(scene, &axis, 0, &hit) &&
              std::fabs(hit.t - 1.5) < 1e-12;
    dof_scene_free(scene);
    if (!ok) {
        std::fprintf(stderr, "header_cxx: unexpected scene\n");
        return 1;
    }
    std::printf("header_cxx: dof.h and dof_scene.h compile and link as C++\n");
    return 0;
}
