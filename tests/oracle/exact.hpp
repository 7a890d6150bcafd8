// Exact reference answers for libdof's ray-primitive tests and camera rays.
// See oracle.cpp for what is checked and why the bounds are what they are.
#ifndef ORACLE_EXACT_HPP
#define ORACLE_EXACT_HPP

#include "dof.h"

namespace oracle {

// Unit roundoff of IEEE binary64 with round-to-nearest.
constexpr double U = 0x1p-53;

// The promised bounds and the uncertain bands, in units of U.  Every
// constant is derived in the comment at the top of oracle.cpp ("Error
// analysis"); change one only together with that derivation.
constexpr double SPHERE_T_C = 32;      // |t - t*| / t* <= 32 u kappa_sphere
constexpr double SPHERE_BAND_C = 16;   // |p* - r| <= 16 u |f|, |C*| <= 16 u (|f|^2 + r^2)
constexpr double BOX_T_C = 2.0000001;  // |t - t*| / t* <= gamma_2
constexpr double BOX_BAND_C = 16;      // 0 < tn* - tf* <= 16 u (|tn*| + |tf*|)
// plane: |t - t*| / t* <= (2u + u^2 + gamma_4^2 kappa_n (1 + u) + gamma_3 kappa_d)
//                          / (1 - gamma_3 kappa_d)        (exact.cpp)
constexpr double PLANE_BAND_DEN_C = 4, PLANE_BAND_NUM_C = 32;
constexpr double CAMERA_C = 10;        // miss / |P* - eye| <= 10 u kappa_camera
constexpr double UNIT_C = 5;           // | |dir| - 1 | <= 5 u

// The verdict of the exact oracle on one primitive test.
struct Verdict {
    bool exact_hit = false;  // the exact predicate on the very same doubles
    bool band = false;       // the exact answer is within rounding of a boundary
    bool have_err = false;   // err and bound are meaningful
    double err = 0;          // relative error of libdof's t against the exact t*
    double kappa = 1;        // condition number of t* (see oracle.cpp)
    double bound = 0;        // what the code promises for err
    bool oracle_fail = false;  // the certified root bracket could not be built
};

// tmin is 0 in all three.
Verdict sphere_verdict(const dof_ray &ray, dof_vec3 centre, double radius,
                       int lib_hit, double lib_t);
Verdict box_verdict(const dof_ray &ray, dof_vec3 lo, dof_vec3 hi, int lib_hit,
                    double lib_t);
Verdict plane_verdict(const dof_ray &ray, dof_vec3 n, double offset, int lib_hit,
                      double lib_t);

// A camera ray against the exact pinhole geometry of the camera's own double
// fields.  d* = d00 + px dpx + py dpy (exact), P* = eye + focus d* (exact).
struct CamVerdict {
    double miss = 0;       // finite focus: dist(P*, line(origin, dir)) / |P* - eye|
                           // infinite focus (or use_angle): sin angle(dir, d*)
    double kappa = 1;      // (F |S| + |origin - eye|) / (F |d*|), see oracle.cpp
    double unit_err = 0;   // | |dir| - 1 |
};
CamVerdict camera_verdict(const dof_camera &cam, double px, double py,
                          const dof_ray &ray, bool use_angle);

}  // namespace oracle

#endif
