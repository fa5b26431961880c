// The seeded random supersonic cascades shared by the drivers that compare
// adamczyk_goldstein with itself (compare_versions.cpp: two versions;
// estimate_check.cpp: the error estimate against a finer discretisation),
// so that both draw the same distribution from the same stream.
#pragma once

#include <astromic/aero_model.hpp>
#include <cmath>

#include "../common/seeded_stream.hpp"
#include "supersonic_cascade.hpp"

namespace astromic::testing {

/// A strip: M 1.05-2.5 with axial Mach 0.3-0.95 (subsonic leading edge
/// locus), k 0.02-2, s/c 0.4-2, pivot -0.5 to 0.5 semichords.
inline void draw_supersonic_strip(SeededStream& rng, AeroCase& c) {
  c.mach = rng.uniform(1.05, 2.5);
  const double axial = rng.uniform(0.3, 0.95);
  c.stagger_rad = std::acos(axial / c.mach);
  c.reduced_frequency = rng.uniform(0.02, 2.0);
  c.gap_chord = rng.uniform(0.4, 2.0);
  c.pivot = rng.uniform(-0.5, 0.5);
}

/// A phase at least 0.02 rad from every acoustic resonance of the strip.
inline void draw_phase_off_resonance(SeededStream& rng, AeroCase& c) {
  do {
    c.ibpa_rad = rng.uniform(-M_PI, M_PI);
  } while (supersonic::SupersonicCascade::resonance_margin(c) < 0.02);
}

}  // namespace astromic::testing
