// Mistuning through the whole chain (config -> typical sections -> Smith
// cascade aerodynamics -> solvers -> frequency iteration): Kaza & Kielb's
// MISER finding that alternate frequency mistuning stabilizes a cascade
// fluttering in torsion, and the solvers agreeing where more than one applies.
#include <gtest/gtest.h>

#include <algorithm>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "loader/builtin_plugins.hpp"
#include "test_support.hpp"

using namespace astromic;

namespace {

model::Study load(const std::vector<std::string>& overrides) {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  options.overrides = overrides;
  return model::load_study(std::string(ASTROMIC_TEST_CONFIG_DIR) + "/miser_cascade.toml", options,
                           analyses::analysis_definitions());
}

analyses::CascadeModesResult modes(const std::vector<std::string>& overrides) {
  const model::Study study = load(overrides);
  return analyses::cascade_modes(study, *study.operating_point,
                                 analyses::read_mode_settings(study.analysis_parameters));
}

double least_stable_mu(const analyses::CascadeModesResult& r) {
  return r.modes.at(r.least_stable).summary.mu_bar;
}

std::vector<std::string> alternate(double odd, double even) {
  return {"mistuning.plugin=alternate", "mistuning.family=torsion",
          "mistuning.odd_scale=" + std::to_string(odd),
          "mistuning.even_scale=" + std::to_string(even),
          "stability.families=[\"flap\", \"torsion\"]"};
}

TEST(Mistuning, AlternateFrequencyMistuningStabilizesTorsionalFlutter) {
  const auto tuned = modes({"stability.families=[\"flap\", \"torsion\"]"});
  const double mu_tuned = least_stable_mu(tuned);
  const auto& critical = tuned.modes[tuned.least_stable].summary;
  EXPECT_GT(mu_tuned, 0.0) << "the tuned cascade must flutter for this test to mean anything";
  EXPECT_GT(critical.ibpa_deg, 0.0);
  EXPECT_LT(critical.ibpa_deg, 180.0) << "flutter in a forward travelling wave";
  double previous = mu_tuned;
  for (double delta : {0.03, 0.05, 0.10}) {
    const double mu = least_stable_mu(modes(alternate(1 + delta, 1 - delta)));
    std::cout << "alternate +-" << delta << ": least stable mu = " << mu << " (tuned " << mu_tuned
              << ")\n";
    EXPECT_LT(mu, previous) << "more mistuning, more stability";
    previous = mu;
  }
  EXPECT_LT(previous, 0.0) << "+-10 % alternate mistuning stabilizes this cascade";
}

std::vector<double> sorted_mu(const analyses::CascadeModesResult& r) {
  std::vector<double> out;
  for (const auto& m : r.modes) out.push_back(m.summary.mu_bar);
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Mistuning, SolversAgreeThroughTheFramework) {
  auto base = alternate(1.05, 0.95);
  base.push_back("stability.frequency_iteration=false");
  auto with = [&](const std::string& solver) {
    auto o = base;
    o.push_back("solver.plugin=" + solver);
    return sorted_mu(modes(o));
  };
  const auto general = with("general_solver"), alt = with("alternate_solver"),
             automatic = with("auto_solver");
  ASSERT_EQ(general.size(), alt.size());
  for (std::size_t i = 0; i < general.size(); ++i) {
    EXPECT_NEAR(general[i], alt[i], 1e-10);
    EXPECT_NEAR(general[i], automatic[i], 1e-10);
  }
  // Zero mistuning in the general solver equals the tuned solver.
  auto tuned_general = with("general_solver");
  (void)tuned_general;
  auto zero = alternate(1.0, 1.0);
  zero.push_back("stability.frequency_iteration=false");
  auto z_general = zero, z_tuned = zero;
  z_general.push_back("solver.plugin=general_solver");
  z_tuned.push_back("solver.plugin=tuned_solver");
  z_tuned.push_back("mistuning.plugin=tuned");
  z_tuned.erase(std::remove_if(z_tuned.begin(), z_tuned.end(),
                               [](const std::string& s) {
                                 return s.rfind("mistuning.family", 0) == 0 ||
                                        s.rfind("mistuning.odd", 0) == 0 ||
                                        s.rfind("mistuning.even", 0) == 0 ||
                                        s == "mistuning.plugin=alternate";
                               }),
                z_tuned.end());
  const auto a = sorted_mu(modes(z_general)), b = sorted_mu(modes(z_tuned));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-10);
}

}  // namespace

// The least stable mode found with least_stable_only = n (and, if given,
// iteration tolerance tol) against the one found by iterating every mode of
// interest with the configured aerodynamics; the same mode, to within what
// the iteration tolerance leaves (the two iterations start from different
// frequencies): 2e-5 in mu_bar is the scatter that least_stable_only allows.
struct LeastStablePair {
  analyses::EigenSummary some, all;
};
LeastStablePair least_stable_against_all_modes(const std::string& config, double speed_rad_s,
                                               double axial_mach, int n, double tol = 0.0) {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  const model::Study study =
      model::load_study(std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/" + config, options,
                        analyses::analysis_definitions());
  OperatingPoint op = study.operating_point.value_or(OperatingPoint{});
  op.rotor_speed_rad_s = speed_rad_s;
  op.axial_mach = axial_mach;
  analyses::CascadeModesSettings settings = analyses::read_mode_settings(study.analysis_parameters);
  if (tol > 0.0) settings.iteration.tolerance = tol;
  settings.least_stable_only = n;
  const auto some = analyses::cascade_modes(study, op, settings);
  settings.least_stable_only = 0;
  const auto all = analyses::cascade_modes(study, op, settings);
  const LeastStablePair out{some.modes.at(some.least_stable).summary,
                            all.modes.at(all.least_stable).summary};
  std::cout << config << ": least stable mu_bar " << out.all.mu_bar << " at IBPA "
            << out.all.ibpa_deg << " deg, " << out.all.frequency_hz << " Hz; " << some.modes.size()
            << " of " << all.modes.size() << " modes iterated exactly\n";
  EXPECT_EQ(out.some.ibpa_index, out.all.ibpa_index);
  EXPECT_NEAR(out.some.mu_bar, out.all.mu_bar, 2e-5);
  EXPECT_NEAR(out.some.frequency_hz, out.all.frequency_hz,
              2.0 * settings.iteration.tolerance * out.all.frequency_hz);
  EXPECT_LT(some.modes.size(), all.modes.size()) << "nothing was left out";
  return out;
}

// On the alternately mistuned paper rotor at axial Mach 0.55 and 450 rad/s
// the frequency iteration moves the torsion cluster's modes past each other:
// the least stable after iteration (IBPA 218.6 deg, mu_bar -0.00246) is not
// among the four least stable at omega0, and a fixed count of four reported
// IBPA 38.6 deg with -0.00323 (so the boundary search at M 0.55 went to
// another root).
TEST(Mistuning, LeastStableOnlyFindsTheLeastStableOfAllModes) {
  least_stable_against_all_modes("flutter_boundary_alternate_mistuned.toml", 450.0, 0.55, 4);
}

// A tuned rotor with one mode per batch: the first batch still holds four
// modes. At M_ax 0.3, 378.6 rad/s the least stable mode (IBPA 51.4 deg,
// mu_bar about +3.7e-4) is the fourth at omega0 and changes by 1.9e-3 in its
// iteration, five times more than the three above it; an estimate from
// those three alone leaves it out.
TEST(Mistuning, LeastStableOnlyWithOneModePerBatchFindsTheOutlier) {
  least_stable_against_all_modes("tuned_design_point.toml", 378.6, 0.3, 1);
}

// A mode whose own frequency brings an acoustic resonance onto its phase:
// tuned rotor with torsional damping 0.002, M_ax 0.65, 349.6 rad/s. IBPA
// 90 deg is the fifth least stable at omega0 (mu_bar -5.3e-3) and the least
// stable after iteration (+1.6e-3, a narrow peak in rotor speed); the changes
// of the modes ahead of it say it cannot overtake. It is screened because a
// resonance passes within 0.05 rad of its phase on the way. (mu_bar is steep
// in frequency here: iteration tolerance 1e-6.)
TEST(Mistuning, LeastStableOnlyScreensModesNearAnAcousticResonance) {
  const auto r =
      least_stable_against_all_modes("flutter_boundary_tuned_damped.toml", 349.6, 0.65, 4, 1e-6);
  EXPECT_GT(r.all.mu_bar, 0.0);
}
