// An aero model that claims every case and returns NaN loads with status
// ok: the framework must refuse its numbers, naming the plugin and case.
#include <astromic/aero_model.hpp>
#include <astromic/plugin.hpp>
#include <limits>

namespace {
class NanAero final : public astromic::AeroModel {
 public:
  std::string check(const astromic::AeroCase&) const override { return ""; }
  astromic::AeroCoefficients coefficients(const astromic::AeroCase&) const override {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    astromic::AeroCoefficients c;
    c.l_hh = {nan, nan};
    c.l_ha = {nan, nan};
    c.l_ah = {nan, nan};
    c.l_aa = {nan, nan};
    return c;
  }
  double resonance_margin(const astromic::AeroCase&) const override { return 1.0; }
};
astromic::Plugin* create(const astromic::ParameterSet&) { return new NanAero(); }
const astromic::PluginEntry& entry() {
  static const astromic::PluginEntry e{
      {"nan_aero", astromic::PluginKind::aero_model, "1.0.0", "returns NaN loads", {}}, &create};
  return e;
}
}  // namespace

ASTROMIC_EXPORT_PLUGIN(entry)
