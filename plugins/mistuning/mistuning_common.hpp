// Parameter handling shared by the mistuning plugins (internal).
#pragma once

#include <astromic/parameters.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mistuning.hpp"

namespace astromic::mistuning::detail {

/// `property` and `family` (scale target) when `with_scale_target`, then
/// `damping_ratio` and `damping_family`.
std::vector<ParameterSpec> target_parameters(bool with_scale_target);

/// Reads and cross-checks the parameters of target_parameters().
Target parse_target(const ParameterSet& parameters, bool with_scale_target);

/// Throws ParameterError(key) unless the scale is finite and positive.
void check_scale(double scale, const std::string& key, const std::string& what);

}  // namespace astromic::mistuning::detail
