#include <algorithm>
#include <cstdlib>
#include <string>

#include "numerics/lanes.hpp"

namespace astromic::numerics {

int simd_level() {
  static const int level = [] {
    __builtin_cpu_init();
    int best = 1;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) best = 2;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512cd"))
      best = 3;
    const char* cap = std::getenv("ASTROMIC_SIMD");
    if (cap && std::string(cap) == "avx2") best = std::min(best, 2);
    if (cap && std::string(cap) == "baseline") best = 1;
    return best;
  }();
  return level;
}

const char* simd_name() {
  return simd_level() == 3 ? "avx512" : simd_level() == 2 ? "avx2" : "baseline";
}

}  // namespace astromic::numerics
