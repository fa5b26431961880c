// Shared helpers of the smith_subsonic tests: independent references only.
#pragma once

#include <algorithm>
#include <astromic/aero_model.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <cmath>
#include <complex>

namespace smith_test {

using cd = std::complex<double>;
inline constexpr double kPi = 3.14159265358979323846;

/// Theodorsen's function C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k)).
inline cd theodorsen(double k) {
  const cd h1(boost::math::cyl_bessel_j(1, k), -boost::math::cyl_neumann(1, k));
  const cd h0(boost::math::cyl_bessel_j(0, k), -boost::math::cyl_neumann(0, k));
  return h1 / (h1 + cd(0.0, 1.0) * h0);
}

/// A case in the SDK's units; stagger in degrees, interblade phase in radians.
inline astromic::AeroCase make_case(double mach, double k, double gap_chord, double stagger_deg,
                                    double sigma, double pivot = 0.0) {
  astromic::AeroCase c;
  c.mach = mach;
  c.reduced_frequency = k;
  c.gap_chord = gap_chord;
  c.stagger_rad = stagger_deg * kPi / 180.0;
  c.ibpa_rad = sigma;
  c.pivot = pivot;
  return c;
}

struct Coefficients {
  cd l_hh, l_ha, l_ah, l_aa;
};

/// Isolated incompressible airfoil in the eq. 8 normalisation (seed notes:
/// Theodorsen in the Smilg-Wasserman form, pivot a semichords aft of mid-chord).
inline Coefficients theodorsen_coefficients(double k, double a) {
  const cd c = theodorsen(k);
  const cd i(0.0, 1.0);
  const cd lh = 1.0 - 2.0 * i * c / k;
  const cd la = 0.5 - i * (1.0 + 2.0 * c) / k - 2.0 * c / (k * k);
  const cd mh = 0.5;
  const cd ma = 3.0 / 8.0 - i / k;
  const double p = 0.5 + a;
  return {lh, la - p * lh, mh - p * lh, ma - p * (la + mh) + p * p * lh};
}

inline Coefficients from(const astromic::AeroCoefficients& r) {
  return {r.l_hh, r.l_ha, r.l_ah, r.l_aa};
}

inline double max_abs(const Coefficients& c) {
  return std::max({std::abs(c.l_hh), std::abs(c.l_ha), std::abs(c.l_ah), std::abs(c.l_aa)});
}

inline double max_diff(const Coefficients& a, const Coefficients& b) {
  return std::max({std::abs(a.l_hh - b.l_hh), std::abs(a.l_ha - b.l_ha), std::abs(a.l_ah - b.l_ah),
                   std::abs(a.l_aa - b.l_aa)});
}

}  // namespace smith_test
