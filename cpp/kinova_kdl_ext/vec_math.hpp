// sin and cos of four angles at once (AVX2 + FMA), for the batch kernels: within 2 units in the last
// place (1.55 at worst over 4e7 random angles against long double) for |x| < kSincosRange rad.
// Callers check the range and take the scalar path beyond it.
//
// Method: x = k pi/2 + r with k = round(2x/pi) taken by adding 1.5 * 2^52 (the integer then sits in
// the low mantissa bits, so no conversion is needed) and pi/2 split into three doubles (Cody-Waite),
// each product taken by an FMA so r is exact to far below one ulp; |r| <= pi/4. There
// sin r = r + r^3 P(r^2) and cos r = 1 - r^2/2 + r^4 Q(r^2) with P, Q of degree 5: Chebyshev fits
// (mpmath.chebyfit, 50 digits) whose error is below 1e-17 on the interval, evaluated by Estrin's
// scheme (1.54 ulp at worst against long double, tests/test_ext_sincos.py). The quadrant k mod 4 then
// swaps and negates.
#pragma once

#include "simd.hpp"

namespace jaco {

// Largest |x| the vector sincos is accurate for (the reduction keeps k well inside 2^51).
constexpr double kSincosRange = 1e6;

}  // namespace jaco

#if JACO_X86
namespace jaco::avx2 {

JACO_AVX2_INLINE void sincos4(__m256d x, __m256d* sin_out, __m256d* cos_out) {
  const __m256d magic = _mm256_set1_pd(6755399441055744.0);  // 1.5 * 2^52
  const __m256d kb = _mm256_fmadd_pd(x, _mm256_set1_pd(0.6366197723675814), magic);
  const __m256d kd = _mm256_sub_pd(kb, magic);
  __m256d r = _mm256_fnmadd_pd(kd, _mm256_set1_pd(1.5707963267948966), x);
  r = _mm256_fnmadd_pd(kd, _mm256_set1_pd(6.123233995736766e-17), r);
  r = _mm256_fnmadd_pd(kd, _mm256_set1_pd(-1.4973849048591698e-33), r);
  const __m256d z = _mm256_mul_pd(r, r);
  const __m256d z2 = _mm256_mul_pd(z, z);
  // Both polynomials by Estrin's scheme, (c0 + c1 z) + z^2 ((c2 + c3 z) + z^2 (c4 + c5 z)): the same
  // number of FMAs as Horner's but three deep instead of five, so the batch kernels, which overlap
  // many of these, wait less on each.
  const auto estrin = [&](double c0, double c1, double c2, double c3, double c4, double c5) JACO_AVX2_LAMBDA {
    const __m256d lo = _mm256_fmadd_pd(_mm256_set1_pd(c1), z, _mm256_set1_pd(c0));
    const __m256d mid = _mm256_fmadd_pd(_mm256_set1_pd(c3), z, _mm256_set1_pd(c2));
    const __m256d hi = _mm256_fmadd_pd(_mm256_set1_pd(c5), z, _mm256_set1_pd(c4));
    return _mm256_fmadd_pd(_mm256_fmadd_pd(hi, z2, mid), z2, lo);
  };
  const __m256d ps = estrin(-0.16666666666666666, 0.008333333333330948, -0.00019841269836756774,
                            2.7557316101617874e-06, -2.505113165023518e-08, 1.5918115263265974e-10);
  const __m256d sr = _mm256_fmadd_pd(_mm256_mul_pd(ps, z), r, r);
  const __m256d pc = estrin(0.041666666666666664, -0.0013888888888887398, 2.480158729876456e-05,
                            -2.7557317271145144e-07, 2.087614614655861e-09, -1.1382623647474604e-11);
  // The leading 1 - z/2 is added last, so its rounding is the only one at full size.
  const __m256d cr = _mm256_fmadd_pd(pc, z2, _mm256_fnmadd_pd(z, _mm256_set1_pd(0.5), _mm256_set1_pd(1.0)));

  // k mod 4 from kb's low bits: bit 0 swaps sin and cos (as a blend mask in the sign position),
  // bit 1 negates sin, bit 0 xor bit 1 negates cos.
  const __m256i ki = _mm256_castpd_si256(kb);
  const __m256d swap = _mm256_castsi256_pd(_mm256_slli_epi64(ki, 63));
  const __m256d sin_sign = _mm256_and_pd(_mm256_castsi256_pd(_mm256_slli_epi64(ki, 62)), _mm256_set1_pd(-0.0));
  const __m256d cos_sign = _mm256_xor_pd(sin_sign, swap);
  *sin_out = _mm256_xor_pd(_mm256_blendv_pd(sr, cr, swap), sin_sign);
  *cos_out = _mm256_xor_pd(_mm256_blendv_pd(cr, sr, swap), cos_sign);
}

}  // namespace jaco::avx2
#endif

namespace jaco {

// s[i] = sin(q[i]), c[i] = cos(q[i]) for i < n: four at a time with AVX2 when simd_level() >= 1 and
// every |q[i]| < kSincosRange, else the C library's sincos.
void sincos_n(const double* q, int n, double* s, double* c);

}  // namespace jaco
