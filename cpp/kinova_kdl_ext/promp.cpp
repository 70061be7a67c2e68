#include "promp.hpp"

#include "simd.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <tuple>
#include <cmath>
#include <cstring>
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

// wt: (K x dp) row-major, W^T padded with zeros to dp columns (a multiple of 4). DP fixed at compile
// time lets the compiler keep the accumulators in vector registers (SSE2, NEON) on any CPU.
template <int DP>
void eval_fixed(const Basis& b, const double* wt, int n_dof, double inv_dur, double* pos, double* vel) {
  const int n = static_cast<int>(b.band_start.size()), len = b.band_len;
  for (int i = 0; i < n; ++i) {
    double ap[DP] = {}, av[DP] = {};
    const double* ph = &b.phi_band[static_cast<size_t>(i) * len];
    const double* dph = &b.dphi_band[static_cast<size_t>(i) * len];
    const double* w = wt + static_cast<size_t>(b.band_start[i]) * DP;
    for (int j = 0; j < len; ++j, w += DP) {
      const double p = ph[j], v = dph[j];
      for (int d = 0; d < DP; ++d) {
        ap[d] += p * w[d];
        av[d] += v * w[d];
      }
    }
    for (int d = 0; d < n_dof; ++d) pos[static_cast<size_t>(i) * n_dof + d] = ap[d];
    if (vel) {
      for (int d = 0; d < n_dof; ++d) vel[static_cast<size_t>(i) * n_dof + d] = av[d] * inv_dur;
    }
  }
}

void eval_generic(const Basis& b, const double* wt, int dp, int n_dof, double inv_dur, double* pos, double* vel) {
  switch (dp) {
    case 4: eval_fixed<4>(b, wt, n_dof, inv_dur, pos, vel); return;
    case 8: eval_fixed<8>(b, wt, n_dof, inv_dur, pos, vel); return;
    case 12: eval_fixed<12>(b, wt, n_dof, inv_dur, pos, vel); return;
    case 16: eval_fixed<16>(b, wt, n_dof, inv_dur, pos, vel); return;
    default: break;
  }
  const int n = static_cast<int>(b.band_start.size()), len = b.band_len;
  std::vector<double> ap(dp), av(dp);
  for (int i = 0; i < n; ++i) {
    std::fill(ap.begin(), ap.end(), 0.0);
    std::fill(av.begin(), av.end(), 0.0);
    const double* ph = &b.phi_band[static_cast<size_t>(i) * len];
    const double* dph = &b.dphi_band[static_cast<size_t>(i) * len];
    const double* w0 = wt + static_cast<size_t>(b.band_start[i]) * dp;
    for (int j = 0; j < len; ++j) {
      const double* w = w0 + static_cast<size_t>(j) * dp;
      for (int d = 0; d < dp; ++d) {
        ap[d] += ph[j] * w[d];
        av[d] += dph[j] * w[d];
      }
    }
    for (int d = 0; d < n_dof; ++d) {
      pos[static_cast<size_t>(i) * n_dof + d] = ap[d];
      if (vel) vel[static_cast<size_t>(i) * n_dof + d] = av[d] * inv_dur;
    }
  }
}

#if JACO_X86
// Same arithmetic with 4-wide FMA; compiled for AVX2 only in these functions and chosen at run time,
// so the module still loads on a CPU without AVX2. CHUNKS (4 joints each) is a template argument so
// that the accumulators stay in registers.
template <int CHUNKS, bool V>
JACO_AVX2 void eval_avx2(const Basis& b, const double* wt, int n_dof, double inv_dur,
                                                   double* pos, double* vel) {
  constexpr int dp = 4 * CHUNKS;
  const int n = static_cast<int>(b.band_start.size()), len = b.band_len;
  const __m256d scale = _mm256_set1_pd(inv_dur);
  const int full = n_dof / 4, rem = n_dof % 4;
  const __m256i mask = _mm256_setr_epi64x(rem > 0 ? -1 : 0, rem > 1 ? -1 : 0, rem > 2 ? -1 : 0, 0);
  for (int i = 0; i < n; ++i) {
    // Two accumulator sets (even and odd band entries): the FMA latency chain is halved.
    __m256d ap[CHUNKS], av[CHUNKS], ap2[CHUNKS], av2[CHUNKS];
    for (int c = 0; c < CHUNKS; ++c) ap[c] = av[c] = ap2[c] = av2[c] = _mm256_setzero_pd();
    const double* ph = &b.phi_band[static_cast<size_t>(i) * len];
    const double* dph = &b.dphi_band[static_cast<size_t>(i) * len];
    const double* w = wt + static_cast<size_t>(b.band_start[i]) * dp;
    int j = 0;
    for (; j + 1 < len; j += 2, w += 2 * dp) {
      const __m256d bp = _mm256_set1_pd(ph[j]), bp2 = _mm256_set1_pd(ph[j + 1]);
      const __m256d bv = V ? _mm256_set1_pd(dph[j]) : bp, bv2 = V ? _mm256_set1_pd(dph[j + 1]) : bp;
      for (int c = 0; c < CHUNKS; ++c) {
        const __m256d wv = _mm256_loadu_pd(w + 4 * c);
        const __m256d wv2 = _mm256_loadu_pd(w + dp + 4 * c);
        ap[c] = _mm256_fmadd_pd(bp, wv, ap[c]);
        ap2[c] = _mm256_fmadd_pd(bp2, wv2, ap2[c]);
        if constexpr (V) {
          av[c] = _mm256_fmadd_pd(bv, wv, av[c]);
          av2[c] = _mm256_fmadd_pd(bv2, wv2, av2[c]);
        }
      }
    }
    if (j < len) {
      const __m256d bp = _mm256_set1_pd(ph[j]), bv = V ? _mm256_set1_pd(dph[j]) : bp;
      for (int c = 0; c < CHUNKS; ++c) {
        const __m256d wv = _mm256_loadu_pd(w + 4 * c);
        ap[c] = _mm256_fmadd_pd(bp, wv, ap[c]);
        if constexpr (V) av[c] = _mm256_fmadd_pd(bv, wv, av[c]);
      }
    }
    for (int c = 0; c < CHUNKS; ++c) {
      ap[c] = _mm256_add_pd(ap[c], ap2[c]);
      av[c] = _mm256_add_pd(av[c], av2[c]);
    }
    // Whole chunks are stored directly; the last one through a mask (no bounce buffer, which would
    // stall on store forwarding).
    double* prow = pos + static_cast<size_t>(i) * n_dof;
    double* vrow = V ? vel + static_cast<size_t>(i) * n_dof : nullptr;
    for (int c = 0; c < CHUNKS; ++c) {
      const __m256d vs = _mm256_mul_pd(av[c], scale);
      if (c < full) {
        _mm256_storeu_pd(prow + 4 * c, ap[c]);
        if (vrow) _mm256_storeu_pd(vrow + 4 * c, vs);
      } else if (c == full && rem) {
        _mm256_maskstore_pd(prow + 4 * c, mask, ap[c]);
        if (vrow) _mm256_maskstore_pd(vrow + 4 * c, mask, vs);
      }
    }
  }
}

// n_dof <= 8: one 8-wide register holds a whole row of positions (and one its velocities).
template <bool V>
JACO_AVX512 void eval_avx512(const Basis& b, const double* wt, int n_dof, double inv_dur,
                                                    double* pos, double* vel) {
  constexpr int dp = 8;
  const int n = static_cast<int>(b.band_start.size()), len = b.band_len;
  const __m512d scale = _mm512_set1_pd(inv_dur);
  const __mmask8 mask = static_cast<__mmask8>((1u << n_dof) - 1u);
  for (int i = 0; i < n; ++i) {
    __m512d ap = _mm512_setzero_pd(), av = _mm512_setzero_pd();
    __m512d ap2 = _mm512_setzero_pd(), av2 = _mm512_setzero_pd();
    const double* ph = &b.phi_band[static_cast<size_t>(i) * len];
    const double* dph = &b.dphi_band[static_cast<size_t>(i) * len];
    const double* w = wt + static_cast<size_t>(b.band_start[i]) * dp;
    int j = 0;
    for (; j + 1 < len; j += 2, w += 2 * dp) {
      const __m512d wv = _mm512_loadu_pd(w), wv2 = _mm512_loadu_pd(w + dp);
      ap = _mm512_fmadd_pd(_mm512_set1_pd(ph[j]), wv, ap);
      ap2 = _mm512_fmadd_pd(_mm512_set1_pd(ph[j + 1]), wv2, ap2);
      if constexpr (V) {
        av = _mm512_fmadd_pd(_mm512_set1_pd(dph[j]), wv, av);
        av2 = _mm512_fmadd_pd(_mm512_set1_pd(dph[j + 1]), wv2, av2);
      }
    }
    if (j < len) {
      const __m512d wv = _mm512_loadu_pd(w);
      ap = _mm512_fmadd_pd(_mm512_set1_pd(ph[j]), wv, ap);
      if constexpr (V) av = _mm512_fmadd_pd(_mm512_set1_pd(dph[j]), wv, av);
    }
    _mm512_mask_storeu_pd(pos + static_cast<size_t>(i) * n_dof, mask, _mm512_add_pd(ap, ap2));
    if constexpr (V) {
      _mm512_mask_storeu_pd(vel + static_cast<size_t>(i) * n_dof, mask, _mm512_mul_pd(_mm512_add_pd(av, av2), scale));
    }
  }
}
#endif

}  // namespace

void promp_eval(const Basis& b, const double* w, int n_dof, double duration, double* pos, double* vel) {
  const int k = static_cast<int>(b.phi.cols());
  const int level = simd_level();
  const bool wide = level >= 2 && n_dof <= 8;
  // W^T padded to dp columns so every row is whole vectors (8-wide or 4-wide); small (K x dp).
  const int dp = wide ? 8 : (n_dof + 3) / 4 * 4;
  double stack_buf[64 * 8];
  std::vector<double> heap_buf;
  double* wt = stack_buf;
  if (static_cast<size_t>(k) * dp > sizeof(stack_buf) / sizeof(double)) {
    heap_buf.assign(static_cast<size_t>(k) * dp, 0.0);
    wt = heap_buf.data();
  } else {
    std::fill(wt, wt + static_cast<size_t>(k) * dp, 0.0);
  }
  for (int d = 0; d < n_dof; ++d) {
    for (int kk = 0; kk < k; ++kk) wt[static_cast<size_t>(kk) * dp + d] = w[static_cast<size_t>(d) * k + kk];
  }
  const double inv_dur = 1.0 / duration;
#if JACO_X86
  if (wide) {
    if (vel) eval_avx512<true>(b, wt, n_dof, inv_dur, pos, vel);
    else eval_avx512<false>(b, wt, n_dof, inv_dur, pos, vel);
    return;
  }
  if (dp <= 16 && level >= 1) {
    if (vel) {
      switch (dp / 4) {
        case 1: eval_avx2<1, true>(b, wt, n_dof, inv_dur, pos, vel); return;
        case 2: eval_avx2<2, true>(b, wt, n_dof, inv_dur, pos, vel); return;
        case 3: eval_avx2<3, true>(b, wt, n_dof, inv_dur, pos, vel); return;
        default: eval_avx2<4, true>(b, wt, n_dof, inv_dur, pos, vel); return;
      }
    }
    switch (dp / 4) {
      case 1: eval_avx2<1, false>(b, wt, n_dof, inv_dur, pos, vel); return;
      case 2: eval_avx2<2, false>(b, wt, n_dof, inv_dur, pos, vel); return;
      case 3: eval_avx2<3, false>(b, wt, n_dof, inv_dur, pos, vel); return;
      default: eval_avx2<4, false>(b, wt, n_dof, inv_dur, pos, vel); return;
    }
  }
#endif
  eval_generic(b, wt, dp, n_dof, inv_dur, pos, vel);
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
JACO_AVX2_INLINE double hsum(__m256d v) {
  const __m128d s = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
}

// Row r of L against up to two samples at once, so each row is read once per pair (the learner's
// draws come in pairs). Two accumulators per sample halve the FMA latency chain.
JACO_AVX2 void sample_weights_avx2(const double* mean, const double* chol, const double* eps, long n_samples, int dk,
                                   double* w) {
  for (long si = 0; si < n_samples; si += 2) {
    const bool two = si + 1 < n_samples;
    const double* e0 = eps + si * dk;
    const double* e1 = two ? e0 + dk : e0;
    double* w0 = w + si * dk;
    double* w1 = two ? w0 + dk : nullptr;
    for (int r = 0; r < dk; ++r) {
      const double* l = chol + static_cast<size_t>(r) * dk;
      const int len = r + 1;
      __m256d a0 = _mm256_setzero_pd(), b0 = _mm256_setzero_pd(), a1 = _mm256_setzero_pd(), b1 = _mm256_setzero_pd();
      int j = 0;
      for (; j + 8 <= len; j += 8) {
        const __m256d la = _mm256_loadu_pd(l + j), lb = _mm256_loadu_pd(l + j + 4);
        a0 = _mm256_fmadd_pd(la, _mm256_loadu_pd(e0 + j), a0);
        b0 = _mm256_fmadd_pd(lb, _mm256_loadu_pd(e0 + j + 4), b0);
        a1 = _mm256_fmadd_pd(la, _mm256_loadu_pd(e1 + j), a1);
        b1 = _mm256_fmadd_pd(lb, _mm256_loadu_pd(e1 + j + 4), b1);
      }
      if (j + 4 <= len) {
        const __m256d la = _mm256_loadu_pd(l + j);
        a0 = _mm256_fmadd_pd(la, _mm256_loadu_pd(e0 + j), a0);
        a1 = _mm256_fmadd_pd(la, _mm256_loadu_pd(e1 + j), a1);
        j += 4;
      }
      double s0 = hsum(_mm256_add_pd(a0, b0)), s1 = hsum(_mm256_add_pd(a1, b1));
      for (; j < len; ++j) {
        s0 += l[j] * e0[j];
        s1 += l[j] * e1[j];
      }
      w0[r] = mean[r] + s0;
      if (two) w1[r] = mean[r] + s1;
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
}

void PrompKernel::mean(const double* w, double* pos, double* vel) const {
  promp_eval(*basis_, w, n_dof_, duration_, pos, vel);
}

void PrompKernel::sample(const double* mean, const double* chol, const double* eps, long n_samples, double* w,
                         double* pos, double* vel) const {
  const int dk = n_weights();
  const size_t traj = static_cast<size_t>(n_steps_) * n_dof_;
  sample_weights(mean, chol, eps, n_samples, dk, w);
  for (long i = 0; i < n_samples; ++i) {
    promp_eval(*basis_, w + i * dk, n_dof_, duration_, pos + i * traj, vel ? vel + i * traj : nullptr);
  }
}

}  // namespace jaco
