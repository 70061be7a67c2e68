// ProMP kernels: normalised Gaussian basis over phase, mean and sampled trajectories, ridge fit.
// Weight vectors are joint-major: w(d * K + k). Trajectories are (n_steps x D) row-major, radians.
#pragma once

#include <Eigen/Dense>

#include <memory>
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

// pos = phi W^T, vel = dphi W^T / duration with W = w reshaped (D x K). The path (portable, AVX2,
// AVX-512) follows simd_level() (simd.hpp).
void promp_eval(const Basis& b, const double* w, int n_dof, double duration, double* pos, double* vel);

// The paired AVX2 kernel of PrompKernel (promp_eval.cpp), up to six joints: phi_dup and dphi_dup
// (K x n_dup) hold each basis value (dphi already divided by the duration) twice, wp (K x 2 ceil(D/2))
// W as joint pairs; pos and vel (N x D), vel skipped when null.
void promp_eval_paired(const double* phi_dup, const double* dphi_dup, int n, int n_dup, int k, const double* wp,
                       int n_dof, double* pos, double* vel);

// The basis of (n_basis, n_steps, sigma) on the phase grid, made once and shared (a small cache).
std::shared_ptr<const Basis> cached_basis(int n_basis, int n_steps, double sigma);

// Weights of S samples, w_s = mean + L eps_s: eps (S x dk), w (S x dk) row-major; only the lower
// triangle of L (dk x dk, row-major) is read.
void sample_weights(const double* mean, const double* chol, const double* eps, long n_samples, int dk, double* w);

// A ProMP of fixed size, evaluated many times (the learner's use): the basis and the time grid are
// made once, so a call is the arithmetic alone. Arguments are not checked here (the bindings do).
class PrompKernel {
 public:
  PrompKernel(int n_dof, int n_basis, int n_steps, double duration, double sigma);
  int n_dof() const { return n_dof_; }
  int n_basis() const { return n_basis_; }
  int n_steps() const { return n_steps_; }
  int n_weights() const { return n_dof_ * n_basis_; }
  double duration() const { return duration_; }
  double sigma() const { return sigma_; }
  // t_i = duration * i / (n_steps - 1), s.
  const Eigen::VectorXd& t() const { return t_; }
  const Basis& basis() const { return *basis_; }
  // Mean trajectory of w (D*K): pos (N x D) rad, vel (N x D) rad/s (skipped when null).
  void mean(const double* w, double* pos, double* vel) const;
  // w = mean + L eps for eps (S x D*K), and each sample's trajectory: pos, vel (S x N x D).
  void sample(const double* mean, const double* chol, const double* eps, long n_samples, double* w, double* pos,
              double* vel) const;

 private:
  static constexpr int kPairedMaxBasis = 64;
  // The paired kernel applies: up to six joints and kPairedMaxBasis functions, no band, AVX2.
  bool paired() const;
  void eval(const double* w, double* pos, double* vel) const;

  int n_dof_, n_basis_, n_steps_;
  double duration_, sigma_;
  Eigen::VectorXd t_;
  std::shared_ptr<const Basis> basis_;
  int n_dup_ = 0;                           // 2 x n_steps rounded up to whole blocks
  std::vector<double> phi_dup_, dphi_dup_;  // K x n_dup: each value of phi and dphi / duration twice
};

// Ridge regression of weights on a recording; times are normalised to phase 0..1 inside.
Eigen::VectorXd promp_fit(const Eigen::VectorXd& t, const RowMat& pos, int n_basis, double sigma, double ridge);

}  // namespace jaco
