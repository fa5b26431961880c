// The two transonic treatments of [aero]: the paper's switch (coefficients
// jump where a strip's chordwise Mach number passes 1) and the blend (linear
// in M between the subsonic theory at the lower and the supersonic theory at
// the upper limit). Checked against the pure theories at the band ends, for
// continuity of the coefficients and of mu_bar along a speed sweep, and for
// the switch rule being what it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "loader/builtin_plugins.hpp"
#include "model/strip_flow.hpp"
#include "model/study.hpp"

using namespace astromic;
using namespace astromic::model;

namespace {

StudyOptions builtin_options(std::vector<std::string> overrides = {}) {
  StudyOptions o;
  o.scan_plugin_directories = false;
  o.builtins = plugins::builtin_plugin_entries();
  o.threads = 1;
  o.overrides = std::move(overrides);
  return o;
}

Study fan_study(const std::string& treatment) {
  return load_study(std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/tuned_design_point.toml",
                    builtin_options({"aero.transonic_treatment=\"" + treatment + "\""}),
                    analyses::analysis_definitions());
}

double largest_difference(const AeroCoefficients& a, const AeroCoefficients& b) {
  return std::max({std::abs(a.l_hh - b.l_hh), std::abs(a.l_ha - b.l_ha), std::abs(a.l_ah - b.l_ah),
                   std::abs(a.l_aa - b.l_aa)});
}

double largest(const AeroCoefficients& a) {
  return std::max({std::abs(a.l_hh), std::abs(a.l_ha), std::abs(a.l_ah), std::abs(a.l_aa)});
}

TEST(TransonicRule, BlendWeightsAreLinearInMachAndZeroOutsideTheBand) {
  TransonicRule rule;
  rule.treatment = TransonicTreatment::blend;
  EXPECT_EQ(choose_theory(0.85, rule).mach_used, 0.85);
  EXPECT_FALSE(choose_theory(0.85, rule).blended());
  EXPECT_FALSE(choose_theory(0.9, rule).blended());
  EXPECT_EQ(choose_theory(0.9, rule).regime, AeroRegime::subsonic);
  const TheoryChoice mid = choose_theory(1.0, rule);  // exactly sonic is inside the band
  EXPECT_TRUE(mid.blended());
  EXPECT_EQ(mid.regime, AeroRegime::subsonic);
  EXPECT_EQ(mid.mach_used, 0.9);
  EXPECT_EQ(mid.supersonic_mach, 1.1);
  EXPECT_NEAR(mid.supersonic_weight, 0.5, 1e-12);
  EXPECT_NEAR(choose_theory(0.95, rule).supersonic_weight, 0.25, 1e-12);
  EXPECT_NEAR(choose_theory(1.05, rule).supersonic_weight, 0.75, 1e-12);
  EXPECT_NE(mid.rule.find("subsonic theory at M = 0.9 + w x supersonic theory at M = 1.1"),
            std::string::npos)
      << mid.rule;
  // The same text all through the band: it changes only where the treatment does.
  EXPECT_EQ(choose_theory(0.95, rule).rule, mid.rule);
  EXPECT_FALSE(choose_theory(1.1, rule).blended());
  EXPECT_EQ(choose_theory(1.1, rule).regime, AeroRegime::supersonic);
  EXPECT_EQ(choose_theory(1.2, rule).mach_used, 1.2);
  // Configurable band, e.g. 0.8 to 1.01.
  rule.subsonic_limit = 0.8;
  rule.supersonic_limit = 1.01;
  EXPECT_NEAR(choose_theory(0.99, rule).supersonic_weight, 0.19 / 0.21, 1e-12);
  // The switch treatment is the paper's rule, with no weight anywhere.
  const TransonicRule paper;
  for (double m : {0.85, 0.9, 0.95, 0.999, 1.0, 1.05, 1.1, 1.2}) {
    EXPECT_FALSE(choose_theory(m, paper).blended()) << m;
    EXPECT_EQ(choose_theory(m, paper).mach_used, m < 0.9 || m > 1.1 ? m : (m < 1.0 ? 0.9 : 1.1));
  }
}

// Coefficients of one strip of the paper's fan (0.76 span, where the tuned
// boundary's switch happens) as the chordwise Mach number passes each end of
// the band and M = 1: equal to the pure theory at the ends, continuous
// across them and across M = 1 with the blend; a jump at M = 1 with the switch.
TEST(TransonicRule, BlendedCoefficientsAreContinuousAcrossTheBand) {
  const Study blend = fan_study("blend");
  const Study paper = fan_study("switch");
  ASSERT_EQ(blend.aero->rule().treatment, TransonicTreatment::blend);
  ASSERT_EQ(paper.aero->rule().treatment, TransonicTreatment::switch_at_sonic);
  AeroCase c;
  c.reduced_frequency = 0.45;
  c.gap_chord = 0.62;
  c.stagger_rad = 55.0 * std::numbers::pi / 180.0;
  for (double sigma_deg : {38.6, 90.0, 244.3}) {
    c.ibpa_rad = sigma_deg * std::numbers::pi / 180.0;
    const auto at = [&](const Study& s, double mach) {
      return s.aero->strip_coefficients(choose_theory(mach, s.aero->rule()), c);
    };
    AeroCase sub = c, sup = c;
    sub.mach = 0.9;
    sup.mach = 1.1;
    const AeroCoefficients smith = blend.aero->coefficients(AeroRegime::subsonic, sub);
    const AeroCoefficients ag = blend.aero->coefficients(AeroRegime::supersonic, sup);
    const double scale = std::max(largest(smith), largest(ag));
    constexpr double kEps = 1e-7;
    // Lower end: just inside the band is the subsonic theory at 0.9, just
    // outside the subsonic theory at 0.9 - eps.
    EXPECT_LT(largest_difference(at(blend, 0.9 + kEps), smith), 1e-5 * scale) << sigma_deg;
    EXPECT_LT(largest_difference(at(blend, 0.9 - kEps), smith), 1e-4 * scale) << sigma_deg;
    // Upper end, the same with the supersonic theory.
    EXPECT_LT(largest_difference(at(blend, 1.1 - kEps), ag), 1e-5 * scale) << sigma_deg;
    EXPECT_LT(largest_difference(at(blend, 1.1 + kEps), ag), 1e-4 * scale) << sigma_deg;
    // Across M = 1: the blend is continuous (half of each), the switch jumps
    // from Smith at 0.9 to AG at 1.1.
    const AeroCoefficients below = at(blend, 1.0 - kEps), above = at(blend, 1.0 + kEps);
    EXPECT_LT(largest_difference(below, above), 1e-5 * scale) << sigma_deg;
    const AeroCoefficients half = blend_coefficients(smith, ag, 0.5);
    EXPECT_LT(largest_difference(at(blend, 1.0), half), 1e-12 * scale) << sigma_deg;
    EXPECT_GT(largest_difference(at(paper, 1.0 - kEps), at(paper, 1.0 + kEps)), 1e-2 * scale)
        << "the switch rule should jump at M = 1 (sigma " << sigma_deg << ")";
    EXPECT_LT(largest_difference(at(paper, 1.0 - kEps), smith), 1e-12 * scale);
    EXPECT_LT(largest_difference(at(paper, 1.0 + kEps), ag), 1e-12 * scale);
    // Error estimate and status combine: the blend's estimate is the
    // weighted sum, its margin the smaller one.
    const AeroCoefficients quarter = at(blend, 0.95);
    EXPECT_NEAR(quarter.error_estimate, 0.75 * smith.error_estimate + 0.25 * ag.error_estimate,
                1e-15 + 1e-12 * quarter.error_estimate);
    EXPECT_EQ(quarter.resonance_margin, std::min(smith.resonance_margin, ag.resonance_margin));
  }
}

TEST(TransonicRule, BlendCombinesStatusesAndMessages) {
  AeroCoefficients a, b;
  a.l_hh = {1.0, 2.0};
  b.l_hh = {3.0, -2.0};
  a.error_estimate = 1e-6;
  b.error_estimate = 3e-6;
  b.status = AeroStatus::near_resonance;
  b.resonance_margin = 0.01;
  b.message = "near a resonance";
  const AeroCoefficients c = blend_coefficients(a, b, 0.25);
  EXPECT_NEAR(std::abs(c.l_hh - std::complex<double>(1.5, 1.0)), 0.0, 1e-15);
  EXPECT_NEAR(c.error_estimate, 1.5e-6, 1e-18);
  EXPECT_EQ(c.status, AeroStatus::near_resonance);
  EXPECT_EQ(c.resonance_margin, 0.01);
  EXPECT_NE(c.message.find("supersonic part: near a resonance"), std::string::npos);
}

// The typical section of tests/framework/configs/transonic_rule_jump.toml
// (0.763 span, axial Mach 0.6), whose chordwise Mach number passes 0.9, 1 and
// 1.1 between 280 and 360 rad/s: mu_bar of its torsion mode along the speed.
struct JumpSection {
  Study study;
  StripStation strip;
  explicit JumpSection(const std::string& treatment)
      : study(load_study(std::string(ASTROMIC_TEST_CONFIG_DIR) + "/transonic_rule_jump.toml",
                         builtin_options({"aero.transonic_treatment=\"" + treatment + "\""}),
                         analyses::analysis_definitions())) {
    strip = study.structure->assemble(op(320.0), {}).strips.front();
  }
  OperatingPoint op(double speed) const {
    OperatingPoint o;
    o.rotor_speed_rad_s = speed;
    o.axial_mach = 0.6;
    return o;
  }
  // Speed at which the strip's chordwise Mach number is `mach` (bisection).
  double speed_at_mach(double mach) const {
    double lo = 200.0, hi = 500.0;
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (strip_flow(strip, op(mid)).chordwise_mach < mach ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  double mu_bar(double speed) const {
    analyses::CascadeModesSettings settings;
    settings.selection.families = {"torsion"};
    settings.iteration.tolerance = 1e-9;
    const auto r = analyses::cascade_modes(study, op(speed), settings);
    return r.modes[r.least_stable].summary.mu_bar;
  }
};

TEST(TransonicRule, BlendedMuBarIsContinuousWhereTheSwitchJumps) {
  const JumpSection blend("blend"), paper("switch");
  const double sonic = blend.speed_at_mach(1.0);
  ASSERT_GT(sonic, 315.0);
  ASSERT_LT(sonic, 328.0);
  constexpr double kStep = 1e-4;  // rad/s on either side of a band edge
  // The switch jumps at M = 1 by far more than its slope explains.
  const double jump = paper.mu_bar(sonic + kStep) - paper.mu_bar(sonic - kStep);
  EXPECT_GT(std::abs(jump), 1e-3) << "the switch rule's jump at " << sonic << " rad/s";
  // The blend: continuous at M = 1 and at both band ends; the change over
  // 2 kStep is bounded by the slope over 1 rad/s (scaled) plus the scatter
  // the plugins' tolerances leave (about 1e-7 in mu_bar, measured), a
  // thousandth of the switch's jump.
  for (double mach : {0.9, 1.0, 1.1}) {
    const double at = blend.speed_at_mach(mach);
    const double slope = std::abs(blend.mu_bar(at + 0.5) - blend.mu_bar(at - 0.5));
    const double change = std::abs(blend.mu_bar(at + kStep) - blend.mu_bar(at - kStep));
    EXPECT_LT(change, 2.0 * kStep * slope + 1e-6)
        << "mu_bar of the blend jumps at M = " << mach << " (" << at << " rad/s)";
  }
  // Outside the band the two treatments are the same model.
  for (double mach : {0.88, 1.12}) {
    const double at = blend.speed_at_mach(mach);
    EXPECT_EQ(blend.mu_bar(at), paper.mu_bar(at)) << "M = " << mach;
  }
}

TEST(TransonicRule, BlendNeedsTheRuleEnabled) {
  EXPECT_THROW(load_study(std::string(ASTROMIC_TEST_CONFIG_DIR) + "/transonic_rule_jump.toml",
                          builtin_options(
                              {"aero.transonic_treatment=\"blend\"", "aero.transonic_rule=false"}),
                          analyses::analysis_definitions()),
               std::exception);
  EXPECT_THROW(load_study(std::string(ASTROMIC_TEST_CONFIG_DIR) + "/transonic_rule_jump.toml",
                          builtin_options({"aero.transonic_treatment=\"blended\""}),
                          analyses::analysis_definitions()),
               std::exception);
}

}  // namespace
