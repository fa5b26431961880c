// The plugin adapter: descriptor, factory, and thread safety.
#include <gtest/gtest.h>

#include <astromic/aero_model.hpp>
#include <astromic/errors.hpp>
#include <memory>
#include <thread>

#include "smith_plugin.hpp"
#include "test_support.hpp"

namespace {

using astromic::AeroCase;
using astromic::AeroModel;
using astromic::ParameterSet;
using astromic::PluginKind;

ParameterSet defaults() {
  ParameterSet p;
  for (const auto& spec : astromic::smith::smith_subsonic_entry().descriptor.parameters) {
    if (spec.default_value) p.set(spec.name, *spec.default_value);
  }
  return p;
}

TEST(SmithPlugin, Descriptor) {
  const auto& entry = astromic::smith::smith_subsonic_entry();
  EXPECT_EQ(entry.descriptor.name, "smith_subsonic");
  EXPECT_EQ(entry.descriptor.kind, PluginKind::aero_model);
  EXPECT_EQ(entry.descriptor.version, "1.3.0");
  ASSERT_NE(entry.create, nullptr);
  bool has_tolerance = false;
  for (const auto& spec : entry.descriptor.parameters) {
    ASSERT_TRUE(spec.default_value.has_value()) << spec.name;
    if (spec.name == "tolerance") {
      has_tolerance = true;
      EXPECT_EQ(std::get<double>(*spec.default_value), 1e-6);
      EXPECT_EQ(*spec.minimum, 1e-12);
      EXPECT_EQ(*spec.maximum, 1e-2);
    }
  }
  EXPECT_TRUE(has_tolerance);
}

TEST(SmithPlugin, CreatesAThreadSafeAeroModel) {
  const auto& entry = astromic::smith::smith_subsonic_entry();
  std::unique_ptr<astromic::Plugin> plugin(entry.create(defaults()));
  ASSERT_EQ(plugin->kind(), PluginKind::aero_model);
  const auto* model = dynamic_cast<const AeroModel*>(plugin.get());
  ASSERT_NE(model, nullptr);

  AeroCase bad;
  bad.mach = 1.3;
  EXPECT_NE(model->check(bad).find("mach"), std::string::npos);
  EXPECT_THROW(model->coefficients(bad), astromic::DomainError);

  std::vector<AeroCase> cases;
  for (int i = 0; i < 8; ++i) {
    AeroCase c;
    c.mach = 0.1 * i;
    c.reduced_frequency = 0.3 + 0.1 * i;
    c.gap_chord = 0.6 + 0.05 * i;
    c.stagger_rad = 0.1 * i;
    c.ibpa_rad = -2.0 + 0.5 * i;
    cases.push_back(c);
  }
  std::vector<astromic::AeroCoefficients> serial, parallel(cases.size());
  for (const auto& c : cases) serial.push_back(model->coefficients(c));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    threads.emplace_back([&, i] { parallel[i] = model->coefficients(cases[i]); });
  }
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(serial[i].l_hh, parallel[i].l_hh);
    EXPECT_EQ(serial[i].l_aa, parallel[i].l_aa);
  }

  AeroCase c = cases[3];
  const auto jump = model->pressure_jump(c, 20);
  ASSERT_EQ(jump.x_over_b.size(), 20u);
  // The pressure jump integrates to the lift: Lbar = -pi k^2 l (per unit motion).
  std::complex<double> lift = 0.0;
  for (std::size_t i = 0; i < jump.x_over_b.size(); ++i) lift += jump.per_pitch[i] * (2.0 / 20.0);
  const auto r = model->coefficients(c);
  const double k = c.reduced_frequency;
  // Midpoint rule on a sqrt-singular integrand: only a loose check of sign and size.
  EXPECT_NEAR(std::arg(lift), std::arg(-smith_test::kPi * k * k * r.l_ha), 0.1);
}

}  // namespace
