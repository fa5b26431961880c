// Mode bookkeeping shared by the analyses: in-vacuo modes of one blade,
// family fractions, and the summary of a cascade eigenpair (Kaza & Kielb
// eq. 17: i sqrt(gamma) = mu_bar + i nu_bar, flutter when mu_bar > 0).
#pragma once

#include <Eigen/Core>
#include <array>
#include <astromic/solver.hpp>
#include <astromic/structural_model.hpp>
#include <complex>
#include <string>
#include <vector>

namespace astromic::analyses {

struct InVacuoModes {
  Eigen::VectorXd omega_rad_s;                         ///< ascending
  Eigen::MatrixXd shapes;                              ///< columns, mass-normalised
  std::vector<std::array<double, 3>> family_fraction;  ///< by ModeFamily, sums to 1
};

/// Undamped natural modes: Re(K) (symmetrised) phi = omega^2 M phi.
InVacuoModes in_vacuo_modes(const BladeMatrices& blade);

/// Kinetic-energy fractions (flap, edge, torsion) of one blade's motion q.
std::array<double, 3> family_fractions(const BladeMatrices& blade, const Eigen::VectorXcd& q);
ModeFamily dominant_family(const std::array<double, 3>& fractions);

/// Labels "1F", "2F", "1E", "1T": order within the dominant family, by
/// ascending frequency.
std::vector<std::string> family_labels(const InVacuoModes& modes);

/// One cascade eigenvalue in the paper's terms.
struct EigenSummary {
  std::complex<double> gamma;
  double mu_bar = 0.0;  ///< real part of i sqrt(gamma); > 0 is flutter
  double nu_bar = 0.0;  ///< imaginary part: omega / omega0
  double frequency_hz = 0.0;
  double damping_ratio = 0.0;  ///< -mu_bar / |i sqrt(gamma)|
  int ibpa_index = 0;          ///< dominant phase index r
  double ibpa_deg = 0.0;       ///< 360 r / N, in [0, 360)
  ModeFamily family = ModeFamily::torsion;
  std::array<double, 3> family_fraction{};
  std::vector<double> blade_participation;  ///< per blade, max 1
  Eigen::VectorXcd blade_coordinates;       ///< the eigenvector q, blade-major (mode shapes)
};

/// sqrt(gamma) on the branch with non-negative real part (nu_bar >= 0).
std::complex<double> root_of_gamma(std::complex<double> gamma);

EigenSummary summarize(const CascadeEigenpair& pair, const CascadeProblem& problem,
                       const std::vector<BladeMatrices>& blades);

}  // namespace astromic::analyses
