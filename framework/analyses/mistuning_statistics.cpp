// Monte-Carlo statistics of random mistuning (docs/theory/mistuning.md,
// "Statistics"): per-blade random factors on one or more properties, at a
// list of spreads, N samples each, at one or more operating points, alone
// or on top of an intentional pattern; per sample the least stable mode
// after frequency iteration, per spread the probability of flutter with
// its Wilson interval and the percentiles of mu_bar.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_statistics_run.hpp"
#include "analyses/mistuning_statistics_solver.hpp"
#include "analyses/mistuning_statistics_summary.hpp"
#include "model/distributed.hpp"
#include "model/parallel.hpp"
#include "model/strip_flow.hpp"
#include "plots/gnuplot.hpp"

// OpenBLAS splits a call over its own threads only when no other call is
// running, so with samples on several threads its rounding would depend on
// timing; one OpenBLAS thread per call keeps every sample bit-reproducible.
extern "C" void openblas_set_num_threads(int);

namespace astromic::analyses {

namespace {

using namespace statistics_run;

void run_statistics(AnalysisRun& run) {
  const Settings s = read_settings(run.study);
  model::Study& study = run.study;
  const int blades = study.structure->geometry().blade_count;
  for (const auto& name : s.patterns)
    if (name == "alternate" && blades % 2 != 0)
      throw ParameterError("intentional", "alternate needs an even blade count");

  // Per operating point: omega0, the aero table, and each pattern's
  // nominal (no random factors) least stable mode by the exact solve.
  std::vector<PointSetup> setups(s.points.size());
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const OperatingPoint& op = s.points[k];
    PointSetup& setup = setups[k];
    setup.omega0 = s.modes.reference_frequency_rad_s ? *s.modes.reference_frequency_rad_s
                                                     : first_torsion_frequency(study, op);
    if (s.rerun >= 0) continue;
    if (s.aero_table) {
      run.progress.report("mistuning_statistics: tabulating the aerodynamics");
      const BladeMatrices nominal = study.structure->assemble(op, BladeModification{});
      setup.table = std::make_unique<statistics::AeroTable>(
          study, nominal, op, blades, s.table_lo * setup.omega0, s.table_hi * setup.omega0,
          s.table_tolerance, study.threads);
      std::ostringstream o;
      o << "mistuning_statistics: aero table " << setup.table->cases() << " cases, "
        << setup.table->resonances() << " resonances, " << setup.table->pieces() << " pieces, "
        << setup.table->evaluations() << " evaluations, exact share "
        << setup.table->rough_fraction() << ", error estimate " << setup.table->error_estimate();
      run.progress.report(o.str());
    }
    for (std::size_t p = 0; p < s.patterns.size(); ++p) {
      Unit unit{k, p, 0, 0};
      Settings nominal = s;
      nominal.spreads = {0.0};
      const auto r = exact_solve(
          study, op, setup.omega0,
          assemble(
              study, op,
              modifications_of(unit,
                               std::vector<double>(
                                   s.properties.size() * blades + s.families.size() * blades, 1.0),
                               s, blades)),
          symmetry_of(unit, nominal), s.modes);
      setup.reference_mu.push_back(
          r.least_stable >= 0 ? r.modes[static_cast<std::size_t>(r.least_stable)].summary.mu_bar
                              : std::nan(""));
      setup.reference_family.push_back(
          r.least_stable >= 0
              ? to_string(r.modes[static_cast<std::size_t>(r.least_stable)].summary.family)
              : "");
    }
  }
  if (s.rerun >= 0) {
    run_rerun(run, s, setups);
    return;
  }

  openblas_set_num_threads(1);
  statistics::SampleSolveSettings solve_settings;
  solve_settings.modes = s.modes;
  // An unconverged sample is counted and named (max_unconverged_fraction),
  // not the end of the run.
  solve_settings.modes.report_unconverged = true;
  const std::size_t count = unit_count(s);
  run.progress.report("mistuning_statistics: " + std::to_string(count) + " samples");
  const auto started = std::chrono::steady_clock::now();
  // Progress over this process's block of the units (all of them without MPI).
  std::atomic<long> samples_done{0};
  const long share = static_cast<long>((count + model::world_size() - 1) / model::world_size());
  auto task = [&](std::size_t u) {
    const Unit unit = unit_of(u, s);
    const OperatingPoint& op = s.points[unit.point];
    SampleRecord r;
    r.factors = factors_of(unit, s, blades);
    statistics::SampleMode mode;
    try {
      mode = statistics::least_stable_mode(
          study, op, setups[unit.point].omega0,
          assemble(study, op, modifications_of(unit, r.factors, s, blades)), symmetry_of(unit, s),
          setups[unit.point].table.get(), solve_settings);
    } catch (const ConvergenceError& e) {
      mode.found = true;
      mode.converged = false;
      mode.failure = e.what();
    }
    r.found = mode.found;
    r.converged = mode.converged;
    r.failure = mode.converged ? "" : mode.failure;
    r.mu_bar = mode.summary.mu_bar;
    r.damping_ratio = mode.summary.damping_ratio;
    r.frequency_hz = mode.summary.frequency_hz;
    r.ibpa_deg = mode.summary.ibpa_deg;
    r.participation = mode.participation_ratio;
    r.family = mode.found ? to_string(mode.summary.family) : "";
    r.modes_iterated = mode.modes_iterated;
    r.exact_aero = mode.exact_aero_evaluations;
    r.prediction_error = mode.largest_prediction_error;
    run.progress.step("mistuning_statistics: samples", ++samples_done, share);
    return encode_record(r);
  };
  auto describe = [&](std::size_t u) {
    const Unit unit = unit_of(u, s);
    std::ostringstream o;
    o << "operating point " << unit.point << ", pattern " << s.patterns[unit.pattern] << ", spread "
      << s.spreads[unit.spread] << ", sample " << unit.sample;
    return o.str();
  };
  // Units in parallel; the aero builder's own threads stay single then.
  const auto bytes = model::distributed_for(count, study.threads, task, describe);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::vector<SampleRecord> records;
  records.reserve(bytes.size());
  for (const auto& b : bytes) records.push_back(decode_record(b));

  // samples.csv
  results::CsvTable samples;
  samples.columns = {"unit",
                     "operating_point",
                     "rotor_speed_rad_s",
                     "axial_mach",
                     "pattern",
                     "spread_index",
                     "spread",
                     "sample",
                     "seed",
                     "converged",
                     "mu_bar",
                     "damping_ratio",
                     "frequency_hz",
                     "ibpa_deg",
                     "family",
                     "participation_ratio"};
  for (const auto& prop : s.properties)
    for (int b = 1; b <= blades; ++b)
      samples.columns.push_back(prop + "_factor_" + std::to_string(b));
  for (const auto& fam : s.families)
    for (int b = 1; b <= blades; ++b)
      samples.columns.push_back(fam + "_frequency_factor_" + std::to_string(b));
  std::int64_t iterated = 0, exact_aero = 0;
  double prediction_error = 0.0;
  for (std::size_t u = 0; u < records.size(); ++u) {
    const Unit unit = unit_of(u, s);
    const auto& r = records[u];
    iterated += r.modes_iterated;
    exact_aero += r.exact_aero;
    prediction_error = std::max(prediction_error, r.prediction_error);
    const OperatingPoint& op = s.points[unit.point];
    // An unconverged sample is never a number (its row says converged = false).
    const bool ok = r.found && r.converged;
    std::vector<std::string> row = {std::to_string(u),
                                    std::to_string(unit.point),
                                    n2s(op.rotor_speed_rad_s),
                                    n2s(op.axial_mach),
                                    s.patterns[unit.pattern],
                                    std::to_string(unit.spread),
                                    n2s(s.spreads[unit.spread]),
                                    std::to_string(unit.sample),
                                    std::to_string(s.seed),
                                    r.found && r.converged ? "true" : "false",
                                    ok ? n2s(r.mu_bar) : "",
                                    ok ? n2s(r.damping_ratio) : "",
                                    ok ? n2s(r.frequency_hz) : "",
                                    ok ? n2s(r.ibpa_deg) : "",
                                    ok ? r.family : "",
                                    ok ? n2s(r.participation) : ""};
    for (double f : r.factors) row.push_back(n2s(f));
    samples.add_row(std::move(row));
  }
  run.out.write_text("samples.csv", samples.to_string());

  // statistics.csv and results.json
  results::CsvTable table;
  table.columns = {
      "operating_point", "rotor_speed_rad_s", "axial_mach",    "pattern",     "spread_index",
      "spread",          "samples",           "converged",     "unconverged", "flutter_count",
      "p_flutter",       "wilson_low",        "wilson_high",   "mu_bar_mean", "mu_bar_p05",
      "mu_bar_p50",      "mu_bar_p95",        "mu_bar_nominal"};
  results::Json stats = results::Json::array();
  std::vector<std::string> unconverged_lines;
  std::string fatal;
  for (std::size_t k = 0; k < s.points.size(); ++k)
    for (std::size_t p = 0; p < s.patterns.size(); ++p)
      for (std::size_t j = 0; j < s.spreads.size(); ++j) {
        std::vector<statistics::SampleOutcome> outcomes;
        std::string units;
        for (std::size_t i = 0; i < s.samples; ++i) {
          const std::size_t u =
              ((k * s.patterns.size() + p) * s.spreads.size() + j) * s.samples + i;
          const auto& r = records[u];
          if (!r.found) continue;  // no mode of interest: not a sample of the statistics
          outcomes.push_back({r.converged, r.mu_bar});
          if (!r.converged) {
            unconverged_lines.push_back("unit " + std::to_string(u) + " (" + describe(u) +
                                        "): " + r.failure);
            units += (units.empty() ? "units " : ", ") + std::to_string(u);
          }
        }
        const statistics::SampleSummary sum = statistics::summarize_samples(outcomes);
        const OperatingPoint& op = s.points[k];
        if (fatal.empty()) {
          try {
            statistics::check_unconverged(sum, s.max_unconverged_fraction,
                                          "operating point " + std::to_string(k) + ", pattern " +
                                              s.patterns[p] + ", spread " + n2s(s.spreads[j]),
                                          units);
          } catch (const ConvergenceError& e) {
            fatal = e.what();
          }
        }
        table.add_row({std::to_string(k), n2s(op.rotor_speed_rad_s), n2s(op.axial_mach),
                       s.patterns[p], std::to_string(j), n2s(s.spreads[j]),
                       std::to_string(s.samples), std::to_string(sum.converged),
                       std::to_string(sum.unconverged), std::to_string(sum.flutter),
                       n2s(sum.p_flutter), n2s(sum.wilson_low), n2s(sum.wilson_high),
                       n2s(sum.mu_mean), n2s(sum.mu_p05), n2s(sum.mu_p50), n2s(sum.mu_p95),
                       n2s(setups[k].reference_mu[p])});
        results::Json e = results::Json::object();
        e.set("operating_point", static_cast<std::int64_t>(k));
        e.set("pattern", s.patterns[p]);
        e.set("spread", s.spreads[j]);
        e.set("samples", static_cast<std::int64_t>(s.samples));
        statistics::add_counts(e, sum);
        e.set("mu_bar_mean", sum.mu_mean);
        e.set("mu_bar_percentiles_5_50_95",
              results::Json::numbers({sum.mu_p05, sum.mu_p50, sum.mu_p95}));
        e.set("mu_bar_nominal", setups[k].reference_mu[p]);
        stats.push(std::move(e));
      }
  if (!fatal.empty()) {
    for (const auto& line : unconverged_lines) run.progress.warn("mistuning_statistics: " + line);
    throw ConvergenceError(fatal);
  }
  run.out.write_text("statistics.csv", table.to_string());

  results::Json& j = run.results;
  results::Json scheme = results::Json::object();
  scheme.set("generator", "Philox4x64-10 (Random123)");
  scheme.set("key", "[seed, 0x617374726f6d6963]");
  scheme.set("counter", "[spread_index, sample, draw / 4, 0]; draw = property * N + blade");
  scheme.set("uniform", "((word >> 12) + 0.5) * 2^-52");
  scheme.set("distribution", statistics::to_string(s.law.distribution));
  scheme.set("seed", static_cast<std::int64_t>(s.seed));
  if (s.law.distribution == statistics::Distribution::truncated_normal)
    scheme.set("truncation", s.law.truncation);
  j.set("random_stream", std::move(scheme));
  results::Json points = results::Json::array();
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    results::Json pt = results::Json::object();
    pt.set("rotor_speed_rad_s", s.points[k].rotor_speed_rad_s);
    pt.set("axial_mach", s.points[k].axial_mach);
    pt.set("tip_relative_mach",
           model::tip_relative_mach(s.points[k], study.structure->geometry().tip_radius_m));
    pt.set("reference_frequency_rad_s", setups[k].omega0);
    results::Json nominal = results::Json::object();
    for (std::size_t p = 0; p < s.patterns.size(); ++p)
      nominal.set(s.patterns[p], setups[k].reference_mu[p]);
    pt.set("nominal_least_stable_mu_bar", std::move(nominal));
    if (setups[k].table) {
      results::Json t = results::Json::object();
      t.set("cases", setups[k].table->cases());
      t.set("resonances", setups[k].table->resonances());
      t.set("pieces", setups[k].table->pieces());
      t.set("aero_evaluations", setups[k].table->evaluations());
      t.set("rough_fraction", setups[k].table->rough_fraction());
      t.set("frequency_range_rad_s",
            results::Json::numbers({setups[k].table->lo(), setups[k].table->hi()}));
      t.set("error_estimate", setups[k].table->error_estimate());
      pt.set("aero_table", std::move(t));
    }
    points.push(std::move(pt));
  }
  j.set("operating_points", std::move(points));
  j.set("random_properties", results::Json::array());
  results::Json props = results::Json::array();
  for (const auto& prop : s.properties) props.push(prop);
  j.set("random_properties", std::move(props));
  results::Json fams = results::Json::array();
  for (const auto& fam : s.families) fams.push(fam);
  j.set("random_frequency_families", std::move(fams));
  j.set("units", static_cast<std::int64_t>(count));
  j.set("modes_iterated", iterated);
  j.set("aero_evaluations_outside_table", exact_aero);
  j.set("largest_prediction_error", prediction_error);
  j.set("statistics", std::move(stats));
  // results.json "converged" / "unconverged" (one line per unconverged
  // sample, also on stderr).
  record_convergence(run, unconverged_lines);

  if (s.verify > 0) {
    // The fast path against the exact frequency-iterated solve, units spread
    // evenly over patterns and spreads, solved in parallel like the samples.
    const std::size_t n = std::min(s.verify, count);
    auto verified_unit = [&](std::size_t v) { return v * count / n; };
    auto exact_task = [&](std::size_t v) {
      const std::size_t u = verified_unit(v);
      const Unit unit = unit_of(u, s);
      const OperatingPoint& op = s.points[unit.point];
      const auto r =
          exact_solve(study, op, setups[unit.point].omega0,
                      assemble(study, op, modifications_of(unit, records[u].factors, s, blades)),
                      symmetry_of(unit, s), s.modes);
      model::ByteWriter w;
      w.integer(r.least_stable >= 0);
      w.real(r.least_stable >= 0 ? r.modes[static_cast<std::size_t>(r.least_stable)].summary.mu_bar
                                 : 0.0);
      return w.take();
    };
    auto exact_describe = [&](std::size_t v) {
      return "verification of " + describe(verified_unit(v));
    };
    const auto exact = model::distributed_for(n, study.threads, exact_task, exact_describe);
    double worst = 0.0;
    std::size_t worst_unit = 0, compared = 0;
    results::CsvTable check;
    check.columns = {"unit",        "pattern",      "spread",    "sample",
                     "mu_bar_fast", "mu_bar_exact", "difference"};
    for (std::size_t v = 0; v < n; ++v) {
      const std::size_t u = verified_unit(v);
      model::ByteReader in(exact[v]);
      const bool found = in.integer() != 0;
      const double mu = in.real();
      if (!found || !records[u].found || !records[u].converged) continue;
      ++compared;
      const double d = records[u].mu_bar - mu;
      const Unit unit = unit_of(u, s);
      check.add_row({std::to_string(u), s.patterns[unit.pattern], n2s(s.spreads[unit.spread]),
                     std::to_string(unit.sample), n2s(records[u].mu_bar), n2s(mu), n2s(d)});
      if (std::abs(d) >= worst) {
        worst = std::abs(d);
        worst_unit = u;
      }
    }
    run.out.write_text("verification.csv", check.to_string());
    results::Json v = results::Json::object();
    v.set("units", static_cast<std::int64_t>(n));
    v.set("compared", static_cast<std::int64_t>(compared));
    v.set("max_abs_mu_bar_difference", worst);
    v.set("worst_unit", static_cast<std::int64_t>(worst_unit));
    j.set("verification", std::move(v));
  }
  std::ostringstream timing;
  timing << "mistuning_statistics: " << count << " samples in " << seconds << " s ("
         << static_cast<double>(count) / std::max(seconds, 1e-9) << " per second)";
  run.progress.report(timing.str());
  write_plots(run, s, records);
}

}  // namespace

AnalysisEntry mistuning_statistics_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "mistuning_statistics";
  entry.definition.description =
      "Monte-Carlo random mistuning: P(flutter) and mu_bar percentiles against spread, alone or "
      "on an intentional pattern";
  entry.definition.parameters = statistics_parameters();
  entry.definition.needs_operating_point = true;
  entry.definition.needs_aero = true;
  entry.run = run_statistics;
  return entry;
}

}  // namespace astromic::analyses
