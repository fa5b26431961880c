// Internal header of smith_subsonic (not installed): the case data, the
// acoustic mode table, the kernel sample blocks and the kernel interpolant
// shared by the plugin's files. Layout (docs/theory/smith-subsonic.md):
//   smith_case.cpp          case data, tail series of poles and residues,
//                           log terms, one acoustic mode, singular part
//   smith_family_lanes.cpp  phase-free parts of a block of samples (vector code)
//   smith_mode_sum_lanes.cpp  the mode sums of a block of samples (vector code)
//   smith_interpolant.cpp   Chebyshev interpolant of the smooth kernel
//   smith_collocation.cpp   grids, collocation system, the ladder of levels
//   smith_cascade.cpp       the public API: domain, resonance, evaluate
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <memory>
#include <numerics/chebyshev.hpp>
#include <numerics/lanes.hpp>
#include <vector>

#include "smith_cascade.hpp"

namespace astromic::smith::internal {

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

/// The case's data for kernel accuracy eps (the log terms are kept per
/// thread for the phases of a strip).
CaseData make_case_data(const AeroCase& c, double eps);
/// Mode j (s = sigma0 + 2 pi j): its poles, residues, half planes and the
/// Taylor coefficients of its sum relative to the reference terms.
Mode make_mode(const CaseData& q, long j);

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

/// -beta / (2 pi delta) + sum_p log_coef[p] delta^p log|delta| (inline: it
/// is evaluated per lane of every block).
inline cd singular_kernel(const CaseData& q, double delta) {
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
// their poles and residues are shared, and each lane is one delta
// (numerics/lanes.hpp: compiled for AVX-512, AVX2 and the baseline).
constexpr int kLanes = numerics::kMaxLanes;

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

/// The block of samples at `deltas` (lanes <= kLanes of one sign; the
/// unused lanes repeat the last).
BlockBase make_block_base(const CaseData& q, const double* deltas, int lanes);

/// G(delta) minus its singular part at the block's samples, to eps
/// absolute, at most max_modes modes per family; out[0 .. block.lanes).
void kernel_smooth_lanes(const CaseData& q, ModeTable& modes, const BlockBase& block, double eps,
                         long max_modes, cd* out);
/// The same at one delta.
cd kernel_smooth(const CaseData& q, ModeTable& modes, double delta, double eps, long max_modes);

/// The Bernstein parameter on [lo, 2] of the nearest of the neighbours'
/// Prandtl-Glauert images n (e +- i beta h), n = +-1, +-2.
double image_bernstein(double e, double beta_h, double lo);

// Chebyshev interpolant of G_smooth on one side of delta = 0, on
// [lo, 2] (or [-2, -lo]); G_smooth is analytic there up to the residual
// delta^p log|delta| terms at the origin, which lo keeps away.
class KernelInterpolant {
 public:
  /// Samples G_smooth at Lobatto points, doubling their number until the
  /// last four Chebyshev coefficients are below eps (at most degree 1024).
  KernelInterpolant(const CaseData& q, ModeTable& modes, double sign, double lo, double eps,
                    long max_modes);
  /// The interpolant at `count` points |delta| = to_delta(u) given by their u.
  void evaluate_many(const double* u, double* out_r, double* out_i, std::size_t count) const {
    numerics::chebyshev_sum(coef_r_.data(), coef_i_.data(), degree_, u, out_r, out_i, count);
  }
  double to_u(double abs_delta) const { return 2.0 * (abs_delta - lo_) / (2.0 - lo_) - 1.0; }

 private:
  double to_delta(double u) const { return lo_ + 0.5 * (2.0 - lo_) * (1.0 + u); }
  // The phase-free sample parts of one strip and side, kept per thread for
  // its other phases (the framework evaluates the phases of a strip together).
  static std::vector<BlockBase>& strip_blocks(const CaseData& q, double sign, double lo);
  double sign_, lo_;
  std::vector<double> coef_r_, coef_i_;  // Chebyshev series
  int degree_ = 0;
};

}  // namespace astromic::smith::internal
