#include "simd.hpp"

#include <algorithm>
#include <atomic>

namespace jaco {
namespace {

int best_level() {
#if JACO_X86
  static const int level = __builtin_cpu_supports("avx512f")                                  ? 2
                           : (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) ? 1
                                                                                                 : 0;
  return level;
#else
  return 0;
#endif
}

std::atomic<int> g_cap{2};

}  // namespace

void set_simd_level(int level) { g_cap = std::min(std::max(level, 0), 2); }
int simd_level() { return std::min(g_cap.load(std::memory_order_relaxed), best_level()); }

}  // namespace jaco
