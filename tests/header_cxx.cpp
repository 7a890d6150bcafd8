// The public header compiles as C++17 and links against the C library.
#include "dof.h"

#include <cmath>
#include <cstdio>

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
    std::printf("header_cxx: dof.h compiles and links as C++\n");
    return 0;
}
