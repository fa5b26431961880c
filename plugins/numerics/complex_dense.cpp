#include "numerics/complex_dense.hpp"

#include <algorithm>
#include <vector>

#include "numerics/lanes.hpp"

// The lane helpers are always inlined into the per-ISA versions; the ABI of
// a vector return value (what -Wpsabi warns about) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace astromic::numerics {
namespace {

using Complex = std::complex<double>;

template <int L>
struct MaskOf;
template <>
struct MaskOf<8> {
  using type = long long __attribute__((vector_size(64)));
};
template <>
struct MaskOf<4> {
  using type = long long __attribute__((vector_size(32)));
};
template <>
struct MaskOf<2> {
  using type = long long __attribute__((vector_size(16)));
};

// (re, im) pairs swapped to (im, re).
template <int L>
[[gnu::always_inline]] inline Vec<L> swap_pairs(Vec<L> v) {
  using Mask = typename MaskOf<L>::type;
  if constexpr (L == 8)
    return __builtin_shuffle(v, Mask{1, 0, 3, 2, 5, 4, 7, 6});
  else if constexpr (L == 4)
    return __builtin_shuffle(v, Mask{1, 0, 3, 2});
  else
    return __builtin_shuffle(v, Mask{1, 0});
}

template <int L>
[[gnu::always_inline]] inline Vec<L> broadcast(double x) {
  Vec<L> v;
  for (int l = 0; l < L; ++l) v[l] = x;
  return v;
}
// (-x, x, -x, x, ...): times swap_pairs(a) it gives (-a_im x, a_re x).
template <int L>
[[gnu::always_inline]] inline Vec<L> alternating(double x) {
  Vec<L> v;
  for (int l = 0; l < L; ++l) v[l] = (l % 2 == 0) ? -x : x;
  return v;
}

// c += z a element by element, written as c + a z_re + swap(a) (-z_im, z_im)
// in every version (the scalar tail included), so that all give the same bits.
template <int L>
[[gnu::always_inline]] inline void axpy_body(double* __restrict c, const double* __restrict a,
                                             Complex z, std::size_t doubles) {
  using V = Vec<L>;
  const V re = broadcast<L>(z.real()), im = alternating<L>(z.imag());
  std::size_t i = 0;
  for (; i + L <= doubles; i += L) {
    V av, cv;
    load_lanes(av, a + i);
    load_lanes(cv, c + i);
    cv = cv + av * re + swap_pairs<L>(av) * im;
    store_lanes(c + i, cv);
  }
  for (; i < doubles; i += 2) {
    const double ar = a[i], ai = a[i + 1];
    const double cr = c[i] + ar * z.real() + ai * (-z.imag());
    const double ci = c[i + 1] + ai * z.real() + ar * z.imag();
    c[i] = cr;
    c[i + 1] = ci;
  }
}

// C(rows, j0 .. j0 + NC) += A(rows, :) Z for NV vectors of rows from
// double offset i, Z = alpha B(:, j0 .. j0 + NC) given as z[l NC + c]: the
// NV x NC accumulators stay in registers over the whole inner dimension, and
// each load of A serves NC columns (the product was bound by the loads of A
// before).
template <int L, int NV, int NC>
[[gnu::always_inline]] inline void multiply_tile(int k, const Complex* z, const Complex* a, int lda,
                                                 double* const* cj, std::size_t i) {
  using V = Vec<L>;
  V acc[NC][NV];
  for (int c = 0; c < NC; ++c)
    for (int v = 0; v < NV; ++v) load_lanes(acc[c][v], cj[c] + i + v * L);
  const V sign = alternating<L>(1.0);
  for (int l = 0; l < k; ++l) {
    const double* al = reinterpret_cast<const double*>(a + static_cast<std::ptrdiff_t>(l) * lda);
    V av[NV], sw[NV];
    for (int v = 0; v < NV; ++v) {
      load_lanes(av[v], al + i + v * L);
      sw[v] = swap_pairs<L>(av[v]);
    }
    for (int c = 0; c < NC; ++c) {
      const Complex zc = z[l * NC + c];
      const V re = broadcast<L>(zc.real()), im = broadcast<L>(zc.imag()) * sign;
      for (int v = 0; v < NV; ++v) acc[c][v] = acc[c][v] + av[v] * re + sw[v] * im;
    }
  }
  for (int c = 0; c < NC; ++c)
    for (int v = 0; v < NV; ++v) store_lanes(cj[c] + i + v * L, acc[c][v]);
}

// Scratch of one product: alpha B for a column group, and the rows of A and
// C past the last whole vector, packed into whole zero-padded vectors.
struct MultiplyScratch {
  std::vector<Complex> z;
  std::vector<double> a_tail, c_tail;
};

// NC columns of C: row tiles of kRowVectors vectors, then of one vector,
// then the rows past the last whole vector through the packed tail (the
// same operations element by element, on zero padding beyond).
template <int L, int NC>
[[gnu::always_inline]] inline void multiply_columns(int m, int k, Complex alpha, const Complex* a,
                                                    int lda, const Complex* b, int ldb,
                                                    bool accumulate, Complex* c, int ldc,
                                                    MultiplyScratch& scratch) {
  constexpr int kRowVectors = L == 8 ? 4 : 2;
  const std::size_t doubles = static_cast<std::size_t>(m) * 2;
  const std::size_t whole = doubles / L * L, rest = doubles - whole;
  double* cj[NC];
  for (int q = 0; q < NC; ++q) {
    cj[q] = reinterpret_cast<double*>(c + static_cast<std::ptrdiff_t>(q) * ldc);
    if (!accumulate) std::fill(cj[q], cj[q] + doubles, 0.0);
  }
  Complex* z = scratch.z.data();
  for (int l = 0; l < k; ++l)
    for (int q = 0; q < NC; ++q)
      z[l * NC + q] = alpha * b[l + static_cast<std::ptrdiff_t>(q) * ldb];
  std::size_t i = 0;
  for (; i + kRowVectors * L <= whole; i += kRowVectors * L)
    multiply_tile<L, kRowVectors, NC>(k, z, a, lda, cj, i);
  for (; i < whole; i += L) multiply_tile<L, 1, NC>(k, z, a, lda, cj, i);
  if (rest > 0) {
    double* tail[NC];
    for (int q = 0; q < NC; ++q) {
      tail[q] = scratch.c_tail.data() + q * L;
      std::fill(tail[q], tail[q] + L, 0.0);
      std::copy(cj[q] + whole, cj[q] + doubles, tail[q]);
    }
    multiply_tile<L, 1, NC>(k, z, reinterpret_cast<const Complex*>(scratch.a_tail.data()), L / 2,
                            tail, 0);
    for (int q = 0; q < NC; ++q) std::copy(tail[q], tail[q] + rest, cj[q] + whole);
  }
}

// Column j of C is a sum over l of A's column l times alpha B(l, j),
// accumulated in that order, each element as c + a re(z) + swap(a) (-im z,
// im z) (the same bits however the rows and columns are tiled); columns in
// groups of kColumns.
template <int L>
[[gnu::always_inline]] inline void multiply_body(int m, int n, int k, Complex alpha,
                                                 const Complex* a, int lda, const Complex* b,
                                                 int ldb, bool accumulate, Complex* c, int ldc) {
  constexpr int kColumns = 4;
  thread_local MultiplyScratch scratch;
  scratch.z.resize(static_cast<std::size_t>(k) * kColumns);
  scratch.c_tail.resize(static_cast<std::size_t>(kColumns) * L);
  const std::size_t doubles = static_cast<std::size_t>(m) * 2;
  const std::size_t whole = doubles / L * L;
  if (whole < doubles) {
    scratch.a_tail.assign(static_cast<std::size_t>(k) * L, 0.0);
    for (int l = 0; l < k; ++l) {
      const double* al = reinterpret_cast<const double*>(a + static_cast<std::ptrdiff_t>(l) * lda);
      std::copy(al + whole, al + doubles, scratch.a_tail.data() + static_cast<std::size_t>(l) * L);
    }
  }
  // (Plain calls, no lambda: a lambda would not inherit the caller's target
  // attribute, and the inlined lanes would be compiled for the baseline.)
#define ASTROMIC_MULTIPLY_COLUMNS(count)                                                         \
  multiply_columns<L, count>(m, k, alpha, a, lda, b + static_cast<std::ptrdiff_t>(j) * ldb, ldb, \
                             accumulate, c + static_cast<std::ptrdiff_t>(j) * ldc, ldc, scratch)
  int j = 0;
  for (; j + kColumns <= n; j += kColumns) ASTROMIC_MULTIPLY_COLUMNS(kColumns);
  if (n - j == 3) ASTROMIC_MULTIPLY_COLUMNS(3);
  if (n - j == 2) ASTROMIC_MULTIPLY_COLUMNS(2);
  if (n - j == 1) ASTROMIC_MULTIPLY_COLUMNS(1);
#undef ASTROMIC_MULTIPLY_COLUMNS
}

ASTROMIC_NUMERICS_VERSIONS(void, multiply, multiply_body,
                           (int m, int n, int k, Complex alpha, const Complex* a, int lda,
                            const Complex* b, int ldb, bool acc, Complex* c, int ldc),
                           (m, n, k, alpha, a, lda, b, ldb, acc, c, ldc))

ASTROMIC_NUMERICS_VERSIONS(void, axpy, axpy_body,
                           (double* c, const double* a, Complex z, std::size_t doubles),
                           (c, a, z, doubles))

}  // namespace

void complex_multiply(int m, int n, int k, Complex alpha, const Complex* a, int lda,
                      const Complex* b, int ldb, bool accumulate, Complex* c, int ldc) {
  const auto implementation = ASTROMIC_NUMERICS_PICK(multiply);
  implementation(m, n, k, alpha, a, lda, b, ldb, accumulate, c, ldc);
}

void complex_add_scaled(Complex* target, Complex factor, const Complex* source, std::size_t count) {
  const auto implementation = ASTROMIC_NUMERICS_PICK(axpy);
  implementation(reinterpret_cast<double*>(target), reinterpret_cast<const double*>(source), factor,
                 2 * count);
}

}  // namespace astromic::numerics
