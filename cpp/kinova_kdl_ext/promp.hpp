// ProMP kernels: normalised Gaussian basis over phase, mean and sampled trajectories, ridge fit.
// Weight vectors are joint-major: w(d * K + k). Trajectories are (n_steps x D) row-major, radians.
#pragma once

#include <Eigen/Dense>

namespace jaco {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Basis values and their first and second derivatives w.r.t. phase z, each (N x K).
struct Basis {
  RowMat phi, dphi, ddphi;
};

// Centres c_k = k / (K - 1) (0.5 for K = 1), width sigma in phase units.
Basis make_basis(const Eigen::VectorXd& z, int n_basis, double sigma);

// Evenly spaced phase 0..1 over n_steps (one step gives phase 0).
Eigen::VectorXd phase_grid(int n_steps);

// pos = phi W^T, vel = dphi W^T / duration with W = w reshaped (D x K).
void promp_eval(const Basis& b, const double* w, int n_dof, double duration, double* pos, double* vel);

// Ridge regression of weights on a recording; times are normalised to phase 0..1 inside.
Eigen::VectorXd promp_fit(const Eigen::VectorXd& t, const RowMat& pos, int n_basis, double sigma, double ridge);

}  // namespace jaco
