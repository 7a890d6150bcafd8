#include "diagnose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pc {

namespace {

// An edge is found where the scene puts it when its fit converged, its
// bright side is the card's, and it sits within 2 px + 0.2 R of the
// projected line (a wrong blur can move the fitted line by a fraction of R;
// a mirrored or flipped image moves it by the card's distance from the
// image's axis, or loses it).
bool edge_found(const EdgeFit& e, double R)
{
    return e.ok() && e.hi > e.lo && std::fabs(e.delta) <= 2 + 0.2 * R;
}

std::vector<CardFit> fit_all(const cv::Mat& img, const std::vector<CardSpec>& cards, const PixelFilter& f,
                             bool turned)
{
    std::vector<CardFit> out;
    for (const CardSpec& c : cards)
        out.push_back(measure_card(img, c.corners, turned ? c.turned : c.kernel, f, 0.5 * c.predicted_coc_px,
                                   c.dark_band));
    return out;
}

struct Placement {
    double found = 0;        // fraction of edges found
    double median_delta = 0; // px, over the found edges
};

Placement placement(const std::vector<CardFit>& fits, const std::vector<CardSpec>& cards)
{
    Placement p;
    std::vector<double> d;
    int n = 0;
    for (size_t i = 0; i < fits.size(); ++i)
        for (const EdgeFit& e : fits[i].edges) {
            ++n;
            if (edge_found(e, 0.5 * cards[i].predicted_coc_px)) d.push_back(std::fabs(e.delta));
        }
    p.found = n ? static_cast<double>(d.size()) / n : 0;
    if (!d.empty()) {
        std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
        p.median_delta = d[d.size() / 2];
    }
    return p;
}

std::string px2(double x, double y)
{
    char b[96];
    std::snprintf(b, sizeof b, "(%+.2f, %+.2f) px", x, y);
    return b;
}

EdgeCheck edge_check(const EdgeFit& e, double p, double a, double b)
{
    EdgeCheck c;
    c.ok = e.ok();
    c.coc_px = 2 * e.R;
    c.coc_sq_se = 4 * e.R2_se_hc;
    c.agrees = c.ok && reading_agrees(c.coc_px, c.coc_sq_se, p, a, b);
    return c;
}

// The likely cause of a failed card fit, from its edges' last iterates.
std::string failure_cause(const CardFit& f, double R_pred)
{
    int flat = 0, wide = 0, sharp = 0, few = 0;
    for (const EdgeFit& e : f.edges) {
        if (e.ok()) continue;
        if (e.status == FitStatus::flat) ++flat;
        if (e.status == FitStatus::too_few_pixels) ++few;
        if (e.status == FitStatus::not_converged || e.status == FitStatus::singular) {
            if (std::fabs(e.R) > 1.5 * R_pred + 2) ++wide;
            else if (std::fabs(e.R) < 0.5 * R_pred - 2) ++sharp;
        }
    }
    if (wide)
        return "no convergence: the image's edge is much wider than predicted -- a wrong pixel filter or aperture?";
    if (sharp)
        return "no convergence: the image's edge is much sharper than predicted -- a wrong focus, aperture or "
               "f-number?";
    if (flat)
        return "no edge where the card should be -- is the image mirrored, flipped, shifted or cropped, or the "
               "card hidden?";
    if (few) return "too few pixels around the card's edges inside the image";
    return f.message.empty() ? status_string(f.status) : f.message;
}

}  // namespace

bool reading_agrees(double c, double se_sq, double p, double a, double b)
{
    if (!std::isfinite(c)) return false;
    if (std::fabs(c - p) <= a + b * p) return true;
    if (!(se_sq > 0) || !std::isfinite(se_sq)) return false;
    return std::fabs(c * std::fabs(c) - p * std::fabs(p)) / se_sq <= 3;
}

Diagnosis diagnose(const cv::Mat& image, const std::vector<CardSpec>& cards, const PixelFilter& filter,
                   const std::string& filter_text, double a, double b)
{
    Diagnosis d;
    const std::vector<CardFit> fits = fit_all(image, cards, filter, false);
    bool all_agree = true;
    for (size_t i = 0; i < cards.size(); ++i) {
        CardCheck c;
        c.fit = fits[i];
        const double p = cards[i].predicted_coc_px;
        for (int k = 0; k < 4; ++k) c.edges[k] = edge_check(fits[i].edges[k], p, a, b);
        if (!c.fit.ok()) c.cause = failure_cause(c.fit, 0.5 * p);
        const double card_sq_se = 4 * c.fit.R2_se;
        if (!c.fit.ok() || !reading_agrees(2 * c.fit.R, card_sq_se, p, a, b)) all_agree = false;
        d.cards.push_back(c);
    }

    // Geometry: the image as given, and, unless it plainly fits, mirrored,
    // flipped and both; the one whose edges sit where the camera puts them
    // names what happened.
    const Placement id = placement(fits, cards);
    if (id.found < 0.9 || !all_agree) {
        const int codes[3] = {1, 0, -1};
        const char* words[3] = {"the image looks mirrored left-right", "the image looks flipped top-bottom",
                                "the image looks turned by 180 deg (mirrored left-right and flipped top-bottom)"};
        int best = -1;
        Placement bp = id;
        for (int h = 0; h < 3; ++h) {
            cv::Mat g;
            cv::flip(image, g, codes[h]);
            const Placement p = placement(fit_all(g, cards, filter, false), cards);
            const bool better = p.found > bp.found + 0.15 ||
                                (p.found >= bp.found && p.median_delta < 0.5 * bp.median_delta - 0.1);
            if (p.found >= 0.75 && better) {
                best = h;
                bp = p;
            }
        }
        if (best >= 0) {
            d.geometry = words[best];
            return d;
        }
        if (id.found < 0.75) {
            char s[200];
            std::snprintf(s, sizeof s,
                          "the cards are not where the scene's camera puts them: %.0f %% of their edges found -- "
                          "another camera, field of view, image orientation or crop?",
                          100 * id.found);
            d.geometry = s;
            return d;
        }
    }

    // Shift: every found edge's offset toward its bright side is the image
    // content's shift t along its normal, delta = t . n; least squares for
    // t, reported when it is at least 0.25 px and explains the offsets.
    {
        double A00 = 0, A01 = 0, A11 = 0, g0 = 0, g1 = 0;
        std::vector<std::pair<cv::Point2d, double>> obs;
        for (size_t i = 0; i < fits.size(); ++i)
            for (const EdgeFit& e : fits[i].edges)
                if (edge_found(e, 0.5 * cards[i].predicted_coc_px)) {
                    const cv::Point2d n = e.normal;
                    A00 += n.x * n.x;
                    A01 += n.x * n.y;
                    A11 += n.y * n.y;
                    g0 += n.x * e.delta;
                    g1 += n.y * e.delta;
                    obs.push_back({n, e.delta});
                }
        const double det = A00 * A11 - A01 * A01;
        if (obs.size() >= 4 && det > 1e-6 * (A00 + A11) * (A00 + A11)) {
            const double tx = (A11 * g0 - A01 * g1) / det, ty = (A00 * g1 - A01 * g0) / det;
            double rss = 0;
            for (auto& o : obs) {
                const double r = o.second - (tx * o.first.x + ty * o.first.y);
                rss += r * r;
            }
            const double rms = std::sqrt(rss / obs.size()), t = std::hypot(tx, ty);
            d.shift_x = tx;
            d.shift_y = ty;
            if (t >= 0.25 && rms <= std::max(0.15, 0.35 * t)) d.geometry = "the image looks shifted by " + px2(tx, ty);
        }
    }

    // Orientation.  Turning an N-blade polygon by 180/N deg is, for odd N,
    // a point reflection: each edge's profile is mirrored, and its width
    // (the aperture's projection on the edge's normal) stays the same, so
    // neither the per-edge nor the averaged blur need move.  The profile's
    // shape does: every card with a polygon aperture blurred by at least
    // 2 px is fitted with the aperture turned as well, and a turned fit
    // whose residual sum of squares is lower by more than 25 residual
    // variances (a likelihood-ratio test far beyond chance) names the
    // rotation.  Edges that disagree with the prediction are counted too.
    {
        int bad = 0, cards_bad = 0;
        std::vector<size_t> idx;
        for (size_t i = 0; i < cards.size(); ++i) {
            int nb = 0;
            for (const EdgeCheck& e : d.cards[i].edges) nb += e.ok && !e.agrees;
            bad += nb;
            cards_bad += nb > 0;
            if (!cards[i].turned.vertices.empty() && cards[i].predicted_coc_px >= 2 && fits[i].ok())
                idx.push_back(i);
        }
        double rss = 0, rss_t = 0;
        long pixels = 0, edges = 0;
        if (!idx.empty()) {
            std::vector<CardSpec> sub;
            for (size_t i : idx) sub.push_back(cards[i]);
            const std::vector<CardFit> tf = fit_all(image, sub, filter, true);
            for (size_t j = 0; j < sub.size(); ++j)
                for (int k = 0; k < 4; ++k) {
                    const EdgeFit& e = fits[idx[j]].edges[k];
                    const EdgeFit& t = tf[j].edges[k];
                    if (!e.ok() || !t.ok() || e.pixels != t.pixels) continue;
                    rss += e.rms * e.rms * e.pixels;
                    rss_t += t.rms * t.rms * t.pixels;
                    pixels += e.pixels;
                    ++edges;
                }
        }
        const double var = pixels > 5 * edges ? rss_t / (pixels - 5 * edges) : 0;
        const int n = idx.empty() ? 0 : static_cast<int>(cards[idx[0]].turned.vertices.size());
        char s[480];
        if (edges > 0 && rss_t < rss && rss - rss_t > 25 * var) {
            std::snprintf(s, sizeof s,
                          "wrong aperture rotation: the edges of %zu polygon cards match the aperture turned by "
                          "%.4g deg = 180/%d (residual RMS %.3g) and not as the scene turns it (%.3g): the "
                          "renderer's blade tips sit half a blade further round",
                          idx.size(), 180.0 / n, n, std::sqrt(rss_t / pixels), std::sqrt(rss / pixels));
            d.rotation = s;
        } else if (bad >= 2) {
            std::snprintf(s, sizeof s, "%d edges of %d cards disagree with the prediction on their own", bad,
                          cards_bad);
            d.hints.push_back(s);
        }
    }

    // Pixel filter: cards blurred by less than 1.5 px read mostly the
    // filter; off there in one direction, the filter is the likely cause.
    {
        int wide = 0, narrow = 0;
        for (size_t i = 0; i < cards.size(); ++i) {
            const CardCheck& c = d.cards[i];
            const double p = cards[i].predicted_coc_px;
            if (p >= 1.5 || !c.fit.ok() || reading_agrees(2 * c.fit.R, 4 * c.fit.R2_se, p, a, b)) continue;
            (2 * c.fit.R > p ? wide : narrow)++;
        }
        if (wide && !narrow)
            d.hints.push_back("cards near focus read blurred by more than predicted: the image's pixel filter looks "
                              "wider than --filter " + filter_text +
                              " (a Gaussian or Blackman-Harris? --filter pbrt, mitsuba, cycles, gaussian:S,R, "
                              "blackman-harris:W)");
        else if (narrow && !wide)
            d.hints.push_back("cards near focus read sharper than predicted: the image's pixel filter looks "
                              "narrower than --filter " + filter_text + " (point sampling or a box? --filter point, box)");
    }
    return d;
}

}  // namespace pc
