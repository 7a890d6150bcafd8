// Tests of the fronts and the log-log read-off (povcompare/src/fronts.hpp)
// on made-up points whose answers are known in closed form.  One line a
// check, then "fronts tests: N passed, M failed"; exit status 1 on any
// failure.  Built by make (build/tests/test_fronts) with fronts.cpp.
#include "../povcompare/src/fronts.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "tally.hpp"

using pc::CostError;
using pc::Reach;

namespace {

bool near(double a, double b, double rel = 1e-12)
{
    return std::fabs(a - b) <= rel * std::fabs(b);
}

void test_curve()
{
    // error = 1 / sqrt(cost): a straight line of slope -1/2 in log-log, so
    // the read-off is exact between any two points
    std::vector<CostError> c = {{100, 0.1}, {4, 0.5}, {1600, 0.025}, {25, 0.2}};   // unsorted on purpose
    Reach r;
    double x = pc::cost_at(c, 1 / std::sqrt(400.0), &r);
    report(r == Reach::exact && near(x, 400), "curve-interpolate", "cost at error 0.05: %.12g (400)", x);
    x = pc::cost_at(c, 0.2, &r);
    report(r == Reach::exact && near(x, 25), "curve-at-point", "cost at a measured error: %.12g (25)", x);
    x = pc::cost_at(c, 0.9, &r);
    report(r == Reach::bound && x == 4, "curve-bound", "error above the cheapest point's: at most %.12g (4)", x);
    x = pc::cost_at(c, 0.01, &r);
    report(r == Reach::unreached && std::isnan(x), "curve-unreached", "error below every point's: %g (NaN)", x);
    // a NaN cost (rays unknown) and a zero error take no part
    c.push_back({NAN, 0.001});
    c.push_back({10, 0});
    x = pc::cost_at(c, 0.01, &r);
    report(r == Reach::unreached, "curve-skips-unknown", "NaN cost and zero error left out: %g", x);
    // a curve whose best point misses the target by rounding alone reaches
    // it there; by more, not
    std::vector<CostError> round = {{4, 0.5}, {16, 0.25}, {64, 0.125 * (1 + 1e-7)}};
    x = pc::cost_at(round, 0.125, &r);
    report(r == Reach::exact && x == 64, "curve-rounding", "best point 1e-7 above the target: %.12g (64)", x);
    round.back().error = 0.125 * (1 + 1e-4);
    x = pc::cost_at(round, 0.125, &r);
    report(r == Reach::unreached && std::isnan(x), "curve-rounding-only", "1e-4 above: %g (NaN)", x);
    // a curve that rises again (noise): the first bracketing pair by cost
    std::vector<CostError> bumpy = {{1, 0.4}, {2, 0.1}, {4, 0.2}, {8, 0.05}};
    x = pc::cost_at(bumpy, 0.2, &r);
    double want = std::exp(std::log(2.0) * std::log(2.0) / std::log(4.0));   // between (1,0.4) and (2,0.1)
    report(r == Reach::exact && near(x, want), "curve-first-crossing", "%.12g (%.12g)", x, want);
}

void test_front()
{
    // two methods: A cheap and poor, B dear and good, one point dominated
    std::vector<CostError> p = {
        {1, 0.4},    // 0 front
        {2, 0.5},    // 1 dominated by 0
        {3, 0.1},    // 2 front
        {3, 0.2},    // 3 same cost, worse: off
        {10, 0.1},   // 4 same error, dearer: off
        {12, 0.02},  // 5 front
        {NAN, 0.001} // 6 unknown cost: off
    };
    std::vector<size_t> f = pc::pareto_front(p);
    bool ok = f.size() == 3 && f[0] == 0 && f[1] == 2 && f[2] == 5;
    report(ok, "front-members", "front %zu points: %zu %zu %zu (0 2 5)", f.size(), f.size() > 0 ? f[0] : 99,
           f.size() > 1 ? f[1] : 99, f.size() > 2 ? f[2] : 99);
    Reach r;
    // between (3, 0.1) and (12, 0.02) in log-log: at error 0.1 * 5^-t the
    // cost is 3 * 4^t
    double t = 0.5, target = 0.1 * std::pow(5.0, -t);
    double x = pc::front_cost_at(p, target, &r);
    report(r == Reach::exact && near(x, 3 * std::pow(4.0, t)), "front-interpolate", "%.12g (%.12g)", x,
           3 * std::pow(4.0, t));
    // the dominated point (2, 0.5) must not make the front reach 0.45 at
    // cost 2: the cheapest front point already does better, a bound of 1
    x = pc::front_cost_at(p, 0.45, &r);
    report(r == Reach::bound && x == 1, "front-bound", "at most %.12g (1)", x);
    x = pc::front_cost_at(p, 0.01, &r);
    report(r == Reach::unreached, "front-unreached", "%g", x);
    // the front's best point misses by rounding alone: reached there
    x = pc::front_cost_at(p, 0.02 / (1 + 1e-7), &r);
    report(r == Reach::exact && x == 12, "front-rounding", "best point 1e-7 above: %.12g (12)", x);
    size_t k = pc::front_nearest(p, 0.09);
    report(k == 2, "front-nearest", "nearest to 0.09: point %zu (2)", k);
    k = pc::front_nearest(p, 0.001);
    report(k == 5, "front-nearest-beyond", "nearest to 0.001: point %zu (5, the best)", k);
    // read at any measured render's error, the front of the union of two
    // methods is never dearer than that render (it dominates or is it)
    std::vector<CostError> u = {{1, 0.4}, {4, 0.2}, {16, 0.1}, {2, 0.3}, {3, 0.15}, {30, 0.05}, {5, 0.3}};
    bool never_dearer = true;
    for (auto &q : u) {
        Reach ru;
        double cu = pc::front_cost_at(u, q.error, &ru);
        if (ru == Reach::unreached || cu > q.cost * (1 + 1e-12))
            never_dearer = false;
    }
    report(never_dearer, "front-never-dearer", "at each of %zu renders' errors the front costs at most the render", u.size());
}

void test_geomean()
{
    double g = pc::geometric_mean({2, 8, NAN, -1, 0});
    report(near(g, 4), "geometric-mean", "of 2 and 8 (NaN, -1, 0 left out): %.12g (4)", g);
    report(std::isnan(pc::geometric_mean({})), "geometric-mean-empty", "NaN");
}

// The reconstruction's cap on made-up squared errors of the kept pixels.
void test_cap()
{
    bool ext = true;
    // K falls as 1/M: 8, 2, 0.5 at 4, 16, 64 (K = 32 / M); the target 1 is K at 32 spp
    double c = pc::reconstruct_cap({{4, 8}, {16, 2}, {64, 0.5}}, 1, 64, ext);
    report(near(c, 2) && !ext, "cap-between", "K = 32 / M, target 1: %.12g (2, M* = 32), extended %d", c, ext);
    // everything kept: K(64) is the target itself
    c = pc::reconstruct_cap({{4, 16}, {16, 4}, {64, 1}}, 1, 64, ext);
    report(near(c, 1) && !ext, "cap-all-kept", "%.12g (1)", c);
    // below the list: K(4) = 0.5 under the target 1, slope 1 from 4 and 16
    c = pc::reconstruct_cap({{4, 0.5}, {16, 0.125}, {64, 0.03125}}, 1, 64, ext);
    report(near(c, 32) && ext, "cap-extended", "%.12g (32, M* = 2), extended %d", c, ext);
    // below the list, K falling more slowly than 1/M from 4 to 16 (slope
    // 0.05: the kept pixels' error barely falls): read on slope 1, M* =
    // 4 x 0.5 = 2 and the cap 32 at most (the measured slope would give
    // 64 / (4 x 0.5^20) = 1.7e7)
    c = pc::reconstruct_cap({{4, 0.5}, {16, 0.5 * std::pow(4.0, -0.05)}, {64, 0.4}}, 1, 64, ext);
    report(near(c, 32) && ext, "cap-extended-shallow", "%.12g (32, M* = 2 on slope 1), extended %d", c, ext);
    // nothing kept carries error: no cap
    c = pc::reconstruct_cap({{4, 0}, {16, 0}, {64, 0}}, 1, 64, ext);
    report(std::isnan(c), "cap-none", "%.12g (NaN)", c);
    // K reaches 0 after crossing the target: M* is at least the spp before
    c = pc::reconstruct_cap({{4, 8}, {16, 2}, {64, 0}}, 1, 64, ext);
    report(near(c, 4) && !ext, "cap-zero-after", "%.12g (4: M* >= 16)", c);
    report(std::isnan(pc::reconstruct_cap({{64, 1}}, 1, 64, ext)), "cap-one-spp", "NaN");
    // everything kept, K at 64 a rounding above the target it equals
    c = pc::reconstruct_cap({{4, 16}, {16, 4}, {64, 1 + 1e-15}}, 1, 64, ext);
    report(near(c, 1) && !ext, "cap-all-kept-rounded", "%.12g (1), extended %d", c, ext);
}

// The break-even ray cost on made-up points: rays 100, 400 and extra
// seconds 1, 4 at errors 0.2, 0.1 (rays and seconds both grow as 1 /
// error^2); uniform 1600 rays at 1 ms a ray.
void test_breakeven()
{
    const std::vector<pc::ExtraPoint> pts = {{100, 1, 0.2}, {400, 4, 0.1}};
    pc::Reach r;
    double f = pc::breakeven_factor(pts, 0.1, 1600, 1e-3, &r);
    report(near(f, 4.0 / 1.2) && r == pc::Reach::exact, "breakeven-at-point",
           "4 s over (1600 - 400) rays at 1 ms: %.12g (3.333...)", f);
    // halfway in log error: 200 rays, 2 s
    f = pc::breakeven_factor(pts, std::sqrt(0.02), 1600, 1e-3, &r);
    report(near(f, 2.0 / 1.4) && r == pc::Reach::exact, "breakeven-between",
           "2 s over 1400 rays at 1 ms: %.12g (1.428...)", f);
    // dearer rays pay for less: at 2 ms a ray, half the factor
    double f2 = pc::breakeven_factor(pts, std::sqrt(0.02), 1600, 2e-3, &r);
    report(near(f2, f / 2), "breakeven-ray-cost", "%.12g (%.12g / 2)", f2, f);
    // the cheapest point already does better: at most its factor
    f = pc::breakeven_factor(pts, 0.3, 1600, 1e-3, &r);
    report(near(f, 1.0 / 1.5) && r == pc::Reach::bound, "breakeven-bound", "%.12g (at most 0.666...)", f);
    // no fewer rays than uniform: no ray cost makes it pay
    f = pc::breakeven_factor(pts, 0.1, 400, 1e-3, &r);
    report(std::isinf(f) && r == pc::Reach::exact, "breakeven-never", "%.12g (inf)", f);
    // saving a rounding's worth of rays (1e-6 of uniform's) is none
    f = pc::breakeven_factor(pts, 0.1, 400 * (1 + 1e-6), 1e-3, &r);
    report(std::isinf(f), "breakeven-rounding", "%.12g (inf)", f);
    // below its lowest error: unreached
    f = pc::breakeven_factor(pts, 0.05, 1600, 1e-3, &r);
    report(std::isnan(f) && r == pc::Reach::unreached, "breakeven-unreached", "%.12g (NaN)", f);
}

void test_reach_cap()
{
    // errors 1 and 3 at reaches 1 and 3: (1 + 3) / (1 + 1) = 2
    double c = pc::reach_cap({1, 3}, {1, 3});
    report(near(c, 2), "reach-cap", "%.12g (2)", c);
    // one reach everywhere: that reach
    c = pc::reach_cap({0.2, 5, 1e-3}, {7.5, 7.5, 7.5});
    report(near(c, 7.5), "reach-cap-uniform", "%.12g (7.5)", c);
    // a reach below 1 or not finite counts as 1: (2 + 2) / (2 + 2 / 4)
    c = pc::reach_cap({2, 2, 0}, {0.25, 4, NAN});
    report(near(c, 1.6), "reach-cap-below-1", "%.12g (1.6)", c);
    c = pc::reach_cap({2, 2}, {INFINITY, 4});
    report(near(c, 1.6), "reach-cap-infinite", "%.12g (1.6)", c);
    // a pixel whose noise-corrected error is negative counts as it is, and
    // the ratio stays within [1, the widest reach]: 2 / 0 gives 3, 2.5 / 0.5
    // = 5 gives 3, (0.5 - 0.4) / (0.5 - 0.4 / 4) = 0.1 / 0.4 gives 1
    c = pc::reach_cap({-1, 3}, {1, 3});
    report(near(c, 3), "reach-cap-no-error-within", "%.12g (3)", c);
    c = pc::reach_cap({-0.5, 3}, {1, 3});
    report(near(c, 3), "reach-cap-negative", "%.12g (3)", c);
    c = pc::reach_cap({0.5, -0.4}, {1, 4});
    report(near(c, 1), "reach-cap-below-1-clamped", "%.12g (1)", c);
    c = pc::reach_cap({1, 1, 2}, {2, 4, 8});
    report(near(c, 4 / 1.0), "reach-cap-inside", "%.12g (4)", c);
    // no error: none
    c = pc::reach_cap({0, 0}, {2, 2});
    report(std::isnan(c), "reach-cap-none", "%.12g (NaN)", c);
}

} // namespace

int main()
{
    test_curve();
    test_front();
    test_geomean();
    test_cap();
    test_breakeven();
    test_reach_cap();
    std::printf("fronts tests: %d passed, %d failed\n", g_passed, g_failed);
    return g_failed ? 1 : 0;
}
