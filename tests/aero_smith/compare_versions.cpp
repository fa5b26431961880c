// Prints the coefficients of the smith_subsonic core on a fixed set of
// random cases, one line per case, bit for bit (%a), so that two builds of
// the core (for instance 1.2.0 and a working tree) can be compared by
// compare_versions.sh. Uses only SmithCascade::evaluate and
// resonance_margin_rad, which every version since 1.2.0 has.
//
// Cases (seeded, the same in every build): M 0-0.95 with the upstream
// wavenumber k M / (1 - M) at most 20, k 0.02-2, s/c 0.5-2, stagger 0-70
// deg with the neighbour's image at least 0.1 semichords from the chord,
// pivot -0.5-0.5, interblade phase at least 0.01 rad from an acoustic
// resonance. Most come as strips (several phases at one M, k, s/c,
// stagger, as the framework asks for them), and every fifth strip repeats
// an earlier strip's M and k, so that the per-thread parts kept for a
// strip are made, reused and replaced.
//
// Output: "i mach k gap stagger ibpa pivot | l_hh l_ha l_ah l_aa (re, im)
// error_estimate status" in %a, or "i ... | error TEXT"; the last line is
// "seconds T" (CPU time of all evaluations).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "common/seeded_stream.hpp"
#include "smith_cascade.hpp"

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::stoi(argv[1]) : 400;
  const std::uint64_t seed = argc > 2 ? std::stoull(argv[2]) : 7;
  using astromic::smith::SmithCascade;
  const SmithCascade model;
  astromic::testing::SeededStream rng{seed};
  using astromic::testing::cpu_seconds;
  double seconds = 0.0;
  astromic::AeroCase c;
  std::vector<astromic::AeroCase> strips;
  int phases_left = 0;
  for (int i = 0; i < count; ++i) {
    if (phases_left == 0) {
      if (strips.size() >= 2 && rng.uniform(0.0, 1.0) < 0.2) {
        const astromic::AeroCase& earlier =
            strips[static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(strips.size())))];
        c.mach = earlier.mach;
        c.reduced_frequency = earlier.reduced_frequency;
      } else {
        do {
          c.mach = rng.uniform(0.0, 0.95);
          c.reduced_frequency = rng.uniform(0.02, 2.0);
        } while (c.reduced_frequency * c.mach / (1.0 - c.mach) > 20.0);
      }
      do {
        c.gap_chord = rng.uniform(0.5, 2.0);
        c.stagger_rad = rng.uniform(0.0, 70.0) * M_PI / 180.0;
      } while (std::sqrt(1.0 - c.mach * c.mach) * 2.0 * c.gap_chord * std::cos(c.stagger_rad) <
               0.1);
      c.pivot = rng.uniform(-0.5, 0.5);
      strips.push_back(c);
      phases_left = rng.uniform(0.0, 1.0) < 0.3 ? 1 : 2 + static_cast<int>(rng.uniform(0.0, 6.0));
    }
    --phases_left;
    do {
      c.ibpa_rad = rng.uniform(-M_PI, M_PI);
    } while (SmithCascade::resonance_margin_rad(c) < 0.01);
    std::printf("%d %a %a %a %a %a %a |", i, c.mach, c.reduced_frequency, c.gap_chord,
                c.stagger_rad, c.ibpa_rad, c.pivot);
    const double start = cpu_seconds();
    try {
      const astromic::AeroCoefficients r = model.evaluate(c);
      seconds += cpu_seconds() - start;
      for (const auto& l : {r.l_hh, r.l_ha, r.l_ah, r.l_aa})
        std::printf(" %a %a", l.real(), l.imag());
      std::printf(" %a %d\n", r.error_estimate, static_cast<int>(r.status));
    } catch (const std::exception& e) {
      seconds += cpu_seconds() - start;
      std::printf(" error %s\n", e.what());
    }
  }
  std::printf("seconds %.3f\n", seconds);
  return 0;
}
