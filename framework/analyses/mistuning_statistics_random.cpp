#include "analyses/mistuning_statistics_random.hpp"

#include <Random123/philox.h>

#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>

namespace astromic::analyses::statistics {

std::array<std::uint64_t, 4> philox4x64_10(const std::array<std::uint64_t, 4>& counter,
                                           const std::array<std::uint64_t, 2>& key) {
  r123::Philox4x64 generator;
  const r123::Philox4x64::ctr_type c = {{counter[0], counter[1], counter[2], counter[3]}};
  const r123::Philox4x64::key_type k = {{key[0], key[1]}};
  const r123::Philox4x64::ctr_type r = generator(c, k);
  return {r.v[0], r.v[1], r.v[2], r.v[3]};
}

double unit_open(std::uint64_t word) { return (static_cast<double>(word >> 12) + 0.5) * 0x1.0p-52; }

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

double normal_quantile(double p) {
  // P. J. Acklam, "An algorithm for computing the inverse normal cumulative
  // distribution function" (2003): rational approximations in a central
  // region and two tails, coefficients as published.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  if (!(p > 0.0 && p < 1.0)) throw DomainError("normal_quantile: p must be in (0, 1)");
  double x = 0.0;
  if (p < kLow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - kLow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step (Acklam's refinement): e = Phi(x) - p, u = e sqrt(2 pi) e^{x^2/2}.
  const double e = normal_cdf(x) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

Distribution parse_distribution(const std::string& name) {
  if (name == "normal") return Distribution::normal;
  if (name == "truncated_normal") return Distribution::truncated_normal;
  if (name == "uniform") return Distribution::uniform;
  throw ParameterError("distribution",
                       "unknown distribution \"" + name + "\" (normal, truncated_normal, uniform)");
}

const char* to_string(Distribution d) {
  switch (d) {
    case Distribution::normal:
      return "normal";
    case Distribution::truncated_normal:
      return "truncated_normal";
    case Distribution::uniform:
      return "uniform";
  }
  return "?";
}

double factor_of_uniform(double u, const FactorLaw& law) {
  if (law.spread == 0.0) return 1.0;
  switch (law.distribution) {
    case Distribution::normal:
      return 1.0 + law.spread * normal_quantile(u);
    case Distribution::truncated_normal: {
      const double lo = normal_cdf(-law.truncation), hi = normal_cdf(law.truncation);
      return 1.0 + law.spread * normal_quantile(lo + u * (hi - lo));
    }
    case Distribution::uniform:
      return 1.0 + law.spread * (2.0 * u - 1.0);
  }
  return 1.0;
}

std::vector<double> sample_factors(std::uint64_t seed, std::uint64_t spread_index,
                                   std::uint64_t sample_index, int count, const FactorLaw& law) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(count));
  std::array<std::uint64_t, 4> block{};
  for (int draw = 0; draw < count; ++draw) {
    if (draw % 4 == 0) {
      block = philox4x64_10({spread_index, sample_index, static_cast<std::uint64_t>(draw / 4), 0},
                            {seed, kStreamTag});
    }
    out.push_back(factor_of_uniform(unit_open(block[static_cast<std::size_t>(draw % 4)]), law));
  }
  return out;
}

std::pair<double, double> wilson(std::size_t k, std::size_t n) {
  if (n == 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double denominator = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denominator;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace astromic::analyses::statistics
