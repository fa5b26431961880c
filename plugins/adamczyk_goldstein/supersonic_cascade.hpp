// Unsteady airloads on a cascade of flat plates in supersonic relative flow
// with a subsonic axial component (subsonic leading-edge locus): the problem
// of Adamczyk & Goldstein (AIAA J. 16(12), 1978), solved here by a
// half-plane (Mach-wedge) integral-equation method; see
// docs/theory/adamczyk-goldstein.md for the derivation and its limits.
//
// Conventions are those of sdk/include/astromic/aero_model.hpp. Internally
// lengths are in semichords and the blade chord is 0 <= x <= 2 (leading edge
// at 0); the public interface uses the SDK's AeroCase / AeroCoefficients.
#pragma once

#include <astromic/aero_model.hpp>
#include <string>
#include <vector>

namespace astromic::supersonic {

struct Options {
  double tolerance = 1e-6;  ///< target absolute accuracy, relative to max |l_xy|
  /// The first rung of the ladder alone, without an error estimate
  /// (error_estimate = +inf): for ranking modes, not for results.
  bool screening = false;
};

/// How the infinite sum over the upstream blade images is taken.
enum class ImageSum {
  /// Near images in physical space, all farther ones at once as a contour
  /// integral of their closed-form (geometric-series) Laplace transform.
  contour,
  /// All images in physical space, summed with a smooth window of `images`
  /// terms (the earlier method; slow, kept as an independent check).
  windowed,
};

/// Discretisation of one evaluation; evaluate() chooses it from the tolerance.
struct Resolution {
  int nodes_per_panel = 8;        ///< Gauss-Legendre nodes per panel
  double max_panel_length = 0.5;  ///< in semichords, before frequency scaling
  ImageSum image_sum = ImageSum::contour;
  int images = 64;         ///< windowed: window length N of the upstream image sum
  int contour_nodes = 8;   ///< contour: Gauss nodes per contour panel
  double far_decay = 1.0;  ///< contour: the far images start where their decay rate is this
  /// contour: phases whose cascade poles keep clear of the pole-free contour
  /// share it (and its exponentials) instead of building their own.
  bool share_contour = true;
};

/// Everything the method derives from one AeroCase (semichord units).
struct CascadeGeometry {
  double mach = 0.0, beta = 0.0;  ///< beta = sqrt(M^2 - 1)
  double k = 0.0;                 ///< reduced frequency
  double nu = 0.0;                ///< k M^2 / beta^2, phase rate of the kernel
  double lambda = 0.0;            ///< k M / beta^2, Bessel argument rate
  double e = 0.0;                 ///< chordwise offset of blade 1's leading edge
  double d = 0.0;                 ///< normal offset of blade 1 (y)
  double sigma = 0.0;             ///< interblade phase (after mirror to stagger > 0)
  double pivot_x = 1.0;           ///< pivot in blade coordinates (0 = LE)
  double delta_minus = 0.0;       ///< e - beta d > 0: subsonic leading-edge locus
  double delta_plus = 0.0;        ///< e + beta d
};

class SupersonicCascade {
 public:
  explicit SupersonicCascade(Options options = {});

  /// Empty when `c` is inside the theory's range, else names the limit.
  static std::string check(const AeroCase& c);

  /// Converged coefficients with error estimate and resonance status.
  /// Throws DomainError outside the range, ConvergenceError when the
  /// tolerance cannot be met (e.g. too close to resonance).
  AeroCoefficients evaluate(const AeroCase& c) const;

  /// One evaluation at a fixed discretisation (no error estimate).
  static AeroCoefficients evaluate_at(const AeroCase& c, const Resolution& r);

  /// Chordwise pressure jump (x_over_b in [-1, 1]) at the converged resolution.
  PressureJump pressure_jump(const AeroCase& c, int points) const;

  /// The blade's self-induced part alone: the isolated supersonic flat plate.
  static AeroCoefficients isolated_plate(const AeroCase& c);

  /// Interblade phase angles in (-pi, pi] at which an acoustic mode of the
  /// cascade is exactly cut on (closed form; two values, or none for k = 0).
  static std::vector<double> resonant_ibpa_rad(const AeroCase& c);

  /// Distance in radians, modulo 2 pi, of c.ibpa_rad from the nearest
  /// resonant angle (1e300 if none).
  static double resonance_margin(const AeroCase& c);

  static CascadeGeometry geometry(const AeroCase& c);

  /// Below this margin the status is near_resonance (converged but slow).
  static constexpr double kNearResonanceMargin = 0.02;
  /// Below this margin the status is resonant.
  static constexpr double kResonantMargin = 1e-6;
  /// Upper limit of the axial Mach number M cos(stagger) that check()
  /// accepts: the near images number about 3 / (e - beta d), and beyond it
  /// the cost of a case grows without bound (seconds at 0.995).
  static constexpr double kMaxAxialMach = 0.99;
  /// Caps on a discretisation's size (blade nodes, blade + wake nodes): a
  /// rung that would need more throws ConvergenceError instead of running
  /// for minutes (high k near M = 1 asks for thousands of nodes).
  static constexpr int kMaxBladeNodes = 600;
  static constexpr int kMaxMeshNodes = 3000;
  /// Where the ladder's first two rungs share the contour (9 nodes per
  /// panel; tolerance at least kSharedContourTolerance, phase at least
  /// kNearResonanceMargin from resonance), their difference sees the blade
  /// discretisation only, and the error estimate adds this allowance for the
  /// contour's error, relative to max(1, max |l|): above the largest contour
  /// error at 9 nodes measured against a 24-node contour on random cases
  /// (tests/aero_ag/estimate_check.cpp, docs section 6).
  static constexpr double kContourAllowance = 1e-8;
  static constexpr double kSharedContourTolerance = 1e-6;

  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace astromic::supersonic
