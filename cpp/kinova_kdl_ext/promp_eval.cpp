// ProMP trajectory evaluation kernels: pos = phi W^T, vel = dphi W^T / duration, for the banded and
// the full basis, portable C++, AVX2 and AVX-512 (chosen at run time, simd.hpp), and the paired
// AVX2 kernel PrompKernel uses for up to six joints.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "promp.hpp"
#include "simd.hpp"

namespace jaco {
namespace {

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
  else eval_pairs_avx2<P, 4, false>(phi_dup, dphi_dup, n, n_dup, k, wp, n_dof, pos, vel);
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

void promp_eval_paired(const double* phi_dup, const double* dphi_dup, int n, int n_dup, int k, const double* wp,
                       int n_dof, double* pos, double* vel) {
#if JACO_X86
  switch ((n_dof + 1) / 2) {
    case 1: eval_pairs<1>(phi_dup, dphi_dup, n, n_dup, k, wp, n_dof, pos, vel); return;
    case 2: eval_pairs<2>(phi_dup, dphi_dup, n, n_dup, k, wp, n_dof, pos, vel); return;
    default: eval_pairs<3>(phi_dup, dphi_dup, n, n_dup, k, wp, n_dof, pos, vel); return;
  }
#else
  (void)phi_dup, (void)dphi_dup, (void)n, (void)n_dup, (void)k, (void)wp, (void)n_dof, (void)pos, (void)vel;
  throw std::logic_error("promp_eval_paired: needs AVX2");
#endif
}

}  // namespace jaco
