// Timing of the adamczyk_goldstein supersonic cascade model, the current
// version beside the previous one (1.2.0, frozen in
// plugins/adamczyk_goldstein/reference) in one run:
//  - a new strip: one converged evaluation at a reduced frequency not seen
//    before (everything per strip rebuilt), at the paper's tip station and
//    at the transonic rule's M 1.1 strip;
//  - a 28-phase sweep at a new reduced frequency, per case, at both strips
//    and over the paper's five supersonic design-point strips;
//  - the screening instance (first discretisation only) on the same sweeps.
// `bench_ag --compare N` instead evaluates N random cases with both versions
// and prints how far apart they are, relative to the error estimate.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "supersonic_cascade.hpp"
#include "supersonic_cascade_v1_2.hpp"

namespace {

using Current = astromic::supersonic::SupersonicCascade;
using Previous = astromic::supersonic_v1_2::SupersonicCascade;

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

void BM_NewStripTip_v1_2(benchmark::State& st) { new_strip<Previous>(st, kTip); }
void BM_NewStripTip_now(benchmark::State& st) { new_strip<Current>(st, kTip); }
void BM_NewStripMach11_v1_2(benchmark::State& st) { new_strip<Previous>(st, kMach11); }
void BM_NewStripMach11_now(benchmark::State& st) { new_strip<Current>(st, kMach11); }
void BM_Sweep28Tip_v1_2(benchmark::State& st) { sweep28<Previous>(st, &kTip, 1, false); }
void BM_Sweep28Tip_now(benchmark::State& st) { sweep28<Current>(st, &kTip, 1, false); }
void BM_Sweep28Mach11_v1_2(benchmark::State& st) { sweep28<Previous>(st, &kMach11, 1, false); }
void BM_Sweep28Mach11_now(benchmark::State& st) { sweep28<Current>(st, &kMach11, 1, false); }
void BM_Sweep28Design_v1_2(benchmark::State& st) { sweep28<Previous>(st, kDesign, 5, false); }
void BM_Sweep28Design_now(benchmark::State& st) { sweep28<Current>(st, kDesign, 5, false); }
void BM_Sweep28DesignScreening_v1_2(benchmark::State& st) {
  sweep28<Previous>(st, kDesign, 5, true);
}
void BM_Sweep28DesignScreening_now(benchmark::State& st) { sweep28<Current>(st, kDesign, 5, true); }

BENCHMARK(BM_NewStripTip_v1_2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewStripTip_now)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewStripMach11_v1_2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewStripMach11_now)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Tip_v1_2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Tip_now)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Mach11_v1_2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Mach11_now)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Design_v1_2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28Design_now)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28DesignScreening_v1_2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep28DesignScreening_now)->Unit(benchmark::kMillisecond);

double max_abs(const astromic::AeroCoefficients& a) {
  return std::max({std::abs(a.l_hh), std::abs(a.l_ha), std::abs(a.l_ah), std::abs(a.l_aa)});
}
double max_diff(const astromic::AeroCoefficients& a, const astromic::AeroCoefficients& b) {
  return std::max({std::abs(a.l_hh - b.l_hh), std::abs(a.l_ha - b.l_ha), std::abs(a.l_ah - b.l_ah),
                   std::abs(a.l_aa - b.l_aa)});
}

// Random cases over the plugin's working range (resonance margin >= 0.02,
// so that both versions must converge): the current version against 1.2.0,
// the difference relative to the larger error estimate. Prints a summary and
// the worst cases; exit 1 if any difference exceeds the estimate.
int compare(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * std::generate_canonical<double, 53>(rng);
  };
  const Current now;
  const Previous before;
  int done = 0, both_failed = 0, one_failed = 0, over = 0;
  double worst = 0.0, worst_rel = 0.0;
  std::string worst_case;
  while (done + both_failed + one_failed < count) {
    astromic::AeroCase c;
    c.mach = uniform(1.05, 2.5);
    const double axial = uniform(0.3, 0.95);
    if (axial >= c.mach) continue;
    c.stagger_rad = std::acos(axial / c.mach) * (uniform(0.0, 1.0) < 0.2 ? -1.0 : 1.0);
    c.reduced_frequency = std::exp(uniform(std::log(0.02), std::log(2.0)));
    c.gap_chord = uniform(0.4, 2.0);
    c.ibpa_rad = uniform(-M_PI, M_PI);
    c.pivot = uniform(-0.5, 0.5);
    if (Current::resonance_margin(c) < Current::kNearResonanceMargin) continue;
    astromic::AeroCoefficients a, b;
    bool fail_a = false, fail_b = false;
    try {
      a = now.evaluate(c);
    } catch (const std::exception&) {
      fail_a = true;
    }
    try {
      b = before.evaluate(c);
    } catch (const std::exception&) {
      fail_b = true;
    }
    if (fail_a || fail_b) {
      (fail_a && fail_b ? both_failed : one_failed)++;
      std::printf("failed: now %d, 1.2.0 %d at M %.4f k %.4f s/c %.3f stagger %.2f deg\n", fail_a,
                  fail_b, c.mach, c.reduced_frequency, c.gap_chord, c.stagger_rad * 180 / M_PI);
      continue;
    }
    ++done;
    const double estimate = std::max(a.error_estimate, b.error_estimate);
    const double ratio = max_diff(a, b) / estimate;
    if (ratio > 1.0) ++over;
    if (ratio > worst) {
      worst = ratio;
      worst_rel = max_diff(a, b) / std::max(1.0, max_abs(b));
      char text[200];
      std::snprintf(text, sizeof text, "M %.4f k %.4f s/c %.3f stagger %.2f deg sigma %.3f", c.mach,
                    c.reduced_frequency, c.gap_chord, c.stagger_rad * 180 / M_PI, c.ibpa_rad);
      worst_case = text;
    }
  }
  std::printf(
      "%d cases compared (%d failed in both, %d in one); largest |now - 1.2.0| / error "
      "estimate %.3g (%.3g of max(1, max |l|)) at %s; %d above 1\n",
      done, both_failed, one_failed, worst, worst_rel, worst_case.c_str(), over);
  return over == 0 && one_failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::strcmp(argv[1], "--compare") == 0)
    return compare(std::atoi(argv[2]), argc >= 4 ? static_cast<unsigned>(std::atoi(argv[3])) : 1u);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
