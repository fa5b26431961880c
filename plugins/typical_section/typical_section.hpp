// Typical section: each blade is a rigid two-degree-of-freedom airfoil on a
// plunge spring and a pitch spring (Bisplinghoff-Ashley-Halfman; Hodges &
// Pierce ch. 5; Kaza & Kielb's MISER typical-section model).
//
// Coordinates q = (h/b, alpha): plunge normal to the chord, positive DOWN
// (opposite to lift), over the semichord; pitch about the elastic axis x = a b,
// leading edge up. Per unit span (the single strip has weight 1 m):
//   M = m b^2 [[1, x_a], [x_a, r_a^2]]
//   K = m b^2 diag(omega_h^2 (1 + 2 i zeta_h), r_a^2 omega_a^2 (1 + 2 i zeta_a))
// with m = mu pi rho b^2. docs/theory/typical-section.md has the derivation.
#pragma once

#include <astromic/plugin.hpp>
#include <astromic/structural_model.hpp>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace astromic::typical_section {

/// Dimensional state of one section at one operating point.
struct SectionState {
  double mass_per_length_kg_m = 0.0;     ///< m
  double radius_of_gyration = 0.0;       ///< r_alpha about the elastic axis, semichords
  double static_unbalance = 0.0;         ///< x_alpha, c.g. aft of the elastic axis, semichords
  double elastic_axis = 0.0;             ///< a, semichords aft of mid-chord
  double plunge_frequency_rad_s = 0.0;   ///< omega_h (uncoupled)
  double torsion_frequency_rad_s = 0.0;  ///< omega_alpha (uncoupled, about the elastic axis)
  double semichord_m = 0.0;
  double plunge_damping_ratio = 0.0;
  double pitch_damping_ratio = 0.0;
  double gap_chord = 1.0;
  double stagger_rad = 0.0;
  double radius_m = 0.0;
  double span_fraction = 0.0;
  std::optional<FixedFlow> fixed_flow;
};

/// Blade matrices of a section state with a modification applied (scales of
/// the names in property_names(), frequency scales "flap"/"torsion", damping
/// overrides "flap" -> plunge, "torsion" -> pitch). Throws ParameterError for
/// an unknown name, DomainError when r_alpha^2 <= x_alpha^2 after scaling.
BladeMatrices section_matrices(const SectionState& state, const BladeModification& mod);

/// Names accepted in BladeModification::property_scale.
std::vector<std::string> section_property_names();

/// Produces the section state for an operating point and a modification.
/// `source_scales` holds the property scales that the source of the section
/// handles itself (derived mode: the beam's stiffness names, e.g. "GJ");
/// the remaining ones are applied by section_matrices().
using SectionStateFunction = std::function<SectionState(
    const OperatingPoint& op, const std::map<std::string, double>& source_scales)>;

class TypicalSection final : public StructuralModel {
 public:
  /// `source_property_names`: names passed to `state` instead of being
  /// applied as section scales (empty in direct mode).
  TypicalSection(SectionStateFunction state, BladeGeometry geometry,
                 std::vector<std::string> source_property_names = {});
  BladeGeometry geometry() const override { return geometry_; }
  std::vector<std::string> property_names() const override;
  BladeMatrices assemble(const OperatingPoint& op, const BladeModification& mod) const override;
  /// A rigid section has one station (its own span fraction, whatever is
  /// asked): flap = b per unit h/b, torsion = 1 per unit alpha, no edge.
  ModeShapeBasis shape_basis(const std::vector<double>& span_fractions) const override;
  /// The unmodified section at `op`.
  SectionState state(const OperatingPoint& op) const { return state_(op, {}); }

 private:
  SectionStateFunction state_;
  BladeGeometry geometry_;
  std::vector<std::string> source_property_names_;
};

/// Creates the model from validated parameters (either mode).
TypicalSection* create_typical_section(const ParameterSet& parameters);

const PluginEntry& typical_section_entry();

}  // namespace astromic::typical_section
