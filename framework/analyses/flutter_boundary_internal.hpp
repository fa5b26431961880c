// Parts of the flutter_boundary analysis shared by its source files
// (flutter_boundary.cpp: the analysis and its outputs; flutter_boundary_vg.cpp:
// the V-g / V-f plots). Not part of any interface.
#pragma once

#include <cstddef>

#include "analyses/analysis.hpp"
#include "analyses/stability_map.hpp"

namespace astromic::analyses {

/// vg_line<index + 1>.png/.svg and its data: mu_bar, damping ratio and
/// frequency of the least stable modes along the line, the unstable
/// intervals shaded, the breakpoints marked.
void plot_vg_line(AnalysisRun& run, const LineMap& line, std::size_t index, bool over_speed);

}  // namespace astromic::analyses
