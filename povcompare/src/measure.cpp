#include "measure.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace pc {

PixelFilter parse_filter(const std::string &text)
{
    PixelFilter f;
    std::string err;
    if (!PixelFilter::parse(text, &f, &err))
        throw std::invalid_argument("--filter: " + err);
    return f;
}

// OpenCV reads EXR only when this is set before the first imread.
static void enable_exr() { setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0); }

bool exr_size(const std::string &path, int &w, int &h, std::string &why)
{
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        why = "cannot be opened: " + std::string(std::strerror(errno));
        return false;
    }
    unsigned char magic[4] = {0, 0, 0, 0};
    f.read(reinterpret_cast<char *>(magic), 4);
    if (f.gcount() != 4 || magic[0] != 0x76 || magic[1] != 0x2f || magic[2] != 0x31 ||
        magic[3] != 0x01) {
        why = "is not an OpenEXR file (no EXR magic number)";
        return false;
    }
    enable_exr();
    cv::Mat m;
    try {
        m = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception &e) {
        why = "cannot be decoded (truncated or corrupt OpenEXR?)";
        return false;
    }
    if (m.empty()) {
        why = "cannot be decoded (truncated or corrupt OpenEXR?)";
        return false;
    }
    w = m.cols;
    h = m.rows;
    return true;
}

cv::Mat read_luminance(const std::string &path, int width, int height)
{
    int w = 0, h = 0;
    std::string why;
    if (!exr_size(path, w, h, why))
        throw std::runtime_error(path + " " + why);
    enable_exr();
    cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (m.cols != width || m.rows != height)
        throw std::runtime_error(path + " is " + std::to_string(m.cols) + "x" +
                                 std::to_string(m.rows) + ", but the scene was read for " +
                                 std::to_string(width) + "x" + std::to_string(height));
    cv::Mat f;
    m.convertTo(f, CV_32F);
    std::vector<cv::Mat> ch;
    cv::split(f, ch);
    if (ch.size() < 3)
        return ch[0];
    // OpenCV orders channels B, G, R (and a 4th, alpha or Z, is ignored).
    cv::Mat lum = (ch[0] + ch[1] + ch[2]) / 3.0;
    cv::patchNaNs(lum, 0);   // a NaN would poison the fit; report it as dark
    return lum;
}

Kernel target_kernel(const SceneInfo &s, const Target &t)
{
    std::vector<Point> v = kernel_vertices(s.camera.lens, t.side);
    if (v.empty())
        return Kernel::disk();
    std::vector<cv::Point2d> cv_v;
    for (auto &p : v)
        cv_v.push_back({p.x, p.y});
    return Kernel::convex(cv_v);
}

std::vector<CardMeasurement> measure_image(const SceneInfo &s, const cv::Mat &lum,
                                           const PixelFilter &filter)
{
    std::vector<CardMeasurement> out;
    for (auto &t : s.targets) {
        CardMeasurement m;
        std::array<cv::Point2d, 4> c;
        for (int k = 0; k < 4; k++)
            c[k] = {t.corners[k].x, t.corners[k].y};
        double r_guess = 0.5 * t.predicted_coc_px;
        CardFit f = measure_card(lum, c, target_kernel(s, t), filter, r_guess, t.dark_band_px);
        m.ok = f.ok();
        m.R = f.R;
        m.coc_px = 2 * f.R;
        m.se_px = 2 * f.R_se;
        m.edges_used = f.edges_used;
        m.chi2 = f.chi2;
        if (!m.ok)
            m.note = t.name + ": " + (f.message.empty() ? status_string(f.status) : f.message);
        out.push_back(m);
    }
    return out;
}

std::vector<CardMeasurement> measure_image(const SceneInfo &s, const std::string &path,
                                           const PixelFilter &filter)
{
    return measure_image(s, read_luminance(path, s.width, s.height), filter);
}

} // namespace pc
