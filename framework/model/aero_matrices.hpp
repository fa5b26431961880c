// Strip-theory aerodynamic matrices of a blade row: for each interblade
// phase angle beta_r = 2 pi r / N, the generalized aero matrix
//   A_ij = pi rho sum_strips w [ b^2 l_hh h_i h_j + b^3 l_ha h_i alpha_j
//                               + b^3 l_ah alpha_i h_j + b^4 l_aa alpha_i alpha_j ]
// (see structural_model.hpp), with coefficients from the subsonic or
// supersonic aero plugin as the transonic rule decides per strip.
#pragma once

#include <Eigen/Core>
#include <astromic/aero_model.hpp>
#include <astromic/structural_model.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "model/strip_flow.hpp"

namespace astromic::model {

struct AeroModels {
  std::shared_ptr<const AeroModel> subsonic;
  std::shared_ptr<const AeroModel>
      supersonic;  ///< may be null: supersonic strips are then an error
  /// Cheaper instances for ranking modes (see Accuracy::screening); null:
  /// the models above serve.
  std::shared_ptr<const AeroModel> subsonic_screening, supersonic_screening;
  std::string subsonic_name, supersonic_name;
  TransonicRule rule;
};

/// exact: the aero models as configured. screening: their cheaper
/// instances, accurate to about 1e-3 (relative), used only where the
/// result is re-computed with the exact models (the modes' starting point
/// before their frequency iteration).
enum class Accuracy { exact, screening };

/// What was used at one strip (reported in results).
struct StripAeroReport {
  double span_fraction = 0.0;
  double radius_m = 0.0;
  double chordwise_mach = 0.0;
  double mach_used = 0.0;
  double reduced_frequency = 0.0;
  double gap_chord = 0.0;
  double stagger_deg = 0.0;
  std::string theory;  ///< plugin name; blended: "subsonic + supersonic" plugin names
  std::string rule;
  /// Blend rule inside its band: weight of the supersonic theory (evaluated
  /// at supersonic_mach_used; the subsonic one, weight 1 - w, at mach_used).
  /// 0 for a strip with a single theory.
  double supersonic_weight = 0.0;
  double supersonic_mach_used = 0.0;
  std::string worst_status;  ///< over all phase angles
  double min_resonance_margin = 0.0;
  /// Per phase index r (1e300 for phases not computed).
  std::vector<double> resonance_margin_by_phase;
};

/// Throws DomainError naming `plugin` and the case when a coefficient it
/// returned is NaN or infinite (a plugin's NaN must never reach a matrix).
void require_finite(const AeroCoefficients& coefficients, const std::string& plugin,
                    const AeroCase& aero_case);

/// (1 - w) a + w b for the four coefficients and for the error estimate
/// (a bound on the error of the combination); the worse status, the smaller
/// resonance margin and both messages, so a resonance of either theory shows.
AeroCoefficients blend_coefficients(const AeroCoefficients& a, const AeroCoefficients& b, double w);

class AeroMatrixBuilder {
 public:
  AeroMatrixBuilder(AeroModels models, int threads);

  /// N matrices (phase index r = 0..N-1) at frequency omega_rad_s. With
  /// `phases`, only those indices are computed (the others are zero): a
  /// tuned mode needs only its own phase. With `strip_omega_rad_s` (one per
  /// strip), strip j is evaluated at that frequency instead.
  std::vector<Eigen::MatrixXcd> build(const BladeMatrices& blade, const OperatingPoint& op,
                                      int blade_count, double omega_rad_s,
                                      std::vector<StripAeroReport>* report = nullptr,
                                      const std::vector<int>* phases = nullptr,
                                      Accuracy accuracy = Accuracy::exact,
                                      const std::vector<double>* strip_omega_rad_s = nullptr) const;

  /// Smallest resonance margin (AeroModel::resonance_margin) over the strips
  /// and `phases` for aero frequencies from omega_lo to omega_hi, sampled so
  /// that a resonance moving through cannot hide between two samples;
  /// `by_strip` (if given) receives each strip's own smallest margin. Only
  /// margins below `floor_rad` are exact: far from every resonance the
  /// samples are spaced out, and the value returned is then merely known to
  /// be at least floor_rad.
  double resonance_margin_along(const BladeMatrices& blade, const OperatingPoint& op,
                                int blade_count, const std::vector<int>& phases,
                                double omega_lo_rad_s, double omega_hi_rad_s,
                                std::vector<double>* by_strip = nullptr,
                                double floor_rad = 1e300) const;

  /// Coefficients of one case through the cache (thread-safe).
  AeroCoefficients coefficients(AeroRegime regime, const AeroCase& c,
                                Accuracy accuracy = Accuracy::exact) const;

  /// Coefficients of a strip as `theory` says: c.mach is replaced by the
  /// Mach number(s) the theory is evaluated at, and a blended theory
  /// combines its two (cached) pure-theory values (see blend_coefficients).
  AeroCoefficients strip_coefficients(const TheoryChoice& theory, AeroCase c,
                                      Accuracy accuracy = Accuracy::exact) const;

  const TransonicRule& rule() const { return models_.rule; }

  std::size_t cache_size() const;
  std::size_t cache_hits() const { return hits_; }

 private:
  using Key = std::tuple<int, double, double, double, double, double, double>;
  AeroModels models_;
  int threads_ = 1;
  mutable std::mutex mutex_;
  mutable std::map<Key, AeroCoefficients> cache_;
  mutable std::size_t hits_ = 0;
};

}  // namespace astromic::model
