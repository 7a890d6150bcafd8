// exr_probe FILE NAME...: for each NAME, a channel of FILE (a line "NAME
// hash min max": an FNV-1a hash of its floats' bits, and their range), or,
// written @NAME, a double header attribute ("@NAME value").  Exit 1 when a
// channel cannot be read or an attribute is absent.  For the shell tests
// that compare doftrace's images channel by channel.
#include "exr_channels.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

int main(int argc, char **argv)
{
    if (argc < 3) {
        std::fprintf(stderr, "usage: exr_probe FILE NAME... (@NAME: a double attribute)\n");
        return 2;
    }
    int status = 0;
    for (int i = 2; i < argc; i++) {
        if (argv[i][0] == '@') {
            double v = pc::read_exr_double_attr(argv[1], argv[i] + 1);
            if (std::isnan(v)) {
                std::fprintf(stderr, "exr_probe: %s: no attribute %s\n", argv[1], argv[i] + 1);
                status = 1;
                continue;
            }
            std::printf("%s %.17g\n", argv[i], v);
            continue;
        }
        std::string why;
        cv::Mat m = pc::read_exr_channel(argv[1], argv[i], why);
        if (m.empty()) {
            std::fprintf(stderr, "exr_probe: %s: %s\n", argv[1], why.c_str());
            status = 1;
            continue;
        }
        uint64_t h = 1469598103934665603ull;
        float lo = INFINITY, hi = -INFINITY;
        for (int y = 0; y < m.rows; y++)
            for (int x = 0; x < m.cols; x++) {
                float f = m.at<float>(y, x);
                uint32_t b;
                std::memcpy(&b, &f, 4);
                for (int k = 0; k < 4; k++) {
                    h ^= (b >> (8 * k)) & 0xffu;
                    h *= 1099511628211ull;
                }
                lo = f < lo ? f : lo;
                hi = f > hi ? f : hi;
            }
        std::printf("%s %016llx %.9g %.9g\n", argv[i], (unsigned long long)h, lo, hi);
    }
    return status;
}
