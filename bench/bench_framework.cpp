// End-to-end costs on the paper's fan at a part-speed point where every
// strip is subsonic (250 rad/s, axial Mach 0.4: Smith theory only):
// structural assembly, aero matrices of the blade row (8 strips x 28
// phases), cascade solves, and one whole stability analysis.
#include <benchmark/benchmark.h>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "model/frequency_iteration.hpp"
#include "plugins/builtin_plugins.hpp"

using namespace astromic;

namespace {

model::Study load(const std::string& config, const std::vector<std::string>& extra = {}) {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  options.overrides = {"operating_point.rotor_speed_rad_s=250", "operating_point.axial_mach=0.4",
                       "stability.reference_frequency_rad_s=1300"};
  options.overrides.insert(options.overrides.end(), extra.begin(), extra.end());
  return model::load_study(std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/" + config,
                           options, analyses::analysis_definitions());
}

void BM_AssembleCascade(benchmark::State& state) {
  const model::Study study = load("tuned_design_point.toml");
  for (auto _ : state)
    benchmark::DoNotOptimize(model::assemble_cascade(study, *study.operating_point));
}
BENCHMARK(BM_AssembleCascade)->Unit(benchmark::kMicrosecond);

void BM_AeroMatricesColdCache(benchmark::State& state) {
  const model::Study study = load("tuned_design_point.toml");
  const auto cascade = model::assemble_cascade(study, *study.operating_point);
  double omega = 1300.0;
  for (auto _ : state) {
    omega += 1e-3;  // a new reduced frequency: nothing comes from the cache
    benchmark::DoNotOptimize(
        study.aero->build(cascade.blades.front(), *study.operating_point, 28, omega));
  }
}
BENCHMARK(BM_AeroMatricesColdCache)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_GeneralSolveWithAero(benchmark::State& state) {
  const model::Study study =
      load("alternate_mistuned_design_point.toml", {"solver.plugin=general_solver"});
  const auto cascade = model::assemble_cascade(study, *study.operating_point);
  CascadeProblem problem;
  model::solve_cascade(study, cascade, *study.operating_point, 1300.0, 1300.0, &problem);
  for (auto _ : state) benchmark::DoNotOptimize(study.solver->solve(problem));
}
BENCHMARK(BM_GeneralSolveWithAero)->Unit(benchmark::kMillisecond);

// The same problem reduced to standard form (LU of B, then zgeev).
void BM_GeneralSolveWithAeroStandardForm(benchmark::State& state) {
  const model::Study study = load("alternate_mistuned_design_point.toml",
                                  {"solver.plugin=general_solver", "solver.method=lapack_standard"});
  const auto cascade = model::assemble_cascade(study, *study.operating_point);
  CascadeProblem problem;
  model::solve_cascade(study, cascade, *study.operating_point, 1300.0, 1300.0, &problem);
  for (auto _ : state) benchmark::DoNotOptimize(study.solver->solve(problem));
}
BENCHMARK(BM_GeneralSolveWithAeroStandardForm)->Unit(benchmark::kMillisecond);

void BM_StabilityTunedDesignPoint(benchmark::State& state) {
  const model::Study study = load("tuned_design_point.toml");
  const auto settings = analyses::read_mode_settings(study.analysis_parameters);
  for (auto _ : state) {
    benchmark::DoNotOptimize(analyses::cascade_modes(study, *study.operating_point, settings));
  }
}
BENCHMARK(BM_StabilityTunedDesignPoint)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
