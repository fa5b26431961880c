#include "numerics/complex_dense.hpp"

#include <algorithm>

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

// Column j of C is a sum over l of A's column l times alpha B(l, j),
// accumulated in that order; the columns of C are held in registers in
// chunks of four vectors.
template <int L>
[[gnu::always_inline]] inline void multiply_body(int m, int n, int k, Complex alpha,
                                                 const Complex* a, int lda, const Complex* b,
                                                 int ldb, bool accumulate, Complex* c, int ldc) {
  using V = Vec<L>;
  constexpr int kChunk = 4 * L;  // doubles per register chunk
  const std::size_t doubles = static_cast<std::size_t>(m) * 2;
  for (int j = 0; j < n; ++j) {
    double* cj = reinterpret_cast<double*>(c + static_cast<std::ptrdiff_t>(j) * ldc);
    if (!accumulate) std::fill(cj, cj + doubles, 0.0);
    std::size_t i = 0;
    for (; i + kChunk <= doubles; i += kChunk) {
      V c0, c1, c2, c3;
      load_lanes(c0, cj + i);
      load_lanes(c1, cj + i + L);
      load_lanes(c2, cj + i + 2 * L);
      load_lanes(c3, cj + i + 3 * L);
      for (int l = 0; l < k; ++l) {
        const Complex z = alpha * b[l + static_cast<std::ptrdiff_t>(j) * ldb];
        const V re = broadcast<L>(z.real()), im = alternating<L>(z.imag());
        const double* al =
            reinterpret_cast<const double*>(a + static_cast<std::ptrdiff_t>(l) * lda);
        V a0, a1, a2, a3;
        load_lanes(a0, al + i);
        load_lanes(a1, al + i + L);
        load_lanes(a2, al + i + 2 * L);
        load_lanes(a3, al + i + 3 * L);
        c0 = c0 + a0 * re + swap_pairs<L>(a0) * im;
        c1 = c1 + a1 * re + swap_pairs<L>(a1) * im;
        c2 = c2 + a2 * re + swap_pairs<L>(a2) * im;
        c3 = c3 + a3 * re + swap_pairs<L>(a3) * im;
      }
      store_lanes(cj + i, c0);
      store_lanes(cj + i + L, c1);
      store_lanes(cj + i + 2 * L, c2);
      store_lanes(cj + i + 3 * L, c3);
    }
    if (i < doubles) {
      for (int l = 0; l < k; ++l) {
        const Complex z = alpha * b[l + static_cast<std::ptrdiff_t>(j) * ldb];
        const double* al =
            reinterpret_cast<const double*>(a + static_cast<std::ptrdiff_t>(l) * lda);
        axpy_body<L>(cj + i, al + i, z, doubles - i);
      }
    }
  }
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
