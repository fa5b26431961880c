// The acoustic mode sums of a block of kernel samples, eight deltas in
// vector lanes: each mode minus its reference term, summed per lane until
// the terms and the estimated rest fall below eps, plus the reference terms'
// closed form and the wake (docs/theory/smith-subsonic.md sec. 2).
#include <cmath>
#include <cstring>

#include "smith_lanes.hpp"

namespace astromic::smith::internal {
namespace {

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

}  // namespace

void kernel_smooth_lanes(const CaseData& q, ModeTable& modes, const BlockBase& block, double eps,
                         long max_modes, cd* out) {
  static const auto implementation = ASTROMIC_NUMERICS_PICK(kernel_smooth_lanes);
  implementation(q, modes, block, eps, max_modes, out);
}

cd kernel_smooth(const CaseData& q, ModeTable& modes, double delta, double eps, long max_modes) {
  cd out;
  kernel_smooth_lanes(q, modes, make_block_base(q, &delta, 1), eps, max_modes, &out);
  return out;
}

}  // namespace astromic::smith::internal
