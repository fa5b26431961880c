#include "smith_plugin.hpp"

#include <astromic/aero_model.hpp>
#include <astromic/errors.hpp>

#include "smith_cascade.hpp"

namespace astromic::smith {
namespace {

class SmithSubsonicModel final : public AeroModel {
 public:
  explicit SmithSubsonicModel(const SmithOptions& options) : cascade_(options) {}

  std::string check(const AeroCase& c) const override { return SmithCascade::check(c); }

  AeroCoefficients coefficients(const AeroCase& c) const override { return cascade_.evaluate(c); }

  PressureJump pressure_jump(const AeroCase& c, int points) const override {
    return cascade_.pressure_jump(c, points);
  }

  double resonance_margin(const AeroCase& c) const override {
    return SmithCascade::resonance_margin_rad(c);
  }

 private:
  SmithCascade cascade_;
};

Plugin* create(const ParameterSet& parameters) {
  SmithOptions options;
  options.tolerance = parameters.get_real("tolerance");
  options.near_resonance_rad = parameters.get_real("resonance_margin");
  options.max_points = static_cast<int>(parameters.get_int("max_points"));
  options.max_modes = static_cast<int>(parameters.get_int("max_modes"));
  return new SmithSubsonicModel(options);
}

PluginDescriptor make_descriptor() {
  return PluginDescriptor{
      "smith_subsonic",
      PluginKind::aero_model,
      "1.3.0",
      "Linearised subsonic flat-plate cascade in plunge and pitch (Smith 1972, ARC R&M 3709); "
      "domain: 0 <= M < 1, k >= 1e-4, |stagger| < 90 deg, and the neighbour's Prandtl-Glauert "
      "image at least 0.075 semichords from the chord: sqrt(1 - M^2) 2 (s/c) cos(stagger) >= "
      "0.075, "
      "and the upstream acoustic wavenumber k M / (1 - M) <= 20 per semichord (near M = 1 at "
      "high k: e.g. k <= 1.05 at M 0.95, k <= 2.22 at M 0.9)",
      {parameter_spec("tolerance", ParameterType::real, "1", 1e-6, 1e-12, 1e-2,
                      "target relative accuracy of the four coefficients"),
       parameter_spec("resonance_margin", ParameterType::real, "rad", 1e-3, 0.0, 1.0,
                      "interblade phase distance from an acoustic resonance below which the status "
                      "is near_resonance"),
       parameter_spec("max_points", ParameterType::integer, "1", std::int64_t{128}, 12, 128,
                      "upper bound on the chordwise collocation points"),
       parameter_spec("max_modes", ParameterType::integer, "1", std::int64_t{100000}, 100, 10000000,
                      "upper bound on the acoustic modes summed per kernel point and family")}};
}

}  // namespace

const PluginEntry& smith_subsonic_entry() {
  static const PluginEntry entry{make_descriptor(), &create};
  return entry;
}

}  // namespace astromic::smith
