// povcompare parity: do both renderers draw the same picture?
//
// Pinhole parity: the scene rendered with a pinhole (DOF_FNumber=0) by POV-Ray
// (no anti-aliasing: one ray through each pixel centre) and by libdof with
// the point filter (the same rays), compared by PSNR over the pixels away
// from silhouettes.  Silhouette pixels come from libdof's id channel (what
// the pixel-centre ray hits: object and face): a pixel whose 3x3
// neighbourhood holds another surface (or a hit next to a miss) is left out,
// with a one-pixel margin; there a ray grazes an edge or a crease and the two
// renderers' rounding can pick different surfaces.
//
// Blur parity (--blur): the scene as declared, with focal blur, in both
// renderers: the image means must agree (defocus moves light, it does not
// create or destroy it) and so must every card's measured blur.
#include "args.hpp"
#include "card_measure.hpp"
#include "commands.hpp"
#include "exr_channels.hpp"
#include "run.hpp"
#include "scene_info.hpp"
#include "table.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace pc {

struct ParityResult {
    double psnr_db = 0;       // over kept pixels, peak 1
    double max_abs = 0;       // largest |difference| over kept pixels
    double kept_fraction = 0; // pixels compared / all pixels
    double mean_libdof = 0, mean_povray = 0;
};

static cv::Mat read_rgbz(const std::string &path, int w, int h)
{
    setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
    std::string why;
    int iw = 0, ih = 0;
    if (!exr_size(path, iw, ih, why))
        throw std::runtime_error(path + " " + why);
    cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (m.cols != w || m.rows != h)
        throw std::runtime_error(path + ": unexpected size");
    cv::Mat f;
    m.convertTo(f, CV_32F);
    return f;
}

// Pixels to leave out: another surface in the 3x3 neighbourhood, dilated by 1.
static cv::Mat silhouettes(const cv::Mat &id)
{
    cv::Mat edge(id.size(), CV_8U, cv::Scalar(0));
    for (int y = 0; y < id.rows; y++)
        for (int x = 0; x < id.cols; x++) {
            float a = id.at<float>(y, x);
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int yy = y + dy, xx = x + dx;
                    if (yy >= 0 && xx >= 0 && yy < id.rows && xx < id.cols &&
                        id.at<float>(yy, xx) != a)
                        edge.at<uchar>(y, x) = 255;
                }
        }
    cv::dilate(edge, edge, cv::Mat::ones(3, 3, CV_8U));
    return edge;
}

static ParityResult compare_images(const cv::Mat &lib, const cv::Mat &pov, const cv::Mat *skip)
{
    ParityResult r;
    double se = 0, n = 0, sl = 0, sp = 0;
    for (int y = 0; y < lib.rows; y++)
        for (int x = 0; x < lib.cols; x++) {
            const float *a = lib.ptr<float>(y) + x * lib.channels();
            const float *b = pov.ptr<float>(y) + x * pov.channels();
            for (int c = 0; c < 3; c++) {
                sl += a[c];
                sp += b[c];
            }
            if (skip && skip->at<uchar>(y, x))
                continue;
            for (int c = 0; c < 3; c++) {
                double d = (double)a[c] - (double)b[c];
                if (!std::isfinite(d))
                    d = 1e3;   // a NaN or inf counts as a gross error
                se += d * d;
                r.max_abs = std::max(r.max_abs, std::fabs(d));
            }
            n += 3;
        }
    double mse = n > 0 ? se / n : 0;
    // No pixel compared is no evidence: NaN, which fails any --min-psnr.
    r.psnr_db = n == 0 ? NAN : mse > 0 ? 10 * std::log10(1.0 / mse) : INFINITY;
    r.kept_fraction = n / 3 / (double)(lib.rows * lib.cols);
    r.mean_libdof = sl / (3.0 * lib.rows * lib.cols);
    r.mean_povray = sp / (3.0 * lib.rows * lib.cols);
    return r;
}

int cmd_parity(int argc, char **argv)
{
    std::vector<std::string> scenes, include_dirs;
    std::string povray = "povray", doftrace, out = "/tmp";
    int w = 320, h = 240, threads = 2, spp = 0;   // spp 0: the scene's DOF_Samples
    double min_psnr = -1, mean_tol = -1;          // < 0: not checked
    // The least fraction of the pixels the PSNR must cover: silhouettes and
    // creases are left out, and a PSNR over a few pixels says little.
    double min_fraction = 0.5;
    // |libdof - POV-Ray| <= A x the difference's standard error (both fits'
    // se combined) + B x predicted CoC
    Tolerance blur_tol;
    bool blur = false;
    Args a(argc, argv);
    while (a.next()) {
        if (a.is("--size"))
            a.size(w, h);
        else if (a.is("--blur"))
            blur = true;
        else if (a.is("--min-psnr"))
            min_psnr = a.number(0, false);
        else if (a.is("--min-fraction"))
            min_fraction = a.number(0, false);
        else if (a.is("--mean-tolerance"))
            mean_tol = a.number(0, false);
        else if (a.is("--blur-tolerance"))
            blur_tol = a.tolerance();
        else if (a.is("--spp"))
            spp = a.integer(1, DOF_MAX_SAMPLES);
        else if (a.is("--threads"))
            threads = a.integer(1, 256);
        else if (a.is("--povray"))
            povray = a.text("a path");
        else if (a.is("--doftrace"))
            doftrace = a.text("a path");
        else if (a.is("--out"))
            out = a.text("a directory");
        else if (a.is("-L"))
            include_dirs.push_back(a.text("a directory"));
        else if (a.is_option())
            a.unknown();
        else
            scenes.push_back(a.arg());
    }
    if (scenes.empty()) {
        std::cerr << "povcompare: parity needs at least one scene\n";
        return 2;
    }
    if (doftrace.empty())
        doftrace = program_dir() + "/doftrace";
    std::string pov = find_executable(povray);
    if (pov.empty()) {
        std::cerr << "povcompare: POV-Ray ('" << povray << "') was not found; install Debian's povray or pass --povray PATH\n";
        return 2;
    }
    bool ok = true;
    std::cout << (blur ? "| scene | mean libdof | mean POV-Ray | rel. diff | worst card blur diff (px) | cards |\n|---|---:|---:|---:|---:|---:|\n"
                       : "| scene | PSNR (dB) | max abs diff | pixels compared |\n|---|---:|---:|---:|\n");
    for (auto &scene : scenes) {
        std::string name = scene.substr(scene.find_last_of('/') + 1);
        std::vector<std::string> incs = include_dirs;
        incs.push_back(scene.substr(0, scene.find_last_of('/') == std::string::npos ? 0 : scene.find_last_of('/')));
        if (incs.back().empty())
            incs.back() = ".";
        RenderSpec rs;
        rs.scene = scene;
        rs.width = w;
        rs.height = h;
        rs.threads = threads;
        rs.include_dirs = incs;
        if (!blur) {
            rs.declares = {"DOF_Pinhole=1"};
            rs.spp = 1;
            rs.extra = "--filter point";
        } else {
            rs.spp = spp;
        }
        std::string base = out + "/parity-" + name + (blur ? "-blur" : "-pinhole");
        rs.out_exr = base + "-libdof.exr";
        RunResult rl = render_libdof(doftrace, rs);
        if (rl.status != 0) {
            std::cerr << "povcompare: doftrace failed on " << scene << ":\n" << rl.log << "\n";
            return 2;
        }
        rs.out_exr = base + "-povray.exr";
        if (!blur)
            rs.spp = 0;   // POV-Ray: no focal blur at all with a pinhole
        RunResult rp = render_povray(pov, rs);
        if (rp.status != 0) {
            std::cerr << "povcompare: POV-Ray failed on " << scene << ":\n" << rp.log << "\n";
            return 2;
        }
        cv::Mat lib = read_rgbz(base + "-libdof.exr", w, h);
        cv::Mat pv = read_rgbz(base + "-povray.exr", w, h);
        if (!blur) {
            std::string why;
            cv::Mat id = read_exr_channel(base + "-libdof.exr", "id", why);
            if (id.empty()) {
                std::cerr << "povcompare: " << base << "-libdof.exr " << why << "\n";
                return 2;
            }
            cv::Mat skip = silhouettes(id);
            ParityResult r = compare_images(lib, pv, &skip);
            std::string psnr = std::isnan(r.psnr_db) ? "no pixels compared"
                               : std::isinf(r.psnr_db) ? "identical"
                                                       : fmt(r.psnr_db, 1);
            std::cout << "| " << name << " | " << psnr << " | " << fmt(r.max_abs, 5) << " | "
                      << fmt(100 * r.kept_fraction, 1) << " % |\n";
            if (min_psnr >= 0 && !(r.psnr_db >= min_psnr))
                ok = false;
            if (!(r.kept_fraction >= min_fraction)) {
                std::cerr << "povcompare: " << name << ": only " << fmt(100 * r.kept_fraction, 1)
                          << " % of the pixels are away from silhouettes (--min-fraction "
                          << min_fraction << ")\n";
                ok = false;
            }
        } else {
            ParityResult r = compare_images(lib, pv, nullptr);
            double rel = std::fabs(r.mean_libdof - r.mean_povray) /
                         std::max(1e-30, std::fabs(r.mean_povray));
            std::unique_ptr<SceneInfo> s;
            try {
                s = load_scene(scene, w, h, {}, incs);
            } catch (const std::exception &e) {
                std::cerr << "povcompare: " << e.what() << "\n";
                return 2;
            }
            auto ml = measure_image(*s, base + "-libdof.exr", PixelFilter::box());
            auto mp = measure_image(*s, base + "-povray.exr", PixelFilter::box());
            double worst = 0;
            bool blur_ok = true;
            for (size_t i = 0; i < ml.size(); i++) {
                if (!ml[i].ok || !mp[i].ok) {
                    worst = INFINITY;
                    blur_ok = false;
                    continue;
                }
                double d = std::fabs(ml[i].coc_px - mp[i].coc_px);
                worst = std::max(worst, d);
                double se = std::sqrt(ml[i].se_px * ml[i].se_px + mp[i].se_px * mp[i].se_px);
                if (blur_tol.set &&
                    !(d <= blur_tol.a * se + blur_tol.b * s->targets[i].predicted_coc_px)) {
                    blur_ok = false;
                    std::cerr << "povcompare: " << name << ": " << s->targets[i].name
                              << ": libdof " << fmt(ml[i].coc_px, 3) << " px, POV-Ray "
                              << fmt(mp[i].coc_px, 3) << " px (predicted "
                              << fmt(s->targets[i].predicted_coc_px, 3) << ", se of the difference "
                              << fmt(se, 3) << " px)\n";
                }
            }
            std::cout << "| " << name << " | " << fmt(r.mean_libdof, 6) << " | "
                      << fmt(r.mean_povray, 6) << " | " << fmt(rel, 5) << " | "
                      << (std::isfinite(worst) ? fmt(worst, 3) : "fit failed") << " | "
                      << ml.size() << " |\n";
            if (mean_tol >= 0 && !(rel <= mean_tol))
                ok = false;
            if (!blur_ok)
                ok = false;
        }
    }
    return ok ? 0 : 1;
}

} // namespace pc
