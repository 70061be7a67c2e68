#include "promp.hpp"

#include <cmath>
#include <stdexcept>

namespace jaco {

Eigen::VectorXd phase_grid(int n_steps) {
  Eigen::VectorXd z(n_steps);
  if (n_steps == 1) {
    z(0) = 0.0;
  } else {
    for (int i = 0; i < n_steps; ++i) z(i) = static_cast<double>(i) / (n_steps - 1);
  }
  return z;
}

Basis make_basis(const Eigen::VectorXd& z, int n_basis, double sigma) {
  const int n = static_cast<int>(z.size());
  Basis out;
  out.phi.resize(n, n_basis);
  out.dphi.resize(n, n_basis);
  out.ddphi.resize(n, n_basis);
  const double inv_s2 = 1.0 / (sigma * sigma);
  Eigen::ArrayXd b(n_basis), db(n_basis), ddb(n_basis);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n_basis; ++k) {
      const double c = n_basis == 1 ? 0.5 : static_cast<double>(k) / (n_basis - 1);
      const double d = z(i) - c;
      b(k) = std::exp(-0.5 * d * d * inv_s2);
      db(k) = -d * inv_s2 * b(k);
      ddb(k) = (d * d * inv_s2 - 1.0) * inv_s2 * b(k);
    }
    // Quotient rule for phi = b / S with S = sum b.
    const double s = b.sum(), ds = db.sum(), dds = ddb.sum();
    for (int k = 0; k < n_basis; ++k) {
      out.phi(i, k) = b(k) / s;
      out.dphi(i, k) = db(k) / s - b(k) * ds / (s * s);
      out.ddphi(i, k) = ddb(k) / s - 2.0 * db(k) * ds / (s * s) - b(k) * dds / (s * s) +
                        2.0 * b(k) * ds * ds / (s * s * s);
    }
  }
  return out;
}

void promp_eval(const Basis& b, const double* w, int n_dof, double duration, double* pos, double* vel) {
  const int n = static_cast<int>(b.phi.rows()), k = static_cast<int>(b.phi.cols());
  // W^T is (K x D) column-major when w is joint-major (D x K) row-major: no copy needed.
  Eigen::Map<const Eigen::MatrixXd> wt(w, k, n_dof);
  Eigen::Map<RowMat> p(pos, n, n_dof);
  p.noalias() = b.phi * wt;
  if (vel != nullptr) {
    Eigen::Map<RowMat> v(vel, n, n_dof);
    v.noalias() = (b.dphi * wt) / duration;
  }
}

Eigen::VectorXd promp_fit(const Eigen::VectorXd& t, const RowMat& pos, int n_basis, double sigma, double ridge) {
  const int m = static_cast<int>(t.size()), n_dof = static_cast<int>(pos.cols());
  const double t0 = t(0), span = t(m - 1) - t(0);
  const Eigen::VectorXd z = (t.array() - t0) / span;
  const Basis b = make_basis(z, n_basis, sigma);
  Eigen::MatrixXd a = b.phi.transpose() * b.phi;
  a.diagonal().array() += ridge;
  const Eigen::MatrixXd wt = a.ldlt().solve(b.phi.transpose() * pos);  // (K x D)
  Eigen::VectorXd w(n_dof * n_basis);
  for (int d = 0; d < n_dof; ++d) w.segment(d * n_basis, n_basis) = wt.col(d);
  return w;
}

}  // namespace jaco
