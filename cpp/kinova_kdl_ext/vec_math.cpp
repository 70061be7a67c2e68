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
  if (i == n) return;
  // The last one to three angles through a masked load and store.
  const int rem = n - i;
  const __m256i mask = _mm256_setr_epi64x(-1, rem > 1 ? -1 : 0, rem > 2 ? -1 : 0, 0);
  __m256d vs, vc;
  avx2::sincos4(_mm256_maskload_pd(q + i, mask), &vs, &vc);
  _mm256_maskstore_pd(s + i, mask, vs);
  _mm256_maskstore_pd(c + i, mask, vc);
}
#endif

}  // namespace

void sincos_n(const double* q, int n, double* s, double* c) {
#if JACO_X86
  if (simd_level() >= 1) {
    bool small = true;
    for (int i = 0; i < n; ++i) small &= std::fabs(q[i]) < kSincosRange;
    if (small) {
      sincos_n_avx2(q, n, s, c);
      return;
    }
  }
#endif
  for (int i = 0; i < n; ++i) ::sincos(q[i], &s[i], &c[i]);
}

}  // namespace jaco
