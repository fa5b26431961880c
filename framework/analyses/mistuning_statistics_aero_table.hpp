// The aerodynamic matrices A_r(omega) of a blade row over a frequency
// range, from each (strip, phase) coefficient set tabulated on its own in
// frequency, with breakpoints at that case's own acoustic resonances
// (docs/theory/mistuning.md, "Statistics: aero table").
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

#include "model/study.hpp"

namespace astromic::analyses::statistics {

/// l(omega) = (l_hh, l_ha, l_ah, l_aa) of one strip at one interblade phase
/// over [lo, hi], piecewise Chebyshev. The pieces end at the case's acoustic
/// resonances (zeros of AeroModel::resonance_margin in omega), where the
/// loads have a square-root branch point: a piece ending at a resonance a is
/// interpolated in t = sqrt(omega - a) (both ends: omega = a + (b - a)
/// sin^2 theta, in theta), in which the loads are smooth. Within
/// `gap_rad` of a resonance (in interblade phase) the case is evaluated
/// exactly.
class CaseSeries {
 public:
  /// Values (and d/d omega) at omega; false when omega lies in a gap or
  /// a piece that was not resolved (evaluate the case exactly there).
  bool evaluate(double omega_rad_s, std::complex<double> value[4],
                std::complex<double>* slope) const;
  /// No unresolved piece overlaps [a, b] (resonance gaps are allowed).
  bool tabulated_between(double a_rad_s, double b_rad_s) const;

  struct Piece {
    double lo = 0.0, hi = 0.0;  ///< covered omega range
    bool tabulated = false;     ///< false: a gap at a resonance (map -1), or unresolved
    /// Local variable u: -1 none (a resonance gap); 0 omega linear; 1 t = sqrt((omega - a) / (b -
    /// a)); 2 t = sqrt((b - omega) / (b - a)); 3 theta = asin sqrt((omega - a) / (b - a)), a, b the
    /// resonances (or ends) the piece lies between.
    int map = 0;
    double a = 0.0, b = 0.0;
    double u_lo = 0.0, u_hi = 0.0;  ///< u at lo and at hi; s = -1 .. 1 linear in u
    Eigen::Matrix<std::complex<double>, 4, Eigen::Dynamic> coefficients;  ///< of T_m(s)
  };
  std::vector<Piece> pieces;  ///< ascending, contiguous, covering [lo, hi]
  std::vector<double> resonances_rad_s;
  double error = 0.0;  ///< largest check difference, relative to max(1, max |l|)
  int evaluations = 0;
};

class AeroTable {
 public:
  /// Tabulates every (strip, phase) case of `blade` at `op` over
  /// [omega_lo, omega_hi]: a piece is accepted when the interpolant on 5
  /// Chebyshev points reproduces the 10 added by refining to 15 (or 15 the
  /// 30 added by refining to 45) to `tolerance` relative to max(1, max |l|),
  /// and then interpolates on the finer set; otherwise it is halved, down to
  /// 1e-5 of its frequency (then unresolved: evaluated exactly). Cases are
  /// spread over `threads` threads; the table does not depend on their count.
  AeroTable(const model::Study& study, const BladeMatrices& blade, const OperatingPoint& op,
            int blade_count, double omega_lo_rad_s, double omega_hi_rad_s, double tolerance,
            int threads = 1, double gap_rad = 1e-5);

  /// omega lies in the tabulated range.
  bool contains(double omega_rad_s) const { return omega_rad_s >= lo_ && omega_rad_s <= hi_; }
  /// No case has a gap or unresolved piece overlapping [a, b] (and [a, b]
  /// is in the range).
  bool smooth_between(double a_rad_s, double b_rad_s) const;
  /// smooth_between, and no case has an acoustic resonance in [a, b]: the
  /// coefficients are analytic there.
  bool resonance_free(double a_rad_s, double b_rad_s) const;
  /// A_r(omega), r = 0..N-1 (and their derivatives d/d omega, if asked);
  /// omega must satisfy contains(). Cases not tabulated at omega are
  /// evaluated exactly (their count added to *exact_cases).
  void evaluate(double omega_rad_s, std::vector<Eigen::MatrixXcd>& aero,
                std::vector<Eigen::MatrixXcd>* derivative = nullptr,
                int* exact_cases = nullptr) const;

  /// Aerodynamic (strip, phase) evaluations made to build the table.
  int evaluations() const { return evaluations_; }
  int cases() const { return static_cast<int>(series_.size()); }
  int pieces() const;
  /// Acoustic resonances found in the range (over all cases).
  int resonances() const;
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  /// Share of (case x frequency range) evaluated exactly (gaps, unresolved).
  double rough_fraction() const;
  /// Largest relative difference of the accepted pieces' checks (an upper
  /// estimate of the interpolation error of a coefficient, relative to
  /// max(1, max |l|) of its case).
  double error_estimate() const { return error_; }
  const CaseSeries& series(int strip, int phase) const {
    return series_[static_cast<std::size_t>(strip * blade_count_ + phase)];
  }

 private:
  /// Strip j's contribution to A_r per unit l_xy: pi rho w b^p (h or alpha)(h or alpha)^T.
  struct StripShapes {
    Eigen::MatrixXd hh, ha, ah, aa;
  };
  void exact_case(int strip, int phase, double omega, std::complex<double> value[4]) const;

  const model::Study* study_ = nullptr;
  OperatingPoint op_;
  std::vector<StripStation> strips_;
  std::vector<model::TheoryChoice> theories_;
  std::vector<double> chordwise_speed_m_s_;  ///< k = omega b / this
  std::vector<StripShapes> shapes_;
  int blade_count_ = 0;
  Eigen::Index dofs_ = 0;
  double lo_ = 0.0, hi_ = 0.0, error_ = 0.0;
  int evaluations_ = 0;
  std::vector<CaseSeries> series_;  ///< strip-major: index strip * N + phase
};

}  // namespace astromic::analyses::statistics
