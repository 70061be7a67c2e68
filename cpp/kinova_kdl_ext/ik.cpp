// Inverse kinematics to a full 6-D pose with joint limits: Levenberg-Marquardt on the pose error,
// limits enforced on every trial step (limited joints clamped, continuous joints kept within pi of the
// seed), and seeded random restarts until the tolerance, the restart budget or the time budget is
// reached. Plain Newton with clamping (KDL's NR_JL) stalls on a limit; the adaptive damping and the
// restarts are what make it converge.
//
// The solver works on fixed-size Eigen objects (no allocation per iteration) for chains of up to
// kFixedDof joints, and on heap-sized ones beyond; a pose and its Jacobian come from one pass over the
// chain with every joint's sin and cos taken first.
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "arm_model.hpp"

namespace jaco {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
constexpr int kFixedDof = 8;

template <int MaxN>
struct Types {
  using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxN, 1>;
  using JacN = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, MaxN>;
  using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>;
};

// Tip pose (r, p) and geometric Jacobian (rows vx vy vz wx wy wz) at q, as ArmModel::fk_jacobian.
template <typename VecN, typename JacN>
void pose_jacobian(const std::vector<ArmModel::Step>& steps, const VecN& q, Mat3& r, Vec3& p, JacN& jac) {
  const int n = static_cast<int>(q.size());
  double s[kFixedDof], c[kFixedDof];
  std::vector<double> heap;
  double* sp = s;
  double* cp = c;
  if (n > kFixedDof) {
    heap.resize(2 * static_cast<size_t>(n));
    sp = heap.data();
    cp = sp + n;
  }
  for (int i = 0; i < n; ++i) sincos(q(i), &sp[i], &cp[i]);
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, JacN::MaxColsAtCompileTime> axes(3, n), origins(3, n);
  r.setIdentity();
  p.setZero();
  for (const auto& st : steps) {
    p += r * st.pos;
    r = r * st.rot;
    if (st.q_index < 0) continue;
    const int j = st.q_index;
    axes.col(j) = r * st.axis;
    origins.col(j) = p;
    if (st.z_axis) {
      const Vec3 c0 = r.col(0), c1 = r.col(1);
      r.col(0) = cp[j] * c0 + sp[j] * c1;
      r.col(1) = cp[j] * c1 - sp[j] * c0;
    } else {
      r = r * Eigen::AngleAxisd(q(j), st.axis).toRotationMatrix();
    }
  }
  jac.resize(6, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 a = axes.col(i);
    jac.template block<3, 1>(0, i) = a.cross(p - origins.col(i));
    jac.template block<3, 1>(3, i) = a;
  }
}

// Position error and rotation vector (log of R_target R^T) from the pose (r, p) to the target.
Vec6 pose_error(const Mat3& rt, const Vec3& pt, const Mat3& r, const Vec3& p) {
  Vec6 e;
  e.head<3>() = pt - p;
  const Mat3 re = rt * r.transpose();
  const Vec3 v(re(2, 1) - re(1, 2), re(0, 2) - re(2, 0), re(1, 0) - re(0, 1));  // 2 sin(a) axis
  const double cos_a = 0.5 * (re.trace() - 1.0);
  if (cos_a > -0.99) {
    const double sin2 = v.norm();  // 2 sin(a)
    const double a = std::atan2(0.5 * sin2, cos_a);
    e.tail<3>() = sin2 > 1e-300 ? Vec3(v * (a / sin2)) : Vec3(0.5 * v);
  } else {
    // Near a half turn the skew part vanishes; the angle-axis form keeps the axis.
    const Eigen::AngleAxisd aa(re);
    e.tail<3>() = aa.axis() * aa.angle();
  }
  return e;
}

bool within(const Vec6& e, double tol) {
  return e.head<3>().cwiseAbs().maxCoeff() <= tol && e.tail<3>().cwiseAbs().maxCoeff() <= tol;
}

template <int MaxN>
IkResult solve(const ArmModel& model, const Mat4& target, const Vec& seed_in, double tol, double timeout_s,
               unsigned long long rng_seed, int max_iterations_per_try, long max_restarts) {
  using VecN = typename Types<MaxN>::VecN;
  using JacN = typename Types<MaxN>::JacN;
  using MatN = typename Types<MaxN>::MatN;
  using clock = std::chrono::steady_clock;
  const auto deadline =
      clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(timeout_s));
  const int n = model.dof();
  const auto& steps = model.steps();
  const auto& limited = model.limited();
  const VecN lower = model.lower(), upper = model.upper(), seed = seed_in;
  std::mt19937_64 rng(rng_seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Mat3 rt = target.block<3, 3>(0, 0);
  const Vec3 pt = target.block<3, 1>(0, 3);

  auto project = [&](VecN& q) {
    for (int i = 0; i < n; ++i) {
      if (limited[i]) {
        q(i) = std::min(std::max(q(i), lower(i)), upper(i));
      } else {
        // Continuous joints: any turn is the same pose; stay within pi of the seed.
        q(i) = seed(i) + std::remainder(q(i) - seed(i), 2.0 * M_PI);
      }
    }
  };
  auto finish = [&](IkResult& res, const VecN& q, const Vec6& e) {
    res.q = q;
    res.pos_error = e.head<3>().cwiseAbs().maxCoeff();
    res.rot_error = e.tail<3>().cwiseAbs().maxCoeff();
  };

  IkResult best;
  best.q = seed_in;
  double best_norm = std::numeric_limits<double>::infinity();
  Mat3 r, r_trial;
  Vec3 p, p_trial;
  JacN jac(6, n), jac_trial(6, n);
  VecN q = seed;
  project(q);
  int total_iterations = 0;
  long restarts = 0;

  while (true) {
    pose_jacobian(steps, q, r, p, jac);
    Vec6 e = pose_error(rt, pt, r, p);
    double norm = e.squaredNorm();
    double lambda = 1e-3;
    for (int it = 0; it < max_iterations_per_try; ++it) {
      ++total_iterations;
      if (within(e, tol)) {
        best.ok = true;
        best.iterations = total_iterations;
        best.restarts = static_cast<int>(restarts);
        finish(best, q, e);
        return best;
      }
      const MatN jtj = jac.transpose() * jac;
      MatN a = jtj;
      a.diagonal().array() += lambda * (1.0 + jtj.diagonal().array());
      VecN trial = q + a.llt().solve(jac.transpose() * e);
      project(trial);
      pose_jacobian(steps, trial, r_trial, p_trial, jac_trial);
      const Vec6 trial_e = pose_error(rt, pt, r_trial, p_trial);
      const double trial_norm = trial_e.squaredNorm();
      if (trial_norm < norm) {
        q = trial;
        e = trial_e;
        norm = trial_norm;
        jac = jac_trial;
        lambda = std::max(lambda * 0.2, 1e-12);
      } else {
        lambda *= 8.0;
        if (lambda > 1e8) break;  // stuck (a limit or a local minimum): restart
      }
    }
    if (norm < best_norm) {
      best_norm = norm;
      finish(best, q, e);
    }
    if (clock::now() >= deadline || (max_restarts >= 0 && restarts >= max_restarts)) break;
    ++restarts;
    for (int i = 0; i < n; ++i) {
      q(i) = limited[i] ? lower(i) + unit(rng) * (upper(i) - lower(i)) : seed(i) + (2.0 * unit(rng) - 1.0) * M_PI;
    }
  }
  best.ok = false;
  best.iterations = total_iterations;
  best.restarts = static_cast<int>(restarts);
  return best;
}

}  // namespace

IkResult ArmModel::ik(const Mat4& target, const Vec& seed, double tol, double timeout_s, unsigned long long rng_seed,
                      int max_iterations_per_try, long max_restarts) const {
  if (dof_ <= kFixedDof) {
    return solve<kFixedDof>(*this, target, seed, tol, timeout_s, rng_seed, max_iterations_per_try, max_restarts);
  }
  return solve<Eigen::Dynamic>(*this, target, seed, tol, timeout_s, rng_seed, max_iterations_per_try, max_restarts);
}

}  // namespace jaco
