// The paper's steps 3-5: the aero matrix depends on the eigenvalue through
// the reduced frequency, so for each mode of interest the frequency at
// which the aerodynamics are evaluated is iterated until it equals the
// mode's own frequency. The mode is followed across iterations by
// eigenvector correlation (MAC), not by its position in a sorted list.
//
// Near an acoustic resonance the aerodynamics change fast with the
// frequency and the fixed-point equation omega_mode(omega_a) = omega_a can
// have several roots. There the residual is scanned over a frequency window,
// every root is refined (TOMS 748), and the one reached by continuation from
// the mode's structural frequency is reported (docs/theory/assembly.md).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "model/study.hpp"

namespace astromic::model {

struct IterationSettings {
  double tolerance = 1e-6;  ///< relative change of the frequency
  int max_iterations = 30;
  Accuracy accuracy = Accuracy::exact;  ///< of the aerodynamics the iteration evaluates
  /// The fixed-point scan runs when the plain iteration does not converge,
  /// or when an acoustic resonance of some strip comes within
  /// resonance_reach_rad of the mode's phase(s) for aero frequencies in the
  /// scan window: [min, max] of the structural and the iterated frequency,
  /// widened by scan_widening (relative) on both sides; scan_window_failed
  /// (relative, about the structural frequency) when the iteration failed.
  bool scan_fixed_points = true;
  double resonance_reach_rad = 0.05;
  double scan_widening = 0.005;
  double scan_window_failed = 0.1;
  /// Called after each mode of an iterate_frequencies call (done, of
  /// total), from the worker thread that finished it: progress reports.
  std::function<void(std::size_t done, std::size_t total)> mode_done;
};

struct IteratedMode {
  CascadeEigenpair pair;
  double omega_aero_rad_s = 0.0;  ///< frequency the aerodynamics were evaluated at
  int iterations = 0;             ///< eigen-solves, the scan's included
  bool converged = false;
  double correlation = 1.0;  ///< MAC between the last two iterates
  /// Rayleigh quotient of the structure alone (no aerodynamics) with the
  /// mode's shape: where the continuation that picks the fixed point starts.
  double structural_frequency_rad_s = 0.0;
  /// Fixed points found in [scan_lo, scan_hi]; 1 when no scan was needed
  /// (plain iteration converged, no resonance within reach), 0 when the scan
  /// found none.
  int fixed_points = 1;
  bool scanned = false;
  double scan_lo_rad_s = 0.0, scan_hi_rad_s = 0.0;
  std::vector<double> fixed_point_frequencies_rad_s;  ///< scanned only, ascending
  std::string note;  ///< why the mode did not converge, or which fixed point was taken
};

/// A mode's frequency omega = nu_bar omega0 (nu_bar = Re sqrt(gamma) >= 0).
double mode_frequency_rad_s(const CascadeEigenpair& pair, double omega0_rad_s);

/// All eigenpairs at one aero frequency (phases: see AeroMatrixBuilder::build).
std::vector<CascadeEigenpair> solve_cascade(const Study& study, const AssembledCascade& cascade,
                                            const OperatingPoint& op, double omega0_rad_s,
                                            double omega_aero_rad_s, CascadeProblem* problem_out,
                                            const std::vector<int>* phases = nullptr,
                                            std::vector<StripAeroReport>* report = nullptr,
                                            Accuracy accuracy = Accuracy::exact,
                                            const std::vector<double>* strip_omega_rad_s = nullptr);

/// Travelling-wave phases a mode of `pair` lives on: its dominant phase
/// (tuned), that phase and its partner r + N/2 (alternate, N even);
/// nullopt means all phases (general mistuning, or alternate with N odd).
std::optional<std::vector<int>> phases_needed(const CascadeEigenpair& pair,
                                              MistuningSymmetry symmetry, int blades,
                                              Eigen::Index dofs);

/// Iterates each of `start` (eigenpairs of a solve at omega0) to its own
/// frequency. Independent modes run on study.threads threads; the result
/// does not depend on the thread count. With `live_strips` (one mask per
/// start mode, one entry per strip; an empty mask means all strips), only
/// the marked strips' aerodynamics follow the iterated frequency and the
/// others stay at omega0: a cheap probe of what the strips near an acoustic
/// resonance do to a mode (no fixed-point scan).
std::vector<IteratedMode> iterate_frequencies(
    const Study& study, const AssembledCascade& cascade, const OperatingPoint& op,
    double omega0_rad_s, const std::vector<CascadeEigenpair>& start,
    const IterationSettings& settings, const std::vector<std::vector<char>>* live_strips = nullptr);

/// The residual omega_mode(omega_a) - omega_a of one mode along aero
/// frequencies (the mode followed by MAC from `start`), for tests and
/// diagnostics.
std::vector<double> fixed_point_residuals(const Study& study, const AssembledCascade& cascade,
                                          const OperatingPoint& op, double omega0_rad_s,
                                          const CascadeEigenpair& start,
                                          const std::vector<double>& omega_aero_rad_s,
                                          Accuracy accuracy = Accuracy::exact);

}  // namespace astromic::model
