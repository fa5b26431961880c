#include "model/strip_flow.hpp"

#include <astromic/errors.hpp>
#include <cmath>
#include <sstream>

namespace astromic::model {

StripFlow strip_flow(const StripStation& strip, const OperatingPoint& op) {
  StripFlow flow;
  if (strip.fixed_flow) {
    flow.chordwise_mach = strip.fixed_flow->mach;
    flow.relative_mach = strip.fixed_flow->mach;
    flow.chordwise_velocity_m_s = strip.fixed_flow->velocity_m_s;
    return flow;
  }
  const double axial_m_s = op.axial_mach * op.speed_of_sound_m_s;
  const double tangential_m_s = op.rotor_speed_rad_s * strip.radius_m;
  const double relative_m_s = std::hypot(axial_m_s, tangential_m_s);
  // Flow angle from the axial direction; the chord sits at the stagger angle.
  const double flow_angle_rad = std::atan2(tangential_m_s, axial_m_s);
  flow.chordwise_velocity_m_s = relative_m_s * std::cos(strip.stagger_rad - flow_angle_rad);
  flow.relative_mach = relative_m_s / op.speed_of_sound_m_s;
  flow.chordwise_mach = flow.chordwise_velocity_m_s / op.speed_of_sound_m_s;
  return flow;
}

double tip_relative_mach(const OperatingPoint& op, double tip_radius_m) {
  return std::hypot(op.axial_mach * op.speed_of_sound_m_s, op.rotor_speed_rad_s * tip_radius_m) /
         op.speed_of_sound_m_s;
}

const char* to_string(TransonicTreatment treatment) {
  return treatment == TransonicTreatment::blend ? "blend" : "switch";
}

TheoryChoice choose_theory(double mach, const TransonicRule& rule) {
  std::ostringstream text;
  if (rule.enabled && rule.treatment == TransonicTreatment::blend && mach > rule.subsonic_limit &&
      mach < rule.supersonic_limit) {
    // Both ends belong to the pure theories (w = 0 at the lower, 1 at the
    // upper limit), so the coefficients are continuous there.
    const double w = (mach - rule.subsonic_limit) / (rule.supersonic_limit - rule.subsonic_limit);
    // The weight goes in TheoryChoice (and the strip report), not in this
    // text: the text names what changes only where the treatment does.
    text << "transonic blend: (1 - w) x subsonic theory at M = " << rule.subsonic_limit
         << " + w x supersonic theory at M = " << rule.supersonic_limit
         << ", w linear in M over the band";
    TheoryChoice choice{AeroRegime::subsonic, rule.subsonic_limit, text.str()};
    choice.supersonic_weight = w;
    choice.supersonic_mach = rule.supersonic_limit;
    return choice;
  }
  if (rule.enabled && rule.treatment == TransonicTreatment::blend &&
      mach == rule.supersonic_limit) {
    text << "transonic blend: supersonic theory at M = " << rule.supersonic_limit;
    return {AeroRegime::supersonic, rule.supersonic_limit, text.str()};
  }
  if (rule.enabled && rule.treatment == TransonicTreatment::blend && mach == rule.subsonic_limit) {
    text << "transonic blend: subsonic theory at M = " << rule.subsonic_limit;
    return {AeroRegime::subsonic, rule.subsonic_limit, text.str()};
  }
  if (rule.enabled && rule.treatment == TransonicTreatment::switch_at_sonic &&
      mach >= rule.subsonic_limit && mach < 1.0) {
    text << "transonic rule: subsonic theory at M = " << rule.subsonic_limit;
    return {AeroRegime::subsonic, rule.subsonic_limit, text.str()};
  }
  if (rule.enabled && rule.treatment == TransonicTreatment::switch_at_sonic && mach >= 1.0 &&
      mach <= rule.supersonic_limit) {
    text << "transonic rule: supersonic theory at M = " << rule.supersonic_limit;
    return {AeroRegime::supersonic, rule.supersonic_limit, text.str()};
  }
  if (mach == 1.0) {
    throw DomainError(
        "a strip is exactly sonic (M = 1), where neither cascade theory holds; "
        "enable the transonic rule ([aero] transonic_rule = true)");
  }
  return {mach < 1.0 ? AeroRegime::subsonic : AeroRegime::supersonic, mach, "none"};
}

}  // namespace astromic::model
