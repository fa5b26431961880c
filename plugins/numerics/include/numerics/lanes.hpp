// Vector lanes shared by the cascade theories: GCC vector types of L
// doubles (8 for AVX-512, 4 for AVX2, 2 for the SSE2 baseline), the run-time
// choice of instruction set, and the few lane helpers every kernel needs.
//
// A vectorised function is written once as an always_inline template body
// over L and instantiated three times, in functions compiled with
// [[gnu::target("arch=x86-64-v4")]], [[gnu::target("arch=x86-64-v3")]] and
// the baseline; ASTROMIC_NUMERICS_PICK(name) picks name_avx512, name_avx2 or
// name_baseline for the processor. (GCC 12's target_clones would lower the
// lane comparisons to scalar code in every clone.) Compile the callers with
// -ffp-contract=off: then every version gives the same bits.
#pragma once

#include <cstring>

namespace astromic::numerics {

/// The widest vector: 8 doubles (AVX-512). Data laid out for the lanes is
/// padded to multiples of it, so that all versions see the same layout.
inline constexpr int kMaxLanes = 8;

template <int L>
struct VectorOf;
template <>
struct VectorOf<8> {
  using type = double __attribute__((vector_size(64)));
};
template <>
struct VectorOf<4> {
  using type = double __attribute__((vector_size(32)));
};
template <>
struct VectorOf<2> {
  using type = double __attribute__((vector_size(16)));
};
/// L doubles in one vector: 8 for AVX-512, 4 for AVX2, 2 for the baseline (SSE2).
template <int L>
using Vec = typename VectorOf<L>::type;

/// The instruction set in use: 3 AVX-512, 2 AVX2 with FMA, 1 the baseline,
/// detected once; the environment variable ASTROMIC_SIMD ("avx2" or
/// "baseline") caps it, so that tests can run every version.
int simd_level();
/// "avx512", "avx2" or "baseline" for simd_level().
const char* simd_name();
/// For tests: use `level` from now on (capped at what the processor has);
/// returns the level in use. The library's functions pick their version at
/// every call and follow it; a caller that keeps ASTROMIC_NUMERICS_PICK's
/// result in a static keeps the version it picked first.
int set_simd_level(int level);

/// A vector from its doubles (an unaligned load; an out-parameter, because a
/// by-value vector result has another ABI in other instruction sets).
template <typename V>
[[gnu::always_inline]] inline void load_lanes(V& v, const double* values) {
  std::memcpy(&v, values, sizeof v);
}

template <typename V>
[[gnu::always_inline]] inline void store_lanes(double* values, const V& v) {
  std::memcpy(values, &v, sizeof v);
}

/// Is any lane of a 0/1 mask set? (The order of the sum does not matter: its
/// terms are 0 and 1.)
template <typename V>
[[gnu::always_inline]] inline bool any_lane(const V& mask) {
  constexpr int lanes = sizeof(V) / sizeof(double);
  double sum = 0.0;
  for (int l = 0; l < lanes; ++l) sum += mask[l];
  return sum != 0.0;
}

}  // namespace astromic::numerics

/// Defines name_avx512, name_avx2 and name_baseline, each calling
/// body<8>, body<4> or body<2> (an always_inline template over the lane
/// count) with `args`: `params` is the parenthesised parameter list, `args`
/// the parenthesised argument list.
#define ASTROMIC_NUMERICS_VERSIONS(result, name, body, params, args)                     \
  [[gnu::target("arch=x86-64-v4")]] result name##_avx512 params { return body<8> args; } \
  [[gnu::target("arch=x86-64-v3")]] result name##_avx2 params { return body<4> args; }   \
  result name##_baseline params { return body<2> args; }

/// The version of `name` (name_avx512, name_avx2, name_baseline) for the
/// processor (the library's functions pick at every call, so that
/// set_simd_level applies; a caller may keep the result in a static).
#define ASTROMIC_NUMERICS_PICK(name)                          \
  (::astromic::numerics::simd_level() == 3   ? &name##_avx512 \
   : ::astromic::numerics::simd_level() == 2 ? &name##_avx2   \
                                             : &name##_baseline)
