// Shared internals of the cascade solver plugins: problem validation,
// symmetry checks, the travelling-wave transformation and result assembly.
// Conventions: docs/theory/eigenproblem.md.
#pragma once

#include <Eigen/Core>
#include <astromic/parameters.hpp>
#include <astromic/solver.hpp>
#include <complex>
#include <string>
#include <vector>

#include "cascade_solvers.hpp"
#include "eigen/complex_eigen.hpp"

namespace astromic::cascade_solvers {

/// Degrees of freedom per blade after checking sizes and finiteness of every
/// matrix; throws ParameterError (key "mass", "stiffness", "aero",
/// "blade_count" or "reference_frequency_rad_s") naming the offending entry.
int validated_dof_per_blade(const CascadeProblem& problem);

/// Per phase index, whether the problem's wanted_phases name it (all true
/// when it names none); throws ParameterError for an index outside 0..N-1.
std::vector<bool> wanted_blocks(const CascadeProblem& problem);

/// Empty when all blades are identical within `tolerance`, otherwise why not.
std::string tuned_violation(const CascadeProblem& problem, double tolerance);
/// Empty when N is even and blades s, s+2 are identical within `tolerance`.
std::string alternate_violation(const CascadeProblem& problem, double tolerance);

/// e^{i 2 pi m / N}, with m reduced modulo N first so that large r s stay exact.
std::complex<double> unit_phase(long long m, int blade_count);

/// q_s = sum_r e^{i beta_r s} Y_r, blade-major from phase-major.
Eigen::VectorXcd wave_to_blade(const Eigen::VectorXcd& wave, int blade_count, int dof);

/// Normalises Y (unit 2-norm, largest entry real positive), computes q = E Y.
CascadeEigenpair make_eigenpair(std::complex<double> gamma, Eigen::VectorXcd wave, int blade_count,
                                int dof);

/// Ascending Re(gamma), then Im(gamma): one order for every solver.
void sort_eigenpairs(std::vector<CascadeEigenpair>& pairs);

/// Full wave-coordinate pencil of eq. (15):
///   stiffness = E^-1 K E / omega0^2,  mass = E^-1 M E + A,
/// with block (r, r') of E^-1 K E = (1/N) sum_s e^{i (beta_r' - beta_r) s} K_s.
struct WavePencil {
  Eigen::MatrixXcd stiffness;
  Eigen::MatrixXcd mass;
};
WavePencil wave_pencil(const CascadeProblem& problem, int dof);

struct SolverOptions {
  eigen::GeneralizedMethod method = eigen::GeneralizedMethod::automatic;
  double symmetry_tolerance = kDefaultSymmetryTolerance;
};
/// The descriptor's parameter table: `method`, and `symmetry_tolerance` for
/// solvers that check a symmetry.
std::vector<ParameterSpec> solver_parameter_specs(bool with_symmetry_tolerance);
/// Reads `method` and, when present, `symmetry_tolerance` (defaults otherwise).
SolverOptions read_solver_options(const ParameterSet& parameters);

}  // namespace astromic::cascade_solvers
