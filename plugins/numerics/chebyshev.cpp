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
[[gnu::target("arch=x86-64-v4")]] void chebyshev_sum_avx512(const double* coef_r,
                                                            const double* coef_i, int degree,
                                                            const double* u, double* out_r,
                                                            double* out_i, std::size_t count) {
  chebyshev_sum_body<8>(coef_r, coef_i, degree, u, out_r, out_i, count);
}
[[gnu::target("arch=x86-64-v3")]] void chebyshev_sum_avx2(const double* coef_r,
                                                          const double* coef_i, int degree,
                                                          const double* u, double* out_r,
                                                          double* out_i, std::size_t count) {
  chebyshev_sum_body<4>(coef_r, coef_i, degree, u, out_r, out_i, count);
}
void chebyshev_sum_baseline(const double* coef_r, const double* coef_i, int degree, const double* u,
                            double* out_r, double* out_i, std::size_t count) {
  chebyshev_sum_body<2>(coef_r, coef_i, degree, u, out_r, out_i, count);
}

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
[[gnu::target("arch=x86-64-v4")]] void add_scaled_column_avx512(const double* column,
                                                                double value_r, double value_i,
                                                                double* out_r, double* out_i,
                                                                std::size_t size) {
  add_scaled_column_body(column, value_r, value_i, out_r, out_i, size);
}
[[gnu::target("arch=x86-64-v3")]] void add_scaled_column_avx2(const double* column, double value_r,
                                                              double value_i, double* out_r,
                                                              double* out_i, std::size_t size) {
  add_scaled_column_body(column, value_r, value_i, out_r, out_i, size);
}
void add_scaled_column_baseline(const double* column, double value_r, double value_i, double* out_r,
                                double* out_i, std::size_t size) {
  add_scaled_column_body(column, value_r, value_i, out_r, out_i, size);
}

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
  static const auto implementation = ASTROMIC_NUMERICS_PICK(chebyshev_sum);
  implementation(coef_r, coef_i, degree, u, out_r, out_i, count);
}

void add_scaled_column(const double* column, double value_r, double value_i, double* out_r,
                       double* out_i, std::size_t size) {
  static const auto implementation = ASTROMIC_NUMERICS_PICK(add_scaled_column);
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
