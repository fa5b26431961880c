// Mistuning statistics on the paper's fan at the design point (446.8 rad/s,
// axial Mach 0.55, random GJ, sigma = 3 %): samples per second of the fast
// sample solve (aero table, reduced pencil of the torsion modes, candidates
// finished on the full pencil), on one thread, tuned + random (argument 0)
// and alternate GJ +-10 % + random (argument 1), and the one-off cost of
// the aero table.
#include <benchmark/benchmark.h>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_statistics_random.hpp"
#include "analyses/mistuning_statistics_solver.hpp"
#include "loader/builtin_plugins.hpp"

using namespace astromic;
namespace st = astromic::analyses::statistics;

namespace {

model::Study load() {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  options.threads = 1;
  return model::load_study(
      std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/random_mistuning_statistics.toml",
      options, analyses::analysis_definitions());
}

constexpr double kOmega0 = 1391.1;

void BM_AeroTable(benchmark::State& state) {
  const model::Study study = load();
  const OperatingPoint op = *study.operating_point;
  const BladeMatrices blade = study.structure->assemble(op, BladeModification{});
  double lo = 0.85;
  for (auto _ : state) {
    lo += 1e-6;  // new frequencies: nothing from the aero cache
    benchmark::DoNotOptimize(
        st::AeroTable(study, blade, op, 28, lo * kOmega0, 1.15 * kOmega0, 1e-6));
  }
}
BENCHMARK(BM_AeroTable)->Unit(benchmark::kMillisecond);

void BM_StatisticsSample(benchmark::State& state) {
  const model::Study study = load();
  const OperatingPoint op = *study.operating_point;
  const int n = study.structure->geometry().blade_count;
  const BladeMatrices nominal = study.structure->assemble(op, BladeModification{});
  const st::AeroTable table(study, nominal, op, n, 0.85 * kOmega0, 1.15 * kOmega0, 1e-6);
  st::SampleSolveSettings settings;
  settings.modes = analyses::read_mode_settings(study.analysis_parameters);
  std::uint64_t sample = 0;
  for (auto _ : state) {
    const auto f =
        st::sample_factors(1, 5, sample++, n, st::FactorLaw{st::Distribution::normal, 0.03});
    std::vector<BladeMatrices> blades;
    for (int b = 0; b < n; ++b) {
      BladeModification m;
      m.property_scale["GJ"] = f[b] * (state.range(0) == 0 ? 1.0 : (b % 2 == 0 ? 1.1 : 0.9));
      blades.push_back(study.structure->assemble(op, m));
    }
    benchmark::DoNotOptimize(st::least_stable_mode(study, op, kOmega0, blades,
                                                   MistuningSymmetry::general, &table, settings));
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StatisticsSample)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
