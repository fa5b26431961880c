// Benchmarks of the smith_subsonic aerodynamics: one evaluation (four
// coefficients at the default tolerance 1e-6) and the blade set of the
// Kaza & Kielb rotor (8 stations x 28 interblade phase angles, subsonic
// station parameters in the range of seed-notes.md). The instruction set of
// the vectorised parts is SmithCascade::instruction_set() (ASTROMIC_SIMD
// caps it).
#include <benchmark/benchmark.h>

#include <cmath>
#include <thread>

#include "smith_cascade.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

astromic::AeroCase station_case(int station, int phase) {
  // M, s/c, stagger and k spread over the range of the paper's blade.
  static const double mach[8] = {0.761, 0.809, 0.895, 0.9, 0.9, 0.85, 0.8, 0.7};
  static const double gap[8] = {0.47, 0.52, 0.58, 0.64, 0.70, 0.76, 0.80, 0.84};
  static const double stagger_deg[8] = {44.4, 50.0, 55.0, 59.0, 62.0, 64.5, 66.5, 68.0};
  static const double k[8] = {0.51, 0.49, 0.47, 0.45, 0.43, 0.41, 0.39, 0.38};
  astromic::AeroCase c;
  c.mach = mach[station];
  c.gap_chord = gap[station];
  c.stagger_rad = stagger_deg[station] * kPi / 180.0;
  c.reduced_frequency = k[station];
  c.ibpa_rad = 2.0 * kPi * phase / 28.0;
  return c;
}

void BM_SmithOneEvaluation(benchmark::State& state) {
  const astromic::smith::SmithCascade cascade;
  astromic::AeroCase c = station_case(3, 5);
  for (auto _ : state) benchmark::DoNotOptimize(cascade.evaluate(c));
}
BENCHMARK(BM_SmithOneEvaluation)->Unit(benchmark::kMillisecond);

// The same case on a strip not seen before (its reduced frequency changes
// every time, as in a frequency iteration): nothing comes from the per-strip
// parts that the phases of a strip share.
void BM_SmithOneEvaluationNewStrip(benchmark::State& state) {
  const astromic::smith::SmithCascade cascade;
  astromic::AeroCase c = station_case(3, 5);
  int i = 0;
  for (auto _ : state) {
    c.reduced_frequency = 0.45 * (1.0 + 1e-6 * (++i));
    benchmark::DoNotOptimize(cascade.evaluate(c));
  }
}
BENCHMARK(BM_SmithOneEvaluationNewStrip)->Unit(benchmark::kMillisecond);

void BM_SmithIncompressibleEvaluation(benchmark::State& state) {
  const astromic::smith::SmithCascade cascade;
  astromic::AeroCase c;
  c.reduced_frequency = 0.5;
  c.gap_chord = 0.75;
  c.stagger_rad = 0.6;
  c.ibpa_rad = 1.0;
  for (auto _ : state) benchmark::DoNotOptimize(cascade.evaluate(c));
}
BENCHMARK(BM_SmithIncompressibleEvaluation)->Unit(benchmark::kMillisecond);

// The blade set as a flutter iteration sees it: every pass is at a new
// reduced frequency (k scaled by 1 + 1e-6 per pass), so that nothing comes
// from the per-strip parts of the previous pass. Cases [begin, end) of the
// 224, strip by strip.
void evaluate_blade_set(const astromic::smith::SmithCascade& cascade, double k_scale, int begin,
                        int end) {
  for (int index = begin; index < end; ++index) {
    astromic::AeroCase c = station_case(index / 28, index % 28);
    c.reduced_frequency *= k_scale;
    benchmark::DoNotOptimize(cascade.evaluate(c));
  }
}

void BM_SmithBladeSet8x28(benchmark::State& state) {
  const astromic::smith::SmithCascade cascade;
  int pass = 0;
  for (auto _ : state) evaluate_blade_set(cascade, 1.0 + 1e-6 * (++pass), 0, 224);
}
BENCHMARK(BM_SmithBladeSet8x28)->Unit(benchmark::kMillisecond)->Iterations(20);

// The same on both cores, split as the framework's aero matrix builder does
// (a fresh thread per half; wall time is the figure).
void BM_SmithBladeSet8x28TwoThreads(benchmark::State& state) {
  const astromic::smith::SmithCascade cascade;
  int pass = 0;
  for (auto _ : state) {
    const double k_scale = 1.0 + 1e-6 * (++pass);
    std::thread other([&] { evaluate_blade_set(cascade, k_scale, 112, 224); });
    evaluate_blade_set(cascade, k_scale, 0, 112);
    other.join();
  }
}
BENCHMARK(BM_SmithBladeSet8x28TwoThreads)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::AddCustomContext("smith_instruction_set",
                              astromic::smith::SmithCascade::instruction_set());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
