// Strip flow, transonic rule and the strip-theory aero matrix, checked
// against the paper's formulas and an end-to-end classical flutter case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "eigen/quadratic_form.hpp"
#include "loader/builtin_plugins.hpp"
#include "model/strip_flow.hpp"
#include "model/study.hpp"
#include "test_support.hpp"

using namespace astromic;
using namespace astromic::model;

namespace {

TEST(StripFlow, PaperEffectiveVelocityFormula) {
  // Kaza & Kielb: V_eff = sqrt(Va^2 + W^2) cos[90 deg - xi - atan(Va / (Omega r))].
  OperatingPoint op;
  op.rotor_speed_rad_s = 446.8;
  op.axial_mach = 0.55;
  StripStation s;
  s.radius_m = 0.9;
  s.stagger_rad = 1.1;
  const double va = 0.55 * 340.3, wt = 446.8 * 0.9;
  const double expected =
      std::hypot(va, wt) * std::cos(std::numbers::pi / 2 - 1.1 - std::atan(va / wt));
  EXPECT_NEAR(strip_flow(s, op).chordwise_velocity_m_s, expected, 1e-9 * expected);
  // Seed notes: tip relative Mach at the design point is 1.449 (paper: 1.45).
  EXPECT_NEAR(tip_relative_mach(op, 1.021), 1.449, 5e-4);
}

TEST(TransonicRule, PaperDefaults) {
  const TransonicRule rule;
  EXPECT_EQ(choose_theory(0.85, rule).mach_used, 0.85);
  EXPECT_EQ(choose_theory(0.95, rule).mach_used, 0.9);
  EXPECT_EQ(choose_theory(0.95, rule).regime, AeroRegime::subsonic);
  EXPECT_EQ(choose_theory(1.0, rule).mach_used, 1.1);
  EXPECT_EQ(choose_theory(1.05, rule).regime, AeroRegime::supersonic);
  EXPECT_EQ(choose_theory(1.2, rule).mach_used, 1.2);
  TransonicRule off;
  off.enabled = false;
  EXPECT_EQ(choose_theory(0.95, off).mach_used, 0.95);
  EXPECT_THROW(choose_theory(1.0, off), DomainError);
}

StudyOptions builtin_options() {
  StudyOptions o;
  o.scan_plugin_directories = false;
  o.builtins = plugins::builtin_plugin_entries();
  o.threads = 1;
  return o;
}

std::string section_config(double reduced_velocity) {
  std::string text =
      astromic::testing::read_text(std::string(ASTROMIC_TEST_CONFIG_DIR) + "/section.toml");
  const std::string from = "reduced_velocity = 2.0";
  text.replace(text.find(from), from.size(),
               "reduced_velocity = " + std::to_string(reduced_velocity));
  return text;
}

TEST(AeroMatrix, StripTheoryFormulaForOneSection) {
  // One strip, q = (h/b, alpha): A = pi rho b^4 [[l_hh, l_ha], [l_ah, l_aa]] per unit span.
  Study study = load_study_text(section_config(2.0), "section.toml", builtin_options(),
                                analyses::analysis_definitions());
  const OperatingPoint op = *study.operating_point;
  const BladeMatrices blade = study.structure->assemble(op, {});
  const double omega = 60.0;
  const auto a = study.aero->build(blade, op, 4, omega);
  const StripStation& s = blade.strips.front();
  AeroCase c;
  c.reduced_frequency = omega * s.semichord_m / s.fixed_flow->velocity_m_s;
  c.pivot = s.pivot;
  c.gap_chord = s.gap_chord;
  c.stagger_rad = s.stagger_rad;
  c.mach = s.fixed_flow->mach;
  c.ibpa_rad = 2.0 * std::numbers::pi / 4.0;
  const AeroCoefficients l = study.aero->coefficients(AeroRegime::subsonic, c);
  const double b = s.semichord_m, scale = std::numbers::pi * op.air_density_kg_m3 * std::pow(b, 4);
  EXPECT_NEAR(std::abs(a[1](0, 0) - scale * l.l_hh), 0.0, 1e-12 * scale * std::abs(l.l_hh));
  EXPECT_NEAR(std::abs(a[1](0, 1) - scale * l.l_ha), 0.0, 1e-12 * scale * std::abs(l.l_ha));
  EXPECT_NEAR(std::abs(a[1](1, 0) - scale * l.l_ah), 0.0, 1e-12 * scale * std::abs(l.l_ah));
  EXPECT_NEAR(std::abs(a[1](1, 1) - scale * l.l_aa), 0.0, 1e-12 * scale * std::abs(l.l_aa));
}

// The screening instances that rank modes before their frequency iteration:
// the supersonic plugin's `screening` switch (first rung, no estimate), the
// subsonic plugin's tolerance raised to 1e-3. Both stay within 2e-3 of the
// converged coefficients on strips of the paper's fan; the exact models are
// untouched.
TEST(AeroMatrix, ScreeningInstancesAreCoarseButClose) {
  const Study study =
      load_study(std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/tuned_design_point.toml",
                 builtin_options(), analyses::analysis_definitions());
  ASSERT_TRUE(study.aero);
  struct Strip {
    AeroRegime regime;
    double mach, k, gap, stagger_deg;
  };
  const Strip strips[] = {{AeroRegime::subsonic, 0.9, 0.45, 0.59, 52.8},
                          {AeroRegime::subsonic, 0.76, 0.51, 0.47, 44.4},
                          {AeroRegime::supersonic, 1.1, 0.42, 0.66, 57.7},
                          {AeroRegime::supersonic, 1.38, 0.36, 0.82, 66.9}};
  for (const Strip& s : strips) {
    for (double sigma_deg : {12.9, 90.0, 244.3}) {
      AeroCase c;
      c.mach = s.mach;
      c.reduced_frequency = s.k;
      c.gap_chord = s.gap;
      c.stagger_rad = s.stagger_deg * std::numbers::pi / 180.0;
      c.ibpa_rad = sigma_deg * std::numbers::pi / 180.0;
      const AeroCoefficients exact = study.aero->coefficients(s.regime, c);
      const AeroCoefficients cheap = study.aero->coefficients(s.regime, c, Accuracy::screening);
      const double scale = std::max(
          {std::abs(exact.l_hh), std::abs(exact.l_ha), std::abs(exact.l_ah), std::abs(exact.l_aa)});
      const double diff =
          std::max({std::abs(exact.l_hh - cheap.l_hh), std::abs(exact.l_ha - cheap.l_ha),
                    std::abs(exact.l_ah - cheap.l_ah), std::abs(exact.l_aa - cheap.l_aa)});
      EXPECT_LT(diff, 2e-3 * scale) << "M " << s.mach << ", sigma " << sigma_deg;
      EXPECT_LE(exact.error_estimate, 1e-6 * std::max(1.0, scale));
      EXPECT_GT(cheap.error_estimate, exact.error_estimate)
          << "the screening instance was not used";
    }
  }
}

// The paper's rotor at its design point, assembled.
struct DesignPointRow {
  Study study;
  OperatingPoint op;
  AssembledCascade cascade;
  const BladeMatrices& blade() const { return cascade.blades.front(); }
  int blades() const { return static_cast<int>(cascade.blades.size()); }
};

DesignPointRow design_point_row() {
  DesignPointRow row{
      load_study(std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/tuned_design_point.toml",
                 builtin_options(), analyses::analysis_definitions()),
      {},
      {}};
  row.op = row.study.operating_point.value();
  row.cascade = assemble_cascade(row.study, row.op);
  return row;
}

// Strip theory is a sum over strips: switching strips to another aero
// frequency one at a time adds up to switching them all, and switching all
// equals building at that frequency.
TEST(AeroMatrix, PerStripFrequenciesAddUpStripByStrip) {
  const DesignPointRow row = design_point_row();
  ASSERT_TRUE(row.study.aero);
  const Study& study = row.study;
  const OperatingPoint& op = row.op;
  const BladeMatrices& blade = row.blade();
  const int n = row.blades();
  const std::vector<int> phases = {3, 17};
  const double w0 = 1380.0, w1 = 1420.0;
  const auto a0 = study.aero->build(blade, op, n, w0, nullptr, &phases, Accuracy::screening);
  const auto a1 = study.aero->build(blade, op, n, w1, nullptr, &phases, Accuracy::screening);
  const std::size_t strips = blade.strips.size();
  const std::vector<double> all_w1(strips, w1);
  const auto a_all =
      study.aero->build(blade, op, n, w0, nullptr, &phases, Accuracy::screening, &all_w1);
  std::vector<Eigen::MatrixXcd> sum(a0.size());
  for (int r : phases) sum[r] = Eigen::MatrixXcd::Zero(a0[r].rows(), a0[r].cols());
  for (std::size_t j = 0; j < strips; ++j) {
    std::vector<double> one(strips, w0);
    one[j] = w1;
    const auto a_one =
        study.aero->build(blade, op, n, w0, nullptr, &phases, Accuracy::screening, &one);
    for (int r : phases) sum[r] += a_one[r] - a0[r];
  }
  for (int r : phases) {
    const double scale = a1[r].norm();
    EXPECT_LT((a_all[r] - a1[r]).norm(), 1e-14 * scale) << r;
    EXPECT_LT((sum[r] - (a1[r] - a0[r])).norm(), 1e-12 * scale) << r;
    EXPECT_GT((a1[r] - a0[r]).norm(), 1e-3 * scale) << "the frequencies barely differ";
  }
  const std::vector<double> wrong(strips + 1, w0);
  EXPECT_THROW(study.aero->build(blade, op, n, w0, nullptr, &phases, Accuracy::screening, &wrong),
               DomainError);
}

// The margin along a frequency range with a floor: exact wherever the dense
// sampling finds it below the floor, and never below the floor otherwise.
TEST(AeroMatrix, ResonanceMarginWithAFloorSkipsOnlyWhatCannotMatter) {
  const DesignPointRow row = design_point_row();
  const AeroMatrixBuilder& aero = *row.study.aero;
  const int n = row.blades();
  int below = 0;
  for (int r = 0; r < n; ++r) {
    const std::vector<int> phases = {r};
    std::vector<double> dense, sparse;
    const double m_dense =
        aero.resonance_margin_along(row.blade(), row.op, n, phases, 1300.0, 1450.0, &dense);
    const double m_sparse =
        aero.resonance_margin_along(row.blade(), row.op, n, phases, 1300.0, 1450.0, &sparse, 0.05);
    ASSERT_EQ(dense.size(), sparse.size());
    for (std::size_t j = 0; j < dense.size(); ++j) {
      if (dense[j] < 0.05) {
        ++below;
        EXPECT_LT(sparse[j], 0.05) << "phase " << r << ", strip " << j;
        EXPECT_NEAR(sparse[j], dense[j], 0.01) << "phase " << r << ", strip " << j;
      } else {
        EXPECT_GE(sparse[j], 0.05 - 0.01) << "phase " << r << ", strip " << j;
      }
    }
    EXPECT_EQ(m_dense < 0.05, m_sparse < 0.05) << r;
  }
  EXPECT_GT(below, 0) << "no strip came near a resonance: the test proves nothing";
}

double least_stable_mu(double reduced_velocity, double* frequency_ratio) {
  Study study = load_study_text(section_config(reduced_velocity), "section.toml", builtin_options(),
                                analyses::analysis_definitions());
  analyses::CascadeModesSettings settings;
  settings.reference_frequency_rad_s = 100.0;  // omega_alpha
  settings.iteration.tolerance = 1e-9;
  // The two structural branches; the p-k iteration also has a spurious
  // near-static root at nu << 1 (Theodorsen's 1/k^2 terms), not a flutter mode.
  settings.selection.min_frequency_ratio = 0.2;
  settings.selection.max_frequency_ratio = 1.5;
  const auto r = analyses::cascade_modes(study, *study.operating_point, settings);
  const auto& worst = r.modes[r.least_stable].summary;
  if (frequency_ratio) *frequency_ratio = worst.nu_bar;
  return worst.mu_bar;
}

// Re(q^H M q) from real products only, against the complex product written
// out term by term, for a matrix that is not symmetric (the identity holds
// whatever M's symmetry) and for a vector segment.
TEST(QuadraticForm, RealPartWithoutAComplexCopyOfTheMatrix) {
  Eigen::MatrixXd m(3, 3);
  m << 2.0, -1.0, 0.5, 0.3, 4.0, -2.0, 1.5, 0.25, 3.0;
  Eigen::VectorXcd q(5);
  q << std::complex<double>(9.0, 9.0), std::complex<double>(1.0, -2.0),
      std::complex<double>(0.5, 3.0), std::complex<double>(-1.5, 0.75),
      std::complex<double>(-7.0, 7.0);
  const Eigen::VectorXcd s = q.segment(1, 3);
  std::complex<double> direct = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) direct += std::conj(s[i]) * m(i, j) * s[j];
  EXPECT_NEAR(astromic::eigen::real_quadratic_form(q.segment(1, 3), m), direct.real(),
              1e-13 * std::abs(direct));
  EXPECT_NE(direct.imag(), 0.0) << "M not symmetric: q^H M q is not real";
  EXPECT_THROW(astromic::eigen::real_quadratic_form(q, m), std::invalid_argument);
}

TEST(EndToEnd, HodgesPierceSectionFluttersAtTheClassicalSpeed) {
  // Hodges & Pierce (2011), Sec. 5.x: a = -1/5, x_alpha = 1/10, mu = 20,
  // r_alpha^2 = 6/25, omega_h/omega_alpha = 2/5 with Theodorsen's
  // aerodynamics flutters at U/(b omega_alpha) ~ 2.18, omega/omega_alpha ~ 0.65.
  double lo = 1.5, hi = 2.6;
  ASSERT_LT(least_stable_mu(lo, nullptr), 0.0);
  ASSERT_GT(least_stable_mu(hi, nullptr), 0.0);
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (least_stable_mu(mid, nullptr) > 0 ? hi : lo) = mid;
  }
  double ratio = 0;
  least_stable_mu(0.5 * (lo + hi), &ratio);
  std::cout << "flutter at U/(b omega_alpha) = " << 0.5 * (lo + hi)
            << ", omega/omega_alpha = " << ratio << "\n";
  EXPECT_NEAR(0.5 * (lo + hi), 2.18, 0.005 * 2.18);
  EXPECT_NEAR(ratio, 0.65, 0.005 * 0.65 + 0.003);
}

}  // namespace
