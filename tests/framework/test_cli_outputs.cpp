// What a user sees from the outputs work of issue #24: SI blade input
// checked with file:line:col errors and its normalised values printed.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>

#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace astromic::testing;  // the CLI helpers of test_support.hpp

namespace {

// Blade b's phase against blade 1 is kPhaseSign (b - 1) sigma for a tuned
// travelling wave of interblade phase angle sigma (docs/theory/beam.md).
constexpr double kPhaseSign = 1.0;

const fs::path kNasaFan = fs::path(ASTROMIC_SOURCE_DIR) / "configs" / "nasa_fan";

// The design-point config with its blade include pointed at `blade_file`.
std::string design_point_with_blade(const std::string& blade_file) {
  std::string text = read_text(kNasaFan / "tuned_design_point.toml");
  const std::string from = "include = \"blade.toml\"";
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos);
  text.replace(pos, from.size(), "include = \"" + blade_file + "\"");
  return text;
}

TEST(CliSiBlade, CheckPrintsTheNormalisedValues) {
  const auto dir = fresh_dir("si_blade_check");
  write_text(dir / "blade_si.toml", read_text(kNasaFan / "blade_si.toml"));
  write_text(dir / "case.toml", design_point_with_blade("blade_si.toml"));
  const auto result = run_cli("check case.toml", dir);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // References chosen from the root station: b_R = 1.010 * 0.0946 m.
  EXPECT_NE(result.out.find("b_R 0.095546 m"), std::string::npos) << result.out;
  // EIzz / EIxx at the root stays 112.4 / 0.9719.
  EXPECT_NE(result.out.find("EIzz = 115.65"), std::string::npos) << result.out;
}

TEST(CliSiBlade, WrongUnitAndMissingKeyNameFileLineColumn) {
  const auto dir = fresh_dir("si_blade_errors");
  const std::string si = read_text(kNasaFan / "blade_si.toml");
  // A normalised row (no unit) in an SI blade: reported at its own line.
  std::string wrong = si;
  const std::string gj = "\nGJ_N_m2 = ";  // the row, not the header comment
  const auto pos = wrong.find(gj);
  ASSERT_NE(pos, std::string::npos);
  wrong.replace(pos, gj.size(), "\nGJ = ");
  int line = 1;
  for (std::size_t i = 0; i <= pos; ++i) line += wrong[i] == '\n';
  write_text(dir / "blade_si.toml", wrong);
  write_text(dir / "case.toml", design_point_with_blade("blade_si.toml"));
  const auto bad = run_cli("check case.toml", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(std::regex_search(
      bad.err, std::regex("blade_si\\.toml:" + std::to_string(line) + ":[0-9]+: .*sections\\.GJ")))
      << bad.err;
  // The SI row missing altogether: named, with the file and a line:column.
  std::string missing = si;
  const auto start = missing.find(gj) + 1;
  missing.erase(start, missing.find('\n', start) - start + 1);
  write_text(dir / "blade_si.toml", missing);
  const auto absent = run_cli("check case.toml", dir);
  EXPECT_EQ(absent.exit_code, 2);
  EXPECT_TRUE(
      std::regex_search(absent.err, std::regex("\\.toml:[0-9]+:[0-9]+: .*sections\\.GJ_N_m2")))
      << absent.err;
  EXPECT_NE(absent.err.find("missing"), std::string::npos) << absent.err;
}

}  // namespace

namespace {

std::string shell_output(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  if (pipe) pclose(pipe);
  return out;
}

TEST(CliHelp, EveryCommandHasHelpThatExitsZero) {
  const auto dir = fresh_dir("help_commands");
  const auto general = run_cli("help", dir);
  EXPECT_EQ(general.exit_code, 0);
  EXPECT_NE(general.out.find("config-reference"), std::string::npos) << general.out;
  EXPECT_NE(general.out.find("--threads"), std::string::npos) << general.out;
  for (const std::string command :
       {"run", "check", "plugins", "describe", "coefficients", "config-reference", "help"}) {
    const auto help = run_cli("help " + command, dir);
    EXPECT_EQ(help.exit_code, 0) << command << help.err;
    EXPECT_NE(help.out.find("astromic " + command), std::string::npos) << command << help.out;
    const auto flag = run_cli(command + " --help", dir);
    EXPECT_EQ(flag.exit_code, 0) << command << flag.err;
    EXPECT_EQ(flag.out, help.out) << command;
  }
  EXPECT_NE(run_cli("help run", dir).out.find("--threads"), std::string::npos);
  EXPECT_EQ(run_cli("help frobnicate", dir).exit_code, 2);
}

// One small run (typical-section cascade, Theodorsen aero, 4 tuned blades):
// manifest hashes the effective config, results carry a schema version,
// mode shapes and per-blade phases are written.
TEST(CliOutputs, ManifestSchemaVersionAndModeShapes) {
  const auto dir = fresh_dir("outputs_run");
  write_text(dir / "case.toml", read_text(fs::path(ASTROMIC_TEST_CONFIG_DIR) / "section.toml"));
  const auto run = run_cli("run case.toml -o out --set structure.reduced_velocity=1.5", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string manifest = read_text(dir / "out" / "manifest.json");
  const std::string resolved_sha =
      shell_output("sha256sum '" + (dir / "out" / "config.resolved.toml").string() + "'")
          .substr(0, 64);
  EXPECT_NE(manifest.find("\"effective_config_sha256\": \"" + resolved_sha + "\""),
            std::string::npos)
      << manifest;
  const std::string results = read_text(dir / "out" / "results.json");
  EXPECT_NE(results.find("\"schema_version\": 2"), std::string::npos);
  EXPECT_NE(results.find("\"mode_shapes\""), std::string::npos);
  // A typical section has one station.
  const std::string shapes = read_text(dir / "out" / "mode_shapes.csv");
  EXPECT_EQ(shapes.rfind("mode_id,label,span_fraction,flap_m,edge_m,torsion_rad", 0), 0u) << shapes;
  // Tuned: every blade moves alike, shifted by the interblade phase angle
  // (blade b + 1 against blade 1: b sigma, mod 360, in (-180, 180]).
  const std::string blades = read_text(dir / "out" / "blade_modes.csv");
  std::istringstream lines(blades);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "mode_id,frequency_hz,ibpa_deg,blade,amplitude,phase_deg");
  int rows = 0;
  while (std::getline(lines, line)) {
    std::vector<double> v;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 6u) << line;
    const double ibpa = v[2];
    const double blade = v[3];
    EXPECT_NEAR(v[4], 1.0, 1e-6) << line;  // tuned: equal amplitudes
    double expected = std::remainder(kPhaseSign * (blade - 1) * ibpa, 360.0);
    if (expected <= -180.0 + 1e-6) expected += 360.0;
    double diff = std::remainder(v[5] - expected, 360.0);
    EXPECT_NEAR(diff, 0.0, 1e-4) << line;
    ++rows;
  }
  EXPECT_GT(rows, 4);
}

}  // namespace
