// Prints the converged coefficients of the adamczyk_goldstein core on a
// fixed set of random cases, one line per case, so that two builds of the
// core (for instance the current main and a working tree) can be compared
// by compare_versions.sh. Uses only the public interface of
// supersonic_cascade.hpp, which every version since 1.2.0 shares.
//
// Cases (seeded, the same in every build): M 1.05-2.5, axial Mach 0.3-0.95,
// k 0.02-2, s/c 0.4-2, pivot -0.5-0.5, interblade phase anywhere at least
// 0.02 rad from an acoustic resonance. Half of them come as strips: several
// phases at one (M, k, s/c, stagger), as the framework asks for them.
//
// Output: "i mach k gap stagger ibpa pivot | re/im of l_hh l_ha l_ah l_aa |
// error_estimate status" in %.17g, or "i ... | error TEXT"; the last line is
// "seconds T" (CPU time of all evaluations).
#include <astromic/errors.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <exception>
#include <string>

#include "../common/seeded_stream.hpp"
#include "random_cases.hpp"
#include "supersonic_cascade.hpp"

namespace {

using Stream = astromic::testing::SeededStream;

using astromic::testing::cpu_seconds;

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::stoi(argv[1]) : 300;
  const std::uint64_t seed = argc > 2 ? std::stoull(argv[2]) : 7;
  using astromic::supersonic::SupersonicCascade;
  const SupersonicCascade model;
  Stream rng{seed};
  double seconds = 0.0;
  astromic::AeroCase c;
  int phases_left = 0;
  for (int i = 0; i < count; ++i) {
    if (phases_left == 0) {
      astromic::testing::draw_supersonic_strip(rng, c);
      // One case alone (a new strip) or a strip of 2-6 phases.
      phases_left = rng.uniform(0.0, 1.0) < 0.5 ? 1 : 2 + static_cast<int>(rng.uniform(0.0, 5.0));
    }
    --phases_left;
    astromic::testing::draw_phase_off_resonance(rng, c);
    std::printf("%d %.17g %.17g %.17g %.17g %.17g %.17g |", i, c.mach, c.reduced_frequency,
                c.gap_chord, c.stagger_rad, c.ibpa_rad, c.pivot);
    const double start = cpu_seconds();
    try {
      const astromic::AeroCoefficients r = model.evaluate(c);
      seconds += cpu_seconds() - start;
      for (const auto& l : {r.l_hh, r.l_ha, r.l_ah, r.l_aa})
        std::printf(" %.17g %.17g", l.real(), l.imag());
      std::printf(" | %.17g %d\n", r.error_estimate, static_cast<int>(r.status));
    } catch (const std::exception& e) {
      seconds += cpu_seconds() - start;
      std::printf(" error %s\n", e.what());
    }
  }
  std::printf("seconds %.6f\n", seconds);
  return 0;
}
