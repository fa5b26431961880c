#include "complex_eigen.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <astromic/errors.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "blas_threads.hpp"

// LAPACKE's default complex type in C++ is C99 `double _Complex`, which
// -Wpedantic rejects; std::complex has the same layout (C++
// [complex.numbers]/4), so Eigen's storage can be handed straight to zggev.
#define lapack_complex_float std::complex<float>
#define lapack_complex_double std::complex<double>
#include <lapacke.h>

namespace astromic::eigen {

namespace {

void require_square_pair(const Eigen::MatrixXcd& k, const Eigen::MatrixXcd& b) {
  if (k.rows() == 0 || k.rows() != k.cols() || b.rows() != k.rows() || b.cols() != k.cols()) {
    throw ConvergenceError(
        "generalized eigenproblem needs two square matrices of equal size >= 1, got " +
        std::to_string(k.rows()) + "x" + std::to_string(k.cols()) + " and " +
        std::to_string(b.rows()) + "x" + std::to_string(b.cols()));
  }
  if (!k.allFinite() || !b.allFinite()) {
    throw ConvergenceError(
        "generalized eigenproblem: the matrices contain NaN or infinite entries");
  }
}

void normalize_columns(Eigen::MatrixXcd& vectors) {
  for (Eigen::Index j = 0; j < vectors.cols(); ++j) {
    Eigen::VectorXcd column = vectors.col(j);
    normalize_phase(column);
    vectors.col(j) = column;
  }
}

// Solves run on the framework's threads; OpenBLAS threads on top of those only
// oversubscribe the cores (measured: 168-DOF zggev 1.5 s wall for 0.1 s CPU).
// Once per copy of this library (the CLI and each solver plugin hold one).
void single_threaded_blas() {
  static const bool done = [] {
    keep_blas_single_threaded();
    return true;
  }();
  (void)done;
}

GeneralizedEigenResult solve_zggev(const Eigen::MatrixXcd& k, const Eigen::MatrixXcd& b) {
  single_threaded_blas();
  const auto n = static_cast<lapack_int>(k.rows());
  // zggev overwrites its inputs with the generalized Schur form.
  Eigen::MatrixXcd k_work = k;
  Eigen::MatrixXcd b_work = b;
  Eigen::VectorXcd alpha(n);
  Eigen::VectorXcd beta(n);
  Eigen::MatrixXcd right_vectors(n, n);
  std::complex<double> unused_left = 0.0;
  const lapack_int info =
      LAPACKE_zggev(LAPACK_COL_MAJOR, 'N', 'V', n, k_work.data(), n, b_work.data(), n, alpha.data(),
                    beta.data(), &unused_left, 1, right_vectors.data(), n);
  if (info < 0) {
    throw ConvergenceError("zggev: argument " + std::to_string(-info) + " had an illegal value");
  }
  if (info > 0) {
    throw ConvergenceError("zggev: the QZ iteration failed (info = " + std::to_string(info) + ")");
  }
  // QZ is backward stable: the computed (alpha, beta) are exact for a pencil
  // within ~eps of (K, B). |beta| at that noise level means B is singular to
  // working precision and lambda = alpha/beta is meaningless.
  const double tolerance = singular_threshold(k.rows());
  const double k_norm = k.norm();
  const double b_norm = b.norm();
  GeneralizedEigenResult result;
  result.eigenvalues.resize(n);
  for (lapack_int j = 0; j < n; ++j) {
    const bool beta_zero = std::abs(beta(j)) <= tolerance * b_norm;
    const bool alpha_zero = std::abs(alpha(j)) <= tolerance * k_norm;
    if (beta_zero && alpha_zero) {
      throw ConvergenceError(
          "zggev: singular pencil (alpha and beta both ~0): the eigenvalues are undefined");
    }
    if (beta_zero) {
      throw ConvergenceError(
          "zggev: infinite eigenvalue (|beta| = " + std::to_string(std::abs(beta(j))) +
          " vs ||B|| = " + std::to_string(b_norm) + "): the mass-like matrix B is singular");
    }
    result.eigenvalues(j) = alpha(j) / beta(j);
  }
  if (!result.eigenvalues.allFinite() || !right_vectors.allFinite()) {
    throw ConvergenceError("zggev: non-finite eigenvalues or eigenvectors");
  }
  result.eigenvectors = std::move(right_vectors);
  normalize_columns(result.eigenvectors);
  return result;
}

// B^-1 K by partial-pivot LU, refusing a B that is singular to working
// precision (its eigenvalues would be garbage, not infinities).
Eigen::MatrixXcd reduce_to_standard(const Eigen::MatrixXcd& k, const Eigen::MatrixXcd& b,
                                    const char* method_name) {
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(b);
  const double reciprocal_condition = lu.rcond();
  // The negated comparison also catches a NaN estimate from a zero pivot.
  if (!(reciprocal_condition > singular_threshold(k.rows()))) {
    throw ConvergenceError(std::string(method_name) +
                           ": the mass-like matrix B is singular to working precision "
                           "(reciprocal condition number estimate " +
                           std::to_string(reciprocal_condition) + ")");
  }
  Eigen::MatrixXcd reduced = lu.solve(k);
  if (!reduced.allFinite()) {
    throw ConvergenceError(std::string(method_name) + ": B^-1 K is not finite");
  }
  return reduced;
}

GeneralizedEigenResult solve_eigen_standard(const Eigen::MatrixXcd& k, const Eigen::MatrixXcd& b) {
  const Eigen::MatrixXcd reduced = reduce_to_standard(k, b, "eigen_standard");
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(reduced, /*computeEigenvectors=*/true);
  if (solver.info() != Eigen::Success) {
    throw ConvergenceError("eigen_standard: the complex Schur iteration did not converge");
  }
  GeneralizedEigenResult result;
  result.eigenvalues = solver.eigenvalues();
  result.eigenvectors = solver.eigenvectors();
  if (!result.eigenvalues.allFinite() || !result.eigenvectors.allFinite()) {
    throw ConvergenceError("eigen_standard: non-finite eigenvalues or eigenvectors");
  }
  normalize_columns(result.eigenvectors);
  return result;
}

// zgeev on an already reduced A = B^-1 K (overwritten).
GeneralizedEigenResult zgeev_standard(Eigen::MatrixXcd& reduced) {
  single_threaded_blas();
  const auto n = static_cast<lapack_int>(reduced.rows());
  GeneralizedEigenResult result;
  result.eigenvalues.resize(n);
  result.eigenvectors.resize(n, n);
  std::complex<double> unused_left = 0.0;
  const lapack_int info =
      LAPACKE_zgeev(LAPACK_COL_MAJOR, 'N', 'V', n, reduced.data(), n, result.eigenvalues.data(),
                    &unused_left, 1, result.eigenvectors.data(), n);
  if (info < 0) {
    throw ConvergenceError("zgeev: argument " + std::to_string(-info) + " had an illegal value");
  }
  if (info > 0) {
    throw ConvergenceError("zgeev: the QR iteration failed (info = " + std::to_string(info) + ")");
  }
  if (!result.eigenvalues.allFinite() || !result.eigenvectors.allFinite()) {
    throw ConvergenceError("lapack_standard: non-finite eigenvalues or eigenvectors");
  }
  normalize_columns(result.eigenvectors);
  return result;
}

GeneralizedEigenResult solve_lapack_standard(const Eigen::MatrixXcd& k, const Eigen::MatrixXcd& b) {
  Eigen::MatrixXcd reduced = reduce_to_standard(k, b, "lapack_standard");
  return zgeev_standard(reduced);
}

// The reduction to B^-1 K loses about log10(cond B) digits; QZ does not. For
// the cascade problems B is mass plus apparent mass and well conditioned, and
// the reduction is some 1.6 times faster.
GeneralizedEigenResult solve_automatic(const Eigen::MatrixXcd& k, const Eigen::MatrixXcd& b) {
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(b);
  if (!(lu.rcond() > 1e-8)) return solve_zggev(k, b);
  Eigen::MatrixXcd reduced = lu.solve(k);
  if (!reduced.allFinite()) return solve_zggev(k, b);
  return zgeev_standard(reduced);
}

}  // namespace

const char* to_string(GeneralizedMethod method) {
  switch (method) {
    case GeneralizedMethod::lapack_zggev:
      return "lapack_zggev";
    case GeneralizedMethod::eigen_standard:
      return "eigen_standard";
    case GeneralizedMethod::lapack_standard:
      return "lapack_standard";
    case GeneralizedMethod::automatic:
      return "auto";
  }
  return "unknown";
}

GeneralizedMethod parse_generalized_method(std::string_view name) {
  if (name == "lapack_zggev") return GeneralizedMethod::lapack_zggev;
  if (name == "eigen_standard") return GeneralizedMethod::eigen_standard;
  if (name == "lapack_standard") return GeneralizedMethod::lapack_standard;
  if (name == "auto") return GeneralizedMethod::automatic;
  throw ParameterError("method",
                       "unknown eigensolver method '" + std::string(name) +
                           "' (choices: auto, lapack_zggev, eigen_standard, lapack_standard)");
}

double singular_threshold(Eigen::Index dimension) {
  return 100.0 * static_cast<double>(dimension) * std::numeric_limits<double>::epsilon();
}

GeneralizedEigenResult solve_generalized(const Eigen::MatrixXcd& stiffness_like,
                                         const Eigen::MatrixXcd& mass_like,
                                         GeneralizedMethod method) {
  require_square_pair(stiffness_like, mass_like);
  switch (method) {
    case GeneralizedMethod::lapack_zggev:
      return solve_zggev(stiffness_like, mass_like);
    case GeneralizedMethod::eigen_standard:
      return solve_eigen_standard(stiffness_like, mass_like);
    case GeneralizedMethod::lapack_standard:
      return solve_lapack_standard(stiffness_like, mass_like);
    case GeneralizedMethod::automatic:
      return solve_automatic(stiffness_like, mass_like);
  }
  throw ConvergenceError("unknown generalized eigensolver method");
}

void normalize_phase(Eigen::VectorXcd& v) {
  const double norm = v.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw ConvergenceError("eigenvector is zero or not finite and cannot be normalised");
  }
  Eigen::Index largest = 0;
  double largest_modulus = -1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double modulus = std::abs(v(i));
    if (modulus > largest_modulus) {
      largest_modulus = modulus;
      largest = i;
    }
  }
  // Multiplying by conj(v_largest)/|v_largest| makes that entry real positive.
  const std::complex<double> rotation = std::conj(v(largest)) / largest_modulus;
  v *= rotation / norm;
  v(largest) = std::complex<double>(v(largest).real(), 0.0);
}

double relative_residual(const Eigen::MatrixXcd& stiffness_like, const Eigen::MatrixXcd& mass_like,
                         std::complex<double> lambda, const Eigen::VectorXcd& x) {
  const Eigen::VectorXcd r = stiffness_like * x - lambda * (mass_like * x);
  const double scale = (stiffness_like.norm() + std::abs(lambda) * mass_like.norm()) * x.norm();
  return r.norm() / scale;
}

}  // namespace astromic::eigen
