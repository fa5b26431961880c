// Chebyshev interpolant of the smooth part of the cascade kernel on each
// side of delta = 0 (docs/theory/smith-subsonic.md sec. 3).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numerics/chebyshev.hpp>

#include "smith_internal.hpp"

namespace astromic::smith::internal {

// The Bernstein parameter on [lo, 2] of the nearest of the images
// n (e +- i beta h), n = +-1, +-2 (the set is symmetric, so it serves both
// sides of delta = 0).
double image_bernstein(double e, double beta_h, double lo) {
  double rho = std::numeric_limits<double>::infinity();
  for (int n = 1; n <= 2; ++n) {
    for (double re_sign : {1.0, -1.0}) {
      const cd image(re_sign * n * e, n * beta_h);
      const cd z = (2.0 * image - (2.0 + lo)) / (2.0 - lo);
      const cd root = std::sqrt(z * z - 1.0);
      rho = std::min(rho, std::max(std::abs(z + root), std::abs(z - root)));
    }
  }
  return rho;
}

namespace {

// The degree at which the Chebyshev coefficients of G_smooth on [lo, 2]
// (and [-2, -lo]) are expected to fall below eps. They fall like rho^-n,
// rho the Bernstein parameter of the nearest singularity: the kernel is
// singular at the Prandtl-Glauert images n (e +- i beta h) of the
// neighbouring blades (the points where a family's u = 1, sec. 2). The
// factor 0.92 is the observed ratio of the needed to this estimated degree
// on the paper's strips (0.86-0.94); a low guess only costs one doubling.
int predicted_degree(const CaseData& q, double lo, double eps) {
  const double rho = image_bernstein(q.e, q.beta * q.h, lo);
  if (!(rho > 1.0 + 1e-3)) return 512;
  const double degree = 0.92 * std::log(1.0 / eps) / std::log(rho);
  return static_cast<int>(std::clamp(degree, 8.0, 512.0));
}

}  // namespace

KernelInterpolant::KernelInterpolant(const CaseData& q, ModeTable& modes, double sign, double lo,
                                     double eps, long max_modes)
    : sign_(sign), lo_(lo) {
  std::vector<BlockBase>& blocks = strip_blocks(q, sign, lo);
  std::size_t visited = 0;
  // Chebyshev-Lobatto points u_i = cos(pi i / m): doubling m keeps the
  // kernel values already computed (every second point). The first m is
  // the predicted degree, with m + 1 a whole number of kernel blocks.
  std::vector<cd> values;
  const int first =
      std::max(2 * kLanes, kLanes * ((predicted_degree(q, lo, eps) + kLanes) / kLanes)) - 1;
  for (int m = first;; m *= 2) {
    const std::vector<double>& points = numerics::lobatto_points(m);
    std::vector<cd> next(static_cast<std::size_t>(m + 1));
    std::vector<int> fresh;
    std::vector<double> deltas;
    for (int i = 0; i <= m; ++i) {
      if (!values.empty() && i % 2 == 0) {
        next[i] = values[i / 2];
        continue;
      }
      fresh.push_back(i);
      deltas.push_back(sign_ * to_delta(points[static_cast<std::size_t>(i)]));
    }
    for (std::size_t b = 0; b < fresh.size(); b += kLanes) {
      const int lanes = static_cast<int>(std::min<std::size_t>(kLanes, fresh.size() - b));
      // The blocks come in the same order for every phase of a strip.
      if (visited == blocks.size()) blocks.push_back(make_block_base(q, &deltas[b], lanes));
      if (!blocks[visited].holds(&deltas[b], lanes))
        blocks[visited] = make_block_base(q, &deltas[b], lanes);
      cd kr[kLanes];
      kernel_smooth_lanes(q, modes, blocks[visited++], eps, max_modes, kr);
      for (int l = 0; l < lanes; ++l) {
        next[fresh[b + l]] = kr[l];
      }
    }
    values = std::move(next);
    degree_ = m;
    // a_{m-r} = (2/m) sum'' f_i (-1)^i T_r(u_i), r = 0..3 (a_m halved).
    cd top[4] = {0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i <= m; ++i) {
      const double u = points[static_cast<std::size_t>(i)];
      const double weight = ((i % 2) ? -1.0 : 1.0) * ((i == 0 || i == m) ? 0.5 : 1.0);
      const double t[4] = {1.0, u, 2.0 * u * u - 1.0, (4.0 * u * u - 3.0) * u};
      for (int r = 0; r < 4; ++r) top[r] += values[i] * (weight * t[r]);
    }
    double last = 0.0;
    for (int r = 0; r < 4; ++r)
      last = std::max(last, abs_finite(top[r]) * (r == 0 ? 1.0 : 2.0) / static_cast<double>(m));
    if (last < eps || m >= 1024) break;
  }
  // The whole series, for the Clenshaw sums.
  const std::size_t size = static_cast<std::size_t>(degree_ + 1);
  coef_r_.assign(size, 0.0);
  coef_i_.assign(size, 0.0);
  numerics::chebyshev_coefficients(values.data(), degree_, coef_r_.data(), coef_i_.data());
}

std::vector<BlockBase>& KernelInterpolant::strip_blocks(const CaseData& q, double sign, double lo) {
  struct Entry {
    std::array<double, 7> key;
    std::vector<BlockBase> bases;
  };
  thread_local std::vector<Entry> cache;
  // Everything the blocks depend on (the singular part through the log terms).
  const std::array<double, 7> key = {q.mach, q.k, q.e, q.h, sign, lo, q.log_cut};
  for (Entry& e : cache)
    if (e.key == key) return e.bases;
  constexpr std::size_t kEntries = 4;
  if (cache.size() >= kEntries) cache.erase(cache.begin());
  cache.push_back({key, {}});
  return cache.back().bases;
}

}  // namespace astromic::smith::internal
