// Cascade properties: pivot transfer, mirror symmetry, acoustic resonance,
// input domain, and convergence of the error control.
#include <gtest/gtest.h>

#include <astromic/errors.hpp>
#include <cstdlib>
#include <string>
#include <thread>

#include "smith_cascade.hpp"
#include "test_support.hpp"

namespace {

using astromic::AeroCase;
using astromic::AeroCoefficients;
using astromic::AeroStatus;
using astromic::smith::SmithCascade;
using astromic::smith::SmithOptions;
using smith_test::cd;
using smith_test::Coefficients;
using smith_test::kPi;

using smith_test::make_case;

// Pitch alpha about x = a equals pitch about mid-chord plus plunge
// h' = h - a b alpha; the moment about a is M_0 + a b L. Hence
// l_ha(a) = l_ha(0) - a l_hh, l_ah(a) = l_ah(0) - a l_hh,
// l_aa(a) = l_aa(0) - a (l_ha(0) + l_ah(0)) + a^2 l_hh (seed notes, same form).
TEST(SmithCascade, PivotTransfer) {
  const SmithCascade cascade;
  for (double a : {-0.5, 0.4}) {
    const AeroCase c0 = make_case(0.6, 0.7, 0.8, 35.0, 1.3, 0.0);
    AeroCase ca = c0;
    ca.pivot = a;
    const auto r0 = cascade.evaluate(c0);
    const auto ra = cascade.evaluate(ca);
    const double tol = 5.0 * (r0.error_estimate + ra.error_estimate) + 1e-9;
    EXPECT_LT(std::abs(ra.l_hh - r0.l_hh), tol);
    EXPECT_LT(std::abs(ra.l_ha - (r0.l_ha - a * r0.l_hh)), tol);
    EXPECT_LT(std::abs(ra.l_ah - (r0.l_ah - a * r0.l_hh)), tol);
    EXPECT_LT(std::abs(ra.l_aa - (r0.l_aa - a * (r0.l_ha + r0.l_ah) + a * a * r0.l_hh)), tol);
  }
}

// Mirror in the chord line maps (stagger, sigma) onto (-stagger, -sigma) and
// flips h, alpha, L and M together, so the coefficients are equal
// (docs/theory/aero-conventions.md sec. 6). The code treats sigma and
// -sigma through different mode families, so this is a real check.
TEST(SmithCascade, MirrorSymmetry) {
  const SmithCascade cascade;
  struct Row {
    double mach, k, gap, stagger, sigma;
  };
  for (const Row& row : {Row{0.0, 0.4, 1.0, 0.0, 1.1}, Row{0.5, 0.8, 0.7, 0.0, 2.4},
                         Row{0.7, 0.5, 1.2, 45.0, 0.9}, Row{0.3, 1.2, 0.6, 60.0, -2.2}}) {
    const auto a =
        cascade.evaluate(make_case(row.mach, row.k, row.gap, row.stagger, row.sigma, 0.1));
    const auto b =
        cascade.evaluate(make_case(row.mach, row.k, row.gap, -row.stagger, -row.sigma, 0.1));
    const double tol = 2.0 * (a.error_estimate + b.error_estimate) + 1e-10;
    EXPECT_LT(smith_test::max_diff(smith_test::from(a), smith_test::from(b)), tol)
        << "M=" << row.mach << " stagger=" << row.stagger << " sigma=" << row.sigma;
  }
  // Periodicity in sigma.
  const auto p = cascade.evaluate(make_case(0.5, 0.6, 0.9, 20.0, 0.7));
  const auto q = cascade.evaluate(make_case(0.5, 0.6, 0.9, 20.0, 0.7 + 2.0 * kPi));
  EXPECT_LT(smith_test::max_diff(smith_test::from(p), smith_test::from(q)), 1e-9);
}

// Resonance, derived here in the blade-row frame rather than the chord frame
// the code uses: a wave exp(i(omega t + kx X + ky Y)), Y along the cascade
// line (blade n at Y = n s), X normal to it. Blade periodicity:
// ky s = sigma + 2 pi m. Flow components U_X = U cos(stagger), U_Y = U sin(stagger).
// Convected wave equation: (omega + U_X kx + U_Y ky)^2 = a^2 (kx^2 + ky^2).
// kx is real (cut on) iff its discriminant is >= 0, which at equality gives
// (omega + U_Y ky)^2 = (a^2 - U_X^2) ky^2; we solve this quadratic for ky s.
std::vector<double> resonances_blade_row_frame(const AeroCase& c) {
  const double m = c.mach;
  const double w = 2.0 * c.reduced_frequency * c.gap_chord;  // omega s / U
  const double sy = std::sin(c.stagger_rad);
  const double cx2 = std::pow(std::cos(c.stagger_rad), 2);
  // (w + sy q)^2 = (1/M^2 - cx2) q^2  ->  A q^2 + B q + C = 0
  const double qa = sy * sy - (1.0 / (m * m) - cx2);
  const double qb = 2.0 * w * sy;
  const double qc = w * w;
  const double disc = std::sqrt(qb * qb - 4.0 * qa * qc);
  std::vector<double> out;
  for (double q : {(-qb + disc) / (2.0 * qa), (-qb - disc) / (2.0 * qa)}) {
    double r = std::remainder(q, 2.0 * kPi);
    if (r >= kPi) r -= 2.0 * kPi;
    out.push_back(r);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The phases of a strip share the phase-free parts of the kernel samples
// (kept per thread). A phase evaluated after others of its strip, and after
// another strip, must give exactly what it gives on a thread that has seen
// nothing.
TEST(SmithCascade, PhasesOfAStripShareNothingThatChangesTheResult) {
  const SmithCascade cascade;
  const AeroCase first = make_case(0.9, 0.45, 0.64, 59.0, 0.897);
  AeroCoefficients cold;
  std::thread([&] { cold = cascade.evaluate(first); }).join();
  AeroCoefficients warm;
  std::thread([&] {
    for (double sigma : {0.0, 1.571, 3.59})
      cascade.evaluate(make_case(0.9, 0.45, 0.64, 59.0, sigma));
    cascade.evaluate(make_case(0.7, 0.38, 0.84, 68.0, 0.897));  // another strip
    warm = cascade.evaluate(first);
  }).join();
  EXPECT_EQ(cold.l_hh, warm.l_hh);
  EXPECT_EQ(cold.l_ha, warm.l_ha);
  EXPECT_EQ(cold.l_ah, warm.l_ah);
  EXPECT_EQ(cold.l_aa, warm.l_aa);
  EXPECT_EQ(cold.error_estimate, warm.error_estimate);
}

// The kernel sums, Clenshaw sums and LU have AVX-512, AVX2 and baseline
// versions; ctest runs the physics tests again with ASTROMIC_SIMD=avx2 and
// =baseline (tests SmithOn_avx2, SmithOn_baseline), and this test checks that
// the variable takes effect there.
TEST(SmithCascade, InstructionSetFollowsTheEnvironment) {
  const char* cap = std::getenv("ASTROMIC_SIMD");
  const std::string active = SmithCascade::instruction_set();
  if (cap && std::string(cap) == "baseline") {
    EXPECT_EQ(active, "baseline");
  } else if (cap && std::string(cap) == "avx2") {
    EXPECT_TRUE(active == "avx2" || active == "baseline") << active;
  } else {
    EXPECT_TRUE(active == "avx512" || active == "avx2" || active == "baseline") << active;
  }
}

TEST(SmithResonance, LocationsMatchCutOnCondition) {
  for (double mach : {0.3, 0.6, 0.9}) {
    for (double stagger : {0.0, 30.0, -50.0}) {
      for (double k : {0.2, 1.0}) {
        const AeroCase c = make_case(mach, k, 0.8, stagger, 0.0);
        const auto got = SmithCascade::resonant_ibpa_rad(c);
        const auto want = resonances_blade_row_frame(c);
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
          EXPECT_NEAR(got[i], want[i], 1e-12) << "M=" << mach << " stagger=" << stagger;
        }
      }
    }
  }
  EXPECT_TRUE(SmithCascade::resonant_ibpa_rad(make_case(0.0, 0.5, 1.0, 0.0, 1.0)).empty());
}

TEST(SmithResonance, StatusAndFiniteValues) {
  const SmithCascade cascade;
  AeroCase c = make_case(0.7, 0.8, 0.9, 30.0, 0.0);
  const double sigma_r = SmithCascade::resonant_ibpa_rad(c).back();
  c.ibpa_rad = sigma_r;
  const auto at = cascade.evaluate(c);
  EXPECT_EQ(at.status, AeroStatus::resonant);
  EXPECT_FALSE(at.message.empty());
  EXPECT_LT(at.resonance_margin, 1e-9);
  for (cd v : {at.l_hh, at.l_ha, at.l_ah, at.l_aa}) EXPECT_TRUE(std::isfinite(std::abs(v)));

  c.ibpa_rad = sigma_r + 4e-4;
  const auto near = cascade.evaluate(c);
  EXPECT_EQ(near.status, AeroStatus::near_resonance);
  EXPECT_NEAR(near.resonance_margin, 4e-4, 1e-12);
  // Square-root branch point: the values approach the resonant limit.
  EXPECT_LT(smith_test::max_diff(smith_test::from(near), smith_test::from(at)),
            0.2 * smith_test::max_abs(smith_test::from(at)));

  c.ibpa_rad = sigma_r + 0.3;
  const auto far = cascade.evaluate(c);
  EXPECT_EQ(far.status, AeroStatus::ok);
  EXPECT_TRUE(far.message.empty());
  EXPECT_NEAR(far.resonance_margin, std::min(0.3, SmithCascade::resonance_margin_rad(c)), 1e-12);
}

TEST(SmithDomain, ChecksNameTheParameter) {
  const SmithCascade cascade;
  const AeroCase good = make_case(0.5, 0.5, 1.0, 10.0, 1.0);
  EXPECT_TRUE(SmithCascade::check(good).empty());
  struct Bad {
    AeroCase c;
    const char* name;
  };
  AeroCase m1 = good, m2 = good, k1 = good, k2 = good, g = good, s = good;
  m1.mach = 1.0;
  m2.mach = -0.1;
  k1.reduced_frequency = -0.2;
  k2.reduced_frequency = 0.0;
  g.gap_chord = 0.0;
  s.stagger_rad = kPi / 2.0;
  for (const Bad& bad : {Bad{m1, "mach"}, Bad{m2, "mach"}, Bad{k1, "reduced_frequency"},
                         Bad{k2, "reduced_frequency"}, Bad{g, "gap_chord"}, Bad{s, "stagger"}}) {
    const std::string message = SmithCascade::check(bad.c);
    EXPECT_NE(message.find(bad.name), std::string::npos) << message;
    EXPECT_THROW(cascade.evaluate(bad.c), astromic::DomainError);
  }
  // A dense, highly staggered cascade near M = 1: the neighbour's image is
  // 0.064 semichords from the chord (limit 0.075), a domain error, not a
  // convergence failure.
  const AeroCase dense = make_case(0.95, 0.5, 0.3, 70.0, 1.0);
  const std::string dense_message = SmithCascade::check(dense);
  EXPECT_NE(dense_message.find("gap_chord"), std::string::npos) << dense_message;
  EXPECT_NE(dense_message.find("0.075"), std::string::npos) << dense_message;
  EXPECT_THROW(cascade.evaluate(dense), astromic::DomainError);
  EXPECT_TRUE(SmithCascade::check(make_case(0.93, 0.5, 0.3, 70.0, 1.0)).empty());
  SmithOptions tight;
  tight.tolerance = 1e-13;
  tight.max_points = 12;
  EXPECT_THROW(SmithCascade(tight).evaluate(make_case(0.9, 2.0, 1.0, 0.0, 1.0)),
               astromic::ConvergenceError);
}

// High reduced frequency near M = 1, at the domain's limit k M / (1 - M) = 20
// (M 0.95, k 1.0: k/beta^2 = 10): the upstream acoustic wave has 19 radians
// per semichord, and the reference terms of the closed-form tail are large
// at the trailing edge. Every phase must converge at the default options.
// Independent checks: the fixed levels of 96 and 128 points at a tighter
// kernel accuracy agree to the tolerance (convergence in the collocation
// count), the result is within its error estimate of the 128-point level,
// and mirror symmetry holds.
TEST(SmithConvergence, HighFrequencyNearSonicCascadeConverges) {
  const SmithCascade cascade;
  SmithOptions fine_options;
  fine_options.tolerance = 1e-8;
  const SmithCascade fine(fine_options);
  for (double sigma : {-2.5, 0.0, 1.1, 2.9}) {
    const AeroCase c = make_case(0.95, 1.0, 1.53, 22.9, sigma);
    AeroCoefficients a;
    ASSERT_NO_THROW(a = cascade.evaluate(c)) << "sigma=" << sigma;
    const double scale = smith_test::max_abs(smith_test::from(a));
    EXPECT_LE(a.error_estimate, 1e-6 * scale * 1.0000001);
    const auto level96 = fine.evaluate_at_level(c, 96);
    const auto level128 = fine.evaluate_at_level(c, 128);
    EXPECT_LT(smith_test::max_diff(smith_test::from(level96), smith_test::from(level128)),
              1e-6 * scale)
        << "sigma=" << sigma;
    EXPECT_LT(smith_test::max_diff(smith_test::from(a), smith_test::from(level128)),
              a.error_estimate)
        << "sigma=" << sigma;
    const auto mirror = cascade.evaluate(make_case(0.95, 1.0, 1.53, -22.9, -sigma));
    EXPECT_LT(smith_test::max_diff(smith_test::from(a), smith_test::from(mirror)),
              a.error_estimate + mirror.error_estimate)
        << "sigma=" << sigma;
  }
}

// Halving the tolerance changes the result by less than the error estimate
// reported at the looser tolerance, over a coarse grid of the domain; and the
// estimate bounds the true error, taken from a far tighter solution (1e-9),
// which checks the error control. The grid stops at M = 0.9 and s/c = 0.5
// (the near-sonic cases have their own test above).
TEST(SmithConvergence, ErrorEstimateBoundsTheChange) {
  SmithOptions loose_options, tight_options;
  loose_options.tolerance = 1e-6;
  tight_options.tolerance = 5e-7;
  loose_options.max_points = tight_options.max_points = 128;
  SmithOptions reference_options = loose_options;
  reference_options.tolerance = 1e-9;
  const SmithCascade loose(loose_options), tight(tight_options), reference(reference_options);
  int cases = 0;
  for (double mach : {0.0, 0.6, 0.9}) {
    for (double gap : {0.5, 1.0, 2.5}) {
      for (double stagger : {0.0, 60.0}) {
        for (double k : {0.01, 0.5, 2.0}) {
          for (double sigma : {-2.6, 0.9}) {
            const AeroCase c = make_case(mach, k, gap, stagger, sigma);
            const auto a = loose.evaluate(c);
            const auto b = tight.evaluate(c);
            const double change = smith_test::max_diff(smith_test::from(a), smith_test::from(b));
            EXPECT_LE(change, a.error_estimate + 1e-12 * smith_test::max_abs(smith_test::from(a)))
                << "M=" << mach << " s/c=" << gap << " stagger=" << stagger << " k=" << k
                << " sigma=" << sigma;
            EXPECT_LE(a.error_estimate,
                      1e-6 * smith_test::max_abs(smith_test::from(a)) * 1.0000001);
            const auto r = reference.evaluate(c);
            const double error = smith_test::max_diff(smith_test::from(a), smith_test::from(r));
            EXPECT_LE(error, a.error_estimate + r.error_estimate)
                << "true error, M=" << mach << " s/c=" << gap << " stagger=" << stagger
                << " k=" << k << " sigma=" << sigma;
            ++cases;
          }
        }
      }
    }
  }
  EXPECT_EQ(cases, 108);
}

}  // namespace
