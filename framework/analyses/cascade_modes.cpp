#include "analyses/cascade_modes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "results/json.hpp"
#include "results/results_writer.hpp"

namespace astromic::analyses {

std::vector<ParameterSpec> mode_settings_parameters() {
  return {
      {"reference_frequency_rad_s",
       ParameterType::real,
       "rad/s",
       {},
       1e-6,
       1e7,
       {},
       "omega0 of gamma = (omega/omega0)^2 and first aero frequency; default: first torsion "
       "frequency in vacuo"},
      {"frequency_iteration",
       ParameterType::boolean,
       "",
       ParameterValue{true},
       {},
       {},
       {},
       "iterate each mode's aero frequency to its own frequency (paper steps 3-5)"},
      {"iteration_tolerance",
       ParameterType::real,
       "1",
       ParameterValue{1e-6},
       1e-12,
       1e-1,
       {},
       "relative frequency change at which the iteration stops"},
      {"max_iterations",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{30}},
       1.0,
       1000.0,
       {},
       "iterations before a mode is declared not converged"},
      {"fixed_point_scan",
       ParameterType::boolean,
       "",
       ParameterValue{true},
       {},
       {},
       {},
       "where the frequency iteration fails or an acoustic resonance is within reach, scan the "
       "mode's frequency window for every fixed point and report the one reached by "
       "continuation from the structural frequency (docs/theory/assembly.md); false: the plain "
       "iteration's"},
      {"families",
       ParameterType::string_array,
       "",
       ParameterValue{std::vector<std::string>{"flap", "edge", "torsion"}},
       {},
       {},
       {},
       "mode families of interest (dominant kinetic energy): flap, edge, torsion"},
      {"least_stable_only",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{0}},
       0.0,
       1e6,
       {},
       "0: every mode of interest is iterated; n > 0: the modes are first iterated with the aero "
       "plugins' screening instances (n at a time, at least 4 first, while one could still become "
       "the least stable; always those near an acoustic resonance), then only those that can be "
       "the least stable again with the configured aerodynamics (docs/theory/assembly.md); "
       "without frequency iteration, the n least stable"},
      {"frequency_window",
       ParameterType::real_array,
       "1",
       ParameterValue{std::vector<double>{0.0, 1e9}},
       0.0,
       1e9,
       {},
       "[min, max] of nu_bar = omega/omega0 for modes of interest"},
      {"unconverged_modes",
       ParameterType::string,
       "",
       ParameterValue{std::string("fail")},
       {},
       {},
       {"fail", "report"},
       "fail: a mode whose frequency iteration does not converge stops the run; report: it is "
       "written with converged = false and left out of derived numbers"},
  };
}

CascadeModesSettings read_mode_settings(const ParameterSet& p) {
  CascadeModesSettings s;
  if (p.has("reference_frequency_rad_s"))
    s.reference_frequency_rad_s = p.get_real("reference_frequency_rad_s");
  s.frequency_iteration = p.get_bool("frequency_iteration");
  s.iteration.tolerance = p.get_real("iteration_tolerance");
  s.iteration.max_iterations = static_cast<int>(p.get_int("max_iterations"));
  s.iteration.scan_fixed_points = p.get_bool("fixed_point_scan");
  s.selection.families = p.get_string_array("families");
  s.least_stable_only = static_cast<int>(p.get_int("least_stable_only"));
  const std::string unconverged = p.get_string("unconverged_modes");
  if (unconverged != "fail" && unconverged != "report") {
    throw ParameterError("unconverged_modes",
                         "unconverged_modes is '" + unconverged + "', allowed: fail, report");
  }
  s.report_unconverged = unconverged == "report";
  for (const auto& f : s.selection.families) {
    if (f != "flap" && f != "edge" && f != "torsion") {
      throw ParameterError("families", "family '" + f + "' is not one of flap, edge, torsion");
    }
  }
  const auto window = p.get_real_array("frequency_window");
  if (window.size() != 2 || !(window[1] > window[0])) {
    throw ParameterError("frequency_window", "frequency_window must be [min, max] with max > min");
  }
  s.selection.min_frequency_ratio = window[0];
  s.selection.max_frequency_ratio = window[1];
  return s;
}

void check_mode_settings(model::SectionCheck& check) {
  const std::vector<std::string> known = {"flap", "edge", "torsion"};
  if (check.has("families")) {
    const auto& families = check.values().get_string_array("families");
    if (families.empty()) {
      check.error("families", "no mode family selected: give one or more of flap, edge, torsion");
    }
    for (const auto& f : families) {
      if (std::find(known.begin(), known.end(), f) != known.end()) continue;
      const std::string hint = config::did_you_mean(f, known);
      check.error("families", "family '" + f + "' is not one of flap, edge, torsion" +
                                  (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
  }
  if (check.has("frequency_window")) {
    const auto window = check.values().get_real_array("frequency_window");
    if (window.size() != 2) {
      check.error("frequency_window",
                  "expected [min, max] (2 numbers), got " + std::to_string(window.size()));
    } else if (!(window[1] > window[0])) {
      check.error("frequency_window", "[" + results::format_number(window[0]) + ", " +
                                          results::format_number(window[1]) +
                                          "] is reversed or empty: max must exceed min");
    }
  }
}

std::vector<std::string> unconverged_modes(const CascadeModesResult& r, const std::string& prefix) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < r.modes.size(); ++i) {
    const auto& m = r.modes[i];
    if (m.converged) continue;
    std::ostringstream os;
    os.precision(6);
    os << prefix << "mode " << i + 1 << " at " << m.summary.frequency_hz << " Hz, IBPA "
       << m.summary.ibpa_deg << " deg: not converged after " << m.iterations << " iterations";
    out.push_back(os.str());
  }
  return out;
}

double first_torsion_frequency(const model::Study& study, const OperatingPoint& op) {
  const BladeMatrices blade = model::assemble_blade(study, op, BladeModification{});
  const InVacuoModes modes = in_vacuo_modes(blade);
  for (Eigen::Index i = 0; i < modes.omega_rad_s.size(); ++i) {
    if (dominant_family(modes.family_fraction[i]) == ModeFamily::torsion)
      return modes.omega_rad_s[i];
  }
  return modes.omega_rad_s[0];
}

namespace {

// Iterates `modes` (in the caller's order, least stable first) in batches:
// `first` modes, then `batch` at a time of those that could still become the
// least stable: predicted mu_bar plus its own `margin`, plus twice the
// largest |iterated - predicted| so far among modes with a finite margin,
// plus `floor`, reaches the least stable iterated mu_bar. A mode with an
// infinite margin is always iterated. `done_index` maps the iterated modes
// back.
std::vector<model::IteratedMode> iterate_in_batches(
    const model::Study& study, const OperatingPoint& op, const CascadeModesResult& result,
    const std::vector<CascadeEigenpair>& modes, const std::vector<double>& predicted,
    const std::vector<double>& margin, std::size_t first, std::size_t batch, double floor,
    const model::IterationSettings& iteration, std::vector<std::size_t>& done_index) {
  std::vector<model::IteratedMode> iterated;
  std::vector<std::size_t> remaining(modes.size());
  for (std::size_t i = 0; i < modes.size(); ++i) remaining[i] = i;
  double best = -1e300, shift = 0.0;
  while (!remaining.empty()) {
    const std::size_t size = iterated.empty() ? first : batch;
    std::vector<std::size_t> group;
    for (std::size_t i : remaining) {
      if (group.size() >= size) break;
      // The first batch estimates the shift: modes with a finite margin.
      if (iterated.empty() ? margin[i] < 1e299
                           : predicted[i] + margin[i] + 2.0 * shift + floor >= best)
        group.push_back(i);
    }
    if (group.empty() && iterated.empty())
      for (std::size_t i : remaining)
        if (group.size() < size) group.push_back(i);
    if (group.empty()) break;
    std::vector<CascadeEigenpair> starts;
    for (std::size_t i : group) {
      starts.push_back(modes[i]);
      remaining.erase(std::find(remaining.begin(), remaining.end(), i));
    }
    const auto done = model::iterate_frequencies(study, result.cascade, op, result.omega0_rad_s,
                                                 starts, iteration);
    for (std::size_t k = 0; k < done.size(); ++k) {
      iterated.push_back(done[k]);
      done_index.push_back(group[k]);
      if (!done[k].converged) continue;
      const double mu = summarize(done[k].pair, result.problem, result.cascade.blades).mu_bar;
      best = std::max(best, mu);
      // A mode iterated regardless (infinite margin) says nothing about how
      // far the others' predictions may be off.
      if (margin[group[k]] < 1e299) shift = std::max(shift, std::abs(mu - predicted[group[k]]));
    }
  }
  return iterated;
}

// least_stable_only = n, in two stages.
//
// 1. Screening: the modes are iterated with the screening aerodynamics
//    (model::Accuracy) to a relative frequency tolerance of 1e-3 (mostly one
//    solve), the max(n, 4) least stable at omega0 first, then n at a time
//    while a remaining mode could still become the least stable: its mu_bar
//    at omega0 plus twice the largest change the iteration made to any
//    iterated mode reaches the least stable iterated mu_bar. A mode whose
//    path passes near an acoustic resonance is first probed (only its
//    risky strips follow its frequency) and screened in full when the probe
//    leaves it within that reach. (The iteration
//    moves the modes of a mistuned cluster past each other; a fixed count of
//    four missed the critical mode at some speeds. With a first batch of one
//    or two it missed an outlier: tuned rotor, M_ax 0.3, 378.6 rad/s, omega0
//    1391.1 rad/s, where the four least stable at omega0 moved by 1.1e-4 to
//    3.9e-4 but the fourth, IBPA 51.4 deg, by 1.9e-3, from -1.5e-3 to
//    +3.7e-4.)
// 2. Exact: the screened modes are iterated again with the configured
//    aerodynamics from their screened frequencies (one or two solves), two
//    first, then n at a time while one could still become the least stable:
//    its screened mu_bar plus its own margin (twice the change a last
//    iteration step would make, by the secant through the solve at omega0),
//    plus twice the largest screening error seen, plus 2e-5 (the scatter the
//    iteration tolerance leaves), reaches the least stable exact one. Only
//    the exact modes are returned.
//
// `bound` (one entry per chosen mode) receives, for each mode not iterated
// exactly, an upper bound of its mu_bar made of the same terms the stages
// used to leave it out: a screened mode's screened mu_bar plus its margin,
// twice the largest exact-minus-screened change and the floor; a mode never
// screened, its mu_bar at omega0 (or its probe's) plus twice the largest
// screening change, the largest margin of any screened mode, and the same
// exact terms. NaN for the modes returned.
std::vector<model::IteratedMode> iterate_least_stable(
    const model::Study& study, const OperatingPoint& op, const CascadeModesResult& result,
    const std::vector<CascadeEigenpair>& chosen, const std::vector<double>& start_mu,
    const CascadeModesSettings& settings, std::vector<double>& bound) {
  constexpr std::size_t kFirstBatch = 4, kFirstExact = 2;
  constexpr double kScreeningTolerance = 1e-3, kExactFloor = 2e-5;
  // Within this many radians of a resonance the loads grow like the inverse
  // square root of the distance (AG) or bend sharply (Smith).
  constexpr double kResonanceRisk = 0.05;
  const std::size_t batch = static_cast<std::size_t>(settings.least_stable_only);
  const double omega0 = result.omega0_rad_s;
  model::IterationSettings screening = settings.iteration;
  screening.accuracy = model::Accuracy::screening;
  screening.tolerance = std::max(screening.tolerance, kScreeningTolerance);
  // A mode whose aero frequencies from omega0 to its own (and 0.5 % beyond)
  // pass within kResonanceRisk of an acoustic resonance at some strip is
  // screened whatever its mu_bar at omega0: its iteration can change mu_bar
  // far more than the others' (tuned and 0.2 % damped rotor, M_ax 0.65,
  // 349.6 rad/s: IBPA 90 deg from -5.3e-3 at omega0 to +1.6e-3).
  std::vector<double> risk(chosen.size(), 0.0);
  std::vector<std::vector<char>> risky_strips(chosen.size());
  const int blades = static_cast<int>(result.cascade.blades.size());
  const BladeMatrices& blade = result.cascade.blades.front();
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const EigenSummary s = summarize(chosen[i], result.problem, result.cascade.blades);
    std::vector<int> phases = {s.ibpa_index};
    if (result.cascade.symmetry != MistuningSymmetry::tuned && blades % 2 == 0)
      phases.push_back((s.ibpa_index + blades / 2) % blades);
    const double own = s.nu_bar * omega0;
    const double lo = 0.995 * std::min(omega0, own), hi = 1.005 * std::max(omega0, own);
    std::vector<double> by_strip;
    if (study.aero->resonance_margin_along(blade, op, blades, phases, lo, hi, &by_strip,
                                           kResonanceRisk) < kResonanceRisk) {
      risk[i] = 1e300;
      for (double m : by_strip) risky_strips[i].push_back(m < kResonanceRisk ? 1 : 0);
    }
  }
  std::vector<std::size_t> calm, risky;
  for (std::size_t i = 0; i < chosen.size(); ++i) (risk[i] > 1e299 ? risky : calm).push_back(i);
  auto subset = [](const auto& all, const std::vector<std::size_t>& which) {
    std::decay_t<decltype(all)> out;
    for (std::size_t i : which) out.push_back(all[i]);
    return out;
  };
  struct Candidate {
    CascadeEigenpair start;
    double mu = 0.0, margin = 0.0;
    std::size_t chosen = 0;
  };
  // What the bounds of the modes left out start from: mu_bar at omega0, or
  // the probe's where a mode was probed and not screened.
  std::vector<double> unscreened_mu = start_mu;
  double screen_shift = 0.0;
  std::vector<Candidate> candidates;
  // A mode whose screened iteration failed goes first, from its start at
  // omega0, with an infinite margin.
  auto add_candidates = [&](const std::vector<model::IteratedMode>& done,
                            const std::vector<std::size_t>& chosen_index) {
    for (std::size_t k = 0; k < done.size(); ++k) {
      const std::size_t i = chosen_index[k];
      if (!done[k].converged) {
        candidates.push_back({chosen[i], 1e300, 1e300, i});
        continue;
      }
      const double mu = summarize(done[k].pair, result.problem, result.cascade.blades).mu_bar;
      const double w_aero = done[k].omega_aero_rad_s;
      const double w_mode = model::mode_frequency_rad_s(done[k].pair, omega0);
      double step = std::abs(mu - start_mu[i]);  // no secant: the whole change
      if (std::abs(w_aero - omega0) > 1e-6 * omega0)
        step = std::abs((mu - start_mu[i]) * (w_mode - w_aero) / (w_aero - omega0));
      candidates.push_back({done[k].pair, mu, 2.0 * step, i});
    }
  };
  if (calm.size() >= kFirstBatch) {
    // The calm modes are screened in batches. The modes at risk are probed:
    // iterated with only their risky strips' aerodynamics following the
    // frequency (the others stay at omega0), which catches what a resonance
    // does to them at a fraction of the cost (mostly one or two strips of
    // eight). What the probe leaves out, the smooth change of the other
    // strips, is bounded like a calm mode's, by twice the largest change the
    // screening made to any calm mode; a probed mode within that of the
    // least stable screened one is screened in full, from the probe.
    std::vector<std::size_t> batch_index;
    const std::vector<double> calm_mu = subset(start_mu, calm);
    const auto screened = iterate_in_batches(
        study, op, result, subset(chosen, calm), calm_mu, std::vector<double>(calm.size(), 0.0),
        std::max(batch, kFirstBatch), batch, 0.0, screening, batch_index);
    std::vector<std::size_t> screened_index;
    double calm_shift = 0.0, best = -1e300;
    for (std::size_t k = 0; k < screened.size(); ++k) {
      screened_index.push_back(calm[batch_index[k]]);
      if (!screened[k].converged) continue;
      const double mu = summarize(screened[k].pair, result.problem, result.cascade.blades).mu_bar;
      calm_shift = std::max(calm_shift, std::abs(mu - calm_mu[batch_index[k]]));
      best = std::max(best, mu);
    }
    add_candidates(screened, screened_index);
    screen_shift = calm_shift;
    const std::vector<std::vector<char>> live = subset(risky_strips, risky);
    const auto probed = model::iterate_frequencies(study, result.cascade, op, omega0,
                                                   subset(chosen, risky), screening, &live);
    std::vector<CascadeEigenpair> rescreen;
    std::vector<std::size_t> rescreen_index;
    for (std::size_t k = 0; k < probed.size(); ++k) {
      const bool failed = !probed[k].converged;
      if (!failed)
        unscreened_mu[risky[k]] =
            summarize(probed[k].pair, result.problem, result.cascade.blades).mu_bar;
      if (failed || unscreened_mu[risky[k]] + 2.0 * calm_shift >= best) {
        rescreen.push_back(failed ? chosen[risky[k]] : probed[k].pair);
        rescreen_index.push_back(risky[k]);
      }
    }
    add_candidates(
        model::iterate_frequencies(study, result.cascade, op, omega0, rescreen, screening),
        rescreen_index);
  } else {
    std::vector<std::size_t> index;
    const auto screened =
        iterate_in_batches(study, op, result, chosen, start_mu, risk, std::max(batch, kFirstBatch),
                           batch, 0.0, screening, index);
    add_candidates(screened, index);
    for (std::size_t k = 0; k < screened.size(); ++k) {
      if (!screened[k].converged || risk[index[k]] > 1e299) continue;
      const double mu = summarize(screened[k].pair, result.problem, result.cascade.blades).mu_bar;
      screen_shift = std::max(screen_shift, std::abs(mu - start_mu[index[k]]));
    }
  }
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const Candidate& a, const Candidate& b) { return a.mu + a.margin > b.mu + b.margin; });
  std::vector<CascadeEigenpair> starts;
  std::vector<double> predicted, margin;
  for (const Candidate& c : candidates) {
    starts.push_back(c.start);
    predicted.push_back(c.mu);
    margin.push_back(c.margin);
  }
  std::vector<std::size_t> exact_index;
  // A phase subset was chosen from neighbours that have ranked its modes
  // already: one exact mode first, the rest while they can still be least
  // stable.
  auto exact = iterate_in_batches(study, op, result, starts, predicted, margin,
                                  settings.phases.empty() ? kFirstExact : 1, batch, kExactFloor,
                                  settings.iteration, exact_index);
  double exact_shift = 0.0, largest_margin = 0.0;
  for (const Candidate& c : candidates)
    if (c.margin < 1e299) largest_margin = std::max(largest_margin, c.margin);
  std::vector<char> is_exact(chosen.size(), 0), is_candidate(chosen.size(), 0);
  for (std::size_t k = 0; k < exact.size(); ++k) {
    const Candidate& c = candidates[exact_index[k]];
    is_exact[c.chosen] = 1;
    if (!exact[k].converged || c.margin > 1e299) continue;
    const double mu = summarize(exact[k].pair, result.problem, result.cascade.blades).mu_bar;
    exact_shift = std::max(exact_shift, std::abs(mu - c.mu));
  }
  bound.assign(chosen.size(), std::nan(""));
  const double exact_terms = 2.0 * exact_shift + kExactFloor;
  for (const Candidate& c : candidates) {
    is_candidate[c.chosen] = 1;
    if (!is_exact[c.chosen]) bound[c.chosen] = c.mu + c.margin + exact_terms;
  }
  for (std::size_t i = 0; i < chosen.size(); ++i)
    if (!is_exact[i] && !is_candidate[i])
      bound[i] = unscreened_mu[i] + 2.0 * screen_shift + largest_margin + exact_terms;
  return exact;
}

}  // namespace

CascadeModesResult cascade_modes(const model::Study& study, const OperatingPoint& op,
                                 const CascadeModesSettings& settings) {
  CascadeModesResult result;
  result.omega0_rad_s = settings.reference_frequency_rad_s ? *settings.reference_frequency_rad_s
                                                           : first_torsion_frequency(study, op);
  result.cascade = model::assemble_cascade(study, op);
  // With frequency iteration the solve at omega0 only ranks the modes and
  // starts their iterations (which use the exact aerodynamics): screening
  // accuracy does for it.
  const model::Accuracy at_omega0 = settings.frequency_iteration && study.aero
                                        ? model::Accuracy::screening
                                        : model::Accuracy::exact;
  // A phase subset (tuned or alternate symmetry): only the blocks holding
  // those phases are built and solved; under alternate symmetry a block is
  // r with r + N/2, so both are named.
  const int blades = static_cast<int>(result.cascade.blades.size());
  std::vector<int> phases;
  if (!settings.phases.empty() && result.cascade.symmetry != MistuningSymmetry::general) {
    for (int r : settings.phases) {
      phases.push_back(r);
      if (result.cascade.symmetry == MistuningSymmetry::alternate && blades % 2 == 0)
        phases.push_back((r + blades / 2) % blades);
    }
    std::sort(phases.begin(), phases.end());
    phases.erase(std::unique(phases.begin(), phases.end()), phases.end());
  }
  const bool subset = !phases.empty();
  auto in_subset = [&](int r) {
    return !subset || std::binary_search(phases.begin(), phases.end(), r);
  };
  const std::vector<CascadeEigenpair> start =
      model::solve_cascade(study, result.cascade, op, result.omega0_rad_s, result.omega0_rad_s,
                           &result.problem, subset ? &phases : nullptr, &result.strips, at_omega0);
  std::vector<CascadeEigenpair> chosen;
  for (const auto& pair : start) {
    const EigenSummary s = summarize(pair, result.problem, result.cascade.blades);
    // (A solver that does not split returns every phase, those outside the
    // subset without their aerodynamics.)
    if (!in_subset(s.ibpa_index)) continue;
    const auto& fam = settings.selection.families;
    if (std::find(fam.begin(), fam.end(), to_string(s.family)) == fam.end()) continue;
    if (s.nu_bar < settings.selection.min_frequency_ratio ||
        s.nu_bar > settings.selection.max_frequency_ratio) {
      continue;
    }
    chosen.push_back(pair);
  }
  if (chosen.empty() && subset) {
    // The subset's phases hold no mode of interest here: the caller (a
    // stability-map sample) sees no least stable mode and decides.
    result.phase_bound.assign(static_cast<std::size_t>(blades), -HUGE_VAL);
    return result;
  }
  if (chosen.empty()) {
    // An empty result would read as "stable": refuse instead, saying where
    // the modes are.
    std::ostringstream os;
    os.precision(4);
    os << "no mode of the families [";
    for (std::size_t i = 0; i < settings.selection.families.size(); ++i)
      os << (i ? ", " : "") << settings.selection.families[i];
    os << "] has nu_bar = omega/omega0 in [" << settings.selection.min_frequency_ratio << ", "
       << settings.selection.max_frequency_ratio << "] (omega0 " << result.omega0_rad_s
       << " rad/s); the modes at omega0 have nu_bar";
    std::array<std::pair<double, double>, 3> range;
    range.fill({1e300, -1e300});
    for (const auto& pair : start) {
      const EigenSummary s = summarize(pair, result.problem, result.cascade.blades);
      auto& [lo, hi] = range[static_cast<int>(s.family)];
      lo = std::min(lo, s.nu_bar);
      hi = std::max(hi, s.nu_bar);
    }
    bool first = true;
    for (int f = 0; f < 3; ++f) {
      if (range[f].first > range[f].second) continue;
      os << (first ? " " : "; ") << to_string(static_cast<ModeFamily>(f)) << " " << range[f].first
         << " to " << range[f].second;
      first = false;
    }
    if (first) os << ": none (the solver returned no mode)";
    if (study.analysis.empty() || study.doc.file().empty()) throw DomainError(os.str());
    const std::string key = study.analysis + ".frequency_window";
    throw config::ConfigError(std::vector<config::ConfigIssue>{
        config::ConfigIssue{study.doc.location(key), key, os.str()}});
  }
  // With least_stable_only = n, the modes go least stable (at omega0) first.
  std::vector<double> start_mu;
  // (A phase subset goes through the screening stage even with few modes:
  // iterating them exactly from omega0 costs more exact solves than
  // screening first and finishing from the screened frequencies.)
  const bool least_only =
      settings.least_stable_only > 0 &&
      (chosen.size() > static_cast<std::size_t>(settings.least_stable_only) ||
       (subset && settings.frequency_iteration && study.aero && chosen.size() > 1));
  if (least_only) {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      order.emplace_back(-summarize(chosen[i], result.problem, result.cascade.blades).mu_bar, i);
    }
    std::sort(order.begin(), order.end());
    std::vector<CascadeEigenpair> sorted;
    for (const auto& [minus_mu, i] : order) {
      sorted.push_back(chosen[i]);
      start_mu.push_back(-minus_mu);
    }
    chosen = std::move(sorted);
  }
  // Per phase, the largest of the bounds of its modes (phase_bound).
  result.phase_bound.assign(static_cast<std::size_t>(blades), -HUGE_VAL);
  auto raise_bound = [&](int r, double value) {
    auto& b = result.phase_bound[static_cast<std::size_t>(r)];
    b = std::max(b, value);
  };
  if (settings.frequency_iteration && study.aero) {
    std::vector<model::IteratedMode> iterated;
    if (!least_only) {
      iterated = model::iterate_frequencies(study, result.cascade, op, result.omega0_rad_s, chosen,
                                            settings.iteration);
    } else {
      std::vector<double> bound;
      iterated = iterate_least_stable(study, op, result, chosen, start_mu, settings, bound);
      for (std::size_t i = 0; i < chosen.size(); ++i)
        if (!std::isnan(bound[i]))
          raise_bound(summarize(chosen[i], result.problem, result.cascade.blades).ibpa_index,
                      bound[i]);
    }
    std::string failures;
    for (const auto& m : iterated) {
      CascadeMode mode;
      mode.summary = summarize(m.pair, result.problem, result.cascade.blades);
      mode.iterations = m.iterations;
      mode.converged = m.converged;
      mode.omega_aero_rad_s = m.omega_aero_rad_s;
      mode.fixed_points = m.fixed_points;
      mode.fixed_point_scan = m.scanned;
      mode.fixed_point_frequencies_rad_s = m.fixed_point_frequencies_rad_s;
      mode.structural_frequency_rad_s = m.structural_frequency_rad_s;
      mode.iteration_note = m.note;
      mode.pair = m.pair;
      if (!m.converged && failures.size() < 400) {
        failures += "\n  mode at " + std::to_string(mode.summary.frequency_hz) + " Hz, IBPA " +
                    std::to_string(mode.summary.ibpa_deg) +
                    " deg: " + std::to_string(m.iterations) + " iterations" +
                    (m.note.empty() ? "" : " (" + m.note + ")");
      }
      result.modes.push_back(std::move(mode));
    }
    if (!failures.empty() && settings.report_unconverged) {
      result.unconverged = "frequency iteration did not converge for:" + failures;
    } else if (!failures.empty()) {
      throw ConvergenceError("frequency iteration did not converge (tolerance " +
                             std::to_string(settings.iteration.tolerance) + ", " +
                             std::to_string(settings.iteration.max_iterations) +
                             " iterations) for:" + failures);
    }
  } else {
    // Without iteration a mode's mu_bar at omega0 is its value: those left
    // out by least_stable_only bound their phases exactly.
    for (std::size_t i = least_only ? static_cast<std::size_t>(settings.least_stable_only) : 0;
         least_only && i < chosen.size(); ++i)
      raise_bound(summarize(chosen[i], result.problem, result.cascade.blades).ibpa_index,
                  start_mu[i]);
    if (least_only)
      chosen.resize(std::min(chosen.size(), static_cast<std::size_t>(settings.least_stable_only)));
    for (const auto& pair : chosen) {
      CascadeMode mode;
      mode.summary = summarize(pair, result.problem, result.cascade.blades);
      mode.omega_aero_rad_s = result.omega0_rad_s;
      mode.pair = pair;
      result.modes.push_back(std::move(mode));
    }
  }
  std::sort(result.modes.begin(), result.modes.end(),
            [](const CascadeMode& a, const CascadeMode& b) {
              if (a.summary.ibpa_index != b.summary.ibpa_index)
                return a.summary.ibpa_index < b.summary.ibpa_index;
              return a.summary.nu_bar < b.summary.nu_bar;
            });
  for (const CascadeMode& m : result.modes)
    raise_bound(m.summary.ibpa_index, m.converged ? m.summary.mu_bar : HUGE_VAL);
  if (result.cascade.symmetry == MistuningSymmetry::alternate && blades % 2 == 0) {
    for (int r = 0; r < blades / 2; ++r) {
      auto& b = result.phase_bound;
      const auto u = static_cast<std::size_t>(r), v = static_cast<std::size_t>(r + blades / 2);
      b[u] = b[v] = std::max(b[u], b[v]);
    }
  }
  double worst = -1e300;
  for (std::size_t i = 0; i < result.modes.size(); ++i) {
    if (result.modes[i].converged && result.modes[i].summary.mu_bar > worst) {
      worst = result.modes[i].summary.mu_bar;
      result.least_stable = static_cast<int>(i);
    }
  }
  return result;
}

results::Json eigenvalues_json(const CascadeModesResult& r) {
  results::Json list = results::Json::array();
  for (std::size_t i = 0; i < r.modes.size(); ++i) {
    const auto& m = r.modes[i];
    results::Json e = results::Json::object();
    e.set("mode", static_cast<int>(i + 1));
    e.set("mu_bar", m.summary.mu_bar);
    e.set("nu_bar", m.summary.nu_bar);
    e.set("frequency_hz", m.summary.frequency_hz);
    e.set("damping_ratio", m.summary.damping_ratio);
    e.set("ibpa_deg", m.summary.ibpa_deg);
    e.set("family", to_string(m.summary.family));
    e.set("family_fractions",
          results::Json::numbers({m.summary.family_fraction[0], m.summary.family_fraction[1],
                                  m.summary.family_fraction[2]}));
    e.set("blade_participation", results::Json::numbers(m.summary.blade_participation));
    e.set("converged", m.converged);
    e.set("iterations", m.iterations);
    e.set("aero_frequency_rad_s", m.omega_aero_rad_s);
    e.set("fixed_points", m.fixed_points);
    e.set("fixed_point_scan", m.fixed_point_scan);
    if (m.fixed_point_scan) {
      e.set("fixed_point_frequencies_rad_s",
            results::Json::numbers(m.fixed_point_frequencies_rad_s));
      e.set("structural_frequency_rad_s", m.structural_frequency_rad_s);
    }
    if (!m.iteration_note.empty()) e.set("iteration_note", m.iteration_note);
    e.set("gamma", results::Json::numbers({m.summary.gamma.real(), m.summary.gamma.imag()}));
    list.push(std::move(e));
  }
  return list;
}

results::CsvTable eigenvalues_csv(const CascadeModesResult& r) {
  results::CsvTable csv;
  csv.columns = {"mode",     "mu_bar",   "nu_bar",      "frequency_hz", "damping_ratio",
                 "ibpa_deg", "family",   "converged",   "iterations",   "aero_frequency_rad_s",
                 "gamma_re", "gamma_im", "fixed_points"};
  for (std::size_t i = 0; i < r.modes.size(); ++i) {
    const auto& m = r.modes[i];
    csv.add_row(
        {std::to_string(i + 1), results::format_number(m.summary.mu_bar),
         results::format_number(m.summary.nu_bar), results::format_number(m.summary.frequency_hz),
         results::format_number(m.summary.damping_ratio),
         results::format_number(m.summary.ibpa_deg), to_string(m.summary.family),
         m.converged ? "true" : "false", std::to_string(m.iterations),
         results::format_number(m.omega_aero_rad_s), results::format_number(m.summary.gamma.real()),
         results::format_number(m.summary.gamma.imag()), std::to_string(m.fixed_points)});
  }
  return csv;
}

results::Json strips_json(const std::vector<model::StripAeroReport>& strips) {
  results::Json list = results::Json::array();
  for (const auto& s : strips) {
    results::Json j = results::Json::object();
    j.set("span_fraction", s.span_fraction);
    j.set("radius_m", s.radius_m);
    j.set("chordwise_mach", s.chordwise_mach);
    j.set("mach_used", s.mach_used);
    j.set("reduced_frequency_at_omega0", s.reduced_frequency);
    j.set("gap_chord", s.gap_chord);
    j.set("stagger_deg", s.stagger_deg);
    j.set("theory", s.theory);
    j.set("transonic_rule", s.rule);
    j.set("supersonic_weight", s.supersonic_weight);
    if (s.supersonic_weight > 0.0) j.set("supersonic_mach_used", s.supersonic_mach_used);
    j.set("worst_status", s.worst_status);
    j.set("min_resonance_margin", s.min_resonance_margin);
    list.push(std::move(j));
  }
  return list;
}

}  // namespace astromic::analyses
