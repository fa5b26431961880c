// Dense complex kernels of the supersonic cascade; see dense_kernels.hpp.
// Complex numbers stay interleaved (Eigen's storage) in the products; the LU
// works on split, zero-padded rows so that its updates are whole vectors.
#include "dense_kernels.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

// The vector helpers below are always inlined into the per-ISA versions; the
// ABI of a vector return value (what -Wpsabi warns about) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace astromic::supersonic::dense {
namespace {

// The lane width of the fixed-order reduction, and the row padding: the
// widest vector (AVX-512, 8 doubles). Narrower versions split each group of
// eight into 2 or 4 vectors, so every version adds the same partial sums.
constexpr int kGroup = 8;

template <int L>
struct VectorOf;
template <>
struct VectorOf<8> {
  using type = double __attribute__((vector_size(64), aligned(8)));
  using mask = long long __attribute__((vector_size(64)));
};
template <>
struct VectorOf<4> {
  using type = double __attribute__((vector_size(32), aligned(8)));
  using mask = long long __attribute__((vector_size(32)));
};
template <>
struct VectorOf<2> {
  using type = double __attribute__((vector_size(16), aligned(8)));
  using mask = long long __attribute__((vector_size(16)));
};
template <int L>
using Vec = typename VectorOf<L>::type;

// (re, im) pairs swapped to (im, re).
template <int L>
[[gnu::always_inline]] inline Vec<L> swap_pairs(Vec<L> v) {
  if constexpr (L == 8)
    return __builtin_shuffle(v, typename VectorOf<8>::mask{1, 0, 3, 2, 5, 4, 7, 6});
  else if constexpr (L == 4)
    return __builtin_shuffle(v, typename VectorOf<4>::mask{1, 0, 3, 2});
  else
    return __builtin_shuffle(v, typename VectorOf<2>::mask{1, 0});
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
// in every version (the scalar tail below included), so that all give the
// same bits.
template <int L>
[[gnu::always_inline]] inline void axpy_body(double* __restrict c, const double* __restrict a,
                                             Complex z, std::size_t doubles) {
  using V = Vec<L>;
  const V re = broadcast<L>(z.real()), im = alternating<L>(z.imag());
  std::size_t i = 0;
  for (; i + L <= doubles; i += L) {
    const V av = *reinterpret_cast<const V*>(a + i);
    V cv = *reinterpret_cast<V*>(c + i);
    cv = cv + av * re + swap_pairs<L>(av) * im;
    *reinterpret_cast<V*>(c + i) = cv;
  }
  for (; i < doubles; i += 2) {
    const double ar = a[i], ai = a[i + 1];
    const double cr = c[i] + ar * z.real() + ai * (-z.imag());
    const double ci = c[i + 1] + ai * z.real() + ar * z.imag();
    c[i] = cr;
    c[i + 1] = ci;
  }
}

// C = alpha A B (+ C): column j of C is a sum over l of A's column l times
// alpha B(l, j), accumulated in that order; the columns of C are held in
// registers in chunks of four vectors.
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
      V c0 = *reinterpret_cast<V*>(cj + i), c1 = *reinterpret_cast<V*>(cj + i + L),
        c2 = *reinterpret_cast<V*>(cj + i + 2 * L), c3 = *reinterpret_cast<V*>(cj + i + 3 * L);
      for (int l = 0; l < k; ++l) {
        const Complex z = alpha * b[l + static_cast<std::ptrdiff_t>(j) * ldb];
        const V re = broadcast<L>(z.real()), im = alternating<L>(z.imag());
        const double* al =
            reinterpret_cast<const double*>(a + static_cast<std::ptrdiff_t>(l) * lda);
        const V a0 = *reinterpret_cast<const V*>(al + i),
                a1 = *reinterpret_cast<const V*>(al + i + L),
                a2 = *reinterpret_cast<const V*>(al + i + 2 * L),
                a3 = *reinterpret_cast<const V*>(al + i + 3 * L);
        c0 = c0 + a0 * re + swap_pairs<L>(a0) * im;
        c1 = c1 + a1 * re + swap_pairs<L>(a1) * im;
        c2 = c2 + a2 * re + swap_pairs<L>(a2) * im;
        c3 = c3 + a3 * re + swap_pairs<L>(a3) * im;
      }
      *reinterpret_cast<V*>(cj + i) = c0;
      *reinterpret_cast<V*>(cj + i + L) = c1;
      *reinterpret_cast<V*>(cj + i + 2 * L) = c2;
      *reinterpret_cast<V*>(cj + i + 3 * L) = c3;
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

// LU with partial pivoting of the augmented n x (n + rhs) system, rows split
// into real and imaginary parts and padded to `row` doubles (a multiple of
// kGroup). Row updates start at the group holding the pivot column (the
// entries left of it are never read again), so the work and the bits do not
// depend on L.
template <int L>
[[gnu::always_inline]] inline bool lu_body(double* re, double* im, int n, int rhs, int row) {
  using V = Vec<L>;
  auto at = [row](int i, int j) { return static_cast<std::size_t>(i) * row + j; };
  for (int k = 0; k < n; ++k) {
    int pivot = k;
    double best = -1.0;
    for (int i = k; i < n; ++i) {
      const double size = re[at(i, k)] * re[at(i, k)] + im[at(i, k)] * im[at(i, k)];
      if (size > best) {
        best = size;
        pivot = i;
      }
    }
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    if (pivot != k) {
      std::swap_ranges(re + at(k, 0), re + at(k, 0) + row, re + at(pivot, 0));
      std::swap_ranges(im + at(k, 0), im + at(k, 0) + row, im + at(pivot, 0));
    }
    const double inv_r = re[at(k, k)] / best, inv_i = -im[at(k, k)] / best;
    const int start = k / kGroup * kGroup;
    const double* row_r = re + at(k, 0);
    const double* row_i = im + at(k, 0);
    for (int i = k + 1; i < n; ++i) {
      double* target_r = re + at(i, 0);
      double* target_i = im + at(i, 0);
      const double a_r = target_r[k], a_i = target_i[k];
      if (a_r == 0.0 && a_i == 0.0) continue;  // block-triangular systems: most rows
      const double l_r = a_r * inv_r - a_i * inv_i;
      const double l_i = a_r * inv_i + a_i * inv_r;
      const V lr = broadcast<L>(l_r), li = broadcast<L>(l_i);
      for (int v = start; v < row; v += L) {
        const V pr = *reinterpret_cast<const V*>(row_r + v);
        const V pi = *reinterpret_cast<const V*>(row_i + v);
        V tr = *reinterpret_cast<V*>(target_r + v);
        V ti = *reinterpret_cast<V*>(target_i + v);
        tr = tr - (lr * pr - li * pi);
        ti = ti - (lr * pi + li * pr);
        *reinterpret_cast<V*>(target_r + v) = tr;
        *reinterpret_cast<V*>(target_i + v) = ti;
      }
    }
  }
  // Back substitution per right-hand side: y holds the unknowns found so far
  // and zeros elsewhere, so each row's sum runs over whole groups; eight
  // partial sums (lane q of group g holds the terms j = 8 g + q), added in
  // lane order at the end.
  std::vector<double> y_r(static_cast<std::size_t>(row), 0.0),
      y_i(static_cast<std::size_t>(row), 0.0);
  for (int c = n; c < n + rhs; ++c) {
    std::fill(y_r.begin(), y_r.end(), 0.0);
    std::fill(y_i.begin(), y_i.end(), 0.0);
    for (int i = n - 1; i >= 0; --i) {
      V sum_r[kGroup / L] = {}, sum_i[kGroup / L] = {};
      const double* a_r = re + at(i, 0);
      const double* a_i = im + at(i, 0);
      const int end = (n + kGroup - 1) / kGroup * kGroup;
      for (int g = i / kGroup * kGroup; g < end; g += kGroup) {
        for (int q = 0; q < kGroup / L; ++q) {
          const int v = g + q * L;
          const V ar = *reinterpret_cast<const V*>(a_r + v),
                  ai = *reinterpret_cast<const V*>(a_i + v);
          const V yr = *reinterpret_cast<const V*>(y_r.data() + v),
                  yi = *reinterpret_cast<const V*>(y_i.data() + v);
          sum_r[q] = sum_r[q] + (ar * yr - ai * yi);
          sum_i[q] = sum_i[q] + (ar * yi + ai * yr);
        }
      }
      double x_r = a_r[c], x_i = a_i[c];
      for (int q = 0; q < kGroup / L; ++q)
        for (int l = 0; l < L; ++l) {
          x_r -= sum_r[q][l];
          x_i -= sum_i[q][l];
        }
      const double d_r = a_r[i], d_i = a_i[i];
      const double d2 = d_r * d_r + d_i * d_i;
      const double value_r = (x_r * d_r + x_i * d_i) / d2;
      const double value_i = (x_i * d_r - x_r * d_i) / d2;
      y_r[i] = value_r;
      y_i[i] = value_i;
      re[at(i, c)] = value_r;
      im[at(i, c)] = value_i;
    }
  }
  return true;
}

// Clenshaw in w for the even (T_l) and odd (V_l) halves of the series at
// once, L pairs per vector, the recurrences in registers. Per pair the
// arithmetic is that of the scalar tail, so all versions agree bit for bit.
template <int L>
[[gnu::always_inline]] inline void chebyshev_pairs_body(const double* a_re, const double* a_im,
                                                        int nc, const double* w, std::size_t pairs,
                                                        double* even_re, double* even_im,
                                                        double* odd_re, double* odd_im) {
  using V = Vec<L>;
  const int top_even = 2 * ((nc - 1) / 2), top_odd = 1 + 2 * ((nc - 2) / 2);
  std::size_t q = 0;
  for (; q + L <= pairs; q += L) {
    const V wv = *reinterpret_cast<const V*>(w + q);
    const V two_w = wv + wv;
    V e1r{}, e1i{}, e2r{}, e2i{}, o1r{}, o1i{}, o2r{}, o2i{};
    for (int m = top_even; m >= 2; m -= 2) {
      const V nr = (two_w * e1r + a_re[m]) - e2r;
      const V ni = (two_w * e1i + a_im[m]) - e2i;
      e2r = e1r;
      e2i = e1i;
      e1r = nr;
      e1i = ni;
    }
    for (int m = top_odd; m >= 3; m -= 2) {
      const V nr = (two_w * o1r + a_re[m]) - o2r;
      const V ni = (two_w * o1i + a_im[m]) - o2i;
      o2r = o1r;
      o2i = o1i;
      o1r = nr;
      o1i = ni;
    }
    // sum c_l phi_l = c_0 + b_1 phi_1 - b_2: phi_1 = T_1(w) = w (even part,
    // c_0 = a_0 / 2), V_1(w) = 2 w - 1 (odd part, c_0 = a_1).
    const V v1 = two_w - 1.0;
    *reinterpret_cast<V*>(even_re + q) = (wv * e1r + 0.5 * a_re[0]) - e2r;
    *reinterpret_cast<V*>(even_im + q) = (wv * e1i + 0.5 * a_im[0]) - e2i;
    *reinterpret_cast<V*>(odd_re + q) = (v1 * o1r + (nc > 1 ? a_re[1] : 0.0)) - o2r;
    *reinterpret_cast<V*>(odd_im + q) = (v1 * o1i + (nc > 1 ? a_im[1] : 0.0)) - o2i;
  }
  for (; q < pairs; ++q) {
    const double wv = w[q], two_w = wv + wv;
    double e1r = 0, e1i = 0, e2r = 0, e2i = 0, o1r = 0, o1i = 0, o2r = 0, o2i = 0;
    for (int m = top_even; m >= 2; m -= 2) {
      const double nr = (two_w * e1r + a_re[m]) - e2r;
      const double ni = (two_w * e1i + a_im[m]) - e2i;
      e2r = e1r;
      e2i = e1i;
      e1r = nr;
      e1i = ni;
    }
    for (int m = top_odd; m >= 3; m -= 2) {
      const double nr = (two_w * o1r + a_re[m]) - o2r;
      const double ni = (two_w * o1i + a_im[m]) - o2i;
      o2r = o1r;
      o2i = o1i;
      o1r = nr;
      o1i = ni;
    }
    const double v1 = two_w - 1.0;
    even_re[q] = (wv * e1r + 0.5 * a_re[0]) - e2r;
    even_im[q] = (wv * e1i + 0.5 * a_im[0]) - e2i;
    odd_re[q] = (v1 * o1r + (nc > 1 ? a_re[1] : 0.0)) - o2r;
    odd_im[q] = (v1 * o1i + (nc > 1 ? a_im[1] : 0.0)) - o2i;
  }
}

[[gnu::target("arch=x86-64-v4")]] void chebyshev_pairs_avx512(const double* a_re,
                                                              const double* a_im, int nc,
                                                              const double* w, std::size_t pairs,
                                                              double* er, double* ei, double* orr,
                                                              double* oi) {
  chebyshev_pairs_body<8>(a_re, a_im, nc, w, pairs, er, ei, orr, oi);
}
[[gnu::target("arch=x86-64-v3")]] void chebyshev_pairs_avx2(const double* a_re, const double* a_im,
                                                            int nc, const double* w,
                                                            std::size_t pairs, double* er,
                                                            double* ei, double* orr, double* oi) {
  chebyshev_pairs_body<4>(a_re, a_im, nc, w, pairs, er, ei, orr, oi);
}
void chebyshev_pairs_baseline(const double* a_re, const double* a_im, int nc, const double* w,
                              std::size_t pairs, double* er, double* ei, double* orr, double* oi) {
  chebyshev_pairs_body<2>(a_re, a_im, nc, w, pairs, er, ei, orr, oi);
}

[[gnu::target("arch=x86-64-v4")]] void multiply_avx512(int m, int n, int k, Complex alpha,
                                                       const Complex* a, int lda, const Complex* b,
                                                       int ldb, bool acc, Complex* c, int ldc) {
  multiply_body<8>(m, n, k, alpha, a, lda, b, ldb, acc, c, ldc);
}
[[gnu::target("arch=x86-64-v3")]] void multiply_avx2(int m, int n, int k, Complex alpha,
                                                     const Complex* a, int lda, const Complex* b,
                                                     int ldb, bool acc, Complex* c, int ldc) {
  multiply_body<4>(m, n, k, alpha, a, lda, b, ldb, acc, c, ldc);
}
void multiply_baseline(int m, int n, int k, Complex alpha, const Complex* a, int lda,
                       const Complex* b, int ldb, bool acc, Complex* c, int ldc) {
  multiply_body<2>(m, n, k, alpha, a, lda, b, ldb, acc, c, ldc);
}

[[gnu::target("arch=x86-64-v4")]] void axpy_avx512(double* c, const double* a, Complex z,
                                                   std::size_t doubles) {
  axpy_body<8>(c, a, z, doubles);
}
[[gnu::target("arch=x86-64-v3")]] void axpy_avx2(double* c, const double* a, Complex z,
                                                 std::size_t doubles) {
  axpy_body<4>(c, a, z, doubles);
}
void axpy_baseline(double* c, const double* a, Complex z, std::size_t doubles) {
  axpy_body<2>(c, a, z, doubles);
}

[[gnu::target("arch=x86-64-v4")]] bool lu_avx512(double* re, double* im, int n, int rhs, int row) {
  return lu_body<8>(re, im, n, rhs, row);
}
[[gnu::target("arch=x86-64-v3")]] bool lu_avx2(double* re, double* im, int n, int rhs, int row) {
  return lu_body<4>(re, im, n, rhs, row);
}
bool lu_baseline(double* re, double* im, int n, int rhs, int row) {
  return lu_body<2>(re, im, n, rhs, row);
}

int best_simd_level() {
  static const int level = [] {
    __builtin_cpu_init();
    int best = 1;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) best = 2;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512cd"))
      best = 3;
    return best;
  }();
  return level;
}

std::atomic<int>& current_level() {
  static std::atomic<int> level = [] {
    int best = best_simd_level();
    const char* cap = std::getenv("ASTROMIC_SIMD");
    if (cap && std::string(cap) == "avx2") best = std::min(best, 2);
    if (cap && std::string(cap) == "baseline") best = 1;
    return best;
  }();
  return level;
}

// The version of `name` for the level in use (read at every call: the tests
// switch it; the branch costs nothing beside the kernels).
#define ASTROMIC_AG_PICK(name)                                             \
  (current_level().load(std::memory_order_relaxed) == 3   ? &name##_avx512 \
   : current_level().load(std::memory_order_relaxed) == 2 ? &name##_avx2   \
                                                          : &name##_baseline)

}  // namespace

int simd_level() { return current_level().load(std::memory_order_relaxed); }

int set_simd_level(int level) {
  current_level().store(std::clamp(level, 1, best_simd_level()));
  return simd_level();
}

const char* simd_name() {
  return simd_level() == 3 ? "avx512" : simd_level() == 2 ? "avx2" : "baseline";
}

void multiply(int m, int n, int k, Complex alpha, const Complex* a, int lda, const Complex* b,
              int ldb, bool accumulate, Complex* c, int ldc) {
  const auto implementation = ASTROMIC_AG_PICK(multiply);
  implementation(m, n, k, alpha, a, lda, b, ldb, accumulate, c, ldc);
}

void add_scaled(Complex* target, Complex factor, const Complex* source, std::size_t count) {
  const auto implementation = ASTROMIC_AG_PICK(axpy);
  implementation(reinterpret_cast<double*>(target), reinterpret_cast<const double*>(source), factor,
                 2 * count);
}

void chebyshev_pairs(const double* a_re, const double* a_im, int nc, const double* w,
                     std::size_t pairs, double* even_re, double* even_im, double* odd_re,
                     double* odd_im) {
  const auto implementation = ASTROMIC_AG_PICK(chebyshev_pairs);
  implementation(a_re, a_im, nc, w, pairs, even_re, even_im, odd_re, odd_im);
}

bool solve(Eigen::MatrixXcd& a, Eigen::MatrixXcd& b) {
  const auto implementation = ASTROMIC_AG_PICK(lu);
  const int n = static_cast<int>(a.rows());
  const int rhs = static_cast<int>(b.cols());
  const int row = (n + rhs + kGroup - 1) / kGroup * kGroup;
  thread_local std::vector<double> re, im;
  re.assign(static_cast<std::size_t>(row) * n, 0.0);
  im.assign(static_cast<std::size_t>(row) * n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      re[static_cast<std::size_t>(i) * row + j] = a(i, j).real();
      im[static_cast<std::size_t>(i) * row + j] = a(i, j).imag();
    }
  for (int j = 0; j < rhs; ++j)
    for (int i = 0; i < n; ++i) {
      re[static_cast<std::size_t>(i) * row + n + j] = b(i, j).real();
      im[static_cast<std::size_t>(i) * row + n + j] = b(i, j).imag();
    }
  if (!implementation(re.data(), im.data(), n, rhs, row)) return false;
  for (int j = 0; j < rhs; ++j)
    for (int i = 0; i < n; ++i)
      b(i, j) = Complex(re[static_cast<std::size_t>(i) * row + n + j],
                        im[static_cast<std::size_t>(i) * row + n + j]);
  for (int j = 0; j < rhs; ++j)
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(b(i, j).real()) || !std::isfinite(b(i, j).imag())) return false;
  return true;
}

}  // namespace astromic::supersonic::dense
