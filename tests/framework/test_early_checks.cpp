// Errors found before any work, by `check` as well as `run`: ranges that are
// reversed or empty, keys that contradict each other, references to
// plugins that do not fit, and input that has no meaning. Each is refused
// with exit code 2, the file:line:column (for --set: the --set argument)
// and the key, and leaves no results folder.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace astromic::testing;  // the CLI helpers of test_support.hpp

namespace {

// "case.toml:line:column:" of `token` where it first follows `context`.
std::string located(const std::string& text, const std::string& token,
                    const std::string& context = "") {
  const auto [line, column] = line_column(text, token, context);
  return "case.toml:" + std::to_string(line) + ":" + std::to_string(column) + ":";
}

struct EarlyCase {
  std::string name;
  std::string text;
  std::string args;   ///< extra command-line arguments (--set ...)
  std::string where;  ///< the message starts with this location
  std::string key;
  std::string words;
};

// The stability study with its [stability] section replaced by `section`.
std::string with_analysis(const std::string& analysis, const std::string& section) {
  std::string text = replace_first(section_config(), "analysis = \"stability\"",
                                   "analysis = \"" + analysis + "\"");
  return replace_first(text, "[stability]\nfamilies = [\"flap\", \"torsion\"]", section);
}

std::vector<EarlyCase> early_cases() {
  std::vector<EarlyCase> cases;
  // `token` is the value the message must point at, found after `context`.
  auto add = [&](std::string name, std::string text, std::string context, std::string token,
                 std::string key, std::string words, std::string args = "") {
    const std::string where = located(text, token, context);
    cases.push_back({std::move(name), std::move(text), std::move(args), where, std::move(key),
                     std::move(words)});
  };
  {
    const std::string t = with_analysis(
        "campbell", "[campbell]\nrotor_speed_start_rad_s = 600.0\nrotor_speed_stop_rad_s = 100.0");
    add("campbell_reversed", t, "rotor_speed_stop_rad_s", "100.0",
        "campbell.rotor_speed_stop_rad_s", "reversed or empty");
  }
  {
    const std::string t = with_analysis(
        "campbell", "[campbell]\nrotor_speed_stop_rad_s = 500.0\nrotor_speed_stop_rpm = 3000.0");
    add("campbell_rad_s_and_rpm", t, "rotor_speed_stop_rpm", "3000.0",
        "campbell.rotor_speed_stop_rpm", "not both");
  }
  {
    const std::string t = with_analysis(
        "flutter_boundary",
        "[flutter_boundary]\nrotor_speed_min_rad_s = 500.0\nrotor_speed_max_rad_s = 100.0");
    add("boundary_min_above_max", t, "rotor_speed_max_rad_s", "100.0",
        "flutter_boundary.rotor_speed_max_rad_s", "reversed or empty");
  }
  {
    const std::string t =
        with_analysis("flutter_boundary", "[flutter_boundary]\ndesign_point = [4267.0]");
    add("one_element_design_point", t, "design_point", "[4267.0]", "flutter_boundary.design_point",
        "2 numbers");
  }
  {
    const std::string t = with_analysis("flutter_boundary",
                                        "[flutter_boundary]\naxial_mach = [0.3]\n"
                                        "axial_mach_points = 4");
    add("boundary_list_and_range", t, "axial_mach_points", "4",
        "flutter_boundary.axial_mach_points", "not both");
  }
  {
    const std::string t = replace_first(section_config(), "families = [\"flap\", \"torsion\"]",
                                        "families = [\"flap\"]\nfrequency_window = [1.3, 0.7]");
    add("window_reversed", t, "frequency_window", "[1.3, 0.7]", "stability.frequency_window",
        "reversed or empty");
  }
  {
    const std::string t = replace_first(section_config(), "families = [\"flap\", \"torsion\"]",
                                        "families = [\"flap\"]\nfrequency_window = [0.7]");
    add("window_one_number", t, "frequency_window", "[0.7]", "stability.frequency_window",
        "2 numbers");
  }
  {
    const std::string t =
        replace_first(section_config(), "families = [\"flap\", \"torsion\"]", "families = []");
    add("no_family", t, "families", "[]", "stability.families", "no mode family");
  }
  {
    const std::string t = replace_first(section_config(), "blade_count = 4", "blade_count = 5") +
                          "\n[mistuning]\nplugin = \"alternate\"\nfamily = \"torsion\"\n"
                          "odd_scale = 1.02\n";
    add("odd_blade_count_alternate", t, "", "[mistuning]", "mistuning", "even blade count");
  }
  {
    // With 40 blades and a spread of 10, some draw is <= 0 whatever the
    // random stream (each has probability 0.46).
    const std::string t = replace_first(section_config(), "blade_count = 4", "blade_count = 40") +
                          "\n[mistuning]\nplugin = \"random\"\nfamily = \"torsion\"\n"
                          "standard_deviation = 10.0\n";
    add("random_draw_not_positive", t, "", "[mistuning]", "mistuning", "<= 0");
  }
  {
    const std::string t = with_analysis(
        "section_comparison", "[section_comparison]\nsection_plugin = \"typical_sektion\"");
    add("misspelt_section_plugin", t, "section_plugin", "\"typical_sektion\"",
        "section_comparison.section_plugin", "did you mean 'typical_section'");
  }
  {
    const std::string t = with_analysis(
        "section_comparison", "[section_comparison]\nsection_plugin = \"typical_section\"");
    add("section_plugin_is_the_structure", t, "section_plugin", "\"typical_section\"",
        "section_comparison.section_plugin", "compared with itself");
  }
  {
    const std::string t =
        with_analysis("section_comparison", "[section_comparison]\nspan_stations = []");
    add("no_span_station", t, "span_stations", "[]", "section_comparison.span_stations",
        "no span station");
  }
  {
    const std::string t = replace_first(section_config(), "rotor_speed_rad_s = 0.0\n", "");
    add("operating_point_without_speed", t, "", "[operating_point]", "operating_point.rotor_speed",
        "needs the rotor speed");
  }
  {
    const std::string t = replace_first(
        section_config(), "[operating_point]\nrotor_speed_rad_s = 0.0\naxial_mach = 0.0",
        "operating_point = [1, 2]");
    add("operating_point_scalar", t, "", "[1, 2]", "operating_point", "expected a table");
  }
  cases.push_back({"operating_point_set_scalar", section_config(), "--set operating_point=5",
                   "--set operating_point=5:", "operating_point", "expected a table"});
  cases.push_back({"set_unknown_bare_word", section_config(), "--set stability.colour=red",
                   "--set stability.colour=red:", "stability.colour", "unknown key"});
  {
    // The beam compared with itself, through --set: located at the --set.
    const std::string config = read_text(fs::path(ASTROMIC_SOURCE_DIR) / "configs" / "nasa_fan" /
                                         "beam_vs_typical_section.toml");
    cases.push_back({"section_plugin_beam",
                     "include = \"" + std::string(ASTROMIC_SOURCE_DIR) +
                         "/configs/nasa_fan/beam_vs_typical_section.toml\"\n",
                     "--set section_comparison.section_plugin=beam_galerkin",
                     "--set section_comparison.section_plugin=beam_galerkin:",
                     "section_comparison.section_plugin", "compared with itself"});
    (void)config;
  }
  {
    // Above max_work_units: refused at the key that sets the size.
    const std::string t =
        with_analysis("mistuning_statistics",
                      "[mistuning_statistics]\nspreads = [0.0, 0.01]\nsamples = 10000000");
    add("work_limit_statistics", t, "samples", "10000000", "mistuning_statistics.samples",
        "20000000 work units (10000000 samples x 2 spreads x 1 patterns x 1 operating points), "
        "more than max_work_units = 100000");
    const std::string c =
        with_analysis("campbell", "[campbell]\nrotor_speed_stop_rad_s = 500.0\npoints = 50");
    add("work_limit_lowered",
        replace_first(c, "analysis = \"campbell\"", "analysis = \"campbell\"\nmax_work_units = 10"),
        "points", "50", "campbell.points", "50 work units (50 rotor speeds");
  }
  return cases;
}

void PrintTo(const EarlyCase& c, std::ostream* os) { *os << c.name; }

class EarlyCheck : public ::testing::TestWithParam<EarlyCase> {};

TEST_P(EarlyCheck, CheckAndRunRefuseWithLocation) {
  const EarlyCase& c = GetParam();
  const fs::path dir = fresh_dir("early_" + c.name);
  write_text(dir / "case.toml", c.text);
  expect_check_and_run_refuse(dir, c.args, "error: " + c.where, c.key, c.words);
}

// `check` says how large a study is before anyone runs it, and a study
// above the limit runs once the limit is raised on purpose.
TEST(EarlyCheck, CheckPrintsTheWorkEstimateAndTheLimitCanBeRaised) {
  const fs::path dir = fresh_dir("early_work_estimate");
  write_text(dir / "case.toml",
             with_analysis("campbell", "[campbell]\nrotor_speed_stop_rad_s = 500.0\npoints = 61"));
  const auto check = run_cli("check case.toml", dir);
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(check.out.find("work: 61 work units (61 rotor speeds"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("limit max_work_units = 100000"), std::string::npos) << check.out;
  const auto lowered = run_cli("check case.toml --set max_work_units=60", dir);
  EXPECT_EQ(lowered.exit_code, 2) << lowered.out;
  EXPECT_NE(lowered.err.find("more than max_work_units = 60"), std::string::npos) << lowered.err;
  const auto raised = run_cli("check case.toml --set max_work_units=61", dir);
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
}

INSTANTIATE_TEST_SUITE_P(Table, EarlyCheck, ::testing::ValuesIn(early_cases()),
                         [](const auto& info) { return info.param.name; });

// A frequency window that holds no mode is known only once the eigenvalues
// are: `run` refuses it at the key, with where the modes are, and writes
// nothing (it used to write empty results and a gnuplot error log).
TEST(EarlyCheck, FrequencyWindowWithoutModesIsAnError) {
  const fs::path dir = fresh_dir("early_empty_window");
  const std::string text = replace_first(section_config(), "families = [\"flap\", \"torsion\"]",
                                         "families = [\"flap\", \"torsion\"]\n"
                                         "frequency_window = [50.0, 60.0]");
  write_text(dir / "case.toml", text);
  const auto result = run_cli("run case.toml -o out", dir);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find(located(text, "[50.0, 60.0]")), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("stability.frequency_window"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("no mode of the families"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// `coefficients` refuses values outside the physical or the plugin's range
// with exit 2, naming the option or parameter and its allowed range.
TEST(EarlyCheck, CoefficientsRefusesBadValuesWithExitTwo) {
  const fs::path dir = fresh_dir("early_coefficients");
  const std::string good =
      "coefficients --aero smith_subsonic --reduced-frequency 0.5 --gap-chord 1 "
      "--stagger-deg 30 --ibpa-deg 45 --pivot 0 ";
  struct Bad {
    std::string args, words;
  };
  const std::vector<Bad> bad = {
      {good + "--mach 6", "mach = 6 outside [0, 1)"},
      {good + "--mach -1", "--mach -1 is outside the allowed range [0, inf)"},
      {good + "--mach nan", "--mach nan is outside the allowed range [0, inf)"},
      {good + "--mach inf", "--mach inf is outside the allowed range [0, inf)"},
      {"coefficients --aero smith_subsonic --mach 0.5 --reduced-frequency 0 --gap-chord 1 "
       "--ibpa-deg 45",
       "--reduced-frequency 0 is outside the allowed range (0, inf)"},
      {"coefficients --aero smith_subsonic --mach 0.5 --reduced-frequency 0.5 --gap-chord -1 "
       "--ibpa-deg 45",
       "--gap-chord -1 is outside the allowed range (0, inf)"},
      {good + "--mach 0.5:6:0.5", "outside [0, 1)"},
  };
  for (const auto& b : bad) {
    const auto result = run_cli(b.args, dir);
    EXPECT_EQ(result.exit_code, 2) << b.args << "\n" << result.err;
    EXPECT_NE(result.err.find(b.words), std::string::npos) << b.args << "\n" << result.err;
  }
  EXPECT_EQ(run_cli(good + "--mach 0.5", dir).exit_code, 0);
}

}  // namespace
