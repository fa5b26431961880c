// Case data of smith_subsonic: the large-|s| series of the acoustic poles
// and residues, the log terms of the singular part, one acoustic mode
// (docs/theory/smith-subsonic.md secs. 2-3).
#include <algorithm>
#include <array>
#include <cmath>

#include "smith_internal.hpp"

namespace astromic::smith::internal {
namespace {

// Power-series helpers on truncated series of length kTailOrder + 2.
constexpr int kSeriesLength = kTailOrder + 2;
using Series = std::array<cd, kSeriesLength>;

Series series_mul(const Series& a, const Series& b) {
  Series out{};
  for (int n = 0; n < kSeriesLength; ++n) {
    for (int m = 0; m <= n; ++m) out[n] += a[m] * b[n - m];
  }
  return out;
}

Series series_div(const Series& a, const Series& b) {
  Series out{};
  for (int n = 0; n < kSeriesLength; ++n) {
    cd acc = a[n];
    for (int m = 1; m <= n; ++m) acc -= b[m] * out[n - m];
    out[n] = acc / b[0];
  }
  return out;
}

// Expansion of the acoustic poles and residues in t = 1 / s for the roots
// with A alpha - B' = i rho beta h s S(t) (docs/theory/smith-subsonic.md, sec. 2).
void make_tail_series(CaseData& q) {
  const double bh = q.beta * q.h;
  const double q1 = -2.0 * q.kappa * q.e / (bh * bh);
  const double q2 = -(q.kappa * q.kappa + q.area * q.kappa * q.k) / (bh * bh);
  // S(t) = sqrt(1 + q1 t + q2 t^2)
  double sq[kSeriesLength];
  const double poly[3] = {1.0, q1, q2};
  sq[0] = 1.0;
  for (int n = 1; n < kSeriesLength; ++n) {
    double acc = n <= 2 ? poly[n] : 0.0;
    for (int m = 1; m < n; ++m) acc -= sq[m] * sq[n - m];
    sq[n] = acc / 2.0;
  }
  for (int side = 0; side < 2; ++side) {
    const double rho = side == 0 ? 1.0 : -1.0;
    Series p{}, s_series{}, one_minus{}, shifted{};
    for (int n = 0; n < kSeriesLength; ++n) {
      s_series[n] = sq[n];
      p[n] = (kI * rho * bh * sq[n] + (n == 0 ? q.e : 0.0) + (n == 1 ? q.kappa : 0.0)) / q.area;
      one_minus[n] = (n == 0 ? 1.0 : 0.0) - q.e * p[n];
      shifted[n] = p[n] + (n == 1 ? q.k : 0.0);  // (k + alpha) / s
    }
    // residue = -(i/2) phi^2 / (h (k + alpha)(A alpha - B')), phi = s (1 - e P)
    const Series num = series_mul(one_minus, one_minus);
    const Series den = series_mul(shifted, s_series);
    const Series r = series_div(num, den);
    const double factor = -1.0 / (2.0 * rho * q.beta * q.h * q.h);
    for (int n = 0; n < kSeriesLength; ++n) q.tail_p[side][n] = p[n];
    for (int n = 0; n <= kTailOrder; ++n) q.tail_r[side][n] = factor * r[n];
  }
}

// The coefficients of sum_p log_coef[p] delta^p log|delta| in G and their
// number (they depend on M and k only).
void make_log_terms(CaseData& q, double log_cut) {
  const double b2 = q.beta * q.beta;
  // Large-|alpha| series of the isolated kernel transform (i/2) gamma / (k + alpha)
  //   = (i/2) beta sign(alpha) sum_n c_n alpha^{-n},
  // gamma = beta |alpha| sqrt(1 + p1/alpha + p2/alpha^2). The term n >= 1 is
  // -beta c_n i^n / (2 pi (n-1)!) delta^{n-1} log|delta| in physical space.
  {
    const double p1 = -2.0 * q.mach * q.mach * q.k / b2;
    const double p2 = -q.mach * q.mach * q.k * q.k / b2;
    double sq[kLogTerms + 1];  // sqrt(1 + p1 e + p2 e^2) = sum sq_n e^n
    const double poly[3] = {1.0, p1, p2};
    sq[0] = 1.0;
    for (int n = 1; n <= kLogTerms; ++n) {
      // (sum sq e^n)^2 = poly: 2 sq_0 sq_n + sum_{m=1}^{n-1} sq_m sq_{n-m} = poly_n
      double acc = n <= 2 ? poly[n] : 0.0;
      for (int m = 1; m < n; ++m) acc -= sq[m] * sq[n - m];
      sq[n] = acc / 2.0;
    }
    double fact = 1.0;
    cd i_power = 1.0;
    for (int n = 1; n <= kLogTerms; ++n) {
      double c_n = 0.0, minus_k_power = 1.0;  // times sum (-k)^m e^m
      for (int m = 0; m <= n; ++m) {
        c_n += sq[n - m] * minus_k_power;
        minus_k_power *= -q.k;
      }
      i_power *= kI;
      if (n > 1) fact *= static_cast<double>(n - 1);
      q.log_coef[n - 1] = -q.beta * c_n * i_power / (kTwoPi * fact);
      // Keep terms while their size on |delta| <= 2 is below log_cut: beyond,
      // the alternating series loses digits to cancellation (high k / beta^2).
      // Each term kept takes a power of delta log|delta| out of the smooth
      // part, which the Gauss rule then integrates faster.
      if (abs_finite(q.log_coef[n - 1]) * std::ldexp(1.0, n - 1) > log_cut) {
        q.log_coef[n - 1] = 0.0;
        break;
      }
      q.log_terms = n;
    }
  }
}

// The largest log term kept. 1e5 where k M / beta^2 <= 5 (the terms are few
// and small there, and more would only cost time); above, from the kernel
// accuracy eps, so that its rounding (log_cut * 1e-16) stays a hundredth of
// eps: at least 1e5, at most 1e7.
double log_cut_for(double eps, double mach, double k) {
  if (k * mach <= 5.0 * (1.0 - mach * mach)) return 1e5;
  return std::clamp(1e14 * eps, 1e5, 1e7);
}

}  // namespace

CaseData make_case_data(const AeroCase& c, double eps) {
  CaseData q{};
  q.mach = c.mach;
  q.beta = std::sqrt(1.0 - c.mach * c.mach);
  q.k = c.reduced_frequency;
  q.d = 2.0 * c.gap_chord;
  q.e = q.d * std::sin(c.stagger_rad);
  q.h = q.d * std::cos(c.stagger_rad);
  q.sigma0 = std::fmod(c.ibpa_rad, kTwoPi);
  if (q.sigma0 < 0.0) q.sigma0 += kTwoPi;
  if (q.sigma0 >= kTwoPi) q.sigma0 = 0.0;
  q.j0 = q.sigma0 == 0.0 ? 1 : 0;
  q.z = cd(q.e, q.beta * q.h);
  q.zbar = std::conj(q.z);
  q.area = std::norm(q.z);
  q.inv_z = q.zbar / q.area;
  q.inv_zbar = q.z / q.area;
  q.kappa = q.h * q.h * q.mach * q.mach * q.k;
  q.shift = q.h * q.mach * q.mach * q.k / q.beta;
  const double b2 = q.beta * q.beta;
  // The log terms depend on M and k only: kept per thread for the phases of
  // a strip.
  {
    thread_local CaseData last{};
    thread_local bool filled = false;
    const double log_cut = log_cut_for(eps, q.mach, q.k);
    if (!filled || last.mach != q.mach || last.k != q.k || last.log_cut != log_cut) {
      make_log_terms(q, log_cut);
      q.log_cut = log_cut;
      last = q;
      filled = true;
    } else {
      std::copy(std::begin(last.log_coef), std::end(last.log_coef), std::begin(q.log_coef));
      q.log_terms = last.log_terms;
      q.log_cut = log_cut;
    }
  }
  const double kh = q.k * q.h;
  const double theta = c.ibpa_rad + q.k * q.e;
  const double ex = std::exp(-kh);
  q.wake_residue = 0.5 * kI * q.k * (1.0 - ex * ex) / (1.0 - 2.0 * ex * std::cos(theta) + ex * ex);
  const double half_width =
      q.d * q.mach * q.k * std::sqrt(1.0 - std::norm(q.mach * std::cos(c.stagger_rad))) / b2;
  const double centre = q.d * q.mach * q.mach * q.k * std::sin(c.stagger_rad) / b2;
  q.cut_on_lo = centre - half_width;
  q.cut_on_hi = centre + half_width;
  make_tail_series(q);
  // 1 / s^n = (sgn / 2 pi)^n sum_l binom(n + l - 1, l) b^l / (j' + 1)^{n + l}, b = 1 - c,
  // so weight[p][n] = (sgn / 2 pi)^n binom(p - 1, p - n) b^(p - n).
  const double a = q.sigma0 / kTwoPi;
  q.family_c[0] = q.j0 == 1 ? 1.0 : a;
  q.family_c[1] = 1.0 - a;
  for (int f = 0; f < 2; ++f) {
    const double sgn = f == 0 ? 1.0 : -1.0, b = 1.0 - q.family_c[f];
    for (int pp = 0; pp <= kTailOrder; ++pp) {
      double scale = 1.0;
      for (int n = 0; n <= kTailOrder; ++n) {
        if (n >= 1) scale *= sgn / kTwoPi;
        double weight = 0.0;
        if (n >= 1 && n <= pp) {
          weight = scale;
          for (int l = 0; l < pp - n; ++l) weight *= (pp - 1 - l) * kInverse[l + 1] * b;
        }
        q.coef_weight[f][pp][n] = weight;
      }
    }
  }
  return q;
}

Mode make_mode(const CaseData& q, long j) {
  Mode mode;
  const double s = q.sigma0 + kTwoPi * static_cast<double>(j);
  const double bp = q.kappa + s * q.e;
  const double cc = s * s - q.kappa * q.k;
  const double disc = bp * bp - q.area * cc;
  const bool removable = (s == 0.0 && q.mach == 0.0);
  if (!removable) {
    mode.active = true;
    cd root_disc = disc < 0.0 ? cd(0.0, std::sqrt(-disc)) : cd(std::sqrt(disc), 0.0);
    for (int r = 0; r < 2; ++r) {
      const cd denom = r == 0 ? root_disc : -root_disc;  // A alpha - B'
      const cd alpha = (bp + denom) / q.area;
      const cd phi = s - alpha * q.e;
      mode.alpha[r] = alpha;
      const cd below = q.h * (q.k + alpha) * denom;
      mode.residue[r] = -0.5 * kI * phi * phi * (std::conj(below) / std::norm(below));
      if (disc < 0.0) {
        mode.upper[r] = (r == 0);
      } else {
        // Causality (omega -> omega - i0): the pole is above the real axis when
        // d alpha / d k < 0, and d alpha / d k = h^2 M^2 (alpha + k) / (A alpha - B').
        mode.upper[r] = ((alpha.real() + q.k) / denom.real()) < 0.0;
      }
    }
  }
  if (!(j == 0 && q.j0 == 1)) {
    mode.has_ref = true;
    const cd inv_w_up = s > 0.0 ? q.inv_zbar : q.inv_z;  // 1 / w
    const cd inv_w_lo = s > 0.0 ? q.inv_z : q.inv_zbar;
    const double rho_up = s > 0.0 ? 1.0 : -1.0;
    mode.ref_up_alpha = (s - kI * rho_up * q.shift) * inv_w_up;
    mode.ref_lo_alpha = (s + kI * rho_up * q.shift) * inv_w_lo;
  }
  if (mode.active) {
    for (int sd = 0; sd < 2; ++sd) {
      ModeSide& side = mode.side[sd];
      const cd ref_alpha =
          mode.has_ref ? (sd == 0 ? mode.ref_up_alpha : mode.ref_lo_alpha) : cd(0.0);
      for (int r = 0; r < 2; ++r) {
        if (mode.upper[r] == (sd == 0)) {
          side.any = true;
          side.reach2 = std::max(side.reach2, std::norm(mode.alpha[r] - ref_alpha));
        }
      }
      // The samples have |delta| <= 2: the lane sums never need more terms.
      const int terms = 1 + taylor_degree(std::min(4.0 * side.reach2, 0.2));
      for (int r = 0; r < 2; ++r) {
        if (mode.upper[r] != (sd == 0)) continue;
        const cd x = kI * (mode.alpha[r] - ref_alpha);
        cd c = mode.residue[r];
        for (int k = 0; k < terms; ++k) {
          side.taylor[k] += c;
          c *= x * kInverse[k + 1];
        }
      }
    }
  }
  return mode;
}

}  // namespace astromic::smith::internal
