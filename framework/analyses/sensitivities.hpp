// Eigenvalue sensitivities of the cascade problem (docs/theory/sensitivities.md):
// derivatives of gamma, mu_bar and nu_bar of one mode with respect to each
// blade's properties, by first-order perturbation with the mode's left and
// right eigenvectors, at fixed aero frequency and along the frequency
// iteration; and, for a tuned cascade, the second-order term of a mistuning
// pattern (the quadratic form built from the coupling of travelling waves
// beta_r and beta_r + 2 pi m / N).
#pragma once

#include <Eigen/Core>
#include <astromic/astromic.hpp>
#include <complex>
#include <map>
#include <string>
#include <vector>

#include "model/frequency_iteration.hpp"
#include "model/study.hpp"

namespace astromic::analyses {

/// A per-blade quantity the derivatives are taken with respect to.
struct BladeParameter {
  enum class Kind {
    property,   ///< BladeModification::property_scale[name] (e.g. "GJ"), default 1
    frequency,  ///< BladeModification::frequency_scale[name] (family), default 1
    damping,    ///< BladeModification::damping_ratio[name] (family)
  };
  Kind kind = Kind::property;
  std::string name;
  /// "GJ", "frequency:torsion", "damping:torsion" (the form parse accepts).
  std::string label() const;
};

/// "NAME" (a structural property scale), "frequency:FAMILY" or
/// "damping:FAMILY". Throws ParameterError(key) for a malformed entry.
BladeParameter parse_blade_parameter(const std::string& text, const std::string& key);

/// The parameter's value in a modification: a scale defaults to 1; a damping
/// ratio not set by the modification is reported as 0 (the derivative does
/// not depend on it: K is linear in zeta).
double parameter_value(const BladeModification& mod, const BladeParameter& p);
void set_parameter_value(BladeModification& mod, const BladeParameter& p, double value);

/// d M_s / dp and d K_s / dp (and the second derivatives) of one blade, by
/// central differences of the structural model's own assembly. Exact to
/// rounding for properties that enter the matrices linearly (GJ, EI, zeta).
struct BladeMatrixDerivative {
  Eigen::MatrixXd mass, mass2;
  Eigen::MatrixXcd stiffness, stiffness2;
};

/// Derivatives for every blade of a cascade and every parameter, assembled
/// once per distinct modification. Throws DomainError when a parameter
/// changes the strip kinematics (the aero matrices would then depend on it,
/// which the perturbation formula here does not include).
class BladeDerivatives {
 public:
  BladeDerivatives(const StructuralModel& structure, const OperatingPoint& op,
                   const std::vector<BladeModification>& mods,
                   const std::vector<BladeParameter>& parameters, double relative_step = 1e-4);
  /// [parameter][blade]
  const BladeMatrixDerivative& at(std::size_t parameter, std::size_t blade) const {
    return derivative_[parameter][blade];
  }
  std::size_t parameter_count() const { return derivative_.size(); }

 private:
  std::vector<std::vector<BladeMatrixDerivative>> derivative_;
};

/// d(mu_bar), d(nu_bar) from d(gamma) at gamma: i sqrt(gamma) = mu + i nu.
struct MuNu {
  double mu = 0.0, nu = 0.0;
};
MuNu mu_nu_change(std::complex<double> gamma, std::complex<double> dgamma);

/// Phase indices the mode's eigenvector lives on: its dominant phase
/// (tuned), that phase and its partner r + N/2 (alternate), all (general).
std::vector<int> mode_phases(const CascadeEigenpair& pair, MistuningSymmetry symmetry, int blades,
                             Eigen::Index dofs);

/// The cascade pencil (Kt - gamma Bt) Y = 0 of eq. (15), restricted to the
/// travelling waves `phases` (exact for the tuned and alternate block
/// structure, the whole problem for general mistuning), with the mode's right
/// and left eigenvectors.
struct ModePencil {
  std::vector<int> phases;
  Eigen::MatrixXcd stiffness;  ///< Kt = E^-1 K E / omega0^2 on `phases`
  Eigen::MatrixXcd mass;       ///< E^-1 M E on `phases`
  Eigen::MatrixXcd aero;       ///< blockdiag(A_r) on `phases`
  std::complex<double> gamma;
  Eigen::VectorXcd right, left;  ///< Y and w: (Kt - gamma Bt) Y = 0, w^H (Kt - gamma Bt) = 0
  /// Blade coordinates q = E Y and p = E w of the two eigenvectors.
  Eigen::VectorXcd right_blades, left_blades;
  std::complex<double> denominator;  ///< w^H (E^-1 M E + A) Y
};

/// Builds the pencil at aero frequency omega_aero and computes both
/// eigenvectors by inverse iteration from the solver's eigenpair.
ModePencil mode_pencil(const model::Study& study, const OperatingPoint& op,
                       const model::AssembledCascade& cascade, double omega0_rad_s,
                       const CascadeEigenpair& pair, double omega_aero_rad_s);

struct ModeSensitivity {
  std::complex<double> gamma;
  double mu_bar = 0.0, nu_bar = 0.0;
  double omega_aero_rad_s = 0.0;
  /// d gamma / d omega_aero at fixed properties (per rad/s), from the change
  /// of the aerodynamics with the reduced frequency.
  std::complex<double> dgamma_domega_aero;
  /// 1 - omega0 d nu / d omega_aero: the fixed point omega_a = omega0 nu(omega_a)
  /// moves by d omega_a / dp = omega0 (d nu / dp) / feedback.
  double frequency_feedback = 1.0;
  /// [parameter][blade]: at fixed aero frequency (fixed reduced frequency of
  /// every strip) and total (along the converged frequency iteration).
  std::vector<std::vector<std::complex<double>>> dgamma_fixed, dgamma_total;
  std::vector<std::vector<MuNu>> fixed, total;
};

/// First-order sensitivities of one converged mode (pair at omega_aero).
/// `frequency_iteration` false: total = fixed (the analysis ran without it).
ModeSensitivity mode_sensitivity(const model::Study& study, const OperatingPoint& op,
                                 const model::AssembledCascade& cascade,
                                 const BladeDerivatives& derivatives, double omega0_rad_s,
                                 const CascadeEigenpair& pair, double omega_aero_rad_s,
                                 bool frequency_iteration, double frequency_step = 1e-4);

/// Second-order change of one eigenvalue of a TUNED cascade under a pattern
/// delta_s of one parameter (blade s's value p_s = p_0 + delta_s):
///   Delta gamma = g1 mean(delta) + sum_m c_m |dhat_m|^2 + c_sq mean(delta^2) + O(delta^3),
///   dhat_m = (1/N) sum_s e^{-i 2 pi m s / N} delta_s,
/// at fixed aero frequency. For a zero-mean pattern the first-order term
/// vanishes and the quadratic form is the whole leading change; the
/// frequency iteration then multiplies it by the same feedback as the first
/// order (`with_iteration`).
struct SecondOrderModel {
  std::complex<double> gamma;
  int phase = 0;  ///< r of the tuned mode
  std::complex<double> g1;
  std::vector<std::complex<double>> c;  ///< c_m, m = 0 .. N-1
  std::complex<double> c_sq;
  std::complex<double> dgamma_domega_aero;
  double frequency_feedback = 1.0;
  double omega0_rad_s = 0.0;
  /// Predicted Delta gamma (fixed aero frequency) and Delta(mu, nu) (with the
  /// frequency feedback when with_iteration).
  std::complex<double> dgamma_fixed(const std::vector<double>& delta) const;
  MuNu change(const std::vector<double>& delta, bool with_iteration) const;
};

SecondOrderModel second_order_model(const model::Study& study, const OperatingPoint& op,
                                    const model::AssembledCascade& cascade,
                                    const BladeDerivatives& derivatives, std::size_t parameter,
                                    double omega0_rad_s, const CascadeEigenpair& pair,
                                    double omega_aero_rad_s, double frequency_step = 1e-4);

}  // namespace astromic::analyses
