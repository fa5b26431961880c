// The `mistuning_design` analysis: intentional mistuning by nonlinear
// programming (NLopt, gradient-based, with the eigenvalue sensitivities of
// analyses/sensitivities.hpp as gradients). Problem A (max_margin) maximises
// the stability margin min(-mu_bar) over the modes of interest and operating
// points subject to |delta_b| <= delta_max; problem B (min_mistuning,
// Crawley & Hall 1985) minimises the size of the mistuning subject to
// mu_bar <= -margin. Every optimum is verified by a full frequency-iterated
// run of every mode of interest. docs/theory/sensitivities.md, section 7.
#include <algorithm>
#include <chrono>
#include <cmath>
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

// Per-blade modifications given directly, with the symmetry they have.
class DesignPattern final : public MistuningPattern {
 public:
  DesignPattern(std::vector<BladeModification> mods, MistuningSymmetry symmetry)
      : mods_(std::move(mods)), symmetry_(symmetry) {}
  std::vector<BladeModification> modifications(int) const override { return mods_; }
  MistuningSymmetry symmetry() const override { return symmetry_; }

 private:
  std::vector<BladeModification> mods_;
  MistuningSymmetry symmetry_;
};

// The symmetry of a pattern, to 1e-9: the optimiser's arithmetic leaves
// rounding-level differences between blades that should be equal, and a
// pattern declared general costs the full 168-DOF solve per iteration. A
// pattern within the tolerance is snapped to the exact symmetric one.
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

struct Evaluation {
  double worst_mu = -1e300;  ///< over modes and operating points
  /// Per constraint slot (operating point, then the top modes by mu_bar).
  std::vector<double> mu;
  std::vector<std::vector<double>> gradient;  ///< d mu / d delta_b per slot
  std::vector<CascadeModesResult> runs;       ///< per operating point
};

class Evaluator {
 public:
  Evaluator(model::Study& study, std::vector<OperatingPoint> ops, BladeParameter parameter,
            CascadeModesSettings settings, std::size_t slots, const Progress& progress)
      : progress_(progress),
        study_(study),
        ops_(std::move(ops)),
        parameter_(std::move(parameter)),
        settings_(std::move(settings)),
        slots_(slots) {
    blades_ = study.structure->geometry().blade_count;
    base_ = study.mistuning ? study.mistuning->modifications(blades_)
                            : std::vector<BladeModification>(blades_);
  }

  int blades() const { return blades_; }
  std::size_t constraint_count() const { return slots_ * ops_.size(); }
  int evaluations() const { return evaluations_; }

  std::vector<BladeModification> modifications(const std::vector<double>& delta) const {
    std::vector<BladeModification> mods = base_;
    for (int s = 0; s < blades_; ++s)
      set_parameter_value(mods[s], parameter_, parameter_value(base_[s], parameter_) + delta[s]);
    return mods;
  }

  // A full frequency-iterated run at every operating point; with
  // `gradients`, the sensitivities of the top `slots` modes of each.
  Evaluation evaluate(std::vector<double> delta, bool gradients,
                      const CascadeModesSettings* override_settings = nullptr) {
    ++evaluations_;
    const MistuningSymmetry symmetry = snap_symmetry(delta);
    const auto mods = modifications(delta);
    study_.mistuning = std::make_shared<DesignPattern>(mods, symmetry);
    Evaluation e;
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
          grads[k].resize(blades_);
          for (int b = 0; b < blades_; ++b) grads[k][b] = s.total[0][b].mu;
        });
        for (std::size_t k = 0; k < slots_; ++k) {
          e.mu.push_back(r.modes[picked[k]].summary.mu_bar);
          e.gradient.push_back(std::move(grads[k]));
        }
      }
      e.runs.push_back(std::move(r));
    }
    if (gradients) {
      double largest = 0.0;
      for (double d : delta) largest = std::max(largest, std::abs(d));
      progress_.report("mistuning_design: evaluation " + std::to_string(evaluations_) +
                       ", max |delta| " + std::to_string(largest) + ", worst mu_bar " +
                       std::to_string(e.worst_mu));
    }
    return e;
  }

 private:
  const Progress& progress_;
  model::Study& study_;
  std::vector<OperatingPoint> ops_;
  BladeParameter parameter_;
  CascadeModesSettings settings_;
  std::size_t slots_;
  int blades_ = 0;
  std::vector<BladeModification> base_;
  int evaluations_ = 0;
};

std::vector<double> alternate_pattern(int blades, double size) {
  std::vector<double> d(blades);
  for (int s = 0; s < blades; ++s) d[s] = s % 2 == 0 ? size : -size;
  return d;
}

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

double size_of(const std::vector<double>& d, bool rms) {
  double out = 0.0;
  for (double x : d) out = rms ? out + x * x / d.size() : std::max(out, std::abs(x));
  return rms ? std::sqrt(out) : out;
}

#ifdef ASTROMIC_HAVE_NLOPT

// mu_bar is O(1e-3): the optimiser sees mu / kMuScale.
constexpr double kMuScale = 1e-3;

struct NloptContext {
  Evaluator* evaluator = nullptr;
  std::vector<double> last_x;
  Evaluation last;
  double margin = 0.0;  ///< problem B: mu <= -margin
  int blades = 0;
  bool have = false;
  const Evaluation& at(const std::vector<double>& delta) {
    if (!have || delta != last_x) {
      last = evaluator->evaluate(delta, true);
      last_x = delta;
      have = true;
    }
    return last;
  }
};

// Problem A: x = (delta, t); maximise t subject to mu_i / scale + t <= 0.
void margin_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                        void* data) {
  auto& c = *static_cast<NloptContext*>(data);
  const std::vector<double> delta(x, x + c.blades);
  const Evaluation& e = c.at(delta);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = e.mu[i] / kMuScale + x[n - 1];
    if (grad) {
      for (int b = 0; b < c.blades; ++b) grad[i * n + b] = e.gradient[i][b] / kMuScale;
      grad[i * n + n - 1] = 1.0;
    }
  }
}

// Problem B: x = delta (rms) or (delta, s) (max); mu_i / scale + margin / scale <= 0.
void stability_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                           void* data) {
  auto& c = *static_cast<NloptContext*>(data);
  const std::vector<double> delta(x, x + c.blades);
  const Evaluation& e = c.at(delta);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = (e.mu[i] + c.margin) / kMuScale;
    if (grad) {
      for (unsigned j = 0; j < n; ++j) grad[i * n + j] = 0.0;
      for (int b = 0; b < c.blades; ++b) grad[i * n + b] = e.gradient[i][b] / kMuScale;
    }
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
  NloptContext context;
  context.evaluator = &evaluator;
  context.blades = blades;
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
  body << "set title " << plots::quoted(title) << "\nset xlabel 'blade s (from 0)'\n"
       << "set ylabel 'relative change {/Symbol d}_s'\nset grid y\nset key outside right top\n"
       << "set xrange [-0.5:" << delta.size() - 0.5 << "]\nset style fill solid 0.8\n"
       << "set boxwidth 0.7\n"
       << "plot '" << stem << ".dat' using 1:2 with boxes lc rgb '#1f77b4' title 'optimum', '"
       << stem << ".dat' using 1:3 with points pt 1 ps 1.2 lc rgb '#d62728' title "
       << "'alternate, same size'\n";
  const auto plot = plots::render(run.out.path(""), stem, body.str());
  if (!plot.rendered) run.progress.report(plot.message);
}

// A manufacturing set of k blade types: the pattern's values grouped into k
// levels by one-dimensional k-means (Lloyd's iteration from evenly spaced
// quantiles), each blade getting its level. Deterministic.
std::vector<double> round_to_types(const std::vector<double>& delta, int types) {
  std::vector<double> sorted = delta;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  std::vector<double> level(types);
  for (int k = 0; k < types; ++k)
    level[k] = sorted[std::min(n - 1, static_cast<std::size_t>((k + 0.5) * n / types))];
  std::vector<int> owner(n, 0);
  for (int it = 0; it < 100; ++it) {
    for (std::size_t s = 0; s < n; ++s) {
      int best = 0;
      for (int k = 1; k < types; ++k)
        if (std::abs(delta[s] - level[k]) < std::abs(delta[s] - level[best])) best = k;
      owner[s] = best;
    }
    std::vector<double> sum(types, 0.0);
    std::vector<int> count(types, 0);
    for (std::size_t s = 0; s < n; ++s) {
      sum[owner[s]] += delta[s];
      ++count[owner[s]];
    }
    bool moved = false;
    for (int k = 0; k < types; ++k) {
      if (count[k] == 0) continue;
      const double next = sum[k] / count[k];
      if (next != level[k]) moved = true;
      level[k] = next;
    }
    if (!moved) break;
  }
  std::vector<double> out(n);
  for (std::size_t s = 0; s < n; ++s) out[s] = level[owner[s]];
  return out;
}

std::string percent_label(double x) {
  std::ostringstream s;
  s << std::round(x * 1000.0) / 10.0;
  return s.str();
}

void run_mistuning_design(AnalysisRun& run) {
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
  for (double dmax : delta_max) {
    problem.delta_max = dmax;
    const auto alternate = alternate_pattern(blades, dmax);
    const Evaluation alt = evaluator.evaluate(alternate, false, &verify);
    std::vector<std::pair<std::string, std::vector<double>>> starts;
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
    const std::string tag = "dmax_" + percent_label(dmax);
    if (blade_types > 0) {
      // The continuous optimum rounded to k blade types, verified.
      const std::vector<double> typed = round_to_types(best.delta, blade_types);
      const Evaluation v = evaluator.evaluate(typed, false, &verify);
      results::CsvTable pattern;
      pattern.columns = {"blade", "delta", "scale"};
      for (int b = 0; b < blades; ++b)
        pattern.add_row({std::to_string(b), results::format_number(typed[b]),
                         results::format_number(1.0 + typed[b])});
      run.out.write_text("pattern_" + tag + "_types_" + std::to_string(blade_types) + ".csv",
                         pattern.to_string());
      table.add_row({results::format_number(dmax),
                     best.start + " rounded to " + std::to_string(blade_types) + " types", "",
                     results::format_number(v.worst_mu), results::format_number(alt.worst_mu),
                     results::format_number(size_of(typed, false)),
                     results::format_number(size_of(typed, true)), "0", "rounded", ""});
      results::Json j = results::Json::object();
      j.set("blade_types", blade_types);
      j.set("verified_worst_mu_bar", v.worst_mu);
      j.set("delta", results::Json::numbers(typed));
      run.results.set("typed_" + tag, std::move(j));
    }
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
#endif
}

}  // namespace

AnalysisEntry mistuning_design_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "mistuning_design";
  entry.definition.description =
      "intentional mistuning by gradient-based nonlinear programming (NLopt) with the "
      "eigenvalue sensitivities: max_margin (A) or min_mistuning (B, Crawley & Hall)";
  entry.definition.parameters = mode_settings_parameters();
  auto add = [&](ParameterSpec spec) { entry.definition.parameters.push_back(std::move(spec)); };
  add({"problem",
       ParameterType::string,
       "",
       ParameterValue{std::string("max_margin")},
       {},
       {},
       {"max_margin", "min_mistuning"},
       "max_margin: maximise min(-mu_bar) subject to |delta_b| <= delta_max; min_mistuning: "
       "minimise the size of delta subject to mu_bar <= -margin"});
  add({"parameter",
       ParameterType::string,
       "",
       ParameterValue{std::string("GJ")},
       {},
       {},
       {},
       "the per-blade quantity: a structural property (scale) or frequency:FAMILY"});
  add({"delta_max",
       ParameterType::real_array,
       "1",
       ParameterValue{std::vector<double>{0.05}},
       0.0,
       0.5,
       {},
       "bound on |delta_b| (relative change of the property); one design per value"});
  add({"zero_mean",
       ParameterType::boolean,
       "",
       ParameterValue{false},
       {},
       {},
       {},
       "constrain the mean of delta to zero"});
  add({"margin",
       ParameterType::real,
       "1",
       ParameterValue{0.0},
       -1.0,
       1.0,
       {},
       "min_mistuning: required -mu_bar of every mode of interest"});
  add({"size",
       ParameterType::string,
       "",
       ParameterValue{std::string("max")},
       {},
       {},
       {"max", "rms"},
       "min_mistuning: the size minimised, max |delta_b| or rms"});
  add({"algorithm",
       ParameterType::string,
       "",
       ParameterValue{std::string("LD_SLSQP")},
       {},
       {},
       {"LD_SLSQP", "LD_MMA"},
       "NLopt algorithm (gradient-based)"});
  add({"max_evaluations",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{30}},
       1.0,
       10000.0,
       {},
       "full frequency-iterated evaluations per start"});
  add({"random_starts",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{1}},
       0.0,
       100.0,
       {},
       "random start patterns besides the alternate one(s)"});
  add({"blade_types",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{0}},
       0.0,
       100.0,
       {},
       "k > 0: also the optimum rounded to k blade types (1-D k-means of its values), verified "
       "by a full run; 0: continuous"});
  add({"modes_per_point",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{4}},
       1.0,
       100.0,
       {},
       "least stable modes per operating point that enter as constraints"});
  add({"extra_operating_points",
       ParameterType::real_array,
       "",
       ParameterValue{std::vector<double>{}},
       {},
       {},
       {},
       "further operating points [rotor_speed_rad_s, axial_mach, ...] (pairs)"});
  entry.definition.needs_operating_point = true;
  entry.definition.needs_aero = true;
  entry.run = run_mistuning_design;
  return entry;
}

}  // namespace astromic::analyses
