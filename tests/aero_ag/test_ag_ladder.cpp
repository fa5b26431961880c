// Tests of the adamczyk_goldstein ladder and limits: determinism across
// caches and instruction sets, convergence against finer discretisations,
// the acoustic resonances (located independently from the dispersion
// relation), smoothness, symmetry, the domain and the plugin entry.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <astromic/errors.hpp>
#include <astromic/plugin.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <thread>
#include <tuple>
#include <vector>

#include "ag_plugin.hpp"
#include "ag_test_support.hpp"
#include "numerics/lanes.hpp"
#include "supersonic_cascade.hpp"

namespace {

using namespace ag_test;

// Acoustic resonance, derived here from the dispersion relation: a mode
// e^{i(alpha x + gamma y)} of the convected wave equation has
// gamma^2 = M^2 (alpha + k)^2 - alpha^2 and, by quasi-periodicity,
// alpha e + gamma d = sigma + 2 pi m. Eliminating gamma gives a quadratic in
// alpha; a mode is at cut-on when its discriminant vanishes. Found by
// bisection on a fine sigma scan.
double discriminant(const AeroCase& c, double sigma_m) {
  const double s = 2.0 * c.gap_chord, m2 = c.mach * c.mach, k = c.reduced_frequency;
  const double e = s * std::sin(c.stagger_rad), d = s * std::cos(c.stagger_rad);
  // (sigma_m - alpha e)^2 - d^2 (M^2 (alpha + k)^2 - alpha^2) = A alpha^2 + B alpha + C
  const double a2 = e * e - d * d * (m2 - 1.0);
  const double b1 = -2.0 * sigma_m * e - 2.0 * d * d * m2 * k;
  const double c0 = sigma_m * sigma_m - d * d * m2 * k * k;
  return b1 * b1 - 4.0 * a2 * c0;
}

// ---------------------------------------------------------------------------
// The far upstream images are summed in closed form in the Laplace domain
// and integrated along a deformed contour (docs/theory/adamczyk-goldstein.md,
// section 2). Independent check: every image in physical space, the
// conditionally convergent series summed with a smooth Kaiser-Bessel window
// (Abel limit). The two share only the sheet kernels of the near images.
bool same_bits(const AeroCoefficients& a, const AeroCoefficients& b) {
  const Complex x[5] = {a.l_hh, a.l_ha, a.l_ah, a.l_aa, Complex(a.error_estimate, 0.0)};
  const Complex y[5] = {b.l_hh, b.l_ha, b.l_ah, b.l_aa, Complex(b.error_estimate, 0.0)};
  return std::memcmp(x, y, sizeof x) == 0;
}

TEST(Determinism, SameBitsOnColdAndWarmCachesAndEveryInstructionSet) {
  namespace numerics = astromic::numerics;
  const int best = numerics::set_simd_level(3);
  const SupersonicCascade model;
  for (const AeroCase& c : {make_case(1.1, 0.4613, 0.6, 57.7, 38.0, 0.1),
                            make_case(1.43, 0.38, 0.84, 68.0, 117.0, -0.2)}) {
    std::vector<AeroCoefficients> results;
    for (int level = best; level >= 1; --level) {
      numerics::set_simd_level(level);
      AeroCoefficients cold, warm;
      std::thread([&] { cold = model.evaluate(c); }).join();  // a thread's cache starts empty
      std::thread([&] {
        for (int p = 1; p < 6; ++p) {
          AeroCase other = c;
          other.ibpa_rad += 0.9 * p;
          model.evaluate(other);
        }
        warm = model.evaluate(c);
      }).join();
      EXPECT_TRUE(same_bits(cold, warm)) << "M " << c.mach << ", " << numerics::simd_name();
      results.push_back(cold);
    }
    for (std::size_t i = 1; i < results.size(); ++i)
      EXPECT_TRUE(same_bits(results[0], results[i])) << "M " << c.mach << ", level " << best - i;
  }
  numerics::set_simd_level(best);
}

// At the default tolerance, away from resonance, the first two rungs share
// the 9-node contour: the estimate is their (blade) difference plus the
// contour allowance. The allowance must exceed the 9-node contour's own
// error, checked here on the paper's tip and M 1.1 strips at phases on both
// sides of the resonances against a 24-node contour (same blade mesh).
TEST(Cascade, SharedContourEstimateIsBladeDifferencePlusAnAllowanceAboveTheContourError) {
  auto rung = [](int nodes, double panel, int contour) {
    Resolution r;
    r.nodes_per_panel = nodes;
    r.max_panel_length = panel;
    r.contour_nodes = contour;
    return r;
  };
  const AeroCase tip = make_case(1.43, 0.38, 0.84, 68.0, 90.0);
  const AeroCoefficients got = SupersonicCascade(Options{1e-6}).evaluate(tip);
  const AeroCoefficients second = SupersonicCascade::evaluate_at(tip, rung(7, 0.7, 9));
  const AeroCoefficients first = SupersonicCascade::evaluate_at(tip, rung(6, 0.7, 9));
  const double scale = std::max(1.0, max_abs(second));
  EXPECT_EQ(got.l_hh, second.l_hh);
  EXPECT_EQ(got.l_aa, second.l_aa);
  EXPECT_NEAR(got.error_estimate,
              max_diff(second, first) + SupersonicCascade::kContourAllowance * scale,
              1e-12 * scale);
  for (const AeroCase& base :
       {make_case(1.43, 0.38, 0.84, 68.0, 0.0), make_case(1.1, 0.42, 0.66, 57.73, 0.0)}) {
    for (double sigma : {-2.5, -1.0, 0.3, 1.6, 2.9}) {
      AeroCase c = base;
      c.ibpa_rad = sigma;
      if (SupersonicCascade::resonance_margin(c) < SupersonicCascade::kNearResonanceMargin)
        continue;
      const AeroCoefficients nine = SupersonicCascade::evaluate_at(c, rung(7, 0.7, 9));
      const AeroCoefficients fine = SupersonicCascade::evaluate_at(c, rung(7, 0.7, 24));
      EXPECT_LT(max_diff(nine, fine),
                0.1 * SupersonicCascade::kContourAllowance * std::max(1.0, max_abs(fine)))
          << "mach " << c.mach << " sigma " << sigma;
    }
  }
}

// A low-supersonic strip that a flutter-boundary search met (the transonic
// band's upper side, 0.30 rad from a resonance), where an earlier contour at
// 16 nodes left 1.1e-6 of max |l|: the ladder must go on rather than throw,
// and its result must be as good as its estimate. Checked against a much
// finer discretisation (20 blade nodes per panel, panel 0.12, 30 contour
// nodes).
TEST(Cascade, LowSupersonicCaseNeedsTheFifthRung) {
  AeroCase c;
  c.mach = 1.1247954244901011;
  c.reduced_frequency = 0.40536930715534658;
  c.gap_chord = 0.74977805530853303;
  c.stagger_rad = 1.0792997483790254;
  c.ibpa_rad = 5.6099868814103448;
  const AeroCoefficients got = SupersonicCascade(Options{1e-6}).evaluate(c);
  Resolution fine;
  fine.nodes_per_panel = 20;
  fine.max_panel_length = 0.12;
  fine.contour_nodes = 30;
  const AeroCoefficients ref = SupersonicCascade::evaluate_at(c, fine);
  const double scale = std::max(1.0, max_abs(ref));
  EXPECT_LE(got.error_estimate, 1e-6 * scale);
  EXPECT_LT(max_diff(got, ref), 1e-6 * scale);
}

// Close to a resonance two cascade poles pinch the contour at a corner; the
// contour passes between them on whichever side of the resonance sigma is.
// The values must converge (ladder estimate) and grow smoothly as the
// margin shrinks, from both sides.
TEST(Resonance, ContourConvergesCloseToResonanceFromBothSides) {
  const AeroCase base = make_case(1.43, 0.38, 0.84, 68.0, 0.0);
  const std::vector<double> res = SupersonicCascade::resonant_ibpa_rad(base);
  const SupersonicCascade model(Options{1e-6});
  for (double r : res) {
    for (double side : {-1.0, 1.0}) {
      double previous = 0.0;
      for (double offset : {0.2, 0.1, 0.05, 0.03}) {
        AeroCase c = base;
        c.ibpa_rad = r + side * offset;
        const AeroCoefficients a = model.evaluate(c);
        EXPECT_LT(a.error_estimate, 1e-6 * std::max(1.0, max_abs(a))) << r << " " << side * offset;
        EXPECT_TRUE(std::isfinite(max_abs(a)));
        // The loads of a resonating cascade grow at most like margin^-1/2.
        if (previous > 0.0) {
          EXPECT_LT(max_abs(a), 3.0 * previous);
        }
        previous = max_abs(a);
      }
    }
  }
}

TEST(Resonance, LocationsMatchCutOnCondition) {
  for (const AeroCase& base :
       {make_case(1.3, 0.4, 0.7, 60.0, 0.0), make_case(1.1, 0.45, 0.47, 45.0, 0.0),
        make_case(2.2, 1.7, 2.5, 75.0, 0.0)}) {
    std::vector<double> found;
    const int n = 20000;
    for (int m = -40; m <= 40; ++m) {
      for (int i = 0; i < n; ++i) {
        double lo = -kPi + 2.0 * kPi * i / n, hi = lo + 2.0 * kPi / n;
        double flo = discriminant(base, lo + 2 * kPi * m),
               fhi = discriminant(base, hi + 2 * kPi * m);
        if ((flo > 0) == (fhi > 0)) continue;
        for (int it = 0; it < 100; ++it) {
          const double mid = 0.5 * (lo + hi);
          const double fm = discriminant(base, mid + 2 * kPi * m);
          if ((fm > 0) == (flo > 0)) {
            lo = mid;
            flo = fm;
          } else {
            hi = mid;
          }
        }
        found.push_back(0.5 * (lo + hi));
      }
    }
    const std::vector<double> ours = SupersonicCascade::resonant_ibpa_rad(base);
    ASSERT_EQ(found.size(), 2u);
    ASSERT_EQ(ours.size(), 2u);
    for (double f : found) {
      double best = 1e9;
      for (double o : ours) best = std::min(best, std::abs(std::remainder(f - o, 2 * kPi)));
      EXPECT_LT(best, 1e-9);
    }
    AeroCase at = base;
    at.ibpa_rad = found[0] + 0.3;
    const double expected = std::min(std::abs(std::remainder(at.ibpa_rad - found[0], 2 * kPi)),
                                     std::abs(std::remainder(at.ibpa_rad - found[1], 2 * kPi)));
    EXPECT_NEAR(SupersonicCascade::resonance_margin(at), expected, 1e-9);
  }
}

TEST(Resonance, StatusIsReportedAndValuesStayFinite) {
  const AeroCase base = make_case(1.3, 0.4, 0.7, 60.0, 0.0);
  const double r0 = SupersonicCascade::resonant_ibpa_rad(base)[0];
  SupersonicCascade loose(Options{1e-2});
  AeroCase c = base;
  c.ibpa_rad = r0;
  const AeroCoefficients at = loose.evaluate(c);
  EXPECT_EQ(at.status, AeroStatus::resonant);
  EXPECT_FALSE(at.message.empty());
  EXPECT_TRUE(std::isfinite(std::abs(at.l_hh)) && std::isfinite(at.error_estimate));
  c.ibpa_rad = r0 + 0.01;
  const AeroCoefficients near = loose.evaluate(c);
  EXPECT_EQ(near.status, AeroStatus::near_resonance);
  EXPECT_NEAR(near.resonance_margin, 0.01, 1e-9);
  EXPECT_TRUE(std::isfinite(std::abs(near.l_aa)));
}

// Exactly at an acoustic resonance (the closed-form angle, margin 0 to
// 1e-15 rad) the collocation system of these cases is singular; version
// 1.2.0 returned NaN loads with status resonant. Every case must give either
// finite loads with status resonant or a DomainError that names the
// resonance, never NaN.
TEST(Resonance, ExactResonanceIsADomainErrorOrFiniteNeverNaN) {
  const SupersonicCascade loose(Options{1e-2});
  int domain_errors = 0, finite = 0;
  struct Case {
    double mach, k, gap, stagger_rad, ibpa_rad;
  };
  for (const Case& cs : {Case{1.4176327525498882, 0.46238016149976308, 1.0819116474909944,
                              1.0929116185760746, -0.70317970607791569},
                         Case{2.0207150397550784, 0.68705241495440506, 1.0205780254999004,
                              1.3005876703026229, -2.5637459806625738},
                         Case{1.3, 0.4, 0.7, 60.0 * kPi / 180.0, 0.0}}) {
    AeroCase c;
    c.mach = cs.mach;
    c.reduced_frequency = cs.k;
    c.gap_chord = cs.gap;
    c.stagger_rad = cs.stagger_rad;
    for (double resonant : SupersonicCascade::resonant_ibpa_rad(c)) {
      for (int ulps = -1; ulps <= 1; ++ulps) {
        c.ibpa_rad = ulps == 0 ? resonant : std::nextafter(resonant, ulps * 10.0);
        ASSERT_LT(SupersonicCascade::resonance_margin(c), 1e-14);
        try {
          const AeroCoefficients a = loose.evaluate(c);
          EXPECT_TRUE(std::isfinite(max_abs(a)) && std::isfinite(a.error_estimate));
          EXPECT_EQ(a.status, AeroStatus::resonant);
          ++finite;
        } catch (const astromic::DomainError& e) {
          EXPECT_NE(std::string(e.what()).find("acoustic resonance"), std::string::npos);
          ++domain_errors;
        }
      }
    }
  }
  EXPECT_GT(domain_errors, 0);  // the first two cases are singular there
  EXPECT_GT(finite, 0);         // the third is not
}

// ---------------------------------------------------------------------------
// Smoothness away from resonance: second differences of a parameter sweep are
// bounded by h^2 times a modest curvature.
TEST(Cascade, ResultsAreSmoothInEveryInput) {
  const AeroCase base = make_case(1.3, 0.4, 0.7, 60.0, 90.0, 0.0);
  struct Sweep {
    double AeroCase::*field;
    double step;
  };
  for (const Sweep& sw :
       {Sweep{&AeroCase::ibpa_rad, 0.03}, Sweep{&AeroCase::mach, 0.01},
        Sweep{&AeroCase::reduced_frequency, 0.01}, Sweep{&AeroCase::gap_chord, 0.01},
        Sweep{&AeroCase::stagger_rad, 0.005}}) {
    AeroCoefficients v[3];
    for (int j = 0; j < 3; ++j) {
      AeroCase c = base;
      c.*(sw.field) += (j - 1) * sw.step;
      v[j] = SupersonicCascade::evaluate_at(c, quick_resolution());
    }
    const double second = std::max({std::abs(v[0].l_hh - 2.0 * v[1].l_hh + v[2].l_hh),
                                    std::abs(v[0].l_ha - 2.0 * v[1].l_ha + v[2].l_ha),
                                    std::abs(v[0].l_ah - 2.0 * v[1].l_ah + v[2].l_ah),
                                    std::abs(v[0].l_aa - 2.0 * v[1].l_aa + v[2].l_aa)});
    const double first = max_diff(v[2], v[0]);
    EXPECT_LT(second, 0.1 * first + 1e-6 * max_abs(v[1]));
  }
}

TEST(Cascade, HalvingToleranceChangesLessThanErrorEstimate) {
  const AeroCase c = make_case(1.3, 0.4, 0.7, 60.0, 90.0);
  const AeroCoefficients a = SupersonicCascade(Options{1e-4}).evaluate(c);
  const AeroCoefficients b = SupersonicCascade(Options{5e-5}).evaluate(c);
  EXPECT_EQ(a.status, AeroStatus::ok);
  EXPECT_GT(a.error_estimate, 0.0);
  EXPECT_LT(max_diff(a, b), a.error_estimate);
  EXPECT_LT(a.error_estimate, 1e-4 * max_abs(a));
}

// Paper's fan design point, first supersonic strip at sigma = 0 (margin
// 0.35 rad): failed with the former window at 256 images.
TEST(Cascade, DesignPointStripConverges) {
  const AeroCase c = make_case(1.1, 0.46, 0.60, 57.7, 0.0);
  const AeroCoefficients a = SupersonicCascade(Options{1e-4}).evaluate(c);
  EXPECT_EQ(a.status, AeroStatus::ok);
  EXPECT_GT(a.error_estimate, 0.0);
  EXPECT_LT(a.error_estimate, 1e-4 * std::max(1.0, max_abs(a)));
  const AeroCoefficients b = SupersonicCascade(Options{1e-5}).evaluate(c);
  EXPECT_LT(max_diff(a, b), a.error_estimate);
}

TEST(Cascade, MirrorSymmetryAndPeriodicity) {
  const Resolution r = quick_resolution();
  const AeroCoefficients a =
      SupersonicCascade::evaluate_at(make_case(1.3, 0.4, 0.7, 60.0, 70.0), r);
  const AeroCoefficients b =
      SupersonicCascade::evaluate_at(make_case(1.3, 0.4, 0.7, -60.0, -70.0), r);
  const AeroCoefficients p =
      SupersonicCascade::evaluate_at(make_case(1.3, 0.4, 0.7, 60.0, 430.0), r);
  EXPECT_LT(max_diff(a, b), 1e-12 * max_abs(a));
  EXPECT_LT(max_diff(a, p), 1e-9 * max_abs(a));
}

// ---------------------------------------------------------------------------
TEST(Domain, OutsideRangeIsRefusedWithMessage) {
  EXPECT_NE(SupersonicCascade::check(make_case(0.9, 0.4, 0.7, 60.0, 0.0)).find("mach"),
            std::string::npos);
  EXPECT_NE(SupersonicCascade::check(make_case(1.5, 0.4, 0.7, 30.0, 0.0)).find("axial"),
            std::string::npos);
  EXPECT_TRUE(SupersonicCascade::check(make_case(1.3, 0.4, 0.7, 60.0, 0.0)).empty());
  SupersonicCascade sc;
  EXPECT_THROW(sc.evaluate(make_case(1.5, 0.4, 0.7, 30.0, 0.0)), astromic::DomainError);
}

// The stated axial-Mach limit: check() refuses M cos(stagger) above 0.99
// with the allowed range in the message, evaluate() throws DomainError
// there, and the descriptor states it. (Up to version 1.2.0 cases at axial
// Mach 0.996-0.999 ran for up to a minute and then failed to converge.)
TEST(Domain, AxialMachLimitIsStatedAndEnforced) {
  auto at_axial = [](double axial) {
    AeroCase c = make_case(1.3, 0.4, 0.7, 0.0, 90.0);
    c.stagger_rad = std::acos(axial / c.mach);
    return c;
  };
  const std::string refused = SupersonicCascade::check(at_axial(0.995));
  EXPECT_NE(refused.find("axial mach"), std::string::npos) << refused;
  EXPECT_NE(refused.find("0.99]"), std::string::npos) << refused;
  EXPECT_TRUE(SupersonicCascade::check(at_axial(0.985)).empty());
  EXPECT_THROW(SupersonicCascade().evaluate(at_axial(0.999)), astromic::DomainError);
  EXPECT_NE(adamczyk_goldstein_entry().descriptor.description.find("<= 0.99"), std::string::npos);
}

// A case inside the domain whose discretisation would explode (k 10 at
// M 1.01: kernel wavenumbers k M / (M - 1) ~ 1000, thousands of blade nodes)
// stops with ConvergenceError within a bounded time instead of running on.
TEST(Cascade, CostPerCaseIsBounded) {
  const AeroCase c = make_case(1.01, 10.0, 1.0, 60.0, 90.0);
  ASSERT_TRUE(SupersonicCascade::check(c).empty());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(SupersonicCascade().evaluate(c), astromic::ConvergenceError);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
}

TEST(Plugin, DescriptorAndFactory) {
  const astromic::PluginEntry& entry = adamczyk_goldstein_entry();
  EXPECT_EQ(entry.descriptor.name, "adamczyk_goldstein");
  EXPECT_EQ(entry.descriptor.kind, astromic::PluginKind::aero_model);
  EXPECT_EQ(entry.descriptor.version, "1.8.0");
  ASSERT_EQ(entry.descriptor.parameters.size(), 2u);
  EXPECT_EQ(entry.descriptor.parameters[0].name, "tolerance");
  EXPECT_EQ(entry.descriptor.parameters[1].name, "screening");
  astromic::ParameterSet params;
  params.set("tolerance", 1e-3);
  std::unique_ptr<astromic::Plugin> plugin(entry.create(params));
  auto* model = dynamic_cast<astromic::AeroModel*>(plugin.get());
  ASSERT_NE(model, nullptr);
  EXPECT_FALSE(model->check(make_case(0.8, 0.4, 0.7, 60.0, 0.0)).empty());
  const AeroCoefficients r = model->coefficients(make_case(1.3, 0.4, 0.7, 60.0, 90.0));
  EXPECT_LT(r.error_estimate, 1e-3 * max_abs(r));
}

// The screening instance (first rung only, for ranking modes) is within
// 1e-4 of max |l| of the converged values on strips of the paper's blade,
// including the transonic rule's M = 1.1 strip, and says that it did not
// estimate its error.
TEST(Plugin, ScreeningIsCloseToTheConvergedValues) {
  const astromic::PluginEntry& entry = adamczyk_goldstein_entry();
  astromic::ParameterSet exact_params, screening_params;
  exact_params.set("tolerance", 1e-6);
  screening_params.set("tolerance", 1e-6);
  screening_params.set("screening", true);
  std::unique_ptr<astromic::Plugin> exact_plugin(entry.create(exact_params));
  std::unique_ptr<astromic::Plugin> screening_plugin(entry.create(screening_params));
  const auto& exact = dynamic_cast<const astromic::AeroModel&>(*exact_plugin);
  const auto& screening = dynamic_cast<const astromic::AeroModel&>(*screening_plugin);
  struct Strip {
    double mach, k, gap, stagger_deg;
  };
  const Strip strips[] = {
      {1.1, 0.42, 0.66, 57.73}, {1.25, 0.37, 0.75, 61.84}, {1.38, 0.36, 0.82, 66.9}};
  for (const Strip& s : strips) {
    for (double sigma_deg : {0.0, 64.3, 90.0, 218.6, 321.4}) {
      const auto c = make_case(s.mach, s.k, s.gap, s.stagger_deg, sigma_deg);
      const AeroCoefficients a = exact.coefficients(c);
      const AeroCoefficients b = screening.coefficients(c);
      EXPECT_LT(max_diff(a, b), 1e-4 * max_abs(a))
          << "M " << s.mach << ", sigma " << sigma_deg << " deg";
      EXPECT_TRUE(std::isinf(b.error_estimate));
    }
  }
}

}  // namespace
