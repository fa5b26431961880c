// The closed-form breakpoints of a stability map line (transonic-rule
// limits, acoustic resonances) and the single-mode solve that places a
// resonance at its own mode's frequency (docs/theory/flutter-boundary.md).
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <numbers>
#include <sstream>

#include "analyses/stability_map_internal.hpp"
#include "model/frequency_iteration.hpp"
#include "model/strip_flow.hpp"

namespace astromic::analyses::map_detail {

OperatingPoint point_at(const model::Study& study, const LineSpec& spec, double x) {
  OperatingPoint op = study.operating_point.value_or(OperatingPoint{});
  op.rotor_speed_rad_s = spec.over_speed ? x : spec.fixed;
  op.axial_mach = spec.over_speed ? spec.fixed : x;
  return op;
}

double tolerance_at(const LineSpec& spec, double x) {
  return spec.tolerance * std::max(std::abs(x), 1e-3 * std::abs(spec.hi - spec.lo) + 1e-12);
}

namespace {

// The chordwise Mach numbers at which the transonic rule (or any rule whose
// limits [aero] states as *_limit) changes the model or its argument: there
// mu_bar jumps (M = 1) or has a kink.
std::vector<double> transonic_limits(const model::Study& study) {
  std::vector<double> out = {1.0};
  for (const auto& [key, value] : study.aero_settings.values()) {
    if (key.size() < 6 || key.compare(key.size() - 6, 6, "_limit") != 0) continue;
    if (const double* v = std::get_if<double>(&value)) out.push_back(*v);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Roots of f on [lo, hi], bracketed by a scan of `scan` intervals and
// polished by TOMS 748 to rounding level (f is cheap: strip flow or
// resonance distance only).
template <class F>
std::vector<double> roots_on(F&& f, double lo, double hi, int scan) {
  std::vector<double> out;
  double x0 = lo, f0 = f(lo);
  for (int i = 1; i <= scan; ++i) {
    const double x1 = lo + (hi - lo) * i / scan, f1 = f(x1);
    if (f0 == 0.0) {
      out.push_back(x0);
    } else if ((f0 < 0.0) != (f1 < 0.0) && f1 != 0.0) {
      std::uintmax_t iterations = 100;
      const auto [a, b] = boost::math::tools::toms748_solve(
          f, x0, x1, f0, f1, boost::math::tools::eps_tolerance<double>(50), iterations);
      out.push_back(0.5 * (a + b));
    }
    x0 = x1;
    f0 = f1;
  }
  return out;
}

}  // namespace

// The frequencies (rad/s) of the in-vacuo modes of interest (families and
// frequency window) of each distinct blade, at one operating point.
std::vector<double> frequencies_of_interest(const model::Study& study, const OperatingPoint& op,
                                            const CascadeModesSettings& settings) {
  const double omega0 = settings.reference_frequency_rad_s ? *settings.reference_frequency_rad_s
                                                           : first_torsion_frequency(study, op);
  const model::AssembledCascade cascade = model::assemble_cascade(study, op);
  std::vector<double> out;
  for (const BladeMatrices& blade : cascade.blades) {
    const InVacuoModes modes = in_vacuo_modes(blade);
    for (Eigen::Index i = 0; i < modes.omega_rad_s.size(); ++i) {
      const std::string family = to_string(dominant_family(modes.family_fraction[i]));
      const auto& fam = settings.selection.families;
      if (std::find(fam.begin(), fam.end(), family) == fam.end()) continue;
      const double ratio = modes.omega_rad_s[i] / omega0;
      // A little beyond the window: the aerodynamics move the frequency.
      if (ratio < 0.95 * settings.selection.min_frequency_ratio ||
          ratio > 1.05 * settings.selection.max_frequency_ratio)
        continue;
      const double w = modes.omega_rad_s[i];
      if (std::none_of(out.begin(), out.end(),
                       [&](double o) { return std::abs(o - w) < 1e-9 * w; }))
        out.push_back(w);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Breakpoint> transonic_breakpoints(const model::Study& study, const LineSpec& spec,
                                              const BladeMatrices& blade) {
  std::vector<Breakpoint> out;
  const std::vector<double> limits = transonic_limits(study);
  for (std::size_t j = 0; j < blade.strips.size(); ++j) {
    const StripStation& strip = blade.strips[j];
    if (strip.fixed_flow) continue;
    for (double limit : limits) {
      auto excess = [&](double x) {
        return model::strip_flow(strip, point_at(study, spec, x)).chordwise_mach - limit;
      };
      for (double x : roots_on(excess, spec.lo, spec.hi, 32)) {
        Breakpoint b;
        b.kind = Breakpoint::Kind::transonic;
        b.x = x;
        b.strip = static_cast<int>(j);
        b.span_fraction = strip.span_fraction;
        b.mach_limit = limit;
        out.push_back(b);
      }
    }
  }
  return out;
}

namespace {

// Golden-section minimum of a unimodal f on [a, b].
template <class F>
std::pair<double, double> minimum_on(F&& f, double a, double b, double x_tol) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a), fc = f(c), fd = f(d);
  while (b - a > x_tol) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  return fc < fd ? std::pair{c, fc} : std::pair{d, fd};
}

}  // namespace

// Resonances: a strip's acoustic resonance meets phase r at the frequency of
// a mode of interest where the plugin's resonance margin (a distance in
// phase, closed form) reaches zero. The margin is unsigned, so its zeros
// are the minima of a sampled margin, polished by golden section. The mode
// frequency along the line is the in-vacuo one times `frequency_ratio`
// (aeroelastic over in-vacuo, measured by map_line), interpolated between
// 17 structural solves.
std::vector<Breakpoint> resonance_breakpoints(const model::Study& study, const LineSpec& spec,
                                              const CascadeModesSettings& settings,
                                              double frequency_ratio, double window_lo,
                                              double window_hi, int only_phase,
                                              double only_frequency) {
  std::vector<Breakpoint> out;
  if (!study.aero) return out;
  constexpr int kFrequencyNodes = 17;
  std::vector<double> node_x;
  std::vector<std::vector<double>> node_w;
  for (int i = 0; i < kFrequencyNodes; ++i) {
    const double x = spec.lo + (spec.hi - spec.lo) * i / (kFrequencyNodes - 1);
    node_x.push_back(x);
    node_w.push_back(frequencies_of_interest(study, point_at(study, spec, x), settings));
    if (!spec.over_speed) break;  // in-vacuo frequencies do not depend on the axial Mach
  }
  const std::size_t curves = node_w.front().size();
  for (const auto& w : node_w)
    if (w.size() != curves) return out;  // a mode left the window: no consistent curves
  auto frequency = [&](std::size_t curve, double x) {
    if (node_x.size() == 1) return frequency_ratio * node_w[0][curve];
    const double t = (x - spec.lo) / (spec.hi - spec.lo) * (kFrequencyNodes - 1);
    const int i = std::clamp(static_cast<int>(std::floor(t)), 0, kFrequencyNodes - 2);
    const double f = t - i;
    return frequency_ratio * ((1.0 - f) * node_w[i][curve] + f * node_w[i + 1][curve]);
  };
  const OperatingPoint mid = point_at(study, spec, 0.5 * (spec.lo + spec.hi));
  const model::AssembledCascade cascade = model::assemble_cascade(study, mid);
  const int blades = static_cast<int>(cascade.blades.size());
  const BladeMatrices& blade = cascade.blades.front();
  const std::size_t strips = blade.strips.size();
  constexpr int kScan = 240;
  const double lo = std::max(spec.lo, window_lo), hi = std::min(spec.hi, window_hi);
  if (!(hi > lo)) return out;
  for (std::size_t curve = 0; curve < curves; ++curve) {
    for (int r = 0; r < blades; ++r) {
      if (only_phase >= 0 && r != only_phase) continue;
      const std::vector<int> phases = {r};
      auto margins = [&](double x, double w) {
        std::vector<double> by_strip;
        study.aero->resonance_margin_along(blade, point_at(study, spec, x), blades, phases, w, w,
                                           &by_strip);
        return by_strip;
      };
      auto w_at = [&](double x) {
        return only_frequency > 0 ? only_frequency : frequency(curve, x);
      };
      std::vector<double> xs(kScan + 1);
      std::vector<std::vector<double>> m(kScan + 1);
      for (int i = 0; i <= kScan; ++i) {
        xs[i] = lo + (hi - lo) * i / kScan;
        m[i] = margins(xs[i], w_at(xs[i]));
      }
      for (std::size_t j = 0; j < strips; ++j) {
        for (int i = 1; i < kScan; ++i) {
          if (!(m[i][j] <= m[i - 1][j] && m[i][j] < m[i + 1][j])) continue;
          if (m[i][j] > 0.3) continue;  // too far from zero for a crossing within one step
          const auto [x, value] =
              minimum_on([&](double xx) { return margins(xx, w_at(xx))[j]; }, xs[i - 1], xs[i + 1],
                         1e-6 * tolerance_at(spec, xs[i]));
          if (value > 1e-4) continue;
          Breakpoint b;
          b.kind = Breakpoint::Kind::resonance;
          b.x = x;
          b.strip = static_cast<int>(j);
          b.span_fraction = blade.strips[j].span_fraction;
          b.phase_index = r;
          b.ibpa_deg = 360.0 * r / blades;
          b.frequency_hz = w_at(x) / (2.0 * std::numbers::pi);
          out.push_back(b);
        }
      }
      if (only_frequency > 0) break;
    }
    if (only_frequency > 0) break;
  }
  return out;
}

// The frequency (rad/s) at x of the least stable mode of interest of phase
// r (with its partner r + N/2 under alternate mistuning), iterated to its
// own frequency without the fixed-point scan; 0 when there is none or it
// does not converge. Only that mode's phases are solved with aerodynamics:
// a fraction of a map sample's cost, and all a resonance's position needs.
double phase_mode_frequency(const model::Study& study, const LineSpec& spec, double x, int r,
                            const CascadeModesSettings& settings) {
  const OperatingPoint op = point_at(study, spec, x);
  const model::AssembledCascade cascade = model::assemble_cascade(study, op);
  const int blades = static_cast<int>(cascade.blades.size());
  const double omega0 = settings.reference_frequency_rad_s ? *settings.reference_frequency_rad_s
                                                           : first_torsion_frequency(study, op);
  std::vector<int> phases = {r};
  if (cascade.symmetry != MistuningSymmetry::tuned && blades % 2 == 0)
    phases.push_back((r + blades / 2) % blades);
  const bool general = cascade.symmetry == MistuningSymmetry::general;
  CascadeProblem problem;
  const std::vector<CascadeEigenpair> pairs =
      model::solve_cascade(study, cascade, op, omega0, omega0, &problem,
                           general ? nullptr : &phases, nullptr, model::Accuracy::screening);
  const CascadeEigenpair* best = nullptr;
  double best_mu = -1e300;
  for (const CascadeEigenpair& pair : pairs) {
    const EigenSummary s = summarize(pair, problem, cascade.blades);
    if (std::find(phases.begin(), phases.end(), s.ibpa_index) == phases.end()) continue;
    const auto& fam = settings.selection.families;
    if (std::find(fam.begin(), fam.end(), to_string(s.family)) == fam.end()) continue;
    if (s.nu_bar < settings.selection.min_frequency_ratio ||
        s.nu_bar > settings.selection.max_frequency_ratio)
      continue;
    if (s.mu_bar > best_mu) {
      best_mu = s.mu_bar;
      best = &pair;
    }
  }
  if (!best) return 0.0;
  model::IterationSettings iteration = settings.iteration;
  iteration.scan_fixed_points = false;
  const auto done = model::iterate_frequencies(study, cascade, op, omega0, {*best}, iteration);
  if (!done.front().converged) return 0.0;
  return model::mode_frequency_rad_s(done.front().pair, omega0);
}

const MapSample& sample_once(std::map<double, MapSample>& samples, int& evaluations,
                             const LineSpec& spec, double x,
                             const std::function<MapSample(double)>& evaluate) {
  if (auto it = samples.find(x); it != samples.end()) return it->second;
  if (evaluations >= spec.max_evaluations) {
    std::ostringstream os;
    os << "stability map at " << spec.fixed << ": the sign of mu_bar is not settled after "
       << spec.max_evaluations
       << " solves (max_evaluations); raise it, or the tolerance, or the mu floor";
    throw ConvergenceError(os.str());
  }
  ++evaluations;
  return samples.emplace(x, evaluate(x)).first->second;
}

}  // namespace astromic::analyses::map_detail

namespace astromic::analyses {

using namespace map_detail;

std::vector<Breakpoint> line_breakpoints(const model::Study& study, const LineSpec& spec,
                                         const CascadeModesSettings& settings) {
  const OperatingPoint mid = point_at(study, spec, 0.5 * (spec.lo + spec.hi));
  const BladeMatrices blade = study.structure->assemble(mid, BladeModification{});
  std::vector<Breakpoint> out = transonic_breakpoints(study, spec, blade);
  const auto res = resonance_breakpoints(study, spec, settings, 1.0, spec.lo, spec.hi, -1, 0.0);
  out.insert(out.end(), res.begin(), res.end());
  std::stable_sort(out.begin(), out.end(),
                   [](const Breakpoint& a, const Breakpoint& b) { return a.x < b.x; });
  return out;
}

}  // namespace astromic::analyses
