// Mistuning statistics: the random stream against Random123's published
// known-answer vector and closed-form quantiles, the Wilson interval
// against its closed form, the aero table against the aerodynamics it
// replaces, the fast sample solve against the exact frequency iteration,
// and the acceptance cases of the analysis (tuned fan at spread 0 flutters
// with the tuned design point's mu_bar; the alternate pattern does not;
// results independent of the thread count; one sample rerun on its own).
#include <gtest/gtest.h>

#include <array>
#include <astromic/errors.hpp>
#include <cmath>
#include <regex>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_statistics_random.hpp"
#include "analyses/mistuning_statistics_solver.hpp"
#include "analyses/mistuning_statistics_summary.hpp"
#include "eigen/mode_tracking.hpp"
#include "loader/builtin_plugins.hpp"
#include "model/frequency_iteration.hpp"
#include "model/strip_flow.hpp"
#include "test_support.hpp"

using namespace astromic;
namespace st = astromic::analyses::statistics;

namespace {

const std::string kConfig =
    std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/random_mistuning_statistics.toml";

model::Study load(const std::string& file, const std::vector<std::string>& overrides = {}) {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  options.overrides = overrides;
  return model::load_study(file, options, analyses::analysis_definitions());
}

// A number from results.json by key path "a.b" (first match of each key).
double json_number(const std::string& text, const std::string& key) {
  const std::regex pattern("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(text, m, pattern)) return std::nan("");
  return std::stod(m[1].str());
}

}  // namespace

TEST(RandomStream, PhiloxMatchesRandom123KnownAnswer) {
  // Random123 kat_vectors: philox4x64 10 rounds, counter 0 and key 0.
  const auto r = st::philox4x64_10({0, 0, 0, 0}, {0, 0});
  EXPECT_EQ(r[0], 0x16554d9eca36314cULL);
  EXPECT_EQ(r[1], 0xdb20fe9d672d0fdcULL);
  EXPECT_EQ(r[2], 0xd7e772cee186176bULL);
  EXPECT_EQ(r[3], 0x7e68b68aec7ba23bULL);
}

TEST(RandomStream, NormalQuantileMatchesTabulatedValues) {
  // Standard tables (Abramowitz & Stegun 26.2): z_0.975 = 1.959963984540054,
  // z_0.95 = 1.644853626951472, z_0.999 = 3.090232306167813.
  EXPECT_NEAR(st::normal_quantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(st::normal_quantile(0.05), -1.644853626951472, 1e-13);
  EXPECT_NEAR(st::normal_quantile(0.999), 3.090232306167813, 1e-12);
  EXPECT_EQ(st::normal_quantile(0.5), 0.0);
  for (double p = 1e-12; p < 1.0; p = p < 0.5 ? p * 3.7 : 1.0 - (1.0 - p) / 3.7) {
    EXPECT_NEAR(st::normal_cdf(st::normal_quantile(p)), p, 1e-14 + 1e-12 * std::min(p, 1 - p)) << p;
    if (1.0 - p < 1e-10) break;
  }
}

TEST(RandomStream, UniformIsOpenAndFactorsFollowTheirLaw) {
  EXPECT_GT(st::unit_open(0), 0.0);
  EXPECT_LT(st::unit_open(~0ULL), 1.0);
  const int n = 20000;
  for (auto d :
       {st::Distribution::normal, st::Distribution::truncated_normal, st::Distribution::uniform}) {
    st::FactorLaw law{d, 0.05, 1.5};
    const auto f = st::sample_factors(7, 2, 3, n, law);
    double mean = 0, var = 0, lo = 1e9, hi = -1e9;
    for (double x : f) {
      mean += x / n;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    for (double x : f) var += (x - mean) * (x - mean) / (n - 1);
    // Closed-form standard deviations: normal sigma; uniform w / sqrt 3;
    // normal truncated at c: sigma sqrt(1 - 2 c phi(c) / (2 Phi(c) - 1)).
    double sd = 0.05;
    if (d == st::Distribution::uniform) sd = 0.05 / std::sqrt(3.0);
    if (d == st::Distribution::truncated_normal) {
      const double c = 1.5, phi = std::exp(-0.5 * c * c) / std::sqrt(2 * M_PI);
      sd = 0.05 * std::sqrt(1 - 2 * c * phi / (2 * st::normal_cdf(c) - 1));
    }
    EXPECT_NEAR(mean, 1.0, 4 * sd / std::sqrt(n)) << st::to_string(d);
    EXPECT_NEAR(std::sqrt(var), sd, 0.03 * sd) << st::to_string(d);
    if (d == st::Distribution::truncated_normal) {
      EXPECT_GE(lo, 1 - 1.5 * 0.05);
      EXPECT_LE(hi, 1 + 1.5 * 0.05);
    }
    if (d == st::Distribution::uniform) {
      EXPECT_GE(lo, 0.95);
      EXPECT_LE(hi, 1.05);
    }
  }
  // Spread 0 draws exactly 1; a sample's stream depends only on its indices.
  for (double x : st::sample_factors(1, 0, 5, 28, st::FactorLaw{st::Distribution::normal, 0.0}))
    EXPECT_EQ(x, 1.0);
  EXPECT_EQ(st::sample_factors(1, 3, 5, 28, st::FactorLaw{st::Distribution::normal, 0.02}),
            st::sample_factors(1, 3, 5, 28, st::FactorLaw{st::Distribution::normal, 0.02}));
  EXPECT_NE(st::sample_factors(1, 3, 5, 28, st::FactorLaw{st::Distribution::normal, 0.02}),
            st::sample_factors(1, 3, 6, 28, st::FactorLaw{st::Distribution::normal, 0.02}));
}

TEST(Statistics, WilsonIntervalMatchesClosedForms) {
  // k = 0: [0, z^2 / (n + z^2)]; k = n: [n / (n + z^2), 1].
  const double z2 = 1.959963984540054 * 1.959963984540054;
  auto [lo0, hi0] = st::wilson(0, 10);
  EXPECT_NEAR(lo0, 0.0, 1e-15);
  EXPECT_NEAR(hi0, z2 / (10 + z2), 1e-14);
  auto [lo1, hi1] = st::wilson(10, 10);
  EXPECT_NEAR(lo1, 10 / (10 + z2), 1e-14);
  EXPECT_NEAR(hi1, 1.0, 1e-15);
  // Wilson (1927) example in Newcombe (Stat. Med. 1998) Table I: 81/263 -> 0.2553, 0.3662.
  auto [lo, hi] = st::wilson(81, 263);
  EXPECT_NEAR(lo, 0.2553, 5e-5);
  EXPECT_NEAR(hi, 0.3662, 5e-5);
  EXPECT_DOUBLE_EQ(st::percentile({1, 2, 3, 4, 5}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(st::percentile({1, 2, 3, 4}, 0.05), 1.15);
}

TEST(Statistics, AeroTableReproducesTheAerodynamics) {
  const model::Study study = load(kConfig);
  const OperatingPoint op = *study.operating_point;
  const BladeMatrices blade = study.structure->assemble(op, BladeModification{});
  const int n = study.structure->geometry().blade_count;
  const double omega0 = 1391.1, lo = 0.97 * omega0, hi = 1.03 * omega0;
  const st::AeroTable table(study, blade, op, n, lo, hi, 1e-6, 2);
  std::cout << "aero table: " << table.cases() << " cases, " << table.resonances()
            << " resonances, " << table.pieces() << " pieces, " << table.evaluations()
            << " evaluations, exact share " << table.rough_fraction() << ", error estimate "
            << table.error_estimate() << "\n";
  EXPECT_LT(table.rough_fraction(), 1e-3);
  EXPECT_LT(table.error_estimate(), 1e-6);

  // Every acoustic resonance in the range is a breakpoint. Independent of
  // the plugins: a cascade mode is cut on (resonant) when the interblade
  // phase is sigma = 2 k (s/c) M (M sin xi +- sqrt(1 - M^2 cos^2 xi)) /
  // (1 - M^2) mod 2 pi (e.g. Verdon, AGARD-R-779 (1993), the cut-off
  // condition; both the subsonic and the supersonic theory share it); k
  // is linear in omega, so the roots in [lo, hi] are counted in closed form.
  int expected_total = 0;
  for (std::size_t j = 0; j < blade.strips.size(); ++j) {
    const StripStation& s = blade.strips[j];
    const model::StripFlow flow = model::strip_flow(s, op);
    const model::TheoryChoice theory =
        model::choose_theory(flow.chordwise_mach, study.aero->rule());
    ASSERT_FALSE(theory.blended());
    const double m = theory.mach_used, xi = s.stagger_rad;
    const double k_per_omega = s.semichord_m / flow.chordwise_velocity_m_s;
    const double root = std::sqrt(1.0 - m * m * std::cos(xi) * std::cos(xi));
    for (int r = 0; r < n; ++r) {
      const double sigma = 2.0 * M_PI * r / n;
      int expected = 0;
      std::vector<double> closed_form;
      for (double sign : {1.0, -1.0}) {
        // sigma_res = slope * omega.
        const double slope =
            2.0 * k_per_omega * s.gap_chord * m * (m * std::sin(xi) + sign * root) / (1.0 - m * m);
        for (int q = -20; q <= 20; ++q) {
          const double omega = (sigma + 2.0 * M_PI * q) / slope;
          if (omega > lo && omega < hi) closed_form.push_back(omega);
        }
      }
      expected = static_cast<int>(closed_form.size());
      expected_total += expected;
      const auto& found = table.series(static_cast<int>(j), r).resonances_rad_s;
      ASSERT_EQ(static_cast<int>(found.size()), expected) << "strip " << j << " phase " << r;
      std::sort(closed_form.begin(), closed_form.end());
      for (int i = 0; i < expected; ++i)
        EXPECT_NEAR(found[i], closed_form[i], 1e-9 * omega0) << "strip " << j << " phase " << r;
    }
  }
  EXPECT_EQ(table.resonances(), expected_total);
  EXPECT_GT(expected_total, 0) << "the design point has resonances in +-3 %";

  // Blade-row matrices at frequencies between the table's points.
  double worst = 0, scale = 0;
  for (double ratio = 0.9713; ratio < 1.03; ratio += 0.0117) {
    const double w = ratio * omega0;
    std::vector<Eigen::MatrixXcd> a;
    table.evaluate(w, a);
    const auto exact = study.aero->build(blade, op, n, w);
    for (int r = 0; r < n; ++r) {
      scale = std::max(scale, exact[r].cwiseAbs().maxCoeff());
      worst = std::max(worst, (a[r] - exact[r]).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst / scale, 1e-6);

  // At the branch points: each case next to each of its resonances (1e-3,
  // 1e-4 and 1e-5 relative away, both sides), values and slopes against the
  // plugin; a Chebyshev series in omega itself cannot follow the square
  // root there.
  int near_checked = 0;
  for (std::size_t j = 0; j < blade.strips.size(); ++j) {
    const StripStation& s = blade.strips[j];
    const model::StripFlow flow = model::strip_flow(s, op);
    const model::TheoryChoice theory =
        model::choose_theory(flow.chordwise_mach, study.aero->rule());
    for (int r = 0; r < n; ++r) {
      const st::CaseSeries& series = table.series(static_cast<int>(j), r);
      auto exact = [&](double w) {
        AeroCase c;
        c.reduced_frequency = w * s.semichord_m / flow.chordwise_velocity_m_s;
        c.gap_chord = s.gap_chord;
        c.stagger_rad = s.stagger_rad;
        c.ibpa_rad = 2.0 * M_PI * r / n;
        c.pivot = s.pivot;
        const auto l = study.aero->strip_coefficients(theory, c);
        return std::array<std::complex<double>, 4>{l.l_hh, l.l_ha, l.l_ah, l.l_aa};
      };
      for (double centre : series.resonances_rad_s)
        for (double offset : {1e-3, 1e-4, 1e-5})
          for (double side : {-1.0, 1.0}) {
            const double w = centre * (1.0 + side * offset);
            if (w <= lo || w >= hi) continue;
            std::complex<double> v[4], d[4];
            ASSERT_TRUE(series.evaluate(w, v, d)) << "outside the gap";
            const auto e = exact(w);
            double size = 1.0;
            for (int q = 0; q < 4; ++q) size = std::max(size, std::abs(e[q]));
            for (int q = 0; q < 4; ++q)
              EXPECT_LT(std::abs(v[q] - e[q]) / size, 1e-6)
                  << "strip " << j << " phase " << r << " offset " << side * offset;
            // Slope: central difference over 1 % of the distance to the resonance.
            const double h = 1e-2 * offset * centre;
            const auto up = exact(w + h), down = exact(w - h);
            for (int q = 0; q < 4; ++q) {
              const std::complex<double> fd = (up[q] - down[q]) / (2.0 * h);
              EXPECT_LT(std::abs(d[q] - fd), 1e-3 * std::max(std::abs(fd), size / centre))
                  << "strip " << j << " phase " << r << " offset " << side * offset;
            }
            ++near_checked;
          }
    }
  }
  EXPECT_GT(near_checked, 10);
}

namespace {

// The design point of kConfig, its aero table over [lo, hi] x omega0 and
// its mode settings: what the sample-solve tests start from.
struct DesignPointSamples {
  DesignPointSamples(double lo, double hi, double table_tolerance)
      : study(load(kConfig)),
        op(*study.operating_point),
        n(study.structure->geometry().blade_count),
        table(study, study.structure->assemble(op, BladeModification{}), op, n, lo * omega0,
              hi * omega0, table_tolerance) {
    settings.modes = analyses::read_mode_settings(study.analysis_parameters);
  }
  /// The blades with GJ scaled by `gj_scale` (one factor per blade).
  std::vector<BladeMatrices> blades(const std::vector<double>& gj_scale) const {
    std::vector<BladeMatrices> out;
    for (double f : gj_scale) {
      BladeModification m;
      m.property_scale["GJ"] = f;
      out.push_back(study.structure->assemble(op, m));
    }
    return out;
  }
  const double omega0 = 1391.1;
  const model::Study study;
  const OperatingPoint op;
  const int n;
  const st::AeroTable table;
  st::SampleSolveSettings settings;
};

}  // namespace

TEST(Statistics, FastSampleSolveMatchesExactFrequencyIteration) {
  const DesignPointSamples point(0.97, 1.03, 1e-4);
  const auto& [omega0, study, op, n, table, settings] = point;
  for (int sample = 0; sample < 2; ++sample) {
    const std::vector<BladeMatrices> blades = point.blades(
        st::sample_factors(11, 1, sample, n, st::FactorLaw{st::Distribution::normal, 0.03}));
    const auto fast = st::least_stable_mode(study, op, omega0, blades, MistuningSymmetry::general,
                                            &table, settings);
    // Exact: every torsion mode iterated with full solves and exact aero.
    model::AssembledCascade cascade{blades, MistuningSymmetry::general};
    CascadeProblem problem;
    const auto start = model::solve_cascade(study, cascade, op, omega0, omega0, &problem);
    std::vector<CascadeEigenpair> chosen;
    for (const auto& p : start) {
      const auto s = analyses::summarize(p, problem, blades);
      if (s.family == ModeFamily::torsion && s.nu_bar > 0.7 && s.nu_bar < 1.3) chosen.push_back(p);
    }
    const auto iterated =
        model::iterate_frequencies(study, cascade, op, omega0, chosen, settings.modes.iteration);
    double exact = -1e300;
    for (const auto& m : iterated) {
      ASSERT_TRUE(m.converged);
      exact = std::max(exact, analyses::summarize(m.pair, problem, blades).mu_bar);
    }
    std::cout << "sample " << sample << ": fast " << fast.summary.mu_bar << " exact " << exact
              << " (" << fast.modes_iterated << " of " << chosen.size() << " modes iterated)\n";
    ASSERT_TRUE(fast.found && fast.converged);
    EXPECT_NEAR(fast.summary.mu_bar, exact, 2e-4);
    EXPECT_NEAR(fast.summary.mu_bar, exact, 1e-6) << "both iterate the same fixed point";
  }
}

// The counting shared by mistuning_statistics and mistuning_design's
// robustness: unconverged samples are counted, left out of every number,
// and beyond the allowed share fail with a ConvergenceError naming them.
TEST(Statistics, UnconvergedSamplesAreCountedNeverNumbers) {
  using st::SampleOutcome;
  const std::vector<SampleOutcome> outcomes = {
      {true, 0.002}, {false, 123.0}, {true, -0.001}, {true, 0.003}, {false, -7.0}};
  const auto s = st::summarize_samples(outcomes);
  EXPECT_EQ(s.samples, 5u);
  EXPECT_EQ(s.converged, 3u);
  EXPECT_EQ(s.unconverged, 2u);
  EXPECT_EQ(s.flutter, 2u);
  EXPECT_DOUBLE_EQ(s.p_flutter, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.mu_mean, (0.002 - 0.001 + 0.003) / 3.0);
  EXPECT_DOUBLE_EQ(s.mu_p50, 0.002);
  const auto w = st::wilson(2, 3);
  EXPECT_EQ(s.wilson_low, w.first);
  EXPECT_EQ(s.wilson_high, w.second);
  // One solve standing for 10 samples (spread 0).
  const auto d = st::summarize_samples({{true, 0.5}}, 10);
  EXPECT_EQ(d.samples, 10u);
  EXPECT_EQ(d.flutter, 10u);
  EXPECT_TRUE(std::isnan(st::summarize_samples({{false, 1.0}}).p_flutter));
  EXPECT_NO_THROW(st::check_unconverged(s, 0.4, "group", "units 1, 4"));
  try {
    st::check_unconverged(s, 0.39, "group", "units 1, 4");
    ADD_FAILURE() << "2 of 5 is more than 0.39";
  } catch (const ConvergenceError& e) {
    EXPECT_NE(std::string(e.what()).find("2 of 5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("units 1, 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(st::check_unconverged(s, 0.0, "group", ""), ConvergenceError);
}

// Through the CLI: every sample unconverged (one iteration at tolerance
// 1e-12). Allowed (max_unconverged_fraction = 1): results written, each
// row converged = false with no mu_bar, the count in statistics.csv and
// results.json, which says converged = false and names the units.
TEST(Statistics, UnconvergedSamplesInTheResults) {
  using astromic::testing::fresh_dir;
  using astromic::testing::read_text;
  using astromic::testing::run_cli;
  const auto dir = fresh_dir("mistuning_statistics_unconverged");
  const std::string s =
      " --set mistuning_statistics.samples=2 --set 'mistuning_statistics.spreads=[0.03]'"
      " --set 'mistuning_statistics.intentional=[\"tuned\"]'"
      " --set 'mistuning_statistics.aero_table_frequency_ratio=[0.97, 1.03]'"
      " --set mistuning_statistics.aero_table_tolerance=1e-4"
      " --set 'mistuning_statistics.unconverged_modes=\"report\"'"
      " --set mistuning_statistics.max_iterations=1"
      " --set mistuning_statistics.iteration_tolerance=1e-12"
      " --set mistuning_statistics.max_unconverged_fraction=1";
  auto run = run_cli("run '" + kConfig + "' -o out" + s, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("unit 1 (operating point 0, pattern tuned, spread 0.03, sample 1)"),
            std::string::npos)
      << run.err;
  const std::string samples = read_text(dir / "out" / "samples.csv");
  EXPECT_NE(samples.find("\n1,0,446.8,0.55,tuned,0,0.03,1,1,false,,,,,,,"), std::string::npos)
      << samples;
  const std::string stats = read_text(dir / "out" / "statistics.csv");
  EXPECT_NE(stats.find(",unconverged,"), std::string::npos) << stats;
  EXPECT_NE(stats.find("tuned,0,0.03,2,0,2,0,null,"), std::string::npos) << stats;
  const std::string json = read_text(dir / "out" / "results.json");
  EXPECT_NE(json.find("\"unconverged\": 2"), std::string::npos);
  EXPECT_NE(json.find("\"converged\": false"), std::string::npos);
}

// Alternate GJ +-10 % with 1 % random scatter on top (the draw of unit 77
// of the shipped config with samples = 8: seed 1, spread index 2, sample
// 5). The 28 torsion modes form two families of 14 close modes, and the
// aerodynamics' change between omega0 and a family's own frequency (about
// 3 %) mixes the modes of a family: a first-order prediction per mode
// ranks them wrongly (it reported -0.00479 here, where the least stable
// mode has -0.00215). Reference: every torsion mode iterated by brute
// force, a full eigen-solve at each aero frequency and the mode followed
// by MAC, with the same tabulated aerodynamics (the table is checked
// against the plugins in AeroTableReproducesTheAerodynamics; what is
// checked here is the ranking and the following of the modes).
TEST(Statistics, AlternatePlusRandomFindsTheLeastStableMode) {
  const DesignPointSamples point(0.94, 1.06, 1e-5);
  const auto& [omega0, study, op, n, table, settings] = point;
  auto gj = st::sample_factors(1, 2, 5, n, st::FactorLaw{st::Distribution::normal, 0.01});
  for (std::size_t b = 0; b < gj.size(); ++b) gj[b] *= b % 2 == 0 ? 1.1 : 0.9;
  const std::vector<BladeMatrices> blades = point.blades(gj);
  const auto fast = st::least_stable_mode(study, op, omega0, blades, MistuningSymmetry::general,
                                          &table, settings);

  CascadeProblem problem;
  problem.blade_count = n;
  problem.reference_frequency_rad_s = omega0;
  problem.symmetry = MistuningSymmetry::general;
  for (const auto& b : blades) {
    problem.mass.push_back(b.mass);
    problem.stiffness.push_back(b.stiffness);
  }
  table.evaluate(omega0, problem.aero);
  const auto start = study.solver->solve(problem);
  double exact = -1e300;
  int modes = 0;
  for (const auto& p : start) {
    const auto s = analyses::summarize(p, problem, blades);
    if (s.family != ModeFamily::torsion || s.nu_bar < 0.7 || s.nu_bar > 1.3) continue;
    ++modes;
    CascadeEigenpair mode = p;
    double omega = model::mode_frequency_rad_s(p, omega0), last = 0.0, last_residual = 0.0;
    bool converged = false;
    for (int it = 0; it < 30 && !converged; ++it) {
      CascadeProblem at = problem;
      table.evaluate(omega, at.aero);
      double best = -1.0;
      CascadeEigenpair next;
      for (const auto& q : study.solver->solve(at)) {
        const double mac = eigen::modal_assurance(mode.blade_coordinates, q.blade_coordinates);
        if (mac > best) {
          best = mac;
          next = q;
        }
      }
      mode = next;
      const double residual = model::mode_frequency_rad_s(mode, omega0) - omega;
      converged = std::abs(residual) <= 1e-9 * omega;
      const double step = it > 0 ? omega - residual * (omega - last) / (residual - last_residual)
                                 : omega + residual;
      last = omega;
      last_residual = residual;
      omega = step;
    }
    ASSERT_TRUE(converged);
    exact = std::max(exact, analyses::summarize(mode, problem, blades).mu_bar);
  }
  EXPECT_EQ(modes, 28);
  std::cout << "alternate + random: fast " << fast.summary.mu_bar << " brute force " << exact
            << " (" << fast.modes_iterated << " modes finished)\n";
  ASSERT_TRUE(fast.found && fast.converged);
  EXPECT_EQ(fast.summary.family, ModeFamily::torsion);
  EXPECT_NEAR(fast.summary.mu_bar, exact, 1e-6);
}

TEST(Statistics, AcceptanceAtSpreadZeroAndIndependentOfThreads) {
  using astromic::testing::fresh_dir;
  using astromic::testing::read_text;
  using astromic::testing::run_cli;
  const auto dir = fresh_dir("mistuning_statistics");
  // The table over 0.95-1.06 omega0 (both torsion branches of the
  // alternate pattern; cheaper than the default range).
  const std::string small =
      " --set mistuning_statistics.samples=3 --set 'mistuning_statistics.spreads=[0.0, 0.03]'"
      " --set 'mistuning_statistics.aero_table_frequency_ratio=[0.95, 1.06]'";
  auto one = run_cli("run '" + kConfig + "' -o one --threads 1" + small, dir);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  // 1, 2 and 3 threads: byte for byte (docs/architecture.md). 3 threads
  // split 28 phases x 8 strips unevenly, and two samples are solved at once.
  for (const std::string threads : {"2", "3"}) {
    auto other =
        run_cli("run '" + kConfig + "' -o t" + threads + " --threads " + threads + small, dir);
    ASSERT_EQ(other.exit_code, 0) << other.err;
    for (const char* file : {"samples.csv", "statistics.csv", "results.json"})
      EXPECT_EQ(read_text(dir / "one" / file), read_text(dir / ("t" + threads) / file))
          << file << ", 1 against " << threads << " threads";
  }
  auto tuned = run_cli("run '" + std::string(ASTROMIC_SOURCE_DIR) +
                           "/configs/nasa_fan/tuned_design_point.toml' -o tuned",
                       dir);
  ASSERT_EQ(tuned.exit_code, 0) << tuned.err;
  const std::string tuned_json = read_text(dir / "tuned" / "results.json");
  const double tuned_mu =
      json_number(tuned_json.substr(tuned_json.find("\"least_stable\"")), "mu_bar");
  ASSERT_GT(tuned_mu, 0.0) << "the tuned fan flutters at the design point (paper Fig. 5)";
  // statistics.csv rows: tuned spread 0, tuned 0.03, alternate 0, alternate 0.03.
  const std::string csv = read_text(dir / "one" / "statistics.csv");
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::istringstream cell(line);
    for (std::string c; std::getline(cell, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 5u) << csv;
  const auto& head = rows[0];
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  EXPECT_EQ(rows[1][col("pattern")], "tuned");
  EXPECT_EQ(std::stod(rows[1][col("p_flutter")]), 1.0);
  EXPECT_NEAR(std::stod(rows[1][col("mu_bar_mean")]), tuned_mu, 1e-6);
  EXPECT_NEAR(std::stod(rows[1][col("mu_bar_nominal")]), tuned_mu, 1e-6);
  EXPECT_EQ(rows[3][col("pattern")], "alternate");
  EXPECT_EQ(std::stod(rows[3][col("p_flutter")]), 0.0);
  EXPECT_LT(std::stod(rows[3][col("mu_bar_p95")]), 0.0);

  // Unit 4 (tuned, spread 0.03, sample 1) rerun on its own as a plain
  // stability run, exact frequency iteration: same mu_bar as its row.
  auto rerun = run_cli(
      "run '" + kConfig + "' -o rerun" + small + " --set mistuning_statistics.sample=4", dir);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  const std::string rerun_json = read_text(dir / "rerun" / "results.json");
  const double rerun_mu =
      json_number(rerun_json.substr(rerun_json.find("\"least_stable\"")), "mu_bar");
  const std::string samples = read_text(dir / "one" / "samples.csv");
  std::istringstream sample_lines(samples);
  std::string line;
  std::vector<std::string> sample_head, row4;
  while (std::getline(sample_lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::istringstream cell(line);
    for (std::string c; std::getline(cell, c, ',');) cells.push_back(c);
    if (sample_head.empty()) {
      sample_head = cells;
    } else if (cells[0] == "4") {
      row4 = cells;
    }
  }
  ASSERT_FALSE(row4.empty());
  const auto mu_col =
      std::find(sample_head.begin(), sample_head.end(), "mu_bar") - sample_head.begin();
  EXPECT_NEAR(std::stod(row4[static_cast<std::size_t>(mu_col)]), rerun_mu, 1e-6);
}
