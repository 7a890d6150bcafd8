// Error against cost: a method's curve, a renderer's front, and the cost at
// a given error read off either by interpolation in log-log.
//
// A cost is wall seconds or camera rays, an error an RMSE; both must be
// finite and > 0 to take part (a POV-Ray render whose camera rays are
// unknown has cost NaN and is left out of the rays front, not guessed).
#pragma once

#include <cstddef>
#include <utility>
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
// A curve whose lowest error is above the target by at most kRoundingRel
// of it (float rounding alone) reaches the target at that point.
constexpr double kRoundingRel = 1e-6;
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

// The ray ratio reconstruction can reach at most on a scene, from what it
// cannot help.  A pixel it keeps as its own mean (kinds 1-4 and 6 of the `kind`
// channel: a mirror or glass, sharp, blurred past the border, more than three
// surfaces) is the mean of its own spp samples, exactly uniform's estimator
// at that spp, so reconstruction at M spp carries there at least uniform's
// squared error at M over those pixels, K(M).  Reaching uniform's RMSE at
// N (the corpus reads its summary at 64 spp) needs K(M) <= E(N), E(N) uniform's squared error over the
// whole image: M >= M*, K(M*) = E(N), and the ray ratio N / M <= N / M*.
// K is measured at uniform's spp list (its squared error summed over the
// kept pixels, the reference's noise taken out) and read log-log between
// the list's points, on the line through the two lowest below them (its
// slope at least 1: below the list K rises at least as one over M, as
// uniform's error does, so the cap read there is at most N E / (M0 K(M0))
// from the lowest, M0).
// `kept` is K at each spp, ascending.  Returns the cap (1 when everything
// is kept; NAN when the kept pixels carry no error, or with fewer than two
// spp) and sets extended when M* lies below the list.
double reconstruct_cap(const std::vector<std::pair<int, double>> &kept, double target, int n,
                       bool &extended);

// The ray ratio any reconstruction by the thin-lens rule can reach at most,
// from how far each pixel's samples reach (the `reach` channel:
// dof_reconstruct_pixel_reach, 1 where reconstruction keeps the pixel's own
// mean).  A pixel whose lens integral sees the image area g (in pixels)
// draws on about g times its own samples, so with its squared error
// falling as one over the samples drawn on (uniform sampling's falls at
// least that fast) reconstruction at M spp has there at least uniform's
// error at M g, e / g (M / N) for uniform's error e at N.  Uniform's
// squared error over the image at N is then reached no sooner than at M =
// N sum(e / g) / sum(e), and the ratio is at most sum(e) / sum(e / g).
// err2 and reach per pixel, alike in length (the shorter's length is
// read); a reach below 1 or not finite counts as 1.  Errors with the
// reference's noise taken out may be negative pixel by pixel, so the ratio
// is clamped to [1, the widest reach] (the widest reach where the divided
// sum is no more than 0).  NAN where the errors sum to no more than 0.
double reach_cap(const std::vector<double> &err2, const std::vector<double> &reach);

// Where a method that spends seconds beside its camera rays (reconstruction:
// its reconstruction, and the recording of its samples) pays at equal wall
// time.  Each point of the method gives its camera rays, those extra
// seconds and its error; rays and extra seconds are read at `target` along
// the points (cost_at).  Were every camera ray `f` times dearer than
// `ray_s`, uniform sampling would take uniform_rays f ray_s and the method
// rays f ray_s + extra; the method is the faster once
//   f > extra / ((uniform_rays - rays) ray_s),
// which is returned: the break-even factor.  reach: unreached (NaN) where
// the method does not reach the target; INFINITY where it saves less than
// kSavingRel of uniform's rays (no ray cost makes it pay: a method that
// keeps every pixel as uniform's estimator reaches uniform's error with
// uniform's rays up to the read-off's rounding); a bound (at most the
// value) where either reading is one.
constexpr double kSavingRel = 1e-3;
struct ExtraPoint {
    double rays = 0, extra_s = 0, error = 0;
};
double breakeven_factor(const std::vector<ExtraPoint> &pts, double target, double uniform_rays,
                        double ray_s, Reach *reach);

} // namespace pc
