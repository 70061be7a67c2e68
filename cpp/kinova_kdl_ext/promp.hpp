// ProMP kernels: normalised Gaussian basis over phase, mean and sampled trajectories, ridge fit.
// Weight vectors are joint-major: w(d * K + k). Trajectories are (n_steps x D) row-major, radians.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace jaco {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Basis values and their first and second derivatives w.r.t. phase z, each (N x K).
struct Basis {
  RowMat phi, dphi, ddphi;
  // Banded copy for evaluation: a Gaussian basis is local, so row i only needs the band_len
  // columns from band_start[i]; the dropped values are below 1e-18 (phi is at most 1).
  int band_len = 0;
  std::vector<int> band_start;
  std::vector<double> phi_band, dphi_band;  // (N x band_len), row-major
};

// Centres c_k = k / (K - 1) (0.5 for K = 1), width sigma in phase units.
Basis make_basis(const Eigen::VectorXd& z, int n_basis, double sigma);

// Evenly spaced phase 0..1 over n_steps (one step gives phase 0).
Eigen::VectorXd phase_grid(int n_steps);

// pos = phi W^T, vel = dphi W^T / duration with W = w reshaped (D x K).
void promp_eval(const Basis& b, const double* w, int n_dof, double duration, double* pos, double* vel);

// Evaluation path: 0 portable C++, 1 AVX2+FMA, 2 AVX-512F, the best the CPU has up to a cap that tests
// lower to hold every path to the same reference.
void set_simd_level(int level);
int simd_level();

// Ridge regression of weights on a recording; times are normalised to phase 0..1 inside.
Eigen::VectorXd promp_fit(const Eigen::VectorXd& t, const RowMat& pos, int n_basis, double sigma, double ridge);

}  // namespace jaco
