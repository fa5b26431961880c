// Internal header of the adamczyk_goldstein core: what the files of the
// method share (docs/theory/adamczyk-goldstein.md has the derivation).
//   special_functions.cpp  Gauss rules, Bessel J0/J1, the pressure kernel H,
//                          the window of the (test-only) windowed image sum;
//   far_contour.cpp        the far-image contour: poles, shape, quadrature,
//                          phase weights and exponential tables;
//   collocation.cpp        mesh breakpoints, the phase-free parts of a strip
//                          (cached per thread), the solve per phase, loads;
//   supersonic_cascade.cpp the public class: domain, resonance, the ladder.
// Lengths are in semichords, the chord of blade 0 is 0 <= x <= 2.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <astromic/aero_model.hpp>
#include <cmath>
#include <complex>
#include <vector>

#include "supersonic_cascade.hpp"

namespace astromic::supersonic::detail {

using Complex = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxNodes = 32;

// e^{i x} for the moderate arguments met here (|x| < 1e6), inline: the
// library sincos dominated the per-phase cost. Cody-Waite reduction by pi/2
// in two parts and the fdlibm minimax polynomials on [-pi/4, pi/4]
// (largest difference from std::polar 2.5e-16 over 1.2e7 random arguments
// with |x| < 1e5, measured when this was written).
// The parts written to re and im (a form the loops over samples vectorise).
inline void unit_phase_parts(double x, double& re_out, double& im_out) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;
  constexpr double kPio2Lo = 6.07710050650619224932e-11;
  // Round to nearest (even) by the 1.5 * 2^52 shift: the same value as
  // nearbyint for |x| < 2^51, without the library call that baseline x86-64
  // makes of nearbyint.
  constexpr double kShift = 6755399441055744.0;
  const double q = (x * kTwoOverPi + kShift) - kShift;
  const double r = (x - q * kPio2Hi) - q * kPio2Lo;
  const double r2 = r * r;
  const double sin_r = r + r * r2 *
                               (-1.66666666666666324348e-01 +
                                r2 * (8.33333333332248946124e-03 +
                                      r2 * (-1.98412698298579493134e-04 +
                                            r2 * (2.75573137070700676789e-06 +
                                                  r2 * (-2.50507602534068634195e-08 +
                                                        r2 * 1.58969099521155010221e-10)))));
  const double cos_r = 1.0 - 0.5 * r2 +
                       r2 * r2 *
                           (4.16666666666666019037e-02 +
                            r2 * (-1.38888888888741095749e-03 +
                                  r2 * (2.48015872894767294178e-05 +
                                        r2 * (-2.75573143513906633035e-07 +
                                              r2 * (2.08757232129817482790e-09 +
                                                    r2 * -1.13596475577881948265e-11)))));
  // Quadrant q mod 4 without branches (they were mispredicted in the
  // tables, where the quadrant changes from one entry to the next): odd
  // quadrants rotate by pi/2, quadrants 2 and 3 by pi.
  // |q| < 2^31 for |x| < 1e6: an int, which the vector units convert to.
  const int quadrant = static_cast<int>(q);
  const bool odd = (quadrant & 1) != 0, flip = (quadrant & 2) != 0;
  const double re = odd ? -sin_r : cos_r, im = odd ? cos_r : sin_r;
  re_out = flip ? -re : re;
  im_out = flip ? -im : im;
}
inline Complex unit_phase(double x) {
  double re, im;
  unit_phase_parts(x, re, im);
  return {re, im};
}
inline Complex exp_finite(Complex z) { return std::exp(z.real()) * unit_phase(z.imag()); }

// Principal square root of a finite z (the library's csqrt, with its
// special-value handling, was a tenth of a new strip's cost).
inline Complex principal_sqrt(Complex z) {
  const double x = z.real(), y = z.imag();
  const double r = std::sqrt(x * x + y * y);
  if (r == 0.0) return {0.0, y};
  const double t = std::sqrt(0.5 * (r + std::abs(x)));
  if (x >= 0.0) return {t, 0.5 * y / t};
  return {0.5 * std::abs(y) / t, std::copysign(t, y)};
}

struct GaussRule {
  std::vector<double> t, w;  // on [-1, 1]
  std::vector<double> bary;  // barycentric weights of the nodes
};
/// Gauss-Legendre rule of n nodes (1 <= n <= kMaxNodes), built once.
const GaussRule& gauss(int n);

// ---------------------------------------------------------------------------
// Special functions (special_functions.cpp).
struct BesselPair {
  double j0, j1;
};
/// J0(z) and J1(z), z >= 0 (tables to 256, Hankel's expansion beyond).
BesselPair bessel_j01(double z);
/// J0 and J1 at n points; J1 alone at n points.
void bessel_j01_many(const double* z, double* j0, double* j1, int n);
void bessel_j1_many(const double* z, double* j1, int n);
/// J1(z)/z from J1(z), regular at z = 0 (inline: it is called per node pair
/// of the image rows); and from z alone.
inline double j1_over_z(double z, double j1) {
  if (z < 1e-3) return 0.5 - z * z / 16.0 + z * z * z * z / 384.0;
  return j1 / z;
}
double j1_over_z(double z);
/// The pressure kernel H(r) = (i k + d/dr)[e^{-i nu r} J0(lambda r)] and its
/// phase-free part kernel_h0 = e^{i nu r} H(r), the latter at n radii.
Complex kernel_h0(const CascadeGeometry& g, double r);
Complex kernel_h(const CascadeGeometry& g, double r);
void kernel_h0_many(const CascadeGeometry& g, const double* r, Complex* out, int n);
/// kernel_h at n radii (the same bits as kernel_h point by point).
void kernel_h_many(const CascadeGeometry& g, const double* r, Complex* out, int n);
/// Window weights W(q/N), q = 0..N, of the windowed upstream image sum.
std::vector<double> window_weights(int n, double margin);

// ---------------------------------------------------------------------------
struct Panel {
  double a, b;
  int first;
};

// Piecewise Gauss-Legendre representation of a(x) on blade + wake.
class Mesh {
 public:
  Mesh(const std::vector<double>& blade_breaks, double max_h, double wake_end, int p)
      : p_(p), rule_(gauss(p)) {
    for (std::size_t i = 0; i + 1 < blade_breaks.size(); ++i)
      add_span(blade_breaks[i], blade_breaks[i + 1], max_h);
    n_blade_ = static_cast<int>(x_.size());
    n_blade_panels_ = static_cast<int>(panels_.size());
    if (wake_end > 2.0) add_span(2.0, wake_end, max_h);
  }

  int p() const { return p_; }
  int n_blade() const { return n_blade_; }
  int n_total() const { return static_cast<int>(x_.size()); }
  int n_blade_panels() const { return n_blade_panels_; }
  const std::vector<Panel>& panels() const { return panels_; }
  double x(int i) const { return x_[i]; }
  const double* x_data() const { return x_.data(); }
  double w(int i) const { return w_[i]; }
  double end() const { return panels_.back().b; }
  const GaussRule& rule() const { return rule_; }

  int find_panel(double x) const {
    auto it = std::upper_bound(starts_.begin(), starts_.end(), x);
    int idx = static_cast<int>(it - starts_.begin()) - 1;
    return std::clamp(idx, 0, static_cast<int>(panels_.size()) - 1);
  }

  // Lagrange weights of the panel's nodes at x.
  void lagrange(int panel, double x, double* out) const {
    const Panel& pn = panels_[panel];
    const double tx = (2.0 * x - pn.a - pn.b) / (pn.b - pn.a);
    double denom = 0.0;
    for (int k = 0; k < p_; ++k) {
      const double diff = tx - rule_.t[k];
      if (std::abs(diff) < 1e-15) {
        for (int j = 0; j < p_; ++j) out[j] = j == k ? 1.0 : 0.0;
        return;
      }
      out[k] = rule_.bary[k] / diff;
      denom += out[k];
    }
    for (int k = 0; k < p_; ++k) out[k] /= denom;
  }

 private:
  void add_span(double a, double b, double max_h) {
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a) / max_h - 1e-9)));
    const double h = (b - a) / pieces;
    for (int j = 0; j < pieces; ++j) {
      const double pa = a + j * h, pb = (j + 1 == pieces) ? b : a + (j + 1) * h;
      panels_.push_back({pa, pb, static_cast<int>(x_.size())});
      starts_.push_back(pa);
      for (int k = 0; k < p_; ++k) {
        x_.push_back(0.5 * (pa + pb) + 0.5 * (pb - pa) * rule_.t[k]);
        w_.push_back(0.5 * (pb - pa) * rule_.w[k]);
      }
    }
  }

  int p_;
  const GaussRule& rule_;
  std::vector<Panel> panels_;
  std::vector<double> starts_, x_, w_;
  int n_blade_ = 0, n_blade_panels_ = 0;
};

// ---------------------------------------------------------------------------
// The far-image contour (far_contour.cpp).
// Where the contour runs: the vertical segment's Re s and the two corner
// crossings (centre and direction of travel).
struct ContourShape {
  double eps = 0.0;
  Complex c_lo, d_lo, c_hi, d_hi;
  bool operator==(const ContourShape&) const = default;
};

// Bernstein-ellipse parameter of the Gauss panels of the phase-free contour
// inside which a cascade pole must not lie (generic_contour_serves).
constexpr double kRho = 4.0;

// The quadrature of the far-image contour integral, apart from the phase:
// node s_n carries weight_n = (ds / 2 pi i) beta S / (s + i k) zeta^(Q0+1),
// zeta = e^{s e - beta d S}, and the phase sigma enters only through
// z = e^{-i sigma} zeta: the kernel weight is
// weight_n e^{-i (Q0+1) sigma} / (1 - z).
struct FarContour {
  int first_far = 1;  // Q0 + 1
  ContourShape shape;
  std::vector<Complex> s, weight, zeta;
  std::vector<Complex> ds;  // the Gauss weight of ds at each node (half-length times w_m)
  std::vector<int> kind;    // 0 vertical segment, 1 upper ray, 2 lower ray, 3 other
  std::vector<Complex> panel_mid, panel_half;  // Gauss panels (for pole-distance tests)
  std::vector<double> panel_reach;             // kRho |half|: beyond it a pole is clear
};

// Largest phase change of e^{s r} over one contour panel (radians).
constexpr double kMaxContourTurn = 4.0;

// The shared contour's vertical segment runs at this fraction of eps_max
// (a phase's own contour at up to 1/2): with the pole corrections every
// phase can use it, and closer to the axis the integrand, which grows like
// e^{Re s (Q0 e + r)}, is smaller. Measured at the coarsest rung (8 contour
// nodes) against a 24-node own contour, over 10 strips x 28 phases: worst
// error of the far kernel 2.3e-6 with 0.1 (M 1.1, k 2), 5e-5 with 0.25,
// 2.3e-3 with 0.5; on the paper's strips 2e-11 (the phases' own contours:
// up to 2.6e-4 at this rung).
constexpr double kSharedEpsFraction = 0.1;
// The pole corrections are used only up to this lambda = k M / beta^2. A
// random check over the plugin's domain found them wrong (up to 17 relative
// at the first rung, 3e-5 at the fourth) on strips with lambda 10-40, where
// the phases' own contours were right to 1e-8; up to 5 (the paper's strips:
// 1.6-2.4) it found none. Beyond, the phases keep the earlier scheme: the
// shared contour at eps_max/2 where it serves, else their own.
constexpr double kCorrectedLambda = 5.0;

/// Q0 + 1: the first upstream image left to the contour.
int first_far_image(const CascadeGeometry& g, const Resolution& res);
/// Chebyshev samples of the far kernel on r in [-2, 2].
int far_kernel_points(const CascadeGeometry& g, const Resolution& res);
/// Cascade poles z = 1 near the band, for the phase g.sigma.
std::vector<Complex> cascade_poles(const CascadeGeometry& g);
ContourShape contour_shape(const CascadeGeometry& g, const std::vector<Complex>& poles,
                           double eps_fraction = 0.5);
/// The contour and its quadrature, avoiding `poles` (none: the shared one).
FarContour far_contour(const CascadeGeometry& g, const Resolution& res,
                       const std::vector<Complex>& poles, double eps_fraction = 0.5);
/// Whether the shared contour serves a phase with these poles as it is.
bool generic_contour_serves(const CascadeGeometry& g, const FarContour& generic,
                            const std::vector<Complex>& poles);
/// Whether it serves with one closed-form term per pole (coefficients out).
bool pole_corrections(const CascadeGeometry& g, const FarContour& generic,
                      const std::vector<Complex>& poles, std::vector<Complex>& coefficient);
/// Kernel weights of the contour nodes at phase sigma.
void phase_weights(const FarContour& contour, double sigma, std::vector<Complex>& out);
/// e^{s_n r_c} (rows: samples r_c, columns: nodes), for the shared contour.
Eigen::MatrixXcd exponential_table(const FarContour& contour, const std::vector<double>& rc);
/// K_far(r_c) = sum_n weight_n e^{s_n r_c}, for a contour used once.
Eigen::VectorXcd exponential_sums(const FarContour& contour, const std::vector<Complex>& weight,
                                  const std::vector<double>& rc);

// ---------------------------------------------------------------------------
// Collocation (collocation.cpp).
/// Coefficients at one discretisation: the blade and wake solve (isolated:
/// the blade's self-induced part alone).
AeroCoefficients coefficients_at(const CascadeGeometry& g, const Resolution& res, bool isolated);

}  // namespace astromic::supersonic::detail
