// Complex generalized eigenproblem  K x = lambda B x  with right eigenvectors.
//
// Methods (docs/theory/eigenproblem.md):
//   lapack_zggev     QZ on the pencil (K, B) through LAPACKE zggev (default);
//                    no inversion of B, singular B shows as beta ~ 0;
//   eigen_standard   LU-solve C = B^-1 K, then Eigen::ComplexEigenSolver on C
//                    (independent of LAPACK: the cross-check);
//   lapack_standard  the same reduction, then LAPACK zgeev on C: about 2-3x
//                    faster than zggev for well-conditioned B (here M + A).
// A failure (LAPACK info != 0, no convergence, infinite or undefined
// eigenvalues from a singular B or a singular pencil, non-finite input) is
// thrown as astromic::ConvergenceError; it is never returned as numbers.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <string_view>

namespace astromic::eigen {

/// automatic: lapack_standard when B is well conditioned (reciprocal condition
/// estimate above 1e-8), else lapack_zggev.
enum class GeneralizedMethod { lapack_zggev, eigen_standard, lapack_standard, automatic };

/// "lapack_zggev", "eigen_standard", "lapack_standard" or "auto".
const char* to_string(GeneralizedMethod method);
/// Inverse of to_string; throws astromic::ParameterError (key "method") otherwise.
GeneralizedMethod parse_generalized_method(std::string_view name);

struct GeneralizedEigenResult {
  Eigen::VectorXcd eigenvalues;   ///< lambda_j, in the order the method returned them
  Eigen::MatrixXcd eigenvectors;  ///< column j belongs to lambda_j, normalised (see below)
};

/// Relative size of |beta| (zggev) or of the reciprocal condition number of B
/// (eigen_standard, lapack_standard) below which B is treated as singular:
/// 100 n eps.
double singular_threshold(Eigen::Index dimension);

/// Solves K x = lambda B x for square K, B of equal size (n >= 1). Every
/// eigenvector has unit 2-norm and the phase fixed by normalize_phase.
GeneralizedEigenResult solve_generalized(
    const Eigen::MatrixXcd& stiffness_like, const Eigen::MatrixXcd& mass_like,
    GeneralizedMethod method = GeneralizedMethod::lapack_zggev);

/// Scales v to unit 2-norm and rotates its phase so that its component of
/// largest modulus (the first one on exact ties) is real and positive. This
/// makes eigenvectors reproducible: a simple eigenvector is unique up to a
/// complex factor, which this removes. Throws ConvergenceError for v = 0 or
/// a non-finite v.
void normalize_phase(Eigen::VectorXcd& v);

/// ||K x - lambda B x|| / ((||K|| + |lambda| ||B||) ||x||), Frobenius norms of
/// the matrices: the backward error of an eigenpair, ~ n eps for a stable method.
double relative_residual(const Eigen::MatrixXcd& stiffness_like, const Eigen::MatrixXcd& mass_like,
                         std::complex<double> lambda, const Eigen::VectorXcd& x);

}  // namespace astromic::eigen
