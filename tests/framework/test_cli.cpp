// The command line as a user meets it: bad configs are refused with exit
// code 2 and a message naming file:line:column and the key, and leave no
// results folder; good runs are reproducible to the byte.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <regex>

#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace astromic::testing;  // the CLI helpers of test_support.hpp

namespace {

struct BadConfig {
  std::string name;
  std::string text;
  std::string located_token;  ///< the message must point at this token
  std::string key;            ///< and name this key
  std::string words;          ///< and say this
  bool check_column = true;
};

std::vector<BadConfig> bad_configs() {
  const std::string base = section_config();
  std::vector<BadConfig> cases;
  cases.push_back({"syntax_error", replace_first(base, "mass_ratio = 20.0", "mass_ratio = = 20.0"),
                   "mass_ratio = = 20.0", "", "TOML syntax error", false});
  cases.push_back({"unknown_key",
                   replace_first(base, "mass_ratio = 20.0", "mass_ratio = 20.0\ncolour = 3"),
                   "colour", "structure.colour", "unknown key"});
  cases.push_back({"near_miss_key", replace_first(base, "mass_ratio = 20.0", "mass_raito = 20.0"),
                   "mass_raito", "structure.mass_raito", "did you mean 'mass_ratio'"});
  cases.push_back({"wrong_type", replace_first(base, "mass_ratio = 20.0", "mass_ratio = \"heavy\""),
                   "\"heavy\"", "structure.mass_ratio", "expected a number"});
  cases.push_back({"missing_key", replace_first(base, "analysis = \"stability\"\n", ""),
                   "# A small", "analysis", "missing required key", false});
  cases.push_back({"out_of_range", replace_first(base, "elastic_axis = -0.2", "elastic_axis = 3.0"),
                   "3.0", "structure.elastic_axis", "outside the allowed range [-1, 1]"});
  cases.push_back({"missing_include",
                   replace_first(base, "plugin = \"typical_section\"",
                                 "plugin = \"typical_section\"\ninclude = \"no_such_blade.toml\""),
                   "\"no_such_blade.toml\"", "include", "does not exist"});
  cases.push_back({"unknown_plugin",
                   replace_first(base, "\"typical_section\"", "\"typical_sektion\""),
                   "\"typical_sektion\"", "structure.plugin", "did you mean 'typical_section'"});
  cases.push_back({"unknown_section", replace_first(base, "[stability]", "[stabilty]"), "stabilty",
                   "stabilty", "did you mean 'stability'"});
  return cases;
}

void PrintTo(const BadConfig& c, std::ostream* os) { *os << c.name; }

class BadConfigTest : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadConfigTest, RefusedWithLocationAndNoResults) {
  const BadConfig& c = GetParam();
  const fs::path dir = fresh_dir("bad_" + c.name);
  write_text(dir / "case.toml", c.text);
  const auto [line, column] = line_column(c.text, c.located_token);
  const std::string where = "case.toml:" + std::to_string(line) + ":" +
                            (c.check_column ? std::to_string(column) + ":" : std::string());
  expect_check_and_run_refuse(dir, "", where, c.key, c.words);
}

INSTANTIATE_TEST_SUITE_P(Table, BadConfigTest, ::testing::ValuesIn(bad_configs()),
                         [](const auto& info) { return info.param.name; });

TEST(Cli, AllIssuesOfAConfigAreReportedTogether) {
  const fs::path dir = fresh_dir("many_issues");
  std::string text = replace_first(section_config(), "mass_ratio = 20.0", "mass_raito = 20.0");
  text = replace_first(text, "elastic_axis = -0.2", "elastic_axis = 3.0");
  write_text(dir / "case.toml", text);
  const auto result = run_cli("check case.toml", dir);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("mass_raito"), std::string::npos);
  EXPECT_NE(result.err.find("elastic_axis"), std::string::npos);
}

TEST(Cli, RunTwiceGivesByteIdenticalResults) {
  const fs::path dir = fresh_dir("twice");
  write_text(dir / "case.toml", section_config());
  const auto first = run_cli("run case.toml -o a", dir);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto second = run_cli("run case.toml -o b", dir);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const std::string a = read_text(dir / "a" / "results.json");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, read_text(dir / "b" / "results.json"));
  EXPECT_EQ(read_text(dir / "a" / "eigenvalues.csv"), read_text(dir / "b" / "eigenvalues.csv"));
  for (const char* file : {"config.resolved.toml", "manifest.json", "eigenvalues.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "a" / file)) << file;
  }
  const std::string manifest = read_text(dir / "a" / "manifest.json");
  for (const char* key : {"git_commit", "sha256", "start_time_utc", "host", "typical_section"}) {
    EXPECT_NE(manifest.find(key), std::string::npos) << key;
  }
}

TEST(Cli, ExistingResultsNeedForce) {
  const fs::path dir = fresh_dir("force");
  write_text(dir / "case.toml", section_config());
  ASSERT_EQ(run_cli("run case.toml -o out", dir).exit_code, 0);
  const auto again = run_cli("run case.toml -o out", dir);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("--force"), std::string::npos);
  EXPECT_EQ(run_cli("run case.toml -o out --force", dir).exit_code, 0);
}

TEST(Cli, SetOverridesAnyValueAndIsValidated) {
  const fs::path dir = fresh_dir("set");
  write_text(dir / "case.toml", section_config());
  const auto ok = run_cli("run case.toml -o out --set structure.reduced_velocity=1.5", dir);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(read_text(dir / "out" / "config.resolved.toml").find("reduced_velocity = 1.5"),
            std::string::npos);
  const auto bad = run_cli("check case.toml --set structure.elastic_axis=9", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("structure.elastic_axis"), std::string::npos) << bad.err;
}

TEST(Cli, VersionPluginsDescribeAndUsage) {
  const fs::path dir = fresh_dir("misc");
  const auto version = run_cli("--version", dir);
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("astromic"), std::string::npos);
  const auto plugins = run_cli("plugins --json", dir);
  EXPECT_EQ(plugins.exit_code, 0);
  for (const char* name : {"beam_galerkin", "typical_section", "smith_subsonic",
                           "adamczyk_goldstein", "theodorsen", "alternate", "auto_solver"}) {
    EXPECT_NE(plugins.out.find(std::string("\"") + name + "\""), std::string::npos) << name;
  }
  const auto describe = run_cli("describe typical_section", dir);
  EXPECT_EQ(describe.exit_code, 0);
  EXPECT_NE(describe.out.find("mass_ratio"), std::string::npos);
  EXPECT_EQ(run_cli("describe typical_sektion", dir).exit_code, 2);
  EXPECT_EQ(run_cli("frobnicate", dir).exit_code, 2);
  EXPECT_EQ(run_cli("run", dir).exit_code, 2);
}

}  // namespace

namespace {
// A file named in a config (unit "path") is found next to the config that
// names it, wherever the command runs from; a missing one is reported with
// the path that was tried.
TEST(Cli, ConfigFilePathsAreRelativeToTheConfig) {
  const fs::path dir = fresh_dir("relative_paths");
  fs::create_directories(dir / "study");
  write_text(dir / "study" / "scales.csv", "blade,scale\n0,1.02\n1,0.98\n2,1.01\n3,0.99\n");
  const std::string config = section_config() +
                             "\n[mistuning]\nplugin = \"explicit\"\nfamily = \"torsion\"\n"
                             "csv_file = \"scales.csv\"\n";
  write_text(dir / "study" / "mistuned.toml", config);
  const auto found = run_cli("check study/mistuned.toml", dir);
  EXPECT_EQ(found.exit_code, 0) << found.err;
  fs::remove(dir / "study" / "scales.csv");
  write_text(dir / "scales.csv", "1.0\n1.0\n1.0\n1.0\n");  // beside the cwd: not used
  const auto missing = run_cli("check study/mistuned.toml", dir);
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("'study/scales.csv'"), std::string::npos) << missing.err;
}

TEST(Cli, ConfigReferenceDocIsUpToDate) {
  const fs::path dir = fresh_dir("reference");
  const auto result = run_cli("config-reference", dir);
  ASSERT_EQ(result.exit_code, 0);
  const std::string doc = read_text(fs::path(ASTROMIC_SOURCE_DIR) / "docs" / "configs.md");
  EXPECT_EQ(result.out, doc)
      << "docs/configs.md is stale: regenerate it with `build/bin/astromic config-reference > "
         "docs/configs.md`";
}
}  // namespace

namespace {
// The boundary search on the paper's blade at a part-speed, subsonic
// condition made unstable by a dense gas (so only the subsonic theory is
// involved): the crossing must be a root of mu_bar, and axial Mach at
// flutter must fall with rotor speed.
TEST(Cli, FlutterBoundaryFindsRootsOfMu) {
  const fs::path dir = fresh_dir("boundary");
  const std::string config =
      std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/flutter_boundary_tuned.toml";
  const auto r =
      run_cli("run '" + config +
                  "' -o out --set 'flutter_boundary.axial_mach=[0.25, 0.3, 0.35]' "
                  "--set flutter_boundary.rotor_speed_min_rad_s=20 "
                  "--set flutter_boundary.rotor_speed_max_rad_s=150 "
                  "--set flutter_boundary.scan_points=5 --set operating_point.air_density_kg_m3=40",
              dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(dir / "out" / "boundary.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "axial_mach,rotor_speed_rad_s,rotor_speed_rpm,tip_relative_mach,flutter_frequency_hz,"
            "ibpa_deg,family,mu_bar_check,evaluations,crossing,first_unstable,first_unstable_kind,"
            "first_unstable_width,converged");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  std::vector<double> speeds;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 14u);
    // All strips subsonic, one theory throughout: mu_bar is smooth in speed.
    EXPECT_EQ(f[9], "onset");
    speeds.push_back(std::stod(f[1]));
    EXPECT_LT(std::abs(std::stod(f[7])), 1e-4) << "mu_bar at the boundary";
    const double ibpa = std::stod(f[5]);
    EXPECT_GT(ibpa, 0.0);
    EXPECT_LT(ibpa, 180.0);
  }
  ASSERT_EQ(speeds.size(), 3u);
  EXPECT_GT(speeds[0], speeds[1]);
  EXPECT_GT(speeds[1], speeds[2]);
  EXPECT_TRUE(fs::exists(dir / "out" / "boundary.png"));
}

// Where the transonic rule switches a strip from one theory to the other,
// mu_bar jumps; the boundary reports the crossing as a jump and names the
// strip and the two theories.
TEST(Cli, FlutterBoundaryReportsJumpAtTransonicRuleSwitch) {
  const fs::path dir = fresh_dir("boundary_jump");
  const std::string config =
      std::string(ASTROMIC_SOURCE_DIR) + "/tests/framework/configs/transonic_rule_jump.toml";
  const auto r = run_cli("run '" + config + "' -o out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(dir / "out" / "boundary.csv");
  const std::string row = csv.substr(csv.find('\n') + 1);
  EXPECT_NE(row.find(",switch"), std::string::npos) << csv;
  const double speed = std::stod(row.substr(row.find(',') + 1));
  EXPECT_GT(speed, 315.0);
  EXPECT_LT(speed, 328.0);
  const std::string json = read_text(dir / "out" / "results.json");
  EXPECT_NE(json.find("smith_subsonic (transonic rule: subsonic theory at M = 0.9) -> "
                      "adamczyk_goldstein (transonic rule: supersonic theory at M = 1.1)"),
            std::string::npos)
      << json;
}
}  // namespace
