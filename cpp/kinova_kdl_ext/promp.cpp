// ProMP kernels apart from the evaluation (promp_eval.cpp): the basis and its cache, the ridge fit,
// sampled weights and the fixed-size kernel PrompKernel.
#include "promp.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include "simd.hpp"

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

namespace {
void make_band(Basis& out);
}  // namespace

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
  make_band(out);
  return out;
}

namespace {

void make_band(Basis& out) {
  const int n = static_cast<int>(out.phi.rows()), k = static_cast<int>(out.phi.cols());
  constexpr double kDrop = 1e-18;
  std::vector<int> first(n), last(n);
  int len = 1;
  for (int i = 0; i < n; ++i) {
    int f = 0, l = k - 1;
    while (f < k - 1 && out.phi(i, f) < kDrop) ++f;
    while (l > f && out.phi(i, l) < kDrop) --l;
    first[i] = f;
    last[i] = l;
    len = std::max(len, l - f + 1);
  }
  out.band_len = len;
  out.band_start.resize(n);
  out.phi_band.assign(static_cast<size_t>(n) * len, 0.0);
  out.dphi_band.assign(static_cast<size_t>(n) * len, 0.0);
  for (int i = 0; i < n; ++i) {
    const int s = std::min(first[i], k - len);
    out.band_start[i] = s;
    for (int j = 0; j < len; ++j) {
      out.phi_band[static_cast<size_t>(i) * len + j] = out.phi(i, s + j);
      out.dphi_band[static_cast<size_t>(i) * len + j] = out.dphi(i, s + j);
    }
  }
}

}  // namespace

Eigen::VectorXd promp_fit(const Eigen::VectorXd& t, const RowMat& pos, int n_basis, double sigma, double ridge) {
  const int m = static_cast<int>(t.size()), n_dof = static_cast<int>(pos.cols());
  const double t0 = t(0), span = t(m - 1) - t(0);
  // The normalised basis alone (no derivatives), column-major so that phi^T phi is one symmetric
  // rank update.
  const double inv_s2 = 1.0 / (sigma * sigma);
  Eigen::MatrixXd phi(m, n_basis);
  for (int i = 0; i < m; ++i) {
    const double z = (t(i) - t0) / span;
    double sum = 0.0;
    for (int k = 0; k < n_basis; ++k) {
      const double d = z - (n_basis == 1 ? 0.5 : static_cast<double>(k) / (n_basis - 1));
      sum += phi(i, k) = std::exp(-0.5 * d * d * inv_s2);
    }
    phi.row(i) /= sum;
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_basis, n_basis);
  a.selfadjointView<Eigen::Lower>().rankUpdate(phi.transpose());
  a.diagonal().array() += ridge;
  const Eigen::MatrixXd wt = a.selfadjointView<Eigen::Lower>().ldlt().solve(phi.transpose() * pos);  // (K x D)
  Eigen::VectorXd w(n_dof * n_basis);
  for (int d = 0; d < n_dof; ++d) w.segment(d * n_basis, n_basis) = wt.col(d);
  return w;
}

std::shared_ptr<const Basis> cached_basis(int n_basis, int n_steps, double sigma) {
  static std::mutex mu;
  static std::map<std::tuple<int, int, double>, std::shared_ptr<const Basis>> cache;
  std::lock_guard<std::mutex> lock(mu);
  const auto key = std::make_tuple(n_basis, n_steps, sigma);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  if (cache.size() >= 32) cache.clear();
  auto b = std::make_shared<const Basis>(make_basis(phase_grid(n_steps), n_basis, sigma));
  cache[key] = b;
  return b;
}

namespace {

void sample_weights_portable(const double* mean, const double* chol, const double* eps, long n_samples, int dk,
                             double* w) {
  for (long si = 0; si < n_samples; ++si) {
    const double* es = eps + si * dk;
    double* ws = w + si * dk;
    for (int r = 0; r < dk; ++r) {
      // Eigen's dot keeps several partial sums (a plain loop is one serial FMA chain).
      ws[r] = mean[r] + Eigen::Map<const Eigen::VectorXd>(chol + static_cast<size_t>(r) * dk, r + 1)
                            .dot(Eigen::Map<const Eigen::VectorXd>(es, r + 1));
    }
  }
}

#if JACO_X86
// Four sums of four accumulators each: (sum a0, sum a1, sum a2, sum a3).
JACO_AVX2_INLINE __m256d hsum4(__m256d a0, __m256d a1, __m256d a2, __m256d a3) {
  const __m256d t0 = _mm256_hadd_pd(a0, a1), t1 = _mm256_hadd_pd(a2, a3);
  return _mm256_add_pd(_mm256_permute2f128_pd(t0, t1, 0x20), _mm256_permute2f128_pd(t0, t1, 0x31));
}

// Four rows of L at a time against up to two samples (the learner's draws come in pairs): each load
// of eps feeds four rows and each load of L two samples. Columns left of the four rows' diagonal block
// go four at a time; the block's lower triangle (and, for the last rows, what is left) term by term,
// so the upper triangle is never read.
JACO_AVX2 void sample_weights_avx2(const double* mean, const double* chol, const double* eps, long n_samples, int dk,
                                   double* w) {
  for (long si = 0; si < n_samples; si += 2) {
    const bool two = si + 1 < n_samples;
    const double* e[2] = {eps + si * dk, two ? eps + (si + 1) * dk : eps + si * dk};
    double* out[2] = {w + si * dk, two ? w + (si + 1) * dk : nullptr};
    int r0 = 0;
    for (; r0 + 4 <= dk; r0 += 4) {
      const double* l[4];
      for (int r = 0; r < 4; ++r) l[r] = chol + static_cast<size_t>(r0 + r) * dk;
      __m256d acc[2][4];
      for (int q = 0; q < 2; ++q) {
        for (int r = 0; r < 4; ++r) acc[q][r] = _mm256_setzero_pd();
      }
      for (int j = 0; j < r0; j += 4) {
        const __m256d e0 = _mm256_loadu_pd(e[0] + j), e1 = _mm256_loadu_pd(e[1] + j);
        for (int r = 0; r < 4; ++r) {
          const __m256d lv = _mm256_loadu_pd(l[r] + j);
          acc[0][r] = _mm256_fmadd_pd(lv, e0, acc[0][r]);
          acc[1][r] = _mm256_fmadd_pd(lv, e1, acc[1][r]);
        }
      }
      for (int q = 0; q < (two ? 2 : 1); ++q) {
        alignas(32) double sum[4];
        _mm256_store_pd(sum, hsum4(acc[q][0], acc[q][1], acc[q][2], acc[q][3]));
        for (int r = 0; r < 4; ++r) {
          double v = sum[r];
          for (int j = r0; j <= r0 + r; ++j) v += l[r][j] * e[q][j];
          out[q][r0 + r] = mean[r0 + r] + v;
        }
      }
    }
    for (int r = r0; r < dk; ++r) {
      const double* l = chol + static_cast<size_t>(r) * dk;
      for (int q = 0; q < (two ? 2 : 1); ++q) {
        double v = 0.0;
        for (int j = 0; j <= r; ++j) v += l[j] * e[q][j];
        out[q][r] = mean[r] + v;
      }
    }
  }
}
#endif

}  // namespace

void sample_weights(const double* mean, const double* chol, const double* eps, long n_samples, int dk, double* w) {
#if JACO_X86
  if (simd_level() >= 1) {
    sample_weights_avx2(mean, chol, eps, n_samples, dk, w);
    return;
  }
#endif
  sample_weights_portable(mean, chol, eps, n_samples, dk, w);
}

PrompKernel::PrompKernel(int n_dof, int n_basis, int n_steps, double duration, double sigma)
    : n_dof_(n_dof), n_basis_(n_basis), n_steps_(n_steps), duration_(duration), sigma_(sigma), t_(n_steps) {
  if (n_dof < 1 || n_basis < 1 || n_steps < 2 || !(duration > 0.0) || !(sigma > 0.0)) {
    throw std::invalid_argument("PrompKernel: needs n_dof >= 1, n_basis >= 1, n_steps >= 2, duration > 0, sigma > 0");
  }
  for (int i = 0; i < n_steps; ++i) t_(i) = duration * static_cast<double>(i) / (n_steps - 1);
  basis_ = cached_basis(n_basis, n_steps, sigma);
  // Each basis value twice, samples padded to whole blocks with zeros, for the paired kernel (dphi
  // already divided by the duration).
  n_dup_ = 2 * ((n_steps + 7) / 8 * 8);  // whole blocks of 4 and 8 samples
  phi_dup_.assign(static_cast<size_t>(n_basis) * n_dup_, 0.0);
  dphi_dup_.assign(static_cast<size_t>(n_basis) * n_dup_, 0.0);
  for (int j = 0; j < n_basis; ++j) {
    for (int i = 0; i < n_steps; ++i) {
      const size_t at = static_cast<size_t>(j) * n_dup_ + 2 * i;
      phi_dup_[at] = phi_dup_[at + 1] = basis_->phi(i, j);
      dphi_dup_[at] = dphi_dup_[at + 1] = basis_->dphi(i, j) / duration;
    }
  }
}

bool PrompKernel::paired() const {
#if JACO_X86
  return n_dof_ <= 6 && basis_->band_len == n_basis_ && n_basis_ <= kPairedMaxBasis && simd_level() >= 1;
#else
  return false;
#endif
}

void PrompKernel::eval(const double* w, double* pos, double* vel) const {
#if JACO_X86
  if (paired()) {
    // W as joint pairs per basis function, an odd joint count padded with a zero joint.
    const int k = n_basis_, pairs = (n_dof_ + 1) / 2;
    alignas(16) double wp[kPairedMaxBasis * 6];
    for (int j = 0; j < k; ++j) {
      for (int d = 0; d < 2 * pairs; ++d) wp[j * 2 * pairs + d] = d < n_dof_ ? w[d * k + j] : 0.0;
    }
    promp_eval_paired(phi_dup_.data(), dphi_dup_.data(), n_steps_, n_dup_, k, wp, n_dof_, pos, vel);
    return;
  }
#endif
  promp_eval(*basis_, w, n_dof_, duration_, pos, vel);
}

void PrompKernel::mean(const double* w, double* pos, double* vel) const { eval(w, pos, vel); }

void PrompKernel::sample(const double* mean, const double* chol, const double* eps, long n_samples, double* w,
                         double* pos, double* vel) const {
  const int dk = n_weights();
  const size_t traj = static_cast<size_t>(n_steps_) * n_dof_;
  sample_weights(mean, chol, eps, n_samples, dk, w);
  for (long i = 0; i < n_samples; ++i) {
    eval(w + i * dk, pos + i * traj, vel ? vel + i * traj : nullptr);
  }
}

}  // namespace jaco
