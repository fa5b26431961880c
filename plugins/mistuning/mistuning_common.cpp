#include "mistuning_common.hpp"

#include <astromic/errors.hpp>
#include <cmath>
#include <sstream>

namespace astromic::mistuning {

BladeModification Target::modification(double scale) const {
  BladeModification mod;
  if (!property.empty()) mod.property_scale[property] = scale;
  if (!family.empty()) mod.frequency_scale[family] = scale;
  if (damping_ratio) mod.damping_ratio[damping_family] = *damping_ratio;
  return mod;
}

namespace detail {

std::vector<ParameterSpec> target_parameters(bool with_scale_target) {
  using T = ParameterType;
  const std::nullopt_t none = std::nullopt;
  std::vector<ParameterSpec> specs;
  if (with_scale_target) {
    specs.push_back(parameter_spec("property", T::string, "", std::string(), none, none,
                                   "structural property to scale (e.g. \"GJ\"; see the structural "
                                   "model's property names); give this or family"));
    ParameterSpec family =
        parameter_spec("family", T::string, "", std::string(), none, none,
                       "mode family whose frequencies are scaled; give this or property");
    family.choices = {"", "flap", "edge", "torsion"};
    specs.push_back(family);
  }
  specs.push_back(parameter_spec("damping_ratio", T::real, "1", none, 0.0, 1.0,
                                 "structural damping ratio set on every blade for damping_family "
                                 "(absent: the structural model's own value)"));
  ParameterSpec damping_family =
      parameter_spec("damping_family", T::string, "", std::string("torsion"), none, none,
                     "mode family that damping_ratio applies to");
  damping_family.choices = {"flap", "edge", "torsion"};
  specs.push_back(damping_family);
  return specs;
}

Target parse_target(const ParameterSet& parameters, bool with_scale_target) {
  Target target;
  if (with_scale_target) {
    target.property = parameters.get_string("property");
    target.family = parameters.get_string("family");
    if (target.property.empty() == target.family.empty()) {
      throw ParameterError(target.property.empty() ? "property" : "family",
                           "give exactly one of 'property' (e.g. \"GJ\") and 'family' (flap, "
                           "edge, torsion)");
    }
    if (!target.family.empty() && target.family != "flap" && target.family != "edge" &&
        target.family != "torsion") {
      throw ParameterError("family",
                           "unknown mode family \"" + target.family + "\" (flap, edge, torsion)");
    }
  }
  if (parameters.has("damping_ratio")) {
    const double zeta = parameters.get_real("damping_ratio");
    if (!(zeta >= 0.0) || !std::isfinite(zeta)) {
      throw ParameterError("damping_ratio", "'damping_ratio' must be finite and >= 0");
    }
    target.damping_ratio = zeta;
  }
  target.damping_family = parameters.get_string("damping_family");
  return target;
}

void check_scale(double scale, const std::string& key, const std::string& what) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    std::ostringstream msg;
    msg << what << " = " << scale << " must be finite and > 0";
    throw ParameterError(key, msg.str());
  }
}

}  // namespace detail
}  // namespace astromic::mistuning
