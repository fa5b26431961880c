// The seeded random stream and CPU clock of the version-comparison drivers
// (tests/aero_*/compare_versions.cpp): splitmix64 (Vigna 2015), so that two
// builds, on any platform and standard library, draw the same cases.
#pragma once

#include <cstdint>
#include <ctime>

namespace astromic::testing {

struct SeededStream {
  std::uint64_t state;
  /// Uniform on [lo, hi) with 53 random bits.
  double uniform(double lo, double hi) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1.0p-53;
  }
};

inline double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace astromic::testing
