// Flow seen by one aerodynamic strip, and the transonic rule that picks the
// cascade theory for it. Both are framework policy, not plugin business.
#pragma once

#include <astromic/structural_model.hpp>
#include <string>

namespace astromic::model {

struct StripFlow {
  double relative_mach = 0.0;   ///< |W| / a0, W = (V_axial, Omega r)
  double chordwise_mach = 0.0;  ///< component of W along the chord / a0 (the paper's M_eff)
  double chordwise_velocity_m_s = 0.0;
};

/// Kaza & Kielb: V_eff = sqrt(Va^2 + Omega^2 r^2) cos[90 deg - xi - atan(Va / (Omega r))],
/// i.e. the relative velocity projected on the chord (zero incidence assumed).
/// A strip with fixed_flow uses that instead.
StripFlow strip_flow(const StripStation& strip, const OperatingPoint& op);

/// Tip relative Mach number sqrt(Va^2 + (Omega R_tip)^2) / a0.
double tip_relative_mach(const OperatingPoint& op, double tip_radius_m);

enum class AeroRegime { subsonic, supersonic };

/// How strips between the two limits are treated (docs/theory/assembly.md).
enum class TransonicTreatment {
  /// The paper's rule (II.D): the subsonic theory at subsonic_limit below
  /// M = 1, the supersonic theory at supersonic_limit from M = 1 on; the
  /// coefficients jump at M = 1.
  switch_at_sonic,
  /// Linear interpolation in M of the coefficients between the subsonic
  /// theory at subsonic_limit and the supersonic theory at
  /// supersonic_limit: continuous in M.
  blend,
};

/// "switch" or "blend" (the [aero] transonic_treatment values).
const char* to_string(TransonicTreatment treatment);

struct TransonicRule {
  bool enabled = true;
  TransonicTreatment treatment = TransonicTreatment::switch_at_sonic;
  double subsonic_limit = 0.9;  ///< stations with this <= M < 1 use the subsonic theory at this M
  double supersonic_limit =
      1.1;  ///< stations with 1 <= M <= this use the supersonic theory at this M
};

/// The theory (or, blended, the two theories) a strip's coefficients come
/// from: C = (1 - w) C_regime(mach_used) + w C_supersonic(supersonic_mach),
/// w = supersonic_weight. w is 0 except strictly inside the blend band, where
/// regime is subsonic and mach_used the subsonic limit.
struct TheoryChoice {
  AeroRegime regime = AeroRegime::subsonic;
  double mach_used = 0.0;
  std::string rule;  ///< "none", "subsonic at 0.9" ...
  double supersonic_weight = 0.0;
  double supersonic_mach = 0.0;
  bool blended() const { return supersonic_weight > 0.0; }
};

/// Throws DomainError for M = 1 exactly when the rule is disabled.
TheoryChoice choose_theory(double chordwise_mach, const TransonicRule& rule);

}  // namespace astromic::model
