// Special functions of the supersonic cascade: Gauss-Legendre rules,
// Bessel J0 and J1 of real argument (tables and interleaved recurrences),
// the pressure kernel H, and the window of the windowed image sum.
#include <array>
#include <boost/math/special_functions/bessel.hpp>

#include "cascade_internal.hpp"

namespace astromic::supersonic::detail {

GaussRule make_gauss(int n) {
  GaussRule r;
  r.t.resize(n);
  r.w.resize(n);
  // P_n(x) and its derivative by the three-term recurrence.
  auto legendre = [n](double x, double& value, double& slope) {
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    value = p1;
    slope = n * (x * p1 - p0) / (x * x - 1.0);
  };
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    for (int it = 0; it < 100; ++it) {
      double value, dp;
      legendre(x, value, dp);
      const double dx = value / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) {
        double dq;
        legendre(x, value, dq);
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
double j1_over_z(double z) { return j1_over_z(z, z < 1e-3 ? 0.0 : bessel_j01(z).j1); }

// J1 and, with kWithJ0, J0 at n points. The Clenshaw recurrences are
// latency-bound, so kLanes independent ones run interleaved (the same
// arithmetic as bessel_j01).
template <int kLanes, bool kWithJ0>
void bessel_many(const double* z, double* j0, double* j1, int n) {
  const double* coefficients = bessel_table().c.data();
  int i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    bool tabulated = true;
    for (int l = 0; l < kLanes; ++l) tabulated = tabulated && z[i + l] < kTableEnd;
    if (!tabulated) {
      for (int l = 0; l < kLanes; ++l) {
        const BesselPair pair = bessel_j01(z[i + l]);
        if constexpr (kWithJ0) j0[i + l] = pair.j0;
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
        if constexpr (kWithJ0) {
          const double a0 = 2.0 * t[l] * a1[l] - a2[l] + c[l][2 * m];
          a2[l] = a1[l];
          a1[l] = a0;
        }
        const double b0 = 2.0 * t[l] * b1[l] - b2[l] + c[l][2 * m + 1];
        b2[l] = b1[l];
        b1[l] = b0;
      }
    }
    for (int l = 0; l < kLanes; ++l) {
      if constexpr (kWithJ0) j0[i + l] = t[l] * a1[l] - a2[l] + c[l][0];
      j1[i + l] = t[l] * b1[l] - b2[l] + c[l][1];
    }
  }
  for (; i < n; ++i) {
    const BesselPair pair = bessel_j01(z[i]);
    if constexpr (kWithJ0) j0[i] = pair.j0;
    j1[i] = pair.j1;
  }
}

void bessel_j01_many(const double* z, double* j0, double* j1, int n) {
  bessel_many<4, true>(z, j0, j1, n);
}
// The image rows need no J0: eight interleaved.
void bessel_j1_many(const double* z, double* j1, int n) {
  bessel_many<8, false>(z, nullptr, j1, n);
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

void kernel_h_many(const CascadeGeometry& g, const double* r, Complex* out, int n) {
  kernel_h0_many(g, r, out, n);
  for (int i = 0; i < n; ++i) out[i] = unit_phase(-g.nu * r[i]) * out[i];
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

}  // namespace astromic::supersonic::detail
