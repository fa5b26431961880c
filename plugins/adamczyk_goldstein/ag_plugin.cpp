// Adapter between the SDK's AeroModel interface and the supersonic cascade
// core (supersonic_cascade.hpp).
#include "ag_plugin.hpp"

#include <astromic/aero_model.hpp>
#include <astromic/errors.hpp>

#include "supersonic_cascade.hpp"

namespace {

class AdamczykGoldsteinModel final : public astromic::AeroModel {
 public:
  explicit AdamczykGoldsteinModel(astromic::supersonic::Options options) : cascade_(options) {}

  std::string check(const astromic::AeroCase& c) const override {
    return astromic::supersonic::SupersonicCascade::check(c);
  }

  astromic::AeroCoefficients coefficients(const astromic::AeroCase& c) const override {
    return cascade_.evaluate(c);
  }

  astromic::PressureJump pressure_jump(const astromic::AeroCase& c, int points) const override {
    return cascade_.pressure_jump(c, points);
  }

  double resonance_margin(const astromic::AeroCase& c) const override {
    return astromic::supersonic::SupersonicCascade::resonance_margin(c);
  }

 private:
  astromic::supersonic::SupersonicCascade cascade_;
};

astromic::Plugin* create_model(const astromic::ParameterSet& parameters) {
  astromic::supersonic::Options options;
  if (parameters.has("tolerance")) options.tolerance = parameters.get_real("tolerance");
  if (parameters.has("screening")) options.screening = parameters.get_bool("screening");
  return new AdamczykGoldsteinModel(options);
}

}  // namespace

const astromic::PluginEntry& adamczyk_goldstein_entry() {
  // Designated initialisers construct the strings (assigning literals to
  // std::string trips a GCC 12 -Wrestrict false positive).
  static const astromic::PluginEntry entry{
      .descriptor =
          astromic::PluginDescriptor{
              .name = "adamczyk_goldstein",
              .kind = astromic::PluginKind::aero_model,
              .version = "1.8.0",
              .description = "Supersonic flat-plate cascade with subsonic leading-edge locus "
                             "(Adamczyk & Goldstein 1978 problem), Mach-wedge integral equations. "
                             "Domain: 1 < mach <= 5, axial mach = mach cos(stagger) <= 0.99, "
                             "0.001 <= k <= 10, 0.05 <= s/c <= 200",
              .parameters =
                  {astromic::ParameterSpec{
                       .name = "tolerance",
                       .type = astromic::ParameterType::real,
                       .unit = "1",
                       .default_value = astromic::ParameterValue(1e-6),
                       .minimum = 1e-12,
                       .maximum = 1e-2,
                       .choices = {},
                       .description =
                           "target accuracy of the coefficients, relative to max(1, max |l_xy|)",
                       .required = false},
                   astromic::ParameterSpec{
                       .name = "screening",
                       .type = astromic::ParameterType::boolean,
                       .unit = "",
                       .default_value = astromic::ParameterValue(false),
                       .minimum = {},
                       .maximum = {},
                       .choices = {},
                       .description = "coarsest discretisation only, no error estimate "
                                      "(error_estimate = inf); the framework sets it on a second "
                                      "instance that ranks modes before their frequency iteration",
                       .required = false}}},
      .create = &create_model};
  return entry;
}
