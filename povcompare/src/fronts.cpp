#include "fronts.hpp"

#include <algorithm>
#include <cmath>

namespace pc {

namespace {

bool usable(const CostError &p)
{
    return std::isfinite(p.cost) && std::isfinite(p.error) && p.cost > 0 && p.error > 0;
}

} // namespace

double cost_at(const std::vector<CostError> &curve, double target, Reach *reach)
{
    std::vector<CostError> v;
    for (auto &p : curve)
        if (usable(p))
            v.push_back(p);
    std::stable_sort(v.begin(), v.end(), [](const CostError &a, const CostError &b) { return a.cost < b.cost; });
    *reach = Reach::unreached;
    if (v.empty() || !(target > 0) || !std::isfinite(target))
        return NAN;
    if (target >= v.front().error) {
        *reach = v.front().error == target ? Reach::exact : Reach::bound;
        return v.front().cost;
    }
    for (size_t i = 0; i + 1 < v.size(); i++) {
        double e0 = v[i].error, e1 = v[i + 1].error;
        if (e1 == target) {
            *reach = Reach::exact;
            return v[i + 1].cost;
        }
        if ((e0 - target) * (e1 - target) < 0) {
            double t = (std::log(target) - std::log(e0)) / (std::log(e1) - std::log(e0));
            *reach = Reach::exact;
            return std::exp(std::log(v[i].cost) + t * (std::log(v[i + 1].cost) - std::log(v[i].cost)));
        }
    }
    // A curve whose best point misses the target by float rounding alone
    // reaches it there: a render that keeps every pixel as uniform's
    // estimator (reconstruction where it can help nowhere) has uniform's
    // image up to the rounding of its 32-bit samples, and so its RMSE to
    // about 1e-7 of it.
    size_t best = 0;
    for (size_t i = 1; i < v.size(); i++)
        if (v[i].error < v[best].error)
            best = i;
    if (v[best].error <= target * (1 + kRoundingRel)) {
        *reach = Reach::exact;
        return v[best].cost;
    }
    return NAN;
}

std::vector<size_t> pareto_front(const std::vector<CostError> &pts)
{
    std::vector<size_t> idx;
    for (size_t i = 0; i < pts.size(); i++)
        if (usable(pts[i]))
            idx.push_back(i);
    // by cost, then error: the first of each cost is its best, and a point
    // is on the front when its error is below every cheaper point's
    std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
        return pts[a].cost < pts[b].cost || (pts[a].cost == pts[b].cost && pts[a].error < pts[b].error);
    });
    std::vector<size_t> front;
    double best = INFINITY;
    for (size_t i : idx)
        if (pts[i].error < best) {
            front.push_back(i);
            best = pts[i].error;
        }
    return front;
}

double front_cost_at(const std::vector<CostError> &pts, double target, Reach *reach)
{
    std::vector<CostError> f;
    for (size_t i : pareto_front(pts))
        f.push_back(pts[i]);
    return cost_at(f, target, reach);
}

size_t front_nearest(const std::vector<CostError> &pts, double target)
{
    size_t best = pts.size();
    double d = INFINITY;
    for (size_t i : pareto_front(pts)) {
        double di = std::fabs(std::log(pts[i].error) - std::log(target));
        if (di < d) {
            d = di;
            best = i;
        }
    }
    return best;
}

double geometric_mean(const std::vector<double> &v)
{
    double s = 0;
    int n = 0;
    for (double x : v)
        if (std::isfinite(x) && x > 0) {
            s += std::log(x);
            n++;
        }
    return n ? std::exp(s / n) : NAN;
}

// See fronts.hpp.
double reconstruct_cap(const std::vector<std::pair<int, double>> &kept, double target, int n,
                       bool &extended)
{
    extended = false;
    if (kept.size() < 2 || !(target > 0))
        return NAN;
    for (size_t i = 0; i + 1 < kept.size(); i++) {
        double k0 = kept[i].second, k1 = kept[i + 1].second;
        if (!(k0 >= target))
            continue;
        if (i == 0 && k0 == target)
            return (double)n / kept[0].first;
        if (k1 > target)
            continue;
        if (!(k1 > 0))
            return (double)n / kept[i].first;   // K(M*) >= target at this spp: M* no lower
        double t = std::log(k0 / target) / std::log(k0 / k1);
        double m = std::exp(std::log((double)kept[i].first) +
                            t * std::log((double)kept[i + 1].first / kept[i].first));
        return (double)n / m;
    }
    // K at or above the target all along the list (everything kept, K at
    // N the target itself, up to rounding): M* is no lower than its last
    if (kept[0].second >= target)
        return (double)n / kept.back().first;
    // below the list: K already under the target at its lowest spp
    double k0 = kept[0].second, k1 = kept[1].second;
    if (!(k0 > 0) || !(k1 > 0) || !(k0 > k1))
        return NAN;
    extended = true;
    // its slope at least 1: uniform's squared error falls at least as one
    // over the samples, so below the list it rises at least that fast; a
    // shallower measured slope (the kept pixels' little error, the
    // reference's noise taken out) would read M* far below a sample a
    // pixel (seed-spheres once read a cap of 6e62)
    double slope = std::max(1.0, std::log(k0 / k1) / std::log((double)kept[1].first / kept[0].first));
    double m = kept[0].first * std::pow(k0 / target, 1.0 / slope);
    return (double)n / m;
}

double reach_cap(const std::vector<double> &err2, const std::vector<double> &reach)
{
    double all = 0, within = 0, gmax = 1;
    for (size_t i = 0; i < err2.size() && i < reach.size(); i++) {
        double g = std::isfinite(reach[i]) && reach[i] > 1 ? reach[i] : 1.0;
        all += err2[i];
        within += err2[i] / g;
        gmax = std::max(gmax, g);
    }
    if (!(all > 0))
        return NAN;
    // noise-corrected errors may be negative pixel by pixel: the ratio is
    // never below 1 nor above the widest reach
    return within > 0 ? std::min(gmax, std::max(1.0, all / within)) : gmax;
}

double breakeven_factor(const std::vector<ExtraPoint> &pts, double target, double uniform_rays,
                        double ray_s, Reach *reach)
{
    std::vector<CostError> rays, extra;
    for (auto &p : pts) {
        rays.push_back({p.rays, p.error});
        extra.push_back({p.extra_s, p.error});
    }
    Reach rr, re;
    double r = cost_at(rays, target, &rr), e = cost_at(extra, target, &re);
    *reach = Reach::unreached;
    if (rr == Reach::unreached || re == Reach::unreached || !(uniform_rays > 0) || !(ray_s > 0))
        return NAN;
    *reach = rr == Reach::bound || re == Reach::bound ? Reach::bound : Reach::exact;
    if (!(r < uniform_rays * (1 - kSavingRel)))
        return INFINITY;
    return e / ((uniform_rays - r) * ray_s);
}

} // namespace pc
