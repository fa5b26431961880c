// plugins/numerics against closed forms: Clenshaw sums of a geometric
// Chebyshev series, the Lobatto transform of a known polynomial, the
// polynomial identities of T_n and W_n, and the padded LU on systems with
// known solutions (run on every instruction set by ctest: NumericsOn_*).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdlib>
#include <numerics/chebyshev.hpp>
#include <numerics/complex_dense.hpp>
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

// Solves A X = B for a known X. A is deterministic, well-conditioned but
// non-symmetric, with zero first pivots (the pivoting must swap rows); with
// `blocks` > 0 it is block lower triangular with blocks of that size (most
// multipliers zero, the rows the LU skips).
void expect_known_solution(
    int n, int rhs, int blocks,
    astromic::numerics::PartialSums order = astromic::numerics::PartialSums::tree) {
  Padded m(n, rhs);
  std::vector<cd> a(n * n), x(n * rhs);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      a[i * n + j] = (blocks > 0 && j / blocks > i / blocks)
                         ? cd(0.0)
                         : (i == j && i > 1 ? cd(4.0, 1.0) : cd(0.0)) +
                               cd(std::sin(1.3 * i + 0.7 * j), std::cos(0.4 * i * j)) /
                                   std::sqrt(blocks > 0 ? blocks : n);
  a[0] = 0.0;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < rhs; ++c) x[i * rhs + c] = cd(1.0 + i % 40, c - 0.5 * (i % 40));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) m.set(i, j, a[i * n + j]);
    for (int c = 0; c < rhs; ++c) {
      cd b = 0.0;
      for (int j = 0; j < n; ++j) b += a[i * n + j] * x[j * rhs + c];
      m.set(i, n + c, b);
    }
  }
  ASSERT_TRUE(astromic::numerics::solve_padded(m.re, m.im, n, rhs, static_cast<int>(m.row), order));
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < rhs; ++c)
      EXPECT_LT(std::abs(m.get(i, n + c) - x[i * rhs + c]), 1e-11 * (1.0 + i % 40))
          << "n " << n << ", " << i << "," << c;
}

TEST(NumericsPaddedLu, SolvesASystemWithAKnownSolution) {
  EXPECT_EQ(astromic::numerics::padded_row_length(37, 2), 40u);
  expect_known_solution(37, 2, 0);
  // The other order of the back substitution's final reduction.
  expect_known_solution(37, 2, 0, astromic::numerics::PartialSums::in_position_order);
}

// Rows longer than any fixed buffer (the supersonic cascade's systems reach
// 600 unknowns and wake solves thousands of right-hand sides), and a block
// lower triangular matrix whose zero multipliers the LU skips.
TEST(NumericsPaddedLu, SolvesLargeAndBlockTriangularSystems) {
  expect_known_solution(300, 70, 0);
  expect_known_solution(63, 5, 7);
}

TEST(NumericsPaddedLu, RefusesSingularAndNonFiniteSystems) {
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
}

// The even/odd split of a geometric Chebyshev series: even +- u odd at
// w = 2 u^2 - 1 is the series at +-u (closed form above).
TEST(NumericsChebyshev, EvenOddSumsGiveTheSeriesAtPlusAndMinusU) {
  const double r = 0.4;
  const int nc = 45;  // rest below 0.4^45 ~ 1e-18
  const cd scale(-0.5, 2.0);
  std::vector<double> a_r(nc), a_i(nc);
  for (int m = 0; m < nc; ++m) {
    const double doubled = m == 0 ? 2.0 : 1.0;  // the series is a_0 / 2 + ...
    a_r[m] = doubled * scale.real() * std::pow(r, m);
    a_i[m] = doubled * scale.imag() * std::pow(r, m);
  }
  const std::size_t count = 19;  // whole vectors and a tail on every instruction set
  std::vector<double> u(count), w(count), er(count), ei(count), o_r(count), oi(count);
  for (std::size_t q = 0; q < count; ++q) {
    u[q] = static_cast<double>(q) / (count - 1);
    w[q] = 2.0 * u[q] * u[q] - 1.0;
  }
  astromic::numerics::chebyshev_even_odd_sums(a_r.data(), a_i.data(), nc, w.data(), count,
                                              er.data(), ei.data(), o_r.data(), oi.data());
  for (std::size_t q = 0; q < count; ++q) {
    const cd even(er[q], ei[q]), odd(o_r[q], oi[q]);
    EXPECT_LT(std::abs(even + u[q] * odd - scale * geometric_chebyshev(r, u[q])), 1e-14) << q;
    EXPECT_LT(std::abs(even - u[q] * odd - scale * geometric_chebyshev(r, -u[q])), 1e-14) << q;
  }
}

// Complex products against the textbook triple loop, with leading
// dimensions larger than the rows, an odd row count (a scalar tail on
// every instruction set) and accumulation.
TEST(NumericsComplexDense, ProductAndScaledSumMatchTheTextbookLoops) {
  const int m = 13, n = 3, k = 5, lda = 15, ldb = 6, ldc = 14;
  const cd alpha(0.75, -0.5);
  std::vector<cd> a(lda * k), b(ldb * n), c(ldc * n), expected(ldc * n);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = cd(std::sin(0.3 * i), std::cos(0.7 * i));
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = cd(1.0 / (1.0 + i), std::sin(1.1 * i));
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = expected[i] = cd(0.1 * i, -0.2);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i)
      for (int l = 0; l < k; ++l) expected[i + j * ldc] += alpha * a[i + l * lda] * b[l + j * ldb];
  astromic::numerics::complex_multiply(m, n, k, alpha, a.data(), lda, b.data(), ldb, true, c.data(),
                                       ldc);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i)
      EXPECT_LT(std::abs(c[i + j * ldc] - expected[i + j * ldc]), 1e-14) << i << "," << j;
  astromic::numerics::complex_multiply(m, n, k, alpha, a.data(), lda, b.data(), ldb, false,
                                       c.data(), ldc);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i)
      EXPECT_LT(std::abs(c[i + j * ldc] - (expected[i + j * ldc] - cd(0.1 * (i + j * ldc), -0.2))),
                1e-14);
  std::vector<cd> target(b), source(a.begin(), a.begin() + 17);
  target.resize(17, cd(2.0, 1.0));
  std::vector<cd> sum(target);
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += alpha * source[i];
  astromic::numerics::complex_add_scaled(target.data(), alpha, source.data(), target.size());
  for (std::size_t i = 0; i < sum.size(); ++i) EXPECT_LT(std::abs(target[i] - sum[i]), 1e-15);
}

// Products of the shapes the cascade codes use (column groups of four and
// a remainder of three, row tiles of several vectors, a tail past the last
// whole vector), against the textbook loop summed in the same order: the
// tiling changes neither the terms nor their order, so the bits agree.
TEST(NumericsComplexDense, TiledProductsGiveTheBitsOfTheTextbookLoop) {
  for (const auto [m, n, k] : {std::array<int, 3>{37, 11, 9}, std::array<int, 3>{7, 6, 40},
                               std::array<int, 3>{16, 4, 1}, std::array<int, 3>{45, 1, 23}}) {
    const int lda = m + 3, ldb = k + 2, ldc = m + 1;
    const cd alpha(-0.5, 1.25);
    std::vector<cd> a(lda * k), b(ldb * n), c(ldc * n), expected(ldc * n);
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = cd(std::sin(0.37 * i), std::cos(0.71 * i));
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = cd(1.0 / (2.0 + i), std::sin(1.3 * i));
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = expected[i] = cd(0.01 * i, 0.3);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < m; ++i)
        for (int l = 0; l < k; ++l) {
          // c + a re(z) + (swap a)(-im z, im z), as the library documents.
          const cd z = alpha * b[l + j * ldb], x = a[i + l * lda];
          cd& e = expected[i + j * ldc];
          e = cd(e.real() + x.real() * z.real() + x.imag() * (-z.imag()),
                 e.imag() + x.imag() * z.real() + x.real() * z.imag());
        }
    astromic::numerics::complex_multiply(m, n, k, alpha, a.data(), lda, b.data(), ldb, true,
                                         c.data(), ldc);
    for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c[i], expected[i]) << m << " " << i;
  }
}

// set_simd_level switches the library's functions and caps at the processor.
TEST(NumericsLanes, SetSimdLevelSwitchesAndCaps) {
  const int level = astromic::numerics::simd_level();
  EXPECT_EQ(astromic::numerics::set_simd_level(1), 1);
  EXPECT_STREQ(astromic::numerics::simd_name(), "baseline");
  EXPECT_LE(astromic::numerics::set_simd_level(9), 3);
  astromic::numerics::set_simd_level(level);
  EXPECT_EQ(astromic::numerics::simd_level(), level);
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
