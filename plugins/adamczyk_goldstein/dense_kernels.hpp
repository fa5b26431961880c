// Small dense complex kernels of the supersonic cascade (products, LU
// solves), written here instead of calling BLAS/LAPACK: at the sizes met
// (n ~ 20-150) a library call's overhead dominates, and OpenBLAS would bring
// its own threads into every process that loads the plugin.
//
// Each kernel is compiled for AVX-512, AVX2 and the SSE2 baseline and the
// processor's best is picked once (ASTROMIC_SIMD = avx512 / avx2 / baseline
// caps it). All versions give bit-identical results: every operation is
// element-wise in a fixed order, the one reduction (LU back substitution)
// keeps eight partial sums whatever the lane width and adds them in a fixed
// order, and the plugin is compiled with -ffp-contract=off (no FMA
// contraction in one version and not in another).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <cstddef>

namespace astromic::supersonic::dense {

using Complex = std::complex<double>;

/// 3 AVX-512, 2 AVX2, 1 SSE2 baseline (after the ASTROMIC_SIMD cap).
int simd_level();
/// "avx512", "avx2" or "baseline".
const char* simd_name();
/// For tests: switch the kernels to `level` (capped at what the processor
/// has); returns the level now in use.
int set_simd_level(int level);

/// C = alpha A B (+ C if accumulate), column-major, A m x k, B k x n.
void multiply(int m, int n, int k, Complex alpha, const Complex* a, int lda, const Complex* b,
              int ldb, bool accumulate, Complex* c, int ldc);

/// target[i] += factor * source[i], i < count.
void add_scaled(Complex* target, Complex factor, const Complex* source, std::size_t count);

/// The far kernel's Chebyshev series at node pairs: with coefficients a_m
/// (m < nc, complex, a_0 doubled), per pair q (u = u[q], w = w[q] = 2 u^2 - 1)
/// even[q] = sum_l a_2l T_l(w) and odd[q] = sum_l a_2l+1 V_l(w) (V the
/// third-kind polynomials), by Clenshaw's recurrence, pairs in vectors.
void chebyshev_pairs(const double* a_re, const double* a_im, int nc, const double* w,
                     std::size_t pairs, double* even_re, double* even_im, double* odd_re,
                     double* odd_im);

/// Solves a x = b by LU with partial pivoting (b: one column per right-hand
/// side, replaced by x; a is left unspecified). False if a is singular or
/// the factors are not finite.
bool solve(Eigen::MatrixXcd& a, Eigen::MatrixXcd& b);

}  // namespace astromic::supersonic::dense
