#include "card_measure.hpp"

#include "exr_channels.hpp"
#include "lens_kernel.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <openexr.h>
#include <stdexcept>
#include <sys/stat.h>

namespace pc {

PixelFilter parse_filter(const std::string &text)
{
    PixelFilter f;
    std::string err;
    if (!PixelFilter::parse(text, &f, &err))
        throw std::invalid_argument("--filter: " + err);
    return f;
}


// The largest image measured: doftrace's pixel cap (a corrupt header must
// not make OpenCV allocate gigabytes).
static const double max_pixels = 268435456.0;

static void quiet_exr(exr_const_context_t, exr_result_t, const char *) {}

// The size and first channel of an OpenEXR image whose every pixel chunk
// decodes; false and a reason otherwise.
static bool exr_probe(const std::string &path, int &w, int &h, std::string &first,
                      std::string &why)
{
    struct stat st;
    if (stat(path.c_str(), &st) != 0) {
        why = "cannot be opened: " + std::string(std::strerror(errno));
        return false;
    }
    if (S_ISDIR(st.st_mode)) {
        why = "is a directory, not an OpenEXR image";
        return false;
    }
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
    f.close();
    // The header and every pixel chunk through OpenEXRCore, quietly: OpenCV
    // prints its own lines for a broken file and reads a truncated one as
    // empty, without saying why.
    exr_context_t ctx = nullptr;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = quiet_exr;
    if (exr_start_read(&ctx, path.c_str(), &init) != EXR_ERR_SUCCESS) {
        why = "cannot be decoded: its OpenEXR header is truncated or corrupt";
        return false;
    }
    exr_attr_box2i_t dw;
    const exr_attr_chlist_t *chans = nullptr;
    if (exr_get_data_window(ctx, 0, &dw) != EXR_ERR_SUCCESS ||
        exr_get_channels(ctx, 0, &chans) != EXR_ERR_SUCCESS || !chans ||
        chans->num_channels < 1) {
        exr_finish(&ctx);
        why = "cannot be decoded: its OpenEXR header has no data window or channels";
        return false;
    }
    first = chans->entries[0].name.str;
    exr_finish(&ctx);
    double dwx = (double)dw.max.x - dw.min.x + 1, dwy = (double)dw.max.y - dw.min.y + 1;
    if (!(dwx >= 1 && dwy >= 1) || dwx * dwy > max_pixels) {
        why = "has an unusable size of " + std::to_string((long long)dwx) + " x " +
              std::to_string((long long)dwy) + " pixels (at most " +
              std::to_string((long long)max_pixels) + ")";
        return false;
    }
    std::string cwhy;
    if (read_exr_channel(path, first, cwhy).empty()) {
        why = "cannot be decoded: it " + cwhy;
        return false;
    }
    w = (int)dwx;
    h = (int)dwy;
    return true;
}

bool exr_size(const std::string &path, int &w, int &h, std::string &why)
{
    std::string first;
    return exr_probe(path, w, h, first, why);
}

// The channels are read through OpenEXRCore (exr_channels.cpp), not
// cv::imread: OpenCV prints its own lines for a broken file, reads a
// truncated or oversized one as an empty image without saying why, and
// reports a lack of memory the same way.  The luminance is the same
// expression on the same float values as before, (B + G + R) / 3, and a
// file without R, G and B is read as its one grey channel, as OpenCV did.
cv::Mat read_luminance(const std::string &path, int width, int height)
{
    int w = 0, h = 0;
    std::string why, first;
    if (!exr_probe(path, w, h, first, why))
        throw std::runtime_error(path + " " + why);
    if (w != width || h != height)
        throw std::runtime_error(path + " is " + std::to_string(w) + "x" + std::to_string(h) +
                                 ", but the scene was read for " + std::to_string(width) +
                                 "x" + std::to_string(height));
    try {
        std::string wr, wg, wb;
        cv::Mat r = read_exr_channel(path, "R", wr);
        cv::Mat g = read_exr_channel(path, "G", wg);
        cv::Mat b = read_exr_channel(path, "B", wb);
        if (r.empty() && g.empty() && b.empty()) {
            cv::Mat y = read_exr_channel(path, first, why);
            if (y.empty())
                throw std::runtime_error(path + " " + why);
            return y;
        }
        if (r.empty() || g.empty() || b.empty())
            throw std::runtime_error(path + " " + (r.empty() ? wr : g.empty() ? wg : wb));
        cv::Mat lum = (b + g + r) / 3.0;
        cv::patchNaNs(lum, 0);   // a NaN would poison the fit; report it as dark
        return lum;
    } catch (const std::bad_alloc &) {
        throw std::runtime_error(path + ": out of memory while reading the image");
    } catch (const cv::Exception &e) {
        if (e.code == cv::Error::StsNoMem)
            throw std::runtime_error(path + ": out of memory while reading the image");
        throw std::runtime_error(path + ": cannot read the image: " + e.err);
    }
}

std::vector<CardMeasurement> measure_image(const SceneInfo &s, const cv::Mat &lum,
                                           const PixelFilter &filter)
{
    std::vector<CardMeasurement> out;
    for (auto &t : s.targets) {
        CardMeasurement m;
        double r_guess = 0.5 * t.predicted_coc_px;
        CardFit f = measure_card(lum, t.corners, imaged_kernel(s.camera.lens, t.side), filter,
                                 r_guess, t.dark_band_px);
        m.ok = f.ok();
        m.R = f.R;
        m.coc_px = 2 * f.R;
        m.se_px = 2 * f.R_se;
        m.coc_sq_se_px2 = 4 * f.R2_se;
        m.edges_used = f.edges_used;
        m.chi2 = f.chi2;
        if (!m.ok)
            m.note = t.name + ": " + (f.message.empty() ? status_string(f.status) : f.message);
        out.push_back(m);
    }
    return out;
}

std::vector<CardSpec> card_specs(const SceneInfo &s)
{
    std::vector<CardSpec> v;
    dof_lens turned = s.camera.lens;
    const bool polygon = turned.aperture == DOF_APERTURE_POLYGON && turned.blades >= 3;
    if (polygon)
        turned.rotation += M_PI / turned.blades;
    for (auto &t : s.targets) {
        CardSpec c;
        c.name = t.name;
        c.corners = t.corners;
        c.kernel = imaged_kernel(s.camera.lens, t.side);
        if (polygon)
            c.turned = imaged_kernel(turned, t.side);
        c.predicted_coc_px = t.predicted_coc_px;
        c.dark_band = t.dark_band_px;
        v.push_back(c);
    }
    return v;
}

std::vector<CardMeasurement> measure_image(const SceneInfo &s, const std::string &path,
                                           const PixelFilter &filter)
{
    return measure_image(s, read_luminance(path, s.width, s.height), filter);
}

} // namespace pc
