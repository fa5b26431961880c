// Collocation of smith_subsonic: the grids and their exact singular
// operators, the collocation system of one level and the ladder of levels
// with its error control (docs/theory/smith-subsonic.md secs. 3-4).
#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <numerics/chebyshev.hpp>
#include <numerics/padded_lu.hpp>
#include <optional>
#include <sstream>

#include "smith_internal.hpp"

namespace astromic::smith {

using internal::CaseData;
using internal::cd;
using internal::image_bernstein;
using internal::KernelInterpolant;
using internal::kI;
using internal::kLanes;
using internal::kLogTerms;
using internal::kPi;
using internal::kTwoPi;
using internal::make_case_data;
using internal::ModeTable;
using numerics::chebyshev_t;
using numerics::chebyshev_w;

namespace {

// The collocation systems' right-hand sides (plunge, pitch).
constexpr int kAugmentedRhs = 2;
std::size_t augmented_row_length(int n) { return numerics::padded_row_length(n, kAugmentedRhs); }

}  // namespace

SmithCascade::Grid SmithCascade::make_grid(int n) {
  Grid grid;
  grid.n = n;
  const double denom = 2.0 * n + 1.0;
  for (int j = 1; j <= n; ++j) {
    const double theta = 2.0 * kPi * j / denom;
    grid.t.push_back(std::cos(theta));
    grid.w.push_back(4.0 * kPi / denom * std::pow(std::sin(0.5 * theta), 2));
    grid.x.push_back(std::cos((2.0 * j - 1.0) * kPi / denom));
  }
  const auto lambda = [](int m) { return m == 0 ? -kPi * std::log(2.0) : -kPi / m; };
  // int w W_m log|x - t| dt, from w W_m = (T_m - T_{m+1}) / sqrt(1 - t^2).
  const auto capital_lambda = [&](int m, double x) {
    return lambda(m) * chebyshev_t(m, x) - lambda(m + 1) * chebyshev_t(m + 1, x);
  };
  grid.basis.assign(static_cast<std::size_t>(n * n), 0.0);
  for (int m = 0; m < n; ++m) {
    for (int j = 0; j < n; ++j) grid.basis[m * n + j] = chebyshev_w(m, grid.t[j]) * grid.w[j] / kPi;
  }
  grid.cauchy.assign(static_cast<std::size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) grid.cauchy[i * n + j] = grid.w[j] / (grid.t[j] - grid.x[i]);
  }
  // t^q g in the W basis, by t W_m = (W_{m+1} + W_{m-1}) / 2 (m >= 1) and
  // t W_0 = (W_1 - W_0) / 2; then int w W_m log|x - t| dt = Lambda_m(x).
  const int len = n + kLogTerms;
  std::vector<double> lam_table(static_cast<std::size_t>(n * len));
  for (int i = 0; i < n; ++i) {
    for (int m = 0; m < len; ++m) lam_table[i * len + m] = capital_lambda(m, grid.x[i]);
  }
  for (auto& matrix : grid.xlog) matrix.assign(static_cast<std::size_t>(n * n), 0.0);
  std::vector<std::vector<double>> powers(kLogTerms, std::vector<double>(len, 0.0));
  for (int j = 0; j < n; ++j) {
    for (auto& v : powers) std::fill(v.begin(), v.end(), 0.0);
    for (int m = 0; m < n; ++m) powers[0][m] = grid.basis[m * n + j];
    for (int q = 1; q < kLogTerms; ++q) {
      const std::vector<double>& from = powers[q - 1];
      std::vector<double>& to = powers[q];
      for (int m = 0; m + 1 < len; ++m) {
        if (from[m] == 0.0) continue;
        if (m == 0) {
          to[1] += 0.5 * from[0];
          to[0] -= 0.5 * from[0];
        } else {
          to[m + 1] += 0.5 * from[m];
          to[m - 1] += 0.5 * from[m];
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      double moment[kLogTerms];  // int w t^q g log|x_i - t| dt
      for (int q = 0; q < kLogTerms; ++q) {
        double acc = 0.0;
        for (int m = 0; m < len; ++m) acc += powers[q][m] * lam_table[i * len + m];
        moment[q] = acc;
      }
      const double x = grid.x[i];
      for (int p = 0; p < kLogTerms; ++p) {
        // (x - t)^p = sum_q binom(p, q) x^{p-q} (-t)^q
        double acc = 0.0, binom = 1.0;
        for (int q = 0; q <= p; ++q) {
          acc += binom * std::pow(x, p - q) * ((q % 2) ? -1.0 : 1.0) * moment[q];
          binom = binom * (p - q) / (q + 1);
        }
        grid.xlog[p][i * n + j] = acc;
      }
    }
  }
  return grid;
}

SmithCascade::SmithCascade(SmithOptions options) : options_(options) {
  // Steps of four points up to 32: the difference of successive grids is the
  // error estimate, and small steps stop closer to the grid that suffices.
  for (int n : {8, 12, 16, 20, 24, 28, 32, 40, 48, 64, 96, 128}) {
    if (n > options_.max_points) break;
    grids_.push_back(make_grid(n));
  }
  if (grids_.size() < 2) throw DomainError("smith_subsonic: max_points must be at least 12");
  // One interpolation range serves every grid up to 32 points.
  covered_by_small_grids_ = 2.0;
  for (const Grid& g : grids_) {
    double closest = 2.0;
    for (int i = 0; i < g.n; ++i) {
      for (int j = 0; j < g.n; ++j) closest = std::min(closest, std::abs(g.x[i] - g.t[j]));
    }
    closest_node_difference_.push_back(closest);
    if (g.n <= 32) covered_by_small_grids_ = std::min(covered_by_small_grids_, closest);
    // The collocation points are the pressure nodes mirrored, x_i = -t_{n-1-i}
    // (0-based), so x_i - t_j = x_{n-1-j} - t_{n-1-i}: each difference but
    // those on the anti-diagonal serves two entries, and the kernel is
    // evaluated once for both.
    GridSides sides;
    const std::size_t row_length = augmented_row_length(g.n);
    const auto place = [row_length](int i, int j) {
      return static_cast<std::size_t>(i) * row_length + static_cast<std::size_t>(j);
    };
    for (int i = 0; i < g.n; ++i) {
      for (int j = 0; j < g.n; ++j) {
        const int i_mirror = g.n - 1 - j, j_mirror = g.n - 1 - i;
        if (i * g.n + j > i_mirror * g.n + j_mirror) continue;  // the mirror has it
        const double delta = g.x[static_cast<std::size_t>(i)] - g.t[static_cast<std::size_t>(j)];
        const int sd = delta > 0.0 ? 0 : 1;
        const bool twin = i != i_mirror;
        sides.entries[sd].push_back(place(i, j));
        sides.abs_delta[sd].push_back(std::abs(delta));
        sides.weight[sd].push_back(g.w[static_cast<std::size_t>(j)]);
        sides.mirror[sd].push_back(twin ? place(i_mirror, j_mirror) : place(i, j));
        sides.mirror_weight[sd].push_back(twin ? g.w[static_cast<std::size_t>(j_mirror)] : 0.0);
      }
    }
    grid_sides_.push_back(std::move(sides));
  }
}

struct SmithCascade::Solution {
  std::complex<double> l_hh, l_ha, l_ah, l_aa;
  std::vector<cd> g_h, g_a;
};

namespace {

// The Cauchy and delta^p log|delta| parts of a grid's collocation matrix,
// weights included. They depend on M and k only, not on the interblade
// phase or the cascade geometry, so the phases of a strip (evaluated in a
// row on one thread) share them: kept per thread for the last (M, k).
struct SingularPart {
  std::vector<double> re, im;
  bool current = false;  ///< made for the cache's (M, k, log cut)
};

// re = Re(c) cauchy + sum_p Re(log_coef[p]) xlog[p], im likewise, each
// entry summed in registers in the order p = 0, 1, ... (the same bits as
// adding one term at a time over the whole matrix) and stored once. Added
// one term at a time, the 2 (1 + log_terms) read-modify-write sweeps of re
// and im were the largest part of solve(), and their time depended on the
// memory layout: after the split into files the same instructions took
// about 1.7 times as long, 9 % of a new strip.
void make_singular_part(const CaseData& q, const SmithCascade::Grid& grid, SingularPart& part) {
  using V = numerics::Vec<2>;
  const std::size_t nn = static_cast<std::size_t>(grid.n) * static_cast<std::size_t>(grid.n);
  const cd c_cauchy = q.beta / kTwoPi;
  part.re.resize(nn);
  part.im.resize(nn);
  const int terms = q.log_terms;
  const double* xl[kLogTerms];
  double lr[kLogTerms], li[kLogTerms];
  for (int p = 0; p < terms; ++p) {
    xl[p] = grid.xlog[p].data();
    lr[p] = q.log_coef[p].real();
    li[p] = q.log_coef[p].imag();
  }
  const double cr = c_cauchy.real(), ci = c_cauchy.imag();
  const double* cauchy = grid.cauchy.data();
  std::size_t ij = 0;
  for (; ij + 2 <= nn; ij += 2) {
    V x;
    numerics::load_lanes(x, cauchy + ij);
    V acc_r = cr * x, acc_i = ci * x;
    for (int p = 0; p < terms; ++p) {
      numerics::load_lanes(x, xl[p] + ij);
      acc_r += lr[p] * x;
      acc_i += li[p] * x;
    }
    numerics::store_lanes(part.re.data() + ij, acc_r);
    numerics::store_lanes(part.im.data() + ij, acc_i);
  }
  for (; ij < nn; ++ij) {
    double acc_r = cr * cauchy[ij], acc_i = ci * cauchy[ij];
    for (int p = 0; p < terms; ++p) {
      acc_r += lr[p] * xl[p][ij];
      acc_i += li[p] * xl[p][ij];
    }
    part.re[ij] = acc_r;
    part.im[ij] = acc_i;
  }
  part.current = true;
}

const SingularPart& singular_part(const CaseData& q, const SmithCascade::Grid& grid) {
  struct Cache {
    double mach = -1.0, k = -1.0, log_cut = 0.0;
    std::map<int, SingularPart> by_points;  // storage reused from strip to strip
  };
  thread_local Cache cache;
  if (cache.mach != q.mach || cache.k != q.k || cache.log_cut != q.log_cut) {
    cache.mach = q.mach;
    cache.k = q.k;
    cache.log_cut = q.log_cut;
    for (auto& entry : cache.by_points) entry.second.current = false;
  }
  SingularPart& part = cache.by_points[grid.n];
  if (!part.current) make_singular_part(q, grid, part);
  return part;
}

}  // namespace

struct SmithCascade::Kernels {
  CaseData q;
  ModeTable modes;
  KernelInterpolant downstream, upstream;
  Kernels(const AeroCase& c, double lo, double eps, long max_modes)
      : q(make_case_data(c, eps)),
        modes(q),
        downstream(q, modes, 1.0, lo, eps, max_modes),
        upstream(q, modes, -1.0, lo, eps, max_modes) {}
};

SmithCascade::Solution SmithCascade::solve(const AeroCase& c, const Grid& grid,
                                           const Kernels& kernels) const {
  const CaseData& q = kernels.q;
  const int n = grid.n;
  Solution sol;
  // [A | B] with the plunge and pitch upwash as B, rows padded to whole
  // Lanes. Storage aligned to 64 bytes by hand (this function is compiled
  // for the baseline instruction set, where alignof(Lanes) is less).
  const std::size_t row_length = augmented_row_length(n);
  const std::size_t doubles = static_cast<std::size_t>(n) * row_length;
  thread_local std::vector<double> storage;
  storage.assign(2 * doubles + kLanes, 0.0);
  void* start = storage.data();
  std::size_t space = storage.size() * sizeof(double);
  double* const flat_r =
      static_cast<double*>(std::align(64, 2 * doubles * sizeof(double), start, space));
  double* const flat_i = flat_r + doubles;
  // A: the Cauchy and log singular parts, integrated exactly, plus w_j
  // G_smooth(x_i - t_j) side by side of delta = 0.
  const SingularPart& singular = singular_part(q, grid);
  for (int i = 0; i < n; ++i) {
    std::memcpy(flat_r + static_cast<std::size_t>(i) * row_length,
                singular.re.data() + static_cast<std::size_t>(i * n), n * sizeof(double));
    std::memcpy(flat_i + static_cast<std::size_t>(i) * row_length,
                singular.im.data() + static_cast<std::size_t>(i * n), n * sizeof(double));
  }
  const std::size_t grid_index = static_cast<std::size_t>(&grid - grids_.data());
  const GridSides& sides = grid_sides_[grid_index];
  const KernelInterpolant* kernel_of[2] = {&kernels.downstream, &kernels.upstream};
  thread_local std::vector<double> u, value_r, value_i;
  for (int sd = 0; sd < 2; ++sd) {
    const std::vector<std::size_t>& entries = sides.entries[sd];
    const std::vector<double>& abs_delta = sides.abs_delta[sd];
    const std::vector<double>& weight = sides.weight[sd];
    const std::size_t count = entries.size();
    u.resize(count);
    value_r.resize(count);
    value_i.resize(count);
    for (std::size_t e = 0; e < count; ++e) u[e] = kernel_of[sd]->to_u(abs_delta[e]);
    kernel_of[sd]->evaluate_many(u.data(), value_r.data(), value_i.data(), count);
    const std::vector<std::size_t>& mirror = sides.mirror[sd];
    const std::vector<double>& mirror_weight = sides.mirror_weight[sd];
    for (std::size_t e = 0; e < count; ++e) {
      const std::size_t at = entries[e], twin = mirror[e];
      flat_r[at] += weight[e] * value_r[e];
      flat_i[at] += weight[e] * value_i[e];
      flat_r[twin] += mirror_weight[e] * value_r[e];
      flat_i[twin] += mirror_weight[e] * value_i[e];
    }
  }
  for (int i = 0; i < n; ++i) {
    double* row_r = flat_r + static_cast<std::size_t>(i) * row_length;
    double* row_i = flat_i + static_cast<std::size_t>(i) * row_length;
    row_r[n] = 0.0;  // plunge h/b = 1 (down): v = -i k
    row_i[n] = -q.k;
    row_r[n + 1] = -1.0;  // pitch alpha = 1 (LE up): v = -1 - i k (x - a)
    row_i[n + 1] = -q.k * (grid.x[i] - c.pivot);
  }
  if (!numerics::solve_padded(flat_r, flat_i, n, kAugmentedRhs, static_cast<int>(row_length)))
    throw ConvergenceError("smith_subsonic: singular collocation system");
  const auto g = [&](int j, int col) {
    const std::size_t at =
        static_cast<std::size_t>(j) * row_length + static_cast<std::size_t>(n + col);
    return cd(flat_r[at], flat_i[at]);
  };
  cd lift[2] = {0.0, 0.0}, moment[2] = {0.0, 0.0};
  for (int col = 0; col < 2; ++col) {
    for (int j = 0; j < n; ++j) {
      lift[col] += grid.w[j] * g(j, col);
      moment[col] += grid.w[j] * g(j, col) * (c.pivot - grid.t[j]);
    }
  }
  const double norm = kPi * q.k * q.k;
  sol.l_hh = -lift[0] / norm;
  sol.l_ha = -lift[1] / norm;
  sol.l_ah = moment[0] / norm;
  sol.l_aa = moment[1] / norm;
  sol.g_h.resize(n);
  sol.g_a.resize(n);
  for (int j = 0; j < n; ++j) {
    sol.g_h[j] = g(j, 0);
    sol.g_a[j] = g(j, 1);
  }
  return sol;
}

AeroCoefficients SmithCascade::evaluate_unflagged(const AeroCase& c, std::vector<cd>* g_h,
                                                  std::vector<cd>* g_a,
                                                  const Grid** used_grid) const {
  AeroCoefficients out;
  Solution previous;
  // The interpolants cover the smallest |x_i - t_j| of the grids used so far;
  // they are rebuilt (rarely) when a finer grid needs a smaller one.
  const double eps = 0.1 * options_.tolerance;
  std::optional<Kernels> kernels;
  double covered = 2.0;
  // Grids well below the one that will converge are skipped. The loads
  // converge like rho^(-2n) (collocation error squared in the integrals),
  // rho the Bernstein parameter of the neighbours' images seen from the
  // chord; the ladder starts at about the n whose error is the tolerance,
  // so that its step to the next grid is the first test that can pass.
  std::size_t start = 0;
  {
    const double d = 2.0 * c.gap_chord;
    const double beta = std::sqrt(1.0 - c.mach * c.mach);
    const double rho =
        image_bernstein(d * std::sin(c.stagger_rad), beta * d * std::cos(c.stagger_rad), 0.0);
    // Observed on the paper's strips: the grid that converges is 4-6 points
    // above this estimate, so the first test comes at about that grid.
    const double enough = std::log(1.0 / options_.tolerance) / (2.0 * std::log(rho)) + 2.0;
    while (start + 2 < grids_.size() && grids_[start + 1].n <= enough) ++start;
  }
  for (std::size_t index = start; index < grids_.size(); ++index) {
    const Grid& grid = grids_[index];
    double lo = closest_node_difference_[index];
    if (!kernels || lo < covered) {
      if (grid.n <= 32) lo = covered_by_small_grids_;
      covered = lo;
      kernels.emplace(c, 0.5 * lo, eps, options_.max_modes);
    }
    Solution sol = solve(c, grid, *kernels);
    const bool first = index == start;
    if (!first) {
      const double diff =
          std::max({std::abs(sol.l_hh - previous.l_hh), std::abs(sol.l_ha - previous.l_ha),
                    std::abs(sol.l_ah - previous.l_ah), std::abs(sol.l_aa - previous.l_aa)});
      const double scale = std::max(
          {std::abs(sol.l_hh), std::abs(sol.l_ha), std::abs(sol.l_ah), std::abs(sol.l_aa)});
      // The kernel sums and interpolants are accurate to 0.1 tol per entry;
      // their effect on the coefficients (empirically below 0.1 tol * scale,
      // see the convergence test) is covered by the kernel_share added here.
      const double kernel_share = 0.25 * options_.tolerance * scale;
      // The difference to the previous grid bounds the previous grid's error
      // and overstates this one's. (Extrapolating the ratio of successive
      // differences is not safe here: near M = 1 the error has a fast and a
      // slow component, and the ratio can drop 100x before it settles.)
      const double estimate = diff;
      if (estimate + kernel_share <= options_.tolerance * scale) {
        out.l_hh = sol.l_hh;
        out.l_ha = sol.l_ha;
        out.l_ah = sol.l_ah;
        out.l_aa = sol.l_aa;
        out.error_estimate = estimate + kernel_share;
        if (g_h) *g_h = sol.g_h;
        if (g_a) *g_a = sol.g_a;
        if (used_grid) *used_grid = &grid;
        return out;
      }
    }
    previous = std::move(sol);
  }
  std::ostringstream message;
  message << "smith_subsonic: tolerance " << options_.tolerance << " not reached with "
          << grids_.back().n << " chordwise points (raise max_points or tolerance)";
  throw ConvergenceError(message.str());
}

AeroCoefficients SmithCascade::evaluate_at_level(const AeroCase& c, int points) const {
  const std::string problem = check(c);
  if (!problem.empty()) throw DomainError(problem);
  for (std::size_t index = 0; index < grids_.size(); ++index) {
    if (grids_[index].n != points) continue;
    double lo = closest_node_difference_[index];
    if (grids_[index].n <= 32) lo = covered_by_small_grids_;
    const Kernels kernels(c, 0.5 * lo, 0.1 * options_.tolerance, options_.max_modes);
    const Solution sol = solve(c, grids_[index], kernels);
    AeroCoefficients out;
    out.l_hh = sol.l_hh;
    out.l_ha = sol.l_ha;
    out.l_ah = sol.l_ah;
    out.l_aa = sol.l_aa;
    out.error_estimate = 0.0;
    return out;
  }
  throw DomainError("smith_subsonic: " + std::to_string(points) +
                    " chordwise points is not a level of the ladder up to max_points");
}

}  // namespace astromic::smith
