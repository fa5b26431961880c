// End-to-end costs on the paper's fan at a part-speed point where every
// strip is subsonic (250 rad/s, axial Mach 0.4: Smith theory only):
// structural assembly, aero matrices of the blade row (8 strips x 28
// phases), cascade solves, and one whole stability analysis.
#include <benchmark/benchmark.h>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "loader/builtin_plugins.hpp"
#include "model/frequency_iteration.hpp"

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
  const model::Study study =
      load("alternate_mistuned_design_point.toml",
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

// One evaluation of the flutter-boundary search (what TOMS 748 calls): the
// solve at omega0 with all 28 phases, then the frequency iterations of the
// least stable modes, for the Fig. 6 configs at axial Mach 0.55. The
// mistuned point, 450 rad/s, is one where 23 of the 28 torsion modes must be
// iterated; at 480 rad/s fewer are. Every iteration is a new reduced
// frequency, so its aerodynamics are computed afresh (no cache hit).
void boundary_evaluation(benchmark::State& state, const std::string& config, double speed,
                         bool iterate) {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  const model::Study study =
      model::load_study(std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/" + config, options,
                        analyses::analysis_definitions());
  OperatingPoint op = study.operating_point.value_or(OperatingPoint{});
  op.axial_mach = 0.55;
  auto settings = analyses::read_mode_settings(study.analysis_parameters);
  settings.frequency_iteration = iterate;
  std::size_t modes = 0;
  for (auto _ : state) {
    op.rotor_speed_rad_s = speed;
    speed += 1e-6;  // a new flow: nothing comes from the aero cache
    const auto r = analyses::cascade_modes(study, op, settings);
    modes = r.modes.size();
  }
  state.counters["modes_iterated"] = iterate ? static_cast<double>(modes) : 0.0;
}
void BM_BoundaryEvaluationTuned(benchmark::State& state) {
  boundary_evaluation(state, "flutter_boundary_tuned.toml", 340.0, true);
}
BENCHMARK(BM_BoundaryEvaluationTuned)->Unit(benchmark::kMillisecond)->Iterations(3);
void BM_BoundaryEvaluationMistuned(benchmark::State& state) {
  boundary_evaluation(state, "flutter_boundary_alternate_mistuned.toml", state.range(0), true);
}
BENCHMARK(BM_BoundaryEvaluationMistuned)
    ->Arg(450)
    ->Arg(480)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
void BM_BoundaryEvaluationMistunedOmega0SolveOnly(benchmark::State& state) {
  boundary_evaluation(state, "flutter_boundary_alternate_mistuned.toml", 450.0, false);
}
BENCHMARK(BM_BoundaryEvaluationMistunedOmega0SolveOnly)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// One stability-map sample (stability_map.cpp's evaluate: one cascade_modes
// call) at axial Mach 0.4 next to a boundary onset, where the tip strip is
// supersonic and acoustic resonances are within reach of the critical
// phases, so the exact stage scans for fixed points: tuned 382 rad/s
// (onset 381.4), alternate mistuned 520 rad/s (onset 519.2). Counters: modes
// iterated with the exact aerodynamics, their eigen-solves (scans included)
// and how many of them were scanned.
void map_sample(benchmark::State& state, const std::string& config, double speed) {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  options.threads = 1;
  const model::Study study =
      model::load_study(std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/" + config, options,
                        analyses::analysis_definitions());
  OperatingPoint op = study.operating_point.value_or(OperatingPoint{});
  op.axial_mach = 0.4;
  const auto settings = analyses::read_mode_settings(study.analysis_parameters);
  double modes = 0.0, solves = 0.0, scanned = 0.0;
  for (auto _ : state) {
    op.rotor_speed_rad_s = speed;
    speed += 1e-6;  // a new flow: nothing comes from the aero cache
    const auto r = analyses::cascade_modes(study, op, settings);
    modes = static_cast<double>(r.modes.size());
    solves = scanned = 0.0;
    for (const auto& m : r.modes) {
      solves += m.iterations;
      scanned += m.fixed_point_scan ? 1.0 : 0.0;
    }
  }
  state.counters["exact_modes"] = modes;
  state.counters["exact_solves"] = solves;
  state.counters["scanned"] = scanned;
}
void BM_MapSampleTunedNearOnset(benchmark::State& state) {
  map_sample(state, "flutter_boundary_tuned.toml", 382.0);
}
BENCHMARK(BM_MapSampleTunedNearOnset)->Unit(benchmark::kMillisecond)->Iterations(10);
void BM_MapSampleMistunedNearOnset(benchmark::State& state) {
  map_sample(state, "flutter_boundary_alternate_mistuned.toml", 520.0);
}
BENCHMARK(BM_MapSampleMistunedNearOnset)->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace

BENCHMARK_MAIN();
