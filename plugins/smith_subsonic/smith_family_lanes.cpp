// The phase-free parts of a block of kernel samples, eight deltas in vector
// lanes (docs/theory/smith-subsonic.md sec. 2): u, the series T_n(delta),
// Li_p(u) / u and the shift factor of both families of modes.
#include <cmath>
#include <cstring>

#include "smith_lanes.hpp"

namespace astromic::smith::internal {
namespace {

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

}  // namespace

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
  static const auto families = ASTROMIC_NUMERICS_PICK(family_bases);
  families(q, block);
  return block;
}

}  // namespace astromic::smith::internal
