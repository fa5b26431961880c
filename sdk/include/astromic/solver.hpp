// Cascade eigensolver interface.
//
// Physical coordinates of blade s (0..N-1): q_s. Travelling-wave coordinates
// Y_r with interblade phase angle beta_r = 2 pi r / N:  q_s = sum_r e^{i beta_r s} Y_r.
// The problem (Kaza & Kielb eq. 15) is
//   (E^-1 K E / omega0^2) Y = gamma (E^-1 M E + A) Y,   gamma = (omega/omega0)^2,
// with A block-diagonal: block r is the aero matrix at beta_r.
#pragma once

#include <Eigen/Core>
#include <astromic/mistuning_pattern.hpp>
#include <astromic/plugin_base.hpp>
#include <complex>
#include <vector>

namespace astromic {

struct CascadeProblem {
  int blade_count = 1;
  double reference_frequency_rad_s = 1.0;   ///< omega0
  std::vector<Eigen::MatrixXd> mass;        ///< per blade, n x n
  std::vector<Eigen::MatrixXcd> stiffness;  ///< per blade, n x n
  std::vector<Eigen::MatrixXcd> aero;       ///< per phase index r, n x n
  MistuningSymmetry symmetry = MistuningSymmetry::general;
  /// SDK 0.4. Phase indices whose eigenpairs are wanted (empty: all). A
  /// solver whose problem splits into independent blocks (tuned: one phase;
  /// alternate: r and r + N/2) may return only the blocks holding one of
  /// them; the others' aero blocks may then be left zero. A solver that does
  /// not split ignores it.
  std::vector<int> wanted_phases;
};

struct CascadeEigenpair {
  std::complex<double> gamma;          ///< (omega/omega0)^2
  Eigen::VectorXcd wave_coordinates;   ///< Y, phase-major: [Y_0; Y_1; ...], unit 2-norm
  Eigen::VectorXcd blade_coordinates;  ///< q, blade-major: [q_0; q_1; ...]
};

class ASTROMIC_SDK_API CascadeSolver : public Plugin {
 public:
  ~CascadeSolver() override;
  PluginKind kind() const final { return PluginKind::solver; }
  /// True when the solver's result is exact for problems of this symmetry.
  virtual bool supports(MistuningSymmetry symmetry) const = 0;
  /// All eigenpairs. Throws ConvergenceError when the eigensolver fails.
  virtual std::vector<CascadeEigenpair> solve(const CascadeProblem& problem) const = 0;
};

}  // namespace astromic
