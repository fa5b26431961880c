// What a group of Monte-Carlo samples says (P(flutter), its Wilson
// interval, mu_bar mean and percentiles), and what happens to samples whose
// frequency iteration did not converge: they are counted and named, never
// a number, and beyond a set share of a group they fail the run. Shared by
// mistuning_statistics and mistuning_design's robustness study.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "results/json.hpp"

namespace astromic::analyses::statistics {

/// One sample as the statistics count it.
struct SampleOutcome {
  bool converged = false;
  double mu_bar = 0.0;  ///< only meaningful when converged
};

struct SampleSummary {
  std::size_t samples = 0, converged = 0, unconverged = 0, flutter = 0;
  /// Over the converged samples only (NaN when there are none).
  double p_flutter = std::nan(""), wilson_low = 0.0, wilson_high = 1.0;
  double mu_mean = std::nan(""), mu_p05 = std::nan(""), mu_p50 = std::nan(""),
         mu_p95 = std::nan("");
  std::vector<double> mu;  ///< of the converged samples, ascending
};

/// The summary of `outcomes`, each standing for `weight` samples (spread
/// 0: one solve stands for all).
SampleSummary summarize_samples(const std::vector<SampleOutcome>& outcomes, std::size_t weight = 1);

/// Sets the summary's counts in `j`, in the results' order: converged,
/// unconverged, flutter_count, p_flutter, wilson_95.
void add_counts(results::Json& j, const SampleSummary& summary);

/// Default of the `max_unconverged_fraction` keys.
inline constexpr double kDefaultMaxUnconvergedFraction = 0.01;

/// Throws ConvergenceError ("GROUP: k of n samples did not converge (more
/// than the allowed share f): UNITS") when more than max_fraction of the
/// group's samples did not converge; `units` names them.
void check_unconverged(const SampleSummary& summary, double max_fraction, const std::string& group,
                       const std::string& units);

}  // namespace astromic::analyses::statistics
