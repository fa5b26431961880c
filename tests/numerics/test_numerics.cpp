// plugins/numerics against closed forms: Clenshaw sums of a geometric
// Chebyshev series, the Lobatto transform of a known polynomial, the
// polynomial identities of T_n and W_n, and the padded LU on systems with
// known solutions (run on every instruction set by ctest: NumericsOn_*).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdlib>
#include <numerics/chebyshev.hpp>
#include <numerics/lanes.hpp>
#include <numerics/padded_lu.hpp>
#include <string>
#include <vector>

namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// sum_{n>=0} r^n T_n(x) = (1 - r x) / (1 - 2 r x + r^2), |r| < 1.
double geometric_chebyshev(double r, double x) {
  return (1.0 - r * x) / (1.0 - 2.0 * r * x + r * r);
}

TEST(NumericsChebyshev, ClenshawMatchesClosedFormGeometricSeries) {
  const double r = 0.5;
  const int degree = 60;  // rest below 0.5^61 ~ 4e-19
  const cd scale(0.75, -1.25);
  std::vector<double> coef_r(degree + 1), coef_i(degree + 1);
  for (int n = 0; n <= degree; ++n) {
    coef_r[n] = scale.real() * std::pow(r, n);
    coef_i[n] = scale.imag() * std::pow(r, n);
  }
  // 37 points: one whole group of 32 and a partial one.
  const std::size_t count = 37;
  std::vector<double> u(count), out_r(count), out_i(count);
  for (std::size_t q = 0; q < count; ++q) u[q] = -1.0 + 2.0 * static_cast<double>(q) / (count - 1);
  astromic::numerics::chebyshev_sum(coef_r.data(), coef_i.data(), degree, u.data(), out_r.data(),
                                    out_i.data(), count);
  for (std::size_t q = 0; q < count; ++q) {
    const cd expected = scale * geometric_chebyshev(r, u[q]);
    EXPECT_NEAR(out_r[q], expected.real(), 1e-14) << "u=" << u[q];
    EXPECT_NEAR(out_i[q], expected.imag(), 1e-14) << "u=" << u[q];
  }
}

TEST(NumericsChebyshev, LobattoPointsAndTransformRecoverAPolynomial) {
  const int m = 24;
  const std::vector<double>& points = astromic::numerics::lobatto_points(m);
  ASSERT_EQ(points.size(), static_cast<std::size_t>(m + 1));
  EXPECT_EQ(points.front(), 1.0);
  EXPECT_NEAR(points.back(), -1.0, 1e-16);
  for (int i = 0; i <= m; ++i) EXPECT_NEAR(points[i], std::cos(kPi * i / m), 1e-16);
  // p(x) = sum_{n<m} c_n T_n(x) is interpolated exactly: the transform gives c_n back.
  std::vector<cd> c(m + 1, 0.0);
  for (int n = 0; n < m; ++n) c[n] = cd(1.0 / (1 + n), std::sin(n + 1.0));
  std::vector<cd> values(m + 1);
  for (int i = 0; i <= m; ++i) {
    cd sum = 0.0;
    for (int n = 0; n < m; ++n) sum += c[n] * std::cos(n * std::acos(points[i]));
    values[i] = sum;
  }
  std::vector<double> coef_r(m + 1), coef_i(m + 1);
  astromic::numerics::chebyshev_coefficients(values.data(), m, coef_r.data(), coef_i.data());
  for (int n = 0; n <= m; ++n) {
    EXPECT_NEAR(coef_r[n], c[n].real(), 1e-13) << "n=" << n;
    EXPECT_NEAR(coef_i[n], c[n].imag(), 1e-13) << "n=" << n;
  }
}

TEST(NumericsChebyshev, FirstAndFourthKindSatisfyTheirRecurrences) {
  using astromic::numerics::chebyshev_t;
  using astromic::numerics::chebyshev_w;
  for (double x : {-0.999, -0.6, -0.1, 0.0, 0.3, 0.77, 0.9999}) {
    // T_0 = 1, T_1 = x, T_{n+1} = 2 x T_n - T_{n-1}; W_0 = 1, W_1 = 2 x + 1, same recurrence.
    double t_prev = 1.0, t = x, w_prev = 1.0, w = 2.0 * x + 1.0;
    EXPECT_NEAR(chebyshev_t(0, x), 1.0, 1e-15);
    EXPECT_NEAR(chebyshev_w(0, x), 1.0, 1e-12);
    for (int n = 1; n < 20; ++n) {
      EXPECT_NEAR(chebyshev_t(n, x), t, 1e-12) << "n=" << n << " x=" << x;
      EXPECT_NEAR(chebyshev_w(n, x), w, 1e-9 * (2 * n + 1)) << "n=" << n << " x=" << x;
      const double t_next = 2.0 * x * t - t_prev, w_next = 2.0 * x * w - w_prev;
      t_prev = t;
      t = t_next;
      w_prev = w;
      w = w_next;
    }
  }
  EXPECT_EQ(astromic::numerics::chebyshev_w(7, 1.0), 15.0);  // W_n(1) = 2 n + 1
}

// [A | B] in padded rows, 64-byte aligned storage.
struct Padded {
  int n, rhs;
  std::size_t row;
  std::vector<double> storage;
  double *re, *im;
  Padded(int n_, int rhs_)
      : n(n_), rhs(rhs_), row(astromic::numerics::padded_row_length(n_, rhs_)) {
    storage.assign(2 * n * row + 8, 0.0);
    const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
    re = storage.data() + ((64 - address % 64) % 64) / sizeof(double);
    im = re + n * row;
  }
  void set(int i, int j, cd v) {
    re[i * row + j] = v.real();
    im[i * row + j] = v.imag();
  }
  cd get(int i, int j) const { return {re[i * row + j], im[i * row + j]}; }
};

TEST(NumericsPaddedLu, SolvesASystemWithAKnownSolution) {
  const int n = 37, rhs = 2;
  EXPECT_EQ(astromic::numerics::padded_row_length(n, rhs), 40u);
  Padded m(n, rhs);
  std::vector<cd> a(n * n), x(n * rhs);
  // A deterministic, well-conditioned but non-symmetric matrix whose first
  // pivots are zero (the pivoting must swap rows).
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      a[i * n + j] = (i == j && i > 1 ? cd(4.0, 1.0) : cd(0.0)) +
                     cd(std::sin(1.3 * i + 0.7 * j), std::cos(0.4 * i * j)) / std::sqrt(n);
  a[0] = 0.0;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < rhs; ++c) x[i * rhs + c] = cd(1.0 + i, c - 0.5 * i);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) m.set(i, j, a[i * n + j]);
    for (int c = 0; c < rhs; ++c) {
      cd b = 0.0;
      for (int j = 0; j < n; ++j) b += a[i * n + j] * x[j * rhs + c];
      m.set(i, n + c, b);
    }
  }
  ASSERT_TRUE(astromic::numerics::solve_padded(m.re, m.im, n, rhs, static_cast<int>(m.row)));
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < rhs; ++c)
      EXPECT_LT(std::abs(m.get(i, n + c) - x[i * rhs + c]), 1e-11 * (1.0 + i)) << i << "," << c;
}

TEST(NumericsPaddedLu, RefusesSingularAndOversizedSystems) {
  const int n = 5;
  Padded m(n, 1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= n; ++j) m.set(i, j, cd(i == 3 ? 1.0 : i + j * j, 0.5 * j));
  for (int j = 0; j < n; ++j) m.set(4, j, m.get(3, j) * 2.0);  // row 4 = 2 row 3
  EXPECT_FALSE(astromic::numerics::solve_padded(m.re, m.im, n, 1, static_cast<int>(m.row)));
  Padded nan(2, 1);
  nan.set(0, 0, cd(std::nan(""), 0.0));
  nan.set(1, 1, 1.0);
  EXPECT_FALSE(astromic::numerics::solve_padded(nan.re, nan.im, 2, 1, static_cast<int>(nan.row)));
  EXPECT_FALSE(astromic::numerics::solve_padded(
      nullptr, nullptr, 300, 2, static_cast<int>(astromic::numerics::padded_row_length(300, 2))));
}

TEST(NumericsLanes, NamesTheInstructionSetInUse) {
  const int level = astromic::numerics::simd_level();
  EXPECT_GE(level, 1);
  EXPECT_LE(level, 3);
  const std::string name = astromic::numerics::simd_name();
  EXPECT_EQ(name, level == 3 ? "avx512" : level == 2 ? "avx2" : "baseline");
  if (const char* cap = std::getenv("ASTROMIC_SIMD"); cap && std::string(cap) == "baseline") {
    EXPECT_EQ(level, 1);
  }
}

}  // namespace
