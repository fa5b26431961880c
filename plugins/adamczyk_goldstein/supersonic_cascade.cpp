// Half-plane (Mach-wedge) integral-equation solution of the supersonic
// cascade with subsonic leading-edge locus. Derivation and notation:
// docs/theory/adamczyk-goldstein.md. In short, every blade-plus-wake sheet
// is a pure doublet sheet; its upper field is the causal half-plane solution
// driven by its own "emitted" downwash a(x) (x >= 0, wake included), its
// lower field the mirror image with opposite sign. On the blade
// a = w - w_inc, where w_inc is the downwash of all other sheets; on the
// wake a follows from a second-kind Volterra equation (zero load). The
// infinite, conditionally convergent sum over the upstream blade images is
// summed with a smooth window whose length is refined until converged.
#include "supersonic_cascade.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <astromic/errors.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "dense_kernels.hpp"

namespace astromic::supersonic {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxNodes = 32;

// e^{i x} for the moderate arguments met here (|x| < 1e6), inline: the
// library sincos dominated the per-phase cost. Cody-Waite reduction by pi/2
// in two parts and the fdlibm minimax polynomials on [-pi/4, pi/4]
// (largest difference from std::polar 2.5e-16 over 1.2e7 random arguments
// with |x| < 1e5, measured when this was written).
inline Complex unit_phase(double x) {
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
  const long long quadrant = static_cast<long long>(q);
  const bool odd = (quadrant & 1) != 0, flip = (quadrant & 2) != 0;
  const double re = odd ? -sin_r : cos_r, im = odd ? cos_r : sin_r;
  return flip ? Complex(-re, -im) : Complex(re, im);
}
inline Complex exp_finite(Complex z) { return std::exp(z.real()) * unit_phase(z.imag()); }

struct GaussRule {
  std::vector<double> t, w;  // on [-1, 1]
  std::vector<double> bary;  // barycentric weights of the nodes
};

GaussRule make_gauss(int n) {
  GaussRule r;
  r.t.resize(n);
  r.w.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) {
        double q0 = 1.0, q1 = x;
        for (int k = 2; k <= n; ++k) {
          const double q2 = ((2.0 * k - 1.0) * x * q1 - (k - 1.0) * q0) / k;
          q0 = q1;
          q1 = q2;
        }
        const double dq = n * (x * q1 - q0) / (x * x - 1.0);
        r.t[i] = x;
        r.w[i] = 2.0 / ((1.0 - x * x) * dq * dq);
        break;
      }
    }
  }
  r.bary.resize(n);
  for (int i = 0; i < n; ++i) {
    double prod = 1.0;
    for (int j = 0; j < n; ++j)
      if (j != i) prod *= (r.t[i] - r.t[j]);
    r.bary[i] = 1.0 / prod;
  }
  return r;
}

const GaussRule& gauss(int n) {
  // Built once, before any thread can ask (static init is thread-safe).
  static const std::array<GaussRule, kMaxNodes + 1> rules = [] {
    std::array<GaussRule, kMaxNodes + 1> all;
    for (int n = 1; n <= kMaxNodes; ++n) all[n] = make_gauss(n);
    return all;
  }();
  return rules[std::clamp(n, 1, kMaxNodes)];
}

// J0 and J1 for z >= 0: piecewise Chebyshev interpolants of Boost's
// cyl_bessel_j on half-unit intervals up to kTableEnd (built once), the
// Hankel asymptotic expansion beyond. Largest difference from Boost at 1e6
// random z in [0, 256]: 2e-15 (std::cyl_bessel_j: 6e-14). Many times faster
// than either, which would dominate the cost otherwise.
constexpr int kTableEnd = 256;
constexpr int kIntervalsPerUnit = 2;
constexpr int kChebDegree = 10;  // on intervals of 1/2: truncation ~ 2 (1/8)^11 / 11! = 6e-18
constexpr int kCoefficients = kChebDegree + 1;

struct BesselTable {
  // Per interval, (J0, J1) coefficient pairs of degree 0..kChebDegree.
  std::vector<double> c;
  BesselTable() : c(static_cast<std::size_t>(kTableEnd * kIntervalsPerUnit * kCoefficients * 2)) {
    const int n = kCoefficients;
    std::vector<double> f0(n), f1(n), th(n);
    for (int j = 0; j < n; ++j) th[j] = kPi * (j + 0.5) / n;
    const double width = 1.0 / kIntervalsPerUnit;
    for (int iv = 0; iv < kTableEnd * kIntervalsPerUnit; ++iv) {
      for (int j = 0; j < n; ++j) {
        const double z = width * (iv + 0.5 + 0.5 * std::cos(th[j]));
        f0[j] = boost::math::cyl_bessel_j(0, z);
        f1[j] = boost::math::cyl_bessel_j(1, z);
      }
      for (int m = 0; m < n; ++m) {
        double s0 = 0.0, s1 = 0.0;
        for (int j = 0; j < n; ++j) {
          const double t = std::cos(m * th[j]);
          s0 += f0[j] * t;
          s1 += f1[j] * t;
        }
        const double scale = (m == 0 ? 1.0 : 2.0) / n;
        c[static_cast<std::size_t>((iv * n + m) * 2)] = s0 * scale;
        c[static_cast<std::size_t>((iv * n + m) * 2 + 1)] = s1 * scale;
      }
    }
  }
};

const BesselTable& bessel_table() {
  static const BesselTable table;
  return table;
}

// Hankel's expansion of J_order(z), z >= kTableEnd (terms shrink fast there).
double bessel_asymptotic(int order, double z) {
  const double mu = 4.0 * order * order;
  double p = 1.0, q = 0.0, term = 1.0;
  for (int k = 1; k <= 10; ++k) {
    term *= (mu - (2.0 * k - 1.0) * (2.0 * k - 1.0)) / (k * 8.0 * z);
    if (k % 2 == 1)
      q += (k % 4 == 1 ? 1.0 : -1.0) * term;
    else
      p += (k % 4 == 2 ? -1.0 : 1.0) * term;
  }
  const double chi = z - (0.5 * order + 0.25) * kPi;
  return std::sqrt(2.0 / (kPi * z)) * (p * std::cos(chi) - q * std::sin(chi));
}

struct BesselPair {
  double j0, j1;
};

// J0(z) and J1(z) together: the two Clenshaw recurrences share the table
// lookup and run interleaved.
BesselPair bessel_j01(double z) {
  if (z >= kTableEnd) return {bessel_asymptotic(0, z), bessel_asymptotic(1, z)};
  const int iv = static_cast<int>(z * kIntervalsPerUnit);
  const double t = 2.0 * (z * kIntervalsPerUnit - iv) - 1.0;
  const double* c = &bessel_table().c[static_cast<std::size_t>(iv * kCoefficients * 2)];
  double a1 = 0.0, a2 = 0.0, b1 = 0.0, b2 = 0.0;
  for (int m = kChebDegree; m >= 1; --m) {
    const double a0 = 2.0 * t * a1 - a2 + c[2 * m];
    const double b0 = 2.0 * t * b1 - b2 + c[2 * m + 1];
    a2 = a1;
    a1 = a0;
    b2 = b1;
    b1 = b0;
  }
  return {t * a1 - a2 + c[0], t * b1 - b2 + c[1]};
}

// J1(z)/z from J1(z), regular at z = 0 (series below z = 1e-3).
double j1_over_z(double z, double j1) {
  if (z < 1e-3) return 0.5 - z * z / 16.0 + z * z * z * z / 384.0;
  return j1 / z;
}
double j1_over_z(double z) { return j1_over_z(z, z < 1e-3 ? 0.0 : bessel_j01(z).j1); }

// J0 and J1 at n points. The Clenshaw recurrences are latency-bound, so four
// independent ones are run interleaved (same arithmetic as bessel_j01).
void bessel_j01_many(const double* z, double* j0, double* j1, int n) {
  constexpr int kLanes = 4;
  const double* coefficients = bessel_table().c.data();
  int i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    bool tabulated = true;
    for (int l = 0; l < kLanes; ++l) tabulated = tabulated && z[i + l] < kTableEnd;
    if (!tabulated) {
      for (int l = 0; l < kLanes; ++l) {
        const BesselPair pair = bessel_j01(z[i + l]);
        j0[i + l] = pair.j0;
        j1[i + l] = pair.j1;
      }
      continue;
    }
    const double* c[kLanes];
    double t[kLanes], a1[kLanes] = {}, a2[kLanes] = {}, b1[kLanes] = {}, b2[kLanes] = {};
    for (int l = 0; l < kLanes; ++l) {
      const int iv = static_cast<int>(z[i + l] * kIntervalsPerUnit);
      t[l] = 2.0 * (z[i + l] * kIntervalsPerUnit - iv) - 1.0;
      c[l] = coefficients + static_cast<std::size_t>(iv * kCoefficients * 2);
    }
    for (int m = kChebDegree; m >= 1; --m) {
      for (int l = 0; l < kLanes; ++l) {
        const double a0 = 2.0 * t[l] * a1[l] - a2[l] + c[l][2 * m];
        const double b0 = 2.0 * t[l] * b1[l] - b2[l] + c[l][2 * m + 1];
        a2[l] = a1[l];
        a1[l] = a0;
        b2[l] = b1[l];
        b1[l] = b0;
      }
    }
    for (int l = 0; l < kLanes; ++l) {
      j0[i + l] = t[l] * a1[l] - a2[l] + c[l][0];
      j1[i + l] = t[l] * b1[l] - b2[l] + c[l][1];
    }
  }
  for (; i < n; ++i) {
    const BesselPair pair = bessel_j01(z[i]);
    j0[i] = pair.j0;
    j1[i] = pair.j1;
  }
}

// J1 alone at n points (the image rows need no J0): the same recurrence
// as bessel_j01 for J1, eight interleaved.
void bessel_j1_many(const double* z, double* j1, int n) {
  constexpr int kLanes = 8;
  const double* coefficients = bessel_table().c.data();
  int i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    bool tabulated = true;
    for (int l = 0; l < kLanes; ++l) tabulated = tabulated && z[i + l] < kTableEnd;
    if (!tabulated) {
      for (int l = 0; l < kLanes; ++l) j1[i + l] = bessel_j01(z[i + l]).j1;
      continue;
    }
    const double* c[kLanes];
    double t[kLanes], b1[kLanes] = {}, b2[kLanes] = {};
    for (int l = 0; l < kLanes; ++l) {
      const int iv = static_cast<int>(z[i + l] * kIntervalsPerUnit);
      t[l] = 2.0 * (z[i + l] * kIntervalsPerUnit - iv) - 1.0;
      c[l] = coefficients + static_cast<std::size_t>(iv * kCoefficients * 2 + 1);
    }
    for (int m = kChebDegree; m >= 1; --m) {
      for (int l = 0; l < kLanes; ++l) {
        const double b0 = 2.0 * t[l] * b1[l] - b2[l] + c[l][2 * m];
        b2[l] = b1[l];
        b1[l] = b0;
      }
    }
    for (int l = 0; l < kLanes; ++l) j1[i + l] = t[l] * b1[l] - b2[l] + c[l][0];
  }
  for (; i < n; ++i) j1[i] = bessel_j01(z[i]).j1;
}

// kernel_h0 at n radii r[i], through bessel_j01_many.
void kernel_h0_many(const CascadeGeometry& g, const double* r, Complex* out, int n) {
  constexpr int kBatch = 64;
  double z[kBatch], j0[kBatch], j1[kBatch];
  for (int start = 0; start < n; start += kBatch) {
    const int count = std::min(kBatch, n - start);
    for (int i = 0; i < count; ++i) z[i] = g.lambda * r[start + i];
    bessel_j01_many(z, j0, j1, count);
    for (int i = 0; i < count; ++i)
      out[start + i] = Complex(-g.lambda * j1[i], (g.k - g.nu) * j0[i]);
  }
}

// H(r) = (i k + d/dr) [e^{-i nu r} J0(lambda r)]: the pressure kernel of the
// half-plane solution, p_upper = (a + H * a) / beta.
// H without its phase: H(r) = e^{-i nu r} kernel_h0(r); node-to-node uses
// factor the phase as e^{-i nu x_j} e^{i nu x_i} to keep sincos out of loops.
Complex kernel_h0(const CascadeGeometry& g, double r) {
  const BesselPair j = bessel_j01(g.lambda * r);
  return Complex(-g.lambda * j.j1, (g.k - g.nu) * j.j0);
}

Complex kernel_h(const CascadeGeometry& g, double r) {
  return unit_phase(-g.nu * r) * kernel_h0(g, r);
}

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

// Points of [0, 2] where a(x) may jump: where the Mach waves from the
// leading and trailing edges strike a blade, followed through their
// reflections. An up-going wave leaving blade 0's upper surface at b strikes
// blade 1's lower surface at b - (e - beta d) (blade-1 chord coordinate); a
// down-going wave leaving the lower surface at b strikes blade -1's upper
// surface at b + (e + beta d). Each reflection moves the wave downstream,
// so the chains are finite. (The superposition of sheets also produces
// "apparent" jumps where a wave would pass through a blade; they cancel
// between images, so a is smooth there.)
std::vector<double> breakpoints(const CascadeGeometry& g, double merge) {
  std::vector<double> pts = {0.0, 2.0};
  auto insert = [&](double x) {
    for (double q : pts)
      if (std::abs(q - x) < merge) return;
    pts.push_back(x);
  };
  // start[0]: lower-surface wave at the leading edge; start[1]: upper at the TE.
  const std::array<std::pair<double, bool>, 2> starts = {{{0.0, false}, {2.0, true}}};
  for (auto [b, upper] : starts) {
    for (int hop = 0; hop < 10000; ++hop) {
      if (upper) {
        b -= g.delta_minus;
        if (!(b > merge && b < 2.0 - merge)) break;
      } else {
        b += g.delta_plus;
        if (!(b < 2.0 - merge)) break;
      }
      upper = !upper;
      insert(b);
    }
  }
  std::sort(pts.begin(), pts.end());
  return pts;
}

// Effective oscillation margin of the upstream image series: the terms
// behave like q^{-1/2} e^{i q theta_+-} (acoustic part, |theta| = resonance
// margin) plus a vortical part with ratio e^{-k d - i (sigma + k e)}. The
// window's shape is tuned to the smallest of these "distances from the
// non-oscillating, non-decaying case".
double image_margin(const CascadeGeometry& g) {
  auto wrap = [](double a) {
    a = std::fmod(a + kPi, 2.0 * kPi);
    if (a < 0) a += 2.0 * kPi;
    return a - kPi;
  };
  const double root = std::sqrt(std::max(0.0, g.e * g.e - g.beta * g.beta * g.d * g.d));
  const double th_p = wrap(-g.sigma - g.lambda * (g.mach * g.e - root));
  const double th_m = wrap(-g.sigma - g.lambda * (g.mach * g.e + root));
  const double vort = std::hypot(g.k * g.d, wrap(g.sigma + g.k * g.e));
  return std::min({std::abs(th_p), std::abs(th_m), vort});
}

// Modified Bessel I0 by its power series (z <= 40 here; converged to 1e-16).
double bessel_i0(double z) {
  const double q = 0.25 * z * z;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 200; ++k) {
    term *= q / (static_cast<double>(k) * k);
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return sum;
}

// Window weights W(q/N), q = 0..N, of the upstream image sum: W = 1 - F with
// F the normalised cumulative Kaiser-Bessel pulse I0(alpha sqrt(1 - u^2)),
// u = 2 q/N - 1 (W(0) = 1, W(1) = 0, C-infinity inside). A term
// e^{i q theta} is suppressed to about e^{-alpha} once N |theta| / 2 > alpha,
// so alpha = 0.4 N margin makes the windowed sum converge geometrically in
// N (e^{-0.4 N margin}) to the Abel (radiation-condition) value; alpha is
// capped where e^{-alpha} is below double precision.
std::vector<double> window_weights(int n, double margin) {
  std::vector<double> w(static_cast<std::size_t>(n) + 1, 0.0);
  if (n <= 0) return w;
  const double alpha = std::min(40.0, 0.4 * n * margin);
  const GaussRule& rule = gauss(8);
  std::vector<double> cum(static_cast<std::size_t>(n) + 1, 0.0);
  const double h = 2.0 / n;
  for (int q = 0; q < n; ++q) {
    const double a = -1.0 + q * h;
    double acc = 0.0;
    for (int m = 0; m < 8; ++m) {
      const double u = a + 0.5 * h * (1.0 + rule.t[m]);
      acc += 0.5 * h * rule.w[m] * bessel_i0(alpha * std::sqrt(std::max(0.0, 1.0 - u * u)));
    }
    cum[q + 1] = cum[q] + acc;
  }
  for (int q = 0; q <= n; ++q) w[q] = 1.0 - cum[q] / cum[n];
  w[0] = 1.0;
  w[n] = 0.0;
  return w;
}

using Row = Eigen::Matrix<Complex, 1, Eigen::Dynamic>;

// row += factor * (integral over 0 <= xi <= u of a(xi) F(xi) dxi), as node weights.
template <class F>
void add_integral(const Mesh& mesh, Row& row, double u, Complex factor, F&& f) {
  if (u <= 0.0) return;
  const int last = mesh.find_panel(u);
  const auto& panels = mesh.panels();
  const int p = mesh.p();
  for (int pi = 0; pi < last; ++pi) {
    const int first = panels[pi].first;
    for (int k = 0; k < p; ++k) row[first + k] += factor * mesh.w(first + k) * f(mesh.x(first + k));
  }
  const Panel& pn = panels[last];
  const double ub = std::min(u, pn.b);
  if (ub <= pn.a) return;
  const GaussRule& rule = mesh.rule();
  double lag[kMaxNodes];
  for (int m = 0; m < p; ++m) {
    const double t = 0.5 * (pn.a + ub) + 0.5 * (ub - pn.a) * rule.t[m];
    const Complex v = factor * (0.5 * (ub - pn.a) * rule.w[m]) * f(t);
    mesh.lagrange(last, t, lag);
    for (int k = 0; k < p; ++k) row[pn.first + k] += v * lag[k];
  }
}

void add_point(const Mesh& mesh, Row& row, double u, Complex factor) {
  if (u <= 0.0 || u >= mesh.end()) return;
  const int pi = mesh.find_panel(u);
  double lag[kMaxNodes];
  mesh.lagrange(pi, u, lag);
  for (int k = 0; k < mesh.p(); ++k) row[mesh.panels()[pi].first + k] += factor * lag[k];
}

double scaled_panel_length(const CascadeGeometry& g, double h0) {
  const double omega_max = g.nu + g.lambda;
  return h0 / std::max(1.0, omega_max / 3.0);
}

// ---------------------------------------------------------------------------
// Far upstream images by a contour integral (docs/theory/adamczyk-goldstein.md,
// section 2, "Far images"). Sheet -q's downwash on blade 0 is the inverse
// Laplace transform of abar(s) e^{-beta q d S(s)} e^{s q e}, with the sheet's
// whole downwash (blade and wake) abar = beta S pbar / (s + i k) in terms of
// its blade pressure p. Summed over q > Q0 the images form the geometric
// series z^{Q0+1} / (1 - z), z = e^{-i sigma + s e - beta d S}. Outside the
// band |Im s + nu| < omega* the Bromwich line can be moved to Re s -> -inf
// (no singularities there; the integrand decays like
// e^{Re s ((Q0+1) delta_minus + x - xi)}), so the contour is a short vertical
// segment right of the band's singularities plus two horizontal rays.

// S(s) = sqrt((s + i nu)^2 + lambda^2), the branch ~ s + i nu for Re s -> +inf,
// cuts running left from s = i(-nu +- lambda) (clear of the contour).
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

Complex root_s(const CascadeGeometry& g, Complex s) {
  const Complex a = s + Complex(0.0, g.nu);
  return principal_sqrt(a + Complex(0.0, g.lambda)) * principal_sqrt(a - Complex(0.0, g.lambda));
}

// z^n, n >= 1, by binary powering.
inline Complex integer_power(Complex z, int n) {
  Complex result(1.0, 0.0);
  for (; n > 0; n >>= 1, z *= z)
    if (n & 1) result *= z;
  return result;
}

// Geometric grading toward both ends of [a, b] (near-singular corners).
void graded_panels(double a, double b, int levels, bool grade_a, bool grade_b,
                   std::vector<std::pair<double, double>>& out) {
  std::vector<double> cuts = {0.0, 1.0};
  double f = 0.5;
  for (int l = 0; l < levels; ++l, f *= 0.5) {
    if (grade_a) cuts.push_back(f * (grade_b ? 0.5 : 1.0));
    if (grade_b) cuts.push_back(1.0 - f * (grade_a ? 0.5 : 1.0));
  }
  if (grade_a && grade_b) cuts.push_back(0.5);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    out.push_back({a + (b - a) * cuts[i], a + (b - a) * cuts[i + 1]});
}

// Q0 + 1: the first upstream image left to the contour, the smallest with
// (Q0 + 1)(e - beta d) >= 2 + far_decay (its Mach lines strike upstream of the LE).
int first_far_image(const CascadeGeometry& g, const Resolution& res) {
  return std::max(1, static_cast<int>(std::ceil((2.0 + res.far_decay) / g.delta_minus - 1e-12)));
}

// Samples of the far kernel on r in [-2, 2]: enough for its oscillation
// (wavenumbers up to nu + omega*) over the length 4 and for its nearest
// singularity, at distance `rate` beyond r = -2 (Bernstein ellipse).
int far_kernel_points(const CascadeGeometry& g, const Resolution& res) {
  const double rate = first_far_image(g, res) * g.delta_minus - 2.0;
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double w_max = g.nu + g.lambda * g.e / root;
  const double bernstein = 1.0 + 0.5 * rate + std::sqrt(rate + 0.25 * rate * rate);
  return std::clamp(static_cast<int>(std::ceil(2.0 * w_max + 36.0 / std::log(bernstein))), 12, 96);
}

// Cascade poles z = 1 near the band, for the phase g.sigma: they solve
// beta d S = s e - i sigma_m, sigma_m = sigma + 2 pi m; squared,
// A s^2 + B s + C = 0. Those inside the band either sit on the axis (cut-on;
// the radiation condition puts them left of the contour) or at Re s > 0
// (cut-off; right of it).
std::vector<Complex> cascade_poles(const CascadeGeometry& g) {
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double omega_star = g.lambda * g.e / root;
  const double eps_max = g.lambda * g.beta * g.d / root;
  const double lo_band = -g.nu - omega_star, hi_band = -g.nu + omega_star;
  const Complex minus_i_sigma(0.0, -g.sigma);
  std::vector<Complex> poles;
  const double bd2 = g.beta * g.beta * g.d * g.d;
  const double a = bd2 - g.e * g.e;
  const double lo_w = lo_band - 2.0 * eps_max, hi_w = hi_band + 2.0 * eps_max;
  // Im s of a root lies between 0 and 2 (nu bd2 + e sigma_m) / |a|, so only
  // sigma_m up to about |a| (|lo_w| + |hi_w|) / e matter.
  const double span = (std::abs(a) * (std::abs(lo_w) + std::abs(hi_w)) + g.nu * bd2) / g.e;
  const int m_hi = static_cast<int>(std::ceil((span + std::abs(g.sigma)) / (2.0 * kPi))) + 3;
  for (int m = -m_hi; m <= m_hi; ++m) {
    const double sm = g.sigma + 2.0 * kPi * m;
    const Complex b(0.0, 2.0 * (g.nu * bd2 + g.e * sm));
    const double c = sm * sm - g.d * g.d * g.k * g.k * g.mach * g.mach;
    const Complex disc = std::sqrt(b * b - 4.0 * a * c);
    for (double sign : {-1.0, 1.0}) {
      const Complex root_m = (-b + sign * disc) / (2.0 * a);
      if (root_m.imag() < lo_w || root_m.imag() > hi_w) continue;
      const Complex log_z = minus_i_sigma + root_m * g.e - g.beta * g.d * root_s(g, root_m);
      if (std::abs(std::exp(log_z) - 1.0) > 1e-6) continue;  // root of the other branch
      poles.push_back(root_m);
    }
  }
  return poles;
}

// Where the contour runs: the vertical segment's Re s and the two corner
// crossings (centre and direction of travel).
struct ContourShape {
  double eps = 0.0;
  Complex c_lo, d_lo, c_hi, d_hi;
  bool operator==(const ContourShape&) const = default;
};

ContourShape contour_shape(const CascadeGeometry& g, const std::vector<Complex>& poles,
                           double eps_fraction = 0.5) {
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double omega_star = g.lambda * g.e / root;
  const double eps_max = g.lambda * g.beta * g.d / root;
  const double lo_band = -g.nu - omega_star, hi_band = -g.nu + omega_star;
  ContourShape shape;
  // Right-type poles (Re s > 0) inside the central region must stay right of
  // the vertical segment: it runs halfway between them and the axis (at most
  // eps_max / 2, where |z| = 1 at the band's centre).
  double eps = eps_fraction * eps_max;
  for (int pass = 0; pass < 4; ++pass)
    for (Complex pl : poles) {
      const double x = pl.real(), y = pl.imag();
      if (x > 1e-9 && x < y - lo_band + 1e-12 && x < hi_band - y + 1e-12)
        eps = std::min(eps, 0.5 * x);
    }
  shape.eps = eps;
  // Corner crossings. Near a resonance two poles approach each corner
  // s* = i omega_+-; the contour must pass between them, the right-type one
  // (Re s > 0, or on the axis outside the band) to its right. It crosses at
  // their midpoint, perpendicular to the line joining them; with no such
  // pair close by, at s* at 45 degrees.
  auto crossing = [&](double w0, bool upper, Complex& centre, Complex& dir) {
    centre = Complex(0.0, w0);
    dir = upper ? Complex(-1.0, 1.0) / std::sqrt(2.0) : Complex(1.0, 1.0) / std::sqrt(2.0);
    const Complex* right = nullptr;
    const Complex* left = nullptr;
    double dr = 1e300, dl = 1e300;
    for (const Complex& pl : poles) {
      const double dist = std::abs(pl - centre);
      if (dist > 2.0 * eps) continue;
      const bool outside = upper ? pl.imag() > w0 : pl.imag() < w0;
      const bool right_type = pl.real() > 1e-9 || (std::abs(pl.real()) <= 1e-9 && outside);
      if (right_type && dist < dr) dr = dist, right = &pl;
      if (!right_type && dist < dl) dl = dist, left = &pl;
    }
    if (right == nullptr || left == nullptr) return;
    // Travel direction with `right` on the right: sep rotated by +90 degrees.
    // It must still head away from the band (left at the upper corner, right
    // at the lower); otherwise keep the 45-degree crossing through s*.
    const Complex sep = *right - *left;
    const Complex through = Complex(0.0, 1.0) * sep / std::abs(sep);
    if (upper ? through.real() >= 0.0 : through.real() <= 0.0) return;
    centre = 0.5 * (*right + *left);
    dir = through;
  };
  crossing(lo_band, false, shape.c_lo, shape.d_lo);
  crossing(hi_band, true, shape.c_hi, shape.d_hi);
  return shape;
}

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

FarContour far_contour(const CascadeGeometry& g, const Resolution& res,
                       const std::vector<Complex>& poles, double eps_fraction = 0.5) {
  FarContour out;
  const double dm = g.delta_minus;
  out.first_far = first_far_image(g, res);
  const double rate = out.first_far * dm - 2.0;  // slowest decay along the rays
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double omega_star = g.lambda * g.e / root;
  const double lo_band = -g.nu - omega_star, hi_band = -g.nu + omega_star;
  out.shape = contour_shape(g, poles, eps_fraction);
  const double eps = out.shape.eps;

  // Points near which the integrand is nearly singular: branch points,
  // vortical pole, cascade poles.
  std::vector<Complex> singular = {Complex(0.0, -g.nu - g.lambda), Complex(0.0, -g.k),
                                   Complex(0.0, -g.nu + g.lambda)};
  singular.insert(singular.end(), poles.begin(), poles.end());

  const GaussRule& rule = gauss(res.contour_nodes);
  const int n = res.contour_nodes;
  const Complex inv_2pi_i = 1.0 / Complex(0.0, 2.0 * kPi);
  auto add_panel = [&](Complex a, Complex b, int kind) {
    const Complex half = 0.5 * (b - a), mid = 0.5 * (a + b);
    out.panel_mid.push_back(mid);
    out.panel_half.push_back(half);
    out.panel_reach.push_back(kRho * std::abs(half));
    for (int m = 0; m < n; ++m) {
      const Complex s = mid + half * rule.t[m];
      const Complex big_s = root_s(g, s);
      const Complex log_zeta = s * g.e - g.beta * g.d * big_s;
      out.s.push_back(s);
      out.ds.push_back(half * rule.w[m]);
      const Complex zeta = exp_finite(log_zeta);
      out.zeta.push_back(zeta);
      out.weight.push_back(inv_2pi_i * half * rule.w[m] * g.beta * big_s / (s + Complex(0.0, g.k)) *
                           integer_power(zeta, out.first_far));
      out.kind.push_back(kind);
    }
  };
  // A straight piece a -> b, split where singular points project onto it and
  // graded geometrically toward each split down to the point's distance.
  auto add_segment = [&](Complex a, Complex b, int kind) {
    const double len = std::abs(b - a);
    if (len <= 1e-14) return;
    const Complex dir = (b - a) / len;
    std::vector<std::pair<double, double>> cuts = {{0.0, 1e300}, {len, 1e300}};
    for (Complex p : singular) {
      const Complex rel = (p - a) * std::conj(dir);
      double u = rel.real(), dist = std::abs(rel.imag());
      if (u < 0.0) {
        dist = std::abs(p - a);
        u = 0.0;
      } else if (u > len) {
        dist = std::abs(p - b);
        u = len;
      }
      if (dist < len) cuts.push_back({u, std::max(dist, 1e-6 * len)});
    }
    std::sort(cuts.begin(), cuts.end());
    // Merge coincident cuts, keeping the smaller scale.
    std::vector<std::pair<double, double>> merged;
    for (auto c : cuts) {
      if (!merged.empty() && c.first - merged.back().first < 1e-12 * len)
        merged.back().second = std::min(merged.back().second, c.second);
      else
        merged.push_back(c);
    }
    for (std::size_t i = 0; i + 1 < merged.size(); ++i) {
      const double ua = merged[i].first, ub = merged[i + 1].first, mid = 0.5 * (ua + ub);
      const double hl = 0.5 * (ub - ua);
      auto depth = [&](double scale) {
        return scale >= 1e299
                   ? 0
                   : std::clamp(static_cast<int>(std::ceil(std::log2(hl / scale))), 0, 40);
      };
      std::vector<std::pair<double, double>> sub;
      const int la = depth(merged[i].second), lb = depth(merged[i + 1].second);
      graded_panels(ua, mid, la, la > 0, false, sub);
      graded_panels(mid, ub, lb, false, lb > 0, sub);
      // e^{s r}, |r| <= 2, turns by 2 |ds| along a panel: long panels are
      // split so that it turns by at most kMaxContourTurn (a contour with few
      // singular points to split it, like the shared one of a near-sonic
      // strip at high k, has segments tens of units long).
      for (auto [x0, x1] : sub) {
        const int pieces =
            std::max(1, static_cast<int>(std::ceil(2.0 * (x1 - x0) / kMaxContourTurn)));
        for (int q = 0; q < pieces; ++q)
          add_panel(a + (x0 + (x1 - x0) * q / pieces) * dir,
                    a + (x0 + (x1 - x0) * (q + 1) / pieces) * dir, kind);
      }
    }
  };
  const ContourShape& sh = out.shape;
  const Complex v0(eps, lo_band + eps), v1(eps, hi_band - eps);
  const Complex l0(-eps, lo_band - eps), u0(-eps, hi_band + eps);
  // Lower ray (-inf -> l0), lower crossing, vertical, upper crossing, upper ray (u0 -> -inf).
  const double big_t = 1.0 / rate;
  auto add_ray = [&](Complex start, bool leftward) {
    // Geometric panels from t = big_t until e^{-rate t} is negligible.
    if (leftward) {
      add_segment(start, start - big_t, 1);
      for (double a = big_t; a * rate < 38.0; a *= 2.0) add_panel(start - a, start - 2.0 * a, 1);
    } else {
      for (double a = big_t; a * rate < 38.0; a *= 2.0) add_panel(start - 2.0 * a, start - a, 2);
      add_segment(start - big_t, start, 2);
    }
  };
  add_ray(l0, false);
  add_segment(l0, sh.c_lo - eps * sh.d_lo, 3);
  add_segment(sh.c_lo - eps * sh.d_lo, sh.c_lo + eps * sh.d_lo, 3);
  add_segment(sh.c_lo + eps * sh.d_lo, v0, 3);
  add_segment(v0, v1, 0);
  add_segment(v1, sh.c_hi - eps * sh.d_hi, 3);
  add_segment(sh.c_hi - eps * sh.d_hi, sh.c_hi + eps * sh.d_hi, 3);
  add_segment(sh.c_hi + eps * sh.d_hi, u0, 3);
  add_ray(u0, true);
  return out;
}

// Corners of the contour of `shape`, the rays cut off at Re s = -far.
std::vector<Complex> contour_corners(const CascadeGeometry& g, const ContourShape& shape,
                                     double far) {
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double omega_star = g.lambda * g.e / root;
  const double lo_band = -g.nu - omega_star, hi_band = -g.nu + omega_star;
  const double eps = shape.eps;
  return {Complex(-far, lo_band - eps),  Complex(-eps, lo_band - eps),
          shape.c_lo - eps * shape.d_lo, shape.c_lo + eps * shape.d_lo,
          Complex(eps, lo_band + eps),   Complex(eps, hi_band - eps),
          shape.c_hi - eps * shape.d_hi, shape.c_hi + eps * shape.d_hi,
          Complex(-eps, hi_band + eps),  Complex(-far, hi_band + eps)};
}

// Winding number of the closed polygon `loop` about p.
int winding_number(const std::vector<Complex>& loop, Complex p) {
  double turn = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    turn += std::arg((loop[(i + 1) % loop.size()] - p) / (loop[i] - p));
  return static_cast<int>(std::lround(turn / (2.0 * kPi)));
}

// Whether a pole lies between the contours of shapes `a` and `b`: the
// winding number about it of the closed polygon a, then b reversed.
bool pole_between(const CascadeGeometry& g, const ContourShape& a, const ContourShape& b,
                  const std::vector<Complex>& poles) {
  if (a == b) return false;
  double far = 1.0;
  for (const Complex& p : poles) far = std::max(far, 2.0 * std::abs(p));
  std::vector<Complex> loop = contour_corners(g, a, far);
  const std::vector<Complex> back = contour_corners(g, b, far);
  loop.insert(loop.end(), back.rbegin(), back.rend());
  for (const Complex& p : poles)
    if (winding_number(loop, p) != 0) return true;
  return false;
}

// Whether the phase-free contour (built without any cascade pole) serves a
// phase whose poles are `poles`: no pole lies between it and the contour
// built for that phase (the integrals are then equal, by Cauchy), and every
// pole is outside each Gauss panel's Bernstein ellipse of parameter 4. (With
// 3, the first rungs of the ladder differed from the phase's own graded
// contour by up to 1.2e-6 on a grid of 4000 cases; with 4, by 5e-9.)
bool generic_contour_serves(const CascadeGeometry& g, const FarContour& generic,
                            const std::vector<Complex>& poles) {
  if (poles.empty()) return true;
  const ContourShape own = contour_shape(g, poles);
  if (pole_between(g, generic.shape, own, poles)) return false;
  for (std::size_t i = 0; i < generic.panel_mid.size(); ++i) {
    const Complex mid = generic.panel_mid[i], half = generic.panel_half[i];
    const double reach = generic.panel_reach[i];
    for (const Complex& p : poles) {
      const Complex d = p - mid;
      if (std::abs(d.real()) >= reach || std::abs(d.imag()) >= reach) continue;
      const Complex t = d / half;
      const Complex r = std::sqrt(t - 1.0) * std::sqrt(t + 1.0);
      if (std::abs(t + r) < kRho && std::abs(t - r) < kRho) return false;
    }
  }
  return true;
}

// A phase whose cascade poles keep the pole-free contour from serving it
// (generic_contour_serves) can still use it and its exponentials, with one
// correction term per pole p: K_own(r) = K_generic(r) + sum_p D_p e^{p r}.
// Near p the integrand is A_p e^{s r} / (s - p), with
//   A_p = (1 / 2 pi i) beta S / (s + i k) / (-(e - beta d S'(p))),  S' = (s + i nu) / S
// (at the pole e^{-i sigma} zeta = 1, so the phase factors are 1). Subtracting
// A_p e^{p r} / (s - p) leaves an integrand the Gauss panels integrate as
// well as if p were far away; the subtracted part is integrated exactly,
// panel by panel (log((b - p)/(a - p))), minus what the panels' Gauss rule
// makes of it. False (build the phase's own contour) when a pole lies
// between the two contours (its residue can dwarf the integral), on a panel,
// or close to another pole (near resonance, where they meet in a branch
// point), or when the shared segment runs right of the phase's own.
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

bool pole_corrections(const CascadeGeometry& g, const FarContour& generic,
                      const std::vector<Complex>& poles, std::vector<Complex>& coefficient) {
  coefficient.assign(poles.size(), Complex(0.0, 0.0));
  const ContourShape own = contour_shape(g, poles);
  // The integrand grows like e^{Re s (Q0 e + r)} to the right: a shared
  // segment right of the phase's own would lose the digits the phase's
  // poles made it keep (near-sonic strips at high k: K_far wrong by 1e6).
  if (generic.shape.eps > own.eps) return false;
  // A pole between the two contours would need its residue, which can be
  // far larger than the integral (e^{2 Re p} with Re p = 13 on a near-sonic
  // strip): the phase's own contour is used instead.
  if (pole_between(g, generic.shape, own, poles)) return false;
  const Complex two_pi_i(0.0, 2.0 * kPi);
  const std::size_t per_panel = generic.s.size() / generic.panel_mid.size();
  for (std::size_t q = 0; q < poles.size(); ++q) {
    const Complex p = poles[q];
    Complex bracket(0.0, 0.0);
    bool near = false;
    for (std::size_t i = 0; i < generic.panel_mid.size(); ++i) {
      const Complex mid = generic.panel_mid[i], half = generic.panel_half[i];
      const Complex t = (p - mid) / half;  // the pole in the panel's [-1, 1] coordinate
      // Outside the Bernstein ellipse of parameter 8 the Gauss rule's error
      // is below 1e-14: no correction (which would be rounding noise times
      // e^{p r}).
      if (std::abs(t.real()) > 8.0 || std::abs(t.imag()) > 8.0) continue;
      const Complex r = std::sqrt(t - 1.0) * std::sqrt(t + 1.0);
      if (std::abs(t + r) >= 8.0 && std::abs(t - r) >= 8.0) continue;
      if (std::abs(t.imag()) < 1e-9 && std::abs(t.real()) <= 1.0) return false;
      Complex quadrature(0.0, 0.0);
      for (std::size_t n = i * per_panel; n < (i + 1) * per_panel; ++n)
        quadrature += generic.ds[n] / (generic.s[n] - p);
      bracket += std::log((t - 1.0) / (t + 1.0)) - quadrature;
      near = true;
    }
    if (!near) continue;
    for (std::size_t o = 0; o < q; ++o)
      if (std::abs(poles[o] - p) < 1e-3 * std::max(1.0, std::abs(p))) return false;
    // The term is A_p e^{p r}; a pole near a panel lies within a few panel
    // lengths of the contour, where e^{s r} is of the integrand's size.
    const Complex big_s = root_s(g, p);
    const Complex slope = g.e - g.beta * g.d * (p + Complex(0.0, g.nu)) / big_s;
    const Complex a_p = g.beta * big_s / (p + Complex(0.0, g.k)) / (-slope) / two_pi_i;
    coefficient[q] = a_p * bracket;
  }
  return true;
}

// Kernel weights of the contour nodes at phase sigma.
void phase_weights(const FarContour& contour, double sigma, std::vector<Complex>& out) {
  const Complex turn = unit_phase(-sigma);
  const Complex lead = unit_phase(-static_cast<double>(contour.first_far) * sigma);
  out.resize(contour.s.size());
  for (std::size_t i = 0; i < contour.s.size(); ++i)
    out[i] = lead * contour.weight[i] / (1.0 - turn * contour.zeta[i]);
}
// e^{s_n r_c} for every node n and sample point r_c (rows c). The sample
// points come in pairs r, -r (c and nc - 1 - c): e^{-s r} is the reciprocal.
// As in exponential_sums, e^{s r} = e^{Re s r} e^{i Im s r} with the factor
// that a piece of the contour shares (Re s on the vertical segment, Im s on
// a ray) computed once per sample, and e^{-s r} from the same two factors.
Eigen::MatrixXcd exponential_table(const FarContour& contour, const std::vector<double>& rc) {
  const int nc = static_cast<int>(rc.size());
  const int half = (nc + 1) / 2;
  const Eigen::Index nodes = static_cast<Eigen::Index>(contour.s.size());
  Eigen::MatrixXcd table(nc, nodes);
  std::vector<double> vertical_grow(static_cast<std::size_t>(half));
  for (int c = 0; c < half; ++c) vertical_grow[c] = std::exp(contour.shape.eps * rc[c]);
  std::vector<Complex> ray_turn(static_cast<std::size_t>(half));
  double ray_im = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index i = 0; i < nodes; ++i) {
    const std::size_t n = static_cast<std::size_t>(i);
    const Complex s = contour.s[n];
    const int kind = contour.kind[n];
    if ((kind == 1 || kind == 2) && s.imag() != ray_im) {
      ray_im = s.imag();
      for (int c = 0; c < half; ++c) ray_turn[c] = unit_phase(ray_im * rc[c]);
    }
    for (int c = 0; c < half; ++c) {
      double grow;
      Complex turn;
      if (kind == 0) {
        grow = vertical_grow[c];
        turn = unit_phase(s.imag() * rc[c]);
      } else if (kind == 3) {
        grow = std::exp(s.real() * rc[c]);
        turn = unit_phase(s.imag() * rc[c]);
      } else {
        grow = std::exp(s.real() * rc[c]);
        turn = ray_turn[c];
      }
      table(c, i) = grow * turn;
      table(nc - 1 - c, i) = std::conj(turn) / grow;
    }
  }
  return table;
}

// K_far(r_c) = sum_n weight_n e^{s_n r_c} for a contour used once. On the
// vertical segment Re s is fixed, on each ray Im s is, so one factor is
// shared and the other is a real exponential or a sincos; e^{-s r} is the
// conjugate (vertical segment) or reciprocal of e^{s r}.
Eigen::VectorXcd exponential_sums(const FarContour& contour, const std::vector<Complex>& weight,
                                  const std::vector<double>& rc) {
  const int nc = static_cast<int>(rc.size());
  Eigen::VectorXcd kc(nc);
  for (int c = 0; c < (nc + 1) / 2; ++c) {
    const int mirror = nc - 1 - c;
    Complex vertical[2] = {}, general[2] = {}, ray_sum[2][2] = {};
    double ray_im[2] = {0.0, 0.0};
    for (std::size_t n = 0; n < contour.s.size(); ++n) {
      const Complex s = contour.s[n], w = weight[n];
      const int kind = contour.kind[n];
      if (kind == 0) {
        const Complex e = unit_phase(s.imag() * rc[c]);
        vertical[0] += w * e;
        vertical[1] += w * std::conj(e);
      } else if (kind == 3) {
        const Complex e = exp_finite(s * rc[c]);
        general[0] += w * e;
        general[1] += w / e;
      } else {
        const double e = std::exp(s.real() * rc[c]);
        ray_sum[kind - 1][0] += w * e;
        ray_sum[kind - 1][1] += w / e;
        ray_im[kind - 1] = s.imag();
      }
    }
    for (int side = 0; side < (c == mirror ? 1 : 2); ++side) {
      const double r = side == 0 ? rc[c] : -rc[c];
      kc[side == 0 ? c : mirror] = general[side] +
                                   std::exp(contour.shape.eps * r) * vertical[side] +
                                   unit_phase(ray_im[0] * r) * ray_sum[0][side] +
                                   unit_phase(ray_im[1] * r) * ray_sum[1][side];
    }
  }
  return kc;
}

// Solves a x = b (b: one column per right-hand side) by LU with partial
// pivoting, overwriting a and b with the solution (dense_kernels.hpp).
void solve_in_place(Eigen::MatrixXcd& a, Eigen::MatrixXcd& b) {
  if (!dense::solve(a, b))
    throw ConvergenceError("adamczyk_goldstein: singular or non-finite collocation system");
}

// c = alpha a b (+ c when accumulate) for column-major blocks (unit inner stride).
template <class A, class B, class C>
void multiply_add(Complex alpha, const A& a, const B& b, bool accumulate, C&& c) {
  dense::multiply(static_cast<int>(a.rows()), static_cast<int>(b.cols()),
                  static_cast<int>(a.cols()), alpha, a.data(), static_cast<int>(a.outerStride()),
                  b.data(), static_cast<int>(b.outerStride()), accumulate, c.data(),
                  static_cast<int>(c.outerStride()));
}

// target.leftCols(source.cols()) += factor * source, same row count
// (Eigen's expression for a complex scalar times a complex matrix was five
// times slower than this loop here).
void add_scaled(Eigen::MatrixXcd& target, Complex factor, const Eigen::MatrixXcd& source) {
  dense::add_scaled(target.data(), factor, source.data(), static_cast<std::size_t>(source.size()));
}

// Blade pressure from the emitted downwash, p = (a + H * a) / beta, as a
// matrix on the blade nodes (Nystrom on full panels, Lagrange on the partial one).
Eigen::MatrixXcd pressure_matrix(const CascadeGeometry& g, const Mesh& mesh) {
  const int nb = mesh.n_blade(), p = mesh.p();
  Eigen::MatrixXcd to_p = Eigen::MatrixXcd::Identity(nb, nb);
  std::vector<Complex> phase_in(nb);
  for (int j = 0; j < nb; ++j) phase_in[j] = mesh.w(j) * unit_phase(g.nu * mesh.x(j));
  const GaussRule& rule = mesh.rule();
  double lag[kMaxNodes];
  std::vector<double> radius(nb);
  std::vector<Complex> kernel(nb);
  for (int i = 0; i < nb; ++i) {
    const double xi = mesh.x(i);
    const Complex phase_out = unit_phase(-g.nu * xi);
    const int last = mesh.find_panel(xi);
    const Panel& pn = mesh.panels()[last];
    for (int j = 0; j < pn.first; ++j) radius[j] = xi - mesh.x(j);
    kernel_h0_many(g, radius.data(), kernel.data(), pn.first);
    for (int j = 0; j < pn.first; ++j) to_p(i, j) += phase_out * phase_in[j] * kernel[j];
    for (int m = 0; m < p; ++m) {
      const double t = 0.5 * (pn.a + xi) + 0.5 * (xi - pn.a) * rule.t[m];
      const Complex v = 0.5 * (xi - pn.a) * rule.w[m] * kernel_h(g, xi - t);
      mesh.lagrange(last, t, lag);
      for (int k = 0; k < p; ++k) to_p(i, pn.first + k) += v * lag[k];
    }
  }
  return to_p / g.beta;
}

// Everything of one solve that does not depend on the interblade phase: the
// mesh, the pressure matrix, and per blade image its influence matrix (wake
// response included). The 28 phases of a strip share it.
// The solve is posed for the blade pressure p (the emitted downwash is
// a = P^{-1} p): (P^{-1} + sum_n e^{i n sigma} T_n P^{-1} + K_far) p = w, so
// that every product with P is phase-free and done once.
struct SigmaFree {
  explicit SigmaFree(Mesh m) : mesh(std::move(m)) {}
  Mesh mesh;
  Eigen::MatrixXcd to_p;    // P: p = P a on the blade nodes
  Eigen::MatrixXcd from_p;  // P^{-1} (not for the isolated plate)
  // Per image n: its rows (downwash on blade 0 per unit sheet downwash at
  // the mesh nodes it reaches), without e^{i n sigma}.
  struct Image {
    int n;
    Eigen::MatrixXcd rows;       // nb x (nodes reached)
    Eigen::MatrixXcd influence;  // rows * response: T_n P^{-1}, made at the first phase
  };
  std::vector<Image> images;
  Eigen::MatrixXcd response;  // sheet downwash at all nodes per unit blade pressure
  // Far kernel (contour only): sample points r_c on [-2, 2]; w_j K_far(x_i - x_j)
  // is its Chebyshev series summed at each node pair.
  std::vector<double> far_r;
  Eigen::MatrixXd far_cos;    // cos(m theta_c): Chebyshev series from the samples
  std::vector<double> far_u;  // (x_i - x_j) / 2 for the pairs i >= j, column by column
  std::vector<double> far_w;  // 2 u^2 - 1 of those pairs
  // The contour built without cascade poles, which serves every phase whose
  // poles keep clear of it, and e^{s_n r_c} at its nodes (rows: samples r_c);
  // made when a phase first uses them.
  std::optional<FarContour> generic;
  Eigen::MatrixXcd far_exp;
};

// Chebyshev points of [-2, 2] (the far kernel's samples), the cosines that
// give its Chebyshev series from them, and every node pair's (x_i - x_j) / 2.
void far_kernel_samples(const Mesh& mesh, int nc, SigmaFree& out) {
  const int nb = mesh.n_blade();
  out.far_r.resize(nc);
  out.far_cos.resize(nc, nc);
  // cos(m theta_c) = cos(pi j / (2 nc)) with j = m (2c + 1) mod 4 nc: 4 nc
  // cosines instead of nc^2.
  std::vector<double> cosines(static_cast<std::size_t>(4 * nc));
  for (int j = 0; j < 4 * nc; ++j) cosines[j] = std::cos(kPi * j / (2.0 * nc));
  for (int c = 0; c < nc; ++c) {
    out.far_r[c] = 2.0 * cosines[2 * c + 1];
    for (int m = 0; m < nc; ++m) out.far_cos(m, c) = cosines[(m * (2 * c + 1)) % (4 * nc)];
  }
  for (int c = 0; c < nc / 2; ++c) out.far_r[nc - 1 - c] = -out.far_r[c];
  if (nc % 2 == 1) out.far_r[nc / 2] = 0.0;
  out.far_u.clear();
  for (int j = 0; j < nb; ++j)
    for (int i = j; i < nb; ++i) out.far_u.push_back(0.5 * (mesh.x(i) - mesh.x(j)));
  out.far_w.resize(out.far_u.size());
  for (std::size_t q = 0; q < out.far_u.size(); ++q)
    out.far_w[q] = 2.0 * out.far_u[q] * out.far_u[q] - 1.0;
}

// w_j K_far(x_i - x_j) from the samples kc through the Chebyshev series
// K_far(r) = sum_m a_m T_m(r / 2), the Chebyshev interpolant of the samples,
// summed at each pair i >= j only. With u = r / 2 and w = 2 u^2 - 1, the even terms
// are sum a_2l T_l(w) and the odd ones u sum a_2l+1 V_l(w) (T_2l+1(u) = u V_l(w),
// V the third-kind polynomials); K_far(-r) flips the sign of the odd part, so
// one pair gives both entries (i, j) and (j, i), at half the work of summing
// every pair in full. The pairs form the inner, vectorisable loop.
void far_kernel_by_series(const SigmaFree& parts, const Mesh& mesh, const Eigen::VectorXcd& kc,
                          Eigen::MatrixXcd& k_far) {
  const int nc = static_cast<int>(kc.size());
  const Eigen::VectorXcd a = parts.far_cos * kc * (2.0 / nc);  // a_0 doubled here
  const std::size_t pairs = parts.far_u.size();
  thread_local std::vector<double> a_re, a_im, even_re, even_im, odd_re, odd_im;
  a_re.resize(nc);
  a_im.resize(nc);
  for (int m = 0; m < nc; ++m) {
    a_re[m] = a[m].real();
    a_im[m] = a[m].imag();
  }
  even_re.resize(pairs);
  even_im.resize(pairs);
  odd_re.resize(pairs);
  odd_im.resize(pairs);
  dense::chebyshev_pairs(a_re.data(), a_im.data(), nc, parts.far_w.data(), pairs, even_re.data(),
                         even_im.data(), odd_re.data(), odd_im.data());
  const int nb = mesh.n_blade();
  std::size_t q = 0;
  for (int j = 0; j < nb; ++j)
    for (int i = j; i < nb; ++i, ++q) {
      const double u = parts.far_u[q];
      const Complex even(even_re[q], even_im[q]);
      const Complex odd(u * odd_re[q], u * odd_im[q]);
      k_far(i, j) = mesh.w(j) * (even + odd);
      if (i != j) k_far(j, i) = mesh.w(i) * (even - odd);
    }
}

// The inverse of P. P is block lower triangular with p x p diagonal blocks
// (the pressure at a node depends on the downwash upstream of it and on its
// own panel's), and so is its inverse: block forward substitution,
// X_II = P_II^{-1} (E_I - P_I,<I X_<I), costs a quarter of an LU with nb
// right-hand sides.
Eigen::MatrixXcd block_lower_inverse(const Eigen::MatrixXcd& to_p, int p) {
  const int nb = static_cast<int>(to_p.rows());
  Eigen::MatrixXcd inverse = Eigen::MatrixXcd::Zero(nb, nb);
  for (int start = 0; start < nb; start += p) {
    const int width = start + p;
    Eigen::MatrixXcd rhs = Eigen::MatrixXcd::Zero(p, width);
    rhs.rightCols(p).setIdentity();
    if (start > 0)
      multiply_add(-1.0, to_p.block(start, 0, p, start), inverse.topLeftCorner(start, start), false,
                   rhs.leftCols(start));
    Eigen::MatrixXcd diagonal = to_p.block(start, start, p, p);
    solve_in_place(diagonal, rhs);
    inverse.block(start, 0, p, width) = rhs;
  }
  return inverse;
}

std::shared_ptr<SigmaFree> build_sigma_free(const CascadeGeometry& g, const Resolution& res,
                                            bool isolated) {
  const double h = scaled_panel_length(g, res.max_panel_length);
  const bool contour = res.image_sum == ImageSum::contour;
  // Windowed: images 1..N-1; contour: images 1..Q0 in full, the rest on the contour.
  const int n_img = isolated ? 0 : (contour ? first_far_image(g, res) : res.images);
  // Sheet -q is needed on blade 0 up to x = 2 + q delta_minus.
  const int deepest = contour ? n_img - 1 : n_img;
  const double wake_end = isolated ? 2.0 : 2.0 + deepest * g.delta_minus + 1e-9;
  auto out = std::make_shared<SigmaFree>(
      Mesh(isolated ? std::vector<double>{0.0, 2.0} : breakpoints(g, 1e-9), h, wake_end,
           res.nodes_per_panel));
  const Mesh& mesh = out->mesh;
  const int nb = mesh.n_blade(), nt = mesh.n_total();
  // (The windowed image sum, a check in the tests only, needs long wakes.)
  if (contour && (nb > SupersonicCascade::kMaxBladeNodes || nt > SupersonicCascade::kMaxMeshNodes))
    throw ConvergenceError("adamczyk_goldstein: the discretisation would need " +
                           std::to_string(nb) + " blade and " + std::to_string(nt) +
                           " blade + wake nodes, beyond the caps of " +
                           std::to_string(SupersonicCascade::kMaxBladeNodes) + " and " +
                           std::to_string(SupersonicCascade::kMaxMeshNodes) +
                           " (high reduced frequency near M = 1, or a very wide gap)");
  const int p = mesh.p();
  out->to_p = pressure_matrix(g, mesh);
  if (isolated) return out;
  out->from_p = block_lower_inverse(out->to_p, p);
  if (contour) far_kernel_samples(mesh, far_kernel_points(g, res), *out);

  // Wake: a_j + int_0^{x_j} a H(x_j - xi) dxi = 0, marched panel by panel.
  Eigen::MatrixXcd all(nt, nb);  // node values in terms of blade unknowns
  all.setZero();
  all.topRows(nb).setIdentity();
  const auto& panels = mesh.panels();
  const GaussRule& rule = mesh.rule();
  std::vector<Complex> phase_in(nt);  // w_i e^{i nu x_i}
  std::vector<double> radius(nt);
  std::vector<Complex> kernel(nt);
  for (int i = 0; i < nt; ++i) phase_in[i] = mesh.w(i) * unit_phase(g.nu * mesh.x(i));
  for (std::size_t pi = mesh.n_blade_panels(); pi < panels.size(); ++pi) {
    const Panel& pn = panels[pi];
    const int first = pn.first;
    Eigen::MatrixXcd c = Eigen::MatrixXcd::Identity(p, p);
    Eigen::MatrixXcd b(p, first);
    double lag[kMaxNodes];
    for (int j = 0; j < p; ++j) {
      const double xj = mesh.x(first + j);
      const Complex phase_out = unit_phase(-g.nu * xj);
      for (int i = 0; i < first; ++i) radius[i] = xj - mesh.x(i);
      kernel_h0_many(g, radius.data(), kernel.data(), first);
      for (int i = 0; i < first; ++i) b(j, i) = phase_out * phase_in[i] * kernel[i];
      for (int m = 0; m < p; ++m) {
        const double t = 0.5 * (pn.a + xj) + 0.5 * (xj - pn.a) * rule.t[m];
        const Complex v = 0.5 * (xj - pn.a) * rule.w[m] * kernel_h(g, xj - t);
        mesh.lagrange(static_cast<int>(pi), t, lag);
        for (int k = 0; k < p; ++k) c(j, k) += v * lag[k];
      }
    }
    // The blade rows of `all` are the identity: only the wake rows multiply.
    Eigen::MatrixXcd rhs = -b.leftCols(nb);
    if (first > nb)
      multiply_add(-1.0, b.rightCols(first - nb), all.middleRows(nb, first - nb), true, rhs);
    solve_in_place(c, rhs);
    all.middleRows(first, p) = rhs;
  }

  // Downwash induced on blade 0 by all other sheets. The integral term's
  // phase e^{-i nu (X - xi)} is split so the inner loop is real Bessel work.
  std::vector<Complex> node_phase(nt);
  for (int j = 0; j < nt; ++j) node_phase[j] = mesh.w(j) * unit_phase(g.nu * mesh.x(j));
  // One matrix per image n (downwash on blade 0 per unit blade downwash),
  // without its phase e^{i n sigma}: blades above (n > 0) while their
  // reflected waves reach the chord, blades below down to -(n_img - 1).
  int n_above = 0;
  while (2.0 - (n_above + 1) * g.delta_plus > 0.0) ++n_above;
  std::vector<int> image_ids;
  for (int n = 1; n <= n_above; ++n) image_ids.push_back(n);
  for (int q = 1; q < n_img; ++q) image_ids.push_back(-q);
  // Node values of the sheet downwash per unit blade pressure.
  out->response.resize(nt, nb);
  out->response.topRows(nb) = out->from_p;
  if (nt > nb)
    multiply_add(1.0, all.bottomRows(nt - nb), out->from_p, false,
                 out->response.bottomRows(nt - nb));
  Row row = Row::Zero(nt);
  std::vector<double> bessel_z(nt), bessel_j1(nt);
  for (int n : image_ids) {
    // Only nodes up to x = 2 - n e - beta |n| d (the trailing edge's upstream
    // Mach line) are reached.
    const double reach = 2.0 - n * g.e - g.beta * std::abs(n) * g.d;
    const int cols = std::min(nt, mesh.panels()[mesh.find_panel(reach)].first + p);
    // Filled row by row (contiguous), stored column-major for the products.
    Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> inter(nb, cols);
    for (int i = 0; i < nb; ++i) {
      row.head(cols).setZero();
      const double xi = mesh.x(i);
      auto add_image = [&](Complex weight) {
        const double y = std::abs(n) * g.d;
        const double big_x = xi - n * g.e;
        const double u = big_x - g.beta * y;
        if (u <= 0.0) return;
        add_point(mesh, row, u, weight * unit_phase(-g.nu * g.beta * y));
        if (g.lambda <= 0.0) return;
        const double by = g.beta * y;
        const Complex factor = weight * (-g.lambda * g.lambda * by) * unit_phase(-g.nu * big_x);
        const int last = mesh.find_panel(u);
        const int full_end = mesh.panels()[last].first;
        for (int j = 0; j < full_end; ++j) {
          const double du = u - mesh.x(j);
          bessel_z[j] = g.lambda * std::sqrt(du * (du + 2.0 * by));
        }
        bessel_j1_many(bessel_z.data(), bessel_j1.data(), full_end);
        for (int j = 0; j < full_end; ++j) {
          row[j] += factor * node_phase[j] * j1_over_z(bessel_z[j], bessel_j1[j]);
        }
        const Panel& pn = mesh.panels()[last];
        const double ub = std::min(u, pn.b);
        if (ub <= pn.a) return;
        double lag[kMaxNodes];
        for (int m = 0; m < p; ++m) {
          const double t = 0.5 * (pn.a + ub) + 0.5 * (ub - pn.a) * rule.t[m];
          const double du = u - t;
          const Complex v = factor * (0.5 * (ub - pn.a) * rule.w[m]) * unit_phase(g.nu * t) *
                            j1_over_z(g.lambda * std::sqrt(du * (du + 2.0 * by)));
          mesh.lagrange(last, t, lag);
          for (int k = 0; k < p; ++k) row[pn.first + k] += v * lag[k];
        }
      };
      add_image(1.0);
      inter.row(i) = row.head(cols);
    }
    out->images.push_back({n, Eigen::MatrixXcd(inter), {}});
  }
  return out;
}

// Small per-thread cache of the phase-free parts (the framework evaluates all
// phases of a strip, at each rung of the ladder, on whichever thread).
std::shared_ptr<SigmaFree> sigma_free(const CascadeGeometry& g, const Resolution& res,
                                      bool isolated) {
  struct Entry {
    std::array<double, 10> key;
    std::shared_ptr<SigmaFree> value;
  };
  thread_local std::vector<Entry> cache;
  const std::array<double, 10> key = {g.mach,
                                      g.k,
                                      g.e,
                                      g.d,
                                      double(res.nodes_per_panel),
                                      res.max_panel_length,
                                      double(res.image_sum == ImageSum::contour),
                                      double(res.images),
                                      res.far_decay,
                                      double(isolated)};
  for (const Entry& e : cache)
    if (e.key == key) return e.value;
  auto value = build_sigma_free(g, res, isolated);
  constexpr std::size_t kEntries = 8;
  if (cache.size() >= kEntries) cache.erase(cache.begin());
  cache.push_back({key, value});
  return value;
}

struct Discrete {
  std::shared_ptr<SigmaFree> parts;
  Eigen::VectorXcd p_plunge, p_pitch;  // own upper-surface pressure at the blade nodes
};

Discrete solve(const CascadeGeometry& g, const Resolution& res, bool isolated) {
  const auto parts = sigma_free(g, res, isolated);
  const Mesh& mesh = parts->mesh;
  const Eigen::MatrixXcd& to_p = parts->to_p;
  const int nb = mesh.n_blade();
  Eigen::VectorXcd w_plunge(nb), w_pitch(nb);
  for (int i = 0; i < nb; ++i) {
    w_plunge[i] = Complex(0.0, -g.k);
    w_pitch[i] = Complex(-1.0, -g.k * (mesh.x(i) - g.pivot_x));
  }
  if (isolated) return {parts, to_p * w_plunge, to_p * w_pitch};

  const bool contour = res.image_sum == ImageSum::contour;
  std::vector<double> win;
  if (!contour) win = window_weights(res.images, image_margin(g));
  Eigen::MatrixXcd system = parts->from_p;
  auto phase = [&](int n) {
    const double weight = (n < 0 && !contour) ? win[-n] : 1.0;
    return weight * unit_phase(n * g.sigma);
  };
  // The per-image products T_n = rows_n x response (made at a strip's first
  // phase, once per strip) make each phase a sum of nb x nb matrices. Every
  // phase takes this same route, so that a case's bits do not depend on
  // which phases a thread computed before it. The windowed image sum (a
  // check in the tests, with a hundred images and long wakes) takes the
  // other route for every phase: the phased rows times the response.
  if (contour) {
    for (auto& image : parts->images) {
      if (image.influence.size() == 0) {
        image.influence.resize(nb, nb);
        multiply_add(1.0, image.rows, parts->response.topRows(image.rows.cols()), false,
                     image.influence);
      }
      add_scaled(system, phase(image.n), image.influence);
    }
  } else {
    Eigen::MatrixXcd rows = Eigen::MatrixXcd::Zero(nb, parts->response.rows());
    for (const auto& image : parts->images) add_scaled(rows, phase(image.n), image.rows);
    multiply_add(1.0, rows, parts->response, true, system);
  }
  if (contour) {
    // The far kernel K_far(r), r = x - xi in [-2, 2], is analytic there (the
    // far images' Mach lines strike upstream of r = -2 - rate): sampled at
    // Chebyshev points, interpolated to the node pairs by the cached weights.
    const std::vector<double>& rc = parts->far_r;
    const int nc = static_cast<int>(rc.size());
    const std::vector<Complex> poles = cascade_poles(g);
    const bool corrected = g.lambda <= kCorrectedLambda;
    if (res.share_contour && !parts->generic)
      parts->generic = far_contour(g, res, {}, corrected ? kSharedEpsFraction : 0.5);
    std::vector<Complex> weights;
    Eigen::VectorXcd kc(nc);
    std::vector<Complex> correction;
    const bool serves = res.share_contour && generic_contour_serves(g, *parts->generic, poles);
    if (serves || (res.share_contour && corrected &&
                   pole_corrections(g, *parts->generic, poles, correction))) {
      if (parts->far_exp.size() == 0) parts->far_exp = exponential_table(*parts->generic, rc);
      phase_weights(*parts->generic, g.sigma, weights);
      dense::multiply(nc, 1, static_cast<int>(weights.size()), 1.0, parts->far_exp.data(), nc,
                      weights.data(), static_cast<int>(weights.size()), false, kc.data(), nc);
      if (!serves)
        for (std::size_t q = 0; q < poles.size(); ++q)
          for (int c = 0; c < nc; ++c) kc[c] += correction[q] * exp_finite(poles[q] * rc[c]);
    } else {
      const FarContour own = far_contour(g, res, poles);
      phase_weights(own, g.sigma, weights);
      kc = exponential_sums(own, weights, rc);
    }
    Eigen::MatrixXcd k_far(nb, nb);
    far_kernel_by_series(*parts, mesh, kc, k_far);
    system += k_far;
  }
  Eigen::MatrixXcd rhs(nb, 2);
  rhs.col(0) = w_plunge;
  rhs.col(1) = w_pitch;
  solve_in_place(system, rhs);
  return {parts, rhs.col(0), rhs.col(1)};
}

AeroCoefficients loads(const CascadeGeometry& g, const Discrete& s) {
  // Delta p = p_lower - p_upper = -2 p (the other sheets' fields are
  // continuous across blade 0); Gauss quadrature on the blade panels.
  Complex lift_h(0.0, 0.0), lift_a(0.0, 0.0), mom_h(0.0, 0.0), mom_a(0.0, 0.0);
  const Mesh& mesh = s.parts->mesh;
  for (int i = 0; i < mesh.n_blade(); ++i) {
    const double w = -2.0 * mesh.w(i), arm = g.pivot_x - mesh.x(i);
    lift_h += w * s.p_plunge[i];
    lift_a += w * s.p_pitch[i];
    mom_h += w * arm * s.p_plunge[i];
    mom_a += w * arm * s.p_pitch[i];
  }
  const double scale = kPi * g.k * g.k;
  AeroCoefficients out;
  out.l_hh = -lift_h / scale;
  out.l_ha = -lift_a / scale;
  out.l_ah = mom_h / scale;
  out.l_aa = mom_a / scale;
  return out;
}

double max_abs_diff(const AeroCoefficients& x, const AeroCoefficients& y) {
  return std::max({std::abs(x.l_hh - y.l_hh), std::abs(x.l_ha - y.l_ha), std::abs(x.l_ah - y.l_ah),
                   std::abs(x.l_aa - y.l_aa)});
}
double max_abs(const AeroCoefficients& x) {
  return std::max({std::abs(x.l_hh), std::abs(x.l_ha), std::abs(x.l_ah), std::abs(x.l_aa)});
}

double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace

SupersonicCascade::SupersonicCascade(Options options) : options_(options) {
  if (!(options_.tolerance >= 1e-12 && options_.tolerance <= 1e-2))
    throw ParameterError("tolerance", "tolerance must lie in [1e-12, 1e-2]");
}

std::string SupersonicCascade::check(const AeroCase& c) {
  std::ostringstream os;
  const double axial = c.mach * std::cos(c.stagger_rad);
  if (!(c.mach > 1.0 && c.mach <= 5.0))
    os << "mach = " << c.mach << " outside (1, 5] of adamczyk_goldstein";
  else if (!(std::abs(c.stagger_rad) < 0.5 * kPi))
    os << "stagger_rad = " << c.stagger_rad << " outside (-pi/2, pi/2) of adamczyk_goldstein";
  else if (!(axial <= kMaxAxialMach))
    os << "axial mach = mach cos(stagger) = " << axial << " outside (0, " << kMaxAxialMach
       << "] of adamczyk_goldstein (at 1 the leading-edge locus turns supersonic; near it the "
          "cost of a case grows without bound)";
  else if (!(c.reduced_frequency >= 1e-3 && c.reduced_frequency <= 10.0))
    os << "reduced_frequency = " << c.reduced_frequency
       << " outside [0.001, 10] of adamczyk_goldstein";
  else if (!(c.gap_chord >= 0.05 && c.gap_chord <= 200.0))
    os << "gap_chord = " << c.gap_chord << " outside [0.05, 200] of adamczyk_goldstein";
  else if (!std::isfinite(c.ibpa_rad) || !std::isfinite(c.pivot))
    os << "ibpa_rad and pivot must be finite in adamczyk_goldstein";
  return os.str();
}

CascadeGeometry SupersonicCascade::geometry(const AeroCase& c) {
  CascadeGeometry g;
  g.mach = c.mach;
  g.beta = std::sqrt(c.mach * c.mach - 1.0);
  g.k = c.reduced_frequency;
  g.nu = g.k * c.mach * c.mach / (g.beta * g.beta);
  g.lambda = g.k * c.mach / (g.beta * g.beta);
  const double s = 2.0 * c.gap_chord;
  // Mirror symmetry y -> -y maps (stagger, sigma) to (-stagger, -sigma)
  // with identical coefficients, so work with stagger >= 0.
  const double sign = c.stagger_rad < 0.0 ? -1.0 : 1.0;
  g.e = s * std::sin(sign * c.stagger_rad);
  g.d = s * std::cos(c.stagger_rad);
  g.sigma = wrap_pi(sign * c.ibpa_rad);
  g.pivot_x = 1.0 + c.pivot;
  g.delta_minus = g.e - g.beta * g.d;
  g.delta_plus = g.e + g.beta * g.d;
  return g;
}

std::vector<double> SupersonicCascade::resonant_ibpa_rad(const AeroCase& c) {
  if (c.reduced_frequency == 0.0) return {};
  const double m = c.mach, xi = c.stagger_rad;
  const double ks = 2.0 * c.reduced_frequency * c.gap_chord;
  const double root = std::sqrt(std::max(0.0, 1.0 - m * m * std::cos(xi) * std::cos(xi)));
  return {wrap_pi(ks * m * (m * std::sin(xi) + root) / (1.0 - m * m)),
          wrap_pi(ks * m * (m * std::sin(xi) - root) / (1.0 - m * m))};
}

double SupersonicCascade::resonance_margin(const AeroCase& c) {
  double margin = 1e300;
  for (double r : resonant_ibpa_rad(c))
    margin = std::min(margin, std::abs(wrap_pi(c.ibpa_rad - r)));
  return margin;
}

AeroCoefficients SupersonicCascade::evaluate_at(const AeroCase& c, const Resolution& r) {
  const std::string msg = check(c);
  if (!msg.empty()) throw DomainError(msg);
  const CascadeGeometry g = geometry(c);
  return loads(g, solve(g, r, false));
}

AeroCoefficients SupersonicCascade::isolated_plate(const AeroCase& c) {
  const std::string msg = check(c);
  if (!msg.empty()) throw DomainError(msg);
  const CascadeGeometry g = geometry(c);
  Resolution r;
  r.nodes_per_panel = 16;
  r.max_panel_length = 0.5;
  return loads(g, solve(g, r, true));
}

AeroCoefficients SupersonicCascade::evaluate(const AeroCase& c) const {
  const std::string msg = check(c);
  if (!msg.empty()) throw DomainError(msg);
  const double margin = resonance_margin(c);
  // A ladder of discretisations (blade mesh and contour refined together);
  // the last one is returned and its difference from the one before is the
  // error estimate (both converge spectrally, so the difference bounds the
  // coarser one's error and overstates the finer one's).
  struct Rung {
    int nodes;
    double panel;
    int contour;
  };
  // The last two rungs are reached rarely (e.g. M 1.12, s/c 0.75, 62 deg, k 0.41,
  // sigma 0.3 rad from a resonance: 16 contour nodes leave 1.1e-6 of max |l|,
  // 20 leave 2e-8); they cost about 2x and 6x the fourth.
  static constexpr Rung kLadder[] = {{6, 0.7, 8},    {7, 0.7, 9},    {9, 0.5, 12},
                                     {11, 0.35, 16}, {13, 0.25, 20}, {16, 0.18, 24}};
  const double tol = options_.tolerance;
  // At an exact resonance (margin below kResonantMargin) the collocation
  // system can be singular or its solution non-finite: that is reported as
  // the domain limit it is, never as NaN loads. Anywhere else non-finite
  // values are a convergence failure.
  auto at = [&](const Rung& rung) {
    Resolution r;
    r.nodes_per_panel = rung.nodes;
    r.max_panel_length = rung.panel;
    r.contour_nodes = rung.contour;
    auto resonant = [&] {
      std::ostringstream os;
      os << "adamczyk_goldstein: interblade phase " << c.ibpa_rad << " rad lies " << margin
         << " rad from an acoustic resonance (below " << kResonantMargin
         << "): the loads of the infinite cascade are unbounded there; use a phase at least "
         << kResonantMargin << " rad away";
      return DomainError(os.str());
    };
    AeroCoefficients out;
    try {
      out = evaluate_at(c, r);
    } catch (const ConvergenceError&) {
      if (margin < kResonantMargin) throw resonant();
      throw;
    }
    if (!std::isfinite(max_abs(out))) {
      if (margin < kResonantMargin) throw resonant();
      throw ConvergenceError("adamczyk_goldstein: non-finite loads");
    }
    return out;
  };
  AeroCoefficients prev = at(kLadder[0]);
  AeroCoefficients cur = prev;
  double err = 1e300;
  bool converged = false;
  if (options_.screening) {
    err = std::numeric_limits<double>::infinity();
    converged = true;
  }
  for (std::size_t i = 1; i < std::size(kLadder) && !converged; ++i) {
    cur = at(kLadder[i]);
    err = max_abs_diff(cur, prev);
    converged = err <= tol * std::max(1.0, max_abs(cur));
    prev = cur;
  }
  cur.error_estimate = err;
  cur.resonance_margin = margin;
  std::ostringstream os;
  if (margin < kResonantMargin) {
    cur.status = AeroStatus::resonant;
    os << "adamczyk_goldstein: interblade phase " << margin
       << " rad from an acoustic resonance; the loads of the infinite cascade are unbounded "
          "there (see error_estimate)";
  } else if (margin < kNearResonanceMargin || !converged) {
    if (!converged && margin >= kNearResonanceMargin)
      throw ConvergenceError("adamczyk_goldstein: tolerance " + std::to_string(tol) +
                             " not reached at the finest discretisation (estimate " +
                             std::to_string(err) + ")");
    cur.status = AeroStatus::near_resonance;
    os << "adamczyk_goldstein: interblade phase " << margin << " rad from an acoustic resonance"
       << (converged ? "" : "; tolerance not reached");
  }
  cur.message = os.str();
  return cur;
}

PressureJump SupersonicCascade::pressure_jump(const AeroCase& c, int points) const {
  (void)c;
  (void)points;
  throw DomainError("adamczyk_goldstein: pressure_jump not provided");
}

}  // namespace astromic::supersonic
