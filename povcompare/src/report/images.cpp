#include "report.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <unistd.h>
#include <vector>

namespace pc {
namespace report {

cv::Mat read_rgb(const std::string &path)
{
    setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
    cv::Mat m;
    try {
        m = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception &) {
        m.release();
    }
    if (m.empty())
        throw std::runtime_error(path + ": cannot be decoded as OpenEXR");
    cv::Mat f;
    m.convertTo(f, CV_32F);
    if (f.channels() == 1)
        cv::cvtColor(f, f, cv::COLOR_GRAY2BGR);
    else if (f.channels() == 4)
        cv::cvtColor(f, f, cv::COLOR_BGRA2BGR);
    else if (f.channels() != 3)
        throw std::runtime_error(path + ": has " + std::to_string(f.channels()) + " channels");
    cv::patchNaNs(f, 0);
    return f;
}

cv::Mat tone_map(const cv::Mat &lin)
{
    unsigned char lut[4097];
    for (int i = 0; i <= 4096; i++) {
        double v = i / 4096.0;
        double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
        lut[i] = (unsigned char)std::lround(255 * std::min(1.0, std::max(0.0, e)));
    }
    cv::Mat out(lin.size(), CV_8UC3);
    for (int y = 0; y < lin.rows; y++) {
        const float *s = lin.ptr<float>(y);
        unsigned char *d = out.ptr<unsigned char>(y);
        for (int x = 0; x < lin.cols * 3; x++) {
            double v = std::min(1.0f, std::max(0.0f, s[x]));
            // the sRGB curve is steep near 0: evaluate it exactly there
            d[x] = v < 0.05 ? (unsigned char)std::lround(
                                  255 * (v <= 0.0031308 ? 12.92 * v
                                                        : 1.055 * std::pow(v, 1 / 2.4) - 0.055))
                            : lut[(int)std::lround(v * 4096)];
        }
    }
    return out;
}

void write_png(const std::string &path, const cv::Mat &m)
{
    std::string tmp = path + ".tmp." + std::to_string(getpid()) + ".png";
    bool ok = false;
    try {
        ok = cv::imwrite(tmp, m);
    } catch (const cv::Exception &) {
        ok = false;
    }
    if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot write the PNG");
    }
}

DiffStats write_diff(const cv::Mat &a, const cv::Mat &b, double scale, const std::string &path)
{
    DiffStats st;
    if (a.size() != b.size()) {
        st.why = "the two renders differ in size (" + std::to_string(a.cols) + "x" +
                 std::to_string(a.rows) + " and " + std::to_string(b.cols) + "x" +
                 std::to_string(b.rows) + ")";
        return st;
    }
    cv::Mat d;
    cv::absdiff(a, b, d);
    std::vector<cv::Mat> ch;
    cv::split(d, ch);
    cv::Mat sum = ch[0] + ch[1] + ch[2];
    cv::Point at;
    cv::minMaxLoc(sum, nullptr, &st.max, nullptr, &at);
    st.max_x = at.x;
    st.max_y = at.y;
    st.mean = cv::mean(sum)[0];
    st.saturated = cv::countNonZero(sum * scale >= 1.0) / double(sum.total());
    cv::Mat out;
    sum.convertTo(out, CV_8U, 255.0 * scale);   // saturates at 255
    write_png(path, out);
    st.done = true;
    return st;
}

} // namespace report
} // namespace pc
