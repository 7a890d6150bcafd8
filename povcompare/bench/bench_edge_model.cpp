// bench_edge_model: the cost of one value of the edge model (the blurred,
// pixel-filtered edge profile and its derivatives), which a fit evaluates
// about ten times for each of a few thousand pixels.  Part of `make bench`;
// prints a Markdown table on stdout.
#include "edgefit.hpp"
#include "kernel.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

int main()
{
    const double slant = 5 * 3.14159265358979323846 / 180;
    const cv::Point2d dir(std::cos(slant), std::sin(slant));
    struct Case {
        const char *name;
        pc::Kernel kernel;
        pc::PixelFilter filter;
    } cases[] = {
        {"disk, box filter", pc::Kernel::disk(), pc::PixelFilter::box()},
        {"hexagon, box filter", pc::Kernel::polygon(6, 0), pc::PixelFilter::box()},
    };
    std::printf("| edge model (R = 10 px) | us per value with derivatives |\n|---|---:|\n");
    for (const Case &c : cases) {
        const pc::EdgeModel m(c.kernel, c.filter, {dir.x, dir.y});
        const int n = 200000;
        double acc = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < n; ++i) acc += m.eval(-11 + 22.0 * i / n, 10).E;
        const double us = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n * 1e6;
        if (!(acc > 0)) {
            std::fprintf(stderr, "bench_edge_model: %s gave no light\n", c.name);
            return 1;
        }
        std::printf("| %s | %.3f |\n", c.name, us);
    }
    return 0;
}
