#include "lens_kernel.hpp"

#include <cmath>
#include <vector>

namespace pc {

Kernel imaged_kernel(const dof_lens &lens, int side)
{
    if (lens.aperture == DOF_APERTURE_DISK)
        return Kernel::disk();
    std::vector<cv::Point2d> on_lens;
    if (lens.aperture == DOF_APERTURE_SQUARE) {
        double c = std::cos(lens.rotation), s = std::sin(lens.rotation);
        const double sq[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
        for (auto &p : sq)
            on_lens.emplace_back(c * p[0] - s * p[1], s * p[0] + c * p[1]);
    } else {
        for (int i = 0; i < lens.blades; i++) {
            double a = lens.rotation + 2 * M_PI * i / lens.blades;
            on_lens.emplace_back(std::cos(a), std::sin(a));
        }
    }
    std::vector<cv::Point2d> v;
    for (auto &p : on_lens)
        v.push_back(side < 0 ? cv::Point2d(-p.x, p.y) : cv::Point2d(p.x, -p.y));
    return Kernel::convex(v);
}

} // namespace pc
