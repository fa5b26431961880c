#include "model/frequency_iteration.hpp"

#include <algorithm>
#include <atomic>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "eigen/mode_tracking.hpp"
#include "eigen/quadratic_form.hpp"
#include "model/parallel.hpp"

namespace astromic::model {

std::vector<CascadeEigenpair> solve_cascade(const Study& study, const AssembledCascade& cascade,
                                            const OperatingPoint& op, double omega0_rad_s,
                                            double omega_aero_rad_s, CascadeProblem* problem_out,
                                            const std::vector<int>* phases,
                                            std::vector<StripAeroReport>* report, Accuracy accuracy,
                                            const std::vector<double>* strip_omega_rad_s) {
  CascadeProblem problem = make_problem(study, cascade, op, omega0_rad_s, omega_aero_rad_s, report,
                                        phases, accuracy, strip_omega_rad_s);
  std::vector<CascadeEigenpair> pairs = solve_checked(study, problem);
  if (problem_out) *problem_out = std::move(problem);
  return pairs;
}

double mode_frequency_rad_s(const CascadeEigenpair& pair, double omega0_rad_s) {
  std::complex<double> root = std::sqrt(pair.gamma);
  if (root.real() < 0) root = -root;
  return root.real() * omega0_rad_s;
}

std::optional<std::vector<int>> phases_needed(const CascadeEigenpair& pair,
                                              MistuningSymmetry symmetry, int blades,
                                              Eigen::Index dofs) {
  if (symmetry == MistuningSymmetry::general) return std::nullopt;
  int best = 0;
  double energy = -1;
  for (int r = 0; r < blades; ++r) {
    const double e = pair.wave_coordinates.segment(r * dofs, dofs).squaredNorm();
    if (e > energy) {
      energy = e;
      best = r;
    }
  }
  if (symmetry == MistuningSymmetry::tuned) return std::vector<int>{best};
  if (blades % 2 != 0) return std::nullopt;
  const int partner = (best + blades / 2) % blades;
  return std::vector<int>{std::min(best, partner), std::max(best, partner)};
}

namespace {

// Frequency of the mode's shape on the structure alone: sqrt of the
// Rayleigh quotient sum_s Re(q_s^H K_s q_s) / sum_s q_s^H M_s q_s.
double structural_frequency(const CascadeEigenpair& pair, const AssembledCascade& cascade) {
  const Eigen::Index n = cascade.blades.front().mass.rows();
  double k = 0.0, m = 0.0;
  for (std::size_t s = 0; s < cascade.blades.size(); ++s) {
    const auto q = pair.blade_coordinates.segment(static_cast<Eigen::Index>(s) * n, n);
    k += q.dot(cascade.blades[s].stiffness * q).real();
    m += eigen::real_quadratic_form(q, cascade.blades[s].mass);
  }
  return m > 0.0 && k > 0.0 ? std::sqrt(k / m) : 0.0;
}

// One mode followed along the aero frequency: at each frequency the
// eigenpair with the largest MAC against a reference shape.
struct ModeAlongFrequency {
  const Study& study;
  const AssembledCascade& cascade;
  const OperatingPoint& op;
  double omega0;
  const std::vector<int>* phases;
  Accuracy accuracy;
  int solves = 0;
  /// Non-empty: only these strips follow the frequency, the others stay at
  /// frozen_omega (a scan of what the strips near a resonance do).
  std::vector<char> live;
  double frozen_omega = 0.0;

  struct Sample {
    double omega = 0.0, residual = 0.0, mac = 0.0;
    CascadeEigenpair pair;
  };

  Sample at(double omega, const Eigen::VectorXcd& reference) {
    ++solves;
    std::vector<double> strip_omega;
    for (char l : live) strip_omega.push_back(l ? omega : frozen_omega);
    const auto pairs = solve_cascade(study, cascade, op, omega0, omega, nullptr, phases, nullptr,
                                     accuracy, live.empty() ? nullptr : &strip_omega);
    Sample s;
    s.omega = omega;
    s.mac = -1.0;
    for (const auto& p : pairs) {
      const double mac = eigen::modal_assurance(reference, p.blade_coordinates);
      if (mac > s.mac) {
        s.mac = mac;
        s.pair = p;
      }
    }
    s.residual = mode_frequency_rad_s(s.pair, omega0) - omega;
    return s;
  }
};

// Plain iteration from the start pair: secant steps on g(w) - w,
// substitution where a secant step loses the mode.
IteratedMode plain_iteration(ModeAlongFrequency& track, const CascadeEigenpair& start,
                             const IterationSettings& settings, const std::vector<char>& live) {
  IteratedMode mode;
  mode.pair = start;
  // Fixed point omega_a = g(omega_a), g = the mode's frequency with the aero
  // evaluated at omega_a. Substitution crawls when the aero coupling is
  // strong (low mass ratio); secant steps on g(w) - w converge in a few
  // solves. A secant step that loses the mode (low eigenvector correlation)
  // is undone and replaced by the substitution step.
  double omega_aero = mode_frequency_rad_s(start, track.omega0);
  double last_omega = 0.0, last_residual = 0.0, fallback = 0.0;
  bool have_last = false, secant_step = false;
  Eigen::VectorXcd previous = start.blade_coordinates;
  std::vector<double> strip_omega;
  for (int it = 1; it <= settings.max_iterations; ++it) {
    if (!live.empty()) {
      strip_omega.resize(live.size());
      for (std::size_t j = 0; j < live.size(); ++j)
        strip_omega[j] = live[j] ? omega_aero : track.omega0;
    }
    const auto pairs = solve_cascade(track.study, track.cascade, track.op, track.omega0, omega_aero,
                                     nullptr, track.phases, nullptr, settings.accuracy,
                                     live.empty() ? nullptr : &strip_omega);
    ++track.solves;
    double best_mac = -1.0;
    std::size_t best = 0;
    for (std::size_t j = 0; j < pairs.size(); ++j) {
      const double mac = eigen::modal_assurance(previous, pairs[j].blade_coordinates);
      if (mac > best_mac) {
        best_mac = mac;
        best = j;
      }
    }
    mode.iterations = it;
    if (secant_step && best_mac < 0.9) {
      omega_aero = fallback;
      secant_step = false;
      have_last = false;
      continue;
    }
    mode.pair = pairs[best];
    mode.correlation = best_mac;
    mode.omega_aero_rad_s = omega_aero;
    previous = mode.pair.blade_coordinates;
    const double omega_new = mode_frequency_rad_s(mode.pair, track.omega0);
    const double residual = omega_new - omega_aero;
    if (std::abs(residual) <= settings.tolerance * std::abs(omega_aero)) {
      mode.converged = true;
      return mode;
    }
    double next = omega_new;
    secant_step = false;
    if (have_last && residual != last_residual) {
      const double secant =
          omega_aero - residual * (omega_aero - last_omega) / (residual - last_residual);
      if (std::isfinite(secant) && secant > 0 && std::abs(secant - omega_new) < 0.5 * omega_aero) {
        next = secant;
        secant_step = true;
        fallback = omega_new;
      }
    }
    last_omega = omega_aero;
    last_residual = residual;
    have_last = true;
    omega_aero = next;
  }
  return mode;
}

std::string rad_s(double omega) {
  std::ostringstream os;
  os.precision(6);
  os << omega << " rad/s";
  return os.str();
}

// A resonance moves about in phase by at most 4 pi per unit relative
// frequency (AeroMatrixBuilder::resonance_margin_along): grid steps of
// 0.03 / (4 pi) near one (no resonance moves more than 0.03 rad between
// two), up to kCoarseStep (relative) far from all.
constexpr double kResonanceRate = 4.0 * std::numbers::pi;
constexpr double kFineStep = 0.03 / kResonanceRate;
constexpr double kCoarseStep = 0.005;

struct Scan {
  std::vector<ModeAlongFrequency::Sample> samples;  ///< ascending in omega
  std::vector<ModeAlongFrequency::Sample> roots;    ///< refined fixed points, ascending
  /// Per bracket (samples i, i+1) with a sign change: index into roots, or
  /// -1 where the residual jumps across zero (no fixed point).
  std::vector<std::pair<std::size_t, int>> brackets;
};

// Residual on a grid over [lo, hi] (dense near resonances, always through
// `through` and through `known`), followed from `known`: the sample at the
// plain iteration's last aero frequency, whose solve is the iteration's own
// last one (the same aero frequency at every strip), so it is reused, not
// repeated. Every sign change is refined with TOMS 748, unless one of its
// two samples is a fixed point to the tolerance already (mostly `known`
// itself, the converged plain iteration).
Scan scan_window(ModeAlongFrequency& track, const std::vector<int>& phase_list, double lo,
                 double hi, double through, const ModeAlongFrequency::Sample& known,
                 const IterationSettings& settings) {
  const BladeMatrices& blade = track.cascade.blades.front();
  const int blade_count = static_cast<int>(track.cascade.blades.size());
  std::vector<double> grid;
  for (double w = lo;;) {
    grid.push_back(w);
    if (w >= hi) break;
    std::vector<double> by_strip;
    double margin = track.study.aero->resonance_margin_along(blade, track.op, blade_count,
                                                             phase_list, w, w, &by_strip);
    if (!track.live.empty()) {
      margin = 1e300;
      for (std::size_t j = 0; j < by_strip.size(); ++j)
        if (track.live[j]) margin = std::min(margin, by_strip[j]);
    }
    const double step = std::clamp((margin - settings.resonance_reach_rad) / kResonanceRate,
                                   kFineStep, kCoarseStep);
    w = std::min(hi, w * (1.0 + step));
  }
  for (double w : {through, known.omega}) {
    const auto at = std::lower_bound(grid.begin(), grid.end(), w);
    if (w > lo && w < hi && *at != w) grid.insert(at, w);
  }
  Scan scan;
  scan.samples.resize(grid.size());
  std::size_t start = 0;
  for (std::size_t i = 1; i < grid.size(); ++i)
    if (std::abs(grid[i] - known.omega) < std::abs(grid[start] - known.omega)) start = i;
  scan.samples[start] =
      grid[start] == known.omega ? known : track.at(grid[start], known.pair.blade_coordinates);
  for (std::size_t i = start + 1; i < grid.size(); ++i)
    scan.samples[i] = track.at(grid[i], scan.samples[i - 1].pair.blade_coordinates);
  for (std::size_t i = start; i-- > 0;)
    scan.samples[i] = track.at(grid[i], scan.samples[i + 1].pair.blade_coordinates);

  for (std::size_t i = 0; i + 1 < scan.samples.size(); ++i) {
    const auto& a = scan.samples[i];
    const auto& b = scan.samples[i + 1];
    // A residual exactly zero at a sample belongs to the bracket it ends.
    if (a.residual == 0.0 && i > 0) continue;
    if (a.residual != 0.0 && b.residual != 0.0 && (a.residual < 0.0) == (b.residual < 0.0))
      continue;
    ModeAlongFrequency::Sample best = std::abs(a.residual) <= std::abs(b.residual) ? a : b;
    // A sample that is a fixed point to the tolerance already is the root of
    // this bracket (and of the one before it, when both change sign there).
    if (std::abs(best.residual) <= settings.tolerance * best.omega) {
      if (!scan.roots.empty() && scan.roots.back().omega == best.omega) {
        scan.brackets.emplace_back(i, static_cast<int>(scan.roots.size()) - 1);
        continue;
      }
    } else {
      auto residual = [&](double w) {
        const auto s = track.at(w, a.pair.blade_coordinates);
        if (std::abs(s.residual) < std::abs(best.residual)) best = s;
        return s.residual;
      };
      auto narrow = [&](double x, double y) {
        return std::abs(y - x) <= 0.25 * settings.tolerance * std::abs(y);
      };
      std::uintmax_t max_iter = 50;
      boost::math::tools::toms748_solve(residual, a.omega, b.omega, a.residual, b.residual, narrow,
                                        max_iter);
    }
    if (std::abs(best.residual) <= settings.tolerance * best.omega) {
      scan.brackets.emplace_back(i, static_cast<int>(scan.roots.size()));
      scan.roots.push_back(best);
    } else {
      scan.brackets.emplace_back(i, -1);
    }
  }
  return scan;
}

IteratedMode iterate_one(const Study& study, const AssembledCascade& cascade,
                         const OperatingPoint& op, double omega0, const CascadeEigenpair& start,
                         const IterationSettings& settings, const std::vector<char>& live) {
  const Eigen::Index dofs = cascade.blades.front().mass.rows();
  const int blades = static_cast<int>(cascade.blades.size());
  const auto phases = phases_needed(start, cascade.symmetry, blades, dofs);
  ModeAlongFrequency track{
      study, cascade, op, omega0, phases ? &*phases : nullptr, settings.accuracy, 0, {}, 0.0};
  IteratedMode mode = plain_iteration(track, start, settings, live);
  mode.structural_frequency_rad_s = structural_frequency(mode.pair, cascade);
  // A probe (live strips) is a partial model, and screened modes are
  // iterated again with the exact aerodynamics (from the screened
  // frequency), where the scan decides: no scan for either.
  if (!live.empty() || !settings.scan_fixed_points || settings.accuracy != Accuracy::exact ||
      !study.aero || !(mode.structural_frequency_rad_s > 0.0))
    return mode;

  std::vector<int> phase_list;
  if (phases) {
    phase_list = *phases;
  } else {
    for (int r = 0; r < blades; ++r) phase_list.push_back(r);
  }
  const double omega_s = mode.structural_frequency_rad_s;
  const double omega_plain = mode.omega_aero_rad_s;
  double lo = 0.0, hi = 0.0;
  const double wide_lo = omega_s * (1.0 - settings.scan_window_failed);
  const double wide_hi = omega_s * (1.0 + settings.scan_window_failed);
  if (mode.converged) {
    lo = std::min(omega_s, omega_plain) * (1.0 - settings.scan_widening);
    hi = std::max(omega_s, omega_plain) * (1.0 + settings.scan_widening);
    // Far from every acoustic resonance the aerodynamics are smooth in the
    // frequency and the fixed point is unique: no scan.
    std::vector<double> by_strip;
    if (study.aero->resonance_margin_along(cascade.blades.front(), op, blades, phase_list, lo, hi,
                                           &by_strip, settings.resonance_reach_rad) >=
        settings.resonance_reach_rad)
      return mode;
    // Only the strips near a resonance can change fast enough with the
    // frequency to make more fixed points; the others follow smoothly and
    // stay at the converged frequency during the scan (their coefficients
    // are in the cache). A fixed point other than the converged one is
    // then iterated again with every strip.
    for (double m : by_strip) track.live.push_back(m < settings.resonance_reach_rad ? 1 : 0);
    track.frozen_omega = omega_plain;
  } else {
    lo = std::min(wide_lo, omega_plain);
    hi = std::max(wide_hi, omega_plain);
  }
  // The plain iteration's last solve, at omega_plain at every strip: the
  // scan's first sample (frozen strips stay at omega_plain too).
  const ModeAlongFrequency::Sample known{omega_plain,
                                         mode_frequency_rad_s(mode.pair, omega0) - omega_plain,
                                         mode.correlation, mode.pair};

  // Continuation from omega_s: the first fixed point met walking from
  // omega_s in the direction the residual pushes the frequency (where a
  // transient that starts at the structural frequency settles); widened
  // once to the failed-iteration window when it runs out of the window.
  for (int pass = 0; pass < 2; ++pass) {
    const Scan scan = scan_window(track, phase_list, lo, hi, omega_s, known, settings);
    std::size_t is = 0;
    while (is + 1 < scan.samples.size() && scan.samples[is].omega < omega_s) ++is;
    const double r_s = scan.samples[is].residual;
    std::optional<std::pair<std::size_t, int>> met;
    if (r_s > 0.0) {
      for (const auto& b : scan.brackets)
        if (b.first >= is && (!met || b.first < met->first)) met = b;
    } else {
      for (const auto& b : scan.brackets)
        if (b.first + 1 <= is && (!met || b.first > met->first)) met = b;
    }
    mode.scanned = true;
    mode.scan_lo_rad_s = lo;
    mode.scan_hi_rad_s = hi;
    mode.fixed_points = static_cast<int>(scan.roots.size());
    mode.fixed_point_frequencies_rad_s.clear();
    for (const auto& root : scan.roots) mode.fixed_point_frequencies_rad_s.push_back(root.omega);
    if (met && met->second >= 0) {
      const auto& root = scan.roots[static_cast<std::size_t>(met->second)];
      const bool same = mode.converged && std::abs(root.omega - omega_plain) <=
                                              10.0 * settings.tolerance * omega_plain;
      if (!same) {
        std::ostringstream note;
        note << "continuation from the structural frequency " << rad_s(omega_s)
             << " reaches the fixed point at " << rad_s(root.omega);
        if (mode.converged) note << "; the plain iteration had converged to " << rad_s(omega_plain);
        mode.note = note.str();
        mode.pair = root.pair;
        mode.omega_aero_rad_s = root.omega;
        mode.correlation = root.mac;
        mode.converged = true;
        if (!track.live.empty()) {
          // The scan froze the strips far from resonances: iterate again
          // with all of them, from the root found.
          track.live.clear();
          const IteratedMode full = plain_iteration(track, root.pair, settings, {});
          mode.pair = full.pair;
          mode.omega_aero_rad_s = full.omega_aero_rad_s;
          mode.correlation = full.correlation;
          mode.converged = full.converged;
          if (!full.converged) mode.note += "; the iteration with every strip from there failed";
        }
      }
      mode.iterations = track.solves;
      return mode;
    }
    if (met) {
      mode.converged = false;
      mode.note = "the residual omega_mode(omega_a) - omega_a jumps across zero near " +
                  rad_s(scan.samples[met->first].omega) +
                  " (the first sign change from the structural frequency " + rad_s(omega_s) +
                  "): no fixed point there";
      mode.iterations = track.solves;
      return mode;
    }
    if (lo <= wide_lo && hi >= wide_hi) {
      std::ostringstream note;
      note << "no fixed point between the structural frequency " << rad_s(omega_s)
           << " and the end of the scanned window [" << rad_s(lo) << ", " << rad_s(hi)
           << "] in the direction the residual points (" << (r_s > 0.0 ? "up" : "down")
           << "; residual at omega_s " << rad_s(r_s) << ")";
      if (!scan.roots.empty()) note << "; fixed points on the other side only";
      mode.converged = false;
      mode.note = note.str();
      mode.iterations = track.solves;
      return mode;
    }
    lo = std::min(lo, wide_lo);
    hi = std::max(hi, wide_hi);
    track.live.clear();
  }
  mode.iterations = track.solves;
  return mode;
}

}  // namespace

std::vector<IteratedMode> iterate_frequencies(const Study& study, const AssembledCascade& cascade,
                                              const OperatingPoint& op, double omega0_rad_s,
                                              const std::vector<CascadeEigenpair>& start,
                                              const IterationSettings& settings,
                                              const std::vector<std::vector<char>>* live_strips) {
  if (live_strips && live_strips->size() != start.size())
    throw std::invalid_argument("iterate_frequencies: one strip mask per mode expected");
  static const std::vector<char> all_strips;
  std::vector<IteratedMode> out(start.size());
  std::atomic<std::size_t> done{0};
  parallel_for(start.size(), study.threads, [&](std::size_t i) {
    out[i] = iterate_one(study, cascade, op, omega0_rad_s, start[i], settings,
                         live_strips ? (*live_strips)[i] : all_strips);
    if (settings.mode_done) settings.mode_done(++done, start.size());
  });
  return out;
}

std::vector<double> fixed_point_residuals(const Study& study, const AssembledCascade& cascade,
                                          const OperatingPoint& op, double omega0_rad_s,
                                          const CascadeEigenpair& start,
                                          const std::vector<double>& omega_aero_rad_s,
                                          Accuracy accuracy) {
  const Eigen::Index dofs = cascade.blades.front().mass.rows();
  const auto phases =
      phases_needed(start, cascade.symmetry, static_cast<int>(cascade.blades.size()), dofs);
  ModeAlongFrequency track{study,    cascade, op, omega0_rad_s, phases ? &*phases : nullptr,
                           accuracy, 0,       {}, 0.0};
  std::vector<double> out;
  Eigen::VectorXcd reference = start.blade_coordinates;
  for (double w : omega_aero_rad_s) {
    const auto s = track.at(w, reference);
    reference = s.pair.blade_coordinates;
    out.push_back(s.residual);
  }
  return out;
}

}  // namespace astromic::model
