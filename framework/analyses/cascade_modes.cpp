#include "analyses/cascade_modes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
       "0: all modes of interest; n > 0: the max(n, 4) least stable at omega0 are iterated, "
       "then n at a time while a remaining one could still become the least stable (its mu_bar "
       "at omega0 plus twice the largest change iteration made to an iterated mode reaches the "
       "least stable iterated mu_bar); without frequency iteration, the n least stable"},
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
       {},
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

double first_torsion_frequency(const model::Study& study, const OperatingPoint& op) {
  const BladeMatrices blade = study.structure->assemble(op, BladeModification{});
  const InVacuoModes modes = in_vacuo_modes(blade);
  for (Eigen::Index i = 0; i < modes.omega_rad_s.size(); ++i) {
    if (dominant_family(modes.family_fraction[i]) == ModeFamily::torsion)
      return modes.omega_rad_s[i];
  }
  return modes.omega_rad_s[0];
}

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
  const std::vector<CascadeEigenpair> start =
      model::solve_cascade(study, result.cascade, op, result.omega0_rad_s, result.omega0_rad_s,
                           &result.problem, nullptr, &result.strips, at_omega0);
  std::vector<CascadeEigenpair> chosen;
  for (const auto& pair : start) {
    const EigenSummary s = summarize(pair, result.problem, result.cascade.blades);
    const auto& fam = settings.selection.families;
    if (std::find(fam.begin(), fam.end(), to_string(s.family)) == fam.end()) continue;
    if (s.nu_bar < settings.selection.min_frequency_ratio ||
        s.nu_bar > settings.selection.max_frequency_ratio) {
      continue;
    }
    chosen.push_back(pair);
  }
  // With least_stable_only = n, the modes go least stable (at omega0) first.
  std::vector<double> start_mu;
  const bool least_only = settings.least_stable_only > 0 &&
                          chosen.size() > static_cast<std::size_t>(settings.least_stable_only);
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
  if (settings.frequency_iteration && study.aero) {
    std::vector<model::IteratedMode> iterated;
    if (!least_only) {
      iterated = model::iterate_frequencies(study, result.cascade, op, result.omega0_rad_s, chosen,
                                            settings.iteration);
    } else {
      // The n least stable first, then n at a time while a remaining mode
      // could still become the least stable: one is left out only when its
      // mu_bar at omega0 plus twice the largest change the iteration made to
      // any iterated mode stays below the least stable iterated mu_bar. (The
      // iteration moves the modes of a mistuned cluster past each other; a
      // fixed count of four missed the critical mode at some speeds.)
      //
      // The largest change is estimated from at least kFirstBatch modes: from
      // one or two it missed an outlier. (Tuned rotor, M_ax 0.3, 378.6 rad/s,
      // omega0 1391.1 rad/s: the four least stable at omega0 moved by
      // 1.1e-4 to 3.9e-4, but the fourth, IBPA 51.4 deg, by 1.9e-3, from
      // -1.5e-3 to +3.7e-4; with n = 1 or 2 the first three predicted that it
      // could not overtake, and the search reported a stable mode instead.)
      constexpr std::size_t kFirstBatch = 4;
      const std::size_t batch = static_cast<std::size_t>(settings.least_stable_only);
      double best = -1e300, shift = 0.0;
      std::size_t next = 0;
      while (next < chosen.size()) {
        std::vector<CascadeEigenpair> group;
        const std::size_t size = iterated.empty() ? std::max(batch, kFirstBatch) : batch;
        while (next < chosen.size() && group.size() < size &&
               (iterated.empty() || start_mu[next] + 2.0 * shift >= best)) {
          group.push_back(chosen[next++]);
        }
        if (group.empty()) break;
        const std::size_t first = iterated.size();
        const auto done = model::iterate_frequencies(study, result.cascade, op, result.omega0_rad_s,
                                                     group, settings.iteration);
        iterated.insert(iterated.end(), done.begin(), done.end());
        for (std::size_t i = first; i < iterated.size(); ++i) {
          if (!iterated[i].converged) continue;
          const double mu =
              summarize(iterated[i].pair, result.problem, result.cascade.blades).mu_bar;
          best = std::max(best, mu);
          shift = std::max(shift, std::abs(mu - start_mu[i]));
        }
      }
    }
    std::string failures;
    for (const auto& m : iterated) {
      CascadeMode mode;
      mode.summary = summarize(m.pair, result.problem, result.cascade.blades);
      mode.iterations = m.iterations;
      mode.converged = m.converged;
      mode.omega_aero_rad_s = m.omega_aero_rad_s;
      if (!m.converged && failures.size() < 400) {
        failures += "\n  mode at " + std::to_string(mode.summary.frequency_hz) + " Hz, IBPA " +
                    std::to_string(mode.summary.ibpa_deg) +
                    " deg: " + std::to_string(m.iterations) + " iterations";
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
    if (least_only) chosen.resize(static_cast<std::size_t>(settings.least_stable_only));
    for (const auto& pair : chosen) {
      CascadeMode mode;
      mode.summary = summarize(pair, result.problem, result.cascade.blades);
      mode.omega_aero_rad_s = result.omega0_rad_s;
      result.modes.push_back(std::move(mode));
    }
  }
  std::sort(result.modes.begin(), result.modes.end(),
            [](const CascadeMode& a, const CascadeMode& b) {
              if (a.summary.ibpa_index != b.summary.ibpa_index)
                return a.summary.ibpa_index < b.summary.ibpa_index;
              return a.summary.nu_bar < b.summary.nu_bar;
            });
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
    e.set("gamma", results::Json::numbers({m.summary.gamma.real(), m.summary.gamma.imag()}));
    list.push(std::move(e));
  }
  return list;
}

results::CsvTable eigenvalues_csv(const CascadeModesResult& r) {
  results::CsvTable csv;
  csv.columns = {"mode",     "mu_bar",  "nu_bar",    "frequency_hz", "damping_ratio",
                 "ibpa_deg", "family",  "converged", "iterations",   "aero_frequency_rad_s",
                 "gamma_re", "gamma_im"};
  for (std::size_t i = 0; i < r.modes.size(); ++i) {
    const auto& m = r.modes[i];
    csv.add_row(
        {std::to_string(i + 1), results::format_number(m.summary.mu_bar),
         results::format_number(m.summary.nu_bar), results::format_number(m.summary.frequency_hz),
         results::format_number(m.summary.damping_ratio),
         results::format_number(m.summary.ibpa_deg), to_string(m.summary.family),
         m.converged ? "true" : "false", std::to_string(m.iterations),
         results::format_number(m.omega_aero_rad_s), results::format_number(m.summary.gamma.real()),
         results::format_number(m.summary.gamma.imag())});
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
    j.set("worst_status", s.worst_status);
    j.set("min_resonance_margin", s.min_resonance_margin);
    list.push(std::move(j));
  }
  return list;
}

}  // namespace astromic::analyses
