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

// The basis without a band (every row uses all K functions, as at the learner's size): R rows at a
// time share each load of W^T, so the kernel is bound by its FMAs rather than by loads, and the R x
// CHUNKS accumulators are independent chains.
template <int CHUNKS, bool V>
JACO_AVX2 void eval_avx2_rows(const Basis& b, const double* wt, int n_dof, double inv_dur, double* pos, double* vel) {
  constexpr int dp = 4 * CHUNKS;
  constexpr int R = V ? 2 : 4;
  const int n = static_cast<int>(b.phi.rows()), k = static_cast<int>(b.phi.cols());
  const double* phi = b.phi.data();
  const double* dphi = b.dphi.data();
  const __m256d scale = _mm256_set1_pd(inv_dur);
  const int full = n_dof / 4, rem = n_dof % 4;
  const __m256i mask = _mm256_setr_epi64x(rem > 0 ? -1 : 0, rem > 1 ? -1 : 0, rem > 2 ? -1 : 0, 0);
  auto store = [&](double* row, __m256d v[CHUNKS]) JACO_AVX2_LAMBDA {
    for (int c = 0; c < CHUNKS; ++c) {
      if (c < full) {
        _mm256_storeu_pd(row + 4 * c, v[c]);
      } else if (c == full && rem) {
        _mm256_maskstore_pd(row + 4 * c, mask, v[c]);
      }
    }
  };
  int i = 0;
  for (; i + R <= n; i += R) {
    __m256d ap[R][CHUNKS], av[R][CHUNKS];
    for (int r = 0; r < R; ++r) {
      for (int c = 0; c < CHUNKS; ++c) ap[r][c] = av[r][c] = _mm256_setzero_pd();
    }
    const double* ph = phi + static_cast<size_t>(i) * k;
    const double* dph = dphi + static_cast<size_t>(i) * k;
    for (int j = 0; j < k; ++j) {
      __m256d w[CHUNKS];
      for (int c = 0; c < CHUNKS; ++c) w[c] = _mm256_loadu_pd(wt + static_cast<size_t>(j) * dp + 4 * c);
      for (int r = 0; r < R; ++r) {
        const __m256d bp = _mm256_broadcast_sd(ph + r * k + j);
        for (int c = 0; c < CHUNKS; ++c) ap[r][c] = _mm256_fmadd_pd(bp, w[c], ap[r][c]);
        if constexpr (V) {
          const __m256d bv = _mm256_broadcast_sd(dph + r * k + j);
          for (int c = 0; c < CHUNKS; ++c) av[r][c] = _mm256_fmadd_pd(bv, w[c], av[r][c]);
        }
      }
    }
    for (int r = 0; r < R; ++r) {
      store(pos + static_cast<size_t>(i + r) * n_dof, ap[r]);
      if constexpr (V) {
        for (int c = 0; c < CHUNKS; ++c) av[r][c] = _mm256_mul_pd(av[r][c], scale);
        store(vel + static_cast<size_t>(i + r) * n_dof, av[r]);
      }
    }
  }
  for (; i < n; ++i) {
    __m256d ap[CHUNKS], av[CHUNKS];
    for (int c = 0; c < CHUNKS; ++c) ap[c] = av[c] = _mm256_setzero_pd();
    for (int j = 0; j < k; ++j) {
      const __m256d bp = _mm256_broadcast_sd(phi + static_cast<size_t>(i) * k + j);
      const __m256d bv = _mm256_broadcast_sd(dphi + static_cast<size_t>(i) * k + j);
      for (int c = 0; c < CHUNKS; ++c) {
        const __m256d wv = _mm256_loadu_pd(wt + static_cast<size_t>(j) * dp + 4 * c);
        ap[c] = _mm256_fmadd_pd(bp, wv, ap[c]);
        if constexpr (V) av[c] = _mm256_fmadd_pd(bv, wv, av[c]);
      }
    }
    store(pos + static_cast<size_t>(i) * n_dof, ap);
    if constexpr (V) {
      for (int c = 0; c < CHUNKS; ++c) av[c] = _mm256_mul_pd(av[c], scale);
      store(vel + static_cast<size_t>(i) * n_dof, av);
    }
  }
}

// Up to six joints without a band (the learner's size). A register holds two samples of two joints,
// lanes (t, d), (t, d+1), (t+1, d), (t+1, d+1): the basis is stored with each value twice
// (phi_dup row j: phi(0, j), phi(0, j), phi(1, j), phi(1, j), ...) and W as joint pairs
// (wp row j: W(0, j), W(1, j), W(2, j), ...), broadcast as (a, b, a, b). So no lane is idle (six
// joints padded to eight waste a quarter), one basis load feeds all joint pairs, the W pairs are
// loaded once per basis function for B sample pairs, and the low and high halves of a register are
// two rows' values of two adjacent joints, stored with no transpose.
// Accumulators of B sample pairs x P joint pairs (positions, and velocities when V), over the K
// basis functions of one block.
template <int P, int B, bool V>
JACO_AVX2_INLINE void accumulate_pairs(const double* pj, const double* dj, int n_dup, int k, const double* wp,
                                       __m256d ap[B][P], __m256d av[B][P]) {
  __m256d a[B][P], v[B][P];
  for (int b = 0; b < B; ++b) {
    for (int p = 0; p < P; ++p) a[b][p] = v[b][p] = _mm256_setzero_pd();
  }
  for (int j = 0; j < k; ++j, pj += n_dup, dj += n_dup) {
    __m256d wv[P];
    for (int p = 0; p < P; ++p) wv[p] = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(wp + (j * P + p) * 2));
    for (int b = 0; b < B; ++b) {
      const __m256d ph = _mm256_loadu_pd(pj + 4 * b);
      for (int p = 0; p < P; ++p) a[b][p] = _mm256_fmadd_pd(wv[p], ph, a[b][p]);
      if constexpr (V) {
        const __m256d dh = _mm256_loadu_pd(dj + 4 * b);
        for (int p = 0; p < P; ++p) v[b][p] = _mm256_fmadd_pd(wv[p], dh, v[b][p]);
      }
    }
  }
  for (int b = 0; b < B; ++b) {
    for (int p = 0; p < P; ++p) {
      ap[b][p] = a[b][p];
      if constexpr (V) av[b][p] = v[b][p];
    }
  }
}

template <int P, int B, bool V>
JACO_AVX2 void eval_pairs_avx2(const double* phi_dup, const double* dphi_dup, int n, int n_dup, int k,
                               const double* wp, int n_dof, double* pos, double* vel) {
  for (int t0 = 0; t0 < n; t0 += 2 * B) {
    __m256d ap[B][P], av[B][P];
    accumulate_pairs<P, B, V>(phi_dup + 2 * t0, dphi_dup + 2 * t0, n_dup, k, wp, ap, av);
    if (t0 + 2 * B <= n && n_dof == 2 * P) {
      // Whole block, even joint count: every half register is stored as it is.
      for (int b = 0; b < B; ++b) {
        double* o = pos + static_cast<size_t>(t0 + 2 * b) * (2 * P);
        for (int p = 0; p < P; ++p) {
          _mm_storeu_pd(o + 2 * p, _mm256_castpd256_pd128(ap[b][p]));
          _mm_storeu_pd(o + 2 * P + 2 * p, _mm256_extractf128_pd(ap[b][p], 1));
        }
        if constexpr (V) {
          double* v = vel + static_cast<size_t>(t0 + 2 * b) * (2 * P);
          for (int p = 0; p < P; ++p) {
            _mm_storeu_pd(v + 2 * p, _mm256_castpd256_pd128(av[b][p]));
            _mm_storeu_pd(v + 2 * P + 2 * p, _mm256_extractf128_pd(av[b][p], 1));
          }
        }
      }
      continue;
    }
    // The last block or an odd joint count, value by value.
    for (int b = 0; b < B; ++b) {
      alignas(32) double bp[P][4], bv[P][4];
      for (int p = 0; p < P; ++p) {
        _mm256_store_pd(bp[p], ap[b][p]);
        if constexpr (V) _mm256_store_pd(bv[p], av[b][p]);
      }
      for (int h = 0; h < 2; ++h) {
        const int t = t0 + 2 * b + h;
        if (t >= n) break;
        for (int d = 0; d < n_dof; ++d) {
          pos[static_cast<size_t>(t) * n_dof + d] = bp[d / 2][2 * h + d % 2];
          if constexpr (V) vel[static_cast<size_t>(t) * n_dof + d] = bv[d / 2][2 * h + d % 2];
        }
      }
    }
  }
}

template <int P>
void eval_pairs(const double* phi_dup, const double* dphi_dup, int n, int n_dup, int k, const double* wp, int n_dof,
                double* pos, double* vel) {
  if (vel) eval_pairs_avx2<P, 2, true>(phi_dup, dphi_dup, n, n_dup, k, wp, n_dof, pos, vel);
  else eval_pairs_avx2<P, 3, false>(phi_dup, dphi_dup, n, n_dup, k, wp, n_dof, pos, vel);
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
  if (level >= 1 && b.band_len == k && dp <= 8) {
    if (dp == 4) {
      if (vel) eval_avx2_rows<1, true>(b, wt, n_dof, inv_dur, pos, vel);
      else eval_avx2_rows<1, false>(b, wt, n_dof, inv_dur, pos, vel);
    } else {
      if (vel) eval_avx2_rows<2, true>(b, wt, n_dof, inv_dur, pos, vel);
      else eval_avx2_rows<2, false>(b, wt, n_dof, inv_dur, pos, vel);
    }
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
  n_dup_ = 2 * ((n_steps + 11) / 12 * 12);  // blocks of 4 and 6 samples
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
    const double* pd = phi_dup_.data();
    const double* dd = dphi_dup_.data();
    switch (pairs) {
      case 1: eval_pairs<1>(pd, dd, n_steps_, n_dup_, k, wp, n_dof_, pos, vel); return;
      case 2: eval_pairs<2>(pd, dd, n_steps_, n_dup_, k, wp, n_dof_, pos, vel); return;
      default: eval_pairs<3>(pd, dd, n_steps_, n_dup_, k, wp, n_dof_, pos, vel); return;
    }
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
