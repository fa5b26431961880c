// The eigen-analysis of a cascade at one operating point, shared by the
// stability, flutter-boundary and comparison analyses: assemble, solve at
// omega0, pick the modes of interest, iterate each to its own frequency.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analyses/modal.hpp"
#include "model/frequency_iteration.hpp"
#include "model/study.hpp"
#include "results/json.hpp"
#include "results/results_writer.hpp"

namespace astromic::analyses {

struct ModeSelection {
  std::vector<std::string> families = {"flap", "edge", "torsion"};
  double min_frequency_ratio = 0.0;  ///< nu_bar window, in units of omega0
  double max_frequency_ratio = 1e9;
};

struct CascadeModesSettings {
  std::optional<double> reference_frequency_rad_s;  ///< default: first torsion in vacuo
  bool frequency_iteration = true;
  model::IterationSettings iteration;
  ModeSelection selection;
  /// > 0: the least stable modes at omega0 are iterated this many at a
  /// time, while a remaining one could still become the least stable (see
  /// cascade_modes.cpp); only those are reported. The boundary search needs
  /// only the critical one.
  int least_stable_only = 0;
  /// false: a mode whose frequency iteration does not converge stops the run
  /// (ConvergenceError); true: it is kept, flagged converged = false, and left
  /// out of every derived number (least stable mode, comparisons).
  bool report_unconverged = false;
  /// Non-empty: only the modes living on these travelling-wave phases are
  /// solved and iterated (tuned: the phases themselves; alternate: their
  /// blocks r, r + N/2). Ignored under general mistuning, where every mode
  /// spans all phases. What a phase-selective stability-map sample solves
  /// (docs/theory/flutter-boundary.md).
  std::vector<int> phases;
};

struct CascadeMode {
  EigenSummary summary;
  int iterations = 0;
  bool converged = true;
  double omega_aero_rad_s = 0.0;
  /// Fixed points of the frequency iteration found (model::IteratedMode).
  int fixed_points = 1;
  bool fixed_point_scan = false;
  std::vector<double> fixed_point_frequencies_rad_s;
  double structural_frequency_rad_s = 0.0;
  std::string iteration_note;
  /// The eigenpair itself (right eigenvector), at omega_aero_rad_s: what the
  /// eigenvalue sensitivities (analyses/sensitivities.hpp) start from.
  CascadeEigenpair pair;
};

struct CascadeModesResult {
  double omega0_rad_s = 0.0;
  std::vector<CascadeMode> modes;  ///< sorted by ibpa index, then frequency
  std::vector<model::StripAeroReport> strips;
  model::AssembledCascade cascade;
  CascadeProblem problem;  ///< at omega0 (mass, blade count: for summaries)
  /// Index of the least stable converged mode (largest mu_bar), -1 when none.
  int least_stable = -1;
  /// One line per mode that did not converge (report_unconverged only).
  std::string unconverged;
  /// Per phase index r (size N): an upper bound of mu_bar over the modes of
  /// interest living on r (alternate: on the block r, r + N/2, the same
  /// value at both). The exact mu_bar of an iterated mode; for a mode that
  /// least_stable_only left out, the bound that ruled it out; +inf for a
  /// mode that did not converge; -inf where no mode of interest was solved.
  std::vector<double> phase_bound;
};

/// Reads the settings from an analysis section (keys: reference_frequency_rad_s,
/// frequency_iteration, iteration_tolerance, max_iterations, families,
/// frequency_window).
CascadeModesSettings read_mode_settings(const ParameterSet& p);
/// The parameter specs for those keys, to append to an analysis' table.
std::vector<ParameterSpec> mode_settings_parameters();
/// Their checks beyond the table (families, frequency_window), for an
/// analysis' AnalysisCheck.
void check_mode_settings(model::SectionCheck& check);

/// Throws ConvergenceError when a mode of interest does not converge (unless
/// settings.report_unconverged), and a ConfigError (at the analysis'
/// frequency_window) when no mode of the families lies in the window.
CascadeModesResult cascade_modes(const model::Study& study, const OperatingPoint& op,
                                 const CascadeModesSettings& settings);

/// First torsion (else lowest) in-vacuo frequency of the tuned blade.
double first_torsion_frequency(const model::Study& study, const OperatingPoint& op);

/// One line per mode that did not converge ("mode 3 at 12.5 Hz, IBPA 45 deg:
/// 30 iterations"), each prefixed with `prefix`.
std::vector<std::string> unconverged_modes(const CascadeModesResult& r,
                                           const std::string& prefix = "");

/// eigenvalues list entries and CSV rows.
results::Json eigenvalues_json(const CascadeModesResult& r);
results::CsvTable eigenvalues_csv(const CascadeModesResult& r);
results::Json strips_json(const std::vector<model::StripAeroReport>& strips);

}  // namespace astromic::analyses
