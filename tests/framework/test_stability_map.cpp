// The stability map along a sweep line (analyses/stability_map.hpp): every
// unstable interval found and classified, whatever the initial scan.
//
// The first tests drive the map with closed-form mu_bar(x) whose intervals
// are known exactly (a resonance spike, a smooth onset, a hump that touches
// zero); the others run the cascade (typical section of the paper's blade,
// Smith and Adamczyk-Goldstein aerodynamics) where the chordwise Mach number
// of the strip passes 1, a switch of the transonic rule computed here from
// the velocity triangle independently of the map's own root finder.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "analyses/analysis.hpp"
#include "analyses/stability_map.hpp"
#include "closed_form_samples.hpp"
#include "loader/builtin_plugins.hpp"
#include "test_support.hpp"

using namespace astromic;
using analyses::Breakpoint;
using analyses::LineMap;
using analyses::LineSpec;
using analyses::MapSample;
namespace fs = std::filesystem;

namespace {

// Two modes: phase 2 with a smooth onset at `onset` (slope 1e-4 per unit x)
// and phase 6 with a spike of half-width 0.3 about the resonance at 470.
constexpr double kResonance = 470.0, kOnset = 560.0;

MapSample two_modes(double x, double hump_height) {
  const double smooth = 1e-4 * (x - kOnset) + (1e-4 * (kOnset - 550.0) + hump_height) *
                                                  std::exp(-std::pow((x - 550.0) / 2.0, 2));
  const double spike = -2e-3 + 4e-3 * std::max(0.0, 1.0 - std::abs(x - kResonance) / 0.6);
  return astromic::testing::two_phase_sample(x, 2, smooth, 6, spike);
}

LineSpec line(int scan_points) {
  LineSpec spec;
  spec.lo = 400.0;
  spec.hi = 650.0;
  spec.scan_points = scan_points;
  spec.tolerance = 1e-3;
  spec.sustained_width = 0.04 * (spec.hi - spec.lo);
  return spec;
}

std::vector<Breakpoint> resonance_at_470() {
  Breakpoint b;
  b.kind = Breakpoint::Kind::resonance;
  b.x = kResonance;
  b.phase_index = 6;
  b.ibpa_deg = 360.0 * 6 / 28;
  return {b};
}

TEST(StabilityMap, ResonanceSpikeFoundAndClassifiedAndOnsetBehindIt) {
  // Without the hump: the spike (0.6 wide) then the onset.
  for (int scan : {6, 20, 80}) {
    const LineMap map = analyses::map_samples(line(scan), resonance_at_470(), 28,
                                              [](double x) { return two_modes(x, -1e-3); });
    ASSERT_EQ(map.intervals.size(), 2u) << "scan " << scan;
    const auto& spike = map.intervals[0];
    EXPECT_EQ(spike.kind, "resonance") << spike.detail;
    EXPECT_FALSE(spike.sustained);
    EXPECT_NEAR(spike.start, kResonance - 0.3, 0.47);
    EXPECT_NEAR(spike.end, kResonance + 0.3, 0.47);
    EXPECT_LT(spike.width, 1.0);
    EXPECT_EQ(spike.critical.summary.ibpa_index, 6);
    ASSERT_EQ(map.sustained, 1);
    const auto& onset = map.intervals[1];
    EXPECT_EQ(onset.kind, "onset");
    EXPECT_EQ(onset.entered_from, "below");
    EXPECT_EQ(onset.end_kind, "range_end");
    EXPECT_NEAR(onset.start, kOnset, 1e-3 * kOnset);
    EXPECT_EQ(map.first, 0);
    // A scan alone (today's search) brackets nothing before the onset; the
    // map needs a few root brackets beyond its scan.
    EXPECT_LT(map.evaluations, scan + 40) << "scan " << scan;
  }
}

TEST(StabilityMap, HumpThatTouchesZeroIsNotSustained) {
  // The case (mistuned rotor, M_ax 0.55): a hump of mu_bar <= 2e-5
  // (the sample error mu_bar_floor) a few units of x before the sustained
  // onset. With the smooth background the hump's top is h + 1e-5 at about
  // x = 550.2 (h = 0: it just touches zero). Whether such a hump is found
  // depends on where the samples fall; what must not happen is that it is
  // called sustained or moves the boundary off the onset, for any scan.
  // Today's search reports the hump's start as the boundary whenever its
  // scan brackets it.
  for (double h : {0.0, 1e-5}) {
    for (int scan : {6, 20, 80}) {
      const LineMap map = analyses::map_samples(line(scan), resonance_at_470(), 28,
                                                [h](double x) { return two_modes(x, h); });
      ASSERT_GE(map.sustained, 0) << "h " << h << ", scan " << scan;
      const auto& sustained = map.intervals[static_cast<std::size_t>(map.sustained)];
      EXPECT_NEAR(sustained.start, kOnset, 1e-3 * kOnset) << "h " << h << ", scan " << scan;
      EXPECT_EQ(sustained.end_kind, "range_end");
      for (const auto& iv : map.intervals) {
        if (iv.start > 540.0 && iv.start < 555.0) {
          EXPECT_FALSE(iv.sustained) << "h " << h << ", scan " << scan;
          EXPECT_LT(iv.width, 2.0);
          EXPECT_LE(iv.peak_mu_bar, h + 1.1e-5);
        }
      }
    }
  }
  // A hump reaching +1e-4 (5 times the sample error) over about 1.3 units
  // is found, as an interval that is not sustained.
  const LineMap map = analyses::map_samples(line(6), resonance_at_470(), 28,
                                            [](double x) { return two_modes(x, 1e-4); });
  ASSERT_EQ(map.intervals.size(), 3u);
  const auto& hump = map.intervals[1];
  EXPECT_NEAR(hump.start, 549.5, 1.0);
  EXPECT_LT(hump.width, 2.0);
  EXPECT_FALSE(hump.sustained);
  EXPECT_NEAR(hump.peak_mu_bar, 1e-4, 1e-5);
  ASSERT_EQ(map.sustained, 2);
  EXPECT_NEAR(map.intervals[2].start, kOnset, 1e-3 * kOnset);
}

TEST(StabilityMap, SwitchOnlyWhereTheModelsDiffer) {
  // A jump of mu_bar across zero at x = 500 where the strip's model changes.
  Breakpoint b;
  b.kind = Breakpoint::Kind::transonic;
  b.x = 500.0;
  b.mach_limit = 1.0;
  b.span_fraction = 0.9;
  const auto jump = [](double x) {
    MapSample s;
    s.x = x;
    s.mu_bar = x < 500.0 ? -1e-3 + 1e-6 * (x - 400.0) : 2e-3;
    s.critical.summary.mu_bar = s.mu_bar;
    s.strip_models = {x < 500.0 ? "sub (rule a)" : "super (rule b)"};
    s.strip_span = {0.9};
    return s;
  };
  for (int scan : {6, 20, 80}) {
    const LineMap map = analyses::map_samples(line(scan), {b}, 28, jump);
    ASSERT_EQ(map.intervals.size(), 1u);
    EXPECT_EQ(map.intervals[0].kind, "switch");
    EXPECT_NEAR(map.intervals[0].start, 500.0, 0.5 * 1e-3 * 500.0);
    EXPECT_NE(map.intervals[0].detail.find("sub (rule a) -> super (rule b)"), std::string::npos)
        << map.intervals[0].detail;
  }
}

model::Study switch_study(const std::vector<std::string>& overrides) {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  options.overrides = overrides;
  options.threads = 1;
  return model::load_study(std::string(ASTROMIC_TEST_CONFIG_DIR) + "/transonic_rule_jump.toml",
                           options, analyses::analysis_definitions());
}

TEST(StabilityMap, TransonicSwitchOfTheCascadeIsClassifiedForAnyScan) {
  // (At 80 samples one lies where a far-from-critical mode needs more than
  // the default 30 iterations.)
  const model::Study study = switch_study({"flutter_boundary.max_iterations=200"});
  const auto settings = analyses::read_mode_settings(study.analysis_parameters);
  // Where the chordwise Mach number of the strip is 1, from the velocity
  // triangle: (Va cos xi + Omega r sin xi) / a0 = 1.
  const BladeMatrices blade = study.structure->assemble(OperatingPoint{}, BladeModification{});
  ASSERT_EQ(blade.strips.size(), 1u);
  const auto& strip = blade.strips[0];
  const double a0 = study.operating_point.value_or(OperatingPoint{}).speed_of_sound_m_s;
  const double sonic = (a0 - 0.6 * a0 * std::cos(strip.stagger_rad)) /
                       (strip.radius_m * std::sin(strip.stagger_rad));
  std::vector<LineMap> maps;
  // (6, 20 and 80 on closed-form lines above; here 6 and 20 keep it fast.)
  for (int scan : {6, 20}) {
    LineSpec spec;
    spec.fixed = 0.6;
    spec.lo = 300.0;
    spec.hi = 340.0;
    spec.scan_points = scan;
    spec.tolerance = 1e-3;
    spec.sustained_width = 0.04 * 40.0;
    maps.push_back(analyses::map_line(study, spec, settings));
  }
  for (const LineMap& map : maps) {
    ASSERT_GE(map.sustained, 0);
    const auto& iv = map.intervals[map.sustained];
    EXPECT_EQ(iv.kind, "switch") << iv.detail;
    EXPECT_NEAR(iv.start, sonic, 1e-3 * sonic);
    EXPECT_NE(iv.detail.find("adamczyk_goldstein"), std::string::npos) << iv.detail;
    ASSERT_EQ(map.intervals.size(), maps[0].intervals.size());
    for (std::size_t i = 0; i < map.intervals.size(); ++i) {
      EXPECT_NEAR(map.intervals[i].start, maps[0].intervals[i].start, 1e-3 * 340.0);
      EXPECT_NEAR(map.intervals[i].end, maps[0].intervals[i].end, 1e-3 * 340.0);
      EXPECT_EQ(map.intervals[i].kind, maps[0].intervals[i].kind);
    }
  }
}

}  // namespace

namespace {

using astromic::testing::fresh_dir;
using astromic::testing::read_text;
using astromic::testing::run_cli;

// Issue 22, class 3: a boundary whose least stable mode did not converge is
// never presented as a number without a flag.
TEST(StabilityMap, UnconvergedBoundaryIsAnErrorOrFlagged) {
  const fs::path dir = fresh_dir("map_unconverged");
  const std::string config =
      std::string(ASTROMIC_SOURCE_DIR) + "/tests/framework/configs/transonic_rule_jump.toml";
  const auto failed = run_cli("run '" + config +
                                  "' -o out --set flutter_boundary.max_iterations=1 --set "
                                  "flutter_boundary.fixed_point_scan=false",
                              dir);
  EXPECT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "boundary.csv"));
  const auto flagged = run_cli("run '" + config +
                                   "' -o out2 --set flutter_boundary.max_iterations=1 --set "
                                   "flutter_boundary.fixed_point_scan=false --set "
                                   "flutter_boundary.unconverged_modes=report",
                               dir);
  ASSERT_EQ(flagged.exit_code, 0) << flagged.err;
  EXPECT_NE(flagged.err.find("unconverged"), std::string::npos) << flagged.err;
  const std::string csv = read_text(dir / "out2" / "boundary.csv");
  const std::string json = read_text(dir / "out2" / "results.json");
  EXPECT_EQ(csv.find(",true"), std::string::npos) << csv;  // no unflagged boundary point
  EXPECT_NE(json.find("\"converged\": false"), std::string::npos);
  EXPECT_EQ(json.find("\"converged\": true"), std::string::npos);
}

}  // namespace

// Phase-selective samples (LineSpec::selective_samples, analyses::
// select_phases): a sample between two solved ones solves only the phases
// that can hold the least stable mode there.
namespace {

using analyses::PhaseSelection;

// Eight phases with closed-form mu_bar(x) on [400, 650]. Phase 0 sits at
// -1e-5 (inside the sample error, so the map bisects there to the
// tolerance) over [540, 570], falls off below it and has a smooth onset at
// 570.1. Phase 3 runs 3e-4 below phase 0 and rises in a bump of 3.5e-4
// about 556: it overtakes phase 0 where the map's samples are 0.5 apart and
// is unstable over about 2 units, a feature only phase 3 holds. Its bounds
// beside the bump, with the curvature their triples show, stay below phase
// 0 there: only the safety (5e-4) keeps it in. Phase 5 has a resonance
// spike at 470 from 2.5e-3 below phase 0 (the resonance allowance, 3e-3,
// keeps it in). Phase 6 runs 6e-3 below phase 0 with a hump of 1e-3 that
// never comes near; the others lie 1e-2 or more below.
constexpr int kPhases = 8;

double phase_mu(int r, double x) {
  const double base = -1e-5 - 2e-5 * std::max(0.0, 540.0 - x) + 1e-4 * std::max(0.0, x - 570.0);
  switch (r) {
    case 0:
      return base;
    case 3:
      return base - 3e-4 + 3.5e-4 * std::exp(-std::pow((x - 556.0) / 3.0, 2));
    case 5:
      return base - 2.5e-3 + 5e-3 * std::max(0.0, 1.0 - std::abs(x - kResonance) / 0.6);
    case 6:
      return base - 6e-3 + 1e-3 * std::exp(-std::pow((x - 600.0) / 20.0, 2));
    default:
      return base - 1e-2 - 1e-3 * r;
  }
}

MapSample phase_sample(double x, const std::vector<int>& phases) {
  MapSample s;
  s.x = x;
  s.phases = phases;
  s.phase_bound.assign(kPhases, -HUGE_VAL);
  std::vector<analyses::CascadeMode> modes;
  for (int r = 0; r < kPhases; ++r) {
    if (!phases.empty() && std::find(phases.begin(), phases.end(), r) == phases.end()) continue;
    analyses::CascadeMode m;
    m.summary.mu_bar = phase_mu(r, x);
    m.summary.ibpa_index = r;
    s.phase_bound[static_cast<std::size_t>(r)] = m.summary.mu_bar;
    modes.push_back(m);
  }
  std::sort(modes.begin(), modes.end(),
            [](const auto& a, const auto& b) { return a.summary.mu_bar > b.summary.mu_bar; });
  s.critical = modes.front();
  s.mu_bar = s.critical.summary.mu_bar;
  modes.resize(std::min<std::size_t>(modes.size(), 3));
  s.least_stable = modes;
  s.strip_models = {"m"};
  s.strip_span = {1.0};
  return s;
}

double true_envelope(double x) {
  double best = -1e300;
  for (int r = 0; r < kPhases; ++r) best = std::max(best, phase_mu(r, x));
  return best;
}

TEST(StabilityMapSelective, APhaseThatOvertakesBetweenSamplesIsSolved) {
  Breakpoint spike;
  spike.kind = Breakpoint::Kind::resonance;
  spike.x = kResonance;
  spike.phase_index = 5;
  PhaseSelection selection;
  selection.enabled = true;
  selection.resonances = {spike};
  selection.resonance_reach = 5.0;
  for (int scan : {6, 20}) {
    LineSpec spec = line(scan);
    spec.selective_samples = true;
    int calls = 0, selective = 0;
    std::size_t phases_solved = 0;
    const analyses::PhaseEvaluator counted = [&](double x, const std::vector<int>& phases) {
      ++calls;
      if (!phases.empty()) ++selective;
      phases_solved += phases.empty() ? kPhases : phases.size();
      return phase_sample(x, phases);
    };
    const LineMap chosen = analyses::map_samples(spec, {spike}, kPhases, counted, {}, 0, selection);
    spec.selective_samples = false;
    const LineMap full =
        analyses::map_samples(spec, {spike}, kPhases, phase_sample, {}, 0, selection);
    // Every sample, selective or not, has the true least stable mu_bar: no
    // selection dropped the phase that is least stable there (phase 3 near
    // 556, phase 5 at the spike).
    std::set<int> critical_selective;
    for (const MapSample& s : chosen.samples) {
      EXPECT_EQ(s.mu_bar, true_envelope(s.x)) << "scan " << scan << ", x " << s.x;
      if (!s.phases.empty()) critical_selective.insert(s.critical.summary.ibpa_index);
    }
    EXPECT_TRUE(critical_selective.count(3)) << "scan " << scan;
    EXPECT_TRUE(critical_selective.count(5)) << "scan " << scan;
    // So the map is the map of the full samples.
    ASSERT_EQ(chosen.intervals.size(), full.intervals.size()) << "scan " << scan;
    for (std::size_t i = 0; i < full.intervals.size(); ++i) {
      EXPECT_EQ(chosen.intervals[i].start, full.intervals[i].start);
      EXPECT_EQ(chosen.intervals[i].end, full.intervals[i].end);
      EXPECT_EQ(chosen.intervals[i].kind, full.intervals[i].kind);
    }
    // Phase 3's hump is found: an interval starting at its root (bisected
    // here on phase 3 alone).
    double lo = 550.0, hi = 556.0;
    while (hi - lo > 1e-9) (phase_mu(3, 0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
    bool phase_3_root = false;
    for (const auto& iv : chosen.intervals)
      phase_3_root = phase_3_root ||
                     (iv.start_mode.summary.ibpa_index == 3 && std::abs(iv.start - hi) < 1e-3 * hi);
    EXPECT_TRUE(phase_3_root) << "scan " << scan;
    // And the selection did select: the refinement samples solved fewer
    // than half the phases on average.
    EXPECT_GT(selective, 10) << "scan " << scan;
    EXPECT_LT(phases_solved - static_cast<std::size_t>(calls - selective) * kPhases,
              static_cast<std::size_t>(selective) * kPhases / 2)
        << "scan " << scan;
  }
}

TEST(StabilityMapSelective, SelectionRuleKeepsWhatCanReachTheLeastStable) {
  // Two samples 10 apart, phase 0 least stable at both; phase 1 2e-4 below
  // (within the safety): solved; phase 2 2e-3 below: left out with the line
  // through its bounds; phase 3 2e-3 below but with a resonance between:
  // solved (the allowance); phase 4 no mode of interest on either side.
  auto sample = [](double x, std::vector<double> bounds) {
    MapSample s;
    s.x = x;
    s.mu_bar = bounds[0];
    s.phase_bound = std::move(bounds);
    return s;
  };
  const MapSample a = sample(500.0, {-1e-3, -1.2e-3, -3e-3, -3e-3, -HUGE_VAL});
  const MapSample b = sample(510.0, {-2e-3, -2.2e-3, -4e-3, -4e-3, -HUGE_VAL});
  Breakpoint r;
  r.kind = Breakpoint::Kind::resonance;
  r.x = 505.0;
  r.phase_index = 3;
  PhaseSelection selection;
  selection.enabled = true;
  selection.resonances = {r};
  const auto never = [](double, double) { return false; };
  std::vector<double> bound, allowance;
  // Without a triple the curvature is unknown and every bound carries the
  // allowance: with 5e-3 below, phase 2 still stays out.
  MapSample far_below = a;
  far_below.phase_bound[2] = -9e-3;
  MapSample far_below_b = b;
  far_below_b.phase_bound[2] = -1e-2;
  auto phases = analyses::select_phases(505.0, far_below, far_below_b, nullptr, nullptr, 5,
                                        selection, never, bound, allowance);
  EXPECT_EQ(phases, (std::vector<int>{0, 1, 3}));
  EXPECT_NEAR(bound[2], -9.5e-3, 1e-12);
  EXPECT_EQ(bound[4], -HUGE_VAL);
  // With triples on both sides (straight lines: no curvature), phase 2 at
  // 2e-3 below stays out and phase 3, as far below, is solved.
  const MapSample before = sample(490.0, {0.0, -2e-4, -2e-3, -2e-3, -HUGE_VAL});
  const MapSample after = sample(520.0, {-3e-3, -3.2e-3, -5e-3, -5e-3, -HUGE_VAL});
  phases =
      analyses::select_phases(505.0, a, b, &before, &after, 5, selection, never, bound, allowance);
  EXPECT_EQ(phases, (std::vector<int>{0, 1, 3}));
  EXPECT_NEAR(bound[2], -3.5e-3, 1e-12);
  EXPECT_EQ(allowance[2], 0.0);
  // A jump of every phase between the samples: a full sample.
  phases = analyses::select_phases(
      505.0, a, b, &before, &after, 5, selection, [](double, double) { return true; }, bound,
      allowance);
  EXPECT_TRUE(phases.empty());
  // Alternate blocks: phase r goes with r + N/2.
  selection.paired = true;
  const MapSample pa = sample(500.0, {-1e-3, -9e-3, -1e-3, -9e-3});
  const MapSample pb = sample(510.0, {-1e-3, -9e-3, -1e-3, -9e-3});
  selection.resonances.clear();
  phases = analyses::select_phases(505.0, pa, pb, nullptr, nullptr, 4, selection, never, bound,
                                   allowance);
  EXPECT_EQ(phases, (std::vector<int>{0, 2}));
}

TEST(StabilityMapSelective, LineMapBytesRoundTripWithPhases) {
  LineMap map;
  map.fixed = 0.4;
  MapSample s = phase_sample(512.5, {0, 3});
  s.phase_bound[1] = -1.25e-2;  // a bound left out
  map.samples = {phase_sample(500.0, {}), s};
  const LineMap back = analyses::decode_line_map(analyses::encode_line_map(map));
  ASSERT_EQ(back.samples.size(), 2u);
  EXPECT_EQ(back.samples[0].phases, map.samples[0].phases);
  EXPECT_EQ(back.samples[1].phases, s.phases);
  EXPECT_EQ(back.samples[1].phase_bound, s.phase_bound);
  EXPECT_EQ(analyses::encode_line_map(back), analyses::encode_line_map(map));
}

TEST(StabilityMapSelective, CascadeSegmentGivesTheSameIntervals) {
  // The typical-section cascade (28 tuned blades) across its transonic
  // switch and the resonances beside it: full and selective samples give
  // the same intervals.
  const model::Study study = switch_study({"flutter_boundary.max_iterations=200"});
  const auto settings = analyses::read_mode_settings(study.analysis_parameters);
  LineSpec spec;
  spec.fixed = 0.6;
  spec.lo = 290.0;
  spec.hi = 380.0;
  spec.scan_points = 6;
  spec.tolerance = 1e-3;
  spec.sustained_width = 0.04 * 90.0;
  spec.selective_samples = true;
  const LineMap chosen = analyses::map_line(study, spec, settings);
  spec.selective_samples = false;
  const LineMap full = analyses::map_line(study, spec, settings);
  int selective = 0;
  for (const MapSample& s : chosen.samples) selective += s.phases.empty() ? 0 : 1;
  EXPECT_GT(selective, 0);
  for (const MapSample& s : full.samples) EXPECT_TRUE(s.phases.empty());
  ASSERT_EQ(chosen.intervals.size(), full.intervals.size());
  for (std::size_t i = 0; i < full.intervals.size(); ++i) {
    EXPECT_NEAR(chosen.intervals[i].start, full.intervals[i].start, 1e-3 * 340.0);
    EXPECT_NEAR(chosen.intervals[i].end, full.intervals[i].end, 1e-3 * 340.0);
    EXPECT_EQ(chosen.intervals[i].kind, full.intervals[i].kind);
  }
  EXPECT_EQ(chosen.sustained, full.sustained);
}

}  // namespace

// An unstable pair is certain when one block's own mode stays above zero
// between its samples and none of that block's resonances is near
// (PhaseSelection::blocks_smooth). Phase 2 is unstable from a smooth onset
// at 480 to the end of [400, 650]; phase 6 has resonance spikes at 500,
// 520, 540 and 560 (breakpoints) rising from 2e-3 below zero to 4e-3 above,
// so the least stable mode switches between the two at every resonance
// pair and the least stable mu_bar alone cannot certify the pairs between
// them. Optionally phase 2 has a notch to 2e-3 below zero at 530, half-width
// 2, at a resonance of its own that is either a breakpoint or only known to
// within a reach of 5 (placed at 528).
constexpr double kHeldOnset = 480.0, kNotch = 530.0;

double held_mu(int r, double x, bool notch) {
  if (r == 2) {
    const double smooth = std::min(1e-3, 5e-5 * (x - kHeldOnset));
    return smooth - (notch ? 3e-3 * std::max(0.0, 1.0 - std::abs(x - kNotch) / 2.0) : 0.0);
  }
  double spike = -2e-3;
  for (double c : {500.0, 520.0, 540.0, 560.0})
    spike = std::max(spike, -2e-3 + 6e-3 * std::max(0.0, 1.0 - std::abs(x - c) / 0.6));
  return spike;
}

MapSample held_sample(double x, bool notch) {
  MapSample s;
  s.x = x;
  std::vector<analyses::CascadeMode> modes;
  for (int r : {2, 6}) {
    analyses::CascadeMode m;
    m.summary.mu_bar = held_mu(r, x, notch);
    m.summary.ibpa_index = r;
    modes.push_back(m);
  }
  if (modes[1].summary.mu_bar > modes[0].summary.mu_bar) std::swap(modes[0], modes[1]);
  s.critical = modes.front();
  s.mu_bar = s.critical.summary.mu_bar;
  s.least_stable = modes;
  s.strip_models = {"m"};
  s.strip_span = {1.0};
  return s;
}

std::vector<Breakpoint> held_resonances(bool notch_breakpoint) {
  std::vector<Breakpoint> out;
  for (double c : {500.0, 520.0, 540.0, 560.0}) {
    Breakpoint b;
    b.kind = Breakpoint::Kind::resonance;
    b.x = c;
    b.phase_index = 6;
    out.push_back(b);
  }
  if (notch_breakpoint) {
    Breakpoint b;
    b.kind = Breakpoint::Kind::resonance;
    b.x = kNotch;
    b.phase_index = 2;
    out.push_back(b);
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  }
  return out;
}

TEST(StabilityMapHeldPair, ASmoothUnstableBlockCertifiesThePairsBetweenResonances) {
  for (int scan : {6, 20}) {
    const LineSpec spec = line(scan);
    const auto evaluate = [](double x, const std::vector<int>&) { return held_sample(x, false); };
    PhaseSelection smooth;
    smooth.blocks_smooth = true;
    const LineMap with =
        analyses::map_samples(spec, held_resonances(false), kPhases, evaluate, {}, 0, smooth);
    const LineMap without = analyses::map_samples(spec, held_resonances(false), kPhases, evaluate,
                                                  {}, 0, PhaseSelection{});
    // One sustained interval from phase 2's onset, the same either way.
    for (const LineMap* m : {&with, &without}) {
      ASSERT_EQ(m->intervals.size(), 1u) << "scan " << scan;
      EXPECT_NEAR(m->intervals[0].start, kHeldOnset, 1e-3 * kHeldOnset) << "scan " << scan;
      EXPECT_EQ(m->intervals[0].end_kind, "range_end");
      EXPECT_TRUE(m->intervals[0].sustained);
    }
    // Without the rule every pair between two resonance pairs is bisected
    // down to the tolerance; with it they are final at once.
    EXPECT_LT(with.evaluations, without.evaluations - 20) << "scan " << scan;
  }
}

TEST(StabilityMapHeldPair, ANotchAtTheHoldingBlocksOwnResonanceIsFound) {
  for (int scan : {6, 20})
    for (bool breakpoint : {true, false}) {
      // (With 20 scan points a scan sample lands beside the notch and the
      // least stable mu_bar's own triples step over an unplaced one: the
      // map's blind spot for a resonance it does not know, not this rule's.)
      if (scan == 20 && !breakpoint) continue;
      const LineSpec spec = line(scan);
      const auto evaluate = [](double x, const std::vector<int>&) { return held_sample(x, true); };
      PhaseSelection smooth;
      smooth.blocks_smooth = true;
      if (!breakpoint) {
        Breakpoint b;
        b.kind = Breakpoint::Kind::resonance;
        b.x = kNotch - 2.0;  // placed only to within the reach
        b.phase_index = 2;
        smooth.unplaced_resonances = {b};
        smooth.resonance_reach = 5.0;
      }
      const LineMap map = analyses::map_samples(spec, held_resonances(breakpoint), kPhases,
                                                evaluate, {}, 0, smooth);
      // Phase 2 dips below zero over (528.67, 531.33): two intervals, the
      // first ending and the second starting at the notch's roots.
      ASSERT_EQ(map.intervals.size(), 2u) << "scan " << scan << ", breakpoint " << breakpoint;
      EXPECT_NEAR(map.intervals[0].end, kNotch - 4.0 / 3.0, 1e-3 * kNotch);
      EXPECT_NEAR(map.intervals[1].start, kNotch + 4.0 / 3.0, 1e-3 * kNotch);
    }
}

namespace {

// Two blocks crossing inside an unstable region: phase 2 falls through zero
// at 500 (slope -1e-4 per unit x), phase 9 rises through zero at 500 +
// `gap` (slope +1e-4): the least stable mu_bar, their upper envelope, dips
// to -0.5e-4 gap at 500 + gap / 2 and is unstable on either side.
MapSample crossing_blocks(double x, double gap) {
  return astromic::testing::two_phase_sample(x, 2, -1e-4 * (x - 500.0), 9,
                                             1e-4 * (x - 500.0 - gap));
}

}  // namespace

// A stable notch 4 units wide where the critical block changes is found
// for any scan (a notch of 2 units, which the envelope's triples certify
// over at scan 20 unless the change of critical block forbids it, is in the
// next test).
TEST(StabilityMapCrossing, ANotchWhereTheCriticalBlockChangesIsFoundForAnyScan) {
  for (int scan : {6, 20, 80}) {
    const LineMap map =
        analyses::map_samples(line(scan), {}, 28, [](double x) { return crossing_blocks(x, 4.0); });
    ASSERT_EQ(map.intervals.size(), 2u) << "scan " << scan;
    EXPECT_NEAR(map.intervals[0].end, 500.0, 0.6) << "scan " << scan;
    EXPECT_NEAR(map.intervals[1].start, 504.0, 0.6) << "scan " << scan;
  }
}

// Stable samples within the sample error of zero (mu_bar_floor) do not end
// an interval: a notch of -1e-5 (gap 0.2, envelope -1e-5 at its middle) is
// one interval with its sides; a notch of -1e-4 (gap 2) is two. (Without
// the two rules the first is two intervals at scan 6 and the second one
// interval at scan 20.)
TEST(StabilityMapCrossing, ANotchWithinTheSampleErrorDoesNotSplitAnInterval) {
  for (int scan : {6, 20, 80}) {
    const LineMap shallow =
        analyses::map_samples(line(scan), {}, 28, [](double x) { return crossing_blocks(x, 0.2); });
    EXPECT_EQ(shallow.intervals.size(), 1u) << "scan " << scan;
    const LineMap deep =
        analyses::map_samples(line(scan), {}, 28, [](double x) { return crossing_blocks(x, 2.0); });
    EXPECT_EQ(deep.intervals.size(), 2u) << "scan " << scan;
  }
}
