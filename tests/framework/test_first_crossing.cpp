// The first-crossing search of the flutter boundary ([flutter_boundary]
// method = "first_crossing", analyses/flutter_boundary_first_crossing.hpp)
// beside the stability map. On closed-form mu_bar(x) whose roots are known
// exactly: both find a smooth onset; where a narrow hump or a resonance spike
// comes first, the search reports it as the boundary whenever its scan
// brackets it (and misses it otherwise), while the map classifies it and puts
// the boundary at the sustained onset for any scan. On the cascade (the
// dense-gas subsonic case of Cli.FlutterBoundaryFindsRootsOfMu) both
// methods give the same boundary through the CLI.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "analyses/flutter_boundary_first_crossing.hpp"
#include "closed_form_samples.hpp"
#include "test_support.hpp"

using namespace astromic;
using namespace astromic::testing;
using analyses::Breakpoint;
using analyses::LineMap;
using analyses::LineSpec;
using analyses::MapSample;
namespace fs = std::filesystem;

namespace {

constexpr double kSustainedOnset = 560.0;  // mu_bar = 1e-5 (x - 560) behind everything

// x in [400, 650], brackets final below 0.1 %, sustained from 4 % of the range.
LineSpec spec_with(int scan_points) {
  return {.lo = 400.0,
          .hi = 650.0,
          .scan_points = scan_points,
          .tolerance = 1e-3,
          .sustained_width = 0.04 * 250.0};
}

// Phase 2 carries the smooth background plus `bump`; phase 6 a spike that is
// positive for |x - spike_at| < spike_half_width (0 width: no spike).
MapSample sample_of(double x, double bump, double spike_at, double spike_half_width) {
  const double spike =
      spike_half_width > 0.0
          ? -2e-3 + 4e-3 * std::max(0.0, 1.0 - std::abs(x - spike_at) / (2.0 * spike_half_width))
          : -1.0;
  return astromic::testing::two_phase_sample(x, 2, 1e-5 * (x - kSustainedOnset) + bump, 6, spike,
                                             "one model");
}

double first_crossing_at(const LineMap& map) {
  EXPECT_EQ(map.intervals.size(), 1u);
  EXPECT_EQ(map.sustained, 0);
  return map.intervals.empty() ? std::nan("") : map.intervals[0].start;
}

double sustained_start(const LineMap& map) {
  EXPECT_GE(map.sustained, 0);
  return map.sustained < 0 ? std::nan("")
                           : map.intervals[static_cast<std::size_t>(map.sustained)].start;
}

TEST(FirstCrossing, AgreesWithTheMapOnASmoothOnset) {
  const auto smooth = [](double x) { return sample_of(x, 0.0, 0.0, 0.0); };
  for (int scan : {6, 20}) {
    const LineSpec spec = spec_with(scan);
    const LineMap search = analyses::first_crossing_samples(spec, {}, smooth);
    const LineMap map = analyses::map_samples(spec, {}, 28, smooth);
    const double tol = 1e-3 * kSustainedOnset;
    EXPECT_NEAR(first_crossing_at(search), kSustainedOnset, tol) << "scan " << scan;
    EXPECT_NEAR(sustained_start(map), kSustainedOnset, tol) << "scan " << scan;
    EXPECT_EQ(search.intervals[0].kind, "first_crossing");
    EXPECT_EQ(search.intervals[0].start_kind, "smooth");
    // The search's samples: the scan up to the bracket and the root finder.
    EXPECT_LT(search.evaluations, map.evaluations + 1);
    EXPECT_EQ(static_cast<int>(search.samples.size()), search.evaluations);
  }
}

TEST(FirstCrossing, ReportsANarrowHumpTheMapClassifies) {
  // A hump of width about 1.2 about x = 450 peaking at +1e-4: its rising
  // edge, where 1e-5 (x - 560) + 1.2e-3 exp(-((x - 450) / 2)^2) = 0, lies at
  // x = 450 - 2 sqrt(ln(1.2e-3 / (1.1e-3 + 1e-5 (450 - x)))) = 449.41.
  const auto hump = [](double x) {
    return sample_of(x, 1.2e-3 * std::exp(-std::pow((x - 450.0) / 2.0, 2)), 0.0, 0.0);
  };
  double edge = 449.4;
  for (int i = 0; i < 50; ++i)
    edge = 450.0 - 2.0 * std::sqrt(std::log(1.2e-3 / (1.1e-3 + 1e-5 * (450.0 - edge))));
  // Six scan points put one at 450, inside the hump: the search takes the
  // hump's edge for the boundary. Twenty (13.2 apart) step over it.
  const LineMap six = analyses::first_crossing_samples(spec_with(6), {}, hump);
  EXPECT_NEAR(first_crossing_at(six), edge, 1e-3 * edge);
  const LineMap twenty = analyses::first_crossing_samples(spec_with(20), {}, hump);
  EXPECT_NEAR(first_crossing_at(twenty), kSustainedOnset, 1e-3 * kSustainedOnset);
  // The map (scan 6, whose sample at 450 lies in the hump): the hump is an
  // interval that is not sustained, the boundary is the onset.
  const LineMap map = analyses::map_samples(spec_with(6), {}, 28, hump);
  ASSERT_GE(map.first, 0);
  const auto& first = map.intervals[static_cast<std::size_t>(map.first)];
  EXPECT_NEAR(first.start, edge, 1e-3 * edge);
  EXPECT_FALSE(first.sustained);
  EXPECT_NEAR(sustained_start(map), kSustainedOnset, 1e-3 * kSustainedOnset);
}

TEST(FirstCrossing, ReportsAResonanceSpikeTheMapClassifies) {
  // A spike of phase 6, unstable for |x - 450| < 0.3, at the resonance the
  // map places there in closed form.
  Breakpoint resonance;
  resonance.kind = Breakpoint::Kind::resonance;
  resonance.x = 450.0;
  resonance.phase_index = 6;
  resonance.ibpa_deg = 360.0 * 6 / 28;
  const auto spiky = [](double x) { return sample_of(x, 0.0, 450.0, 0.3); };
  const LineMap search = analyses::first_crossing_samples(spec_with(6), {}, spiky);
  EXPECT_NEAR(first_crossing_at(search), 449.7, 1e-3 * 449.7);
  EXPECT_EQ(search.intervals[0].start_mode.summary.ibpa_index, 6);
  const LineMap map = analyses::map_samples(spec_with(6), {resonance}, 28, spiky);
  ASSERT_GE(map.first, 0);
  const auto& spike = map.intervals[static_cast<std::size_t>(map.first)];
  EXPECT_EQ(spike.kind, "resonance") << spike.detail;
  EXPECT_FALSE(spike.sustained);
  EXPECT_NEAR(spike.start, 449.7, 1e-3 * 449.7);
  EXPECT_NEAR(sustained_start(map), kSustainedOnset, 1e-3 * kSustainedOnset);
}

TEST(FirstCrossing, UnstableAtTheLowerEndOrStableThroughoutFindsNothing) {
  const auto unstable = [](double x) { return sample_of(x + 200.0, 0.0, 0.0, 0.0); };
  const LineMap low = analyses::first_crossing_samples(spec_with(6), {}, unstable);
  EXPECT_TRUE(low.intervals.empty());
  EXPECT_EQ(low.evaluations, 1);
  const auto stable = [](double x) { return sample_of(x - 300.0, 0.0, 0.0, 0.0); };
  const LineMap none = analyses::first_crossing_samples(spec_with(6), {}, stable);
  EXPECT_TRUE(none.intervals.empty());
  EXPECT_EQ(none.evaluations, 6);
  EXPECT_EQ(none.first, -1);
}

TEST(FirstCrossing, AJumpInTheBracketIsProbedAndNamed) {
  // mu_bar jumps by 3e-3, across zero, at x = 510, where the strip's model
  // changes (a strip reaching chordwise Mach 1).
  Breakpoint jump;
  jump.kind = Breakpoint::Kind::transonic;
  jump.x = 510.0;
  jump.mach_limit = 1.0;
  const auto jumping = [](double x) {
    const bool above = x >= 510.0;
    MapSample s = sample_of(x, above ? 3e-3 : 0.0, 0.0, 0.0);
    s.strip_models = {above ? "supersonic (rule b)" : "subsonic (rule a)"};
    return s;
  };
  const LineMap search = analyses::first_crossing_samples(spec_with(6), {jump}, jumping);
  EXPECT_GT(first_crossing_at(search), 510.0);
  EXPECT_LT(first_crossing_at(search), 510.0 * (1.0 + 0.5e-3));
  EXPECT_EQ(search.intervals[0].start_kind, "jump");
  EXPECT_NE(search.intervals[0].detail.find("subsonic (rule a) -> supersonic (rule b)"),
            std::string::npos)
      << search.intervals[0].detail;
  // The pair straddling the jump settles it: the scan up to 550, and two.
  EXPECT_EQ(search.evaluations, 6);
}

// The CLI: on the dense-gas subsonic case (one theory, smooth mu_bar) both
// methods give the same boundary; results.json names the method.
TEST(FirstCrossing, CliBothMethodsAgreeOnTheSmoothDenseGasBoundary) {
  const fs::path dir = fresh_dir("first_crossing_cli");
  const std::string config =
      std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/flutter_boundary_tuned.toml";
  const std::string common =
      " --set 'flutter_boundary.axial_mach=[0.25, 0.35]' "
      "--set flutter_boundary.rotor_speed_min_rad_s=20 "
      "--set flutter_boundary.rotor_speed_max_rad_s=150 --set flutter_boundary.scan_points=5 "
      "--set operating_point.air_density_kg_m3=40";
  std::vector<std::vector<double>> speeds;
  for (const std::string method : {"map", "first_crossing"}) {
    const auto r = run_cli(
        "run '" + config + "' -o " + method + common + " --set flutter_boundary.method=" + method,
        dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream lines(read_text(dir / method / "boundary.csv"));
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line.substr(0, 18), "axial_mach,rotor_s");
    speeds.emplace_back();
    while (std::getline(lines, line)) {
      std::vector<std::string> f;
      std::stringstream fields(line);
      for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
      ASSERT_GE(f.size(), 13u);
      EXPECT_EQ(f[9], method == "map" ? "onset" : "first_crossing");
      speeds.back().push_back(std::stod(f[1]));
    }
    EXPECT_NE(read_text(dir / method / "results.json").find("\"method\": \"" + method + "\""),
              std::string::npos);
  }
  ASSERT_EQ(speeds[0].size(), 2u);
  ASSERT_EQ(speeds[1].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(speeds[1][i], speeds[0][i], 2e-3 * speeds[0][i]);  // tolerance 1e-3 each
  EXPECT_FALSE(fs::exists(dir / "first_crossing" / "unstable_intervals.csv"));
}

TEST(FirstCrossing, CliUnknownMethodIsAConfigErrorWithItsPlace) {
  const fs::path dir = fresh_dir("first_crossing_bad_method");
  const fs::path source = fs::path(ASTROMIC_SOURCE_DIR) / "configs" / "nasa_fan";
  fs::copy_file(source / "blade.toml", dir / "blade.toml");
  const std::string text =
      replace_first(read_text(source / "flutter_boundary_tuned.toml"), "sweep = \"rotor_speed\"",
                    "sweep = \"rotor_speed\"\nmethod = \"bisect\"");
  write_text(dir / "bad.toml", text);
  const auto r = run_cli("check bad.toml", dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto at = line_column(text, "\"bisect\"", "method = ");
  EXPECT_NE(r.err.find("bad.toml:" + std::to_string(at.first) + ":" + std::to_string(at.second) +
                       ": flutter_boundary.method"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("map, first_crossing"), std::string::npos) << r.err;
}

}  // namespace
