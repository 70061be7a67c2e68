// Inverse kinematics to a full 6-D pose with joint limits: Levenberg-Marquardt on the pose error,
// limits enforced on every trial step (limited joints clamped, continuous joints kept within pi of the
// seed), and seeded random restarts until the tolerance, the restart budget or the time budget is
// reached. Plain Newton with clamping (KDL's NR_JL) stalls on a limit; the adaptive damping and the
// restarts are what make it converge.
//
// The solver (ik_solver.inc) is compiled for 6 and 7 joints with fixed-size Eigen objects (unrolled,
// no allocation) and for any other count with heap-sized ones, each twice: for the baseline CPU and
// for AVX2 + FMA, chosen at run time. A pose and its Jacobian come from one pass over the chain with
// every joint's sin and cos taken first, four at a time (vec_math.hpp).
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "arm_model.hpp"
#include "vec_math.hpp"

namespace jaco {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
constexpr int kStackDof = 16;  // sin/cos scratch on the stack up to this many joints
constexpr int kStallWindow = 5;

template <int N>
struct Types {
  using VecN = Eigen::Matrix<double, N, 1>;
  using JacN = Eigen::Matrix<double, 6, N>;
  using MatN = Eigen::Matrix<double, N, N>;
};

}  // namespace

// The solver for the baseline CPU: sin and cos through sincos_n.
namespace {
#define JACO_IK_NS base
#define JACO_IK_SINCOS sincos_n
#include "ik_solver.inc"
#undef JACO_IK_SINCOS
#undef JACO_IK_NS
}  // namespace

#if JACO_X86
// The same compiled for AVX2 + FMA (fused multiply-adds, VEX encoding, the vector sincos inlined):
// Eigen's own templates were defined above, outside the pragma, so they stay baseline code and no
// AVX2 instruction can reach a CPU without it through a shared symbol.
namespace {
JACO_AVX2_INLINE void sincos_fast(const double* q, int n, double* s, double* c) {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    __m256d vs, vc;
    avx2::sincos4(_mm256_loadu_pd(q + i), &vs, &vc);
    _mm256_storeu_pd(s + i, vs);
    _mm256_storeu_pd(c + i, vc);
  }
  if (i < n) {
    const int rem = n - i;
    const __m256i mask = _mm256_setr_epi64x(-1, rem > 1 ? -1 : 0, rem > 2 ? -1 : 0, 0);
    __m256d vs, vc;
    avx2::sincos4(_mm256_maskload_pd(q + i, mask), &vs, &vc);
    _mm256_maskstore_pd(s + i, mask, vs);
    _mm256_maskstore_pd(c + i, mask, vc);
  }
}
}  // namespace
#pragma GCC push_options
#pragma GCC target("avx2,fma")
namespace {
#define JACO_IK_NS fast
#define JACO_IK_SINCOS sincos_fast
#include "ik_solver.inc"
#undef JACO_IK_SINCOS
#undef JACO_IK_NS
}  // namespace
#pragma GCC pop_options
#endif

namespace {

template <int N>
IkResult dispatch(const ArmModel& m, const Mat4& target, const Vec& seed, double tol, double timeout_s,
                  unsigned long long rng_seed, int max_iterations_per_try, long max_restarts) {
#if JACO_X86
  // The vector sincos is for |q| < kSincosRange; a seed beyond takes the baseline solver.
  if (simd_level() >= 1 && seed.cwiseAbs().maxCoeff() < kSincosRange / 2) {
    return fast::solve<N>(m, target, seed, tol, timeout_s, rng_seed, max_iterations_per_try, max_restarts);
  }
#endif
  return base::solve<N>(m, target, seed, tol, timeout_s, rng_seed, max_iterations_per_try, max_restarts);
}

}  // namespace

IkResult ArmModel::ik(const Mat4& target, const Vec& seed, double tol, double timeout_s, unsigned long long rng_seed,
                      int max_iterations_per_try, long max_restarts) const {
  switch (dof_) {
    case 6: return dispatch<6>(*this, target, seed, tol, timeout_s, rng_seed, max_iterations_per_try, max_restarts);
    case 7: return dispatch<7>(*this, target, seed, tol, timeout_s, rng_seed, max_iterations_per_try, max_restarts);
    default:
      return dispatch<Eigen::Dynamic>(*this, target, seed, tol, timeout_s, rng_seed, max_iterations_per_try,
                                      max_restarts);
  }
}

}  // namespace jaco
