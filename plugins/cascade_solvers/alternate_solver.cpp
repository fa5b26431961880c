// Alternate mistuning, K_s = Kbar + (-1)^s dK (same for M) with N even:
// since (-1)^s = e^{i beta_{N/2} s}, block (r, r') of E^-1 K E is
//   Kbar delta_{r r'} + dK delta_{r', r + N/2 (mod N)},
// so phase r couples only with r + N/2 (beta_r + pi) and eq. (15) splits
// into N/2 problems of size 2n:
//   [Kbar dK; dK Kbar]/omega0^2 z = gamma [Mbar + A_r, dM; dM, Mbar + A_{r+N/2}] z.
#include <astromic/errors.hpp>

#include "cascade_solver_common.hpp"
#include "cascade_solvers.hpp"

namespace astromic::cascade_solvers {

std::vector<CascadeEigenpair> solve_alternate(const CascadeProblem& problem,
                                              eigen::GeneralizedMethod method,
                                              double symmetry_tolerance) {
  const int dof = validated_dof_per_blade(problem);
  const std::string violation = alternate_violation(problem, symmetry_tolerance);
  if (!violation.empty()) {
    throw DomainError(
        "alternate_solver needs blades 0, 2, 4, ... identical and 1, 3, 5, ... "
        "identical: " +
        violation + "; use general_solver");
  }
  const int n_blades = problem.blade_count;
  const int half = n_blades / 2;
  const double inverse_omega0_squared =
      1.0 / (problem.reference_frequency_rad_s * problem.reference_frequency_rad_s);
  const Eigen::MatrixXcd& k_even = problem.stiffness[0];
  const Eigen::MatrixXcd& k_odd = problem.stiffness[1];
  const Eigen::MatrixXcd m_even = problem.mass[0].cast<std::complex<double>>();
  const Eigen::MatrixXcd m_odd = problem.mass[1].cast<std::complex<double>>();
  const Eigen::MatrixXcd k_mean = 0.5 * (k_even + k_odd) * inverse_omega0_squared;
  const Eigen::MatrixXcd k_split = 0.5 * (k_even - k_odd) * inverse_omega0_squared;
  const Eigen::MatrixXcd m_mean = 0.5 * (m_even + m_odd);
  const Eigen::MatrixXcd m_split = 0.5 * (m_even - m_odd);

  Eigen::MatrixXcd stiffness(2 * dof, 2 * dof);
  stiffness << k_mean, k_split, k_split, k_mean;
  std::vector<CascadeEigenpair> pairs;
  pairs.reserve(static_cast<std::size_t>(n_blades) * static_cast<std::size_t>(dof));
  const std::vector<bool> wanted = wanted_blocks(problem);
  for (int r = 0; r < half; ++r) {
    const int partner = r + half;
    if (!wanted[static_cast<std::size_t>(r)] && !wanted[static_cast<std::size_t>(partner)])
      continue;
    Eigen::MatrixXcd mass(2 * dof, 2 * dof);
    mass << m_mean + problem.aero[static_cast<std::size_t>(r)], m_split, m_split,
        m_mean + problem.aero[static_cast<std::size_t>(partner)];
    const eigen::GeneralizedEigenResult result = eigen::solve_generalized(stiffness, mass, method);
    for (int j = 0; j < 2 * dof; ++j) {
      Eigen::VectorXcd wave = Eigen::VectorXcd::Zero(static_cast<Eigen::Index>(n_blades) * dof);
      wave.segment(static_cast<Eigen::Index>(r) * dof, dof) = result.eigenvectors.col(j).head(dof);
      wave.segment(static_cast<Eigen::Index>(partner) * dof, dof) =
          result.eigenvectors.col(j).tail(dof);
      pairs.push_back(make_eigenpair(result.eigenvalues(j), std::move(wave), n_blades, dof));
    }
  }
  sort_eigenpairs(pairs);
  return pairs;
}

AlternateCascadeSolver::AlternateCascadeSolver(eigen::GeneralizedMethod method,
                                               double symmetry_tolerance)
    : method_(method), symmetry_tolerance_(symmetry_tolerance) {}

bool AlternateCascadeSolver::supports(MistuningSymmetry symmetry) const {
  return symmetry == MistuningSymmetry::tuned || symmetry == MistuningSymmetry::alternate;
}

std::vector<CascadeEigenpair> AlternateCascadeSolver::solve(const CascadeProblem& problem) const {
  return solve_alternate(problem, method_, symmetry_tolerance_);
}

namespace {
Plugin* create_alternate(const ParameterSet& parameters) {
  const SolverOptions options = read_solver_options(parameters);
  return new AlternateCascadeSolver(options.method, options.symmetry_tolerance);
}
}  // namespace

const PluginEntry& alternate_solver_entry() {
  static const PluginEntry entry{
      PluginDescriptor{"alternate_solver", PluginKind::solver, "1.0.0",
                       "alternate mistuning (N even): N/2 coupled 2n x 2n problems pairing beta "
                       "and beta + pi",
                       solver_parameter_specs(true)},
      &create_alternate};
  return entry;
}

}  // namespace astromic::cascade_solvers
