// Internal parts of the stability map shared by its source files
// (stability_map.cpp: samples, refinement, intervals;
// stability_map_breakpoints.cpp: the closed-form breakpoints and the
// single-mode solve that places a resonance). Not part of any interface.
#pragma once

#include <functional>
#include <map>
#include <vector>

#include "analyses/stability_map.hpp"

namespace astromic::analyses::map_detail {

OperatingPoint point_at(const model::Study& study, const LineSpec& spec, double x);

/// Absolute width below which a bracket at x is final.
double tolerance_at(const LineSpec& spec, double x);

/// The frequencies (rad/s) of the in-vacuo modes of interest (families and
/// frequency window, a little widened) of each distinct blade at op.
std::vector<double> frequencies_of_interest(const model::Study& study, const OperatingPoint& op,
                                            const CascadeModesSettings& settings);

/// Where a strip's chordwise Mach number reaches 1 or a rule limit.
std::vector<Breakpoint> transonic_breakpoints(const model::Study& study, const LineSpec& spec,
                                              const BladeMatrices& blade);

/// Where an acoustic resonance meets a phase at the frequency of a mode of
/// interest (in-vacuo frequencies times frequency_ratio), within
/// [window_lo, window_hi]; only_phase >= 0 and only_frequency > 0 restrict
/// it to one phase at one frequency.
std::vector<Breakpoint> resonance_breakpoints(const model::Study& study, const LineSpec& spec,
                                              const CascadeModesSettings& settings,
                                              double frequency_ratio, double window_lo,
                                              double window_hi, int only_phase,
                                              double only_frequency);

/// The frequency (rad/s) at x of the least stable mode of interest of phase
/// r alone, iterated without the fixed-point scan; 0 when none converges.
double phase_mode_frequency(const model::Study& study, const LineSpec& spec, double x, int r,
                            const CascadeModesSettings& settings);

/// One sample: cascade_modes at x (on `phases` only when not empty; the
/// whole cascade when no mode of interest lies on them), reduced to the
/// least stable mode, the tracked modes, the strips' models and whether an
/// unconverged mode makes the sign uncertain (its last iterate within 1e-3
/// of the least stable converged one).
MapSample solve_sample(const model::Study& study, const LineSpec& spec, double x,
                       const CascadeModesSettings& settings, const std::vector<int>& phases);

/// The sample at x: from `samples` when solved before, else solved by
/// `evaluate` and kept, counting `evaluations`; a ConvergenceError once
/// spec.max_evaluations solves are spent.
const MapSample& sample_once(std::map<double, MapSample>& samples, int& evaluations,
                             const LineSpec& spec, double x,
                             const std::function<MapSample(double)>& evaluate);

}  // namespace astromic::analyses::map_detail
