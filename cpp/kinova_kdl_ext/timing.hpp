// Timing a joint path within the joints' limits: the fastest phase rate each straight segment may
// run at, whatever speed factor up to s_max is asked, such that min(factor, rate) keeps every limit.
// Held to the NumPy reference tests/reference_kernels.py::rate_ceiling.
#pragma once

#include <Eigen/Dense>

#include "promp.hpp"

namespace jaco {

// Why a segment cannot run faster: 0 the cap s_max, 1 a joint's velocity limit, 2 its acceleration.
struct RateCeiling {
  Eigen::VectorXd rate;   // (N-1,) phase rate per segment (1 = as generated)
  Eigen::VectorXi cause;  // (N-1,) 0, 1 or 2 as above
  Eigen::VectorXi joint;  // (N-1,) 0-based joint that binds, -1 for the cap
  int sweeps = 0;         // forward/backward passes until nothing changed (0 without amax)
  bool converged = true;  // false: the passes did not settle and the constant fallback was used
};

// t (N,) s strictly increasing, q and qd (N, D) rad and rad/s at rate 1; vmax (D,) the sample velocity
// limits, vseg (D,) the segment velocity limits, amax (D,) the acceleration limits at the inner
// samples (size 0: none), all > 0; s_max > 0. Limits are shaded by 1e-9 (relative) so that rounding
// never fails a check.
RateCeiling rate_ceiling(const Eigen::VectorXd& t, const RowMat& q, const RowMat& qd, const Eigen::VectorXd& vmax,
                         const Eigen::VectorXd& vseg, const Eigen::VectorXd& amax, double s_max);

}  // namespace jaco
