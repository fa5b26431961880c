// Shared helpers of the adamczyk_goldstein tests (test_aero_ag.cpp,
// test_ag_ladder.cpp): case construction and coefficient norms.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>

#include "supersonic_cascade.hpp"

namespace ag_test {

using astromic::AeroCase;
using astromic::AeroCoefficients;
using astromic::AeroStatus;
using astromic::supersonic::ImageSum;
using astromic::supersonic::Options;
using astromic::supersonic::Resolution;
using astromic::supersonic::SupersonicCascade;
using Complex = std::complex<double>;
inline constexpr double kPi = 3.14159265358979323846;

inline AeroCase make_case(double mach, double k, double gap_chord, double stagger_deg,
                          double ibpa_deg, double pivot = 0.0) {
  AeroCase c;
  c.mach = mach;
  c.reduced_frequency = k;
  c.gap_chord = gap_chord;
  c.stagger_rad = stagger_deg * kPi / 180.0;
  c.ibpa_rad = ibpa_deg * kPi / 180.0;
  c.pivot = pivot;
  return c;
}

inline double max_diff(const AeroCoefficients& a, const AeroCoefficients& b) {
  return std::max({std::abs(a.l_hh - b.l_hh), std::abs(a.l_ha - b.l_ha), std::abs(a.l_ah - b.l_ah),
                   std::abs(a.l_aa - b.l_aa)});
}
inline double max_abs(const AeroCoefficients& a) {
  return std::max({std::abs(a.l_hh), std::abs(a.l_ha), std::abs(a.l_ah), std::abs(a.l_aa)});
}

inline Resolution quick_resolution() {
  Resolution r;
  r.nodes_per_panel = 8;
  r.max_panel_length = 0.5;
  r.images = 32;
  return r;
}

// ---------------------------------------------------------------------------
// Isolated supersonic flat plate (Garrick & Rubinow 1946; Miles 1950): the
// upper-surface pressure of a plate with downwash w(x), 0 <= x <= 2, is
//   p_u = (1/beta) (i k + d/dx) int_0^x w(xi) e^{-i nu (x-xi)} J0(lambda (x-xi)) dxi,
// nu = k M^2/beta^2, lambda = k M/beta^2, and Delta p = -2 p_u. After the
// change of order of integration the loads are single integrals of the
// kernel H(r) = (i k + d/dr)[e^{-i nu r} J0(lambda r)] against polynomials,
}  // namespace ag_test
