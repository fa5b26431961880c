// Implementation notes (the derivation is in docs/theory/smith-subsonic.md):
// nondimensional by semichord b and speed U; pressure jump per rho U^2;
// upwash v(x) = int DeltaP(t) G(x - t) dt on blade 0, with the cascade
// kernel G written as a sum over the poles of its Fourier transform (the
// acoustic cascade modes and the convected vorticity pole alpha = -k).
// The slowly decaying large-|m| part of the mode sum is subtracted family by
// family and added back in closed form; its singular terms (Cauchy, log and
// Delta log Delta) are integrated exactly against the pressure basis.
#include "smith_cascade.hpp"

#include <algorithm>
#include <array>
#include <astromic/errors.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

namespace astromic::smith {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr cd kI{0.0, 1.0};
constexpr int kLogTerms = SmithCascade::Grid::kLogTerms;
// Orders in 1/s of the reference terms subtracted from every mode: the
// remainder then decays like s^-(kTailOrder + 1).
constexpr int kTailOrder = SmithCascade::kTailOrder;

// exp and log of finite complex arguments without the C library's special
// value and rounding-mode handling (most of the cost of cexp/clog here).
inline cd exp_finite(cd z) { return std::polar(std::exp(z.real()), z.imag()); }
inline cd log_finite(cd z) {
  return {0.5 * std::log(std::norm(z)), std::atan2(z.imag(), z.real())};
}
inline double abs_finite(cd z) { return std::sqrt(std::norm(z)); }

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// Everything about one case that the kernel needs, in semichord units.
struct CaseData {
  double mach, beta, k, d, e, h, sigma0;
  int j0;              // 1 when sigma0 == 0: the mode s = 0 has no reference term
  cd z, zbar;          // Prandtl-Glauert image of blade 1: e + i beta h
  cd inv_z, inv_zbar;  // 1 / z, 1 / zbar
  double area;         // |z|^2
  double kappa;        // h^2 M^2 k
  double shift;        // h M^2 k / beta: imaginary shift of the asymptotic poles (times -eps/w)
  // G(delta) ~ -beta / (2 pi delta) + sum_p log_coef[p] delta^p log|delta|
  cd log_coef[kLogTerms];
  int log_terms = 0;
  double log_cut = 0.0;  // the size limit of the log terms kept (log_cut_for)
  cd wake_residue;
  double cut_on_lo, cut_on_hi;  // range of s = sigma + 2 pi m that can be cut on
  // Large-|s| expansion of the poles and residues, t = 1 / s (index 0: rho = +1,
  // w = zbar; index 1: rho = -1, w = z): alpha = s sum_n tail_p[n] t^n,
  // residue = sum_n tail_r[n] t^n.
  cd tail_p[2][kTailOrder + 2];
  cd tail_r[2][kTailOrder + 1];
  // The phase's two families s = sgn 2 pi (j' + c): c (index 0: s > 0, 1: s < 0)
  // and the weights of the reference coefficients,
  // coef[p] = sum_{n=1}^{p} T_n weight[p][n] (docs/theory/smith-subsonic.md sec. 2).
  double family_c[2];
  double coef_weight[2][kTailOrder + 1][kTailOrder + 1];
};

// Taylor coefficients kept per mode and side: enough for |x| < 1/2 to 1e-16.
constexpr int kTaylorTerms = 15;
constexpr double kInverse[kTaylorTerms + 1] = {
    0.0,     1.0,     1.0 / 2,  1.0 / 3,  1.0 / 4,  1.0 / 5,  1.0 / 6,  1.0 / 7,
    1.0 / 8, 1.0 / 9, 1.0 / 10, 1.0 / 11, 1.0 / 12, 1.0 / 13, 1.0 / 14, 1.0 / 15};

// The degree n of a Taylor series of exp(x), |x|^2 = x2 < 1/4, that keeps
// |x|^(n+1) / (n+1)! e^{2|x|} below 1e-16.
inline int taylor_degree(double x2) {
  return x2 < 1e-6 ? 4 : x2 < 9e-4 ? 6 : x2 < 1e-2 ? 8 : x2 < 0.09 ? 12 : 14;
}

// A mode's roots on one side of the chord (downstream: the upper poles, with
// the reference exponent ref_up_alpha; upstream: the lower ones). Their sum
// is residue e^{i alpha delta} = e^{i ref_alpha delta} sum_k taylor[k] delta^k.
struct ModeSide {
  bool any = false;
  double reach2 = 0.0;      ///< largest |alpha - ref_alpha|^2 of the roots on this side
  cd taylor[kTaylorTerms];  ///< sum over the roots of residue (i (alpha - ref_alpha))^k / k!
};

struct Mode {
  cd alpha[2];
  cd residue[2];
  bool upper[2] = {false, false};
  bool active = false;
  bool has_ref = false;
  cd ref_up_alpha, ref_lo_alpha;  // (s - i rho shift) / w of the reference terms
  ModeSide side[2];               // downstream, upstream
};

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

// Li_p(u) / u for p = 0..kTailOrder, u = exp(mu), Re mu < 0 (used by
// family_bases_lanes). Li_0 = u / (1 - u) and Li_1 = -log(1 - u); for
// p >= 2 the power series when |u| < 1/2, else the expansion about u = 1,
//   Li_p(e^mu) = sum_{n=0}^{p-2} zeta(p-n) mu^n / n! + mu^{p-1}/(p-1)! (H_{p-1} - log(-mu))
//              - mu^p / (2 p!) + sum_{n odd} zeta(-n) mu^{n+p} / (n+p)!
// (convergent for |mu| < 2 pi), with mu reduced to |Im mu| <= pi.
constexpr int kSeriesTerms = 60;
struct PolylogTable {
  static constexpr int kTerms = 36;                    // odd n = 1, 3, ..., 71
  double coef[kTailOrder - 1][kTerms];                 ///< zeta(-n) / (n + p)!, p = 2..kTailOrder
  double inverse_power[kSeriesTerms + 1][kTailOrder];  ///< j^-p, p = 1..kTailOrder
  PolylogTable() {
    for (int i = 0; i < kTerms; ++i) {
      const int n = 2 * i + 1;
      // zeta(-n) = (-1)^{(n+1)/2} 2 n! zeta(n + 1) / (2 pi)^{n+1}
      // Euler-Maclaurin after 50 terms, through B_6: the next term is below
      // 1e-16 for s = n + 1 >= 2.
      const double sz = n + 1.0, top = 50.0;
      double zeta = std::pow(top, 1.0 - sz) / (sz - 1.0) - 0.5 * std::pow(top, -sz) +
                    sz / 12.0 * std::pow(top, -sz - 1.0) -
                    sz * (sz + 1.0) * (sz + 2.0) / 720.0 * std::pow(top, -sz - 3.0) +
                    sz * (sz + 1.0) * (sz + 2.0) * (sz + 3.0) * (sz + 4.0) / 30240.0 *
                        std::pow(top, -sz - 5.0);
      for (int m = 1; m <= 50; ++m) zeta += std::pow(static_cast<double>(m), -sz);
      // n! / (2 pi)^{n+1} / (n + p)! = 1 / ((2 pi)^{n+1} (n+1) ... (n+p))
      double value = ((i % 2) == 0 ? -2.0 : 2.0) * zeta / std::pow(kTwoPi, n + 1);
      for (int p = 1; p <= kTailOrder; ++p) {
        value /= (n + p);
        if (p >= 2) coef[p - 2][i] = value;
      }
    }
    for (int p = 0; p < kTailOrder; ++p) inverse_power[0][p] = 0.0;
    for (int j = 1; j <= kSeriesTerms; ++j) {
      double v = 1.0;
      for (int p = 1; p <= kTailOrder; ++p) inverse_power[j][p - 1] = (v /= j);
    }
  }
};
const PolylogTable& polylog_table() {
  static const PolylogTable table;
  return table;
}
// zeta(2) .. zeta(5) and the harmonic numbers H_1 .. H_4.
constexpr double kZeta[6] = {0.0,
                             0.0,
                             1.6449340668482264365,
                             1.2020569031595942854,
                             1.0823232337111381915,
                             1.0369277551433699263};
constexpr double kHarmonic[5] = {0.0, 1.0, 1.5, 11.0 / 6.0, 25.0 / 12.0};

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

// The mode table of one evaluation, grown on demand (never shared). Stored
// in fixed-size chunks: growing never moves modes, and the small blocks are
// recycled by the allocator instead of being mapped afresh per evaluation.
// Released chunks are kept per thread (up to kPoolChunks) for the next
// evaluation on that thread.
class ModeTable {
 public:
  explicit ModeTable(const CaseData& q) : q_(q) {}
  ModeTable(const ModeTable&) = delete;
  ModeTable& operator=(const ModeTable&) = delete;
  ~ModeTable() {
    try {
      std::vector<std::unique_ptr<Chunk>>& free = pool();
      for (Side* side : {&nonneg_, &neg_}) {
        for (auto& chunk : side->chunks) {
          if (free.size() >= kPoolChunks) break;
          free.push_back(std::move(chunk));  // capacity reserved: no reallocation
        }
      }
    } catch (...) {
      // Only the pool's first allocation can throw; the chunks are then freed.
    }
  }
  const Mode& get(long j) {
    Side& side = j >= 0 ? nonneg_ : neg_;
    const std::size_t index = static_cast<std::size_t>(j >= 0 ? j : -j - 1);
    while (side.size <= index) {
      const long jj = j >= 0 ? static_cast<long>(side.size) : -static_cast<long>(side.size) - 1;
      if (side.size % kChunk == 0) side.chunks.push_back(take_chunk());
      (*side.chunks.back())[side.size % kChunk] = make_mode(q_, jj);
      ++side.size;
    }
    return (*side.chunks[index / kChunk])[index % kChunk];
  }

 private:
  static constexpr std::size_t kChunk = 64;
  static constexpr std::size_t kPoolChunks = 256;
  using Chunk = std::array<Mode, kChunk>;
  struct Side {
    std::vector<std::unique_ptr<Chunk>> chunks;
    std::size_t size = 0;
  };
  static std::vector<std::unique_ptr<Chunk>>& pool() {
    thread_local std::vector<std::unique_ptr<Chunk>> free = [] {
      std::vector<std::unique_ptr<Chunk>> v;
      v.reserve(kPoolChunks);
      return v;
    }();
    return free;
  }
  static std::unique_ptr<Chunk> take_chunk() {
    std::vector<std::unique_ptr<Chunk>>& free = pool();
    if (free.empty()) return std::make_unique<Chunk>();
    std::unique_ptr<Chunk> chunk = std::move(free.back());
    free.pop_back();
    return chunk;
  }
  const CaseData& q_;
  Side nonneg_, neg_;
};

// -beta / (2 pi delta) + sum_p log_coef[p] delta^p log|delta|
cd singular_kernel(const CaseData& q, double delta) {
  const double log_delta = std::log(std::abs(delta));
  cd singular = -q.beta / (kTwoPi * delta);
  double power = 1.0;
  for (int p = 0; p < q.log_terms; ++p) {
    singular += q.log_coef[p] * power * log_delta;
    power *= delta;
  }
  return singular;
}

// Samples of the kernel are evaluated kLanes at a time (a block): the modes,
// their poles and residues are shared, and each lane is one delta. The lanes
// are GCC vector types of L doubles; each vectorised function below is
// compiled for AVX-512 (L = 8), AVX2 (4) and the baseline (2), and the
// processor's best is picked once at run time (simd_level). GCC 12's
// target_clones would lower the lane comparisons to scalar code in every
// clone, so the versions are written out.
constexpr int kLanes = 8;
template <int L>
struct VectorOf;
template <>
struct VectorOf<8> {
  using type = double __attribute__((vector_size(64)));
};
template <>
struct VectorOf<4> {
  using type = double __attribute__((vector_size(32)));
};
template <>
struct VectorOf<2> {
  using type = double __attribute__((vector_size(16)));
};
/// L doubles in one vector: 8 for AVX-512, 4 for AVX2, 2 for the baseline (SSE2).
template <int L>
using Vec = typename VectorOf<L>::type;

// The phase-free parts of kLanes samples (one block of kernel_smooth_lanes)
// in lane order, made once per strip: u, T_n(delta), Li_p(u) / u and the shift
// factor exp(rho shift delta / w) of both families, the singular part of G
// subtracted at delta, and the wake's exp(-i k delta).
struct BlockBase {
  int lanes = 0;  ///< samples in use; the other lanes repeat the last one
  double delta[kLanes];
  double u_r[2][kLanes], u_i[2][kLanes];  ///< per family (s > 0, s < 0)
  double t_r[2][kTailOrder + 1][kLanes], t_i[2][kTailOrder + 1][kLanes];
  double li_r[2][kTailOrder + 1][kLanes], li_i[2][kTailOrder + 1][kLanes];
  double shift_r[2][kLanes], shift_i[2][kLanes];
  double singular_r[kLanes], singular_i[kLanes];
  double wake_r[kLanes], wake_i[kLanes];

  bool holds(const double* deltas, int count) const {
    if (count != lanes) return false;
    for (int l = 0; l < count; ++l)
      if (delta[l] != deltas[l]) return false;
    return true;
  }
};

// A vector from its doubles (an unaligned load; an out-parameter, because a
// by-value vector result has another ABI in other instruction sets).
template <typename V>
[[gnu::always_inline]] inline void load_lanes(V& v, const double* values) {
  std::memcpy(&v, values, sizeof v);
}

// The number k of halvings that bring |x| = sqrt(x2) below 1/2; x2 becomes
// |x / 2^k|^2 and scale 2^-k.
inline int halve_below_a_half(double& x2, double& scale) {
  int k = 0;
  while (x2 >= 0.25) {
    x2 *= 0.25;
    scale *= 0.5;
    ++k;
  }
  return k;
}

// exp(x) for every lane by a Taylor series of x / 2^k squared k times; the
// degree and k are chosen for the largest |x| of the lanes, so that the
// truncation is below 1e-16 relative.
// `bound` is at least the largest |x|^2 of the lanes.
template <typename V>
[[gnu::always_inline]] inline void exp_lanes(const V& xr, const V& xi, double bound, V& er, V& ei) {
  static constexpr double kInvFact[15] = {1.0,
                                          1.0,
                                          0.5,
                                          1.0 / 6.0,
                                          1.0 / 24.0,
                                          1.0 / 120.0,
                                          1.0 / 720.0,
                                          1.0 / 5040.0,
                                          1.0 / 40320.0,
                                          1.0 / 362880.0,
                                          1.0 / 3628800.0,
                                          1.0 / 39916800.0,
                                          1.0 / 479001600.0,
                                          1.0 / 6227020800.0,
                                          1.0 / 87178291200.0};
  double x2 = bound, scale = 1.0;
  const int squarings = halve_below_a_half(x2, scale);
  const int degree = taylor_degree(x2);
  const V sr = xr * scale, si = xi * scale;
  er = V{} + kInvFact[degree];
  ei = V{};
  for (int d = degree - 1; d >= 0; --d) {
    const V nr = kInvFact[d] + sr * er - si * ei;
    ei = sr * ei + si * er;
    er = nr;
  }
  for (int k = 0; k < squarings; ++k) {
    const V nr = er * er - ei * ei;
    ei = 2.0 * er * ei;
    er = nr;
  }
}

// expm1(x) for the lanes: a Taylor series of x / 2^k, then k doublings
// e(2x) = e(x) (2 + e(x)), which keep the relative accuracy near x = 0.
// `bound` is at least the largest |x|^2 of the lanes.
template <typename V>
[[gnu::always_inline]] inline void expm1_lanes(const V& xr, const V& xi, double bound, V& er,
                                               V& ei) {
  double x2 = bound, scale = 1.0;
  const int doublings = halve_below_a_half(x2, scale);
  const int degree = taylor_degree(x2) + 1;
  const V sr = xr * scale, si = xi * scale;
  // x (1 + x/2 (1 + x/3 (... (1 + x/degree))))
  er = V{} + 1.0;
  ei = V{};
  for (int d = degree; d >= 2; --d) {
    const double inv = kInverse[d];
    const V nr = 1.0 + inv * (sr * er - si * ei);
    ei = inv * (sr * ei + si * er);
    er = nr;
  }
  const V nr = sr * er - si * ei;
  ei = sr * ei + si * er;
  er = nr;
  for (int k = 0; k < doublings; ++k) {
    const V tr = er + 2.0, ti = ei;
    const V pr = er * tr - ei * ti;
    ei = er * ti + ei * tr;
    er = pr;
  }
}

template <typename V>
[[gnu::always_inline]] inline void store_lanes(double* values, const V& v) {
  std::memcpy(values, &v, sizeof v);
}

// The largest delta^2 of the whole block (all kLanes, whatever the vector
// length): the truncation of the series below is chosen from it, so that a
// lane's value does not depend on which lanes share its vector.
inline double block_max_delta2(const BlockBase& block) {
  double largest = 0.0;
  for (int l = 0; l < kLanes; ++l) largest = std::max(largest, block.delta[l] * block.delta[l]);
  return largest;
}

// Is any lane of a 0/1 mask set? (The order of the sum does not matter: its
// terms are 0 and 1.)
template <typename V>
[[gnu::always_inline]] inline bool any_lane(const V& mask) {
  constexpr int lanes = sizeof(V) / sizeof(double);
  double sum = 0.0;
  for (int l = 0; l < lanes; ++l) sum += mask[l];
  return sum != 0.0;
}

// The families' phase-free parts at lanes [offset, offset + L) of a block
// whose deltas are set (docs/theory/smith-subsonic.md sec. 2): u, the series
// T_n(delta), Li_p(u) / u and the shift factor. Li_p comes from its power
// series where |u| < 1/2, else from the expansion about u = 1; a block that
// has lanes of both kinds computes both and picks per lane.
template <int L>
[[gnu::always_inline]] inline void family_bases_lanes(const CaseData& q, BlockBase& block,
                                                      int offset) {
  using Lanes = Vec<L>;
  static_assert(kTailOrder >= 2 && kTailOrder <= 5, "zeta values below reach Li_5");
  Lanes delta;
  load_lanes(delta, block.delta + offset);
  const bool downstream = delta[0] > 0.0;
  const double max_delta2 = block_max_delta2(block);
  const PolylogTable& table = polylog_table();
  for (int f = 0; f < 2; ++f) {
    const double sgn = f == 0 ? 1.0 : -1.0;
    const int side = (f == 0) == downstream ? 0 : 1;  // rho = +1 (w = zbar) or -1 (w = z)
    const cd inv_w = side == 0 ? q.inv_zbar : q.inv_z;
    // mu = i sgn 2 pi delta / w, u = e^mu
    const double turn = sgn * kTwoPi;
    const Lanes mu_r = (-turn * inv_w.imag()) * delta, mu_i = (turn * inv_w.real()) * delta;
    Lanes e_r, e_i;  // u - 1
    expm1_lanes(mu_r, mu_i, turn * turn * std::norm(inv_w) * max_delta2, e_r, e_i);
    const Lanes u_r = 1.0 + e_r, u_i = e_i;
    const Lanes u2 = u_r * u_r + u_i * u_i;
    const Lanes inv_u_r = u_r / u2, inv_u_i = -u_i / u2;
    // T(t, delta) = R(t) exp(i delta sum_{n>=1} P_{n+1} t^n) = sum_n T_n t^n
    const cd* pole = q.tail_p[side];
    Lanes x_r[kTailOrder + 1] = {}, x_i[kTailOrder + 1] = {};
    for (int n = 1; n <= kTailOrder; ++n) {
      x_r[n] = -pole[n + 1].imag() * delta;
      x_i[n] = pole[n + 1].real() * delta;
    }
    Lanes ex_r[kTailOrder + 1] = {}, ex_i[kTailOrder + 1] = {};
    ex_r[0] = Lanes{} + 1.0;
    for (int n = 1; n <= kTailOrder; ++n) {
      Lanes acc_r{}, acc_i{};
      for (int m = 1; m <= n; ++m) {
        acc_r += static_cast<double>(m) * (x_r[m] * ex_r[n - m] - x_i[m] * ex_i[n - m]);
        acc_i += static_cast<double>(m) * (x_r[m] * ex_i[n - m] + x_i[m] * ex_r[n - m]);
      }
      ex_r[n] = acc_r * kInverse[n];
      ex_i[n] = acc_i * kInverse[n];
    }
    for (int n = 0; n <= kTailOrder; ++n) {
      Lanes t_r{}, t_i{};
      for (int m = 0; m <= n; ++m) {
        const double rr = q.tail_r[side][m].real(), ri = q.tail_r[side][m].imag();
        t_r += rr * ex_r[n - m] - ri * ex_i[n - m];
        t_i += rr * ex_i[n - m] + ri * ex_r[n - m];
      }
      store_lanes(block.t_r[f][n] + offset, t_r);
      store_lanes(block.t_i[f][n] + offset, t_i);
    }
    // Li_0 / u = 1 / (1 - u) = -1 / e
    Lanes li_r[kTailOrder + 1] = {}, li_i[kTailOrder + 1] = {};
    const Lanes e2 = e_r * e_r + e_i * e_i;
    li_r[0] = -e_r / e2;
    li_i[0] = e_i / e2;
    bool any_series = false, any_expansion = false;
    for (int l = 0; l < L; ++l) (u2[l] < 0.25 ? any_series : any_expansion) = true;
    Lanes series_r[kTailOrder + 1] = {}, series_i[kTailOrder + 1] = {};
    if (any_series) {
      // sum_{j>=1} u^(j-1) j^-p, p = 1..kTailOrder (p = 1: -log(1 - u) / u).
      // Each lane stops on its own (a lane's sum must not depend on the
      // others: the lanes are grouped by 8, 4 or 2 by the instruction set).
      Lanes active;  // 1 while the lane sums, else 0 (set lane by lane: GCC 12
                     // fails on these masks in the AVX-512 version)
      for (int l = 0; l < L; ++l) active[l] = u2[l] < 0.25 ? 1.0 : 0.0;
      Lanes power_r = Lanes{} + 1.0, power_i{}, power2 = Lanes{} + 1.0;
      for (int j = 1; j <= kSeriesTerms; ++j) {
        for (int p = 1; p <= kTailOrder; ++p) {
          const Lanes add_r = table.inverse_power[j][p - 1] * power_r;
          const Lanes add_i = table.inverse_power[j][p - 1] * power_i;
          series_r[p] += active * add_r;
          series_i[p] += active * add_i;
        }
        // The lane's largest term left, |u|^j / j, is below 1e-16.
        power2 *= u2;
        const double inv2 = table.inverse_power[j][0] * table.inverse_power[j][0];
        for (int l = 0; l < L; ++l)
          if (power2[l] * inv2 < 1e-32) active[l] = 0.0;
        if (!any_lane(active)) break;
        const Lanes nr = power_r * u_r - power_i * u_i;
        power_i = power_r * u_i + power_i * u_r;
        power_r = nr;
      }
    }
    Lanes expansion_r[kTailOrder + 1] = {}, expansion_i[kTailOrder + 1] = {};
    if (any_expansion) {
      // m = mu reduced to |Im m| <= pi; the lanes that use the series get a
      // harmless m = -1 here.
      Lanes m_r{}, m_i{}, log_minus_r{}, log_minus_i{}, li1_r{}, li1_i{};
      for (int l = 0; l < L; ++l) {
        const bool use = u2[l] >= 0.25;
        const double turns = std::nearbyint(mu_i[l] / kTwoPi);
        const cd m = use ? cd(mu_r[l], mu_i[l] - kTwoPi * turns) : cd(-1.0, 0.0);
        const cd log_minus = log_finite(-m);
        // Li_1 = -log(1 - u) = -log(-e)
        const cd li1 = use ? -log_finite(cd(-e_r[l], -e_i[l])) : cd(0.0);
        m_r[l] = m.real();
        m_i[l] = m.imag();
        log_minus_r[l] = log_minus.real();
        log_minus_i[l] = log_minus.imag();
        li1_r[l] = li1.real();
        li1_i[l] = li1.imag();
      }
      expansion_r[1] = li1_r * inv_u_r - li1_i * inv_u_i;
      expansion_i[1] = li1_r * inv_u_i + li1_i * inv_u_r;
      Lanes mp_r[kTailOrder + 1] = {}, mp_i[kTailOrder + 1] = {};  // m^n / n!
      mp_r[0] = Lanes{} + 1.0;
      for (int n = 1; n <= kTailOrder; ++n) {
        mp_r[n] = (mp_r[n - 1] * m_r - mp_i[n - 1] * m_i) * kInverse[n];
        mp_i[n] = (mp_r[n - 1] * m_i + mp_i[n - 1] * m_r) * kInverse[n];
      }
      // Each lane stops on its own, as above.
      Lanes active;  // 1 while the lane sums, else 0
      for (int l = 0; l < L; ++l) active[l] = u2[l] >= 0.25 ? 1.0 : 0.0;
      const Lanes m_abs2 = m_r * m_r + m_i * m_i;
      const Lanes m2_r = m_r * m_r - m_i * m_i, m2_i = 2.0 * m_r * m_i;
      Lanes power_r = m2_r * m_r - m2_i * m_i, power_i = m2_r * m_i + m2_i * m_r;  // m^3
      Lanes power2 = m_abs2 * m_abs2 * m_abs2;
      Lanes sums_r[kTailOrder + 1] = {}, sums_i[kTailOrder + 1] = {};
      for (int i = 0; i < PolylogTable::kTerms; ++i) {
        Lanes term_r = power_r, term_i = power_i;
        for (int p = 2; p <= kTailOrder; ++p) {
          const Lanes add_r = table.coef[p - 2][i] * term_r;
          const Lanes add_i = table.coef[p - 2][i] * term_i;
          sums_r[p] += active * add_r;
          sums_i[p] += active * add_i;
          const Lanes nr = term_r * m_r - term_i * m_i;
          term_i = term_r * m_i + term_i * m_r;
          term_r = nr;
        }
        const double coef2 = table.coef[0][i] * table.coef[0][i];
        for (int l = 0; l < L; ++l)
          if (coef2 * power2[l] < 1e-32) active[l] = 0.0;
        if (!any_lane(active)) break;
        const Lanes nr = power_r * m2_r - power_i * m2_i;
        power_i = power_r * m2_i + power_i * m2_r;
        power_r = nr;
        power2 *= m_abs2 * m_abs2;
      }
      for (int p = 2; p <= kTailOrder; ++p) {
        Lanes li_pr{}, li_pi{};
        for (int n = 0; n <= p - 2; ++n) {
          li_pr += kZeta[p - n] * mp_r[n];
          li_pi += kZeta[p - n] * mp_i[n];
        }
        // + m^{p-1}/(p-1)! (H_{p-1} - log(-m)) - m^p / (2 p!) + the odd-zeta sum
        const Lanes h_r = kHarmonic[p - 1] - log_minus_r, h_i = -log_minus_i;
        li_pr += mp_r[p - 1] * h_r - mp_i[p - 1] * h_i - 0.5 * mp_r[p] + sums_r[p];
        li_pi += mp_r[p - 1] * h_i + mp_i[p - 1] * h_r - 0.5 * mp_i[p] + sums_i[p];
        expansion_r[p] = li_pr * inv_u_r - li_pi * inv_u_i;
        expansion_i[p] = li_pr * inv_u_i + li_pi * inv_u_r;
      }
    }
    for (int p = 1; p <= kTailOrder; ++p) {
      li_r[p] = u2 < 0.25 ? series_r[p] : expansion_r[p];
      li_i[p] = u2 < 0.25 ? series_i[p] : expansion_i[p];
    }
    for (int p = 0; p <= kTailOrder; ++p) {
      store_lanes(block.li_r[f][p] + offset, li_r[p]);
      store_lanes(block.li_i[f][p] + offset, li_i[p]);
    }
    store_lanes(block.u_r[f] + offset, u_r);
    store_lanes(block.u_i[f] + offset, u_i);
    // exp(rho shift delta / w)
    const double rho_shift = (side == 0 ? 1.0 : -1.0) * q.shift;
    Lanes s_r, s_i;
    exp_lanes(Lanes((rho_shift * inv_w.real()) * delta), Lanes((rho_shift * inv_w.imag()) * delta),
              rho_shift * rho_shift * std::norm(inv_w) * max_delta2, s_r, s_i);
    store_lanes(block.shift_r[f] + offset, s_r);
    store_lanes(block.shift_i[f] + offset, s_i);
  }
}

template <int L>
[[gnu::always_inline]] inline void family_bases_block(const CaseData& q, BlockBase& block) {
  for (int offset = 0; offset < kLanes; offset += L) family_bases_lanes<L>(q, block, offset);
}
[[gnu::target("arch=x86-64-v4")]] void family_bases_avx512(const CaseData& q, BlockBase& block) {
  family_bases_block<8>(q, block);
}
[[gnu::target("arch=x86-64-v3")]] void family_bases_avx2(const CaseData& q, BlockBase& block) {
  family_bases_block<4>(q, block);
}
void family_bases_baseline(const CaseData& q, BlockBase& block) { family_bases_block<2>(q, block); }

// G(delta) minus its singular part at `lanes` (<= kLanes) samples on one
// side of delta = 0 (all of the same sign). Inlined into one function per
// instruction set (below).
template <int L>
[[gnu::always_inline]] inline void kernel_smooth_lanes_body(const CaseData& q, ModeTable& modes,
                                                            const BlockBase& block, int offset,
                                                            double eps, long max_modes, cd* out) {
  using Lanes = Vec<L>;
  const int lanes = std::min(L, block.lanes - offset);
  Lanes delta;
  load_lanes(delta, block.delta + offset);
  const bool downstream = delta[0] > 0.0;
  const double max_delta2 = block_max_delta2(block);
  Lanes delta_power[kTaylorTerms];
  delta_power[0] = Lanes{} + 1.0;
  for (int d = 1; d < kTaylorTerms; ++d) delta_power[d] = delta_power[d - 1] * delta;
  // The two families of modes of this side of the chord: s = sgn 2 pi (j' + c),
  // j' >= 0, c in (0, 1]: j >= j0 (s > 0) and j < 0 (s < 0); downstream poles
  // are the upper ones (rho = sign s), upstream the lower ones (rho = -sign s).
  // The reference terms of a family are prefactor u^j' sum_p coef[p] / (j' + 1)^p,
  // u = exp(i sgn 2 pi delta / w), and their sum is prefactor sum_p coef[p] Li_p(u) / u.
  const double* c_family = q.family_c;
  const Lanes zero{}, one = zero + 1.0;
  constexpr double kLargestReference2 = 1e8;  // |first reference term|^2 / |coefficients|^2
  Lanes closed_r{}, closed_i{}, rem_r{}, rem_i{};
  Lanes fam_ur[2] = {}, fam_ui[2] = {}, coef_r[2][kTailOrder + 1] = {},
        coef_i[2][kTailOrder + 1] = {};
  Lanes prefactor_r[2] = {}, prefactor_i[2] = {};
  // Per lane and family: are the reference terms subtracted? Their largest,
  // the first, is |prefactor| times the coefficients; near M = 1 at high k
  // the shift makes it grow like exp(h M^2 k e delta / (beta |z|^2)) (the
  // large-|s| expansion is poor for the modes below cut-on), and subtracting
  // terms of 1e8 and more from the mode sum and adding them back in closed
  // form would leave only the noise of their rounding. Those lanes sum the
  // modes directly: there |u| is small, so the plain sum converges fast.
  Lanes use_ref[2] = {};
  for (int f = 0; f < 2; ++f) {
    const double sgn = f == 0 ? 1.0 : -1.0;
    const int side = (f == 0) == downstream ? 0 : 1;  // rho = +1 (w = zbar) or -1 (w = z)
    const cd inv_w = side == 0 ? q.inv_zbar : q.inv_z;
    Lanes t_r[kTailOrder + 1], t_i[kTailOrder + 1], li_r[kTailOrder + 1], li_i[kTailOrder + 1];
    load_lanes(fam_ur[f], block.u_r[f] + offset);
    load_lanes(fam_ui[f], block.u_i[f] + offset);
    for (int p = 0; p <= kTailOrder; ++p) {
      load_lanes(t_r[p], block.t_r[f][p] + offset);
      load_lanes(t_i[p], block.t_i[f][p] + offset);
      load_lanes(li_r[p], block.li_r[f][p] + offset);
      load_lanes(li_i[p], block.li_i[f][p] + offset);
    }
    Lanes shift_r, shift_i;
    load_lanes(shift_r, block.shift_r[f] + offset);
    load_lanes(shift_i, block.shift_i[f] + offset);
    // 1 / s^n = (sgn / 2 pi)^n sum_l binom(n + l - 1, l) b^l / (j' + 1)^{n + l}, b = 1 - c,
    // so coef[p] = sum_{n=1}^{p} T_n (sgn / 2 pi)^n binom(p - 1, p - n) b^(p - n).
    coef_r[f][0] = t_r[0];
    coef_i[f][0] = t_i[0];
    for (int pp = 1; pp <= kTailOrder; ++pp) {
      Lanes acc_r{}, acc_i{};
      for (int n = 1; n <= pp; ++n) {
        acc_r += q.coef_weight[f][pp][n] * t_r[n];
        acc_i += q.coef_weight[f][pp][n] * t_i[n];
      }
      coef_r[f][pp] = acc_r;
      coef_i[f][pp] = acc_i;
    }
    // prefactor = exp(i sgn 2 pi c delta / w) exp(rho shift delta / w)
    const double turn = sgn * kTwoPi * c_family[f];
    Lanes er, ei;
    exp_lanes(-turn * inv_w.imag() * delta, turn * inv_w.real() * delta,
              turn * turn * std::norm(inv_w) * max_delta2, er, ei);
    prefactor_r[f] = er * shift_r - ei * shift_i;
    prefactor_i[f] = er * shift_i + ei * shift_r;
    const Lanes prefactor2 = prefactor_r[f] * prefactor_r[f] + prefactor_i[f] * prefactor_i[f];
    use_ref[f] = prefactor2 < kLargestReference2 ? one : zero;
    Lanes sum_r{}, sum_i{};
    for (int p = 0; p <= kTailOrder; ++p) {
      sum_r += coef_r[f][p] * li_r[p] - coef_i[f][p] * li_i[p];
      sum_i += coef_r[f][p] * li_i[p] + coef_i[f][p] * li_r[p];
    }
    const Lanes add_r = prefactor_r[f] * sum_r - prefactor_i[f] * sum_i;
    const Lanes add_i = prefactor_r[f] * sum_i + prefactor_i[f] * sum_r;
    closed_r += use_ref[f] > 0.0 ? add_r : zero;
    closed_i += use_ref[f] > 0.0 ? add_i : zero;
  }
  if (downstream) {
    const double wr = q.wake_residue.real(), wi = q.wake_residue.imag();
    Lanes phase_r, phase_i;
    load_lanes(phase_r, block.wake_r + offset);
    load_lanes(phase_i, block.wake_i + offset);
    closed_r += wr * phase_r - wi * phase_i;
    closed_i += wr * phase_i + wi * phase_r;
  }
  const double eps2 = eps * eps;
  for (int side = 0; side < 2; ++side) {  // the family
    const Lanes ur = fam_ur[side], ui = fam_ui[side];
    const Lanes* cr = coef_r[side];
    const Lanes* ci = coef_i[side];
    const Lanes ratio2 = ur * ur + ui * ui;
    // Terms decay like u^j / j^tail_power: j^-(kTailOrder + 1) with the
    // reference terms subtracted, j^0 without.
    const Lanes tail_power = use_ref[side] > 0.0 ? zero + static_cast<double>(kTailOrder) : zero;
    Lanes ref_r{}, ref_i{}, last_r{}, last_i{}, sum_r{}, sum_i{}, count{}, small_in_row{};
    Lanes running = one;
    // exp(i ref_alpha delta) of successive reference terms is geometric with
    // ratio u; it is recomputed directly every kReanchor terms.
    constexpr long kReanchor = 32;
    bool ref_valid = false;
    const long first_ref = side == 0 ? q.j0 : 0;  // n of j' = 0
    for (long n = 0;; ++n) {
      const long j = side == 0 ? n : -n - 1;
      const Mode& mode = modes.get(j);
      Lanes term_r{}, term_i{};
      cd ref_alpha = 0.0;
      if (mode.has_ref) {
        ref_alpha = downstream ? mode.ref_up_alpha : mode.ref_lo_alpha;
        if (ref_valid && n % kReanchor != 0) {
          const Lanes nr = ref_r * ur - ref_i * ui;
          ref_i = ref_r * ui + ref_i * ur;
          ref_r = nr;
        } else {
          // The first reference term's exponent, (s - i rho shift) delta / w with
          // s = sgn 2 pi c, is the family's prefactor.
          if (n == first_ref) {
            ref_r = prefactor_r[side];
            ref_i = prefactor_i[side];
          } else {
            for (int l = 0; l < L; ++l) {
              const cd anchor = exp_finite(kI * ref_alpha * delta[l]);
              ref_r[l] = anchor.real();
              ref_i[l] = anchor.imag();
            }
          }
          ref_valid = true;
        }
      } else {
        ref_valid = false;
      }
      const ModeSide& here = mode.side[downstream ? 0 : 1];
      const double x2 = here.reach2 * max_delta2;
      if (here.any && x2 < 0.25) {
        const int degree = taylor_degree(x2);  // sum_k taylor[k] delta^k
        Lanes er = zero + here.taylor[0].real(), ei = zero + here.taylor[0].imag();
        for (int d = 1; d <= degree; ++d) {
          er += here.taylor[d].real() * delta_power[d];
          ei += here.taylor[d].imag() * delta_power[d];
        }
        if (mode.has_ref) {
          term_r = ref_r * er - ref_i * ei;
          term_i = ref_r * ei + ref_i * er;
        } else {
          term_r = er;
          term_i = ei;
        }
      } else if (here.any) {
        for (int r = 0; r < 2; ++r) {
          if (mode.upper[r] != downstream) continue;
          // exp(i alpha delta) = exp(i ref_alpha delta) exp(i (alpha - ref_alpha) delta)
          const cd d_alpha = mode.has_ref ? mode.alpha[r] - ref_alpha : mode.alpha[r];
          Lanes er, ei;
          exp_lanes(-d_alpha.imag() * delta, d_alpha.real() * delta,
                    std::norm(d_alpha) * max_delta2, er, ei);
          if (mode.has_ref) {
            const Lanes vr = ref_r * er - ref_i * ei;
            ei = ref_r * ei + ref_i * er;
            er = vr;
          }
          const double rr = mode.residue[r].real(), ri = mode.residue[r].imag();
          term_r += rr * er - ri * ei;
          term_i += rr * ei + ri * er;
        }
      }
      if (mode.has_ref) {
        const double inv = 1.0 / static_cast<double>(n - first_ref + 1);
        Lanes pr = cr[kTailOrder], pi = ci[kTailOrder];
        for (int p = kTailOrder - 1; p >= 0; --p) {
          pr = cr[p] + inv * pr;
          pi = ci[p] + inv * pi;
        }
        const Lanes sub_r = pr * ref_r - pi * ref_i, sub_i = pr * ref_i + pi * ref_r;
        term_r -= use_ref[side] > 0.0 ? sub_r : zero;
        term_i -= use_ref[side] > 0.0 ? sub_i : zero;
      }
      // Lanes that have converged keep their sums.
      sum_r += running * term_r;
      sum_i += running * term_i;
      last_r += running * (term_r - last_r);
      last_i += running * (term_i - last_i);
      count += running;
      // Terms decay like u^j / j^(kTailOrder + 1). Stop when both the term
      // and the estimated rest of the series are below eps, twice in a row.
      const double s = q.sigma0 + kTwoPi * static_cast<double>(j);
      const bool beyond_cut_on = side == 0 ? s > q.cut_on_hi : s < q.cut_on_lo;
      if (beyond_cut_on && n >= 2) {
        const Lanes weight = tail_power / static_cast<double>(n + 1);
        const Lanes term2 = term_r * term_r + term_i * term_i;
        const Lanes dr = 1.0 - ur + weight * ur;
        const Lanes di = weight * ui - ui;
        // term2 < eps2 and term2 ratio2 < eps2 dd in one comparison: GCC 12
        // turns combined lane masks into scalar code.
        const Lanes dd = dr * dr + di * di;
        const Lanes larger = ratio2 > dd ? ratio2 : dd;
        small_in_row = term2 * larger < eps2 * dd ? small_in_row + 1.0 : zero;
      } else {
        small_in_row = zero;
      }
      running = small_in_row >= 2.0 ? zero : running;
      // Any lane still running? (a pairwise sum: shorter than a chain of L adds)
      double running_sum[L];
      std::memcpy(running_sum, &running, sizeof running_sum);
      for (int width = L / 2; width >= 1; width /= 2)
        for (int l = 0; l < width; ++l) running_sum[l] += running_sum[l + width];
      // Every running lane has summed n + 1 terms.
      if (running_sum[0] == 0.0 || n + 1 >= max_modes) break;
    }
    // Estimate of the rest: exact to leading order for u^j / j^(kTailOrder + 1),
    // last u / (1 - u + kTailOrder u / count).
    const Lanes weight = tail_power / count;
    const Lanes den_r = 1.0 - ur + weight * ur, den_i = weight * ui - ui;
    const Lanes num_r = last_r * ur - last_i * ui, num_i = last_r * ui + last_i * ur;
    const Lanes den2 = den_r * den_r + den_i * den_i;
    const Lanes tail_r = (num_r * den_r + num_i * den_i) / den2;
    const Lanes tail_i = (num_i * den_r - num_r * den_i) / den2;
    rem_r += sum_r + tail_r;
    rem_i += sum_i + tail_i;
  }
  // g = +-i (closed + remainder), minus the singular part.
  const Lanes total_r = closed_r + rem_r, total_i = closed_i + rem_i;
  const double sign = downstream ? 1.0 : -1.0;
  Lanes singular_r, singular_i;
  load_lanes(singular_r, block.singular_r + offset);
  load_lanes(singular_i, block.singular_i + offset);
  const Lanes g_r = -sign * total_i - singular_r;
  const Lanes g_i = sign * total_r - singular_i;
  for (int l = 0; l < lanes; ++l) out[offset + l] = cd(g_r[l], g_i[l]);
}

// One function per instruction set; each covers the block in chunks of its
// vector length.
template <int L>
[[gnu::always_inline]] inline void kernel_smooth_block(const CaseData& q, ModeTable& modes,
                                                       const BlockBase& block, double eps,
                                                       long max_modes, cd* out) {
  for (int offset = 0; offset < block.lanes; offset += L)
    kernel_smooth_lanes_body<L>(q, modes, block, offset, eps, max_modes, out);
}
[[gnu::target("arch=x86-64-v4")]] void kernel_smooth_lanes_avx512(const CaseData& q,
                                                                  ModeTable& modes,
                                                                  const BlockBase& block,
                                                                  double eps, long max_modes,
                                                                  cd* out) {
  kernel_smooth_block<8>(q, modes, block, eps, max_modes, out);
}
[[gnu::target("arch=x86-64-v3")]] void kernel_smooth_lanes_avx2(const CaseData& q, ModeTable& modes,
                                                                const BlockBase& block, double eps,
                                                                long max_modes, cd* out) {
  kernel_smooth_block<4>(q, modes, block, eps, max_modes, out);
}
void kernel_smooth_lanes_baseline(const CaseData& q, ModeTable& modes, const BlockBase& block,
                                  double eps, long max_modes, cd* out) {
  kernel_smooth_block<2>(q, modes, block, eps, max_modes, out);
}

// The instruction set of the vectorised parts: 3 AVX-512, 2 AVX2 with FMA,
// 1 the baseline. The environment variable ASTROMIC_SIMD ("avx512", "avx2"
// or "baseline") caps it, so that the tests can check every version.
int simd_level() {
  static const int level = [] {
    __builtin_cpu_init();
    int best = 1;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) best = 2;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512cd"))
      best = 3;
    const char* cap = std::getenv("ASTROMIC_SIMD");
    if (cap && std::string(cap) == "avx2") best = std::min(best, 2);
    if (cap && std::string(cap) == "baseline") best = 1;
    return best;
  }();
  return level;
}

// The version of `name` for the processor, picked once.
#define ASTROMIC_SMITH_PICK(name) \
  (simd_level() == 3 ? &name##_avx512 : simd_level() == 2 ? &name##_avx2 : &name##_baseline)

BlockBase make_block_base(const CaseData& q, const double* deltas, int lanes) {
  BlockBase block;
  block.lanes = lanes;
  for (int l = 0; l < kLanes; ++l) {
    const double delta = deltas[std::min(l, lanes - 1)];
    block.delta[l] = delta;
    const cd singular = singular_kernel(q, delta);
    block.singular_r[l] = singular.real();
    block.singular_i[l] = singular.imag();
    const cd wake = std::polar(1.0, -q.k * delta);
    block.wake_r[l] = wake.real();
    block.wake_i[l] = wake.imag();
  }
  static const auto families = ASTROMIC_SMITH_PICK(family_bases);
  families(q, block);
  return block;
}

void kernel_smooth_lanes(const CaseData& q, ModeTable& modes, const BlockBase& block, double eps,
                         long max_modes, cd* out) {
  static const auto implementation = ASTROMIC_SMITH_PICK(kernel_smooth_lanes);
  implementation(q, modes, block, eps, max_modes, out);
}

cd kernel_smooth(const CaseData& q, ModeTable& modes, double delta, double eps, long max_modes) {
  cd out;
  kernel_smooth_lanes(q, modes, make_block_base(q, &delta, 1), eps, max_modes, &out);
  return out;
}

// Tables that depend on m only, made once per process and never changed
// (std::map nodes do not move, so the references stay valid).
template <typename Make>
const std::vector<double>& table_for(std::map<int, std::vector<double>>& tables, int m, Make make) {
  static std::mutex guard;
  std::lock_guard<std::mutex> lock(guard);
  std::vector<double>& table = tables[m];
  if (table.empty()) table = make(m);
  return table;
}

// cos(pi i / m), i = 0..m (Chebyshev-Lobatto points).
const std::vector<double>& lobatto_points(int m) {
  static std::map<int, std::vector<double>> tables;
  return table_for(tables, m, [](int mm) {
    std::vector<double> points(static_cast<std::size_t>(mm + 1));
    for (int i = 0; i <= mm; ++i) points[static_cast<std::size_t>(i)] = std::cos(kPi * i / mm);
    return points;
  });
}

// The (m + 1) x (m + 1) matrix that maps values at the Lobatto points to
// Chebyshev coefficients, a_n = (2/m) sum'' f_i cos(pi n i / m) (a_0 and
// a_m halved), stored by columns (element [i (m + 1) + n]).
const std::vector<double>& chebyshev_transform(int m) {
  static std::map<int, std::vector<double>> tables;
  return table_for(tables, m, [](int mm) {
    const std::size_t size = static_cast<std::size_t>(mm + 1);
    std::vector<double> matrix(size * size);
    for (int n = 0; n <= mm; ++n) {
      const double outer = ((n == 0 || n == mm) ? 1.0 : 2.0) / static_cast<double>(mm);
      for (int i = 0; i <= mm; ++i) {
        const double inner = (i == 0 || i == mm) ? 0.5 : 1.0;
        const long turn = (static_cast<long>(n) * i) % (2 * mm);
        matrix[static_cast<std::size_t>(i) * size + static_cast<std::size_t>(n)] =
            outer * inner * std::cos(kPi * static_cast<double>(turn) / mm);
      }
    }
    return matrix;
  });
}

// sum_n coef[n] T_n(u) at `count` points u (Clenshaw), kLanes x kBlocks at a
// time so that the recurrences overlap; inlined per instruction set below.
template <int L>
[[gnu::always_inline]] inline void chebyshev_sum_body(const double* coef_r, const double* coef_i,
                                                      int degree, const double* u, double* out_r,
                                                      double* out_i, std::size_t count) {
  using Lanes = Vec<L>;
  constexpr std::size_t kBlocks = 32 / L, kStep = kBlocks * L;
  for (std::size_t start = 0; start < count; start += kStep) {
    Lanes x[kBlocks] = {}, b1r[kBlocks] = {}, b1i[kBlocks] = {}, b2r[kBlocks] = {},
          b2i[kBlocks] = {};
    for (std::size_t b = 0; b < kBlocks; ++b) {
      for (std::size_t l = 0; l < static_cast<std::size_t>(L); ++l) {
        const std::size_t index = start + b * static_cast<std::size_t>(L) + l;
        x[b][l] = index < count ? u[index] : 0.0;
      }
    }
    for (int n = degree; n >= 1; --n) {
      const double cr = coef_r[n], ci = coef_i[n];
      for (std::size_t b = 0; b < kBlocks; ++b) {
        const Lanes two_x = x[b] + x[b];
        const Lanes next_r = cr + two_x * b1r[b] - b2r[b];
        const Lanes next_i = ci + two_x * b1i[b] - b2i[b];
        b2r[b] = b1r[b];
        b2i[b] = b1i[b];
        b1r[b] = next_r;
        b1i[b] = next_i;
      }
    }
    for (std::size_t b = 0; b < kBlocks; ++b) {
      const Lanes sum_r = coef_r[0] + x[b] * b1r[b] - b2r[b];
      const Lanes sum_i = coef_i[0] + x[b] * b1i[b] - b2i[b];
      for (std::size_t l = 0; l < static_cast<std::size_t>(L); ++l) {
        const std::size_t index = start + b * static_cast<std::size_t>(L) + l;
        if (index < count) {
          out_r[index] = sum_r[l];
          out_i[index] = sum_i[l];
        }
      }
    }
  }
}
[[gnu::target("arch=x86-64-v4")]] void chebyshev_sum_avx512(const double* coef_r,
                                                            const double* coef_i, int degree,
                                                            const double* u, double* out_r,
                                                            double* out_i, std::size_t count) {
  chebyshev_sum_body<8>(coef_r, coef_i, degree, u, out_r, out_i, count);
}
[[gnu::target("arch=x86-64-v3")]] void chebyshev_sum_avx2(const double* coef_r,
                                                          const double* coef_i, int degree,
                                                          const double* u, double* out_r,
                                                          double* out_i, std::size_t count) {
  chebyshev_sum_body<4>(coef_r, coef_i, degree, u, out_r, out_i, count);
}
void chebyshev_sum_baseline(const double* coef_r, const double* coef_i, int degree, const double* u,
                            double* out_r, double* out_i, std::size_t count) {
  chebyshev_sum_body<2>(coef_r, coef_i, degree, u, out_r, out_i, count);
}
void chebyshev_sum(const double* coef_r, const double* coef_i, int degree, const double* u,
                   double* out_r, double* out_i, std::size_t count) {
  static const auto implementation = ASTROMIC_SMITH_PICK(chebyshev_sum);
  implementation(coef_r, coef_i, degree, u, out_r, out_i, count);
}

// Solves A X = B for the augmented n x (n + rhs) matrix [A | B] by LU with
// partial pivoting; X replaces B. Each row is `width` Lanes (real and
// imaginary parts apart, zero padded), so that the row updates are whole
// vectors: an update may start below the diagonal, where the entries are
// never read again. Returns false if A is singular. For the collocation
// systems here (n <= 32, two right-hand sides) this is several times faster
// than LAPACK's zgesv, whose call overhead dominates at this size.
template <int L>
[[gnu::always_inline]] inline bool solve_augmented_body(double* flat_r, double* flat_i, int n,
                                                        int rhs, int row_length) {
  using Lanes = Vec<L>;
  Lanes* const re = reinterpret_cast<Lanes*>(flat_r);
  Lanes* const im = reinterpret_cast<Lanes*>(flat_i);
  const int width = row_length / L;
  const auto at = [row_length](int i, int j) { return i * row_length + j; };
  for (int k = 0; k < n; ++k) {
    int pivot = k;
    double best = -1.0;
    for (int i = k; i < n; ++i) {
      const double size = flat_r[at(i, k)] * flat_r[at(i, k)] + flat_i[at(i, k)] * flat_i[at(i, k)];
      if (size > best) {
        best = size;
        pivot = i;
      }
    }
    if (!(best > 0.0)) return false;
    if (pivot != k) {
      for (int v = 0; v < width; ++v) {
        std::swap(re[k * width + v], re[pivot * width + v]);
        std::swap(im[k * width + v], im[pivot * width + v]);
      }
    }
    const double inv_r = flat_r[at(k, k)] / best, inv_i = -flat_i[at(k, k)] / best;
    const Lanes* row_r = re + k * width;
    const Lanes* row_i = im + k * width;
    for (int i = k + 1; i < n; ++i) {
      Lanes* target_r = re + i * width;
      Lanes* target_i = im + i * width;
      const double a_r = flat_r[at(i, k)], a_i = flat_i[at(i, k)];
      const double l_r = a_r * inv_r - a_i * inv_i;
      const double l_i = a_r * inv_i + a_i * inv_r;
      for (int v = k / L; v < width; ++v) {
        target_r[v] -= l_r * row_r[v] - l_i * row_i[v];
        target_i[v] -= l_r * row_i[v] + l_i * row_r[v];
      }
    }
  }
  // Back substitution, one right-hand side at a time: y holds the unknowns
  // found so far and zeros elsewhere, so that each row's sum runs over whole
  // vectors (the entries below the diagonal are finite and meet zeros).
  constexpr int kMaxRow = 256;  // doubles per row: n up to 250 (max_points is at most 128)
  if (row_length > kMaxRow) return false;
  for (int c = n; c < n + rhs; ++c) {
    alignas(64) double y_store_r[kMaxRow] = {}, y_store_i[kMaxRow] = {};
    Lanes* const y_r = reinterpret_cast<Lanes*>(y_store_r);
    Lanes* const y_i = reinterpret_cast<Lanes*>(y_store_i);
    for (int i = n - 1; i >= 0; --i) {
      // Eight partial sums, one per position modulo 8, whatever the vector
      // length (kGroup vectors of L lanes), added in a fixed tree: the
      // rounding is the same on every instruction set.
      constexpr int kGroup = kLanes / L;
      Lanes sum_r[kGroup] = {}, sum_i[kGroup] = {};
      const Lanes* a_r = re + i * width;
      const Lanes* a_i = im + i * width;
      for (int v = i / kLanes * kGroup; v < width; v += kGroup) {
        for (int g = 0; g < kGroup; ++g) {
          sum_r[g] += a_r[v + g] * y_r[v + g] - a_i[v + g] * y_i[v + g];
          sum_i[g] += a_r[v + g] * y_i[v + g] + a_i[v + g] * y_r[v + g];
        }
      }
      double part_r[kLanes], part_i[kLanes];
      std::memcpy(part_r, sum_r, sizeof part_r);
      std::memcpy(part_i, sum_i, sizeof part_i);
      for (int half = kLanes / 2; half >= 1; half /= 2) {
        for (int l = 0; l < half; ++l) {
          part_r[l] += part_r[l + half];
          part_i[l] += part_i[l + half];
        }
      }
      const double x_r = flat_r[at(i, c)] - part_r[0], x_i = flat_i[at(i, c)] - part_i[0];
      const double d_r = flat_r[at(i, i)], d_i = flat_i[at(i, i)];
      const double d2 = d_r * d_r + d_i * d_i;
      const double value_r = (x_r * d_r + x_i * d_i) / d2;
      const double value_i = (x_i * d_r - x_r * d_i) / d2;
      y_store_r[i] = value_r;
      y_store_i[i] = value_i;
      flat_r[at(i, c)] = value_r;
      flat_i[at(i, c)] = value_i;
    }
  }
  return true;
}
[[gnu::target("arch=x86-64-v4")]] bool solve_augmented_avx512(double* re, double* im, int n,
                                                              int rhs, int row_length) {
  return solve_augmented_body<8>(re, im, n, rhs, row_length);
}
[[gnu::target("arch=x86-64-v3")]] bool solve_augmented_avx2(double* re, double* im, int n, int rhs,
                                                            int row_length) {
  return solve_augmented_body<4>(re, im, n, rhs, row_length);
}
bool solve_augmented_baseline(double* re, double* im, int n, int rhs, int row_length) {
  return solve_augmented_body<2>(re, im, n, rhs, row_length);
}
// The collocation systems' right-hand sides (plunge, pitch) and the row
// length of [A | B] padded to whole Lanes.
constexpr int kAugmentedRhs = 2;
std::size_t augmented_row_length(int n) {
  return static_cast<std::size_t>((n + kAugmentedRhs + kLanes - 1) / kLanes * kLanes);
}

bool solve_augmented(double* re, double* im, int n, int rhs, int row_length) {
  static const auto implementation = ASTROMIC_SMITH_PICK(solve_augmented);
  return implementation(re, im, n, rhs, row_length);
}

// out += column * (value_r, value_i), vectorised per instruction set.
[[gnu::always_inline]] inline void add_scaled_column_body(const double* __restrict column,
                                                          double value_r, double value_i,
                                                          double* __restrict out_r,
                                                          double* __restrict out_i,
                                                          std::size_t size) {
  for (std::size_t n = 0; n < size; ++n) {
    out_r[n] += column[n] * value_r;
    out_i[n] += column[n] * value_i;
  }
}
[[gnu::target("arch=x86-64-v4")]] void add_scaled_column_avx512(const double* column,
                                                                double value_r, double value_i,
                                                                double* out_r, double* out_i,
                                                                std::size_t size) {
  add_scaled_column_body(column, value_r, value_i, out_r, out_i, size);
}
[[gnu::target("arch=x86-64-v3")]] void add_scaled_column_avx2(const double* column, double value_r,
                                                              double value_i, double* out_r,
                                                              double* out_i, std::size_t size) {
  add_scaled_column_body(column, value_r, value_i, out_r, out_i, size);
}
void add_scaled_column_baseline(const double* column, double value_r, double value_i, double* out_r,
                                double* out_i, std::size_t size) {
  add_scaled_column_body(column, value_r, value_i, out_r, out_i, size);
}
void add_scaled_column(const double* column, double value_r, double value_i, double* out_r,
                       double* out_i, std::size_t size) {
  static const auto implementation = ASTROMIC_SMITH_PICK(add_scaled_column);
  implementation(column, value_r, value_i, out_r, out_i, size);
}

// The degree at which the Chebyshev coefficients of G_smooth on [lo, 2]
// (and [-2, -lo]) are expected to fall below eps. They fall like rho^-n,
// rho the Bernstein parameter of the nearest singularity: the kernel is
// singular at the Prandtl-Glauert images n (e +- i beta h) of the
// neighbouring blades (the points where a family's u = 1, sec. 2). The
// factor 0.92 is the observed ratio of the needed to this estimated degree
// on the paper's strips (0.86-0.94); a low guess only costs one doubling.
// The Bernstein parameter on [lo, 2] of the nearest of the images
// n (e +- i beta h), n = +-1, +-2 (the set is symmetric, so it serves both
// sides of delta = 0).
double image_bernstein(double e, double beta_h, double lo) {
  double rho = std::numeric_limits<double>::infinity();
  for (int n = 1; n <= 2; ++n) {
    for (double re_sign : {1.0, -1.0}) {
      const cd image(re_sign * n * e, n * beta_h);
      const cd z = (2.0 * image - (2.0 + lo)) / (2.0 - lo);
      const cd root = std::sqrt(z * z - 1.0);
      rho = std::min(rho, std::max(std::abs(z + root), std::abs(z - root)));
    }
  }
  return rho;
}

int predicted_degree(const CaseData& q, double lo, double eps) {
  const double rho = image_bernstein(q.e, q.beta * q.h, lo);
  if (!(rho > 1.0 + 1e-3)) return 512;
  const double degree = 0.92 * std::log(1.0 / eps) / std::log(rho);
  return static_cast<int>(std::clamp(degree, 8.0, 512.0));
}

// Chebyshev interpolant of G_smooth on one side of delta = 0, on
// [lo, 2] (or [-2, -lo]); G_smooth is analytic there up to the residual
// delta^p log|delta| terms at the origin, which lo keeps away.
class KernelInterpolant {
 public:
  KernelInterpolant(const CaseData& q, ModeTable& modes, double sign, double lo, double eps,
                    long max_modes)
      : sign_(sign), lo_(lo) {
    std::vector<BlockBase>& blocks = strip_blocks(q, sign, lo);
    std::size_t visited = 0;
    // Chebyshev-Lobatto points u_i = cos(pi i / m): doubling m keeps the
    // kernel values already computed (every second point). The first m is
    // the predicted degree, with m + 1 a whole number of kernel blocks.
    std::vector<cd> values;
    const int first =
        std::max(2 * kLanes, kLanes * ((predicted_degree(q, lo, eps) + kLanes) / kLanes)) - 1;
    for (int m = first;; m *= 2) {
      const std::vector<double>& points = lobatto_points(m);
      std::vector<cd> next(static_cast<std::size_t>(m + 1));
      std::vector<int> fresh;
      std::vector<double> deltas;
      for (int i = 0; i <= m; ++i) {
        if (!values.empty() && i % 2 == 0) {
          next[i] = values[i / 2];
          continue;
        }
        fresh.push_back(i);
        deltas.push_back(sign_ * to_delta(points[static_cast<std::size_t>(i)]));
      }
      for (std::size_t b = 0; b < fresh.size(); b += kLanes) {
        const int lanes = static_cast<int>(std::min<std::size_t>(kLanes, fresh.size() - b));
        // The blocks come in the same order for every phase of a strip.
        if (visited == blocks.size()) blocks.push_back(make_block_base(q, &deltas[b], lanes));
        if (!blocks[visited].holds(&deltas[b], lanes))
          blocks[visited] = make_block_base(q, &deltas[b], lanes);
        cd kr[kLanes];
        kernel_smooth_lanes(q, modes, blocks[visited++], eps, max_modes, kr);
        for (int l = 0; l < lanes; ++l) {
          next[fresh[b + l]] = kr[l];
        }
      }
      values = std::move(next);
      degree_ = m;
      // a_{m-r} = (2/m) sum'' f_i (-1)^i T_r(u_i), r = 0..3 (a_m halved).
      cd top[4] = {0.0, 0.0, 0.0, 0.0};
      for (int i = 0; i <= m; ++i) {
        const double u = points[static_cast<std::size_t>(i)];
        const double weight = ((i % 2) ? -1.0 : 1.0) * ((i == 0 || i == m) ? 0.5 : 1.0);
        const double t[4] = {1.0, u, 2.0 * u * u - 1.0, (4.0 * u * u - 3.0) * u};
        for (int r = 0; r < 4; ++r) top[r] += values[i] * (weight * t[r]);
      }
      double last = 0.0;
      for (int r = 0; r < 4; ++r)
        last = std::max(last, abs_finite(top[r]) * (r == 0 ? 1.0 : 2.0) / static_cast<double>(m));
      if (last < eps || m >= 1024) break;
    }
    // The whole series, for the Clenshaw sums.
    const std::size_t size = static_cast<std::size_t>(degree_ + 1);
    const std::vector<double>& transform = chebyshev_transform(degree_);
    coef_r_.assign(size, 0.0);
    coef_i_.assign(size, 0.0);
    for (std::size_t i = 0; i < size; ++i) {
      add_scaled_column(transform.data() + i * size, values[i].real(), values[i].imag(),
                        coef_r_.data(), coef_i_.data(), size);
    }
  }
  /// The interpolant at `count` points |delta| = to_delta(u) given by their u.
  void evaluate_many(const double* u, double* out_r, double* out_i, std::size_t count) const {
    chebyshev_sum(coef_r_.data(), coef_i_.data(), degree_, u, out_r, out_i, count);
  }
  double to_u(double abs_delta) const { return 2.0 * (abs_delta - lo_) / (2.0 - lo_) - 1.0; }

 private:
  double to_delta(double u) const { return lo_ + 0.5 * (2.0 - lo_) * (1.0 + u); }
  // The phase-free sample parts of one strip and side, kept per thread for
  // its other phases (the framework evaluates the phases of a strip together).
  static std::vector<BlockBase>& strip_blocks(const CaseData& q, double sign, double lo) {
    struct Entry {
      std::array<double, 7> key;
      std::vector<BlockBase> bases;
    };
    thread_local std::vector<Entry> cache;
    // Everything the blocks depend on (the singular part through the log terms).
    const std::array<double, 7> key = {q.mach, q.k, q.e, q.h, sign, lo, q.log_cut};
    for (Entry& e : cache)
      if (e.key == key) return e.bases;
    constexpr std::size_t kEntries = 4;
    if (cache.size() >= kEntries) cache.erase(cache.begin());
    cache.push_back({key, {}});
    return cache.back().bases;
  }
  double sign_, lo_;
  std::vector<double> coef_r_, coef_i_;  // Chebyshev series
  int degree_ = 0;
};

double chebyshev_t(int n, double x) { return std::cos(n * std::acos(std::clamp(x, -1.0, 1.0))); }

double chebyshev_w(int n, double x) {
  // W_n(cos theta) = sin((n + 1/2) theta) / sin(theta / 2)
  const double theta = std::acos(std::clamp(x, -1.0, 1.0));
  const double half = std::sin(0.5 * theta);
  if (half < 1e-12) return 2.0 * n + 1.0;  // W_n(1)
  return std::sin((n + 0.5) * theta) / half;
}

}  // namespace

SmithCascade::Grid SmithCascade::make_grid(int n) {
  Grid grid;
  grid.n = n;
  const double denom = 2.0 * n + 1.0;
  for (int j = 1; j <= n; ++j) {
    const double theta = 2.0 * kPi * j / denom;
    grid.t.push_back(std::cos(theta));
    grid.w.push_back(4.0 * kPi / denom * std::pow(std::sin(0.5 * theta), 2));
    grid.x.push_back(std::cos((2.0 * j - 1.0) * kPi / denom));
  }
  const auto lambda = [](int m) { return m == 0 ? -kPi * std::log(2.0) : -kPi / m; };
  // int w W_m log|x - t| dt, from w W_m = (T_m - T_{m+1}) / sqrt(1 - t^2).
  const auto capital_lambda = [&](int m, double x) {
    return lambda(m) * chebyshev_t(m, x) - lambda(m + 1) * chebyshev_t(m + 1, x);
  };
  grid.basis.assign(static_cast<std::size_t>(n * n), 0.0);
  for (int m = 0; m < n; ++m) {
    for (int j = 0; j < n; ++j) grid.basis[m * n + j] = chebyshev_w(m, grid.t[j]) * grid.w[j] / kPi;
  }
  grid.cauchy.assign(static_cast<std::size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) grid.cauchy[i * n + j] = grid.w[j] / (grid.t[j] - grid.x[i]);
  }
  // t^q g in the W basis, by t W_m = (W_{m+1} + W_{m-1}) / 2 (m >= 1) and
  // t W_0 = (W_1 - W_0) / 2; then int w W_m log|x - t| dt = Lambda_m(x).
  const int len = n + kLogTerms;
  std::vector<double> lam_table(static_cast<std::size_t>(n * len));
  for (int i = 0; i < n; ++i) {
    for (int m = 0; m < len; ++m) lam_table[i * len + m] = capital_lambda(m, grid.x[i]);
  }
  for (auto& matrix : grid.xlog) matrix.assign(static_cast<std::size_t>(n * n), 0.0);
  std::vector<std::vector<double>> powers(kLogTerms, std::vector<double>(len, 0.0));
  for (int j = 0; j < n; ++j) {
    for (auto& v : powers) std::fill(v.begin(), v.end(), 0.0);
    for (int m = 0; m < n; ++m) powers[0][m] = grid.basis[m * n + j];
    for (int q = 1; q < kLogTerms; ++q) {
      const std::vector<double>& from = powers[q - 1];
      std::vector<double>& to = powers[q];
      for (int m = 0; m + 1 < len; ++m) {
        if (from[m] == 0.0) continue;
        if (m == 0) {
          to[1] += 0.5 * from[0];
          to[0] -= 0.5 * from[0];
        } else {
          to[m + 1] += 0.5 * from[m];
          to[m - 1] += 0.5 * from[m];
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      double moment[kLogTerms];  // int w t^q g log|x_i - t| dt
      for (int q = 0; q < kLogTerms; ++q) {
        double acc = 0.0;
        for (int m = 0; m < len; ++m) acc += powers[q][m] * lam_table[i * len + m];
        moment[q] = acc;
      }
      const double x = grid.x[i];
      for (int p = 0; p < kLogTerms; ++p) {
        // (x - t)^p = sum_q binom(p, q) x^{p-q} (-t)^q
        double acc = 0.0, binom = 1.0;
        for (int q = 0; q <= p; ++q) {
          acc += binom * std::pow(x, p - q) * ((q % 2) ? -1.0 : 1.0) * moment[q];
          binom = binom * (p - q) / (q + 1);
        }
        grid.xlog[p][i * n + j] = acc;
      }
    }
  }
  return grid;
}

SmithCascade::SmithCascade(SmithOptions options) : options_(options) {
  // Steps of four points up to 32: the difference of successive grids is the
  // error estimate, and small steps stop closer to the grid that suffices.
  for (int n : {8, 12, 16, 20, 24, 28, 32, 40, 48, 64, 96, 128}) {
    if (n > options_.max_points) break;
    grids_.push_back(make_grid(n));
  }
  if (grids_.size() < 2) throw DomainError("smith_subsonic: max_points must be at least 12");
  // One interpolation range serves every grid up to 32 points.
  covered_by_small_grids_ = 2.0;
  for (const Grid& g : grids_) {
    double closest = 2.0;
    for (int i = 0; i < g.n; ++i) {
      for (int j = 0; j < g.n; ++j) closest = std::min(closest, std::abs(g.x[i] - g.t[j]));
    }
    closest_node_difference_.push_back(closest);
    if (g.n <= 32) covered_by_small_grids_ = std::min(covered_by_small_grids_, closest);
    // The collocation points are the pressure nodes mirrored, x_i = -t_{n-1-i}
    // (0-based), so x_i - t_j = x_{n-1-j} - t_{n-1-i}: each difference but
    // those on the anti-diagonal serves two entries, and the kernel is
    // evaluated once for both.
    GridSides sides;
    const std::size_t row_length = augmented_row_length(g.n);
    const auto place = [row_length](int i, int j) {
      return static_cast<std::size_t>(i) * row_length + static_cast<std::size_t>(j);
    };
    for (int i = 0; i < g.n; ++i) {
      for (int j = 0; j < g.n; ++j) {
        const int i_mirror = g.n - 1 - j, j_mirror = g.n - 1 - i;
        if (i * g.n + j > i_mirror * g.n + j_mirror) continue;  // the mirror has it
        const double delta = g.x[static_cast<std::size_t>(i)] - g.t[static_cast<std::size_t>(j)];
        const int sd = delta > 0.0 ? 0 : 1;
        const bool twin = i != i_mirror;
        sides.entries[sd].push_back(place(i, j));
        sides.abs_delta[sd].push_back(std::abs(delta));
        sides.weight[sd].push_back(g.w[static_cast<std::size_t>(j)]);
        sides.mirror[sd].push_back(twin ? place(i_mirror, j_mirror) : place(i, j));
        sides.mirror_weight[sd].push_back(twin ? g.w[static_cast<std::size_t>(j_mirror)] : 0.0);
      }
    }
    grid_sides_.push_back(std::move(sides));
  }
}

const char* SmithCascade::instruction_set() {
  return simd_level() == 3 ? "avx512" : simd_level() == 2 ? "avx2" : "baseline";
}

SmithCascade::TailExpansion SmithCascade::tail_expansion(const AeroCase& c, int rho) {
  const CaseData q = make_case_data(c, 1e-7);
  TailExpansion out;
  const int side = rho > 0 ? 0 : 1;
  for (int n = 0; n < kTailOrder + 2; ++n) out.pole[n] = q.tail_p[side][n];
  for (int n = 0; n <= kTailOrder; ++n) out.residue[n] = q.tail_r[side][n];
  return out;
}

std::complex<double> SmithCascade::kernel(const AeroCase& c, double delta, double eps) {
  const CaseData q = make_case_data(c, eps);
  ModeTable modes(q);
  const cd kr = kernel_smooth(q, modes, delta, eps, 10000000);
  return kr + singular_kernel(q, delta);
}

std::string SmithCascade::check(const AeroCase& c) {
  const auto fin = [](double v) { return std::isfinite(v); };
  if (!fin(c.mach) || c.mach < 0.0 || c.mach >= 1.0) {
    return "mach = " + format_number(c.mach) + " outside [0, 1) of smith_subsonic";
  }
  if (!fin(c.reduced_frequency) || c.reduced_frequency < kMinReducedFrequency) {
    return "reduced_frequency = " + format_number(c.reduced_frequency) +
           " outside [1e-4, inf) of smith_subsonic (eq. 8 coefficients scale as 1/k^2)";
  }
  if (!fin(c.gap_chord) || c.gap_chord <= 0.0) {
    return "gap_chord = " + format_number(c.gap_chord) + " outside (0, inf) of smith_subsonic";
  }
  if (!fin(c.stagger_rad) || std::abs(c.stagger_rad) >= 0.5 * kPi) {
    return "stagger_rad = " + format_number(c.stagger_rad) +
           " outside (-pi/2, pi/2) of smith_subsonic";
  }
  const double image_distance =
      std::sqrt(1.0 - c.mach * c.mach) * 2.0 * c.gap_chord * std::cos(c.stagger_rad);
  if (image_distance < kMinImageDistance) {
    return "gap_chord = " + format_number(c.gap_chord) +
           ", stagger_rad = " + format_number(c.stagger_rad) +
           " at mach = " + format_number(c.mach) +
           ": the neighbour's image distance sqrt(1 - M^2) 2 (s/c) cos(stagger) = " +
           format_number(image_distance) + " semichords is outside [0.075, inf) of smith_subsonic";
  }
  if (!fin(c.ibpa_rad)) return "ibpa_rad = " + format_number(c.ibpa_rad) + " is not finite";
  if (!fin(c.pivot)) return "pivot = " + format_number(c.pivot) + " is not finite";
  return {};
}

std::vector<double> SmithCascade::resonant_ibpa_rad(const AeroCase& c) {
  std::vector<double> out;
  if (c.mach <= 0.0) return out;
  const CaseData q = make_case_data(c, 1e-7);
  for (double s : {q.cut_on_lo, q.cut_on_hi}) {
    double r = std::fmod(s + kPi, kTwoPi);
    if (r < 0.0) r += kTwoPi;
    out.push_back(r - kPi);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double SmithCascade::resonance_margin_rad(const AeroCase& c) {
  double margin = 1e300;
  for (double r : resonant_ibpa_rad(c)) {
    double dist = std::fmod(std::abs(c.ibpa_rad - r), kTwoPi);
    dist = std::min(dist, kTwoPi - dist);
    margin = std::min(margin, dist);
  }
  return margin;
}

struct SmithCascade::Solution {
  std::complex<double> l_hh, l_ha, l_ah, l_aa;
  std::vector<cd> g_h, g_a;
};

namespace {

// The Cauchy and delta^p log|delta| parts of a grid's collocation matrix,
// weights included. They depend on M and k only, not on the interblade
// phase or the cascade geometry, so the phases of a strip (evaluated in a
// row on one thread) share them: kept per thread for the last (M, k).
struct SingularPart {
  std::vector<double> re, im;
};

const SingularPart& singular_part(const CaseData& q, const SmithCascade::Grid& grid) {
  struct Cache {
    double mach = -1.0, k = -1.0, log_cut = 0.0;
    std::map<int, SingularPart> by_points;
  };
  thread_local Cache cache;
  if (cache.mach != q.mach || cache.k != q.k || cache.log_cut != q.log_cut) {
    cache.mach = q.mach;
    cache.k = q.k;
    cache.log_cut = q.log_cut;
    cache.by_points.clear();
  }
  auto [it, fresh] = cache.by_points.try_emplace(grid.n);
  SingularPart& part = it->second;
  if (fresh) {
    const std::size_t nn = static_cast<std::size_t>(grid.n) * static_cast<std::size_t>(grid.n);
    const cd c_cauchy = q.beta / kTwoPi;
    part.re.resize(nn);
    part.im.resize(nn);
    for (std::size_t ij = 0; ij < nn; ++ij) {
      part.re[ij] = c_cauchy.real() * grid.cauchy[ij];
      part.im[ij] = c_cauchy.imag() * grid.cauchy[ij];
    }
    for (int p = 0; p < q.log_terms; ++p) {
      const double lr = q.log_coef[p].real(), li = q.log_coef[p].imag();
      const double* xl = grid.xlog[p].data();
      for (std::size_t ij = 0; ij < nn; ++ij) {
        part.re[ij] += lr * xl[ij];
        part.im[ij] += li * xl[ij];
      }
    }
  }
  return part;
}

}  // namespace

struct SmithCascade::Kernels {
  CaseData q;
  ModeTable modes;
  KernelInterpolant downstream, upstream;
  Kernels(const AeroCase& c, double lo, double eps, long max_modes)
      : q(make_case_data(c, eps)),
        modes(q),
        downstream(q, modes, 1.0, lo, eps, max_modes),
        upstream(q, modes, -1.0, lo, eps, max_modes) {}
};

SmithCascade::Solution SmithCascade::solve(const AeroCase& c, const Grid& grid,
                                           const Kernels& kernels) const {
  const CaseData& q = kernels.q;
  const int n = grid.n;
  Solution sol;
  // [A | B] with the plunge and pitch upwash as B, rows padded to whole
  // Lanes. Storage aligned to 64 bytes by hand (this function is compiled
  // for the baseline instruction set, where alignof(Lanes) is less).
  const std::size_t row_length = augmented_row_length(n);
  const std::size_t doubles = static_cast<std::size_t>(n) * row_length;
  thread_local std::vector<double> storage;
  storage.assign(2 * doubles + kLanes, 0.0);
  void* start = storage.data();
  std::size_t space = storage.size() * sizeof(double);
  double* const flat_r =
      static_cast<double*>(std::align(64, 2 * doubles * sizeof(double), start, space));
  double* const flat_i = flat_r + doubles;
  // A: the Cauchy and log singular parts, integrated exactly, plus w_j
  // G_smooth(x_i - t_j) side by side of delta = 0.
  const SingularPart& singular = singular_part(q, grid);
  for (int i = 0; i < n; ++i) {
    std::memcpy(flat_r + static_cast<std::size_t>(i) * row_length,
                singular.re.data() + static_cast<std::size_t>(i * n), n * sizeof(double));
    std::memcpy(flat_i + static_cast<std::size_t>(i) * row_length,
                singular.im.data() + static_cast<std::size_t>(i * n), n * sizeof(double));
  }
  const std::size_t grid_index = static_cast<std::size_t>(&grid - grids_.data());
  const GridSides& sides = grid_sides_[grid_index];
  const KernelInterpolant* kernel_of[2] = {&kernels.downstream, &kernels.upstream};
  thread_local std::vector<double> u, value_r, value_i;
  for (int sd = 0; sd < 2; ++sd) {
    const std::vector<std::size_t>& entries = sides.entries[sd];
    const std::vector<double>& abs_delta = sides.abs_delta[sd];
    const std::vector<double>& weight = sides.weight[sd];
    const std::size_t count = entries.size();
    u.resize(count);
    value_r.resize(count);
    value_i.resize(count);
    for (std::size_t e = 0; e < count; ++e) u[e] = kernel_of[sd]->to_u(abs_delta[e]);
    kernel_of[sd]->evaluate_many(u.data(), value_r.data(), value_i.data(), count);
    const std::vector<std::size_t>& mirror = sides.mirror[sd];
    const std::vector<double>& mirror_weight = sides.mirror_weight[sd];
    for (std::size_t e = 0; e < count; ++e) {
      const std::size_t at = entries[e], twin = mirror[e];
      flat_r[at] += weight[e] * value_r[e];
      flat_i[at] += weight[e] * value_i[e];
      flat_r[twin] += mirror_weight[e] * value_r[e];
      flat_i[twin] += mirror_weight[e] * value_i[e];
    }
  }
  for (int i = 0; i < n; ++i) {
    double* row_r = flat_r + static_cast<std::size_t>(i) * row_length;
    double* row_i = flat_i + static_cast<std::size_t>(i) * row_length;
    row_r[n] = 0.0;  // plunge h/b = 1 (down): v = -i k
    row_i[n] = -q.k;
    row_r[n + 1] = -1.0;  // pitch alpha = 1 (LE up): v = -1 - i k (x - a)
    row_i[n + 1] = -q.k * (grid.x[i] - c.pivot);
  }
  if (!solve_augmented(flat_r, flat_i, n, kAugmentedRhs, static_cast<int>(row_length)))
    throw ConvergenceError("smith_subsonic: singular collocation system");
  const auto g = [&](int j, int col) {
    const std::size_t at =
        static_cast<std::size_t>(j) * row_length + static_cast<std::size_t>(n + col);
    return cd(flat_r[at], flat_i[at]);
  };
  cd lift[2] = {0.0, 0.0}, moment[2] = {0.0, 0.0};
  for (int col = 0; col < 2; ++col) {
    for (int j = 0; j < n; ++j) {
      lift[col] += grid.w[j] * g(j, col);
      moment[col] += grid.w[j] * g(j, col) * (c.pivot - grid.t[j]);
    }
  }
  const double norm = kPi * q.k * q.k;
  sol.l_hh = -lift[0] / norm;
  sol.l_ha = -lift[1] / norm;
  sol.l_ah = moment[0] / norm;
  sol.l_aa = moment[1] / norm;
  sol.g_h.resize(n);
  sol.g_a.resize(n);
  for (int j = 0; j < n; ++j) {
    sol.g_h[j] = g(j, 0);
    sol.g_a[j] = g(j, 1);
  }
  return sol;
}

AeroCoefficients SmithCascade::evaluate_unflagged(const AeroCase& c, std::vector<cd>* g_h,
                                                  std::vector<cd>* g_a,
                                                  const Grid** used_grid) const {
  AeroCoefficients out;
  Solution previous;
  // The interpolants cover the smallest |x_i - t_j| of the grids used so far;
  // they are rebuilt (rarely) when a finer grid needs a smaller one.
  const double eps = 0.1 * options_.tolerance;
  std::optional<Kernels> kernels;
  double covered = 2.0;
  // Grids well below the one that will converge are skipped. The loads
  // converge like rho^(-2n) (collocation error squared in the integrals),
  // rho the Bernstein parameter of the neighbours' images seen from the
  // chord; the ladder starts at about the n whose error is the tolerance,
  // so that its step to the next grid is the first test that can pass.
  std::size_t start = 0;
  {
    const double d = 2.0 * c.gap_chord;
    const double beta = std::sqrt(1.0 - c.mach * c.mach);
    const double rho =
        image_bernstein(d * std::sin(c.stagger_rad), beta * d * std::cos(c.stagger_rad), 0.0);
    // Observed on the paper's strips: the grid that converges is 4-6 points
    // above this estimate, so the first test comes at about that grid.
    const double enough = std::log(1.0 / options_.tolerance) / (2.0 * std::log(rho)) + 2.0;
    while (start + 2 < grids_.size() && grids_[start + 1].n <= enough) ++start;
  }
  for (std::size_t index = start; index < grids_.size(); ++index) {
    const Grid& grid = grids_[index];
    double lo = closest_node_difference_[index];
    if (!kernels || lo < covered) {
      if (grid.n <= 32) lo = covered_by_small_grids_;
      covered = lo;
      kernels.emplace(c, 0.5 * lo, eps, options_.max_modes);
    }
    Solution sol = solve(c, grid, *kernels);
    const bool first = index == start;
    if (!first) {
      const double diff =
          std::max({std::abs(sol.l_hh - previous.l_hh), std::abs(sol.l_ha - previous.l_ha),
                    std::abs(sol.l_ah - previous.l_ah), std::abs(sol.l_aa - previous.l_aa)});
      const double scale = std::max(
          {std::abs(sol.l_hh), std::abs(sol.l_ha), std::abs(sol.l_ah), std::abs(sol.l_aa)});
      // The kernel sums and interpolants are accurate to 0.1 tol per entry;
      // their effect on the coefficients (empirically below 0.1 tol * scale,
      // see the convergence test) is covered by the kernel_share added here.
      const double kernel_share = 0.25 * options_.tolerance * scale;
      // The difference to the previous grid bounds the previous grid's error
      // and overstates this one's. (Extrapolating the ratio of successive
      // differences is not safe here: near M = 1 the error has a fast and a
      // slow component, and the ratio can drop 100x before it settles.)
      const double estimate = diff;
      if (estimate + kernel_share <= options_.tolerance * scale) {
        out.l_hh = sol.l_hh;
        out.l_ha = sol.l_ha;
        out.l_ah = sol.l_ah;
        out.l_aa = sol.l_aa;
        out.error_estimate = estimate + kernel_share;
        if (g_h) *g_h = sol.g_h;
        if (g_a) *g_a = sol.g_a;
        if (used_grid) *used_grid = &grid;
        return out;
      }
    }
    previous = std::move(sol);
  }
  throw ConvergenceError("smith_subsonic: tolerance " + format_number(options_.tolerance) +
                         " not reached with " + std::to_string(grids_.back().n) +
                         " chordwise points (raise max_points or tolerance)");
}

AeroCoefficients SmithCascade::evaluate_at_level(const AeroCase& c, int points) const {
  const std::string problem = check(c);
  if (!problem.empty()) throw DomainError(problem);
  for (std::size_t index = 0; index < grids_.size(); ++index) {
    if (grids_[index].n != points) continue;
    double lo = closest_node_difference_[index];
    if (grids_[index].n <= 32) lo = covered_by_small_grids_;
    const Kernels kernels(c, 0.5 * lo, 0.1 * options_.tolerance, options_.max_modes);
    const Solution sol = solve(c, grids_[index], kernels);
    AeroCoefficients out;
    out.l_hh = sol.l_hh;
    out.l_ha = sol.l_ha;
    out.l_ah = sol.l_ah;
    out.l_aa = sol.l_aa;
    out.error_estimate = 0.0;
    return out;
  }
  throw DomainError("smith_subsonic: " + std::to_string(points) +
                    " chordwise points is not a level of the ladder up to max_points");
}

AeroCoefficients SmithCascade::evaluate(const AeroCase& c) const {
  const std::string problem = check(c);
  if (!problem.empty()) throw DomainError(problem);
  const double margin = resonance_margin_rad(c);
  constexpr double kExact = 1e-9;
  constexpr double kOffset = 1e-8;
  if (margin < kExact) {
    // At the resonance the mode residue is infinite; the loads have a
    // finite limit with a square-root branch point. Average both sides.
    double nearest = 0.0;
    for (double r : resonant_ibpa_rad(c)) {
      double dist = std::fmod(std::abs(c.ibpa_rad - r), kTwoPi);
      if (std::min(dist, kTwoPi - dist) <= margin + 1e-15) nearest = r;
    }
    AeroCase lo = c, hi = c;
    lo.ibpa_rad = nearest - kOffset;
    hi.ibpa_rad = nearest + kOffset;
    const AeroCoefficients a = evaluate_unflagged(lo, nullptr, nullptr, nullptr);
    const AeroCoefficients b = evaluate_unflagged(hi, nullptr, nullptr, nullptr);
    AeroCoefficients out;
    out.l_hh = 0.5 * (a.l_hh + b.l_hh);
    out.l_ha = 0.5 * (a.l_ha + b.l_ha);
    out.l_ah = 0.5 * (a.l_ah + b.l_ah);
    out.l_aa = 0.5 * (a.l_aa + b.l_aa);
    out.error_estimate = std::max({std::abs(a.l_hh - b.l_hh), std::abs(a.l_ha - b.l_ha),
                                   std::abs(a.l_ah - b.l_ah), std::abs(a.l_aa - b.l_aa)}) +
                         std::max(a.error_estimate, b.error_estimate);
    out.status = AeroStatus::resonant;
    out.resonance_margin = margin;
    out.message = "smith_subsonic: ibpa " + format_number(c.ibpa_rad) +
                  " rad is an acoustic resonance; values are the mean of sigma_r +/- 1e-8 rad";
    return out;
  }
  AeroCoefficients out = evaluate_unflagged(c, nullptr, nullptr, nullptr);
  out.resonance_margin = margin;
  if (margin < options_.near_resonance_rad) {
    out.status = AeroStatus::near_resonance;
    out.message = "smith_subsonic: ibpa within " + format_number(margin) +
                  " rad of an acoustic resonance (threshold " +
                  format_number(options_.near_resonance_rad) + ")";
  }
  return out;
}

PressureJump SmithCascade::pressure_jump(const AeroCase& c, int points) const {
  const std::string problem = check(c);
  if (!problem.empty()) throw DomainError(problem);
  if (points < 1) throw DomainError("smith_subsonic: pressure_jump needs points >= 1");
  std::vector<cd> g_h, g_a;
  const Grid* grid = nullptr;
  AeroCase shifted = c;
  if (resonance_margin_rad(c) < 1e-9) shifted.ibpa_rad += 1e-8;
  evaluate_unflagged(shifted, &g_h, &g_a, &grid);
  const int n = grid->n;
  std::vector<cd> coef_h(n, 0.0), coef_a(n, 0.0);
  for (int m = 0; m < n; ++m) {
    for (int j = 0; j < n; ++j) {
      coef_h[m] += grid->basis[m * n + j] * g_h[j];
      coef_a[m] += grid->basis[m * n + j] * g_a[j];
    }
  }
  PressureJump out;
  for (int p = 0; p < points; ++p) {
    const double x = -1.0 + 2.0 * (p + 0.5) / points;
    cd gh = 0.0, ga = 0.0;
    for (int m = 0; m < n; ++m) {
      const double wm = chebyshev_w(m, x);
      gh += coef_h[m] * wm;
      ga += coef_a[m] * wm;
    }
    const double weight = std::sqrt((1.0 - x) / (1.0 + x));
    out.x_over_b.push_back(x);
    out.per_plunge.push_back(weight * gh);
    out.per_pitch.push_back(weight * ga);
  }
  return out;
}

}  // namespace astromic::smith
