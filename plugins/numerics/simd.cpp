#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <string>

#include "numerics/lanes.hpp"

namespace astromic::numerics {
namespace {

int best_simd_level() {
  static const int level = [] {
    __builtin_cpu_init();
    int best = 1;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) best = 2;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512cd"))
      best = 3;
    return best;
  }();
  return level;
}

std::atomic<int>& level_in_use() {
  static std::atomic<int> level = [] {
    int best = best_simd_level();
    const char* cap = std::getenv("ASTROMIC_SIMD");
    if (cap && std::string(cap) == "avx2") best = std::min(best, 2);
    if (cap && std::string(cap) == "baseline") best = 1;
    return best;
  }();
  return level;
}

}  // namespace

int simd_level() { return level_in_use().load(std::memory_order_relaxed); }

int set_simd_level(int level) {
  level_in_use().store(std::clamp(level, 1, best_simd_level()), std::memory_order_relaxed);
  return simd_level();
}

const char* simd_name() {
  return simd_level() == 3 ? "avx512" : simd_level() == 2 ? "avx2" : "baseline";
}

}  // namespace astromic::numerics
