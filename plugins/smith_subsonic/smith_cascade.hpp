// Linearised subsonic unsteady airloads on a cascade of flat plates
// oscillating in plunge and pitch (Smith 1972, ARC R&M 3709, the theory
// behind Whitehead's LINSUB). Derivation: docs/theory/smith-subsonic.md;
// conventions: docs/theory/aero-conventions.md and astromic/aero_model.hpp.
#pragma once

#include <astromic/aero_model.hpp>
#include <complex>
#include <memory>
#include <string>
#include <vector>

namespace astromic::smith {

struct SmithOptions {
  /// Target relative accuracy of the four coefficients (relative to the
  /// largest of them).
  double tolerance = 1e-6;
  /// Cases closer than this to an acoustic resonance (radians of
  /// interblade phase angle) are flagged AeroStatus::near_resonance.
  double near_resonance_rad = 1e-3;
  /// Upper bound on the number of chordwise collocation points (the high-k
  /// cases near M = 1 need 96-128).
  int max_points = 128;
  /// Upper bound on the acoustic modes summed per family and kernel point.
  int max_modes = 100000;
};

/// Lowest reduced frequency accepted: the eq. 8 coefficients scale as 1/k^2.
inline constexpr double kMinReducedFrequency = 1e-4;
/// Smallest distance beta h = sqrt(1 - M^2) 2 (s/c) cos(stagger), in
/// semichords, of the neighbouring blade's Prandtl-Glauert image from the
/// chord: closer images need more than 128 collocation points.
inline constexpr double kMinImageDistance = 0.075;

/// Largest chordwise wavenumber k M / (1 - M), per semichord, of the
/// upstream-running acoustic wave (the fastest oscillation of the kernel
/// and of the pressure). Beyond it the kernel's singular-part subtraction
/// loses the digits the collocation needs (near-sonic, high k): cases
/// above about 24 fail to reach 1e-6 within 128 points, none below.
inline constexpr double kMaxUpstreamWavenumber = 20.0;
/// k M / (1 - M) (0 at M = 0).
inline double upstream_wavenumber(double mach, double reduced_frequency) {
  return reduced_frequency * mach / (1.0 - mach);
}

class SmithCascade {
 public:
  explicit SmithCascade(SmithOptions options = {});

  /// Empty when `c` can be evaluated; else a message naming the parameter
  /// and its allowed range.
  static std::string check(const AeroCase& c);

  /// Thread-safe. Throws DomainError (check() not empty) or
  /// ConvergenceError (tolerance not reached within max_points).
  AeroCoefficients evaluate(const AeroCase& c) const;

  /// The four coefficients of the collocation system with `points` chordwise
  /// points (a level of the ladder up to max_points), without the ladder's
  /// error control: for convergence studies. error_estimate is 0.
  AeroCoefficients evaluate_at_level(const AeroCase& c, int points) const;

  /// Pressure jump per unit plunge h/b and per unit pitch at `points`
  /// equally spaced stations strictly inside the chord.
  PressureJump pressure_jump(const AeroCase& c, int points) const;

  /// Interblade phase angles in [-pi, pi) at which an acoustic mode is
  /// exactly cut on (empty for M = 0).
  static std::vector<double> resonant_ibpa_rad(const AeroCase& c);

  /// Distance in radians from c.ibpa_rad to the nearest resonant angle,
  /// modulo 2 pi; 1e300 when there is none.
  static double resonance_margin_rad(const AeroCase& c);

  const SmithOptions& options() const { return options_; }

  /// "avx512", "avx2" or "baseline": the instruction set of the vectorised kernel
  /// sums, Clenshaw sums and LU; the environment variable ASTROMIC_SIMD
  /// ("avx2", "baseline") caps it.
  static const char* instruction_set();

  /// Collocation grid (public for tests of the quadrature identities).
  struct Grid {
    int n = 0;
    std::vector<double> t, w, x;  ///< pressure nodes, Gauss weights, collocation points
    // Exact operators for g polynomial of degree < n, pressure = w(t) g(t),
    // w(t) = sqrt((1 - t)/(1 + t)):
    static constexpr int kLogTerms = 14;
    std::vector<double> cauchy;           ///< n x n: int w g / (t - x_i) dt
    std::vector<double> xlog[kLogTerms];  ///< n x n: int w g (x_i - t)^p log|x_i - t| dt
    std::vector<double> basis;            ///< n x n: W_m(t_j) w_j / pi (projection on W_m)
  };
  static Grid make_grid(int n);

  /// Orders in 1/s of the large-|s| expansion of the acoustic poles and
  /// residues (s = sigma + 2 pi m) that is subtracted from the mode sums.
  static constexpr int kTailOrder = 5;
  /// That expansion for the roots with A alpha - B' = i rho beta h |s| (public
  /// for tests): alpha = s sum_n pole[n] s^-n, residue = sum_n residue[n] s^-n.
  struct TailExpansion {
    std::complex<double> pole[kTailOrder + 2];
    std::complex<double> residue[kTailOrder + 1];
  };
  static TailExpansion tail_expansion(const AeroCase& c, int rho);

  /// The cascade kernel G(delta) of docs/theory/smith-subsonic.md sec. 1,
  /// delta != 0, from the mode sums with the closed-form tail, to about
  /// `eps` absolute (public for tests).
  static std::complex<double> kernel(const AeroCase& c, double delta, double eps);

 private:
  struct Solution;
  struct Kernels;
  /// A grid's distinct node differences x_i - t_j by side: downstream (> 0),
  /// upstream. Each serves entry (i, j) and its mirror (n-1-j, n-1-i).
  struct GridSides {
    std::vector<std::size_t> entries[2];   ///< (i, j) as its place in the padded [A | B] rows
    std::vector<double> abs_delta[2];      ///< |x_i - t_j|
    std::vector<double> weight[2];         ///< Gauss weight w_j
    std::vector<std::size_t> mirror[2];    ///< the mirror's place (itself on the anti-diagonal)
    std::vector<double> mirror_weight[2];  ///< its weight w_{n-1-i} (0 on the anti-diagonal)
  };
  Solution solve(const AeroCase& c, const Grid& grid, const Kernels& kernels) const;
  AeroCoefficients evaluate_unflagged(const AeroCase& c, std::vector<std::complex<double>>* g_h,
                                      std::vector<std::complex<double>>* g_a,
                                      const Grid** used_grid) const;

  SmithOptions options_;
  std::vector<Grid> grids_;
  std::vector<double> closest_node_difference_;  ///< per grid: min |x_i - t_j|
  double covered_by_small_grids_ = 2.0;          ///< that min over the grids of <= 32 points
  std::vector<GridSides> grid_sides_;            ///< per grid
};

}  // namespace astromic::smith
