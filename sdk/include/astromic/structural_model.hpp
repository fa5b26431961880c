// Structural model interface: one blade's generalized mass and stiffness at
// an operating point, and the strip kinematics that the host needs to build
// the aerodynamic matrix by strip theory.
//
// Generalized coordinates q are the plugin's choice (dimensionless or not);
// the host solves  K q = omega^2 (M + A) q  where A is the aero matrix
//   A_ij = pi rho sum_strips w [ b^2 l_hh h_i h_j + b^3 l_ha h_i alpha_j
//                               + b^3 l_ah alpha_i h_j + b^4 l_aa alpha_i alpha_j ]
// (h_i, alpha_i: plunge in metres and pitch in radians of strip motion per
// unit q_i; w: quadrature weight in metres of span). M and K must be in
// consistent units: kg-equivalent and N/m-equivalent per the chosen q.
#pragma once

#include <Eigen/Core>
#include <array>
#include <astromic/plugin_base.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace astromic {

/// Operating point of the rotor (SI).
struct OperatingPoint {
  double rotor_speed_rad_s = 0.0;
  double axial_mach = 0.0;  ///< axial inflow Mach number
  double speed_of_sound_m_s = 340.3;
  double air_density_kg_m3 = 1.0;
};

/// Flow imposed on a strip by the structural model itself (typical sections
/// defined directly by Mach number and reduced velocity). When absent the
/// host computes the chordwise flow from the operating point and radius.
struct FixedFlow {
  double mach = 0.0;
  double velocity_m_s = 0.0;
};

/// One aerodynamic strip (a spanwise quadrature point).
struct StripStation {
  double span_fraction = 0.0;  ///< eta = (r - R_hub) / L, in [0, 1]
  double radius_m = 0.0;       ///< distance from the rotation axis
  double weight_m = 0.0;       ///< quadrature weight, metres of span
  double semichord_m = 0.0;
  double stagger_rad = 0.0;   ///< chord angle measured from the axial direction
  double gap_chord = 1.0;     ///< blade pitch over chord, 2 pi r / (N 2 b)
  double pivot = 0.0;         ///< pitch axis, semichords aft of mid-chord
  Eigen::VectorXd plunge_m;   ///< per DOF: plunge (positive opposite to lift), m per unit q
  Eigen::VectorXd pitch_rad;  ///< per DOF: pitch, leading edge up, rad per unit q
  std::optional<FixedFlow> fixed_flow;
};

/// Which physical motion a DOF mainly represents.
enum class ModeFamily { flap, edge, torsion };
ASTROMIC_SDK_API const char* to_string(ModeFamily family);

struct DofInfo {
  ModeFamily family = ModeFamily::flap;
  int order = 1;     ///< 1 for the first function of its family
  std::string name;  ///< e.g. "flap 1"
};

/// Per-blade changes applied by a mistuning pattern.
struct BladeModification {
  /// Scale factors on named properties (StructuralModel::property_names()).
  std::map<std::string, double> property_scale;
  /// Frequency scale per family ("flap", "edge", "torsion"): the stiffness
  /// rows and the columns of that family's DOFs are each multiplied by the
  /// scale (K -> S K S), so uncoupled frequencies of the family scale by it.
  std::map<std::string, double> frequency_scale;
  /// Structural damping ratio per family (overrides the plugin's default).
  std::map<std::string, double> damping_ratio;
};

struct BladeMatrices {
  Eigen::MatrixXd mass;        ///< symmetric positive definite
  Eigen::MatrixXcd stiffness;  ///< includes (1 + 2 i zeta) structural damping
  std::vector<DofInfo> dofs;
  std::vector<StripStation> strips;
  /// Kinetic-energy partition used to label modes: family_mass[f] (f indexed
  /// by ModeFamily) is symmetric positive semidefinite, and q^H family_mass[f] q
  /// is the kinetic energy (times 2/omega^2) of motion normal to the chord
  /// (flap), along the chord (edge) and in pitch (torsion).
  std::array<Eigen::MatrixXd, 3> family_mass;
};

struct BladeGeometry {
  int blade_count = 1;
  double hub_radius_m = 0.0;
  double tip_radius_m = 0.0;
};

/// Spanwise deflection of every DOF's basis function (per unit q_j) at the
/// requested span fractions; rows are stations, columns DOFs. "flap" is the
/// displacement normal to the chord (the strip plunge direction of
/// StripStation::plunge_m), "edge" the displacement along the chord (towards
/// the trailing edge), torsion the pitch (leading edge up). Empty
/// (no stations) when the plugin does not evaluate its basis.
struct ModeShapeBasis {
  std::vector<double> span_fractions;
  std::vector<double> semichord_m;  ///< per station: lets hosts compare b alpha with h
  Eigen::MatrixXd flap_m;
  Eigen::MatrixXd edge_m;
  Eigen::MatrixXd torsion_rad;
  bool empty() const { return span_fractions.empty(); }
};

class ASTROMIC_SDK_API StructuralModel : public Plugin {
 public:
  ~StructuralModel() override;
  PluginKind kind() const final { return PluginKind::structural_model; }

  virtual BladeGeometry geometry() const = 0;
  /// Names accepted in BladeModification::property_scale (e.g. "GJ").
  virtual std::vector<std::string> property_names() const = 0;
  /// Thread-safe. Throws ParameterError for an unknown property name.
  virtual BladeMatrices assemble(const OperatingPoint& op, const BladeModification& mod) const = 0;
  /// Basis evaluated along the span (SDK 0.5). The default returns an empty
  /// basis: hosts then skip spanwise mode shapes and say so. Thread-safe.
  virtual ModeShapeBasis shape_basis(const std::vector<double>& span_fractions) const;
  /// Human-readable lines describing the model as the plugin sees it (e.g.
  /// the normalised section properties it derived from the input), printed
  /// by `astromic check` (SDK 0.5). Default: empty.
  virtual std::string summary() const;
};

}  // namespace astromic
