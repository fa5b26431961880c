// Public interface of the supersonic cascade (supersonic_cascade.hpp): the
// domain, the acoustic resonances in closed form, and the ladder of
// discretisations that gives converged coefficients with an error estimate.
// The method (half-plane integral equations, docs/theory/adamczyk-goldstein.md)
// is in collocation.cpp, far_contour.cpp and special_functions.cpp.
#include "supersonic_cascade.hpp"

#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "cascade_internal.hpp"

namespace astromic::supersonic {
namespace {

using detail::kPi;

double max_abs_diff(const AeroCoefficients& x, const AeroCoefficients& y) {
  return std::max({std::abs(x.l_hh - y.l_hh), std::abs(x.l_ha - y.l_ha), std::abs(x.l_ah - y.l_ah),
                   std::abs(x.l_aa - y.l_aa)});
}
double max_abs(const AeroCoefficients& x) {
  return std::max({std::abs(x.l_hh), std::abs(x.l_ha), std::abs(x.l_ah), std::abs(x.l_aa)});
}

double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace

SupersonicCascade::SupersonicCascade(Options options) : options_(options) {
  if (!(options_.tolerance >= 1e-12 && options_.tolerance <= 1e-2))
    throw ParameterError("tolerance", "tolerance must lie in [1e-12, 1e-2]");
}

std::string SupersonicCascade::check(const AeroCase& c) {
  std::ostringstream os;
  const double axial = c.mach * std::cos(c.stagger_rad);
  if (!(c.mach > 1.0 && c.mach <= 5.0))
    os << "mach = " << c.mach << " outside (1, 5] of adamczyk_goldstein";
  else if (!(std::abs(c.stagger_rad) < 0.5 * kPi))
    os << "stagger_rad = " << c.stagger_rad << " outside (-pi/2, pi/2) of adamczyk_goldstein";
  else if (!(axial <= kMaxAxialMach))
    os << "axial mach = mach cos(stagger) = " << axial << " outside (0, " << kMaxAxialMach
       << "] of adamczyk_goldstein (at 1 the leading-edge locus turns supersonic; near it the "
          "cost of a case grows without bound)";
  else if (!(c.reduced_frequency >= 1e-3 && c.reduced_frequency <= 10.0))
    os << "reduced_frequency = " << c.reduced_frequency
       << " outside [0.001, 10] of adamczyk_goldstein";
  else if (!(c.gap_chord >= 0.05 && c.gap_chord <= 200.0))
    os << "gap_chord = " << c.gap_chord << " outside [0.05, 200] of adamczyk_goldstein";
  else if (!std::isfinite(c.ibpa_rad) || !std::isfinite(c.pivot))
    os << "ibpa_rad and pivot must be finite in adamczyk_goldstein";
  return os.str();
}

CascadeGeometry SupersonicCascade::geometry(const AeroCase& c) {
  CascadeGeometry g;
  g.mach = c.mach;
  g.beta = std::sqrt(c.mach * c.mach - 1.0);
  g.k = c.reduced_frequency;
  g.nu = g.k * c.mach * c.mach / (g.beta * g.beta);
  g.lambda = g.k * c.mach / (g.beta * g.beta);
  const double s = 2.0 * c.gap_chord;
  // Mirror symmetry y -> -y maps (stagger, sigma) to (-stagger, -sigma)
  // with identical coefficients, so work with stagger >= 0.
  const double sign = c.stagger_rad < 0.0 ? -1.0 : 1.0;
  g.e = s * std::sin(sign * c.stagger_rad);
  g.d = s * std::cos(c.stagger_rad);
  g.sigma = wrap_pi(sign * c.ibpa_rad);
  g.pivot_x = 1.0 + c.pivot;
  g.delta_minus = g.e - g.beta * g.d;
  g.delta_plus = g.e + g.beta * g.d;
  return g;
}

std::vector<double> SupersonicCascade::resonant_ibpa_rad(const AeroCase& c) {
  if (c.reduced_frequency == 0.0) return {};
  const double m = c.mach, xi = c.stagger_rad;
  const double ks = 2.0 * c.reduced_frequency * c.gap_chord;
  const double root = std::sqrt(std::max(0.0, 1.0 - m * m * std::cos(xi) * std::cos(xi)));
  return {wrap_pi(ks * m * (m * std::sin(xi) + root) / (1.0 - m * m)),
          wrap_pi(ks * m * (m * std::sin(xi) - root) / (1.0 - m * m))};
}

double SupersonicCascade::resonance_margin(const AeroCase& c) {
  double margin = 1e300;
  for (double r : resonant_ibpa_rad(c))
    margin = std::min(margin, std::abs(wrap_pi(c.ibpa_rad - r)));
  return margin;
}

AeroCoefficients SupersonicCascade::evaluate_at(const AeroCase& c, const Resolution& r) {
  const std::string msg = check(c);
  if (!msg.empty()) throw DomainError(msg);
  const CascadeGeometry g = geometry(c);
  return detail::coefficients_at(g, r, false);
}

AeroCoefficients SupersonicCascade::isolated_plate(const AeroCase& c) {
  const std::string msg = check(c);
  if (!msg.empty()) throw DomainError(msg);
  const CascadeGeometry g = geometry(c);
  Resolution r;
  r.nodes_per_panel = 16;
  r.max_panel_length = 0.5;
  return detail::coefficients_at(g, r, true);
}

AeroCoefficients SupersonicCascade::evaluate(const AeroCase& c) const {
  const std::string msg = check(c);
  if (!msg.empty()) throw DomainError(msg);
  const double margin = resonance_margin(c);
  // A ladder of discretisations (blade mesh and contour refined together);
  // the last one is returned and its difference from the one before is the
  // error estimate (both converge spectrally, so the difference bounds the
  // coarser one's error and overstates the finer one's).
  struct Rung {
    int nodes;
    double panel;
    int contour;
  };
  // The last two rungs are reached rarely (tight tolerances, near resonance);
  // they cost about 2x and 6x the fourth.
  static constexpr Rung kLadder[] = {{6, 0.7, 8},    {7, 0.7, 9},    {9, 0.5, 12},
                                     {11, 0.35, 16}, {13, 0.25, 20}, {16, 0.18, 24}};
  const double tol = options_.tolerance;
  // At an exact resonance (margin below kResonantMargin) the collocation
  // system can be singular or its solution non-finite: that is reported as
  // the domain limit it is, never as NaN loads. Anywhere else non-finite
  // values are a convergence failure.
  auto at = [&](const Rung& rung) {
    Resolution r;
    r.nodes_per_panel = rung.nodes;
    r.max_panel_length = rung.panel;
    r.contour_nodes = rung.contour;
    auto resonant = [&] {
      std::ostringstream os;
      os << "adamczyk_goldstein: interblade phase " << c.ibpa_rad << " rad lies " << margin
         << " rad from an acoustic resonance (below " << kResonantMargin
         << "): the loads of the infinite cascade are unbounded there; use a phase at least "
         << kResonantMargin << " rad away";
      return DomainError(os.str());
    };
    AeroCoefficients out;
    try {
      out = evaluate_at(c, r);
    } catch (const ConvergenceError&) {
      if (margin < kResonantMargin) throw resonant();
      throw;
    }
    if (!std::isfinite(max_abs(out))) {
      if (margin < kResonantMargin) throw resonant();
      throw ConvergenceError("adamczyk_goldstein: non-finite loads");
    }
    return out;
  };
  // The first rung on the second one's contour (the far parts, and a
  // phase's far-kernel samples, are then computed once for both), where the
  // contour's error is far below the tolerance: its allowance is added to
  // the estimate instead of a contour difference.
  const bool share_contour =
      !options_.screening && tol >= kSharedContourTolerance && margin >= kNearResonanceMargin;
  Rung first = kLadder[0];
  if (share_contour) first.contour = kLadder[1].contour;
  AeroCoefficients prev = at(first);
  AeroCoefficients cur = prev;
  double err = 1e300;
  bool converged = false;
  if (options_.screening) {
    err = std::numeric_limits<double>::infinity();
    converged = true;
  }
  for (std::size_t i = 1; i < std::size(kLadder) && !converged; ++i) {
    cur = at(kLadder[i]);
    err = max_abs_diff(cur, prev);
    if (i == 1 && share_contour) err += kContourAllowance * std::max(1.0, max_abs(cur));
    converged = err <= tol * std::max(1.0, max_abs(cur));
    prev = cur;
  }
  cur.error_estimate = err;
  cur.resonance_margin = margin;
  std::ostringstream os;
  if (margin < kResonantMargin) {
    cur.status = AeroStatus::resonant;
    os << "adamczyk_goldstein: interblade phase " << margin
       << " rad from an acoustic resonance; the loads of the infinite cascade are unbounded "
          "there (see error_estimate)";
  } else if (margin < kNearResonanceMargin || !converged) {
    if (!converged && margin >= kNearResonanceMargin)
      throw ConvergenceError("adamczyk_goldstein: tolerance " + std::to_string(tol) +
                             " not reached at the finest discretisation (estimate " +
                             std::to_string(err) + ")");
    cur.status = AeroStatus::near_resonance;
    os << "adamczyk_goldstein: interblade phase " << margin << " rad from an acoustic resonance"
       << (converged ? "" : "; tolerance not reached");
  }
  cur.message = os.str();
  return cur;
}

PressureJump SupersonicCascade::pressure_jump(const AeroCase& c, int points) const {
  (void)c;
  (void)points;
  throw DomainError("adamczyk_goldstein: pressure_jump not provided");
}

}  // namespace astromic::supersonic
