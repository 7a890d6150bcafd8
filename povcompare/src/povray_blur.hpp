// POV-Ray 3.7's focal-blur lens samples, re-implemented, and the blur radius
// a uniform-kernel edge-spread fit reads from them.
//
// Why: POV-Ray's measured blur of flat cards is smaller than the thin-lens
// prediction by a factor that depends on blur_samples only (0.82 at N = 7,
// 1.00 at N = 256).  The cause is its sample pattern, not its optics: the
// fixed hexagonal grids do not reach the edge of the aperture (the 7-point
// hexagon has its outer ring at 0.577 of the lens radius).  With a polygon
// bokeh the factor depends on the polygon's rotation too (0.988 to 1.027 for
// 5 blades at N = 64): the few Halton points that survive the pigment's
// rejection cover each orientation differently, and about one of them lies
// outside the polygon (the rejection's tries / N^2 safeguard lets it
// through).  The facts, with the POV-Ray functions they come from, are in
// docs/povray-focal-blur.md.
//
// Do this:
//     std::vector<cv::Point2d> s = pc::povray_lens_samples(64, pixel_seed);  // one pixel's 64 lens offsets
//     double k = pc::povray_blur_ratio(64);          // 0.968: measured R / thin-lens R
//     double q = pc::povray_blur_ratio_square(64);   // the same for bokeh { pigment { rgb 1 } }
//     double p = pc::povray_blur_ratio_polygon(64, 5, lens.rotation);  // libdof.inc's polygon bokeh
//
// Units.  POV-Ray's own tables (povray_sample_grid, povray_bokeh_grid*,
// povray_max_jitter) are in POV-Ray's units: offsets inside the disk of
// radius 0.5 (or the square [-0.5, 0.5]^2), which JitterCameraRay multiplies
// by aperture/2.  Everything else is in units of the true aperture size: the
// lens radius aperture/4 for the disk (a perfect uniform disk fills the unit
// disk), the half-side aperture/4 for the square bokeh (a perfect square
// fills [-1, 1]^2) and the circumradius aperture/4 for libdof.inc's polygon.
// x is POV-Ray's camera right, y its camera up negated, i.e. image-down:
// JitterCameraRay moves the eye by x*right - y*up, and a bokeh pigment's
// point (x, y) is lens offset (x - 0.5, y - 0.5).  So the pigment's +x is
// camera right and its +y camera DOWN.  The image-space kernel is these
// offsets scaled by the thin-lens blur radius as they are behind focus, and
// turned by 180 degrees in front of it: a triangle bokeh drawn pointing +y
// in the pigment shows pointing down behind focus and up in front of it
// (checked by rendering a small bright sphere).  libdof draws its lens with
// y up, so POV-Ray's polygon is libdof's mirrored in image y, i.e. libdof's
// at rotation -rotation.
//
// DOES NOT: reproduce POV-Ray's jitter bit for bit (its hash tables are
// emulated by a uniform distribution with the same bounds), model the
// sub-pixel positions (a 1-px box with a -1/32 px shift, see
// docs/povray-focal-blur.md), the
// adaptive stop (blur_samples N,N or variance 0 switch it off), or bokeh
// pigments whose grey value exceeds 1 (POV-Ray does not check it either).
#pragma once

#include <opencv2/core/types.hpp>

#include <functional>
#include <vector>

namespace pc {

// --- POV-Ray's tables, in POV-Ray units (disk radius 0.5) -------------------

// Size of the fixed grid FocalBlurData uses for blur_samples max n: 4 (the
// 2x2 square grid, n < 7), 7, 19 or 37 (hexagons, n >= 7, 19, 37).
int povray_standard_grid_size(int n);

// FocalBlurData's Sample_Grid without a bokeh: the fixed grid (its first n
// points when n < 4), then n - size points of the Halton disk (bases 2 and 3)
// kept by POV-Ray's rejection on a coarse occupancy grid.  Entry k is used by
// the k-th ray of every pixel.  Empty for n <= 0.
std::vector<cv::Point2d> povray_sample_grid(int n);

// Sample_Grid with bokeh { pigment { rgb 1 } }: the first n points of the 2-D
// Halton sequence (bases 2, 3) on [-0.5, 0.5]^2; no fixed grid.
std::vector<cv::Point2d> povray_bokeh_grid(int n);

// A bokeh pigment's grey value (0.297 r + 0.589 g + 0.114 b) at pigment
// coordinates (x, y) (z = 0); POV-Ray asks for it on [0, 1]^2.
using BokehGrey = std::function<double(double x, double y)>;

struct BokehStats {
    int candidates = 0;  // Halton candidates drawn in all
    int leaked = 0;      // samples kept only through the tries / n^2 term (u above the grey value)
};

// Sample_Grid with any bokeh pigment (FocalBlurData, bokeh branch).  The
// candidates are the 2-D Halton points v_j (bases 2, 3) on [-0.5, 0.5]^2,
// j = 0, 1, ... counted over the whole list, never restarted.  Candidate j
// is kept unless u_j > grey(v_j + 0.5) + j / n^2, and the list takes the
// first n kept.  u_j is POV-Ray's own random number: the (j + 2)-th output of
// a default-seeded MT19937 over 2^32 (its generator throws the first value
// away).  The list is therefore POV-Ray's list itself, not a draw from its
// distribution, and one list serves every pixel.  The j / n^2 term is POV-
// Ray's safeguard against an endless loop.  It lets a dark candidate through
// with probability j / n^2, so on average 0.4 to 0.6 samples of a 5- or
// 6-blade polygon lie outside it, whatever n.  Which candidates leak is
// fixed by u_j: for 5 blades at the rotations tried, 1 of 64 at n = 64 and
// none of 256 at n = 256; 3 or 4 of 64 for a triangle.  With grey = 1
// everywhere (rgb 1) every candidate is kept, since u_j < 1: the result is
// povray_bokeh_grid(n).  Empty for n <= 0.
std::vector<cv::Point2d> povray_bokeh_grid(int n, const BokehGrey& grey, BokehStats* stats = nullptr);

// libdof.inc's polygon bokeh, `object { prism { ... rotate -90*x } rgb 0,
// rgb 1 } translate <0.5, 0.5, 0>`: grey 1 (inside) iff pigment point (x, y)
// lies in the regular polygon of circumradius 0.5 centred at (0.5, 0.5) with
// vertex k at angle rotation_rad + 2 pi k / blades from +x toward +y (the
// prism's <x, z> outline, which rotate -90*x stands up in the x-y plane),
// else 0.  False for blades < 3.
bool povray_polygon_bokeh_inside(double x, double y, int blades, double rotation_rad);
// povray_bokeh_grid with that pigment (empty for blades < 3).
std::vector<cv::Point2d> povray_bokeh_grid_polygon(int n, int blades, double rotation_rad, BokehStats* stats = nullptr);

// Max_Jitter: each ray adds (jx, jy), both uniform on [-J, J], to its grid
// point.  J = 0.144338, 0.096225, 0.0721688 for n = 7, 19, 37 exactly (half
// the hexagon's spacing), else 0.5/sqrt(n); with a bokeh always 0.5/sqrt(n).
double povray_max_jitter(int n, bool bokeh = false);

// --- Lens samples in aperture units ------------------------------------------

// One pixel's n lens offsets, in order of use, jitter included: the unit disk
// is the lens.  `seed` stands for the pixel (POV-Ray hashes the ray's
// sub-pixel position); the same seed gives the same offsets.
std::vector<cv::Point2d> povray_lens_samples(int n, unsigned seed);

// The same with bokeh { pigment { rgb 1 } }: [-1, 1]^2 is the aperture.
std::vector<cv::Point2d> povray_lens_samples_square(int n, unsigned seed);

// The same with libdof.inc's polygon bokeh: the polygon's circumcircle is the
// unit circle; x is the pigment's x (camera right), y the pigment's y (camera
// DOWN), as for the other lists.
std::vector<cv::Point2d> povray_lens_samples_polygon(int n, int blades, double rotation_rad, unsigned seed);

// --- The blur a uniform-kernel fit reads --------------------------------------

// How the ratio is measured (zero or negative means default).
struct BlurFitOptions {
    // Edge normals, degrees from the sample x axis; the result is the mean
    // of the fits at edge_angle_deg and edge_angle_deg + 90 (a card's two
    // pairs of opposite edges: the fit along -n reads the same R as along n,
    // even where the kernel's ESF is not symmetric, as for odd polygons).
    // Default -5: scenes/ladder.inc rotates its cards by 5 deg
    // counter-clockwise on screen, which with y image-down is a normal at
    // -5 deg.  (Use a small non-zero value: 0 means default.)
    double edge_angle_deg = 0;
    // Half-width of the fitted band, in true radii.  Default 2: edgefit's
    // 1.5 R + 8 px is 2.78 at R = 6.25 px and 1.77 at R = 30 px.
    double band = 0;
    // Evaluation points across the band (default 1201).
    int points = 0;
    // Width of a 1-D box (the pixel) applied to data and model alike, in true
    // radii (default 0: the limit of large blur; 1 px at R = 10 px is 0.1).
    double pixel = 0;
};

struct BlurFit {
    double R = 0;      // fitted size, true radii (the ratio)
    double delta = 0;  // fitted shift of the edge, true radii
    double lo = 0, hi = 1;
    double rms = 0;    // residual RMS of the ESF fit
};

// Fits a disk (square_model false) or axis-aligned square (true) ESF with
// free size, shift, lo and hi to the ESF of `grid` along the normal at
// `angle_deg`, each point smeared by POV-Ray's jitter (uniform on a square of
// half-side `jitter`), i.e. the ESF averaged over every pixel.  grid and
// jitter in aperture units.
BlurFit fit_pattern_esf(const std::vector<cv::Point2d>& grid, double jitter, bool square_model, double angle_deg,
                        const BlurFitOptions& opt = BlurFitOptions());

// The same for a cloud of jittered samples (e.g. povray_lens_samples of many
// pixels pooled): the empirical ESF.  A Monte-Carlo check of the above.
BlurFit fit_samples_esf(const std::vector<cv::Point2d>& samples, bool square_model, double angle_deg,
                        const BlurFitOptions& opt = BlurFitOptions());

// The factor by which a pixel-integrated edge-spread fit with a uniform disk
// model reads POV-Ray's blur radius, relative to the thin-lens radius, for
// blur_samples n,n (exactly n rays a pixel): the mean over the card's two
// edge directions of fit_pattern_esf on povray_sample_grid(n) with
// povray_max_jitter(n).  0 for n <= 0.  Model vs POV-Ray 3.7.0.10 measured
// (ladder-disk, 640x480): n = 7 0.8185 / 0.822, 19 0.8878 / 0.887,
// 37 0.9263 / 0.925, 64 0.9681 / 0.968, 256 1.0007 / 1.001.  Not monotone:
// 12 reads 0.966 (7-hexagon plus Halton fill) against 0.888 at 19, and large
// n overshoots (1.015 at 512; the rim cells of the fill are over-weighted).
double povray_blur_ratio(int n, const BlurFitOptions& opt = BlurFitOptions());

// The same for bokeh { pigment { rgb 1 } } and a square model: 0.854 at
// n = 4, 0.871 at 7, 0.960 at 19, 0.980 at 37, 0.996 at 64, 0.999 at 256
// (measured 0.864, 0.872, 0.962, 0.981, 0.998, 0.999).
double povray_blur_ratio_square(int n, const BlurFitOptions& opt = BlurFitOptions());

// fit_pattern_esf with a polygon model: `kernel` (convex, counter-clockwise
// or clockwise, unit size, the same coordinates as grid) in a fixed
// orientation, fitted for size, shift, lo and hi.  The polygon's ESF along
// n is exact (piecewise quadratic between its vertex projections).
BlurFit fit_pattern_esf_kernel(const std::vector<cv::Point2d>& grid, double jitter, const std::vector<cv::Point2d>& kernel,
                               double angle_deg, const BlurFitOptions& opt = BlurFitOptions());

// The factor by which povcompare's fit reads POV-Ray's blur of a card seen
// through libdof.inc's polygon bokeh (blades, rotation_rad: DOF_Blades and
// radians(DOF_Rotation), libdof's lens.rotation), relative to the thin-lens
// radius, for blur_samples n,n: the mean over the card's two edge directions
// of fit_pattern_esf_kernel on povray_bokeh_grid_polygon(n) (in circumradii,
// jitter 2 povray_max_jitter(n, true)) with the model imaged_kernel(lens,
// +1) (lens_kernel.hpp) of a lens with that polygon -- POV-Ray's polygon
// mirrored in image y.  The same on both sides of focus, for any blade
// count: in front of focus data and model are both turned by 180 degrees,
// which only swaps an edge's normal n for -n, and a fit with free shift and
// levels over a symmetric band reads the same R along n and -n.  So the
// result depends on rotation_rad through the sample set (which Halton points
// the polygon keeps, and which leak) and through the mirror, not the side.
// Model vs POV-Ray 3.7.0.10 measured (ladder-polygon, 640x480, mean of cards
// 01-04), 5 blades, n = 64: rotation 0 deg 0.988 / 0.990, 10 deg
// 1.027 / 1.027, 18 deg 1.024 / 1.025, 36 deg 1.014 / 1.016; n = 256:
// 1.004 / 1.004, 1.009 / 1.009, 0.994 / 0.994 (0, 10, 18 deg); within 0.31 %
// at the 19 blade/rotation/n combinations (tests/test_povray_blur.cpp).  0 for
// n <= 0 or blades < 3.
double povray_blur_ratio_polygon(int n, int blades, double rotation_rad, const BlurFitOptions& opt = BlurFitOptions());

}  // namespace pc
