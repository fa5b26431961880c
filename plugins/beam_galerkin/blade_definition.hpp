// Blade definition shared by structural plugins: the reference quantities of
// Kaza & Kielb's Table II and a spanwise table of nondimensional sectional
// properties (Table I), plus the pretwist law. Parsed from the keys of a
// `[structure.blade]` table (configs/nasa_fan/blade.toml).
//
// Nondimensionalisation (seed paper, Appendix B): EIxx, EIzz by E Ixx0; GJ by
// G J0; EA by E A0; m by m0 = rho_m A0; e, eA, kA and the semichord by b_R;
// km1, km2 by km0 = r_alpha0 b_R; EB1 by G J0 L^2; EB2 by G J0 L; span
// fraction eta = (r - R_hub) / L with L = R_tip - R_hub.
#pragma once

#include <astromic/parameters.hpp>
#include <string>
#include <vector>

#include "beam_galerkin/span_interpolation.hpp"

namespace astromic::beam {

struct BladeReference {
  int blade_count = 1;
  double reference_semichord_m = 0.0;         ///< b_R
  double hub_radius_m = 0.0;                  ///< R_H, from the rotation axis
  double tip_radius_m = 0.0;                  ///< R_T
  double youngs_modulus_pa = 0.0;             ///< E
  double shear_modulus_pa = 0.0;              ///< G
  double density_kg_m3 = 0.0;                 ///< rho_m
  double reference_area_m2 = 0.0;             ///< A0
  double reference_ixx_m4 = 0.0;              ///< Ixx0
  double reference_j_m4 = 0.0;                ///< J0
  double reference_radius_of_gyration = 0.0;  ///< r_alpha0 = km0 / b_R
};

/// Nondimensional sectional properties at stations `eta` (Table I rows).
/// Empty optional rows (EB2, e, eA, elastic_axis) mean zero everywhere.
struct SectionTable {
  std::vector<double> eta;
  std::vector<double> EIxx, EIzz, GJ, EA, EB1, EB2;
  std::vector<double> m, e, eA, kA, km1, km2;
  std::vector<double> semichord;     ///< b / b_R
  std::vector<double> elastic_axis;  ///< a: elastic axis, semichords aft of mid-chord
};

enum class PretwistLaw {
  arctangent,  ///< xi = atan[c (eta + e_H)], e_H = R_H / L (Table II)
  table,       ///< xi tabulated at the section stations
};

struct BladeDefinition {
  BladeReference reference;
  SectionTable sections;
  PretwistLaw pretwist_law = PretwistLaw::arctangent;
  double pretwist_coefficient = 0.0;    ///< c of the arctangent law
  std::vector<double> pretwist_xi_deg;  ///< table law, one per station
  /// "auto": Lagrange polynomial when the stations are Gauss-Legendre nodes,
  /// monotone cubic otherwise.
  std::string interpolation = "auto";
};

/// Dimensional sectional properties at one span station (SI). Offsets are
/// measured along the chord, positive towards the trailing edge, from the
/// elastic axis.
struct SectionProperties {
  double eta = 0.0;
  double radius_m = 0.0;
  double EIxx_N_m2 = 0.0;  ///< flatwise (about the chord line): bending normal to the chord
  double EIzz_N_m2 = 0.0;  ///< edgewise: bending along the chord
  double GJ_N_m2 = 0.0;
  double EA_N = 0.0;
  double EB1_N_m4 = 0.0;
  double EB2_N_m3 = 0.0;
  double mass_kg_m = 0.0;
  double e_m = 0.0;    ///< mass centroid aft of the elastic axis
  double eA_m = 0.0;   ///< area centroid (tension axis) aft of the elastic axis
  double kA_m = 0.0;   ///< polar radius of gyration of the area about the elastic axis
  double km1_m = 0.0;  ///< mass radius of gyration about the chord line
  double km2_m = 0.0;  ///< mass radius of gyration about the chord normal
  double semichord_m = 0.0;
  double elastic_axis = 0.0;         ///< a, semichords aft of mid-chord
  double pretwist_rad = 0.0;         ///< xi, chord angle from the axial direction
  double pretwist_rate_rad_m = 0.0;  ///< d xi / d r
};

/// Interpolated, dimensional view of a BladeDefinition.
class BladeSections {
 public:
  explicit BladeSections(const BladeDefinition& definition);

  const BladeDefinition& definition() const { return definition_; }
  double span_m() const { return span_m_; }
  double hub_ratio() const { return hub_ratio_; }  ///< e_H = R_H / L
  InterpolationKind interpolation() const { return kind_; }

  SectionProperties at(double eta) const;
  /// T_c(eta) / Omega^2 = int_r^{R_T} m(r') r' dr' in kg m, integrating the
  /// mass interpolant exactly (rotation axis at r = 0, hub radius included).
  double tension_per_speed_squared(double eta) const;

 private:
  BladeDefinition definition_;
  InterpolationKind kind_;
  double span_m_ = 0.0;
  double hub_ratio_ = 0.0;
  SpanInterpolant EIxx_, EIzz_, GJ_, EA_, EB1_, EB2_, m_, e_, eA_, kA_, km1_, km2_;
  SpanInterpolant semichord_, elastic_axis_, pretwist_deg_;
};

/// Reads the blade keys (names relative to the blade table, e.g.
/// "sections.eta"); checks lengths, ordering and physical ranges. Throws
/// astromic::ParameterError naming the offending key (relative name).
BladeDefinition parse_blade_definition(const astromic::ParameterSet& blade);

/// Checks a definition built in code; same errors as parse_blade_definition.
void validate_blade_definition(const BladeDefinition& definition);

/// Parameter table of the blade keys, each name prefixed by `prefix + "."`
/// (empty prefix: no prefix).
std::vector<astromic::ParameterSpec> blade_definition_parameters(const std::string& prefix);

/// The reference quantities and normalised section rows, one line each
/// (what `astromic check` prints for the structure).
std::string normalised_summary(const BladeDefinition& definition);

/// The fan blade of Kaza & Kielb (1988), Tables I and II, with the OCR
/// corrections documented in configs/nasa_fan/blade.toml.
BladeDefinition kaza_kielb_fan_blade();

}  // namespace astromic::beam
