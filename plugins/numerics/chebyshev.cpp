#include "numerics/chebyshev.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "numerics/lanes.hpp"

namespace astromic::numerics {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Tables that depend on m only, made once per process and never changed
// (std::map nodes do not move, so the references stay valid).
template <typename Make>
const std::vector<double>& table_for(std::map<int, std::vector<double>>& tables, int m, Make make) {
  static std::mutex guard;
  std::lock_guard<std::mutex> lock(guard);
  std::vector<double>& table = tables[m];
  if (table.empty()) table = make(m);
  return table;
}

// Clenshaw at kBlocks vectors of L points at a time, so that the
// recurrences overlap; inlined per instruction set below.
template <int L>
[[gnu::always_inline]] inline void chebyshev_sum_body(const double* coef_r, const double* coef_i,
                                                      int degree, const double* u, double* out_r,
                                                      double* out_i, std::size_t count) {
  using Lanes = Vec<L>;
  constexpr std::size_t kBlocks = 32 / L, kStep = kBlocks * L;
  for (std::size_t start = 0; start < count; start += kStep) {
    Lanes x[kBlocks] = {}, b1r[kBlocks] = {}, b1i[kBlocks] = {}, b2r[kBlocks] = {},
          b2i[kBlocks] = {};
    for (std::size_t b = 0; b < kBlocks; ++b) {
      for (std::size_t l = 0; l < static_cast<std::size_t>(L); ++l) {
        const std::size_t index = start + b * static_cast<std::size_t>(L) + l;
        x[b][l] = index < count ? u[index] : 0.0;
      }
    }
    for (int n = degree; n >= 1; --n) {
      const double cr = coef_r[n], ci = coef_i[n];
      for (std::size_t b = 0; b < kBlocks; ++b) {
        const Lanes two_x = x[b] + x[b];
        const Lanes next_r = cr + two_x * b1r[b] - b2r[b];
        const Lanes next_i = ci + two_x * b1i[b] - b2i[b];
        b2r[b] = b1r[b];
        b2i[b] = b1i[b];
        b1r[b] = next_r;
        b1i[b] = next_i;
      }
    }
    for (std::size_t b = 0; b < kBlocks; ++b) {
      const Lanes sum_r = coef_r[0] + x[b] * b1r[b] - b2r[b];
      const Lanes sum_i = coef_i[0] + x[b] * b1i[b] - b2i[b];
      for (std::size_t l = 0; l < static_cast<std::size_t>(L); ++l) {
        const std::size_t index = start + b * static_cast<std::size_t>(L) + l;
        if (index < count) {
          out_r[index] = sum_r[l];
          out_i[index] = sum_i[l];
        }
      }
    }
  }
}
ASTROMIC_NUMERICS_VERSIONS(void, chebyshev_sum, chebyshev_sum_body,
                           (const double* coef_r, const double* coef_i, int degree, const double* u,
                            double* out_r, double* out_i, std::size_t count),
                           (coef_r, coef_i, degree, u, out_r, out_i, count))

template <int L>
[[gnu::always_inline]] inline void add_scaled_column_body(const double* __restrict column,
                                                          double value_r, double value_i,
                                                          double* __restrict out_r,
                                                          double* __restrict out_i,
                                                          std::size_t size) {
  for (std::size_t n = 0; n < size; ++n) {
    out_r[n] += column[n] * value_r;
    out_i[n] += column[n] * value_i;
  }
}
ASTROMIC_NUMERICS_VERSIONS(void, add_scaled_column, add_scaled_column_body,
                           (const double* column, double value_r, double value_i, double* out_r,
                            double* out_i, std::size_t size),
                           (column, value_r, value_i, out_r, out_i, size))

// Clenshaw in w for the even (T_l) and odd (V_l) halves of the series at
// once, L points per vector, the recurrences in registers. The last,
// partial vector is padded with zeros and only its valid lanes stored:
// every point gets the same lane-wise arithmetic, on every instruction set.
template <int L>
[[gnu::always_inline]] inline void even_odd_body(const double* a_re, const double* a_im, int nc,
                                                 const double* w, std::size_t count,
                                                 double* even_re, double* even_im, double* odd_re,
                                                 double* odd_im) {
  using V = Vec<L>;
  const int top_even = 2 * ((nc - 1) / 2), top_odd = 1 + 2 * ((nc - 2) / 2);
  const double a1_re = nc > 1 ? a_re[1] : 0.0, a1_im = nc > 1 ? a_im[1] : 0.0;
  for (std::size_t q = 0; q < count; q += L) {
    const std::size_t valid = std::min<std::size_t>(L, count - q);
    double padded[L] = {};
    std::copy(w + q, w + q + valid, padded);
    V wv;
    load_lanes(wv, valid == L ? w + q : padded);
    const V two_w = wv + wv;
    // Clenshaw over every other coefficient from `top` down to `last`.
    auto recurrence = [&](int top, int last, V& b1r, V& b1i, V& b2r, V& b2i) {
      for (int m = top; m >= last; m -= 2) {
        const V nr = (two_w * b1r + a_re[m]) - b2r;
        const V ni = (two_w * b1i + a_im[m]) - b2i;
        b2r = b1r;
        b2i = b1i;
        b1r = nr;
        b1i = ni;
      }
    };
    V e1r{}, e1i{}, e2r{}, e2i{}, o1r{}, o1i{}, o2r{}, o2i{};
    recurrence(top_even, 2, e1r, e1i, e2r, e2i);
    recurrence(top_odd, 3, o1r, o1i, o2r, o2i);
    // sum c_l phi_l = c_0 + b_1 phi_1 - b_2: phi_1 = T_1(w) = w (even part,
    // c_0 = a_0 / 2), V_1(w) = 2 w - 1 (odd part, c_0 = a_1).
    const V v1 = two_w - 1.0;
    const V results[4] = {(wv * e1r + 0.5 * a_re[0]) - e2r, (wv * e1i + 0.5 * a_im[0]) - e2i,
                          (v1 * o1r + a1_re) - o2r, (v1 * o1i + a1_im) - o2i};
    double* const outputs[4] = {even_re, even_im, odd_re, odd_im};
    for (int r = 0; r < 4; ++r) {
      if (valid == L)
        store_lanes(outputs[r] + q, results[r]);
      else
        for (std::size_t l = 0; l < valid; ++l) outputs[r][q + l] = results[r][l];
    }
  }
}
ASTROMIC_NUMERICS_VERSIONS(void, even_odd, even_odd_body,
                           (const double* a_re, const double* a_im, int nc, const double* w,
                            std::size_t count, double* er, double* ei, double* orr, double* oi),
                           (a_re, a_im, nc, w, count, er, ei, orr, oi))

}  // namespace

const std::vector<double>& lobatto_points(int m) {
  static std::map<int, std::vector<double>> tables;
  return table_for(tables, m, [](int mm) {
    std::vector<double> points(static_cast<std::size_t>(mm + 1));
    for (int i = 0; i <= mm; ++i) points[static_cast<std::size_t>(i)] = std::cos(kPi * i / mm);
    return points;
  });
}

const std::vector<double>& chebyshev_transform(int m) {
  static std::map<int, std::vector<double>> tables;
  return table_for(tables, m, [](int mm) {
    const std::size_t size = static_cast<std::size_t>(mm + 1);
    std::vector<double> matrix(size * size);
    for (int n = 0; n <= mm; ++n) {
      const double outer = ((n == 0 || n == mm) ? 1.0 : 2.0) / static_cast<double>(mm);
      for (int i = 0; i <= mm; ++i) {
        const double inner = (i == 0 || i == mm) ? 0.5 : 1.0;
        const long turn = (static_cast<long>(n) * i) % (2 * mm);
        matrix[static_cast<std::size_t>(i) * size + static_cast<std::size_t>(n)] =
            outer * inner * std::cos(kPi * static_cast<double>(turn) / mm);
      }
    }
    return matrix;
  });
}

void chebyshev_coefficients(const std::complex<double>* values, int m, double* coef_r,
                            double* coef_i) {
  const std::size_t size = static_cast<std::size_t>(m + 1);
  const std::vector<double>& transform = chebyshev_transform(m);
  std::fill(coef_r, coef_r + size, 0.0);
  std::fill(coef_i, coef_i + size, 0.0);
  for (std::size_t i = 0; i < size; ++i) {
    add_scaled_column(transform.data() + i * size, values[i].real(), values[i].imag(), coef_r,
                      coef_i, size);
  }
}

void chebyshev_sum(const double* coef_r, const double* coef_i, int degree, const double* u,
                   double* out_r, double* out_i, std::size_t count) {
  const auto implementation = ASTROMIC_NUMERICS_PICK(chebyshev_sum);
  implementation(coef_r, coef_i, degree, u, out_r, out_i, count);
}

void chebyshev_even_odd_sums(const double* a_re, const double* a_im, int nc, const double* w,
                             std::size_t count, double* even_re, double* even_im, double* odd_re,
                             double* odd_im) {
  const auto implementation = ASTROMIC_NUMERICS_PICK(even_odd);
  implementation(a_re, a_im, nc, w, count, even_re, even_im, odd_re, odd_im);
}

void add_scaled_column(const double* column, double value_r, double value_i, double* out_r,
                       double* out_i, std::size_t size) {
  const auto implementation = ASTROMIC_NUMERICS_PICK(add_scaled_column);
  implementation(column, value_r, value_i, out_r, out_i, size);
}

double chebyshev_t(int n, double x) { return std::cos(n * std::acos(std::clamp(x, -1.0, 1.0))); }

double chebyshev_w(int n, double x) {
  // W_n(cos theta) = sin((n + 1/2) theta) / sin(theta / 2)
  const double theta = std::acos(std::clamp(x, -1.0, 1.0));
  const double half = std::sin(0.5 * theta);
  if (half < 1e-12) return 2.0 * n + 1.0;  // W_n(1)
  return std::sin((n + 0.5) * theta) / half;
}

}  // namespace astromic::numerics
