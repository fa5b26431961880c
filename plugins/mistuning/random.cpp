#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>
#include <sstream>

#include "mistuning_common.hpp"

namespace astromic::mistuning {

std::uint64_t SplitMix64::next() {
  state_ += 0x9e3779b97f4a7c15ULL;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double SplitMix64::next_unit() {
  // The top 53 bits fill a double's mantissa exactly.
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

std::vector<double> random_scales(std::uint64_t seed, Distribution distribution,
                                  double standard_deviation, int blade_count) {
  SplitMix64 generator(seed);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(std::max(blade_count, 0)));
  if (distribution == Distribution::uniform) {
    // Uniform on [1 - w, 1 + w) has standard deviation w / sqrt(3).
    const double half_width = std::sqrt(3.0) * standard_deviation;
    for (int s = 0; s < blade_count; ++s) {
      out.push_back(1.0 + half_width * (2.0 * generator.next_unit() - 1.0));
    }
    return out;
  }
  // Box-Muller: u1 in (0, 1] keeps the logarithm finite.
  while (static_cast<int>(out.size()) < blade_count) {
    const double u1 = 1.0 - generator.next_unit();
    const double u2 = generator.next_unit();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    out.push_back(1.0 + standard_deviation * radius * std::cos(angle));
    if (static_cast<int>(out.size()) < blade_count) {
      out.push_back(1.0 + standard_deviation * radius * std::sin(angle));
    }
  }
  return out;
}

RandomPattern::RandomPattern(Target target, std::uint64_t seed, Distribution distribution,
                             double standard_deviation)
    : target_(std::move(target)),
      seed_(seed),
      distribution_(distribution),
      standard_deviation_(standard_deviation) {}

std::vector<BladeModification> RandomPattern::modifications(int blade_count) const {
  const std::vector<double> scales =
      random_scales(seed_, distribution_, standard_deviation_, blade_count);
  std::vector<BladeModification> out;
  out.reserve(scales.size());
  for (std::size_t s = 0; s < scales.size(); ++s) {
    if (!(scales[s] > 0.0)) {
      std::ostringstream msg;
      msg << "random mistuning: blade " << s << " drew scale " << scales[s]
          << " <= 0; reduce standard_deviation";
      throw DomainError(msg.str());
    }
    out.push_back(target_.modification(scales[s]));
  }
  return out;
}

namespace {
Plugin* create_random(const ParameterSet& parameters) {
  const std::int64_t seed = parameters.get_int("seed");
  if (seed < 0) throw ParameterError("seed", "'seed' must be >= 0");
  const std::string& name = parameters.get_string("distribution");
  Distribution distribution = Distribution::normal;
  if (name == "uniform") {
    distribution = Distribution::uniform;
  } else if (name != "normal") {
    throw ParameterError("distribution", "unknown distribution \"" + name + "\" (normal, uniform)");
  }
  const double sd = parameters.get_real("standard_deviation");
  if (!(sd >= 0.0) || !std::isfinite(sd)) {
    throw ParameterError("standard_deviation", "'standard_deviation' must be finite and >= 0");
  }
  if (distribution == Distribution::uniform && std::sqrt(3.0) * sd >= 1.0) {
    throw ParameterError("standard_deviation",
                         "uniform scales would reach 0: standard_deviation must be < 1/sqrt(3)");
  }
  return new RandomPattern(detail::parse_target(parameters, true), static_cast<std::uint64_t>(seed),
                           distribution, sd);
}

std::vector<ParameterSpec> random_parameters() {
  std::vector<ParameterSpec> specs = detail::target_parameters(true);
  specs.push_back(parameter_spec("seed", ParameterType::integer, "1", std::int64_t{1}, 0.0,
                                 std::nullopt, "generator seed (SplitMix64)"));
  ParameterSpec distribution =
      parameter_spec("distribution", ParameterType::string, "", std::string("normal"), std::nullopt,
                     std::nullopt, "distribution of the scales (mean 1)");
  distribution.choices = {"normal", "uniform"};
  specs.push_back(distribution);
  specs.push_back(parameter_spec("standard_deviation", ParameterType::real, "1", 0.01, 0.0,
                                 std::nullopt, "standard deviation of the scales"));
  return specs;
}
}  // namespace

const PluginEntry& random_mistuning_entry() {
  static const PluginEntry entry{
      PluginDescriptor{"random", PluginKind::mistuning_pattern, "1.0.0",
                       "Random per-blade scales, mean 1, reproducible on every platform",
                       random_parameters()},
      &create_random};
  return entry;
}

}  // namespace astromic::mistuning
