// Theodorsen's isolated flat plate in incompressible flow, as an AeroModel.
//
// Exact closed form: the circulatory part carries Theodorsen's function
// C(k) = H1(k) / (H1(k) + i H0(k)), H_n = J_n - i Y_n (Hankel functions of
// the second kind, for the time factor e^{+i omega t}). Gap, stagger and
// interblade phase are ignored: this is the cascade's large-gap limit.
#pragma once

#include <astromic/aero_model.hpp>
#include <astromic/plugin.hpp>
#include <complex>

namespace astromic::theodorsen {

/// Theodorsen's function C(k) = F(k) + i G(k) for k > 0.
std::complex<double> theodorsen_function(double reduced_frequency);

/// The four Kaza-Kielb coefficients (aero_model.hpp, eq. 8) of a flat plate
/// pitching about x = a b, for a given circulation function value. Passing
/// C = 1 gives the quasi-steady theory with apparent mass.
AeroCoefficients flat_plate_coefficients(double reduced_frequency, double pivot,
                                         std::complex<double> circulation_function);

class TheodorsenAero final : public AeroModel {
 public:
  std::string check(const AeroCase& c) const override;
  AeroCoefficients coefficients(const AeroCase& c) const override;
  /// Incompressible: no acoustic resonance anywhere.
  double resonance_margin(const AeroCase& /*c*/) const override { return 1e300; }
};

const PluginEntry& theodorsen_aero_entry();

}  // namespace astromic::theodorsen
