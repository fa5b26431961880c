// Chebyshev numerics shared by the cascade theories: Lobatto points, the
// transform from values at them to a Chebyshev series, vectorised Clenshaw
// sums of a complex series at many points, and the first- and fourth-kind
// polynomials T_n and W_n by their trigonometric forms.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace astromic::numerics {

/// cos(pi i / m), i = 0..m (Chebyshev-Lobatto points), made once per m and
/// process (thread-safe; the reference stays valid).
const std::vector<double>& lobatto_points(int m);

/// The (m + 1) x (m + 1) matrix that maps values at the Lobatto points to
/// Chebyshev coefficients, a_n = (2/m) sum'' f_i cos(pi n i / m) (a_0 and
/// a_m halved), stored by columns: element [i (m + 1) + n]. Made once per m.
const std::vector<double>& chebyshev_transform(int m);

/// The Chebyshev coefficients a_0..a_m (real and imaginary parts apart) of
/// the interpolant of `values` at the m + 1 Lobatto points: the columns of
/// chebyshev_transform(m) scaled by the values and added in index order.
void chebyshev_coefficients(const std::complex<double>* values, int m, double* coef_r,
                            double* coef_i);

/// out[q] = sum_{n=0}^{degree} coef[n] T_n(u[q]), q < count, by Clenshaw's
/// recurrence, 32 points at a time in vector registers. Same bits on every
/// instruction set.
void chebyshev_sum(const double* coef_r, const double* coef_i, int degree, const double* u,
                   double* out_r, double* out_i, std::size_t count);

/// A series sum_m a_m T_m(u) split into its even and odd halves at points
/// given by w = 2 u^2 - 1: even[q] = sum_l a_2l T_l(w[q]) and odd[q] =
/// sum_l a_2l+1 V_l(w[q]) (V the third-kind polynomials, T_2l+1(u) =
/// u V_l(w)), so that sum a_m T_m(+-u) = even +- u odd: one recurrence of
/// half the length serves u and -u. Coefficients a_0..a_{nc-1} (real and
/// imaginary parts apart, a_0 doubled, i.e. the series is a_0/2 + ...), by
/// Clenshaw's recurrence, points in vector lanes. Same bits on every
/// instruction set.
void chebyshev_even_odd_sums(const double* a_re, const double* a_im, int nc, const double* w,
                             std::size_t count, double* even_re, double* even_im, double* odd_re,
                             double* odd_im);

/// out[i] += column[i] * (value_r + i value_i), i < size, vectorised.
void add_scaled_column(const double* column, double value_r, double value_i, double* out_r,
                       double* out_i, std::size_t size);

/// T_n(x) = cos(n acos x), x clamped to [-1, 1].
double chebyshev_t(int n, double x);

/// W_n(x) = sin((n + 1/2) theta) / sin(theta / 2), x = cos theta (fourth
/// kind; W_n(1) = 2 n + 1), x clamped to [-1, 1].
double chebyshev_w(int n, double x);

}  // namespace astromic::numerics
