// Tests of the adamczyk_goldstein supersonic cascade model against
// references computed independently here (closed forms, quadrature with
// Boost's Bessel functions and Gauss-Kronrod rules, an independent steady
// wave-reflection solver). Derivations: docs/theory/adamczyk-goldstein.md.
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

// done here with adaptive Gauss-Kronrod quadrature and Boost's Bessel J.
struct IsolatedReference {
  double mach, k, pivot_x;
  double beta() const { return std::sqrt(mach * mach - 1.0); }
  Complex kernel(double r) const {
    const double b2 = mach * mach - 1.0;
    const double nu = k * mach * mach / b2, lam = k * mach / b2;
    const Complex g = std::exp(Complex(0.0, -nu * r));
    const double j0 = boost::math::cyl_bessel_j(0, lam * r);
    const double j1 = boost::math::cyl_bessel_j(1, lam * r);
    // d/dr [e^{-i nu r} J0] = e^{-i nu r} (-i nu J0 - lambda J1)
    return Complex(0.0, k) * g * j0 + g * (Complex(0.0, -nu) * j0 - lam * j1);
  }
  Complex integrate(const std::function<Complex(double)>& f) const {
    using boost::math::quadrature::gauss_kronrod;
    const double re = gauss_kronrod<double, 61>::integrate([&](double r) { return f(r).real(); },
                                                           0.0, 2.0, 15, 1e-14);
    const double im = gauss_kronrod<double, 61>::integrate([&](double r) { return f(r).imag(); },
                                                           0.0, 2.0, 15, 1e-14);
    return {re, im};
  }
  // Lift and moment (about pivot_x) for w = c0 + c1 x.
  void loads(Complex c0, Complex c1, Complex& lift, Complex& moment) const {
    const Complex direct_l = c0 * 2.0 + c1 * 2.0;  // int_0^2 w
    const Complex direct_m =
        c0 * (2.0 * pivot_x - 2.0) + c1 * (pivot_x * 2.0 - 8.0 / 3.0);  // int w (xp - x)
    const Complex conv_l = integrate([&](double r) {
      const double t = 2.0 - r;
      return kernel(r) * (c0 * t + c1 * t * t / 2.0);
    });
    const Complex conv_m = integrate([&](double r) {
      const double t = 2.0 - r, a = pivot_x - r;
      return kernel(r) * (c0 * a * t + (c1 * a - c0) * t * t / 2.0 - c1 * t * t * t / 3.0);
    });
    lift = -(2.0 / beta()) * (direct_l + conv_l);
    moment = -(2.0 / beta()) * (direct_m + conv_m);
  }
  AeroCoefficients coefficients() const {
    Complex lh, mh, la, ma;
    loads(Complex(0.0, -k), 0.0, lh, mh);
    loads(Complex(-1.0, k * pivot_x), Complex(0.0, -k), la, ma);
    const double s = kPi * k * k;
    AeroCoefficients out;
    out.l_hh = -lh / s;
    out.l_ha = -la / s;
    out.l_ah = mh / s;
    out.l_aa = ma / s;
    return out;
  }
};

TEST(IsolatedPlate, SelfInducedPartMatchesGarrickRubinowQuadrature) {
  for (const auto& [mach, k, pivot] : std::vector<std::tuple<double, double, double>>{
           {1.1, 0.45, 0.0}, {1.45, 0.38, -0.2}, {2.0, 1.5, 0.3}, {1.05, 0.05, 0.0}}) {
    const AeroCase c = make_case(mach, k, 0.7, 75.0, 45.0, pivot);
    const AeroCoefficients ours = SupersonicCascade::isolated_plate(c);
    const AeroCoefficients ref = IsolatedReference{mach, k, 1.0 + pivot}.coefficients();
    EXPECT_LT(max_diff(ours, ref), 1e-10 * max_abs(ref)) << "M=" << mach << " k=" << k;
    std::printf("isolated M=%.2f k=%.2f: max rel diff %.2e\n", mach, k,
                max_diff(ours, ref) / max_abs(ref));
  }
}

TEST(IsolatedPlate, QuasiSteadyLimitIsAckeret) {
  // Ackeret: lift per unit alpha 4/beta (in rho U^2 b), centre of pressure at mid-chord.
  const AeroCase c = make_case(1.4, 1e-3, 0.7, 60.0, 0.0, 0.0);
  const AeroCoefficients iso = SupersonicCascade::isolated_plate(c);
  const double s = kPi * c.reduced_frequency * c.reduced_frequency;
  const double beta = std::sqrt(c.mach * c.mach - 1.0);
  EXPECT_NEAR((-s * iso.l_ha).real(), 4.0 / beta, 1e-2 * 4.0 / beta);
  EXPECT_LT(std::abs(s * iso.l_aa), 1e-2);
}

// With a subsonic axial Mach number the wake-like tails of all upstream
// blades' Mach wedges cover blade 0, so the cascade does not tend to the
// isolated plate as the gap grows when k > 0; the difference is O(k).
TEST(Cascade, WideGapIsNotIsolatedPlateButDifferenceVanishesWithK) {
  std::vector<double> rel;
  for (double k : {0.4, 0.04, 0.02}) {
    const AeroCase c = make_case(1.3, k, 5.0, 60.0, 90.0);
    const AeroCoefficients casc = SupersonicCascade::evaluate_at(c, quick_resolution());
    const AeroCoefficients iso = SupersonicCascade::isolated_plate(c);
    rel.push_back(max_diff(casc, iso) / max_abs(iso));
  }
  std::printf("wide gap rel. difference from isolated: k=0.4 %.3f, 0.04 %.4f, 0.02 %.4f\n", rel[0],
              rel[1], rel[2]);
  EXPECT_GT(rel[0], 0.02);  // several percent at k = 0.4, gap/chord 5
  EXPECT_LT(rel[2], rel[1]);
  EXPECT_NEAR(rel[1] / rel[2], 2.0, 0.6);  // O(k)
}

// ---------------------------------------------------------------------------
// Steady linear cascade (k -> 0), solved independently by wave bookkeeping:
// at k = 0 every sheet's field is an Ackeret simple wave, the wake carries no
// downwash, and the emitted downwash obeys
//   a(x) = w - sum_{p>=1} e^{i p sigma} a(x - p E) - sum_{q>=1} e^{-i q sigma} a(x + q D),
// with a = 0 outside the chord, E = e + beta d, D = e - beta d. Solved on a
// uniform grid with linear interpolation (first order near the jumps).
Complex steady_cascade_lift(const AeroCase& c, int n) {
  const double beta = std::sqrt(c.mach * c.mach - 1.0);
  const double s = 2.0 * c.gap_chord;
  const double e = s * std::sin(c.stagger_rad), d = s * std::cos(c.stagger_rad);
  const double big_e = e + beta * d, big_d = e - beta * d;
  const double h = 2.0 / n;
  std::vector<Eigen::Triplet<Complex>> trip;
  auto add_interp = [&](int row, double x, Complex f) {
    if (x <= 0.0 || x >= 2.0) return;
    const double t = x / h - 0.5;
    int j = static_cast<int>(std::floor(t));
    double frac = t - j;
    if (j < 0) {
      j = 0;
      frac = 0.0;
    }
    if (j >= n - 1) {
      j = n - 2;
      frac = 1.0;
    }
    trip.emplace_back(row, j, f * (1.0 - frac));
    trip.emplace_back(row, j + 1, f * frac);
  };
  for (int i = 0; i < n; ++i) {
    const double x = (i + 0.5) * h;
    trip.emplace_back(i, i, 1.0);
    for (int p = 1; x - p * big_e > 0.0; ++p)
      add_interp(i, x - p * big_e, std::exp(Complex(0.0, p * c.ibpa_rad)));
    for (int q = 1; x + q * big_d < 2.0; ++q)
      add_interp(i, x + q * big_d, std::exp(Complex(0.0, -q * c.ibpa_rad)));
  }
  Eigen::SparseMatrix<Complex> m(n, n);
  m.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<Complex>> lu(m);
  Eigen::VectorXcd w = Eigen::VectorXcd::Constant(n, -1.0);  // unit pitch, k = 0
  Eigen::VectorXcd a = lu.solve(w);
  return -(2.0 / beta) * a.sum() * h;
}

TEST(Cascade, QuasiSteadyLimitMatchesSteadyWaveReflectionSolution) {
  for (const auto& [mach, gap, stagger, ibpa] :
       std::vector<std::tuple<double, double, double, double>>{{1.3, 0.7, 60.0, 90.0},
                                                               {1.45, 0.84, 66.0, -40.0}}) {
    auto lift_slope = [&](double k) {
      const AeroCase c = make_case(mach, k, gap, stagger, ibpa);
      const AeroCoefficients r = SupersonicCascade::evaluate_at(c, quick_resolution());
      return -kPi * k * k * r.l_ha;
    };
    // l_ha = -Lbar_alpha/(pi k^2) with Lbar_alpha = L0 + O(k): extrapolate linearly.
    const Complex l0 = 2.0 * lift_slope(0.005) - lift_slope(0.01);
    const Complex ref = steady_cascade_lift(make_case(mach, 0.0, gap, stagger, ibpa), 8000);
    EXPECT_LT(std::abs(l0 - ref), 3e-3 * std::abs(ref)) << l0 << " vs " << ref;
    std::printf("steady lift slope: extrapolated (%.5f, %.5f), wave solver (%.5f, %.5f)\n",
                l0.real(), l0.imag(), ref.real(), ref.imag());
    // and the interference is not negligible in these cases
    const double beta = std::sqrt(mach * mach - 1.0);
    EXPECT_GT(std::abs(ref - 4.0 / beta), 0.05 * 4.0 / beta);
  }
}

// ---------------------------------------------------------------------------
// Second, deliberately crude method for the unsteady interference: piecewise
// constant a(x) on a uniform grid (midpoint rules, first order), the wake's
// Volterra equation by the rectangle rule, and the upstream image series
// summed with Abel damping e^{-eps q}, extrapolated to eps -> 0 from
// eps and 2 eps (Richardson). Shares only the physical formulation
// (superposed half-plane sheets) with the library. At the affordable
// h = 0.04 it is good to a few percent of the interference, which is what
// the test asks of it.
AeroCoefficients crude_cascade(const AeroCase& c, double h, double eps) {
  const double beta = std::sqrt(c.mach * c.mach - 1.0), k = c.reduced_frequency;
  const double nu = k * c.mach * c.mach / (beta * beta), lam = k * c.mach / (beta * beta);
  const double s = 2.0 * c.gap_chord;
  const double e = s * std::sin(c.stagger_rad), d = s * std::cos(c.stagger_rad);
  const int q_max = static_cast<int>(std::ceil(30.0 / eps));
  const double wake_end = 2.0 + q_max * (e - beta * d) + h;
  const int nb = static_cast<int>(std::lround(2.0 / h));
  const int nt = static_cast<int>(std::ceil(wake_end / h));
  auto xc = [&](int j) { return (j + 0.5) * h; };
  auto kernel_h = [&](double r) {
    const Complex g = std::exp(Complex(0.0, -nu * r));
    return g * Complex(-lam * boost::math::cyl_bessel_j(1, lam * r),
                       (k - nu) * boost::math::cyl_bessel_j(0, lam * r));
  };
  // Wake cells in terms of blade cells.
  Eigen::MatrixXcd all = Eigen::MatrixXcd::Zero(nt, nb);
  all.topRows(nb).setIdentity();
  std::vector<Complex> hk(nt);
  for (int m = 0; m < nt; ++m) hk[m] = h * kernel_h(m * h + (m == 0 ? 0.25 * h : 0.0));
  for (int j = nb; j < nt; ++j) {
    Eigen::RowVectorXcd acc = Eigen::RowVectorXcd::Zero(nb);
    for (int i = 0; i < j; ++i) acc += hk[j - i] * all.row(i);
    all.row(j) = -acc / (1.0 + 0.5 * hk[0]);
  }
  Eigen::MatrixXcd inter = Eigen::MatrixXcd::Zero(nb, nt);
  for (int i = 0; i < nb; ++i) {
    const double x = xc(i);
    auto image = [&](int n, Complex weight) {
      const double y = std::abs(n) * d, big_x = x - n * e, u = big_x - beta * y;
      if (u <= 0.0) return;
      const int cell = static_cast<int>(u / h);
      if (cell < nt) inter(i, cell) += weight * std::exp(Complex(0.0, -nu * beta * y));
      for (int j = 0; j < nt && xc(j) < u; ++j) {
        const double r = big_x - xc(j);
        const double rr = std::sqrt(std::max(0.0, r * r - beta * beta * y * y));
        const double j1z =
            rr * lam < 1e-8 ? 0.5 : boost::math::cyl_bessel_j(1, lam * rr) / (lam * rr);
        const double len = std::min(h, u - j * h);
        inter(i, j) +=
            weight * (-lam * lam * beta * y) * len * std::exp(Complex(0.0, -nu * r)) * j1z;
      }
    };
    for (int n = 1; n <= 50; ++n) image(n, std::exp(Complex(0.0, n * c.ibpa_rad)));
    for (int q = 1; q <= q_max; ++q) image(-q, std::exp(Complex(-eps * q, -q * c.ibpa_rad)));
  }
  Eigen::MatrixXcd sys = inter * all;
  sys.diagonal().array() += 1.0;
  Eigen::VectorXcd wp(nb), wa(nb);
  for (int i = 0; i < nb; ++i) {
    wp[i] = Complex(0.0, -k);
    wa[i] = Complex(-1.0, -k * (xc(i) - 1.0 - c.pivot));
  }
  auto lu = sys.partialPivLu();
  const Eigen::VectorXcd ap = lu.solve(wp), aa = lu.solve(wa);
  // Delta p at cell centres, then loads by the midpoint rule.
  auto loads = [&](const Eigen::VectorXcd& a, Complex& lift, Complex& mom) {
    lift = mom = 0.0;
    for (int i = 0; i < nb; ++i) {
      Complex conv = 0.5 * hk[0] * a[i];
      for (int j = 0; j < i; ++j) conv += hk[i - j] * a[j];
      const Complex dp = -(2.0 / beta) * (a[i] + conv);
      lift += dp * h;
      mom += dp * (1.0 + c.pivot - xc(i)) * h;
    }
  };
  Complex lh, mh, la, ma;
  loads(ap, lh, mh);
  loads(aa, la, ma);
  const double sc = kPi * k * k;
  AeroCoefficients out;
  out.l_hh = -lh / sc;
  out.l_ha = -la / sc;
  out.l_ah = mh / sc;
  out.l_aa = ma / sc;
  return out;
}

TEST(Cascade, UnsteadyInterferenceAgreesWithCrudeIndependentMethod) {
  const AeroCase c = make_case(1.3, 0.4, 0.5, 52.0, 90.0);
  const AeroCoefficients ours = SupersonicCascade(Options{1e-4}).evaluate(c);
  const AeroCoefficients iso = SupersonicCascade::isolated_plate(c);
  AeroCoefficients crude[2];
  for (int j = 0; j < 2; ++j) crude[j] = crude_cascade(c, 0.04, 0.1 * (j + 1));
  AeroCoefficients extrap;
  extrap.l_hh = 2.0 * crude[0].l_hh - crude[1].l_hh;
  extrap.l_ha = 2.0 * crude[0].l_ha - crude[1].l_ha;
  extrap.l_ah = 2.0 * crude[0].l_ah - crude[1].l_ah;
  extrap.l_aa = 2.0 * crude[0].l_aa - crude[1].l_aa;
  const double interference = max_diff(ours, iso);
  const double disagreement = max_diff(ours, extrap);
  std::printf("unsteady check: interference %.4f, crude-method disagreement %.4f (scale %.3f)\n",
              interference, disagreement, max_abs(ours));
  EXPECT_GT(interference, 0.1 * max_abs(ours));
  EXPECT_LT(disagreement, 0.1 * interference);
}

// ---------------------------------------------------------------------------
TEST(Cascade, FarImageContourAgreesWithWindowedImageSum) {
  struct Case {
    double mach, k, gap, stagger, sigma;
  };
  // Resonance margins 2.0, 0.79 and 1.9 rad: the window (e^{-0.4 N margin})
  // is converged to double precision at N = 128 for all three.
  for (const Case& cs : {Case{1.43, 0.38, 0.84, 68.0, 90.0}, Case{1.2, 1.0, 1.0, 60.0, -120.0},
                         Case{1.3, 0.4, 0.5, 52.0, 90.0}}) {
    const AeroCase c = make_case(cs.mach, cs.k, cs.gap, cs.stagger, cs.sigma, 0.1);
    Resolution contour;
    contour.nodes_per_panel = 10;
    contour.max_panel_length = 0.4;
    contour.contour_nodes = 12;
    Resolution windowed = contour;
    windowed.image_sum = ImageSum::windowed;
    windowed.images = 128;
    const AeroCoefficients a = SupersonicCascade::evaluate_at(c, contour);
    const AeroCoefficients b = SupersonicCascade::evaluate_at(c, windowed);
    EXPECT_LT(max_diff(a, b), 2e-6 * std::max(1.0, max_abs(a)))
        << "M " << cs.mach << " k " << cs.k << " sigma " << cs.sigma;
  }
}

// The phases of a strip share one contour, built without cascade poles;
// a phase whose poles come near its panels (or, in principle, lie on its
// wrong side) adds one closed-form term per pole. By Cauchy's theorem both
// give the same integral as the phase's own graded contour; the check is
// that the quadratures agree too, at the ladder's two coarsest rungs, well
// below the default tolerance, over phases with and without corrections.
TEST(Cascade, SharedContourAgreesWithPhaseOwnContour) {
  struct Case {
    double mach, k, gap, stagger;
  };
  int compared = 0;
  for (const Case& cs :
       {Case{1.1, 2.0, 0.84, 45.0}, Case{1.2, 2.0, 0.5, 45.0}, Case{1.43, 0.38, 0.84, 68.0},
        Case{1.6, 1.0, 1.5, 58.0}, Case{1.3, 0.05, 0.5, 52.0}}) {
    for (int p = 0; p < 24; ++p) {
      const AeroCase c = make_case(cs.mach, cs.k, cs.gap, cs.stagger, 15.0 * p + 0.7);
      if (SupersonicCascade::resonance_margin(c) < SupersonicCascade::kNearResonanceMargin)
        continue;
      for (int rung = 0; rung < 2; ++rung) {
        Resolution shared;
        shared.nodes_per_panel = rung == 0 ? 6 : 7;
        shared.max_panel_length = 0.7;
        shared.contour_nodes = rung == 0 ? 8 : 9;
        Resolution own = shared;
        own.share_contour = false;
        const AeroCoefficients a = SupersonicCascade::evaluate_at(c, shared);
        const AeroCoefficients b = SupersonicCascade::evaluate_at(c, own);
        // Measured: at most 6e-8 (coarsest rung, M 1.2, k 2); tolerance 1e-6.
        EXPECT_LT(max_diff(a, b), 2e-7 * max_abs(b))
            << "M " << cs.mach << " k " << cs.k << " sigma " << c.ibpa_rad;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 200);
}

// The same near acoustic resonances, where the poles close in on the
// contour: phases 1e-4 to 2e-2 rad from each resonant angle of the paper's
// transonic-rule strip and tip strip (a phase's own contour is then graded
// toward its poles; the shared one subtracts them).
TEST(Cascade, SharedContourAgreesNearResonances) {
  int compared = 0;
  for (const AeroCase& base :
       {make_case(1.1, 0.46, 0.6, 57.7, 0.0), make_case(1.434, 0.38, 0.84, 68.0, 0.0)}) {
    for (double resonant : SupersonicCascade::resonant_ibpa_rad(base)) {
      for (double offset : {-2e-2, -1e-3, -1e-4, 1e-4, 1e-3, 2e-2}) {
        AeroCase c = base;
        c.ibpa_rad = resonant + offset;
        Resolution shared;
        shared.nodes_per_panel = 6;
        shared.max_panel_length = 0.7;
        shared.contour_nodes = 8;
        Resolution own = shared;
        own.share_contour = false;
        const AeroCoefficients a = SupersonicCascade::evaluate_at(c, shared);
        const AeroCoefficients b = SupersonicCascade::evaluate_at(c, own);
        EXPECT_LT(max_diff(a, b), 2e-7 * max_abs(b))
            << "M " << c.mach << " sigma " << c.ibpa_rad << " (" << offset << " from resonance)";
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 24);
}

// No state carried between cases changes numbers, and no instruction set
// does: a case computed first on a fresh thread (cold per-thread cache),
// after other phases of its strip (warm cache), and with the AVX-512, AVX2
// and SSE2 versions of the kernels gives the same bits.
}  // namespace
