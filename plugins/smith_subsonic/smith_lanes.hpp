// Inline vector helpers of smith_subsonic's kernel code (internal): the
// lane exponentials and the block-wide truncation bound.
#pragma once

#include "smith_internal.hpp"

namespace astromic::smith::internal {

using numerics::any_lane;
using numerics::load_lanes;
using numerics::store_lanes;
using numerics::Vec;

// The number k of halvings that bring |x| = sqrt(x2) below 1/2; x2 becomes
// |x / 2^k|^2 and scale 2^-k.
inline int halve_below_a_half(double& x2, double& scale) {
  int k = 0;
  while (x2 >= 0.25) {
    x2 *= 0.25;
    scale *= 0.5;
    ++k;
  }
  return k;
}

// exp(x) for every lane by a Taylor series of x / 2^k squared k times; the
// degree and k are chosen for the largest |x| of the lanes, so that the
// truncation is below 1e-16 relative.
// `bound` is at least the largest |x|^2 of the lanes.
template <typename V>
[[gnu::always_inline]] inline void exp_lanes(const V& xr, const V& xi, double bound, V& er, V& ei) {
  static constexpr double kInvFact[15] = {1.0,
                                          1.0,
                                          0.5,
                                          1.0 / 6.0,
                                          1.0 / 24.0,
                                          1.0 / 120.0,
                                          1.0 / 720.0,
                                          1.0 / 5040.0,
                                          1.0 / 40320.0,
                                          1.0 / 362880.0,
                                          1.0 / 3628800.0,
                                          1.0 / 39916800.0,
                                          1.0 / 479001600.0,
                                          1.0 / 6227020800.0,
                                          1.0 / 87178291200.0};
  double x2 = bound, scale = 1.0;
  const int squarings = halve_below_a_half(x2, scale);
  const int degree = taylor_degree(x2);
  const V sr = xr * scale, si = xi * scale;
  er = V{} + kInvFact[degree];
  ei = V{};
  for (int d = degree - 1; d >= 0; --d) {
    const V nr = kInvFact[d] + sr * er - si * ei;
    ei = sr * ei + si * er;
    er = nr;
  }
  for (int k = 0; k < squarings; ++k) {
    const V nr = er * er - ei * ei;
    ei = 2.0 * er * ei;
    er = nr;
  }
}

// expm1(x) for the lanes: a Taylor series of x / 2^k, then k doublings
// e(2x) = e(x) (2 + e(x)), which keep the relative accuracy near x = 0.
// `bound` is at least the largest |x|^2 of the lanes.
template <typename V>
[[gnu::always_inline]] inline void expm1_lanes(const V& xr, const V& xi, double bound, V& er,
                                               V& ei) {
  double x2 = bound, scale = 1.0;
  const int doublings = halve_below_a_half(x2, scale);
  const int degree = taylor_degree(x2) + 1;
  const V sr = xr * scale, si = xi * scale;
  // x (1 + x/2 (1 + x/3 (... (1 + x/degree))))
  er = V{} + 1.0;
  ei = V{};
  for (int d = degree; d >= 2; --d) {
    const double inv = kInverse[d];
    const V nr = 1.0 + inv * (sr * er - si * ei);
    ei = inv * (sr * ei + si * er);
    er = nr;
  }
  const V nr = sr * er - si * ei;
  ei = sr * ei + si * er;
  er = nr;
  for (int k = 0; k < doublings; ++k) {
    const V tr = er + 2.0, ti = ei;
    const V pr = er * tr - ei * ti;
    ei = er * ti + ei * tr;
    er = pr;
  }
}

// The largest delta^2 of the whole block (all kLanes, whatever the vector
// length): the truncation of the series below is chosen from it, so that a
// lane's value does not depend on which lanes share its vector.
inline double block_max_delta2(const BlockBase& block) {
  double largest = 0.0;
  for (int l = 0; l < kLanes; ++l) largest = std::max(largest, block.delta[l] * block.delta[l]);
  return largest;
}

}  // namespace astromic::smith::internal
