// Which vector instructions the kernels may use. The module is compiled for the baseline x86-64 (or
// any other CPU); the AVX2 and AVX-512 kernels are compiled per function and chosen at run time, so
// the module still loads on a CPU without them. Tests lower the cap to hold every path to the same
// reference.
#pragma once

namespace jaco {

// 0 portable C++, 1 AVX2+FMA, 2 AVX-512F: the best the CPU has, up to the cap.
int simd_level();
// Cap the level (0, 1 or 2); values outside are clamped.
void set_simd_level(int level);

}  // namespace jaco

#if defined(__x86_64__) && defined(__GNUC__)
#define JACO_X86 1
#include <immintrin.h>
// Kernels and the helpers inlined into them.
#define JACO_AVX2 __attribute__((target("avx2,fma")))
#define JACO_AVX2_INLINE __attribute__((target("avx2,fma"), always_inline)) inline
#define JACO_AVX512 __attribute__((target("avx512f")))
// A lambda called from an AVX2 kernel (lambdas do not inherit their enclosing function's target).
#define JACO_AVX2_LAMBDA __attribute__((target("avx2,fma"), always_inline))
#else
#define JACO_X86 0
#endif
