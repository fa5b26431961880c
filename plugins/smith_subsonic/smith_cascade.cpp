// The public API of smith_subsonic (smith_cascade.hpp): the domain, the
// acoustic resonances, evaluate with its resonance handling, and the
// pressure jump. The theory is in the other files (smith_internal.hpp).
#include "smith_cascade.hpp"

#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <numerics/chebyshev.hpp>
#include <numerics/lanes.hpp>
#include <sstream>

#include "smith_internal.hpp"

namespace astromic::smith {

using internal::CaseData;
using internal::cd;
using internal::kPi;
using internal::kTailOrder;
using internal::kTwoPi;
using internal::make_case_data;
using internal::ModeTable;

const char* SmithCascade::instruction_set() { return numerics::simd_name(); }

SmithCascade::TailExpansion SmithCascade::tail_expansion(const AeroCase& c, int rho) {
  const CaseData q = make_case_data(c, 1e-7);
  TailExpansion out;
  const int side = rho > 0 ? 0 : 1;
  for (int n = 0; n < kTailOrder + 2; ++n) out.pole[n] = q.tail_p[side][n];
  for (int n = 0; n <= kTailOrder; ++n) out.residue[n] = q.tail_r[side][n];
  return out;
}

std::complex<double> SmithCascade::kernel(const AeroCase& c, double delta, double eps) {
  const CaseData q = make_case_data(c, eps);
  ModeTable modes(q);
  const cd kr = internal::kernel_smooth(q, modes, delta, eps, 10000000);
  return kr + internal::singular_kernel(q, delta);
}

std::string SmithCascade::check(const AeroCase& c) {
  const auto fin = [](double v) { return std::isfinite(v); };
  // Numbers as an ostream writes them by default (six significant digits).
  std::ostringstream m;
  if (!fin(c.mach) || c.mach < 0.0 || c.mach >= 1.0) {
    m << "mach = " << c.mach << " outside [0, 1) of smith_subsonic";
  } else if (!fin(c.reduced_frequency) || c.reduced_frequency < kMinReducedFrequency) {
    m << "reduced_frequency = " << c.reduced_frequency
      << " outside [1e-4, inf) of smith_subsonic (eq. 8 coefficients scale as 1/k^2)";
  } else if (!fin(c.gap_chord) || c.gap_chord <= 0.0) {
    m << "gap_chord = " << c.gap_chord << " outside (0, inf) of smith_subsonic";
  } else if (!fin(c.stagger_rad) || std::abs(c.stagger_rad) >= 0.5 * kPi) {
    m << "stagger_rad = " << c.stagger_rad << " outside (-pi/2, pi/2) of smith_subsonic";
  } else if (const double image_distance =
                 std::sqrt(1.0 - c.mach * c.mach) * 2.0 * c.gap_chord * std::cos(c.stagger_rad);
             image_distance < kMinImageDistance) {
    m << "gap_chord = " << c.gap_chord << ", stagger_rad = " << c.stagger_rad
      << " at mach = " << c.mach
      << ": the neighbour's image distance sqrt(1 - M^2) 2 (s/c) cos(stagger) = " << image_distance
      << " semichords is outside [0.075, inf) of smith_subsonic";
  } else if (const double wavenumber = upstream_wavenumber(c.mach, c.reduced_frequency);
             wavenumber > kMaxUpstreamWavenumber) {
    m << "reduced_frequency = " << c.reduced_frequency << " at mach = " << c.mach
      << ": the upstream acoustic wavenumber k M / (1 - M) = " << wavenumber
      << " per semichord is outside [0, 20] of smith_subsonic (at this mach: reduced_frequency <= "
      << kMaxUpstreamWavenumber * (1.0 - c.mach) / c.mach << ")";
  } else if (!fin(c.ibpa_rad)) {
    m << "ibpa_rad = " << c.ibpa_rad << " is not finite";
  } else if (!fin(c.pivot)) {
    m << "pivot = " << c.pivot << " is not finite";
  }
  return m.str();
}

std::vector<double> SmithCascade::resonant_ibpa_rad(const AeroCase& c) {
  std::vector<double> out;
  if (c.mach <= 0.0) return out;
  const CaseData q = make_case_data(c, 1e-7);
  for (double s : {q.cut_on_lo, q.cut_on_hi}) {
    double r = std::fmod(s + kPi, kTwoPi);
    if (r < 0.0) r += kTwoPi;
    out.push_back(r - kPi);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double SmithCascade::resonance_margin_rad(const AeroCase& c) {
  double margin = 1e300;
  for (double r : resonant_ibpa_rad(c)) {
    double dist = std::fmod(std::abs(c.ibpa_rad - r), kTwoPi);
    dist = std::min(dist, kTwoPi - dist);
    margin = std::min(margin, dist);
  }
  return margin;
}

AeroCoefficients SmithCascade::evaluate(const AeroCase& c) const {
  const std::string problem = check(c);
  if (!problem.empty()) throw DomainError(problem);
  const double margin = resonance_margin_rad(c);
  constexpr double kExact = 1e-9;
  constexpr double kOffset = 1e-8;
  if (margin < kExact) {
    // At the resonance the mode residue is infinite; the loads have a
    // finite limit with a square-root branch point. Average both sides.
    double nearest = 0.0;
    for (double r : resonant_ibpa_rad(c)) {
      double dist = std::fmod(std::abs(c.ibpa_rad - r), kTwoPi);
      if (std::min(dist, kTwoPi - dist) <= margin + 1e-15) nearest = r;
    }
    AeroCase lo = c, hi = c;
    lo.ibpa_rad = nearest - kOffset;
    hi.ibpa_rad = nearest + kOffset;
    const AeroCoefficients a = evaluate_unflagged(lo, nullptr, nullptr, nullptr);
    const AeroCoefficients b = evaluate_unflagged(hi, nullptr, nullptr, nullptr);
    AeroCoefficients out;
    out.l_hh = 0.5 * (a.l_hh + b.l_hh);
    out.l_ha = 0.5 * (a.l_ha + b.l_ha);
    out.l_ah = 0.5 * (a.l_ah + b.l_ah);
    out.l_aa = 0.5 * (a.l_aa + b.l_aa);
    out.error_estimate = std::max({std::abs(a.l_hh - b.l_hh), std::abs(a.l_ha - b.l_ha),
                                   std::abs(a.l_ah - b.l_ah), std::abs(a.l_aa - b.l_aa)}) +
                         std::max(a.error_estimate, b.error_estimate);
    out.status = AeroStatus::resonant;
    out.resonance_margin = margin;
    std::ostringstream message;
    message << "smith_subsonic: ibpa " << c.ibpa_rad
            << " rad is an acoustic resonance; values are the mean of sigma_r +/- 1e-8 rad";
    out.message = message.str();
    return out;
  }
  AeroCoefficients out = evaluate_unflagged(c, nullptr, nullptr, nullptr);
  out.resonance_margin = margin;
  if (margin < options_.near_resonance_rad) {
    out.status = AeroStatus::near_resonance;
    std::ostringstream message;
    message << "smith_subsonic: ibpa within " << margin
            << " rad of an acoustic resonance (threshold " << options_.near_resonance_rad << ")";
    out.message = message.str();
  }
  return out;
}

PressureJump SmithCascade::pressure_jump(const AeroCase& c, int points) const {
  const std::string problem = check(c);
  if (!problem.empty()) throw DomainError(problem);
  if (points < 1) throw DomainError("smith_subsonic: pressure_jump needs points >= 1");
  std::vector<cd> g_h, g_a;
  const Grid* grid = nullptr;
  AeroCase shifted = c;
  if (resonance_margin_rad(c) < 1e-9) shifted.ibpa_rad += 1e-8;
  evaluate_unflagged(shifted, &g_h, &g_a, &grid);
  const int n = grid->n;
  std::vector<cd> coef_h(n, 0.0), coef_a(n, 0.0);
  for (int m = 0; m < n; ++m) {
    for (int j = 0; j < n; ++j) {
      coef_h[m] += grid->basis[m * n + j] * g_h[j];
      coef_a[m] += grid->basis[m * n + j] * g_a[j];
    }
  }
  PressureJump out;
  for (int p = 0; p < points; ++p) {
    const double x = -1.0 + 2.0 * (p + 0.5) / points;
    cd gh = 0.0, ga = 0.0;
    for (int m = 0; m < n; ++m) {
      const double wm = numerics::chebyshev_w(m, x);
      gh += coef_h[m] * wm;
      ga += coef_a[m] * wm;
    }
    const double weight = std::sqrt((1.0 - x) / (1.0 + x));
    out.x_over_b.push_back(x);
    out.per_plunge.push_back(weight * gh);
    out.per_pitch.push_back(weight * ga);
  }
  return out;
}

}  // namespace astromic::smith
