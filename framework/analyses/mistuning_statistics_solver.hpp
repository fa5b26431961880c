// The least stable mode of one mistuned sample, fast: the aerodynamics
// tabulated once per operating point (AeroTable, per strip and phase), the modes ranked by a
// first-order prediction of their frequency iteration, and only those that
// can be the least stable iterated to their own frequency, each by Rayleigh
// quotient iteration on the travelling-wave pencil instead of a full
// eigen-solve (docs/theory/mistuning.md, "Statistics: cost").
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_statistics_aero_table.hpp"
#include "analyses/modal.hpp"
#include "model/study.hpp"

namespace astromic::analyses::statistics {

/// What one sample's solve found.
struct SampleMode {
  bool found = false;                ///< a mode of interest exists
  bool converged = true;             ///< its frequency iteration converged
  EigenSummary summary;              ///< least stable mode
  double participation_ratio = 1.0;  ///< (sum p^2)^2 / (N sum p^4): 1 uniform, 1/N one blade
  double omega_aero_rad_s = 0.0;
  int modes_iterated = 0;          ///< exact iterations done (cost)
  int exact_aero_evaluations = 0;  ///< (strip, phase) aero cases evaluated exactly
  /// Largest |mu_bar finished - mu_bar predicted| of the modes finished.
  double largest_prediction_error = 0.0;
  std::string failure;  ///< why not converged
};

struct SampleSolveSettings {
  CascadeModesSettings modes;
  /// Added to the bound on the prediction error before a mode is ruled out.
  double prediction_floor = 5e-5;
};

/// (sum p^2)^2 / (N sum p^4) of the blade amplitudes p.
double participation_ratio(const std::vector<double>& amplitude);

/// The least stable mode of interest of `blades` at `op`, iterated to its
/// own frequency. `table` may be null or unusable: the aerodynamics are then
/// evaluated exactly (slow path, same answer).
SampleMode least_stable_mode(const model::Study& study, const OperatingPoint& op,
                             double omega0_rad_s, const std::vector<BladeMatrices>& blades,
                             MistuningSymmetry symmetry, const AeroTable* table,
                             const SampleSolveSettings& settings);

}  // namespace astromic::analyses::statistics
