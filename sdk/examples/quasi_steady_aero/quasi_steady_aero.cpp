// Example out-of-tree aero plugin: quasi-steady thin-airfoil theory for an
// isolated flat plate in incompressible flow.
//
// "Quasi-steady" here means Theodorsen's theory with the lift deficiency
// function set to C(k) = 1: the circulatory lift responds instantly to the
// three-quarter-chord downwash h' + U alpha + b (1/2 - a) alpha', and the
// apparent-mass terms are kept. In the Kaza-Kielb normalisation
// (astromic/aero_model.hpp) the coefficients for a pivot at the quarter chord
// (a = -1/2) are
//   L_h = 1 - 2i/k,  L_a = 1/2 - 3i/k - 2/k^2,  M_h = 1/2,  M_a = 3/8 - i/k,
// and a pivot at x = a b follows by moving the reference point by (1/2 + a) b.
// Setting apparent_mass = false drops the acceleration (h'', alpha'') terms:
// the real constants 1, 1/2, 1/2, 3/8.
#include <astromic/aero_model.hpp>
#include <astromic/errors.hpp>
#include <astromic/plugin.hpp>
#include <cmath>
#include <complex>
#include <sstream>

namespace quasi_steady_example {

class QuasiSteadyAero final : public astromic::AeroModel {
 public:
  explicit QuasiSteadyAero(bool apparent_mass) : apparent_mass_(apparent_mass) {}

  std::string check(const astromic::AeroCase& c) const override {
    std::ostringstream out;
    if (!(c.reduced_frequency > 0.0) || !std::isfinite(c.reduced_frequency)) {
      out << "reduced_frequency = " << c.reduced_frequency
          << " outside (0, inf) of quasi_steady (coefficients scale like 1/k^2)";
    } else if (!(c.mach >= 0.0 && c.mach < 1.0)) {
      out << "mach = " << c.mach << " outside [0, 1) of quasi_steady";
    }
    return out.str();
  }

  astromic::AeroCoefficients coefficients(const astromic::AeroCase& c) const override {
    const std::string problem = check(c);
    if (!problem.empty()) throw astromic::DomainError(problem);
    const double k = c.reduced_frequency;
    const std::complex<double> i(0.0, 1.0);
    const double mass = apparent_mass_ ? 1.0 : 0.0;
    // Acceleration terms carry `mass`; the rest is circulatory with C = 1 plus
    // the non-circulatory U alpha' terms (-i/k in L_a and in M_a).
    const std::complex<double> lift_h = mass - 2.0 * i / k;
    const std::complex<double> lift_a = 0.5 * mass - 3.0 * i / k - 2.0 / (k * k);
    const std::complex<double> moment_h = 0.5 * mass;
    const std::complex<double> moment_a = 0.375 * mass - i / k;
    const double arm = 0.5 + c.pivot;
    astromic::AeroCoefficients out;
    out.l_hh = lift_h;
    out.l_ha = lift_a - arm * lift_h;
    out.l_ah = moment_h - arm * lift_h;
    out.l_aa = moment_a - arm * (lift_a + moment_h) + arm * arm * lift_h;
    return out;
  }

  // Optional (SDK 0.3): a quasi-steady strip has no acoustic resonance.
  double resonance_margin(const astromic::AeroCase& /*c*/) const override { return 1e300; }

 private:
  bool apparent_mass_;
};

astromic::Plugin* create(const astromic::ParameterSet& parameters) {
  return new QuasiSteadyAero(parameters.get_bool("apparent_mass"));
}

const astromic::PluginEntry& entry() {
  static const astromic::PluginEntry e = [] {
    astromic::ParameterSpec apparent_mass;
    apparent_mass.name = "apparent_mass";
    apparent_mass.type = astromic::ParameterType::boolean;
    apparent_mass.unit = "";
    apparent_mass.default_value = true;
    apparent_mass.description = "keep the non-circulatory (apparent-mass) terms";
    astromic::PluginEntry out;
    out.descriptor.name = "quasi_steady";
    out.descriptor.kind = astromic::PluginKind::aero_model;
    out.descriptor.version = "1.0.0";
    out.descriptor.description =
        "Example: quasi-steady thin airfoil (Theodorsen with C(k) = 1), isolated, incompressible";
    out.descriptor.parameters = {apparent_mass};
    out.create = &create;
    return out;
  }();
  return e;
}

}  // namespace quasi_steady_example

ASTROMIC_EXPORT_PLUGIN(quasi_steady_example::entry)
