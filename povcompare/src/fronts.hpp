// Error against cost: a method's curve, a renderer's front, and the cost at
// a given error read off either by interpolation in log-log.
//
// A cost is wall seconds or camera rays, an error an RMSE; both must be
// finite and > 0 to take part (a POV-Ray render whose camera rays are
// unknown has cost NaN and is left out of the rays front, not guessed).
#pragma once

#include <cstddef>
#include <vector>

namespace pc {

struct CostError {
    double cost = 0;
    double error = 0;
};

// Where a read-off cost stands: exact (interpolated between two measured
// points or at one), a bound (the cheapest point already has at most the
// target error: the cost at the target is at most the value given), or
// unreached (no point has that little error: the value is NaN).
enum class Reach { exact, bound, unreached };

// The cost `curve` needs to reach `target` error: the points sorted by
// cost, the first consecutive pair whose errors bracket the target,
// interpolated linearly in (log cost, log error).
double cost_at(const std::vector<CostError> &curve, double target, Reach *reach);

// The lower-left Pareto set: every point that no other point beats on both
// cost and error (of equal points, one).  Indices into `pts`, by cost
// ascending (so by error descending).
std::vector<size_t> pareto_front(const std::vector<CostError> &pts);

// cost_at along the front of `pts`.
double front_cost_at(const std::vector<CostError> &pts, double target, Reach *reach);

// The index into `pts` of the front point whose error is nearest `target`
// in log error; pts.size() if the front is empty.
size_t front_nearest(const std::vector<CostError> &pts, double target);

// The geometric mean of the finite values > 0; NaN if there are none.
double geometric_mean(const std::vector<double> &v);

} // namespace pc
