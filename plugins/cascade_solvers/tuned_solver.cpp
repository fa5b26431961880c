// Tuned cascade: E^-1 K E and E^-1 M E are block diagonal (every blade has
// K_0, M_0), so eq. (15) splits into one n x n problem per phase index r and
// each eigenvector is a single travelling wave, Y = e_r (x) y.
#include <astromic/errors.hpp>

#include "cascade_solver_common.hpp"
#include "cascade_solvers.hpp"

namespace astromic::cascade_solvers {

std::vector<CascadeEigenpair> solve_tuned(const CascadeProblem& problem,
                                          eigen::GeneralizedMethod method,
                                          double symmetry_tolerance) {
  const int dof = validated_dof_per_blade(problem);
  const std::string violation = tuned_violation(problem, symmetry_tolerance);
  if (!violation.empty()) {
    throw DomainError("tuned_solver needs identical blades: " + violation +
                      "; use alternate_solver or general_solver");
  }
  const int n_blades = problem.blade_count;
  const double omega0 = problem.reference_frequency_rad_s;
  const Eigen::MatrixXcd stiffness = problem.stiffness.front() / (omega0 * omega0);
  const Eigen::MatrixXcd mass = problem.mass.front().cast<std::complex<double>>();
  std::vector<CascadeEigenpair> pairs;
  pairs.reserve(static_cast<std::size_t>(n_blades) * static_cast<std::size_t>(dof));
  const std::vector<bool> wanted = wanted_blocks(problem);
  for (int r = 0; r < n_blades; ++r) {
    if (!wanted[static_cast<std::size_t>(r)]) continue;
    const eigen::GeneralizedEigenResult result = eigen::solve_generalized(
        stiffness, mass + problem.aero[static_cast<std::size_t>(r)], method);
    for (int j = 0; j < dof; ++j) {
      Eigen::VectorXcd wave = Eigen::VectorXcd::Zero(static_cast<Eigen::Index>(n_blades) * dof);
      wave.segment(static_cast<Eigen::Index>(r) * dof, dof) = result.eigenvectors.col(j);
      pairs.push_back(make_eigenpair(result.eigenvalues(j), std::move(wave), n_blades, dof));
    }
  }
  sort_eigenpairs(pairs);
  return pairs;
}

TunedCascadeSolver::TunedCascadeSolver(eigen::GeneralizedMethod method, double symmetry_tolerance)
    : method_(method), symmetry_tolerance_(symmetry_tolerance) {}

bool TunedCascadeSolver::supports(MistuningSymmetry symmetry) const {
  return symmetry == MistuningSymmetry::tuned;
}

std::vector<CascadeEigenpair> TunedCascadeSolver::solve(const CascadeProblem& problem) const {
  return solve_tuned(problem, method_, symmetry_tolerance_);
}

namespace {
Plugin* create_tuned(const ParameterSet& parameters) {
  const SolverOptions options = read_solver_options(parameters);
  return new TunedCascadeSolver(options.method, options.symmetry_tolerance);
}
}  // namespace

const PluginEntry& tuned_solver_entry() {
  static const PluginEntry entry{
      PluginDescriptor{"tuned_solver", PluginKind::solver, "1.0.0",
                       "tuned cascade: N independent n x n travelling-wave eigenproblems",
                       solver_parameter_specs(true)},
      &create_tuned};
  return entry;
}

}  // namespace astromic::cascade_solvers
