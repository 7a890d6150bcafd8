// POV-Ray 3.7's focal-blur lens samples, re-implemented, and the blur radius
// a uniform-kernel edge-spread fit reads from them.
//
// Why: POV-Ray's measured blur of flat cards is smaller than the thin-lens
// prediction by a factor that depends on blur_samples only (0.82 at N = 7,
// 1.00 at N = 256).  The cause is its sample pattern, not its optics: the
// fixed hexagonal grids do not reach the edge of the aperture (the 7-point
// hexagon has its outer ring at 0.577 of the lens radius).  The facts, with
// the POV-Ray functions they come from, are in notes/povray-focal-blur.md.
//
// Do this:
//     std::vector<pc::P2> s = pc::povray_lens_samples(64, pixel_seed);  // one pixel's 64 lens offsets
//     double k = pc::povray_blur_ratio(64);          // 0.968: measured R / thin-lens R
//     double q = pc::povray_blur_ratio_square(64);   // the same for bokeh { pigment { rgb 1 } }
//
// Units.  POV-Ray's own tables (povray_sample_grid, povray_bokeh_grid,
// povray_max_jitter) are in POV-Ray's units: offsets inside the disk of
// radius 0.5 (or the square [-0.5, 0.5]^2), which JitterCameraRay multiplies
// by aperture/2.  Everything else is in units of the true aperture size: the
// lens radius aperture/4 for the disk (a perfect uniform disk fills the unit
// disk) and the half-side aperture/4 for the square bokeh (a perfect square
// fills [-1, 1]^2).  The image-space kernel is these offsets scaled by the
// thin-lens blur radius (and point-reflected on one side of focus, which no
// symmetric fit can see).  x is POV-Ray's camera right, y its camera up
// negated, i.e. image-down: JitterCameraRay moves the eye by x*right - y*up.
//
// DOES NOT: reproduce POV-Ray's jitter bit for bit (its hash tables are
// emulated by a uniform distribution with the same bounds), model the
// sub-pixel positions (a 1-px box with a -1/32 px shift, see povray.md), the
// adaptive stop (blur_samples N,N or variance 0 switch it off), or any bokeh
// pigment other than a uniform white one (rgb 1 accepts every Halton point).
#pragma once

#include <functional>
#include <vector>

namespace pc {

struct P2 {
    double x = 0, y = 0;
};

// --- POV-Ray's tables, in POV-Ray units (disk radius 0.5) -------------------

// Size of the fixed grid FocalBlurData uses for blur_samples max n: 4 (the
// 2x2 square grid, n < 7), 7, 19 or 37 (hexagons, n >= 7, 19, 37).
int povray_standard_grid_size(int n);

// FocalBlurData's Sample_Grid without a bokeh: the fixed grid (its first n
// points when n < 4), then n - size points of the Halton disk (bases 2 and 3)
// kept by POV-Ray's rejection on a coarse occupancy grid.  Entry k is used by
// the k-th ray of every pixel.  Empty for n <= 0.
std::vector<P2> povray_sample_grid(int n);

// Sample_Grid with bokeh { pigment { rgb 1 } }: the first n points of the 2-D
// Halton sequence (bases 2, 3) on [-0.5, 0.5]^2; no fixed grid.
std::vector<P2> povray_bokeh_grid(int n);

// A bokeh pigment's grey value (0.297 r + 0.589 g + 0.114 b) at pigment
// coordinates (x, y) in [0, 1]^2 (z = 0).
using BokehGrey = std::function<double(double x, double y)>;

struct BokehStats {
    int candidates = 0;  // Halton candidates drawn in all
    int leaked = 0;      // samples kept only because of the tries / n^2 term (random u above the grey value)
};

// Sample_Grid with any bokeh pigment: Halton candidates v on [-0.5, 0.5]^2,
// each kept with probability grey(v + 0.5) + tries / n^2 (tries: candidates
// drawn before it, over the whole run), decided by POV-Ray's own random
// sequence (MT19937, default seed, first value skipped), so the result is
// POV-Ray's list itself, not a draw from it.  grey = 1 everywhere gives
// povray_bokeh_grid(n): every candidate is kept.  Empty for n <= 0.
std::vector<P2> povray_bokeh_grid(int n, const BokehGrey& grey, BokehStats* stats = nullptr);

// libdof.inc's polygon bokeh, `object { prism { regular blades-gon } rgb 0,
// rgb 1 } translate <0.5, 0.5, 0>`: inside (grey 1) iff pigment point (x, y)
// lies in the regular polygon of circumradius 0.5 centred at (0.5, 0.5) with
// vertex k at angle rotation_rad + 2 pi k / blades from +x.
bool povray_polygon_bokeh_inside(double x, double y, int blades, double rotation_rad);
std::vector<P2> povray_bokeh_grid_polygon(int n, int blades, double rotation_rad, BokehStats* stats = nullptr);

// Max_Jitter: each ray adds (jx, jy), both uniform on [-J, J], to its grid
// point.  J = 0.144338, 0.096225, 0.0721688 for n = 7, 19, 37 exactly (half
// the hexagon's spacing), else 0.5/sqrt(n); with a bokeh always 0.5/sqrt(n).
double povray_max_jitter(int n, bool bokeh = false);

// --- Lens samples in aperture units ------------------------------------------

// One pixel's n lens offsets, in order of use, jitter included: the unit disk
// is the lens.  `seed` stands for the pixel (POV-Ray hashes the ray's
// sub-pixel position); the same seed gives the same offsets.
std::vector<P2> povray_lens_samples(int n, unsigned seed);

// The same with bokeh { pigment { rgb 1 } }: [-1, 1]^2 is the aperture.
std::vector<P2> povray_lens_samples_square(int n, unsigned seed);

// The same with libdof.inc's polygon bokeh: the polygon's circumcircle is the
// unit circle; x is the pigment's x (camera right), y the pigment's y (camera
// DOWN), as for the other lists.
std::vector<P2> povray_lens_samples_polygon(int n, int blades, double rotation_rad, unsigned seed);

// --- The blur a uniform-kernel fit reads --------------------------------------

// How the ratio is measured (zero or negative means default).
struct BlurFitOptions {
    // Edge normals, degrees from the sample x axis; the result is the mean
    // of the fits at edge_angle_deg and edge_angle_deg + 90 (a card's two
    // pairs of opposite edges).  Default -5: scenes/ladder.inc rotates its
    // cards by 5 deg counter-clockwise on screen, which with y image-down is
    // a normal at -5 deg.  (Use a small non-zero value: 0 means default.)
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
BlurFit fit_pattern_esf(const std::vector<P2>& grid, double jitter, bool square_model, double angle_deg,
                        const BlurFitOptions& opt = BlurFitOptions());

// The same for a cloud of jittered samples (e.g. povray_lens_samples of many
// pixels pooled): the empirical ESF.  A Monte-Carlo check of the above.
BlurFit fit_samples_esf(const std::vector<P2>& samples, bool square_model, double angle_deg,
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

// fit_pattern_esf with a polygon model: `kernel` (convex, unit size, image
// coordinates) in a fixed orientation, fitted for size, shift, lo and hi.
BlurFit fit_pattern_esf_kernel(const std::vector<P2>& grid, double jitter, const std::vector<P2>& kernel,
                               double angle_deg, const BlurFitOptions& opt = BlurFitOptions());

// The kernel povcompare fits for a libdof polygon aperture (scene_info.cpp,
// kernel_vertices): vertex k at a = rotation_rad + 2 pi k / blades in the
// lens plane (x right, y up); image coordinates (y down) (cos a, -sin a)
// behind focus (side > 0), (-cos a, sin a) in front (side < 0).
std::vector<P2> libdof_polygon_kernel(int blades, double rotation_rad, int side);

double povray_blur_ratio_polygon(int n, int blades, double rotation_rad, int side = 1,
                                 const BlurFitOptions& opt = BlurFitOptions());

}  // namespace pc
