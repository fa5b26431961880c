// Galerkin discretisation of Kaza & Kielb's coupled bending-bending-torsion
// equations (14a-c) for one rotating, pretwisted, nonuniform blade
// (derivation: docs/theory/beam.md).
//
// Generalized coordinates, in this order:
//   flap  j = 1..Nf : u / b_R = sum q_j W_j  (u: displacement along the rotation axis)
//   edge  j = 1..Ne : w / b_R = sum q_j W_j  (w: displacement in the plane of rotation)
//   torsion j = 1..Nt: alpha = sum q_j A_j   (rad, leading edge up)
// Mass in kg m^2, stiffness in N m per unit q^2 (dimensionless q), so that
// K q = omega^2 (M + A) q with omega in rad/s.
#pragma once

#include <Eigen/Core>
#include <array>
#include <astromic/structural_model.hpp>
#include <string>
#include <vector>

#include "beam_galerkin/blade_definition.hpp"

namespace astromic::beam {

struct BeamOptions {
  int flap_modes = 2;         ///< cantilever functions for u (1..10)
  int edge_modes = 2;         ///< cantilever functions for w (1..10)
  int torsion_modes = 2;      ///< torsion functions for alpha (1..10)
  int quadrature_points = 8;  ///< Gauss-Legendre points along the span (= strips)
  double damping_flap = 0.0;  ///< structural damping ratio zeta, default per family
  double damping_edge = 0.0;
  double damping_torsion = 0.0;
};

/// Sectional properties that BladeModification::property_scale may scale.
enum class SectionProperty { EIxx, EIzz, GJ, EA, EB1, EB2, m, e, eA, kA, km1, km2 };
inline constexpr int kSectionPropertyCount = 12;

class BeamModel {
 public:
  /// Throws astromic::ParameterError for an invalid blade or options.
  BeamModel(const BladeDefinition& blade, const BeamOptions& options);

  /// Matrices at rotor speed Omega. Thread-safe; cost is a weighted sum of
  /// precomputed matrices. Throws astromic::ParameterError for unknown
  /// property or family names or invalid scale factors.
  astromic::BladeMatrices assemble(double rotor_speed_rad_s,
                                   const astromic::BladeModification& modification = {}) const;

  astromic::BladeGeometry geometry() const;
  /// The Galerkin functions along the span, resolved normal to / along the
  /// local chord like the strips' plunge (h = u sin xi + w cos xi, g = u
  /// cos xi - w sin xi). Throws ParameterError for a fraction outside [0, 1].
  astromic::ModeShapeBasis shape_basis(const std::vector<double>& span_fractions) const;
  /// "EIxx", "EIzz", "GJ", "EA", "EB1", "EB2", "m", "e", "eA", "kA", "km1", "km2".
  static const std::vector<std::string>& property_names();

  int dof_count() const { return static_cast<int>(dofs_.size()); }
  const std::vector<astromic::DofInfo>& dofs() const { return dofs_; }
  const BladeSections& sections() const { return sections_; }
  const BeamOptions& options() const { return options_; }

 private:
  enum class Target { mass, elastic, rotational, family_flap, family_edge, family_torsion };
  struct Term {
    Target target;
    std::array<int, kSectionPropertyCount> exponents;
    Eigen::MatrixXd matrix;
  };
  Term& term(Target target, std::array<int, kSectionPropertyCount> exponents);
  void build();

  BladeSections sections_;
  BeamOptions options_;
  std::vector<astromic::DofInfo> dofs_;
  std::vector<Term> terms_;
  std::vector<astromic::StripStation> strips_;
};

/// Validates mode counts, quadrature points and damping ratios.
void validate_beam_options(const BeamOptions& options);

}  // namespace astromic::beam
