// The complex generalized eigensolver against closed forms, against Eigen's
// real symmetric-definite solver, and its two methods against each other.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <astromic/errors.hpp>
#include <string>

#include "eigen/complex_eigen.hpp"
#include "test_support.hpp"

namespace astromic::eigen {
namespace {

using astromic::test::RandomMatrices;
using astromic::test::set_distance;
using astromic::test::to_vector;

constexpr GeneralizedMethod kMethods[] = {
    GeneralizedMethod::lapack_zggev, GeneralizedMethod::eigen_standard,
    GeneralizedMethod::lapack_standard, GeneralizedMethod::automatic};

class EigenAllMethods : public ::testing::TestWithParam<GeneralizedMethod> {};
INSTANTIATE_TEST_SUITE_P(Methods, EigenAllMethods, ::testing::ValuesIn(kMethods),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST_P(EigenAllMethods, DiagonalPencilGivesRatiosOfDiagonals) {
  Eigen::MatrixXcd k = Eigen::MatrixXcd::Zero(3, 3);
  Eigen::MatrixXcd b = Eigen::MatrixXcd::Zero(3, 3);
  k.diagonal() << std::complex<double>(2.0, 1.0), 3.0, std::complex<double>(0.0, -4.0);
  b.diagonal() << 1.0, std::complex<double>(0.0, 2.0), 0.5;
  const auto result = solve_generalized(k, b, GetParam());
  const std::vector<std::complex<double>> expected = {std::complex<double>(2.0, 1.0),
                                                      std::complex<double>(0.0, -1.5),
                                                      std::complex<double>(0.0, -8.0)};
  EXPECT_LT(set_distance(to_vector(result.eigenvalues), expected), 1e-14);
}

TEST_P(EigenAllMethods, TriangularNonNormalPencilGivesDiagonalRatios) {
  // Upper triangular K and B: det(K - lambda B) = prod (k_ii - lambda b_ii).
  RandomMatrices random(7);
  Eigen::MatrixXcd k = random.complex(5, 5).triangularView<Eigen::Upper>();
  Eigen::MatrixXcd b = random.complex(5, 5).triangularView<Eigen::Upper>();
  b.diagonal().array() += 2.0;
  std::vector<std::complex<double>> expected;
  for (int i = 0; i < 5; ++i) expected.push_back(k(i, i) / b(i, i));
  const auto result = solve_generalized(k, b, GetParam());
  EXPECT_LT(set_distance(to_vector(result.eigenvalues), expected), 1e-12);
}

TEST_P(EigenAllMethods, RandomComplexProblemsHaveSmallResiduals) {
  for (int n : {1, 4, 17, 60}) {
    RandomMatrices random(100 + n);
    const Eigen::MatrixXcd k = random.complex(n, n);
    Eigen::MatrixXcd b = random.complex(n, n);
    b.diagonal().array() += static_cast<double>(n);
    const auto result = solve_generalized(k, b, GetParam());
    ASSERT_EQ(result.eigenvalues.size(), n);
    ASSERT_EQ(result.eigenvectors.cols(), n);
    for (int j = 0; j < n; ++j) {
      EXPECT_LT(relative_residual(k, b, result.eigenvalues(j), result.eigenvectors.col(j)), 1e-13)
          << "n = " << n << ", j = " << j;
    }
  }
}

TEST(ComplexEigen, ZggevAndEigenStandardAgreeOnRandomProblems) {
  for (int n : {2, 9, 30, 84}) {
    RandomMatrices random(200 + n);
    const Eigen::MatrixXcd k = random.complex(n, n);
    Eigen::MatrixXcd b = random.complex(n, n);
    b.diagonal().array() += static_cast<double>(n);
    const auto qz = solve_generalized(k, b, GeneralizedMethod::lapack_zggev);
    const auto standard = solve_generalized(k, b, GeneralizedMethod::eigen_standard);
    const auto lapack_standard = solve_generalized(k, b, GeneralizedMethod::lapack_standard);
    const auto automatic = solve_generalized(k, b, GeneralizedMethod::automatic);
    EXPECT_LT(set_distance(to_vector(automatic.eigenvalues), to_vector(qz.eigenvalues)), 1e-10)
        << "n = " << n;
    EXPECT_LT(set_distance(to_vector(qz.eigenvalues), to_vector(standard.eigenvalues)), 1e-10)
        << "n = " << n;
    EXPECT_LT(set_distance(to_vector(lapack_standard.eigenvalues), to_vector(standard.eigenvalues)),
              1e-10)
        << "n = " << n;
  }
}

TEST_P(EigenAllMethods, EigenvectorsHaveUnitNormAndRealPositiveLargestEntry) {
  RandomMatrices random(11);
  const Eigen::MatrixXcd k = random.complex(12, 12);
  Eigen::MatrixXcd b = random.complex(12, 12);
  b.diagonal().array() += 12.0;
  const auto first = solve_generalized(k, b, GetParam());
  for (Eigen::Index j = 0; j < first.eigenvectors.cols(); ++j) {
    const Eigen::VectorXcd v = first.eigenvectors.col(j);
    EXPECT_NEAR(v.norm(), 1.0, 1e-14);
    Eigen::Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    EXPECT_EQ(v(largest).imag(), 0.0);
    EXPECT_GT(v(largest).real(), 0.0);
  }
  const auto second = solve_generalized(k, b, GetParam());
  EXPECT_EQ(first.eigenvalues, second.eigenvalues);
  EXPECT_EQ(first.eigenvectors, second.eigenvectors);
}

TEST_P(EigenAllMethods, RealSymmetricDefiniteMatchesSelfAdjointSolver) {
  // Independent reference: Eigen's Cholesky-based symmetric-definite solver.
  for (int n : {3, 8, 24}) {
    RandomMatrices random(300 + n);
    const Eigen::MatrixXd k_real = random.spd(n, 3.0);
    const Eigen::MatrixXd m_real = random.spd(n);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> reference(k_real, m_real);
    ASSERT_EQ(reference.info(), Eigen::Success);
    const auto result = solve_generalized(k_real.cast<std::complex<double>>(),
                                          m_real.cast<std::complex<double>>(), GetParam());
    const double scale = reference.eigenvalues().cwiseAbs().maxCoeff();
    for (Eigen::Index j = 0; j < result.eigenvalues.size(); ++j) {
      EXPECT_LT(std::abs(result.eigenvalues(j).imag()), 1e-12 * scale);
    }
    const std::vector<std::complex<double>> expected(reference.eigenvalues().data(),
                                                     reference.eigenvalues().data() + n);
    EXPECT_LT(set_distance(to_vector(result.eigenvalues), expected), 1e-12) << "n = " << n;
  }
}

TEST_P(EigenAllMethods, SingularMassIsAConvergenceError) {
  RandomMatrices random(5);
  const Eigen::MatrixXcd k = random.complex(6, 6);
  Eigen::MatrixXcd b = random.complex(6, 6);
  b.row(3).setZero();
  EXPECT_THROW(solve_generalized(k, b, GetParam()), ConvergenceError);
  // Rank one, with a rounding-level (not exact) deficiency.
  const Eigen::VectorXcd u = random.complex(6, 1);
  const Eigen::VectorXcd w = random.complex(6, 1);
  EXPECT_THROW(solve_generalized(k, u * w.transpose(), GetParam()), ConvergenceError);
  EXPECT_THROW(solve_generalized(k, Eigen::MatrixXcd::Zero(6, 6), GetParam()), ConvergenceError);
}

TEST_P(EigenAllMethods, NonFiniteOrMismatchedInputIsAConvergenceError) {
  Eigen::MatrixXcd k = Eigen::MatrixXcd::Identity(3, 3);
  const Eigen::MatrixXcd b = Eigen::MatrixXcd::Identity(3, 3);
  EXPECT_THROW(solve_generalized(k, Eigen::MatrixXcd::Identity(4, 4), GetParam()),
               ConvergenceError);
  k(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solve_generalized(k, b, GetParam()), ConvergenceError);
}

TEST(ComplexEigen, MethodNamesRoundTripAndUnknownIsAParameterError) {
  for (GeneralizedMethod method : kMethods) {
    EXPECT_EQ(parse_generalized_method(to_string(method)), method);
  }
  try {
    parse_generalized_method("qr");
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.key(), "method");
    EXPECT_NE(std::string(error.what()).find("lapack_zggev"), std::string::npos);
  }
}

TEST(ComplexEigen, NormalizePhaseRemovesAnArbitraryComplexFactor) {
  RandomMatrices random(9);
  const Eigen::VectorXcd v = random.complex(7, 1);
  Eigen::VectorXcd a = v;
  Eigen::VectorXcd b = v * std::complex<double>(-3.0, 2.5);
  normalize_phase(a);
  normalize_phase(b);
  EXPECT_LT((a - b).norm(), 1e-15);
  Eigen::VectorXcd zero = Eigen::VectorXcd::Zero(3);
  EXPECT_THROW(normalize_phase(zero), ConvergenceError);
}

}  // namespace
}  // namespace astromic::eigen
