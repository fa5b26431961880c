// Outputs a user reads (issue #24 item 4): the section comparison's one
// metric and its unconverged modes, the drawn mistuning factors, Campbell
// modes and engine-order labels, progress with the time left, describe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "../../plugins/mistuning/mistuning.hpp"
#include "plots/gnuplot.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using astromic::testing::fresh_dir;
using astromic::testing::read_text;
using astromic::testing::run_cli;

namespace {

const fs::path kNasaFan = fs::path(ASTROMIC_SOURCE_DIR) / "configs" / "nasa_fan";

std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_text(file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> row;
    std::string field;
    std::istringstream fields(line);
    while (std::getline(fields, field, ',')) row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

// mu nu ibpa_deg rows of a .dat file.
std::vector<std::array<double, 3>> read_points(const fs::path& file) {
  std::vector<std::array<double, 3>> out;
  std::istringstream in(read_text(file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream v(line);
    std::array<double, 3> p{};
    v >> p[0] >> p[1] >> p[2];
    out.push_back(p);
  }
  return out;
}

// The documented metric recomputed from the plotted eigenvalues: per
// interblade phase the lowest-frequency mode, rms of the eigenvalue
// distance over the phases where the beam's mode has mu > 0.
double unstable_phase_rms(const std::vector<std::array<double, 3>>& beam,
                          const std::vector<std::array<double, 3>>& section) {
  auto lowest = [](const std::vector<std::array<double, 3>>& points) {
    std::map<long, std::array<double, 3>> out;
    for (const auto& p : points) {
      const long key = std::lround(p[2] * 1000);
      auto it = out.find(key);
      if (it == out.end() || p[1] < it->second[1]) out[key] = p;
    }
    return out;
  };
  const auto b = lowest(beam), s = lowest(section);
  double sum = 0;
  int count = 0;
  for (const auto& [key, p] : b) {
    if (!(p[0] > 0) || !s.count(key)) continue;
    const auto& q = s.at(key);
    sum += (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]);
    ++count;
  }
  return count ? std::sqrt(sum / count) : NAN;
}

TEST(OutputsPolish, SectionComparisonStatesOneMetricAndItsBestStation) {
  const auto dir = fresh_dir("polish_section_metric");
  const auto r = run_cli("run '" + (kNasaFan / "beam_vs_typical_section.toml").string() +
                             "' -o out --set section_comparison.span_stations=[0.6,0.75,0.9]",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_text(dir / "out" / "results.json");
  EXPECT_NE(json.find("\"name\": \"rms_distance_unstable_phases\""), std::string::npos);
  EXPECT_NE(json.find("\"also_reported\": \"rms_distance\""), std::string::npos);
  EXPECT_NE(json.find("\"unconverged_count\": 0"), std::string::npos);
  const auto rows = read_csv(dir / "out" / "comparison.csv");
  ASSERT_EQ(rows.size(), 4u);
  const std::size_t eta = column(rows[0], "span_station");
  const std::size_t metric = column(rows[0], "rms_distance_unstable_phases");
  const auto beam = read_points(dir / "out" / "beam.dat");
  double best = 1e300, best_eta = -1;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double value = std::stod(rows[i][metric]);
    const double expected = unstable_phase_rms(
        beam, read_points(dir / "out" / ("section_" + std::to_string(i) + ".dat")));
    EXPECT_NEAR(value, expected, 1e-9 * std::max(1.0, expected)) << "station " << i;
    if (value < best) {
      best = value;
      best_eta = std::stod(rows[i][eta]);
    }
  }
  const std::regex best_re("\"best_span_station\": ([0-9.eE+-]+)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m, best_re)) << json.substr(0, 400);
  EXPECT_DOUBLE_EQ(std::stod(m[1].str()), best_eta);
  // The plot states the metric and shows one panel per station.
  const std::string gp = read_text(dir / "out" / "comparison.gp");
  EXPECT_NE(gp.find("metric: rms"), std::string::npos);
  EXPECT_NE(gp.find("multiplot layout 1,3"), std::string::npos) << gp.substr(0, 600);
  EXPECT_NE(gp.find("paper Fig. 4"), std::string::npos);  // the config's description
}

TEST(OutputsPolish, SectionComparisonCountsAndNamesUnconvergedModes) {
  const auto dir = fresh_dir("polish_section_unconverged");
  // One iteration step converges no mode: every one must be counted and named.
  const auto r = run_cli("run '" + (kNasaFan / "beam_vs_typical_section.toml").string() +
                             "' -o out --set section_comparison.span_stations=[0.7]"
                             " --set section_comparison.max_iterations=1"
                             " --set section_comparison.fixed_point_scan=false"
                             " --set section_comparison.unconverged_modes=report",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_text(dir / "out" / "results.json");
  const std::regex count_re("\"unconverged_count\": ([0-9]+)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m, count_re));
  const int total = std::stoi(m[1].str());
  EXPECT_GT(total, 0);
  // Each one named in "unconverged" and on stderr.
  std::size_t named = 0;
  for (std::size_t pos = 0; (pos = json.find("not converged after", pos)) != std::string::npos;
       ++pos)
    ++named;
  EXPECT_GE(named, static_cast<std::size_t>(total));
  EXPECT_NE(r.err.find("not converged after"), std::string::npos);
  EXPECT_NE(json.find("\"converged\": false"), std::string::npos);
  const auto rows = read_csv(dir / "out" / "comparison.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_GT(std::stoi(rows[1][column(rows[0], "unconverged_modes")]) +
                std::stoi(rows[1][column(rows[0], "phases_not_compared")]),
            0);
}

// mistuning.csv rows: blade -> value of one (kind, name).
std::map<int, double> factors(const fs::path& file, const std::string& kind,
                              const std::string& name) {
  const auto rows = read_csv(file);
  std::map<int, double> out;
  if (rows.empty()) return out;
  const std::size_t b = column(rows[0], "blade"), k = column(rows[0], "kind"),
                    n = column(rows[0], "name"), v = column(rows[0], "value");
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i][k] == kind && rows[i][n] == name)
      out[std::stoi(rows[i][b])] = std::stod(rows[i][v]);
  return out;
}

TEST(OutputsPolish, RandomMistuningWritesTheDrawnFactors) {
  const auto dir = fresh_dir("polish_random_factors");
  const auto r = run_cli("run '" + (kNasaFan / "tuned_design_point.toml").string() +
                             "' -o out --set mistuning.plugin=random --set mistuning.property=GJ"
                             " --set mistuning.seed=11 --set mistuning.standard_deviation=0.03"
                             " --set stability.frequency_iteration=false",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = factors(dir / "out" / "mistuning.csv", "property_scale", "GJ");
  const auto expected =
      astromic::mistuning::random_scales(11, astromic::mistuning::Distribution::normal, 0.03, 28);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t s = 0; s < expected.size(); ++s)
    EXPECT_DOUBLE_EQ(got.at(static_cast<int>(s) + 1), expected[s]) << "blade s = " << s;
  // The same numbers in results.json, keyed by blade.
  const std::string json = read_text(dir / "out" / "results.json");
  EXPECT_NE(json.find("\"plugin\": \"random\""), std::string::npos);
  std::ostringstream last_blade;
  last_blade << "\"28\": {\n        \"property_scale\": {\n          \"GJ\": ";
  const auto pos = json.find(last_blade.str());
  ASSERT_NE(pos, std::string::npos) << json.substr(json.find("\"mistuning\""), 300);
  EXPECT_DOUBLE_EQ(std::stod(json.substr(pos + last_blade.str().size(), 30)), expected[27]);
}

TEST(OutputsPolish, AlternateMistuningFactorsAndProgressWithTimeLeft) {
  const auto dir = fresh_dir("polish_alternate_factors");
  const auto r = run_cli("run '" + (kNasaFan / "alternate_mistuned_design_point.toml").string() +
                             "' -o out --progress",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = factors(dir / "out" / "mistuning.csv", "property_scale", "GJ");
  ASSERT_EQ(got.size(), 28u);
  // Paper's odd blades (1, 3, ...; s = 0, 2, ...) +10 %, even blades -10 %.
  for (const auto& [blade, value] : got) EXPECT_DOUBLE_EQ(value, blade % 2 ? 1.1 : 0.9) << blade;
  // Progress through the frequency iteration, ending at every mode done.
  EXPECT_NE(r.err.find("stability: frequency iteration, modes: 1/"), std::string::npos) << r.err;
  const std::regex last("frequency iteration, modes: ([0-9]+)/([0-9]+) \\(100 %\\)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, last)) << r.err;
  EXPECT_EQ(m[1].str(), m[2].str());
  EXPECT_NE(r.err.find(" left"), std::string::npos) << r.err;
}

TEST(OutputsPolish, CampbellShowsTheRequestedFamiliesOnly) {
  const auto dir = fresh_dir("polish_campbell_families");
  const std::string config = "'" + (kNasaFan / "campbell.toml").string() + "'";
  const auto all =
      run_cli("run " + config + " -o all --set campbell.modes=6 --set campbell.points=5", dir);
  ASSERT_EQ(all.exit_code, 0) << all.err;
  std::set<std::string> labels_all;
  for (const auto& row : read_csv(dir / "all" / "campbell.csv")) labels_all.insert(row[3]);
  EXPECT_TRUE(labels_all.count("1E")) << "the default families include edge";
  const auto some = run_cli("run " + config +
                                " -o some --set campbell.modes=6 --set campbell.points=5"
                                " --set 'campbell.families=[\"flap\",\"torsion\"]'",
                            dir);
  ASSERT_EQ(some.exit_code, 0) << some.err;
  const auto rows = read_csv(dir / "some" / "campbell.csv");
  double top_hz = 0;
  std::set<std::string> labels;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    labels.insert(rows[i][3]);
    top_hz = std::max(top_hz, std::stod(rows[i][4]));
  }
  EXPECT_EQ(labels, (std::set<std::string>{"1F", "2F", "1T", "2T"}));
  // The frequency axis ends just above the highest requested mode.
  const std::string gp = read_text(dir / "some" / "campbell.gp");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(gp, m, std::regex("set yrange \\[0:([0-9.eE+-]+)\\]")));
  EXPECT_NEAR(std::stod(m[1].str()), 1.1 * top_hz, 1e-6 * top_hz);
  EXPECT_NE(gp.find("paper Fig. 3"), std::string::npos);  // the description as title
  const auto bad = run_cli("check " + config + " --set 'campbell.families=[\"tors\"]'", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("campbell.families"), std::string::npos) << bad.err;
}

TEST(OutputsPolish, EngineOrderLabelsNeitherCollideNorLeaveTheBox) {
  std::vector<double> slopes;
  std::vector<std::string> texts;
  for (int e = 1; e <= 40; ++e) {
    slopes.push_back(e / 60.0);
    texts.push_back(std::to_string(e) + "E");
  }
  const double x_min = 0, x_max = 5730, y_max = 700;
  const auto labels = astromic::plots::place_line_labels(slopes, texts, x_min, x_max, y_max);
  ASSERT_FALSE(labels.empty());
  EXPECT_EQ(labels.front().text, "1E");
  for (const auto& l : labels) {
    EXPECT_GE(l.x, x_min);
    EXPECT_LE(l.x, x_max);
    EXPECT_GE(l.y, 0);
    EXPECT_LE(l.y, y_max);
    // On its line.
    const int order = std::stoi(l.text);
    EXPECT_NEAR(l.y, order / 60.0 * l.x, 1e-9 * y_max) << l.text;
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    for (std::size_t j = i + 1; j < labels.size(); ++j) {
      const double dx = std::abs(labels[i].x - labels[j].x) / (x_max - x_min);
      const double dy = std::abs(labels[i].y - labels[j].y) / y_max;
      EXPECT_TRUE(dx >= 0.045 || dy >= 0.04) << labels[i].text << " and " << labels[j].text;
    }
  }
}

TEST(OutputsPolish, LabelNumbersAreRounded) {
  EXPECT_EQ(astromic::plots::label_number(1391.1, 5), "1391.1");
  EXPECT_EQ(astromic::plots::label_number(1409.6), "1410");
  EXPECT_EQ(astromic::plots::label_number(12345.678), "12346");
  EXPECT_EQ(astromic::plots::label_number(0.0123456), "0.01235");
  EXPECT_EQ(astromic::plots::label_number(0.1 + 0.2), "0.3");
}

TEST(OutputsPolish, DescribeListsTheMistunableProperties) {
  const auto dir = fresh_dir("polish_describe");
  const auto beam = run_cli("describe beam_galerkin", dir);
  ASSERT_EQ(beam.exit_code, 0) << beam.err;
  for (const char* name : {"EIxx", "EIzz", "GJ", "EA", "EB1", "EB2", "km1", "km2"})
    EXPECT_NE(beam.out.find(name), std::string::npos) << name;
  EXPECT_NE(beam.out.find("mistunable properties"), std::string::npos) << beam.out;
  const auto section = run_cli("describe typical_section", dir);
  EXPECT_NE(section.out.find("mistunable properties"), std::string::npos) << section.out;
}

}  // namespace
