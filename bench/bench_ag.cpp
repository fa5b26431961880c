// Timing of the adamczyk_goldstein supersonic cascade model:
//  - a new strip: one converged evaluation at a reduced frequency not seen
//    before (everything per strip rebuilt), at the paper's tip station and
//    at the transonic rule's M 1.1 strip;
//  - a 28-phase sweep at a new reduced frequency, per case, at both strips
//    and over the paper's five supersonic design-point strips;
//  - the screening instance (first discretisation only) on the same sweeps.
// Targets (issue 23): a new strip at most 0.2 ms at the tip station and 1 ms
// at the M 1.1 strip, at most 100 us per case in 28-phase sweeps (the
// us_per_case counter). Current figures: docs/theory/adamczyk-goldstein.md
// section 6; earlier versions: CHANGELOG.md.
#include <benchmark/benchmark.h>

#include <cmath>

#include "supersonic_cascade.hpp"

namespace {

using Current = astromic::supersonic::SupersonicCascade;

struct Strip {
  double mach, gap_chord, stagger_deg, k;
};
// Fan tip station of Kaza & Kielb (1988).
constexpr Strip kTip{1.43, 0.84, 68.0, 0.38};
// The transonic rule's M 1.1 strip of the paper's blade (span 0.41).
constexpr Strip kMach11{1.1, 0.66, 57.73, 0.42};
// The paper's five supersonic design-point strips (the first, M_eff 1.01, at
// M 1.1 by the transonic rule).
constexpr Strip kDesign[5] = {{1.1, 0.6, 57.7, 0.46},
                              {1.142, 0.66, 61.0, 0.44},
                              {1.269, 0.72, 64.0, 0.42},
                              {1.371, 0.78, 66.5, 0.40},
                              {1.434, 0.84, 68.0, 0.38}};

astromic::AeroCase make_case(const Strip& s, double k, double sigma) {
  astromic::AeroCase c;
  c.mach = s.mach;
  c.gap_chord = s.gap_chord;
  c.stagger_rad = s.stagger_deg * M_PI / 180.0;
  c.reduced_frequency = k;
  c.ibpa_rad = sigma;
  return c;
}

template <class Model>
Model make_model(bool screening) {
  typename std::remove_cvref_t<decltype(std::declval<Model>().options())> options;
  options.screening = screening;
  return Model(options);
}

// A new strip: each iteration a reduced frequency not seen before, one phase.
template <class Model>
void new_strip(benchmark::State& state, const Strip& s) {
  const Model model = make_model<Model>(false);
  int i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(model.evaluate(make_case(s, s.k * (1.0 + 1e-6 * (++i)), M_PI / 2)));
}
// A 28-phase sweep at a new reduced frequency per iteration; reported per case.
template <class Model>
void sweep28(benchmark::State& state, const Strip* strips, int count, bool screening) {
  const Model model = make_model<Model>(screening);
  int i = 0;
  for (auto _ : state) {
    ++i;
    for (int s = 0; s < count; ++s)
      for (int p = 0; p < 28; ++p)
        benchmark::DoNotOptimize(model.evaluate(
            make_case(strips[s], strips[s].k * (1.0 + 1e-6 * i), 2.0 * M_PI * p / 28.0)));
  }
  state.SetItemsProcessed(state.iterations() * count * 28);
  state.counters["us_per_case"] = benchmark::Counter(
      static_cast<double>(state.iterations() * count * 28),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::OneK::kIs1000);
}

void BM_NewStripTip(benchmark::State& st) { new_strip<Current>(st, kTip); }
void BM_NewStripMach11(benchmark::State& st) { new_strip<Current>(st, kMach11); }
void BM_Sweep28Tip(benchmark::State& st) { sweep28<Current>(st, &kTip, 1, false); }
void BM_Sweep28Mach11(benchmark::State& st) { sweep28<Current>(st, &kMach11, 1, false); }
void BM_Sweep28Design(benchmark::State& st) { sweep28<Current>(st, kDesign, 5, false); }
void BM_Sweep28DesignScreening(benchmark::State& st) { sweep28<Current>(st, kDesign, 5, true); }

BENCHMARK(BM_NewStripTip)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewStripMach11)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Tip)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Mach11)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Design)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28DesignScreening)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
