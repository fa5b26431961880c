#include <astromic/errors.hpp>

#include "mistuning_common.hpp"

namespace astromic::mistuning {

AlternatePattern::AlternatePattern(Target target, double odd_scale, double even_scale)
    : target_(std::move(target)), odd_scale_(odd_scale), even_scale_(even_scale) {}

std::vector<BladeModification> AlternatePattern::modifications(int blade_count) const {
  // With N odd, blades N-1 and 0 would be neighbours of the same kind and
  // the pattern would not have the symmetry that symmetry() promises.
  if (blade_count < 2 || blade_count % 2 != 0) {
    throw DomainError("alternate mistuning needs an even blade count, got " +
                      std::to_string(blade_count));
  }
  std::vector<BladeModification> out;
  out.reserve(static_cast<std::size_t>(blade_count));
  for (int s = 0; s < blade_count; ++s) {
    out.push_back(target_.modification(s % 2 == 0 ? odd_scale_ : even_scale_));
  }
  return out;
}

namespace {
Plugin* create_alternate(const ParameterSet& parameters) {
  const double odd_scale = parameters.get_real("odd_scale");
  const double even_scale = parameters.get_real("even_scale");
  detail::check_scale(odd_scale, "odd_scale", "odd_scale");
  detail::check_scale(even_scale, "even_scale", "even_scale");
  return new AlternatePattern(detail::parse_target(parameters, true), odd_scale, even_scale);
}

std::vector<ParameterSpec> alternate_parameters() {
  std::vector<ParameterSpec> specs = detail::target_parameters(true);
  specs.push_back(parameter_spec(
      "odd_scale", ParameterType::real, "1", 1.0, 0.0, std::nullopt,
      "scale on the paper's odd blades 1, 3, 5, ... (counted from 1) = s = 0, 2, 4, ..."));
  specs.push_back(parameter_spec(
      "even_scale", ParameterType::real, "1", 1.0, 0.0, std::nullopt,
      "scale on the paper's even blades 2, 4, 6, ... (counted from 1) = s = 1, 3, 5, ..."));
  return specs;
}
}  // namespace

const PluginEntry& alternate_mistuning_entry() {
  static const PluginEntry entry{
      PluginDescriptor{"alternate", PluginKind::mistuning_pattern, "1.0.0",
                       "Alternate mistuning: odd and even blades scaled differently (N even)",
                       alternate_parameters()},
      &create_alternate};
  return entry;
}

}  // namespace astromic::mistuning
