// Random per-blade factors for the mistuning statistics, drawn so that any
// one sample can be reproduced on its own, on any platform, whatever the
// number of threads or MPI ranks (docs/theory/mistuning.md, "Statistics").
//
// Stream: Philox4x64-10 (Salmon et al., SC'11; Random123) keyed by
// {seed, kStreamTag}; the counter {spread index, sample index, block, 0}
// gives four 64-bit words per block, word w of block b being draw 4 b + w.
// Draw d = property index * N + blade. A word x becomes the uniform
// u = (floor(x / 2^12) + 1/2) 2^-52 in the open interval (0, 1), and u a
// factor by the inverse CDF written out here (no std:: distributions, whose
// results differ between standard libraries).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace astromic::analyses::statistics {

/// Second key word: "astromic" in ASCII, so that other uses of Philox with
/// the same seed give other streams.
inline constexpr std::uint64_t kStreamTag = 0x617374726f6d6963ULL;

/// Philox4x64-10 of one counter under one key.
std::array<std::uint64_t, 4> philox4x64_10(const std::array<std::uint64_t, 4>& counter,
                                           const std::array<std::uint64_t, 2>& key);

/// The uniform in (0, 1) of one 64-bit word (see above).
double unit_open(std::uint64_t word);

/// Inverse of the standard normal CDF, p in (0, 1): Acklam's rational
/// approximation (relative error 1.2e-9) refined by one Halley step on
/// Phi(x) - p with Phi from std::erfc, which leaves a few ulp.
double normal_quantile(double p);
/// Standard normal CDF, 0.5 erfc(-x / sqrt 2).
double normal_cdf(double x);

enum class Distribution { normal, truncated_normal, uniform };
Distribution parse_distribution(const std::string& name);  ///< throws ParameterError
const char* to_string(Distribution d);

struct FactorLaw {
  Distribution distribution = Distribution::normal;
  double spread = 0.0;      ///< standard deviation (normal ones) or half-width (uniform)
  double truncation = 3.0;  ///< truncated_normal: |factor - 1| <= truncation * spread
};

/// Factor 1 + spread z of one uniform u in (0, 1): z = Phi^-1(u) (normal),
/// Phi^-1 of u mapped onto [Phi(-c), Phi(c)] (truncated, c = truncation),
/// 2u - 1 (uniform). spread = 0 gives exactly 1.
double factor_of_uniform(double u, const FactorLaw& law);

/// The `count` factors of one sample (draws 0 .. count-1 of its stream).
std::vector<double> sample_factors(std::uint64_t seed, std::uint64_t spread_index,
                                   std::uint64_t sample_index, int count, const FactorLaw& law);

/// 95 % Wilson score interval of a proportion k / n (E. B. Wilson, JASA
/// 22, 1927): centre (p + z^2/2n) / (1 + z^2/n), half-width
/// z sqrt(p (1 - p)/n + z^2/4n^2) / (1 + z^2/n), z = 1.959964; [0, 1] for n = 0.
std::pair<double, double> wilson(std::size_t k, std::size_t n);

/// Percentile q in [0, 1] of sorted values by linear interpolation between
/// order statistics (Hyndman & Fan 1996, definition 7: position (n - 1) q);
/// NaN for no values.
double percentile(const std::vector<double>& sorted, double q);

}  // namespace astromic::analyses::statistics
