// Tests of what `povcompare measure` says about another renderer's image
// (diagnose.hpp) on exact synthetic images (synth.hpp) of four slanted
// cards blurred by 3 to 15 px through a five-blade aperture: the right
// image passes every check; mirrored, flipped, shifted by 1 px, and with
// the aperture turned by 180/5 = 36 deg, each is reported as such.  One
// line a test, then "measure tests: N passed, M failed".
#include "diagnose.hpp"
#include "kernel.hpp"
#include "synth.hpp"

#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tally.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSlant = 5 * kPi / 180;
constexpr double kRot = 0.2;  // rad: the aperture's rotation as imaged

struct Layout {
    cv::Point2d centre;
    double R;  // px, circumradius of the imaged polygon
};
const Layout kCards[] = {{{120.3, 130.6}, 3}, {{330.2, 150.4}, 8}, {{560.7, 300.1}, 15}, {{200.4, 360.8}, 4}};
const cv::Size kSize(800, 500);

std::vector<pc::CardSpec> specs()
{
    std::vector<pc::CardSpec> v;
    int i = 0;
    for (const Layout& l : kCards) {
        pc::CardSpec c;
        c.name = "card" + std::to_string(++i);
        const std::vector<cv::Point2d> q = pc::slanted_rect(l.centre, 2 * l.R + 40, 2 * l.R + 110, kSlant);
        for (int k = 0; k < 4; ++k) c.corners[k] = q[k];
        c.kernel = pc::Kernel::polygon(5, kRot);
        c.turned = pc::Kernel::polygon(5, kRot + kPi / 5);
        c.predicted_coc_px = 2 * l.R;
        v.push_back(c);
    }
    return v;
}

// The exact image, each card rendered alone at its own blur and summed,
// through `kernel`, shifted by `shift` px, with `filter`.
cv::Mat render(const pc::Kernel& kernel, cv::Point2d shift, const pc::PixelFilter& filter)
{
    cv::Mat sum(kSize, CV_32F, cv::Scalar(0));
    for (const Layout& l : kCards) {
        pc::SynthScene s;
        s.size = kSize;
        s.cards.push_back({pc::slanted_rect(l.centre + shift, 2 * l.R + 40, 2 * l.R + 110, kSlant), 1.0});
        sum += pc::render_exact(s, kernel, l.R, filter, 4);
    }
    return sum;
}

bool all_agree(const pc::Diagnosis& d)
{
    for (const pc::CardCheck& c : d.cards) {
        if (!c.fit.ok()) return false;
        for (const pc::EdgeCheck& e : c.edges)
            if (!e.agrees) return false;
    }
    return true;
}

std::string readings(const pc::Diagnosis& d)
{
    std::string s;
    char b[64];
    for (const pc::CardCheck& c : d.cards) {
        std::snprintf(b, sizeof b, "%s%.3f", s.empty() ? "" : " ", 2 * c.fit.R);
        s += b;
    }
    return s;
}

}  // namespace

int main()
{
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<pc::CardSpec> cards = specs();
    const pc::PixelFilter box = pc::PixelFilter::box();
    const pc::Kernel right = pc::Kernel::polygon(5, kRot);
    const cv::Mat good = render(right, {0, 0}, box);

    {
        const pc::Diagnosis d = pc::diagnose(good, cards, box, "box", 0.1, 0.01);
        report(d.geometry.empty() && d.rotation.empty() && d.hints.empty() && all_agree(d), "right_image_passes",
               "CoC %s px (predicted 6 16 30 8); shift (%+.3f, %+.3f) px; geometry \"%s\", rotation \"%s\"",
               readings(d).c_str(), d.shift_x, d.shift_y, d.geometry.c_str(), d.rotation.c_str());
    }
    struct Flip {
        int code;
        const char* name;
        const char* words;
    };
    for (const Flip& f : {Flip{1, "mirrored_reported", "the image looks mirrored left-right"},
                          Flip{0, "flipped_reported", "the image looks flipped top-bottom"}}) {
        cv::Mat img;
        cv::flip(good, img, f.code);
        const pc::Diagnosis d = pc::diagnose(img, cards, box, "box", 0.1, 0.01);
        report(d.geometry == f.words, f.name, "\"%s\"", d.geometry.c_str());
    }
    {
        const cv::Mat img = render(right, {1, 0}, box);
        const pc::Diagnosis d = pc::diagnose(img, cards, box, "box", 0.1, 0.01);
        report(d.geometry.rfind("the image looks shifted by (+1.0", 0) == 0 && std::fabs(d.shift_x - 1) < 0.05 &&
                   std::fabs(d.shift_y) < 0.05,
               "shift_1px_reported", "\"%s\" (fitted %+.4f, %+.4f px)", d.geometry.c_str(), d.shift_x, d.shift_y);
        const cv::Mat img2 = render(right, {0, -1}, box);
        const pc::Diagnosis d2 = pc::diagnose(img2, cards, box, "box", 0.1, 0.01);
        report(d2.geometry.rfind("the image looks shifted by (+0.00, -1.0", 0) == 0, "shift_up_1px_reported",
               "\"%s\"", d2.geometry.c_str());
    }
    {
        const cv::Mat img = render(pc::Kernel::polygon(5, kRot + kPi / 5), {0, 0}, box);
        const pc::Diagnosis d = pc::diagnose(img, cards, box, "box", 0.1, 0.01);
        int card_fail = 0;
        for (size_t i = 0; i < d.cards.size(); ++i)
            card_fail += !pc::reading_agrees(2 * d.cards[i].fit.R, 4 * d.cards[i].fit.R2_se,
                                             cards[i].predicted_coc_px, 0.1, 0.01);
        report(d.rotation.rfind("wrong aperture rotation", 0) == 0 && d.geometry.empty(), "turned_polygon_reported",
               "card CoC %s px (%d of 4 cards off on the average); \"%s\"", readings(d).c_str(), card_fail,
               d.rotation.c_str());
    }
    {
        // A Gaussian-filtered image measured as a box: the near-focus card
        // reads too large and the hint names the filter; measured with the
        // right filter, no hint.
        const pc::PixelFilter pbrt = pc::PixelFilter::truncated_gaussian(0.5, 1.5);
        const cv::Mat img = render(right, {0, 0}, pbrt);
        const pc::Diagnosis right_f = pc::diagnose(img, cards, pbrt, "pbrt", 0.1, 0.01);
        report(right_f.geometry.empty() && right_f.rotation.empty() && right_f.hints.empty() && all_agree(right_f),
               "pbrt_filter_image_passes", "CoC %s px", readings(right_f).c_str());
    }
    {
        // In-focus cards (R = 0.4 px) under pbrt's filter, measured with the box.
        const pc::PixelFilter pbrt = pc::PixelFilter::truncated_gaussian(0.5, 1.5);
        cv::Mat sum(kSize, CV_32F, cv::Scalar(0));
        std::vector<pc::CardSpec> near = cards;
        for (size_t i = 0; i < near.size(); ++i) {
            pc::SynthScene s;
            s.size = kSize;
            s.cards.push_back({pc::slanted_rect(kCards[i].centre, 2 * kCards[i].R + 40, 2 * kCards[i].R + 110, kSlant),
                               1.0});
            sum += pc::render_exact(s, right, 0.4, pbrt, 16);
            near[i].predicted_coc_px = 0.8;
        }
        const pc::Diagnosis d = pc::diagnose(sum, near, box, "box", 0.1, 0.01);
        std::string named;
        for (const std::string& h : d.hints)
            if (h.find("wider than --filter box") != std::string::npos) named = h;
        report(!named.empty(), "filter_mismatch_named", "CoC %s px (predicted 0.8); \"%s\"", readings(d).c_str(),
               named.c_str());
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("measure tests: %d passed, %d failed (%.1f s)\n", g_passed, g_failed, sec);
    return g_failed == 0 ? 0 : 1;
}
