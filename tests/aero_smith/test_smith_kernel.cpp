// The mode-sum kernel with its closed-form tail against brute-force direct
// summation of the acoustic modes, and the large-|s| expansion of the poles
// and residues against the exact roots of the cut-on quadratic.
#include <gtest/gtest.h>

#include <vector>

#include "smith_cascade.hpp"
#include "test_support.hpp"

namespace {

using astromic::AeroCase;
using astromic::smith::SmithCascade;
using smith_test::cd;
using smith_test::kPi;

using smith_test::make_case;

struct Root {
  cd alpha, residue;
  bool upper;
  double sign;  // A alpha - B = sign * sqrt(D)
};

// Both poles of mode s, straight from the quadratic A alpha^2 - 2 B alpha + C = 0
// (docs/theory/smith-subsonic.md sec. 2), in long double.
std::vector<Root> mode_roots(const AeroCase& c, double s) {
  using ld = long double;
  using cld = std::complex<long double>;
  const ld m = c.mach, k = c.reduced_frequency, d = 2.0L * c.gap_chord;
  const ld e = d * std::sin(static_cast<ld>(c.stagger_rad));
  const ld h = d * std::cos(static_cast<ld>(c.stagger_rad));
  const ld a = e * e + (1.0L - m * m) * h * h;
  const ld b = h * h * m * m * k + s * e;
  const ld cc = static_cast<ld>(s) * s - h * h * m * m * k * k;
  const ld disc = b * b - a * cc;
  const cld root = disc < 0.0L ? cld(0.0L, std::sqrt(-disc)) : cld(std::sqrt(disc), 0.0L);
  std::vector<Root> out;
  for (double sign : {1.0, -1.0}) {
    const cld denom = static_cast<ld>(sign) * root;
    const cld alpha = (b + denom) / a;
    const cld phi = static_cast<ld>(s) - alpha * e;
    const cld residue = -cld(0.0L, 0.5L) * phi * phi / (h * (k + alpha) * denom);
    bool upper;
    if (disc < 0.0L) {
      upper = alpha.imag() > 0.0L;
    } else {
      upper = (h * h * m * m * (alpha.real() + k) / denom.real()) < 0.0L;
    }
    out.push_back({cd(static_cast<double>(alpha.real()), static_cast<double>(alpha.imag())),
                   cd(static_cast<double>(residue.real()), static_cast<double>(residue.imag())),
                   upper, sign});
  }
  return out;
}

// G(delta) by closing the contour, summed over |m| <= modes without any
// acceleration: converges geometrically for delta != 0.
cd brute_force_kernel(const AeroCase& c, double delta, int modes) {
  const cd i(0.0, 1.0);
  const double k = c.reduced_frequency, d = 2.0 * c.gap_chord;
  const double e = d * std::sin(c.stagger_rad), h = d * std::cos(c.stagger_rad);
  cd sum = 0.0;
  if (delta > 0.0) {
    sum += 0.5 * i * k * std::sinh(k * h) / (std::cosh(k * h) - std::cos(c.ibpa_rad + k * e)) *
           std::exp(-i * k * delta);
  }
  for (int m = -modes; m <= modes; ++m) {
    const double s = c.ibpa_rad + 2.0 * kPi * m;
    if (s == 0.0 && c.mach == 0.0) continue;  // removable: the residue vanishes
    for (const Root& r : mode_roots(c, s)) {
      if (r.upper == (delta > 0.0)) sum += r.residue * std::exp(i * r.alpha * delta);
    }
  }
  return delta > 0.0 ? i * sum : -i * sum;
}

TEST(SmithKernel, ClosedFormTailMatchesBruteForceModeSum) {
  const AeroCase cases[] = {
      make_case(0.9, 0.45, 0.64, 59.0, 2.0 * kPi * 5.0 / 28.0),  // bench station, high M
      make_case(0.0, 0.5, 0.75, 34.4, 1.0),                      // incompressible
      make_case(0.6, 0.7, 1.0, 30.0, 0.0),                       // sigma = 0: unpaired mode
      make_case(0.5, 2.0, 1.0, -20.0, 0.9),                      // cut-on modes
      make_case(0.9, 2.0, 2.5, 60.0, -2.6),                      // large shift h M^2 k / beta
  };
  for (const AeroCase& c : cases) {
    for (double delta : {-1.9, -0.7, -0.05, -0.004, 0.004, 0.05, 0.7, 1.9}) {
      const cd fast = SmithCascade::kernel(c, delta, 1e-11);
      const cd slow = brute_force_kernel(c, delta, 40000);
      EXPECT_LT(std::abs(fast - slow), 1e-9 * std::max(1.0, std::abs(slow)))
          << "M=" << c.mach << " sigma=" << c.ibpa_rad << " delta=" << delta << " fast " << fast
          << " slow " << slow;
    }
  }
}

// The expansion in 1/s truncated after kTailOrder terms (kTailOrder + 1 for
// the pole) leaves an error of order s^-(kTailOrder + 1): s^4 times the
// error is the same at s and 2 s to leading order.
TEST(SmithKernel, TailExpansionMatchesExactPoles) {
  constexpr int order = SmithCascade::kTailOrder;
  for (const AeroCase& c :
       {make_case(0.9, 0.45, 0.64, 59.0, 0.0), make_case(0.5, 1.3, 1.2, -35.0, 0.0),
        make_case(0.0, 0.8, 0.7, 20.0, 0.0)}) {
    for (double sign_s : {1.0, -1.0}) {
      double error_alpha[2], error_residue[2];
      for (int level = 0; level < 2; ++level) {
        const double s = sign_s * (level == 0 ? 60.0 : 120.0);
        double worst_alpha = 0.0, worst_residue = 0.0;
        for (const Root& r : mode_roots(c, s)) {
          // A alpha - B = i rho beta h s S(1/s) and sqrt(D) = i |D|^(1/2): rho = sign * sign(s).
          const int rho = r.sign * sign_s > 0.0 ? 1 : -1;
          const SmithCascade::TailExpansion t = SmithCascade::tail_expansion(c, rho);
          cd alpha = 0.0, residue = 0.0;
          for (int n = 0; n < order + 2; ++n) alpha += s * t.pole[n] * std::pow(s, -n);
          for (int n = 0; n <= order; ++n) residue += t.residue[n] * std::pow(s, -n);
          worst_alpha = std::max(worst_alpha, std::abs(alpha - r.alpha));
          worst_residue = std::max(worst_residue, std::abs(residue - r.residue));
          // Upper poles have rho = sign(s) (the doc's w = zbar for s > 0).
          EXPECT_EQ(r.upper, rho * sign_s > 0.0);
        }
        error_alpha[level] = worst_alpha;
        error_residue[level] = worst_residue;
      }
      for (const double* error : {error_alpha, error_residue}) {
        // At M = 0 the expansion terminates: only rounding is left.
        if (error[1] < 1e-11) continue;
        EXPECT_NEAR(error[0] / error[1], std::pow(2.0, order + 1), 0.15 * std::pow(2.0, order + 1))
            << "M=" << c.mach << " s sign " << sign_s;
      }
    }
  }
}

}  // namespace
