#include "numerics/padded_lu.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "numerics/lanes.hpp"

namespace astromic::numerics {

double* aligned_doubles(std::vector<double>& storage, std::size_t count) {
  constexpr std::size_t kAlign = kMaxLanes * sizeof(double);
  if (storage.size() < count + kMaxLanes) storage.resize(count + kMaxLanes);
  const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
  return storage.data() + (kAlign - address % kAlign) % kAlign / sizeof(double);
}

namespace {

// Each row is `width` vectors (real and imaginary parts apart, zero padded),
// so that the row updates are whole vectors: an update may start below the
// diagonal, where the entries are never read again.
template <int L>
[[gnu::always_inline]] inline bool solve_padded_body(double* flat_r, double* flat_i, int n, int rhs,
                                                     int row_length, PartialSums order) {
  using Lanes = Vec<L>;
  Lanes* const re = reinterpret_cast<Lanes*>(flat_r);
  Lanes* const im = reinterpret_cast<Lanes*>(flat_i);
  const int width = row_length / L;
  const auto at = [row_length](int i, int j) { return i * row_length + j; };
  for (int k = 0; k < n; ++k) {
    int pivot = k;
    double best = -1.0;
    for (int i = k; i < n; ++i) {
      const double size = flat_r[at(i, k)] * flat_r[at(i, k)] + flat_i[at(i, k)] * flat_i[at(i, k)];
      if (size > best) {
        best = size;
        pivot = i;
      }
    }
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    if (pivot != k) {
      for (int v = 0; v < width; ++v) {
        std::swap(re[k * width + v], re[pivot * width + v]);
        std::swap(im[k * width + v], im[pivot * width + v]);
      }
    }
    const double inv_r = flat_r[at(k, k)] / best, inv_i = -flat_i[at(k, k)] / best;
    const Lanes* row_r = re + k * width;
    const Lanes* row_i = im + k * width;
    for (int i = k + 1; i < n; ++i) {
      Lanes* target_r = re + i * width;
      Lanes* target_i = im + i * width;
      const double a_r = flat_r[at(i, k)], a_i = flat_i[at(i, k)];
      // Zero multipliers are common (block-triangular systems) and change
      // nothing: skipped.
      if (a_r == 0.0 && a_i == 0.0) continue;
      const double l_r = a_r * inv_r - a_i * inv_i;
      const double l_i = a_r * inv_i + a_i * inv_r;
      for (int v = k / L; v < width; ++v) {
        target_r[v] -= l_r * row_r[v] - l_i * row_i[v];
        target_i[v] -= l_r * row_i[v] + l_i * row_r[v];
      }
    }
  }
  // Back substitution, one right-hand side at a time: y holds the unknowns
  // found so far and zeros elsewhere, so that each row's sum runs over whole
  // vectors (the entries below the diagonal are finite and meet zeros) of
  // the first n columns, rounded up to whole groups of kMaxLanes.
  const int unknown_length = (n + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
  const int unknown_width = unknown_length / L;
  thread_local std::vector<double> y_store;
  double* const y_store_r = aligned_doubles(y_store, static_cast<std::size_t>(2 * unknown_length));
  double* const y_store_i = y_store_r + unknown_length;
  Lanes* const y_r = reinterpret_cast<Lanes*>(y_store_r);
  Lanes* const y_i = reinterpret_cast<Lanes*>(y_store_i);
  for (int c = n; c < n + rhs; ++c) {
    std::fill(y_store_r, y_store_r + 2 * unknown_length, 0.0);
    for (int i = n - 1; i >= 0; --i) {
      // Eight partial sums, one per position modulo 8, whatever the vector
      // length (kGroup vectors of L lanes), added in a fixed tree: the
      // rounding is the same on every instruction set.
      constexpr int kGroup = kMaxLanes / L;
      Lanes sum_r[kGroup] = {}, sum_i[kGroup] = {};
      const Lanes* a_r = re + i * width;
      const Lanes* a_i = im + i * width;
      for (int v = i / kMaxLanes * kGroup; v < unknown_width; v += kGroup) {
        for (int g = 0; g < kGroup; ++g) {
          sum_r[g] += a_r[v + g] * y_r[v + g] - a_i[v + g] * y_i[v + g];
          sum_i[g] += a_r[v + g] * y_i[v + g] + a_i[v + g] * y_r[v + g];
        }
      }
      double part_r[kMaxLanes], part_i[kMaxLanes];
      std::memcpy(part_r, sum_r, sizeof part_r);
      std::memcpy(part_i, sum_i, sizeof part_i);
      double x_r = flat_r[at(i, c)], x_i = flat_i[at(i, c)];
      if (order == PartialSums::tree) {
        for (int half = kMaxLanes / 2; half >= 1; half /= 2) {
          for (int l = 0; l < half; ++l) {
            part_r[l] += part_r[l + half];
            part_i[l] += part_i[l + half];
          }
        }
        x_r -= part_r[0];
        x_i -= part_i[0];
      } else {
        for (int l = 0; l < kMaxLanes; ++l) {
          x_r -= part_r[l];
          x_i -= part_i[l];
        }
      }
      const double d_r = flat_r[at(i, i)], d_i = flat_i[at(i, i)];
      const double d2 = d_r * d_r + d_i * d_i;
      const double value_r = (x_r * d_r + x_i * d_i) / d2;
      const double value_i = (x_i * d_r - x_r * d_i) / d2;
      y_store_r[i] = value_r;
      y_store_i[i] = value_i;
      flat_r[at(i, c)] = value_r;
      flat_i[at(i, c)] = value_i;
    }
  }
  return true;
}
ASTROMIC_NUMERICS_VERSIONS(bool, solve_padded, solve_padded_body,
                           (double* re, double* im, int n, int rhs, int row_length,
                            PartialSums order),
                           (re, im, n, rhs, row_length, order))

}  // namespace

std::size_t padded_row_length(int n, int rhs) {
  return static_cast<std::size_t>((n + rhs + kMaxLanes - 1) / kMaxLanes * kMaxLanes);
}

bool solve_padded(double* re, double* im, int n, int rhs, int row_length, PartialSums order) {
  const auto implementation = ASTROMIC_NUMERICS_PICK(solve_padded);
  return implementation(re, im, n, rhs, row_length, order);
}

}  // namespace astromic::numerics
