// Benchmarks of the smith_subsonic aerodynamics: one evaluation (four
// coefficients at the default tolerance 1e-6) and the blade set of the
// Kaza & Kielb rotor (8 stations x 28 interblade phase angles, subsonic
// station parameters in the range of seed-notes.md).
#include <benchmark/benchmark.h>

#include <cmath>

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

void BM_SmithBladeSet8x28(benchmark::State& state) {
  const astromic::smith::SmithCascade cascade;
  for (auto _ : state) {
    for (int station = 0; station < 8; ++station) {
      for (int phase = 0; phase < 28; ++phase) {
        benchmark::DoNotOptimize(cascade.evaluate(station_case(station, phase)));
      }
    }
  }
}
BENCHMARK(BM_SmithBladeSet8x28)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
