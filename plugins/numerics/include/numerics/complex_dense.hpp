// Small dense products of interleaved complex matrices (std::complex /
// Eigen storage), vectorised: at the sizes of the cascade collocation
// systems (n ~ 20-600) a BLAS call's overhead dominates, and OpenBLAS would
// bring its worker threads into every process that loads a plugin.
// Same bits on every instruction set (element-wise in a fixed order).
#pragma once

#include <complex>
#include <cstddef>

namespace astromic::numerics {

/// C = alpha A B (+ C if accumulate), column-major, A m x k, B k x n,
/// leading dimensions lda, ldb, ldc (complex elements). Column j of C is
/// accumulated over l = 0..k-1 in that order.
void complex_multiply(int m, int n, int k, std::complex<double> alpha,
                      const std::complex<double>* a, int lda, const std::complex<double>* b,
                      int ldb, bool accumulate, std::complex<double>* c, int ldc);

/// target[i] += factor * source[i], i < count.
void complex_add_scaled(std::complex<double>* target, std::complex<double> factor,
                        const std::complex<double>* source, std::size_t count);

}  // namespace astromic::numerics
