// Timing of the adamczyk_goldstein supersonic cascade model: one converged
// evaluation at the default tolerance, one solve at the base discretisation,
// and the earlier windowed image sum at fixed window lengths.
#include <benchmark/benchmark.h>

#include <cmath>

#include "supersonic_cascade.hpp"

namespace {

astromic::AeroCase paper_tip_case() {
  // Fan tip station of Kaza & Kielb (1988): M ~ 1.43, stagger ~ 68 deg, s/c ~ 0.84, k ~ 0.38.
  astromic::AeroCase c;
  c.mach = 1.43;
  c.reduced_frequency = 0.38;
  c.gap_chord = 0.84;
  c.stagger_rad = 68.0 * M_PI / 180.0;
  c.ibpa_rad = M_PI / 2.0;
  return c;
}

void BM_EvaluateConverged(benchmark::State& state) {
  const astromic::supersonic::SupersonicCascade model(
      astromic::supersonic::Options{std::pow(10.0, -static_cast<double>(state.range(0)))});
  const astromic::AeroCase c = paper_tip_case();
  for (auto _ : state) benchmark::DoNotOptimize(model.evaluate(c));
}
BENCHMARK(BM_EvaluateConverged)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

// A strip not seen before (its reduced frequency changes every iteration):
// the phase-free part is rebuilt each time, as in a frequency iteration.
void BM_EvaluateConvergedNewStrip(benchmark::State& state) {
  const astromic::supersonic::SupersonicCascade model;
  astromic::AeroCase c = paper_tip_case();
  int i = 0;
  for (auto _ : state) {
    c.reduced_frequency = 0.38 * (1.0 + 1e-6 * (++i));
    benchmark::DoNotOptimize(model.evaluate(c));
  }
}
BENCHMARK(BM_EvaluateConvergedNewStrip)->Unit(benchmark::kMillisecond);

// New strips of the transonic rule's M = 1.1 strip of the paper's blade
// (span 0.41: s/c 0.66, stagger 57.7 deg, k 0.42), converged and with the
// screening instance (first rung only) that ranks modes.
void new_strips_at_mach_1_1(benchmark::State& state, bool screening) {
  astromic::supersonic::Options options;
  options.screening = screening;
  const astromic::supersonic::SupersonicCascade model(options);
  astromic::AeroCase c;
  c.mach = 1.1;
  c.gap_chord = 0.66;
  c.stagger_rad = 57.73 * M_PI / 180.0;
  c.ibpa_rad = M_PI / 2.0;
  int i = 0;
  for (auto _ : state) {
    c.reduced_frequency = 0.42 * (1.0 + 1e-6 * (++i));
    benchmark::DoNotOptimize(model.evaluate(c));
  }
}
void BM_TransonicRuleStripNewStrip(benchmark::State& state) {
  new_strips_at_mach_1_1(state, false);
}
BENCHMARK(BM_TransonicRuleStripNewStrip)->Unit(benchmark::kMillisecond);
void BM_TransonicRuleStripNewStripScreening(benchmark::State& state) {
  new_strips_at_mach_1_1(state, true);
}
BENCHMARK(BM_TransonicRuleStripNewStripScreening)->Unit(benchmark::kMillisecond);

// The paper's five supersonic design-point strips x 28 phases (the first,
// M_eff 1.01, at M 1.1 by the transonic rule), as the framework asks for them.
void design_point_strips(benchmark::State& state, bool screening) {
  const double mach[5] = {1.1, 1.142, 1.269, 1.371, 1.434};
  const double stagger_deg[5] = {57.7, 61.0, 64.0, 66.5, 68.0};
  const double gap[5] = {0.6, 0.66, 0.72, 0.78, 0.84};
  const double k[5] = {0.46, 0.44, 0.42, 0.40, 0.38};
  astromic::supersonic::Options options;
  options.screening = screening;
  const astromic::supersonic::SupersonicCascade model(options);
  int sweep = 0;
  for (auto _ : state) {
    ++sweep;
    for (int s = 0; s < 5; ++s) {
      astromic::AeroCase c;
      c.mach = mach[s];
      c.stagger_rad = stagger_deg[s] * M_PI / 180.0;
      c.gap_chord = gap[s];
      c.reduced_frequency = k[s] * (1.0 + 1e-6 * sweep);  // a new strip each sweep
      for (int p = 0; p < 28; ++p) {
        c.ibpa_rad = 2.0 * M_PI * p / 28.0;
        benchmark::DoNotOptimize(model.evaluate(c));
      }
    }
  }
}
void BM_DesignPointSupersonicStrips(benchmark::State& state) { design_point_strips(state, false); }
BENCHMARK(BM_DesignPointSupersonicStrips)->Unit(benchmark::kMillisecond);
// The same with the screening instance, as the solve at omega0 that ranks
// the modes asks for them.
void BM_DesignPointSupersonicStripsScreening(benchmark::State& state) {
  design_point_strips(state, true);
}
BENCHMARK(BM_DesignPointSupersonicStripsScreening)->Unit(benchmark::kMillisecond);

// One solve at the base discretisation (contour far-image sum), no error estimate.
void BM_EvaluateBaseResolution(benchmark::State& state) {
  astromic::supersonic::Resolution r;
  r.nodes_per_panel = 6;
  r.max_panel_length = 0.7;
  r.contour_nodes = 8;
  const astromic::AeroCase c = paper_tip_case();
  for (auto _ : state)
    benchmark::DoNotOptimize(astromic::supersonic::SupersonicCascade::evaluate_at(c, r));
}
BENCHMARK(BM_EvaluateBaseResolution)->Unit(benchmark::kMicrosecond);

// The earlier method (all images in physical space, windowed), for
// comparison (repeated case: its phase-free part is cached too).
void BM_EvaluateFixedWindow(benchmark::State& state) {
  astromic::supersonic::Resolution r;
  r.image_sum = astromic::supersonic::ImageSum::windowed;
  r.images = static_cast<int>(state.range(0));
  const astromic::AeroCase c = paper_tip_case();
  for (auto _ : state)
    benchmark::DoNotOptimize(astromic::supersonic::SupersonicCascade::evaluate_at(c, r));
}
BENCHMARK(BM_EvaluateFixedWindow)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

void BM_IsolatedPlate(benchmark::State& state) {
  const astromic::AeroCase c = paper_tip_case();
  for (auto _ : state)
    benchmark::DoNotOptimize(astromic::supersonic::SupersonicCascade::isolated_plate(c));
}
BENCHMARK(BM_IsolatedPlate)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
