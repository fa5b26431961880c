// Mode shapes as a designer reads them: the spanwise flap, edge and torsion
// deflection of each mode (from the structural plugin's basis, SDK 0.5
// StructuralModel::shape_basis), and for cascade modes each blade's
// amplitude and phase (the travelling wave of a tuned mode, localisation of a
// mistuned one). Conventions: docs/theory/beam.md, "Mode shapes".
#pragma once

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/modal.hpp"

namespace astromic::analyses {

/// Spanwise shapes of a set of modes at common stations.
struct SpanwiseShapes {
  std::vector<double> span_fractions;
  std::vector<double> semichord_m;
  /// [mode](station): flap = normal to the chord, edge = along the chord (m),
  /// torsion = pitch, leading edge up (rad), for a peak displacement of 1 m.
  std::vector<Eigen::VectorXcd> flap_m, edge_m, torsion_rad;
};

/// Evaluates q (columns: modes, in the plugin's generalized coordinates) on
/// the basis and scales each mode so that the largest of |flap|, |edge| and
/// |b torsion| along the span is 1 m, real and positive there. Empty result
/// when the basis is empty.
SpanwiseShapes spanwise_shapes(const ModeShapeBasis& basis, const Eigen::MatrixXcd& q);

/// Stations written by the analyses: `count` equally spaced, root to tip.
std::vector<double> mode_shape_stations(int count = 21);

/// Writes `<stem>.csv` and the plot `<stem>.png/.svg`; returns the
/// results.json entry (file, normalisation) or, for a plugin without a
/// basis, a note saying the shapes were skipped (also on the progress line).
results::Json write_spanwise_mode_shapes(AnalysisRun& run, const Eigen::MatrixXcd& q,
                                         const std::vector<std::string>& labels,
                                         const std::string& stem, const std::string& title);

/// Per-blade amplitude (max 1) and phase (deg, relative to blade 1, in
/// (-180, 180]) of one cascade mode: the projection of each blade's motion
/// on the most active blade's, through the blade mass matrix.
struct BladeParticipation {
  std::vector<double> amplitude;
  std::vector<double> phase_deg;
};
BladeParticipation blade_participation(const Eigen::VectorXcd& blade_coordinates,
                                       const std::vector<Eigen::MatrixXd>& mass);

/// Writes `<stem>.csv` and a bar (amplitude) + polar (phase) plot; returns
/// the results.json entry keyed by blade index.
results::Json write_blade_participation(AnalysisRun& run, const BladeParticipation& p,
                                        const std::string& stem, const std::string& title);

/// Stability runs: spanwise shapes of every mode of interest (the most
/// active blade's motion) in mode_shapes.csv/.png, and each mode's per-blade
/// amplitude and phase in blade_modes.csv, with the least stable mode's
/// plotted (blade_participation.png); adds "mode_shapes" and
/// "blade_participation" to results.json.
void write_cascade_mode_shapes(AnalysisRun& run, const CascadeModesResult& r);

}  // namespace astromic::analyses
