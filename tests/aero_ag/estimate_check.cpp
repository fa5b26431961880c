// Checks the ladder's error estimate at its second rung against a much finer
// discretisation on seeded random cases (the distribution of
// compare_versions.cpp, one phase per case, all at least
// kNearResonanceMargin from resonance, so at the default tolerance the first
// two rungs share the 9-node contour): the estimate is the blade difference
// (6 against 7 nodes per panel, same contour) plus kContourAllowance. Also
// printed: the contour's own error at 9 nodes (against 24, the second
// rung's blade mesh), which the allowance must exceed, and the contour
// difference of 8 against 9 nodes (the earlier ladder's). Not part of
// ctest (a minute of CPU for 60 cases). Build it from the tree's root with
// the plugin's flags (-O2 -fcx-limited-range -ffp-contract=off) from this
// file, plugins/adamczyk_goldstein/*.cpp but ag_plugin.cpp and
// ag_export.cpp, plugins/numerics/*.cpp and sdk/src/errors.cpp, with
// -Iplugins/adamczyk_goldstein -Iplugins/numerics/include -Isdk/include and
// Eigen's include directory, then run
//   /tmp/estimate_check [COUNT] [SEED]
//
// Output: one line per case (values relative to max(1, max |l|)), then the
// smallest and largest ratio of the estimate to the true error and the
// largest contour error; exit 1 if the estimate is below the true error on
// any case or a contour error exceeds the allowance.
#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "../common/seeded_stream.hpp"
#include "random_cases.hpp"
#include "supersonic_cascade.hpp"

namespace {

using astromic::AeroCase;
using astromic::AeroCoefficients;
using astromic::supersonic::Resolution;
using astromic::supersonic::SupersonicCascade;

using Stream = astromic::testing::SeededStream;

double max_diff(const AeroCoefficients& x, const AeroCoefficients& y) {
  return std::max({std::abs(x.l_hh - y.l_hh), std::abs(x.l_ha - y.l_ha), std::abs(x.l_ah - y.l_ah),
                   std::abs(x.l_aa - y.l_aa)});
}
double max_abs(const AeroCoefficients& x) {
  return std::max({std::abs(x.l_hh), std::abs(x.l_ha), std::abs(x.l_ah), std::abs(x.l_aa)});
}
Resolution rung(int nodes, double panel, int contour) {
  Resolution r;
  r.nodes_per_panel = nodes;
  r.max_panel_length = panel;
  r.contour_nodes = contour;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::stoi(argv[1]) : 60;
  Stream rng{argc > 2 ? std::stoull(argv[2]) : 11};
  double low = 1e300, high = 0.0, worst_contour = 0.0;
  AeroCase c;
  for (int i = 0; i < count; ++i) {
    astromic::testing::draw_supersonic_strip(rng, c);
    astromic::testing::draw_phase_off_resonance(rng, c);
    try {
      const auto coarse = SupersonicCascade::evaluate_at(c, rung(6, 0.7, 9));
      const auto second = SupersonicCascade::evaluate_at(c, rung(7, 0.7, 9));
      const auto contour_8 = SupersonicCascade::evaluate_at(c, rung(7, 0.7, 8));
      const auto contour_24 = SupersonicCascade::evaluate_at(c, rung(7, 0.7, 24));
      const auto fine = SupersonicCascade::evaluate_at(c, rung(16, 0.18, 24));
      const double scale = std::max(1.0, max_abs(fine));
      const double truth = max_diff(second, fine) / scale;
      // As the ladder forms it (relative to max(1, max |l|) of the second rung).
      const double blade = max_diff(second, coarse) / std::max(1.0, max_abs(second));
      const double estimate = blade + SupersonicCascade::kContourAllowance;
      const double contour_error = max_diff(second, contour_24) / scale;
      worst_contour = std::max(worst_contour, contour_error);
      std::printf(
          "%3d M %.3f k %.3f s/c %.2f axial %.2f margin %.3f | true %.2e estimate %.2e | "
          "blade part %.2e contour error %.2e contour 8 vs 9 %.2e\n",
          i, c.mach, c.reduced_frequency, c.gap_chord, c.mach * std::cos(c.stagger_rad),
          SupersonicCascade::resonance_margin(c), truth, estimate, blade, contour_error,
          max_diff(second, contour_8) / scale);
      if (truth > 0.0) {
        low = std::min(low, estimate / truth);
        high = std::max(high, estimate / truth);
      }
    } catch (const std::exception& e) {
      std::printf("%3d error %s\n", i, e.what());
    }
  }
  std::printf(
      "estimate / true error: %.3g to %.3g; largest contour error at 9 nodes %.3g "
      "(allowance %.3g)\n",
      low, high, worst_contour, SupersonicCascade::kContourAllowance);
  return low < 1.0 || worst_contour > SupersonicCascade::kContourAllowance ? 1 : 0;
}
