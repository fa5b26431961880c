// A manufacturing set of k blade types as a constraint of problem A: every
// blade takes one of k GJ (or other parameter) values. The design is the
// assignment and the k values: the assignments (periodic ones, one per
// symmetry class) are enumerated and screened by full runs, and the values
// of the best few are optimised by NLopt, each optimum verified by a full
// run of every mode of interest. docs/theory/sensitivities.md, section 7.
#include <algorithm>
#include <numeric>
#include <set>

#include "analyses/mistuning_design.hpp"

#ifdef ASTROMIC_HAVE_NLOPT
#include <nlopt.hpp>
#endif

namespace astromic::analyses::design {

namespace {

// The smallest member of the assignment's class under rotation and (with
// `relabel`) relabelling: each image renamed in order of first appearance,
// which is the smallest relabelling of that image. Reflection (s -> -s) is
// not a symmetry: it maps IBPA beta to -beta, and a staggered cascade's
// aerodynamics differ for forward and backward travelling waves.
std::vector<int> canonical(const std::vector<int>& a, int types, bool relabel) {
  const std::size_t n = a.size();
  std::vector<int> best;
  std::vector<int> image(n), label(static_cast<std::size_t>(types));
  for (std::size_t shift = 0; shift < n; ++shift) {
    std::fill(label.begin(), label.end(), -1);
    int next = 0;
    for (std::size_t s = 0; s < n; ++s) {
      const int t = a[(s + shift) % n];
      int& l = label[static_cast<std::size_t>(t)];
      if (l < 0) l = next++;
      image[s] = relabel ? l : t;
    }
    if (best.empty() || image < best) best = image;
  }
  return best;
}

}  // namespace

int period_of(const std::vector<int>& a) {
  const std::size_t n = a.size();
  for (std::size_t p = 1; p < n; ++p) {
    if (n % p != 0) continue;
    bool periodic = true;
    for (std::size_t s = p; s < n && periodic; ++s) periodic = a[s] == a[s - p];
    if (periodic) return static_cast<int>(p);
  }
  return static_cast<int>(n);
}

std::vector<int> canonical_assignment(const std::vector<int>& a, int types, bool relabel) {
  return canonical(a, types, relabel);
}

std::vector<std::vector<int>> type_assignments(int blades, int types, int period_max,
                                               bool relabel) {
  if (types < 1 || types > 9) throw ParameterError("blade_types", "blade_types must be in [1, 9]");
  std::set<std::vector<int>> classes;
  for (int p = 1; p <= std::min(blades, period_max); ++p) {
    if (blades % p != 0) continue;
    std::vector<int> word(static_cast<std::size_t>(p), 0);
    for (;;) {
      std::vector<int> full(static_cast<std::size_t>(blades));
      for (int s = 0; s < blades; ++s)
        full[static_cast<std::size_t>(s)] = word[static_cast<std::size_t>(s % p)];
      std::vector<bool> used(static_cast<std::size_t>(types), false);
      for (int t : full) used[static_cast<std::size_t>(t)] = true;
      if (std::all_of(used.begin(), used.end(), [](bool u) { return u; }))
        classes.insert(canonical(full, types, relabel));
      // Next word (base-k counter).
      int i = 0;
      while (i < p && ++word[static_cast<std::size_t>(i)] == types)
        word[static_cast<std::size_t>(i++)] = 0;
      if (i == p) break;
    }
  }
  std::vector<std::vector<int>> out(classes.begin(), classes.end());
  std::stable_sort(out.begin(), out.end(),
                   [](const std::vector<int>& x, const std::vector<int>& y) {
                     return period_of(x) < period_of(y);
                   });
  return out;
}

std::string assignment_text(const std::vector<int>& a) {
  std::string s;
  for (int t : a) s += static_cast<char>('0' + t);
  return s;
}

std::vector<double> typed_pattern(const std::vector<int>& a, const std::vector<double>& values) {
  std::vector<double> d(a.size());
  for (std::size_t s = 0; s < a.size(); ++s) d[s] = values[static_cast<std::size_t>(a[s])];
  return d;
}

std::vector<double> screening_values(int types, double delta_max) {
  std::vector<double> v(static_cast<std::size_t>(types));
  for (int t = 0; t < types; ++t)
    v[static_cast<std::size_t>(t)] =
        types == 1 ? delta_max : delta_max * (1.0 - 2.0 * t / static_cast<double>(types - 1));
  return v;
}

#ifdef ASTROMIC_HAVE_NLOPT

std::vector<double> ConstraintContext::pattern(const double* x) const {
  const std::vector<double> values(x, x + variables);
  return assignment.empty() ? values : typed_pattern(assignment, values);
}

const Evaluation& ConstraintContext::at(const double* x) {
  const std::vector<double> values(x, x + variables);
  if (!have_ || values != last_x_) {
    last_ = evaluator->evaluate(pattern(x), true);
    last_x_ = values;
    have_ = true;
  }
  return last_;
}

void ConstraintContext::gradient_row(const Evaluation& e, unsigned i, unsigned n,
                                     double* grad) const {
  for (unsigned j = 0; j < n; ++j) grad[i * n + j] = 0.0;
  for (std::size_t b = 0; b < e.gradient[i].size(); ++b) {
    const unsigned j =
        assignment.empty() ? static_cast<unsigned>(b) : static_cast<unsigned>(assignment[b]);
    grad[i * n + j] += e.gradient[i][b] / kMuScale;
  }
}

void margin_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                        void* data) {
  auto& c = *static_cast<ConstraintContext*>(data);
  const Evaluation& e = c.at(x);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = e.mu[i] / kMuScale + x[n - 1];
    if (!grad) continue;
    c.gradient_row(e, i, n, grad);
    grad[i * n + n - 1] = 1.0;
  }
}

namespace {

double maximise_t(unsigned n, const double* x, double* grad, void*) {
  if (grad) {
    for (unsigned j = 0; j < n; ++j) grad[j] = 0.0;
    grad[n - 1] = 1.0;
  }
  return x[n - 1];
}

void optimise_values(Evaluator& evaluator, const DiscreteSettings& s, TypedCandidate& c) {
  ConstraintContext context;
  context.evaluator = &evaluator;
  context.assignment = c.assignment;
  context.variables = s.types;
  const int before = evaluator.evaluations();
  const unsigned n = static_cast<unsigned>(s.types + 1);
  nlopt::opt opt(s.algorithm == "LD_MMA" ? nlopt::LD_MMA : nlopt::LD_SLSQP, n);
  std::vector<double> lower(n, -s.delta_max), upper(n, s.delta_max);
  lower[n - 1] = -1e3;
  upper[n - 1] = 1e3;
  std::vector<double> x = c.values;
  x.push_back(-context.at(c.values).worst_mu / kMuScale);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_max_objective(maximise_t, nullptr);
  opt.add_inequality_mconstraint(margin_constraints, &context,
                                 std::vector<double>(evaluator.constraint_count(), 1e-6));
  opt.set_xtol_abs(1e-4 * s.delta_max);
  opt.set_ftol_abs(1e-4);
  opt.set_maxeval(s.max_evaluations);
  double value = 0.0;
  try {
    const nlopt::result status = opt.optimize(x, value);
    c.status = status == nlopt::MAXEVAL_REACHED ? "max_evaluations" : "converged";
  } catch (const nlopt::roundoff_limited&) {
    c.status = "roundoff_limited";
  } catch (const std::runtime_error& error) {
    if (dynamic_cast<const ConvergenceError*>(&error)) throw;
    c.status = std::string("nlopt failure: ") + error.what();
  }
  const std::vector<double> values(x.begin(), x.begin() + s.types);
  // NLopt may return a point it evaluated before its last (better) one:
  // keep the screening values when the optimiser ended worse than them.
  if (context.at(values).worst_mu <= c.screened_mu) {
    c.values = values;
    c.optimiser_mu = context.at(values).worst_mu;
  } else {
    c.optimiser_mu = c.screened_mu;
    c.status += " (kept the screening values)";
  }
  c.optimised = true;
  c.evaluations = evaluator.evaluations() - before;
}

}  // namespace

std::vector<TypedCandidate> discrete_design(Evaluator& evaluator, const DiscreteSettings& s,
                                            const CascadeModesSettings& screen,
                                            const CascadeModesSettings& verify,
                                            const Progress& progress) {
  const auto assignments = type_assignments(evaluator.blades(), s.types, s.period_max, false);
  if (assignments.empty())
    throw ParameterError("blade_types", "no assignment of " + std::to_string(s.types) +
                                            " types with a period <= type_period_max");
  std::vector<TypedCandidate> out;
  const std::vector<double> start = screening_values(s.types, s.delta_max);
  for (std::size_t i = 0; i < assignments.size(); ++i) {
    TypedCandidate c;
    c.assignment = assignments[i];
    c.period = period_of(c.assignment);
    c.values = start;
    c.screened_mu = evaluator.evaluate(typed_pattern(c.assignment, start), false, &screen).worst_mu;
    progress.step("mistuning_design: " + std::to_string(s.types) + " blade types, screening",
                  static_cast<long>(i + 1), static_cast<long>(assignments.size()));
    out.push_back(std::move(c));
  }
  std::stable_sort(out.begin(), out.end(), [](const TypedCandidate& a, const TypedCandidate& b) {
    return a.screened_mu < b.screened_mu;
  });
  // The best screened assignment of each relabelling class is a candidate
  // (relabelled, it is the same design once its values are optimised).
  std::size_t optimised = 0;
  std::set<std::vector<int>> designs;
  for (std::size_t i = 0; i < out.size() && optimised < static_cast<std::size_t>(s.candidates); ++i)
    if (designs.insert(canonical(out[i].assignment, s.types, true)).second)
      std::swap(out[i], out[optimised++]);
  std::stable_sort(out.begin() + static_cast<std::ptrdiff_t>(optimised), out.end(),
                   [](const TypedCandidate& a, const TypedCandidate& b) {
                     return a.screened_mu < b.screened_mu;
                   });
  for (std::size_t i = 0; i < optimised; ++i) {
    progress.report("mistuning_design: optimising the values of assignment " +
                    assignment_text(out[i].assignment));
    optimise_values(evaluator, s, out[i]);
    out[i].verified_mu =
        evaluator.evaluate(typed_pattern(out[i].assignment, out[i].values), false, &verify)
            .worst_mu;
  }
  std::stable_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(optimised),
                   [](const TypedCandidate& a, const TypedCandidate& b) {
                     return a.verified_mu < b.verified_mu;
                   });
  return out;
}

#else

std::vector<TypedCandidate> discrete_design(Evaluator&, const DiscreteSettings&,
                                            const CascadeModesSettings&,
                                            const CascadeModesSettings&, const Progress&) {
  throw DomainError("mistuning_design: built without NLopt (libnlopt-cxx-dev)");
}

#endif  // ASTROMIC_HAVE_NLOPT

}  // namespace astromic::analyses::design
