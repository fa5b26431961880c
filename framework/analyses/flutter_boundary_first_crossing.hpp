// The first-crossing search of the flutter boundary ([flutter_boundary]
// method = "first_crossing"): along one sweep line, the first sign change of
// the least stable mu_bar that a regular scan of scan_points brackets,
// refined with TOMS 748. It is the search the boundary used before the
// stability map, kept to measure what the map costs beside it; unlike the
// map its answer depends on the scan (docs/theory/flutter-boundary.md,
// "Search method").
#pragma once

#include <functional>
#include <vector>

#include "analyses/stability_map.hpp"

namespace astromic::analyses {

/// The first crossing along any mu_bar(x), as a LineMap so that the
/// boundary's outputs and its distribution over work units take it as they
/// take a map: `samples` are the solves it made (ascending x), `breakpoints`
/// the jumps it probed, and, when it brackets a sign change, one interval
/// of kind "first_crossing" that starts (and ends) at the reported point
/// (both `first` and `sustained` point at it). Nothing is known beyond the
/// crossing: the interval's width is 0. `jumps` are the x where mu_bar may
/// jump (a strip reaching chordwise Mach 1): a bracket holding one is probed
/// with a tight pair around it before the root finder runs.
LineMap first_crossing_samples(const LineSpec& spec, const std::vector<Breakpoint>& jumps,
                               const std::function<MapSample(double)>& evaluate);

/// The first crossing of one line of the cascade: the samples are
/// cascade_modes at `settings`, as the map's.
LineMap first_crossing_line(const model::Study& study, const LineSpec& spec,
                            const CascadeModesSettings& settings);

}  // namespace astromic::analyses
