#include "reference.hpp"

#include "lens_kernel.hpp"
#include "synth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pc {

cv::Mat exact_reference(const SceneInfo &s)
{
    cv::Mat ref(s.height, s.width, CV_32F, cv::Scalar(0));
    for (auto &t : s.targets) {
        double R = 0.5 * t.predicted_coc_px;
        Kernel k = imaged_kernel(s.camera.lens, t.side);
        double reach = k.max_radius() * R + 3;
        double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
        for (auto &c : t.corners) {
            x0 = std::min(x0, c.x);
            y0 = std::min(y0, c.y);
            x1 = std::max(x1, c.x);
            y1 = std::max(y1, c.y);
        }
        int ix0 = std::max(0, (int)std::floor(x0 - reach)), iy0 = std::max(0, (int)std::floor(y0 - reach));
        int ix1 = std::min(s.width, (int)std::ceil(x1 + reach)),
            iy1 = std::min(s.height, (int)std::ceil(y1 + reach));
        if (ix1 <= ix0 || iy1 <= iy0)
            continue;
        SynthScene sc;
        sc.size = cv::Size(ix1 - ix0, iy1 - iy0);
        Card card;
        for (auto &c : t.corners)
            card.corners.push_back({c.x - ix0, c.y - iy0});
        card.value = t.value;
        sc.cards.push_back(card);
        cv::Mat img = render_exact(sc, k, R);
        if (img.empty())
            throw std::runtime_error(s.name + ": cannot build the exact reference of " + t.name);
        cv::Mat f;
        img.convertTo(f, CV_32F);
        cv::Mat roi = ref(cv::Rect(ix0, iy0, ix1 - ix0, iy1 - iy0));
        roi += f;
    }
    return ref;
}

cv::Mat squared_error(const cv::Mat &a, const cv::Mat &b)
{
    cv::Mat d;
    cv::subtract(a, b, d, cv::noArray(), CV_64F);
    return d.mul(d);
}

double rmse(const cv::Mat &a, const cv::Mat &b)
{
    return std::sqrt(cv::mean(squared_error(a, b))[0]);
}

bool has_exact_reference(const SceneInfo &s)
{
    dof_rgb bg = dof_scene_background(s.scene);
    return !s.targets.empty() && s.targets.size() == dof_scene_object_count(s.scene) &&
           dof_scene_light_count(s.scene) == 0 && bg.r == 0 && bg.g == 0 && bg.b == 0 &&
           check_targets(s).empty();
}

} // namespace pc
