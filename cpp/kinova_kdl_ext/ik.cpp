// Inverse kinematics to a full 6-D pose with joint limits: Levenberg-Marquardt on the pose error with
// the fast FK/Jacobian pass, limits enforced on every trial step (limited joints clamped, continuous
// joints kept within pi of the seed), and seeded random restarts until the tolerance or the time
// budget is reached. Plain Newton with clamping (KDL's NR_JL) stalls on a limit; the adaptive damping
// and the restarts are what make it converge.
#include "arm_model.hpp"

#include <chrono>
#include <cmath>
#include <random>

namespace jaco {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

Vec6 pose_error(const Mat4& target, const Mat4& pose) {
  Vec6 e;
  e.head<3>() = target.block<3, 1>(0, 3) - pose.block<3, 1>(0, 3);
  const Mat3 r_err = target.block<3, 3>(0, 0) * pose.block<3, 3>(0, 0).transpose();
  const Eigen::AngleAxisd aa(r_err);
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

bool within(const Vec6& e, double tol) {
  return e.head<3>().cwiseAbs().maxCoeff() <= tol && e.tail<3>().cwiseAbs().maxCoeff() <= tol;
}

}  // namespace

IkResult ArmModel::ik(const Mat4& target, const Vec& seed, double tol, double timeout_s,
                      unsigned long long rng_seed, int max_iterations_per_try) const {
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(timeout_s));
  std::mt19937_64 rng(rng_seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double kPi = M_PI;

  auto project = [&](Vec& q) {
    for (int i = 0; i < dof_; ++i) {
      if (limited_[i]) {
        q(i) = std::min(std::max(q(i), lower_(i)), upper_(i));
      } else {
        // Continuous joints: any turn is the same pose; stay within pi of the seed.
        q(i) = seed(i) + std::remainder(q(i) - seed(i), 2.0 * kPi);
      }
    }
  };

  IkResult best;
  best.q = seed;
  double best_norm = std::numeric_limits<double>::infinity();
  Mat4 pose;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac(6, dof_);
  Vec q = seed;
  project(q);
  int restarts = 0, total_iterations = 0;

  while (true) {
    fk_jacobian(q, pose, jac);
    Vec6 e = pose_error(target, pose);
    double norm = e.squaredNorm();
    double lambda = 1e-3;
    for (int it = 0; it < max_iterations_per_try; ++it) {
      ++total_iterations;
      if (within(e, tol)) {
        best.q = q;
        best.ok = true;
        best.iterations = total_iterations;
        best.restarts = restarts;
        best.pos_error = e.head<3>().cwiseAbs().maxCoeff();
        best.rot_error = e.tail<3>().cwiseAbs().maxCoeff();
        return best;
      }
      const Mat jtj = jac.transpose() * jac;
      const Vec jte = jac.transpose() * e;
      Mat a = jtj;
      a.diagonal().array() += lambda * (1.0 + jtj.diagonal().array());
      Vec trial = q + a.ldlt().solve(jte);
      project(trial);
      Mat4 trial_pose;
      Eigen::Matrix<double, 6, Eigen::Dynamic> trial_jac(6, dof_);
      fk_jacobian(trial, trial_pose, trial_jac);
      const Vec6 trial_e = pose_error(target, trial_pose);
      const double trial_norm = trial_e.squaredNorm();
      if (trial_norm < norm) {
        q = trial;
        e = trial_e;
        norm = trial_norm;
        jac = trial_jac;
        lambda = std::max(lambda * 0.2, 1e-12);
      } else {
        lambda *= 8.0;
        if (lambda > 1e8) break;  // stuck (a limit or a local minimum): restart
      }
    }
    if (norm < best_norm) {
      best_norm = norm;
      best.q = q;
      best.pos_error = e.head<3>().cwiseAbs().maxCoeff();
      best.rot_error = e.tail<3>().cwiseAbs().maxCoeff();
    }
    if (clock::now() >= deadline) break;
    ++restarts;
    for (int i = 0; i < dof_; ++i) {
      q(i) = limited_[i] ? lower_(i) + unit(rng) * (upper_(i) - lower_(i)) : seed(i) + (2.0 * unit(rng) - 1.0) * kPi;
    }
  }
  best.ok = false;
  best.iterations = total_iterations;
  best.restarts = restarts;
  return best;
}

}  // namespace jaco
