// The evaluation of a design pattern by full frequency-iterated runs, and
// what the mistuning_design analysis reports about a pattern beyond its
// margin at the design point: its sustained flutter boundary at the design
// axial Mach (map_line, stability_map.hpp) and its probability of flutter
// under random scatter (the mistuning_statistics per-sample solver).
// docs/theory/sensitivities.md, section 7.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "analyses/mistuning_design.hpp"
#include "analyses/mistuning_statistics_random.hpp"
#include "analyses/mistuning_statistics_solver.hpp"
#include "model/parallel.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses::design {

MistuningSymmetry snap_symmetry(std::vector<double>& delta) {
  constexpr double kTolerance = 1e-9;
  const std::size_t n = delta.size();
  double mean = 0.0, odd = 0.0, even = 0.0;
  for (std::size_t s = 0; s < n; ++s) {
    mean += delta[s] / n;
    (s % 2 == 0 ? even : odd) += 2.0 * delta[s] / n;
  }
  bool tuned = true, alternate = n % 2 == 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (std::abs(delta[s] - mean) > kTolerance) tuned = false;
    if (std::abs(delta[s] - (s % 2 == 0 ? even : odd)) > kTolerance) alternate = false;
  }
  if (tuned) {
    for (auto& d : delta) d = mean;
    return MistuningSymmetry::tuned;
  }
  if (alternate) {
    for (std::size_t s = 0; s < n; ++s) delta[s] = s % 2 == 0 ? even : odd;
    return MistuningSymmetry::alternate;
  }
  return MistuningSymmetry::general;
}

std::vector<double> alternate_pattern(int blades, double size) {
  std::vector<double> d(static_cast<std::size_t>(blades));
  for (int s = 0; s < blades; ++s) d[static_cast<std::size_t>(s)] = s % 2 == 0 ? size : -size;
  return d;
}

double size_of(const std::vector<double>& d, bool rms) {
  double out = 0.0;
  for (double x : d)
    out = rms ? out + x * x / static_cast<double>(d.size()) : std::max(out, std::abs(x));
  return rms ? std::sqrt(out) : out;
}

std::string percent_label(double x) {
  std::ostringstream s;
  s << std::round(x * 1000.0) / 10.0;
  return s.str();
}

std::string short_text(double x) {
  if (std::isnan(x)) return "";
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

Evaluator::Evaluator(model::Study& study, std::vector<OperatingPoint> ops, BladeParameter parameter,
                     CascadeModesSettings settings, std::size_t slots, const Progress& progress)
    : progress_(progress),
      study_(study),
      ops_(std::move(ops)),
      parameter_(std::move(parameter)),
      settings_(std::move(settings)),
      slots_(slots) {
  blades_ = study.structure->geometry().blade_count;
  base_ = study.mistuning ? study.mistuning->modifications(blades_)
                          : std::vector<BladeModification>(static_cast<std::size_t>(blades_));
}

std::vector<BladeModification> Evaluator::modifications(const std::vector<double>& delta) const {
  std::vector<BladeModification> mods = base_;
  for (std::size_t s = 0; s < mods.size(); ++s)
    set_parameter_value(mods[s], parameter_, parameter_value(base_[s], parameter_) + delta[s]);
  return mods;
}

Evaluation Evaluator::evaluate(std::vector<double> delta, bool gradients,
                               const CascadeModesSettings* override_settings) {
  ++evaluations_;
  const MistuningSymmetry symmetry = snap_symmetry(delta);
  const auto mods = modifications(delta);
  const auto saved = study_.mistuning;
  study_.mistuning = std::make_shared<DesignPattern>(mods, symmetry);
  Evaluation e;
  try {
    for (const OperatingPoint& op : ops_) {
      CascadeModesResult r =
          cascade_modes(study_, op, override_settings ? *override_settings : settings_);
      std::vector<std::size_t> order;
      for (std::size_t i = 0; i < r.modes.size(); ++i)
        if (r.modes[i].converged) order.push_back(i);
      if (order.empty()) throw ConvergenceError("mistuning_design: no converged mode of interest");
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return r.modes[a].summary.mu_bar > r.modes[b].summary.mu_bar;
      });
      e.worst_mu = std::max(e.worst_mu, r.modes[order.front()].summary.mu_bar);
      if (gradients) {
        const BladeDerivatives derivatives(*study_.structure, op, mods, {parameter_});
        // Missing slots repeat the least stable mode (a redundant constraint).
        std::vector<std::size_t> picked(slots_);
        for (std::size_t k = 0; k < slots_; ++k) picked[k] = order[std::min(k, order.size() - 1)];
        std::vector<std::vector<double>> grads(slots_);
        model::parallel_for(slots_, study_.threads, [&](std::size_t k) {
          const CascadeMode& m = r.modes[picked[k]];
          const ModeSensitivity s =
              mode_sensitivity(study_, op, r.cascade, derivatives, r.omega0_rad_s, m.pair,
                               m.omega_aero_rad_s, settings_.frequency_iteration);
          grads[k].resize(static_cast<std::size_t>(blades_));
          for (int b = 0; b < blades_; ++b)
            grads[k][static_cast<std::size_t>(b)] = s.total[0][static_cast<std::size_t>(b)].mu;
        });
        for (std::size_t k = 0; k < slots_; ++k) {
          e.mu.push_back(r.modes[picked[k]].summary.mu_bar);
          e.gradient.push_back(std::move(grads[k]));
        }
      }
      e.runs.push_back(std::move(r));
    }
  } catch (...) {
    study_.mistuning = saved;
    throw;
  }
  study_.mistuning = saved;
  if (gradients) {
    progress_.report("mistuning_design: evaluation " + std::to_string(evaluations_) +
                     ", max |delta| " + std::to_string(size_of(delta, false)) + ", worst mu_bar " +
                     std::to_string(e.worst_mu));
  }
  return e;
}

SustainedBoundary sustained_boundary(model::Study& study,
                                     const std::vector<BladeModification>& mods,
                                     MistuningSymmetry symmetry, const LineSpec& spec,
                                     const CascadeModesSettings& settings) {
  if (!spec.over_speed)
    throw DomainError("sustained_boundary: the line must run over the rotor speed");
  const auto saved = study.mistuning;
  study.mistuning = std::make_shared<DesignPattern>(mods, symmetry);
  LineMap line;
  try {
    line = map_line(study, spec, settings);
  } catch (...) {
    study.mistuning = saved;
    throw;
  }
  study.mistuning = saved;
  SustainedBoundary out;
  out.evaluations = line.evaluations;
  if (line.first >= 0)
    out.first_unstable_rad_s = line.intervals[static_cast<std::size_t>(line.first)].start;
  // As flutter_boundary: the boundary rests on every sample up to it.
  const double boundary_x = line.sustained >= 0
                                ? line.intervals[static_cast<std::size_t>(line.sustained)].end
                                : line.samples.back().x;
  for (const auto& sample : line.samples)
    if (sample.x <= boundary_x && sample.unconverged) out.converged = false;
  if (line.sustained < 0) {
    out.reason = line.first >= 0 ? "unstable only in intervals narrower than the sustained width"
                                 : "stable over the whole search range";
    return out;
  }
  const UnstableInterval& iv = line.intervals[static_cast<std::size_t>(line.sustained)];
  out.found = true;
  out.speed_rad_s = iv.start;
  out.kind = iv.kind;
  out.ibpa_deg = iv.start_mode.summary.ibpa_deg;
  out.frequency_hz = iv.start_mode.summary.frequency_hz;
  return out;
}

ScatterResult scatter_probability(const model::Study& study, const OperatingPoint& op,
                                  double omega0_rad_s, const std::vector<BladeModification>& mods,
                                  MistuningSymmetry nominal_symmetry, const ScatterSettings& s) {
  const int blades = static_cast<int>(mods.size());
  statistics::FactorLaw law;
  law.distribution = statistics::Distribution::normal;
  law.spread = s.spread;
  statistics::SampleSolveSettings solve;
  solve.modes = s.modes;
  // A sample whose iteration does not converge is left out of P(flutter)
  // (counted in samples, not in converged), not the end of the run.
  solve.modes.report_unconverged = true;
  ScatterResult out;
  out.samples = s.samples;
  out.deterministic = s.spread == 0.0;
  // At spread 0 every factor is exactly 1: one solve of the nominal
  // pattern (with its own symmetry) stands for all samples.
  const std::size_t solves = out.deterministic ? std::min<std::size_t>(1, s.samples) : s.samples;
  std::vector<statistics::SampleMode> found(solves);
  model::parallel_for(solves, study.threads, [&](std::size_t i) {
    const std::vector<double> f =
        statistics::sample_factors(s.seed, s.spread_index, i, blades, law);
    std::vector<BladeMatrices> assembled;
    assembled.reserve(mods.size());
    for (int b = 0; b < blades; ++b) {
      BladeModification m = mods[static_cast<std::size_t>(b)];
      auto [it, fresh] = m.property_scale.emplace(s.property, f[static_cast<std::size_t>(b)]);
      if (!fresh) it->second *= f[static_cast<std::size_t>(b)];
      if (!(it->second > 0.0))
        throw DomainError("robustness: blade " + std::to_string(b) + " drew a " + s.property +
                          " scale <= 0; reduce the spread");
      assembled.push_back(study.structure->assemble(op, m));
    }
    try {
      found[i] = statistics::least_stable_mode(
          study, op, omega0_rad_s, assembled,
          out.deterministic ? nominal_symmetry : MistuningSymmetry::general, s.table, solve);
    } catch (const ConvergenceError&) {
      found[i].found = true;
      found[i].converged = false;
    }
  });
  std::vector<statistics::SampleOutcome> outcomes;
  std::string units;
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (!found[i].found) continue;
    outcomes.push_back({found[i].converged, found[i].summary.mu_bar});
    if (!found[i].converged) units += (units.empty() ? "samples " : ", ") + std::to_string(i);
  }
  const statistics::SampleSummary sum =
      statistics::summarize_samples(outcomes, out.deterministic ? s.samples : 1);
  statistics::check_unconverged(sum, s.max_unconverged_fraction,
                                "robustness, spread " + results::format_number(s.spread), units);
  static_cast<statistics::SampleSummary&>(out) = sum;
  out.samples = s.samples;
  return out;
}

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * 3.14159265358979323846);

std::string n2s(double x) { return std::isnan(x) ? std::string() : results::format_number(x); }

std::string pattern_label(const DesignedPattern& p) {
  return p.name + " " + percent_label(p.delta_max) + " %";
}

// Index of an earlier pattern with the same delta (to 1e-12), or -1.
int same_as_earlier(const std::vector<DesignedPattern>& patterns, std::size_t i) {
  for (std::size_t j = 0; j < i; ++j) {
    if (patterns[j].delta.size() != patterns[i].delta.size()) continue;
    double d = 0.0;
    for (std::size_t b = 0; b < patterns[i].delta.size(); ++b)
      d = std::max(d, std::abs(patterns[j].delta[b] - patterns[i].delta[b]));
    if (d <= 1e-12) return static_cast<int>(j);
  }
  return -1;
}

void render(AnalysisRun& run, const std::string& stem, const std::string& body) {
  const auto plot = plots::render(run.out.path(""), stem, body);
  if (!plot.rendered) run.progress.report(plot.message);
}

}  // namespace

std::string report_boundary_shift(AnalysisRun& run, Evaluator& evaluator,
                                  const std::vector<DesignedPattern>& patterns,
                                  const LineSpec& spec, const CascadeModesSettings& settings) {
  model::Study& study = run.study;
  const int blades = evaluator.blades();
  run.progress.report("mistuning_design: flutter boundary of the unmistuned cascade");
  std::vector<double> zero(static_cast<std::size_t>(blades), 0.0);
  const SustainedBoundary tuned =
      sustained_boundary(study, evaluator.modifications(zero), snap_symmetry(zero), spec, settings);
  std::vector<SustainedBoundary> found(patterns.size());
  for (std::size_t i = 0; i < patterns.size(); ++i) {
    const int earlier = same_as_earlier(patterns, i);
    if (earlier >= 0) {
      found[i] = found[static_cast<std::size_t>(earlier)];
      continue;
    }
    run.progress.report("mistuning_design: flutter boundary, " + pattern_label(patterns[i]));
    std::vector<double> delta = patterns[i].delta;
    const MistuningSymmetry symmetry = snap_symmetry(delta);
    found[i] = sustained_boundary(study, evaluator.modifications(delta), symmetry, spec, settings);
  }
  results::CsvTable csv;
  csv.columns = {"delta_max",      "pattern",      "size_max",     "axial_mach",
                 "boundary_rad_s", "boundary_rpm", "shift_rad_s",  "shift_percent",
                 "crossing",       "ibpa_deg",     "frequency_hz", "first_unstable_rad_s",
                 "beyond_range",   "evaluations",  "converged"};
  results::Json list = results::Json::array();
  std::ostringstream dat, md;
  dat << "# delta_max_percent boundary_rpm (or the range end, flagged) beyond: per pattern\n";
  md << "## Flutter boundary at the design axial Mach " << spec.fixed << "\n\n"
     << "Sustained boundary in rotor speed (map_line over " << spec.lo << "-" << spec.hi
     << " rad/s); unmistuned: ";
  auto row = [&](double dmax, const std::string& name, double size, const SustainedBoundary& b) {
    const double shift = b.found && tuned.found ? b.speed_rad_s - tuned.speed_rad_s : std::nan("");
    csv.add_row({n2s(dmax), name, n2s(size), n2s(spec.fixed), n2s(b.speed_rad_s),
                 n2s(b.speed_rad_s * kRpmPerRadS), n2s(shift),
                 n2s(100.0 * shift / tuned.speed_rad_s), b.found ? b.kind : b.reason,
                 b.found ? n2s(b.ibpa_deg) : "", b.found ? n2s(b.frequency_hz) : "",
                 n2s(b.first_unstable_rad_s), b.found ? "false" : "true",
                 std::to_string(b.evaluations), b.converged ? "true" : "false"});
    results::Json j = results::Json::object();
    j.set("delta_max", dmax);
    j.set("pattern", name);
    j.set("size_max", size);
    j.set("found", b.found);
    if (b.found) {
      j.set("boundary_rad_s", b.speed_rad_s);
      j.set("boundary_rpm", b.speed_rad_s * kRpmPerRadS);
      j.set("crossing", b.kind);
      j.set("ibpa_deg", b.ibpa_deg);
      j.set("frequency_hz", b.frequency_hz);
      if (tuned.found) j.set("shift_rad_s", shift);
    } else {
      j.set("reason", b.reason);
      if (tuned.found) j.set("shift_at_least_rad_s", spec.hi - tuned.speed_rad_s);
    }
    j.set("evaluations", b.evaluations);
    j.set("converged", b.converged);
    list.push(std::move(j));
  };
  row(0.0, "unmistuned", 0.0, tuned);
  if (tuned.found)
    md << short_text(tuned.speed_rad_s) << " rad/s (" << short_text(tuned.speed_rad_s * kRpmPerRadS)
       << " rpm).\n\n";
  else
    md << tuned.reason << ".\n\n";
  md << "| delta_max | pattern | boundary (rad/s) | shift (rad/s) | crossing |\n"
     << "|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < patterns.size(); ++i) {
    const auto& p = patterns[i];
    const auto& b = found[i];
    row(p.delta_max, p.name, size_of(p.delta, false), b);
    md << "| " << percent_label(p.delta_max) << " % | " << p.name << " | "
       << (b.found ? short_text(b.speed_rad_s) : "> " + short_text(spec.hi)) << " | "
       << (b.found && tuned.found
               ? short_text(b.speed_rad_s - tuned.speed_rad_s)
               : (tuned.found ? "> " + short_text(spec.hi - tuned.speed_rad_s) : ""))
       << " | " << (b.found ? b.kind : b.reason) << (b.converged ? "" : " (unconverged samples)")
       << " |\n";
  }
  md << "\n";
  run.out.write_text("boundary_shift.csv", csv.to_string());
  run.results.set("boundary_shift", std::move(list));

  // Boundary speed against delta_max, per pattern kind; open symbols at the
  // range end where the pattern is stable over the whole range.
  std::vector<std::string> names;
  for (const auto& p : patterns)
    if (std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
  for (const auto& name : names) {
    dat << "# " << name << "\n";
    for (std::size_t i = 0; i < patterns.size(); ++i) {
      if (patterns[i].name != name) continue;
      const auto& b = found[i];
      dat << n2s(100.0 * patterns[i].delta_max) << " "
          << n2s((b.found ? b.speed_rad_s : spec.hi) * kRpmPerRadS) << " " << (b.found ? 0 : 1)
          << "\n";
    }
    dat << "\n\n";
  }
  run.out.write_text("boundary_shift.dat", dat.str());
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e"};
  std::ostringstream body;
  body << "set title "
       << plots::study_title("Sustained flutter boundary at axial Mach " + n2s(spec.fixed), study)
       << "\nset xlabel 'delta_{max} (%)'\nset ylabel 'boundary rotor speed (rev/min)'\n"
       << "set grid\nset key outside right top\nset offsets graph 0.05, graph 0.05, graph 0.1, "
          "graph 0.1\nplot ";
  for (std::size_t c = 0; c < names.size(); ++c)
    body << (c ? ", " : "") << "'boundary_shift.dat' index " << c
         << " using 1:($3 == 0 ? $2 : 1/0) with linespoints lw 2 pt 7 ps 1.4 lc rgb '"
         << colours[c % 4] << "' title " << plots::quoted(names[c]) << ", '' index " << c
         << " using 1:($3 == 1 ? $2 : 1/0) with points pt 6 ps 2 lw 2 lc rgb '" << colours[c % 4]
         << "' title " << plots::quoted(names[c] + ": stable to the range end");
  if (tuned.found)
    body << ", " << n2s(tuned.speed_rad_s * kRpmPerRadS)
         << " with lines dt 2 lw 2 lc rgb '#444444' title 'unmistuned'";
  const auto& op = evaluator.operating_points().front();
  body << ", " << n2s(op.rotor_speed_rad_s * kRpmPerRadS)
       << " with lines dt 3 lc rgb '#9467bd' title 'design speed'\n";
  render(run, "boundary_shift", body.str());
  return md.str();
}

std::string report_robustness(AnalysisRun& run, Evaluator& evaluator,
                              const std::vector<DesignedPattern>& patterns,
                              const std::vector<double>& spreads, const ScatterSettings& base) {
  const model::Study& study = run.study;
  const OperatingPoint op = evaluator.operating_points().front();
  const double omega0 = base.modes.reference_frequency_rad_s ? *base.modes.reference_frequency_rad_s
                                                             : first_torsion_frequency(study, op);
  // One table of the aerodynamics for every pattern and spread: the
  // structure changes from sample to sample, the aerodynamics of a strip
  // only with the frequency (mistuning_statistics' defaults: 0.85-1.15
  // omega0, tolerance 1e-6).
  run.progress.report("mistuning_design: robustness, tabulating the aerodynamics");
  const statistics::AeroTable table(study, study.structure->assemble(op, BladeModification{}), op,
                                    study.structure->geometry().blade_count, 0.85 * omega0,
                                    1.15 * omega0, 1e-6, study.threads);
  std::vector<std::vector<ScatterResult>> results(patterns.size());
  for (std::size_t i = 0; i < patterns.size(); ++i) {
    const int earlier = same_as_earlier(patterns, i);
    if (earlier >= 0) {
      results[i] = results[static_cast<std::size_t>(earlier)];
      continue;
    }
    std::vector<double> delta = patterns[i].delta;
    const MistuningSymmetry symmetry = snap_symmetry(delta);
    const auto mods = evaluator.modifications(delta);
    for (std::size_t k = 0; k < spreads.size(); ++k) {
      run.progress.report("mistuning_design: robustness, " + pattern_label(patterns[i]) +
                          ", spread " + percent_label(spreads[k]) + " %");
      ScatterSettings s = base;
      s.spread = spreads[k];
      s.spread_index = k;
      s.table = &table;
      results[i].push_back(scatter_probability(study, op, omega0, mods, symmetry, s));
    }
  }
  results::CsvTable csv;
  csv.columns = {
      "delta_max",   "pattern",       "spread",     "samples",    "converged",
      "unconverged", "flutter_count", "p_flutter",  "wilson_low", "wilson_high",
      "mu_bar_mean", "mu_bar_p05",    "mu_bar_p50", "mu_bar_p95", "verified_worst_mu_bar"};
  results::Json list = results::Json::array();
  std::ostringstream dat, md;
  md << "## Robustness under random " << base.property << " scatter\n\n"
     << "Each blade's " << base.property << " multiplied by 1 + spread z, z standard normal "
     << "(Philox stream of mistuning_statistics, seed " << base.seed << ", the same draws for "
     << "every pattern), " << base.samples << " samples per spread, least stable mode by the "
     << "statistics' per-sample solver; P(flutter) with its 95 % Wilson interval.\n\n"
     << "| delta_max | pattern | spread | P(flutter) | Wilson 95 % | median mu_bar |\n"
     << "|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < patterns.size(); ++i) {
    const auto& p = patterns[i];
    dat << "# " << pattern_label(p) << ": spread_percent p_flutter wilson_low wilson_high\n";
    for (std::size_t k = 0; k < spreads.size(); ++k) {
      const ScatterResult& r = results[i][k];
      csv.add_row({n2s(p.delta_max), p.name, n2s(spreads[k]), std::to_string(r.samples),
                   std::to_string(r.converged), std::to_string(r.unconverged),
                   std::to_string(r.flutter), n2s(r.p_flutter), n2s(r.wilson_low),
                   n2s(r.wilson_high), n2s(r.mu_mean), n2s(r.mu_p05), n2s(r.mu_p50), n2s(r.mu_p95),
                   n2s(p.verified_mu)});
      results::Json j = results::Json::object();
      j.set("delta_max", p.delta_max);
      j.set("pattern", p.name);
      j.set("spread", spreads[k]);
      j.set("samples", static_cast<std::int64_t>(r.samples));
      statistics::add_counts(j, r);
      j.set("mu_bar_percentiles_5_50_95", results::Json::numbers({r.mu_p05, r.mu_p50, r.mu_p95}));
      j.set("deterministic", r.deterministic);
      j.set("verified_worst_mu_bar", p.verified_mu);
      list.push(std::move(j));
      dat << n2s(100.0 * spreads[k]) << " " << n2s(r.p_flutter) << " " << n2s(r.wilson_low) << " "
          << n2s(r.wilson_high) << "\n";
      md << "| " << percent_label(p.delta_max) << " % | " << p.name << " | "
         << percent_label(spreads[k]) << " % | " << short_text(r.p_flutter) << " | ["
         << short_text(r.wilson_low < 1e-12 ? 0.0 : r.wilson_low) << ", "
         << short_text(r.wilson_high) << "] | " << short_text(r.mu_p50) << " |\n";
    }
    dat << "\n\n";
  }
  md << "\n";
  run.out.write_text("robustness.csv", csv.to_string());
  run.out.write_text("p_flutter_design.dat", dat.str());
  run.results.set("robustness", std::move(list));
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};
  std::ostringstream body;
  body << "set title "
       << plots::study_title("P(flutter) under random " + base.property + " scatter, " +
                                 std::to_string(base.samples) + " samples",
                             study)
       << "\nset xlabel 'random spread (standard deviation, % of nominal)'\n"
       << "set ylabel 'P(flutter) (bars: 95 % Wilson interval)'\nset yrange [-0.02:1.02]\n"
       << "set grid\nset key outside right top\nset offsets graph 0.05, graph 0.05, 0, 0\nplot ";
  // Each pattern's points shifted a little along the spread axis, so that
  // equal P(flutter) values and their intervals stay apart.
  const double span = 100.0 * std::max(1e-2, *std::max_element(spreads.begin(), spreads.end()));
  for (std::size_t c = 0; c < patterns.size(); ++c) {
    const double offset =
        (static_cast<double>(c) - 0.5 * static_cast<double>(patterns.size() - 1)) * 0.025 * span;
    body << (c ? ", \\\n  " : "") << "'p_flutter_design.dat' index " << c << " using ($1 + "
         << offset << "):2:3:4 with yerrorlines lw 2 pt "
         << (patterns[c].name == "optimum" ? 7 : (patterns[c].name == "alternate" ? 5 : 9))
         << " ps 1.3 lc rgb '" << colours[c % 6] << "' title "
         << plots::quoted(pattern_label(patterns[c]));
  }
  body << "\n";
  render(run, "p_flutter_design", body.str());
  return md.str();
}

}  // namespace astromic::analyses::design
