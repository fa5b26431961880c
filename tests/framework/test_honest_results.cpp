// No number is presented as converged unless it is: a plugin's NaN or
// infinity stops the run naming the plugin and the case (through a loaded
// library and through the built-in path), and modes that did not converge
// either fail the run or, when the user asks for them, are marked as such
// in results.json, the CSV and on stderr.
#include <gtest/gtest.h>

#include <astromic/aero_model.hpp>
#include <astromic/solver.hpp>
#include <limits>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "loader/builtin_plugins.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace astromic::testing;  // the CLI helpers of test_support.hpp

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(HonestResults, NanFromALoadedAeroPluginStopsTheRunNamingPluginAndCase) {
  const fs::path dir = fresh_dir("honest_nan_library");
  std::string text = replace_first(section_config(), "analysis = \"stability\"",
                                   "analysis = \"stability\"\nplugin_paths = [\"" +
                                       std::string(ASTROMIC_BAD_PLUGIN_DIR) + "\"]");
  text = replace_first(text, "plugin = \"theodorsen\"", "plugin = \"nan_aero\"");
  write_text(dir / "case.toml", text);
  const auto run = run_cli("run case.toml -o out", dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("aero plugin 'nan_aero' returned l_hh = (nan,nan)"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("for the case M 0, k "), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "results.json"));
}

// Built-in plugins that return NaN, used without any library.
class NanAero final : public astromic::AeroModel {
 public:
  std::string check(const astromic::AeroCase&) const override { return ""; }
  astromic::AeroCoefficients coefficients(const astromic::AeroCase&) const override {
    astromic::AeroCoefficients c;
    c.l_aa = {1.0, std::numeric_limits<double>::infinity()};
    return c;
  }
  double resonance_margin(const astromic::AeroCase&) const override { return 1.0; }
};

class NanSolver final : public astromic::CascadeSolver {
 public:
  bool supports(astromic::MistuningSymmetry) const override { return true; }
  std::vector<astromic::CascadeEigenpair> solve(
      const astromic::CascadeProblem& problem) const override {
    astromic::CascadeEigenpair pair;
    pair.gamma = {kNan, 0.0};
    const Eigen::Index n = problem.blade_count * problem.mass.front().rows();
    pair.wave_coordinates = Eigen::VectorXcd::Ones(n);
    pair.blade_coordinates = Eigen::VectorXcd::Ones(n);
    return {pair};
  }
};

const astromic::PluginEntry& nan_aero_entry() {
  static const astromic::PluginEntry e{
      {"builtin_nan_aero", astromic::PluginKind::aero_model, "1.0.0", "infinite l_aa", {}},
      [](const astromic::ParameterSet&) -> astromic::Plugin* { return new NanAero(); }};
  return e;
}

const astromic::PluginEntry& nan_solver_entry() {
  static const astromic::PluginEntry e{
      {"builtin_nan_solver", astromic::PluginKind::solver, "1.0.0", "NaN eigenvalue", {}},
      [](const astromic::ParameterSet&) -> astromic::Plugin* { return new NanSolver(); }};
  return e;
}

std::string error_of_cascade_modes(const std::string& config) {
  astromic::model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = astromic::plugins::builtin_plugin_entries();
  options.builtins.push_back(&nan_aero_entry());
  options.builtins.push_back(&nan_solver_entry());
  options.threads = 1;
  const astromic::model::Study study = astromic::model::load_study_text(
      config, "builtin.toml", options, astromic::analyses::analysis_definitions());
  try {
    astromic::analyses::cascade_modes(
        study, *study.operating_point,
        astromic::analyses::read_mode_settings(study.analysis_parameters));
  } catch (const astromic::DomainError& e) {
    return e.what();
  }
  return "no error";
}

TEST(HonestResults, NanFromBuiltInAeroAndSolverIsAnErrorNamingThePlugin) {
  const std::string aero = error_of_cascade_modes(
      replace_first(section_config(), "\"theodorsen\"", "\"builtin_nan_aero\""));
  EXPECT_NE(aero.find("aero plugin 'builtin_nan_aero' returned l_aa = (1,inf)"), std::string::npos)
      << aero;
  EXPECT_NE(aero.find("IBPA "), std::string::npos) << aero;
  const std::string solver =
      error_of_cascade_modes(section_config() + "\n[solver]\nplugin = \"builtin_nan_solver\"\n");
  EXPECT_NE(solver.find("solver plugin 'builtin_nan_solver' returned NaN or infinity"),
            std::string::npos)
      << solver;
}

// One frequency iteration cannot reach a tolerance of 1e-12 (the fixed-point
// scan, which would find the fixed point anyway, is off).
std::string unconverged_config(const std::string& mode) {
  return replace_first(
      section_config(), "families = [\"flap\", \"torsion\"]",
      "families = [\"flap\", \"torsion\"]\nmax_iterations = 1\nfixed_point_scan = false\n"
      "iteration_tolerance = 1e-12\nunconverged_modes = \"" +
          mode + "\"");
}

TEST(HonestResults, UnconvergedModesFailTheRunUnlessReported) {
  const fs::path dir = fresh_dir("honest_unconverged");
  write_text(dir / "fail.toml", unconverged_config("fail"));
  const auto failed = run_cli("run fail.toml -o failed", dir);
  EXPECT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_NE(failed.err.find("did not converge"), std::string::npos) << failed.err;
  EXPECT_FALSE(fs::exists(dir / "failed" / "results.json"));

  write_text(dir / "report.toml", unconverged_config("report"));
  const auto reported = run_cli("run report.toml -o reported", dir);
  ASSERT_EQ(reported.exit_code, 0) << reported.err;
  // stderr says so even without --progress.
  EXPECT_NE(reported.err.find("warning: stability: mode "), std::string::npos) << reported.err;
  EXPECT_NE(reported.err.find("not converged after 1 iterations"), std::string::npos)
      << reported.err;
  const std::string json = read_text(dir / "reported" / "results.json");
  EXPECT_NE(json.find("\"converged\": false,\n  \"unconverged\": [\"mode "), std::string::npos)
      << json;
  // Stability is not claimed when a mode of interest did not converge.
  EXPECT_NE(json.find("\"stable\": null"), std::string::npos) << json;
  const std::string csv = read_text(dir / "reported" / "eigenvalues.csv");
  EXPECT_NE(csv.find(",false,1,"), std::string::npos) << csv;
}

TEST(HonestResults, ConvergedRunSaysSo) {
  const fs::path dir = fresh_dir("honest_converged");
  write_text(dir / "case.toml", section_config());
  const auto run = run_cli("run case.toml -o out", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string json = read_text(dir / "out" / "results.json");
  EXPECT_NE(json.find("\"converged\": true,\n  \"unconverged\": []"), std::string::npos) << json;
  EXPECT_EQ(run.err.find("warning"), std::string::npos) << run.err;
}

}  // namespace
