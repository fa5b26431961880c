// Stability-map samples made from closed-form mu_bar of two phases, for the
// tests that drive the map and the first-crossing search without a cascade.
#pragma once

#include <string>

#include "analyses/stability_map.hpp"

namespace astromic::testing {

/// The sample at x of two modes, on phases `phase_a` and `phase_b` with
/// mu_bar `mu_a` and `mu_b`: the larger is critical and the only one
/// ranked; one strip at span 1 with aerodynamic model `model`.
inline analyses::MapSample two_phase_sample(double x, int phase_a, double mu_a, int phase_b,
                                            double mu_b, const std::string& model = "m") {
  analyses::MapSample s;
  s.x = x;
  analyses::CascadeMode a, b;
  a.summary.ibpa_index = phase_a;
  a.summary.mu_bar = mu_a;
  b.summary.ibpa_index = phase_b;
  b.summary.mu_bar = mu_b;
  s.critical = mu_a >= mu_b ? a : b;
  s.mu_bar = s.critical.summary.mu_bar;
  s.least_stable = {s.critical};
  s.strip_models = {model};
  s.strip_span = {1.0};
  return s;
}

}  // namespace astromic::testing
