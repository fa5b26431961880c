// The mistuning_design analysis (docs/theory/sensitivities.md, section 7):
// the max_margin and min_mistuning designs of the MISER-type cascade
// verified by full runs, the enumeration of k-type assignments against
// Burnside's count of bracelets, the discrete design's alternate assignment
// against alternate mistuning, P(flutter) at spread 0 against the
// deterministic full run, and the flutter-boundary shift of a zero pattern.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/mistuning_design.hpp"
#include "loader/builtin_plugins.hpp"
#include "test_support.hpp"

using namespace astromic;
namespace design = analyses::design;

namespace {

// Number of k-colour necklaces of length n (words up to rotation), by
// Burnside's lemma over the cyclic group: rotation by j fixes k^gcd(j, n)
// words.
double necklaces(int n, int k) {
  double fixed = 0.0;
  for (int j = 0; j < n; ++j) fixed += std::pow(k, std::gcd(j, n));
  return fixed / n;
}

// Necklaces that use every one of k colours (inclusion-exclusion).
double necklaces_using_all(int n, int k) {
  double total = 0.0;
  double binomial = 1.0;  // C(k, j)
  for (int j = 0; j <= k; ++j) {
    total += (j % 2 == 0 ? 1.0 : -1.0) * binomial * necklaces(n, k - j);
    binomial = binomial * (k - j) / (j + 1);
  }
  return total;
}

std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::map<std::string, std::string> row;
    std::stringstream cells(line);
    std::size_t i = 0;
    for (std::string c; std::getline(cells, c, ',') && i < header.size(); ++i) row[header[i]] = c;
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

TEST(DesignTypes, AssignmentsAreTheNecklacesThatUseEveryType) {
  // Every period allowed: all assignments of N blades to k types.
  EXPECT_EQ(design::type_assignments(8, 2, 8, false).size(),
            static_cast<std::size_t>(necklaces_using_all(8, 2)));  // 34
  EXPECT_EQ(design::type_assignments(6, 3, 6, false).size(),
            static_cast<std::size_t>(necklaces_using_all(6, 3)));  // 91
  EXPECT_EQ(design::type_assignments(9, 2, 9, false).size(),
            static_cast<std::size_t>(necklaces_using_all(9, 2)));  // odd N: 58
  // Periods dividing 28 up to 7 (1, 2, 4, 7): the necklaces of length 7 and
  // of length 4 (which include the period-2 one) that use both types,
  // 18 + 4 = 22 (a word with periods 4 and 7 has period 1).
  const auto n28 = design::type_assignments(28, 2, 7, false);
  EXPECT_EQ(n28.size(),
            static_cast<std::size_t>(necklaces_using_all(7, 2) + necklaces_using_all(4, 2)));
  // The alternate assignment is among them, with period 2, first.
  EXPECT_EQ(design::period_of(n28.front()), 2);
  EXPECT_EQ(design::assignment_text(n28.front()), "0101010101010101010101010101");
  // Canonical forms are invariant: a rotated copy maps back, a mirrored one
  // (not a symmetry of a staggered cascade) need not.
  for (const auto& a : design::type_assignments(8, 3, 8, false)) {
    std::vector<int> image(a.size());
    for (std::size_t s = 0; s < a.size(); ++s) image[s] = a[(s + 3) % a.size()];
    EXPECT_EQ(design::canonical_assignment(image, 3, false), a);
  }
  EXPECT_NE(design::canonical_assignment({0, 0, 1, 0, 1, 1, 1}, 2, false),
            design::canonical_assignment({1, 1, 1, 0, 1, 0, 0}, 2, false));
  // With relabelling, 0001 and 0111 are one design: fewer classes (binary
  // necklaces of length 8 up to complement, OEIS A000013: 20, less the
  // constant one).
  EXPECT_EQ(design::type_assignments(8, 2, 8, true).size(), 19u);
  // k = 2 screening values +-delta_max: the alternate assignment is the
  // alternate pattern.
  EXPECT_EQ(design::typed_pattern(n28.front(), design::screening_values(2, 0.05)),
            design::alternate_pattern(28, 0.05));
}

namespace {

std::string miser_design(const std::string& design) {
  std::string text =
      astromic::testing::read_text(std::string(ASTROMIC_TEST_CONFIG_DIR) + "/miser_cascade.toml");
  const std::string from = "analysis = \"stability\"";
  text.replace(text.find(from), from.size(), "analysis = \"mistuning_design\"");
  const std::string section = "[stability]";
  text.replace(text.find(section), section.size(), "[mistuning_design]\n" + design);
  return text;
}

}  // namespace

// The rows of design_runs.csv of the MISER-type `design` run by the CLI in
// `dir` (results in dir/out; a test failure when the run fails).
std::vector<std::map<std::string, std::string>> design_runs(const std::filesystem::path& dir,
                                                            const std::string& design) {
  astromic::testing::write_text(dir / "design.toml", miser_design(design));
  const auto run = astromic::testing::run_cli("run design.toml -o out", dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  std::cout << astromic::testing::read_text(dir / "out" / "design_runs.csv");
  return read_csv(dir / "out" / "design_runs.csv");
}

TEST(MistuningDesign, MaxMarginIsVerifiedAndNeverWorseThanAlternate) {
  const auto dir = astromic::testing::fresh_dir("design_a");
  const auto rows =
      design_runs(dir,
                  "problem = \"max_margin\"\nparameter = \"frequency:torsion\"\n"
                  "delta_max = [0.02]\nrandom_starts = 1\nmax_evaluations = 15\nblade_types = 2\n");
  // Every start: the verified run agrees with the optimiser's last value.
  int starts = 0;
  double alternate = 0.0, best = 1e300;
  for (const auto& row : rows) {
    const double verified = std::stod(row.at("verified_worst_mu_bar"));
    if (row.at("status") == "discrete") {  // the best design with 2 blade types, verified
      EXPECT_LT(verified, std::stod(row.at("alternate_worst_mu_bar")) + 1e-12);
      continue;
    }
    alternate = std::stod(row.at("alternate_worst_mu_bar"));
    EXPECT_NEAR(std::stod(row.at("optimiser_worst_mu_bar")), verified, 1e-6);
    best = std::min(best, verified);
    ++starts;
  }
  EXPECT_EQ(starts, 2);
  EXPECT_LE(best, alternate + 1e-12) << "the optimum is never worse than alternate +-delta_max";
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "pattern_dmax_2.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "pattern_dmax_2_types_2.csv"));
}

TEST(MistuningDesign, MinMistuningMeetsTheMarginWithLessThanTheAlternateBound) {
  const auto rows =
      design_runs(astromic::testing::fresh_dir("design_b"),
                  "problem = \"min_mistuning\"\nparameter = \"frequency:torsion\"\n"
                  "delta_max = [0.1]\nmargin = 1e-3\nrandom_starts = 0\nmax_evaluations = 20\n");
  ASSERT_FALSE(rows.empty());
  EXPECT_LE(std::stod(rows[0].at("verified_worst_mu_bar")), -1e-3 + 1e-6)
      << "verified: every mode meets the margin";
  EXPECT_LT(std::stod(rows[0].at("size_max")), 0.1) << "smaller than the bound";
  EXPECT_GT(std::stod(rows[0].at("size_max")), 0.0);
}

// The MISER-type cascade of 8 typical sections: at 2 % frequency mistuning
// it still flutters, at 10 % alternate mistuning is stable (both verified).
TEST(MistuningDesign, DiscreteAlternateAndRobustnessAtSpreadZeroAgreeWithFullRuns) {
  const auto dir = astromic::testing::fresh_dir("design_typed");
  astromic::testing::write_text(
      dir / "design.toml",
      miser_design("problem = \"max_margin\"\nparameter = \"frequency:torsion\"\n"
                   "delta_max = [0.02, 0.1]\nrandom_starts = 0\nmax_evaluations = 10\n"
                   "blade_types = 2\ntype_period_max = 4\ntype_candidates = 2\n"
                   "robustness_spreads = [0.0, 0.01]\nrobustness_samples = 6\n"
                   "robustness_property = \"omega_alpha\"\n"));
  const auto run = astromic::testing::run_cli("run design.toml -o out", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto out = dir / "out";
  std::cout << astromic::testing::read_text(out / "summary.md");

  // Discrete: the k = 2 alternate assignment at the screening values +-d is
  // alternate mistuning +-d: the same worst mu_bar as the alternate pattern's
  // own full run; every optimised candidate verified no worse than it started.
  const auto typed = read_csv(out / "discrete_design.csv");
  ASSERT_EQ(typed.size(), 2u * 4u);  // 01, 0001, 0011, 0111 at two sizes
  int alternates = 0;
  for (const auto& row : typed) {
    if (row.at("assignment") == "01010101") {
      ++alternates;
      EXPECT_NEAR(std::stod(row.at("screened_worst_mu_bar")),
                  std::stod(row.at("alternate_worst_mu_bar")), 1e-7);
    }
    if (row.at("optimised") == "true") {
      EXPECT_LE(std::stod(row.at("verified_worst_mu_bar")),
                std::stod(row.at("screened_worst_mu_bar")) + 1e-7);
      EXPECT_NEAR(std::stod(row.at("verified_worst_mu_bar")),
                  std::stod(row.at("optimiser_worst_mu_bar")), 1e-6);
    }
  }
  EXPECT_EQ(alternates, 2);

  // Robustness at spread 0: P(flutter) is the verdict of the verified full
  // run (a different solver: the statistics' per-sample one), and mu_bar
  // agrees with it.
  const auto robust = read_csv(out / "robustness.csv");
  ASSERT_FALSE(robust.empty());
  int stable = 0, unstable = 0;
  for (const auto& row : robust) {
    if (std::stod(row.at("spread")) != 0.0) {
      const double p = std::stod(row.at("p_flutter"));
      EXPECT_GE(p, std::stod(row.at("wilson_low")) - 1e-12);
      EXPECT_LE(p, std::stod(row.at("wilson_high")));
      continue;
    }
    const double verified = std::stod(row.at("verified_worst_mu_bar"));
    EXPECT_EQ(std::stod(row.at("p_flutter")), verified > 0.0 ? 1.0 : 0.0) << row.at("pattern");
    EXPECT_NEAR(std::stod(row.at("mu_bar_p50")), verified, 1e-6);
    (verified > 0.0 ? unstable : stable)++;
  }
  EXPECT_GT(stable, 0) << "a stable pattern is among the checks";
  EXPECT_GT(unstable, 0) << "an unstable pattern is among the checks";
  EXPECT_TRUE(std::filesystem::exists(out / "pattern_dmax_10_types_2.csv"));
}

namespace {

model::Study load_design_point() {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  return model::load_study(
      std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/tuned_design_point.toml", options,
      analyses::analysis_definitions());
}

}  // namespace

// The NASA fan at axial Mach 0.55: a zero pattern moves the boundary by 0
// (solved as an alternate cascade, a different solver path from the tuned
// one), and alternate GJ +-10 % moves it above the design speed.
TEST(MistuningDesign, BoundaryShiftOfAZeroPatternIsZero) {
  model::Study study = load_design_point();
  auto settings = analyses::read_mode_settings(study.analysis_parameters);
  settings.least_stable_only = 4;
  settings.iteration.tolerance = 1e-6;
  analyses::LineSpec spec;
  spec.over_speed = true;
  spec.fixed = 0.55;
  // A short line around the boundary, so that the test stays fast.
  spec.lo = 322.0;
  spec.hi = 340.0;
  spec.scan_points = 2;
  spec.tolerance = 5e-4;
  spec.sustained_width = 0.04 * (spec.hi - spec.lo);
  const std::vector<BladeModification> zero(28);
  const auto tuned =
      design::sustained_boundary(study, zero, MistuningSymmetry::tuned, spec, settings);
  const auto as_alternate =
      design::sustained_boundary(study, zero, MistuningSymmetry::alternate, spec, settings);
  ASSERT_TRUE(tuned.found);
  ASSERT_TRUE(as_alternate.found);
  std::cout << "tuned boundary " << tuned.speed_rad_s << " rad/s (" << tuned.evaluations
            << " solves), as alternate " << as_alternate.speed_rad_s << "\n";
  EXPECT_NEAR(as_alternate.speed_rad_s - tuned.speed_rad_s, 0.0, 2.0 * spec.tolerance * 330.0);
  // The flutter_boundary analysis' tuned boundary at M_ax 0.55 (docs/validation.md).
  EXPECT_NEAR(tuned.speed_rad_s, 330.9, 1.0);
  // The pattern is applied: alternate GJ +-10 % is stable on the whole line
  // (its boundary lies above 400 rad/s, docs/validation.md).
  std::vector<BladeModification> alternate(28);
  for (std::size_t s = 0; s < alternate.size(); ++s)
    alternate[s].property_scale["GJ"] = s % 2 == 0 ? 1.1 : 0.9;
  const auto mistuned =
      design::sustained_boundary(study, alternate, MistuningSymmetry::alternate, spec, settings);
  EXPECT_FALSE(mistuned.found) << mistuned.speed_rad_s;
  EXPECT_EQ(mistuned.reason, "stable over the whole search range");
  EXPECT_FALSE(study.mistuning && study.mistuning->symmetry() != MistuningSymmetry::tuned)
      << "the study's own pattern is restored";
}
