// The per-blade factors a mistuning pattern applied, as a table: what a
// user needs to rebuild or audit a mistuned (e.g. randomly drawn) rotor.
#pragma once

#include "analyses/analysis.hpp"

namespace astromic::analyses {

/// Writes `mistuning.csv` (blade from 1, s from 0 as in
/// docs/theory/mistuning.md, kind = property_scale | frequency_scale |
/// damping_ratio, name, value) for the study's mistuning pattern, whatever
/// the plugin, and returns the same for results.json: plugin, file and
/// "blades" keyed by blade number (from 1), each {kind: {name: value}}.
results::Json write_mistuning_table(AnalysisRun& run);

}  // namespace astromic::analyses
