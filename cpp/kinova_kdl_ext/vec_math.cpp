#include "vec_math.hpp"

#include <cmath>

namespace jaco {
namespace {

#if JACO_X86
JACO_AVX2 void sincos_n_avx2(const double* q, int n, double* s, double* c) {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    __m256d vs, vc;
    avx2::sincos4(_mm256_loadu_pd(q + i), &vs, &vc);
    _mm256_storeu_pd(s + i, vs);
    _mm256_storeu_pd(c + i, vc);
  }
  if (i < n) {
    alignas(32) double qi[4] = {0.0, 0.0, 0.0, 0.0}, si[4], ci[4];
    for (int k = i; k < n; ++k) qi[k - i] = q[k];
    __m256d vs, vc;
    avx2::sincos4(_mm256_load_pd(qi), &vs, &vc);
    _mm256_store_pd(si, vs);
    _mm256_store_pd(ci, vc);
    for (int k = i; k < n; ++k) {
      s[k] = si[k - i];
      c[k] = ci[k - i];
    }
  }
}
#endif

}  // namespace

void sincos_n(const double* q, int n, double* s, double* c) {
#if JACO_X86
  if (simd_level() >= 1) {
    int i = 0;
    for (; i < n && std::fabs(q[i]) < kSincosRange; ++i) {
    }
    if (i == n) {
      sincos_n_avx2(q, n, s, c);
      return;
    }
  }
#endif
  for (int i = 0; i < n; ++i) ::sincos(q[i], &s[i], &c[i]);
}

}  // namespace jaco
