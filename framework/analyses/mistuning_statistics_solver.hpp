// The least stable mode of one mistuned sample, fast: the aerodynamics
// tabulated once per operating point (AeroTable), the modes ranked by a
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
#include "analyses/modal.hpp"
#include "model/study.hpp"

namespace astromic::analyses::statistics {

/// A_r(omega), r = 0..N-1, on [omega_lo, omega_hi], piecewise Chebyshev:
/// a piece is accepted when the interpolant on 9 Chebyshev-Lobatto nodes
/// matches the aerodynamics at the 8 nodes added by refining to 17 to
/// `tolerance` (relative to the largest entry), and then interpolates on
/// the 17; otherwise it is halved, down to a width of 1e-2 of the centre
/// frequency. The pieces that never pass (around an acoustic resonance,
/// where the loads are not smooth in frequency) are marked rough: there the
/// aerodynamics are evaluated exactly.
class AeroTable {
 public:
  AeroTable(const model::Study& study, const BladeMatrices& blade, const OperatingPoint& op,
            int blade_count, double omega_lo_rad_s, double omega_hi_rad_s, double tolerance);

  /// omega lies in a smooth piece.
  bool contains(double omega_rad_s) const;
  /// Every piece overlapping [a, b] is smooth (and [a, b] is in the range).
  bool smooth_between(double a_rad_s, double b_rad_s) const;
  /// Interpolated matrices (and their derivative d/d omega, if asked);
  /// omega must satisfy contains().
  void evaluate(double omega_rad_s, std::vector<Eigen::MatrixXcd>& aero,
                std::vector<Eigen::MatrixXcd>* derivative = nullptr) const;

  /// Aerodynamic evaluations made to build the table.
  int evaluations() const { return evaluations_; }
  int pieces() const { return static_cast<int>(pieces_.size()); }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  /// Share of [lo, hi] in rough pieces.
  double rough_fraction() const;
  /// Largest relative difference of the accepted pieces' checks (an upper
  /// estimate of the interpolation error).
  double error_estimate() const { return error_; }

 private:
  struct Piece {
    double lo = 0.0, hi = 0.0;
    bool smooth = false;
    Eigen::MatrixXcd coefficients;  ///< rows: entries; cols: T_m
  };
  void fit(const model::Study& study, const BladeMatrices& blade, const OperatingPoint& op,
           double lo, double hi, double tolerance);
  const Piece* piece_at(double omega_rad_s) const;

  int blade_count_ = 0;
  Eigen::Index dofs_ = 0;
  double lo_ = 0.0, hi_ = 0.0, error_ = 0.0;
  int evaluations_ = 0;
  std::vector<Piece> pieces_;  ///< ascending, contiguous
};

/// What one sample's solve found.
struct SampleMode {
  bool found = false;                ///< a mode of interest exists
  bool converged = true;             ///< its frequency iteration converged
  EigenSummary summary;              ///< least stable mode
  double participation_ratio = 1.0;  ///< (sum p^2)^2 / (N sum p^4): 1 uniform, 1/N one blade
  double omega_aero_rad_s = 0.0;
  int modes_iterated = 0;          ///< exact iterations done (cost)
  int exact_aero_evaluations = 0;  ///< aero frequencies outside the table
  std::string failure;             ///< why not converged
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
