// The `mistuning_design` analysis: intentional mistuning by nonlinear
// programming (NLopt, gradient-based, with the eigenvalue sensitivities of
// analyses/sensitivities.hpp as gradients). Problem A (max_margin) maximises
// the stability margin min(-mu_bar) over the modes of interest and operating
// points subject to |delta_b| <= delta_max; problem B (min_mistuning,
// Crawley & Hall 1985) minimises the size of the mistuning subject to
// mu_bar <= -margin. Every optimum is verified by a full frequency-iterated
// run of every mode of interest. docs/theory/sensitivities.md, section 7.
#include "analyses/mistuning_design.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numbers>
#include <random>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/sensitivities.hpp"
#include "model/parallel.hpp"
#include "plots/gnuplot.hpp"

#ifdef ASTROMIC_HAVE_NLOPT
#include <nlopt.hpp>
#endif

namespace astromic::analyses {

namespace {

using design::alternate_pattern;
using design::ConstraintContext;
using design::Evaluation;
using design::Evaluator;
using design::kMuScale;
using design::margin_constraints;
using design::percent_label;
using design::size_of;

// Uniform on [-size, size] per blade, from a fixed engine (its output is
// specified by the standard; the transform is ours).
std::vector<double> random_pattern(int blades, double size, std::uint64_t seed, bool zero_mean) {
  std::mt19937_64 engine(seed);
  std::vector<double> d(blades);
  for (auto& x : d) x = size * (2.0 * static_cast<double>(engine() >> 11) * 0x1.0p-53 - 1.0);
  if (zero_mean) {
    double mean = 0.0;
    for (double x : d) mean += x / blades;
    for (auto& x : d) x = std::clamp(x - mean, -size, size);
  }
  return d;
}

struct DesignResult {
  std::string start;
  std::vector<double> delta;
  double optimiser_mu = 0.0;  ///< worst mu_bar by the optimiser's last evaluation
  double verified_mu = 0.0;   ///< full run, every mode of interest
  int evaluations = 0;
  std::string status;
  CascadeModesResult verified;
};

#ifdef ASTROMIC_HAVE_NLOPT

// Problem B: x = delta (rms) or (delta, s) (max); mu_i / scale + margin / scale <= 0.
void stability_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                           void* data) {
  auto& c = *static_cast<ConstraintContext*>(data);
  const Evaluation& e = c.at(x);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = (e.mu[i] + c.margin) / kMuScale;
    if (grad) c.gradient_row(e, i, n, grad);
  }
}

struct Linear {
  std::vector<double> a;  ///< a . x
  double b = 0.0;         ///< + b
};
double linear_function(unsigned n, const double* x, double* grad, void* data) {
  const auto& l = *static_cast<Linear*>(data);
  double v = l.b;
  for (unsigned j = 0; j < n; ++j) {
    v += l.a[j] * x[j];
    if (grad) grad[j] = l.a[j];
  }
  return v;
}

struct DesignProblem {
  std::string kind;  ///< max_margin | min_mistuning
  double delta_max = 0.1;
  bool zero_mean = false;
  double margin = 0.0;
  bool rms = false;
  std::string algorithm = "LD_SLSQP";
  int max_evaluations = 40;
  double tolerance = 1e-4;
};

DesignResult optimise(Evaluator& evaluator, const DesignProblem& p, const std::vector<double>& x0,
                      const std::string& start_name) {
  const int blades = evaluator.blades();
  const nlopt::algorithm algorithm = p.algorithm == "LD_MMA" ? nlopt::LD_MMA : nlopt::LD_SLSQP;
  ConstraintContext context;
  context.evaluator = &evaluator;
  context.variables = blades;
  context.margin = p.margin;
  const int before = evaluator.evaluations();
  const bool with_extra = p.kind == "max_margin" || !p.rms;
  const unsigned n = static_cast<unsigned>(blades + (with_extra ? 1 : 0));
  nlopt::opt opt(algorithm, n);
  std::vector<double> lower(n, -p.delta_max), upper(n, p.delta_max);
  std::vector<double> x(x0);
  const Evaluation first = context.at(x0);
  std::vector<Linear> linear;  // kept alive while NLopt runs
  linear.reserve(2 * blades + 4);
  if (p.kind == "max_margin") {
    lower[n - 1] = -1e3;
    upper[n - 1] = 1e3;
    x.push_back(-first.worst_mu / kMuScale);
    Linear objective{std::vector<double>(n, 0.0), 0.0};
    objective.a[n - 1] = 1.0;
    linear.push_back(objective);
    opt.set_max_objective(linear_function, &linear.back());
    opt.add_inequality_mconstraint(margin_constraints, &context,
                                   std::vector<double>(evaluator.constraint_count(), 1e-6));
  } else {
    if (p.rms) {
      struct Quadratic {
        static double f(unsigned nn, const double* xx, double* g, void*) {
          double v = 0.0;
          for (unsigned j = 0; j < nn; ++j) {
            v += xx[j] * xx[j] / nn;
            if (g) g[j] = 2.0 * xx[j] / nn;
          }
          return v / (kMuScale * 10.0);
        }
      };
      opt.set_min_objective(Quadratic::f, nullptr);
    } else {
      lower[n - 1] = 0.0;
      upper[n - 1] = p.delta_max;
      x.push_back(size_of(x0, false));
      Linear objective{std::vector<double>(n, 0.0), 0.0};
      objective.a[n - 1] = 1.0;
      linear.push_back(objective);
      opt.set_min_objective(linear_function, &linear.back());
      for (int b = 0; b < blades; ++b) {
        for (double sign : {1.0, -1.0}) {
          Linear c{std::vector<double>(n, 0.0), 0.0};
          c.a[b] = sign;
          c.a[n - 1] = -1.0;
          linear.push_back(c);
          opt.add_inequality_constraint(linear_function, &linear.back(), 1e-9);
        }
      }
    }
    opt.add_inequality_mconstraint(stability_constraints, &context,
                                   std::vector<double>(evaluator.constraint_count(), 1e-6));
  }
  if (p.zero_mean) {
    Linear mean{std::vector<double>(n, 0.0), 0.0};
    for (int b = 0; b < blades; ++b) mean.a[b] = 1.0 / blades;
    linear.push_back(mean);
    if (algorithm == nlopt::LD_SLSQP) {
      opt.add_equality_constraint(linear_function, &linear.back(), 1e-9);
    } else {
      Linear negative = mean;
      for (auto& a : negative.a) a = -a;
      linear.push_back(negative);
      opt.add_inequality_constraint(linear_function, &linear[linear.size() - 2], 1e-6);
      opt.add_inequality_constraint(linear_function, &linear.back(), 1e-6);
    }
  }
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_xtol_abs(p.tolerance * p.delta_max);
  opt.set_ftol_abs(1e-4);  // 1e-7 in mu_bar
  opt.set_maxeval(p.max_evaluations);
  DesignResult out;
  out.start = start_name;
  double value = 0.0;
  try {
    const nlopt::result status = opt.optimize(x, value);
    out.status = status == nlopt::MAXEVAL_REACHED ? "max_evaluations" : "converged";
  } catch (const nlopt::roundoff_limited&) {
    out.status = "roundoff_limited";
  } catch (const std::runtime_error& error) {
    // NLopt reports its own failures as runtime_error; a failing run of
    // ours (ConvergenceError) is not NLopt's and goes on.
    if (dynamic_cast<const ConvergenceError*>(&error)) throw;
    out.status = std::string("nlopt failure: ") + error.what();
  }
  out.delta.assign(x.begin(), x.begin() + blades);
  out.optimiser_mu = context.at(out.delta).worst_mu;
  out.evaluations = evaluator.evaluations() - before;
  return out;
}

#endif  // ASTROMIC_HAVE_NLOPT

void plot_pattern(AnalysisRun& run, const std::string& stem, const std::vector<double>& delta,
                  const std::vector<double>& alternate, const std::string& title) {
  std::ostringstream data;
  data << "# blade (from 0), delta (relative change of the property), alternate of the same "
          "size\n";
  for (std::size_t b = 0; b < delta.size(); ++b)
    data << b << " " << results::format_number(delta[b]) << " "
         << results::format_number(alternate[b]) << "\n";
  run.out.write_text(stem + ".dat", data.str());
  std::ostringstream body;
  body << "set title " << plots::study_title(title, run.study)
       << "\nset xlabel 'blade s (from 0)'\n"
       << "set ylabel 'relative change {/Symbol d}_s'\nset grid y\nset key outside right top\n"
       << "set xrange [-0.5:" << delta.size() - 0.5 << "]\nset style fill solid 0.8\n"
       << "set boxwidth 0.7\n"
       << "plot '" << stem << ".dat' using 1:2 with boxes lc rgb '#1f77b4' title 'optimum', '"
       << stem << ".dat' using 1:3 with points pt 1 ps 1.2 lc rgb '#d62728' title "
       << "'alternate, same size'\n";
  const auto plot = plots::render(run.out.path(""), stem, body.str());
  if (!plot.rendered) run.progress.report(plot.message);
}

// Process CPU time (every thread), for the cost reported in results.json.
[[maybe_unused]] double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

[[maybe_unused]] std::string numbers_text(const std::vector<double>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? " " : "") + results::format_number(v[i]);
  return out;
}

// The discrete design's rows (discrete_design.csv, results.json, the
// pattern of the best assignment) and its lines of summary.md.
[[maybe_unused]] std::string discrete_rows(AnalysisRun& run,
                                           const std::vector<design::TypedCandidate>& typed,
                                           double dmax, int types, double alternate_mu,
                                           double continuous_mu, const std::string& tag,
                                           results::CsvTable& table) {
  const std::vector<double> screening = design::screening_values(types, dmax);
  results::Json list = results::Json::array();
  for (const auto& c : typed) {
    table.add_row({results::format_number(dmax), std::to_string(types),
                   design::assignment_text(c.assignment), std::to_string(c.period),
                   numbers_text(screening), results::format_number(c.screened_mu),
                   c.optimised ? "true" : "false", numbers_text(c.values),
                   c.optimised ? results::format_number(c.optimiser_mu) : "",
                   c.optimised ? results::format_number(c.verified_mu) : "",
                   results::format_number(alternate_mu), std::to_string(c.evaluations), c.status});
    if (!c.optimised) continue;
    results::Json j = results::Json::object();
    j.set("assignment", design::assignment_text(c.assignment));
    j.set("period", c.period);
    j.set("values", results::Json::numbers(c.values));
    j.set("screened_worst_mu_bar", c.screened_mu);
    j.set("optimiser_worst_mu_bar", c.optimiser_mu);
    j.set("verified_worst_mu_bar", c.verified_mu);
    j.set("evaluations", c.evaluations);
    j.set("status", c.status);
    list.push(std::move(j));
  }
  const design::TypedCandidate& top = typed.front();
  const std::vector<double> delta = design::typed_pattern(top.assignment, top.values);
  results::CsvTable pattern;
  pattern.columns = {"blade", "type", "delta", "scale"};
  for (std::size_t b = 0; b < delta.size(); ++b)
    pattern.add_row({std::to_string(b), std::to_string(top.assignment[b]),
                     results::format_number(delta[b]), results::format_number(1.0 + delta[b])});
  run.out.write_text("pattern_" + tag + "_types_" + std::to_string(types) + ".csv",
                     pattern.to_string());
  results::Json j = results::Json::object();
  j.set("blade_types", types);
  j.set("assignments_screened", static_cast<std::int64_t>(typed.size()));
  j.set("assignment", design::assignment_text(top.assignment));
  j.set("values", results::Json::numbers(top.values));
  j.set("verified_worst_mu_bar", top.verified_mu);
  j.set("delta", results::Json::numbers(delta));
  j.set("candidates", std::move(list));
  run.results.set("typed_" + tag, std::move(j));
  std::string short_values;
  for (double v : top.values)
    short_values += (short_values.empty() ? "" : " ") + design::short_text(v);
  std::ostringstream md;
  md << "| " << percent_label(dmax) << " % | " << types << " | " << typed.size() << " | `"
     << design::assignment_text(top.assignment) << "` | " << short_values << " | "
     << design::short_text(top.verified_mu) << " | " << design::short_text(continuous_mu) << " | "
     << design::short_text(alternate_mu) << " |\n";
  return md.str();
}

}  // namespace

void design::run_mistuning_design(AnalysisRun& run) {
#ifndef ASTROMIC_HAVE_NLOPT
  (void)run;
  throw DomainError(
      "mistuning_design: this astromic was built without NLopt (Debian libnlopt-cxx-dev; "
      "scripts/install-deps installs it, then rebuild)");
#else
  model::Study& study = run.study;
  const ParameterSet& p = study.analysis_parameters;
  CascadeModesSettings settings = read_mode_settings(p);
  CascadeModesSettings verify = settings;
  verify.least_stable_only = 0;
  const BladeParameter parameter = parse_blade_parameter(p.get_string("parameter"), "parameter");
  if (parameter.kind == BladeParameter::Kind::damping)
    throw ParameterError("parameter", "mistuning_design varies a property or frequency scale");
  DesignProblem problem;
  problem.kind = p.get_string("problem");
  if (problem.kind != "max_margin" && problem.kind != "min_mistuning")
    throw ParameterError(
        "problem", "problem is '" + problem.kind + "', allowed: max_margin (A), min_mistuning (B)");
  problem.zero_mean = p.get_bool("zero_mean");
  problem.margin = p.get_real("margin");
  problem.rms = p.get_string("size") == "rms";
  if (p.get_string("size") != "rms" && p.get_string("size") != "max")
    throw ParameterError("size", "size must be max or rms");
  problem.algorithm = p.get_string("algorithm");
  if (problem.algorithm != "LD_SLSQP" && problem.algorithm != "LD_MMA")
    throw ParameterError("algorithm", "algorithm must be LD_SLSQP or LD_MMA");
  problem.max_evaluations = static_cast<int>(p.get_int("max_evaluations"));
  const std::vector<double> delta_max = p.get_real_array("delta_max");
  if (delta_max.empty()) throw ParameterError("delta_max", "delta_max needs at least one value");
  for (double d : delta_max)
    if (!(d > 0.0 && d < 0.5))
      throw ParameterError("delta_max", "every delta_max must be in (0, 0.5)");
  std::vector<OperatingPoint> ops = {*study.operating_point};
  const std::vector<double> extra = p.get_real_array("extra_operating_points");
  if (extra.size() % 2 != 0)
    throw ParameterError("extra_operating_points",
                         "extra_operating_points is [rotor_speed_rad_s, axial_mach, ...] pairs");
  for (std::size_t i = 0; i < extra.size(); i += 2) {
    OperatingPoint op = ops.front();
    op.rotor_speed_rad_s = extra[i];
    op.axial_mach = extra[i + 1];
    ops.push_back(op);
  }
  const int random_starts = static_cast<int>(p.get_int("random_starts"));
  const int blade_types = static_cast<int>(p.get_int("blade_types"));
  const std::size_t slots = static_cast<std::size_t>(p.get_int("modes_per_point"));
  Evaluator evaluator(study, ops, parameter, settings, slots, run.progress);
  const int blades = evaluator.blades();

  results::Json runs = results::Json::array();
  results::CsvTable table;
  table.columns = {"delta_max",
                   "start",
                   "optimiser_worst_mu_bar",
                   "verified_worst_mu_bar",
                   "alternate_worst_mu_bar",
                   "size_max",
                   "size_rms",
                   "evaluations",
                   "status",
                   "seconds"};
  std::ostringstream curve;
  curve << "# delta_max, worst mu_bar: optimum (verified), alternate of the same size\n";
  const Evaluation tuned = evaluator.evaluate(std::vector<double>(blades, 0.0), false, &verify);
  run.progress.report("mistuning_design: unmistuned worst mu_bar " +
                      std::to_string(tuned.worst_mu));
  DesignResult overall_best;
  overall_best.verified_mu = 1e300;
  if (blade_types > 0 && problem.kind != "max_margin")
    throw ParameterError("blade_types", "blade_types is a constraint of problem A (max_margin)");
  std::vector<design::DesignedPattern> patterns;
  std::vector<double> design_seconds, design_cpu;
  std::ostringstream typed_summary;
  results::CsvTable typed_table;
  typed_table.columns = {"delta_max",
                         "types",
                         "assignment",
                         "period",
                         "screening_values",
                         "screened_worst_mu_bar",
                         "optimised",
                         "values",
                         "optimiser_worst_mu_bar",
                         "verified_worst_mu_bar",
                         "alternate_worst_mu_bar",
                         "evaluations",
                         "status"};
  for (double dmax : delta_max) {
    const auto design_started = std::chrono::steady_clock::now();
    const double design_cpu_started = cpu_seconds();
    problem.delta_max = dmax;
    const auto alternate = alternate_pattern(blades, dmax);
    const Evaluation alt = evaluator.evaluate(alternate, false, &verify);
    std::vector<std::pair<std::string, std::vector<double> > > starts;
    if (problem.kind == "max_margin") {
      // (-alternate is alternate shifted by one blade: the same design.)
      starts.emplace_back("alternate", alternate);
    } else {
      starts.emplace_back("alternate", alternate_pattern(blades, 0.5 * dmax));
    }
    for (int k = 0; k < random_starts; ++k)
      starts.emplace_back("random_" + std::to_string(k),
                          random_pattern(blades, (problem.kind == "max_margin" ? 1.0 : 0.5) * dmax,
                                         1234 + k, problem.zero_mean));
    DesignResult best;
    best.verified_mu = 1e300;
    double best_size = 1e300;
    for (const auto& [name, x0] : starts) {
      const auto t0 = std::chrono::steady_clock::now();
      run.progress.report("mistuning_design: delta_max " + percent_label(dmax) + " %, start " +
                          name);
      DesignResult r = optimise(evaluator, problem, x0, name);
      const Evaluation v = evaluator.evaluate(r.delta, false, &verify);
      r.verified_mu = v.worst_mu;
      r.verified = v.runs.front();
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      table.add_row({results::format_number(dmax), name, results::format_number(r.optimiser_mu),
                     results::format_number(r.verified_mu), results::format_number(alt.worst_mu),
                     results::format_number(size_of(r.delta, false)),
                     results::format_number(size_of(r.delta, true)), std::to_string(r.evaluations),
                     r.status, results::format_number(seconds)});
      results::Json j = results::Json::object();
      j.set("delta_max", dmax);
      j.set("start", name);
      j.set("optimiser_worst_mu_bar", r.optimiser_mu);
      j.set("verified_worst_mu_bar", r.verified_mu);
      j.set("evaluations", r.evaluations);
      j.set("status", r.status);
      j.set("seconds", seconds);
      j.set("delta", results::Json::numbers(r.delta));
      runs.push(std::move(j));
      const bool feasible = r.verified_mu <= -problem.margin + 1e-6;
      const double size = size_of(r.delta, problem.rms);
      const bool better =
          problem.kind == "max_margin"
              ? r.verified_mu < best.verified_mu
              : (feasible && (size < best_size || best.verified_mu > -problem.margin + 1e-6)) ||
                    (!feasible && best_size == 1e300 && r.verified_mu < best.verified_mu);
      if (better) {
        best = r;
        if (feasible) best_size = size;
      }
    }
    // The optimum is never reported worse than the alternate start itself.
    if (problem.kind == "max_margin" && alt.worst_mu < best.verified_mu) {
      best.start = "alternate (optimiser did not improve on it)";
      best.delta = alternate;
      best.verified_mu = alt.worst_mu;
      best.optimiser_mu = alt.worst_mu;
      best.verified = alt.runs.front();
    }
    design_seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - design_started).count());
    design_cpu.push_back(cpu_seconds() - design_cpu_started);
    design::DesignedPattern typed_pattern;
    if (blade_types > 0) {
      const auto typed_started = std::chrono::steady_clock::now();
      design::DiscreteSettings ds;
      ds.types = blade_types;
      ds.period_max = static_cast<int>(p.get_int("type_period_max"));
      ds.candidates = static_cast<int>(p.get_int("type_candidates"));
      ds.delta_max = dmax;
      ds.max_evaluations = problem.max_evaluations;
      ds.algorithm = problem.algorithm;
      // Screening needs only the least stable mode: least_stable_only finds it
      // without iterating every mode (a general pattern costs the full solve).
      CascadeModesSettings screen = settings;
      if (screen.least_stable_only == 0) screen.least_stable_only = 4;
      const auto typed = design::discrete_design(evaluator, ds, screen, verify, run.progress);
      typed_summary << discrete_rows(run, typed, dmax, blade_types, alt.worst_mu, best.verified_mu,
                                     "dmax_" + percent_label(dmax), typed_table);
      const design::TypedCandidate& top = typed.front();
      typed_pattern = {dmax, std::to_string(blade_types) + "_types",
                       design::typed_pattern(top.assignment, top.values), top.verified_mu};
      // The k-type design is a feasible point of the continuous problem
      // (without zero_mean): the continuous optimum is never reported worse.
      if (!problem.zero_mean && top.verified_mu < best.verified_mu) {
        best.start = std::to_string(blade_types) + "-type design " +
                     design::assignment_text(top.assignment) + " (better than every start)";
        best.delta = typed_pattern.delta;
        best.verified_mu = top.verified_mu;
        best.optimiser_mu = top.optimiser_mu;
        if (dmax == delta_max.back())
          best.verified = evaluator.evaluate(best.delta, false, &verify).runs.front();
      }
      table.add_row(
          {results::format_number(dmax),
           std::to_string(blade_types) + " types: assignment " +
               design::assignment_text(top.assignment),
           results::format_number(top.optimiser_mu), results::format_number(top.verified_mu),
           results::format_number(alt.worst_mu),
           results::format_number(
               size_of(design::typed_pattern(top.assignment, top.values), false)),
           results::format_number(size_of(design::typed_pattern(top.assignment, top.values), true)),
           std::to_string(top.evaluations), "discrete",
           results::format_number(
               std::chrono::duration<double>(std::chrono::steady_clock::now() - typed_started)
                   .count())});
    }
    const std::string tag = "dmax_" + percent_label(dmax);
    patterns.push_back({dmax, "optimum", best.delta, best.verified_mu});
    // Alternate of the optimum's size (problem B's optimum is smaller than the bound).
    const double optimum_size = size_of(best.delta, false);
    if (std::abs(optimum_size - dmax) <= 1e-12 * dmax)
      patterns.push_back({dmax, "alternate", alternate, alt.worst_mu});
    else
      patterns.push_back(
          {dmax, "alternate", alternate_pattern(blades, optimum_size),
           evaluator.evaluate(alternate_pattern(blades, optimum_size), false, &verify).worst_mu});
    if (blade_types > 0) patterns.push_back(typed_pattern);
    results::CsvTable pattern;
    pattern.columns = {"blade", "delta", "scale"};
    for (int b = 0; b < blades; ++b)
      pattern.add_row({std::to_string(b), results::format_number(best.delta[b]),
                       results::format_number(1.0 + best.delta[b])});
    run.out.write_text("pattern_" + tag + ".csv", pattern.to_string());
    std::ostringstream title;
    title.precision(4);
    title << "optimum pattern (" << parameter.label() << "), |delta| <= " << percent_label(dmax)
          << " %: worst mu = " << best.verified_mu << " (alternate " << alt.worst_mu << ")";
    plot_pattern(run, "pattern_" + tag, best.delta,
                 alternate_pattern(blades, size_of(best.delta, false)), title.str());
    curve << results::format_number(dmax) << " " << results::format_number(best.verified_mu) << " "
          << results::format_number(alt.worst_mu) << " "
          << results::format_number(size_of(best.delta, false)) << "\n";
    results::Json summary = results::Json::object();
    summary.set("delta_max", dmax);
    summary.set("best_start", best.start);
    summary.set("verified_worst_mu_bar", best.verified_mu);
    summary.set("optimiser_worst_mu_bar", best.optimiser_mu);
    summary.set("alternate_worst_mu_bar", alt.worst_mu);
    summary.set("size_max", size_of(best.delta, false));
    summary.set("size_rms", size_of(best.delta, true));
    summary.set("delta", results::Json::numbers(best.delta));
    run.results.set("optimum_" + tag, std::move(summary));
    if (dmax == delta_max.back()) overall_best = best;
  }
  run.out.write_text("design_runs.csv", table.to_string());
  results::Json cost = results::Json::object();
  cost.set("note",
           "per delta_max: the continuous optimisation (every start and its "
           "verification, and the alternate pattern's run), without the discrete design, "
           "the boundary shift and the robustness");
  cost.set("wall_seconds", results::Json::numbers(design_seconds));
  cost.set("cpu_seconds", results::Json::numbers(design_cpu));
  cost.set("evaluations", evaluator.evaluations());
  run.results.set("cost", std::move(cost));
  if (blade_types > 0) run.out.write_text("discrete_design.csv", typed_table.to_string());
  run.results.set("problem", problem.kind);
  run.results.set("parameter", parameter.label());
  run.results.set("unmistuned_worst_mu_bar", tuned.worst_mu);
  run.results.set("runs", std::move(runs));

  run.out.write_text("margin_vs_delta_max.dat", curve.str());
  std::ostringstream body;
  body << "set title " << plots::study_title("least stable mode against mistuning size", study)
       << "\nset xlabel 'delta_{max} (relative change of " << parameter.label() << ")'\n"
       << "set ylabel 'worst {/Symbol m} (> 0: flutter)'\nset grid\nset key outside right top\n"
       << "plot 'margin_vs_delta_max.dat' using 1:2 with linespoints pt 7 title 'optimum "
          "(verified)', '' using 1:3 with linespoints pt 5 title 'alternate +-delta_{max}', "
       << results::format_number(tuned.worst_mu) << " with lines dt 2 title 'unmistuned', 0 with "
       << "lines lc rgb '#444444' notitle\n";
  auto plot = plots::render(run.out.path(""), "margin_vs_delta_max", body.str());
  if (!plot.rendered) run.progress.report(plot.message);

  // Root locus: unmistuned against the last optimum.
  std::ostringstream locus;
  locus << "# set (0 unmistuned, 1 optimum), mu_bar, nu_bar\n";
  for (const auto& m : tuned.runs.front().modes)
    locus << "0 " << results::format_number(m.summary.mu_bar) << " "
          << results::format_number(m.summary.nu_bar) << "\n";
  for (const auto& m : overall_best.verified.modes)
    locus << "1 " << results::format_number(m.summary.mu_bar) << " "
          << results::format_number(m.summary.nu_bar) << "\n";
  run.out.write_text("root_locus_before_after.dat", locus.str());
  std::ostringstream lb;
  lb << "set title " << plots::quoted("Eigenvalues before and after intentional mistuning")
     << "\nset xlabel 'real part {/Symbol m} (> 0: flutter)'\n"
     << "set ylabel 'imaginary part {/Symbol n} = {/Symbol w}/{/Symbol w}_0'\nset grid\n"
     << "set key outside right top\nset xrange [*<0:0<*]\n"
     << "set arrow from 0, graph 0 to 0, graph 1 nohead lw 2 lc rgb '#444444'\n"
     << "plot 'root_locus_before_after.dat' using ($1==0?$2:1/0):3 with points pt 6 ps 1.3 title "
        "'unmistuned', '' using ($1==1?$2:1/0):3 with points pt 7 ps 1.1 title 'optimum, "
     << "delta_{max} " << percent_label(delta_max.back()) << " %'\n";
  plot = plots::render(run.out.path(""), "root_locus_before_after", lb.str());
  if (!plot.rendered) run.progress.report(plot.message);

  // summary.md: the designs, then what each report adds.
  std::ostringstream md;
  md << "# " << study.name << ": mistuning_design (" << problem.kind << ", " << parameter.label()
     << ")\n\nDesign point " << ops.front().rotor_speed_rad_s << " rad/s, axial Mach "
     << ops.front().axial_mach << "; unmistuned worst mu_bar " << design::short_text(tuned.worst_mu)
     << ". Every mu_bar is a verified full frequency-iterated run of every mode of interest.\n\n"
     << "| delta_max | pattern | worst mu_bar | size max | optimisation cost (s wall, s CPU) |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& pat : patterns) {
    const std::size_t k = static_cast<std::size_t>(
        std::find(delta_max.begin(), delta_max.end(), pat.delta_max) - delta_max.begin());
    md << "| " << percent_label(pat.delta_max) << " % | " << pat.name << " | "
       << design::short_text(pat.verified_mu) << " | "
       << design::short_text(size_of(pat.delta, false)) << " | "
       << (pat.name == "optimum" && k < design_seconds.size()
               ? results::format_number(std::round(design_seconds[k] * 10) / 10) + ", " +
                     results::format_number(std::round(design_cpu[k] * 10) / 10)
               : "")
       << " |\n";
  }
  md << "\n";
  if (blade_types > 0)
    md << "## Discrete design: " << blade_types << " blade types\n\n"
       << "Assignments periodic with a period dividing " << blades << " up to "
       << p.get_int("type_period_max")
       << ", one per class under rotation, screened at evenly spaced values; the "
       << p.get_int("type_candidates")
       << " best (distinct under relabelling) with their values optimised by NLopt "
          "(discrete_design.csv).\n\n"
       << "| delta_max | k | assignments | best assignment | values | worst mu_bar | continuous "
          "optimum | alternate |\n|---|---|---|---|---|---|---|---|\n"
       << typed_summary.str() << "\n";
  const std::vector<double> range = p.get_real_array("boundary_speed_range_rad_s");
  if (!range.empty()) {
    if (range.size() != 2 || !(range[1] > range[0]))
      throw ParameterError("boundary_speed_range_rad_s", "give [min, max] with max > min");
    LineSpec spec;
    spec.over_speed = true;
    spec.fixed = ops.front().axial_mach;
    spec.lo = range[0];
    spec.hi = range[1];
    spec.scan_points = static_cast<int>(p.get_int("boundary_scan_points"));
    spec.tolerance = p.get_real("boundary_tolerance");
    spec.sustained_width = p.get_real("boundary_sustained_width") * (range[1] - range[0]);
    CascadeModesSettings line_settings = settings;
    line_settings.least_stable_only = static_cast<int>(p.get_int("boundary_least_stable_only"));
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    md << design::report_boundary_shift(run, evaluator, patterns, spec, line_settings);
    results::Json c = results::Json::object();
    c.set("wall_seconds",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    c.set("cpu_seconds", cpu_seconds() - c0);
    run.results.set("boundary_shift_cost", std::move(c));
  }
  const std::vector<double> spreads = p.get_real_array("robustness_spreads");
  if (!spreads.empty()) {
    design::ScatterSettings scatter;
    scatter.property = p.get_string("robustness_property");
    if (scatter.property.empty())
      scatter.property = parameter.kind == BladeParameter::Kind::property ? parameter.name : "GJ";
    const auto names = study.structure->property_names();
    if (std::find(names.begin(), names.end(), scatter.property) == names.end())
      throw ParameterError("robustness_property", "property '" + scatter.property +
                                                      "' is not one of the structural model's");
    for (double w : spreads)
      if (!(w >= 0.0 && w <= 0.2))
        throw ParameterError("robustness_spreads", "every spread must be in [0, 0.2]");
    scatter.samples = static_cast<std::size_t>(p.get_int("robustness_samples"));
    scatter.seed = static_cast<std::uint64_t>(p.get_int("robustness_seed"));
    scatter.modes = settings;
    scatter.max_unconverged_fraction = p.get_real("robustness_max_unconverged_fraction");
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    md << design::report_robustness(run, evaluator, patterns, spreads, scatter);
    results::Json c = results::Json::object();
    c.set("wall_seconds",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    c.set("cpu_seconds", cpu_seconds() - c0);
    run.results.set("robustness_cost", std::move(c));
  }
  run.out.write_text("summary.md", md.str());
#endif
}

}  // namespace astromic::analyses
