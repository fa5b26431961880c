#include "analyses/mistuning_statistics_summary.hpp"

#include <algorithm>
#include <astromic/errors.hpp>
#include <sstream>
#include <tuple>

#include "analyses/mistuning_statistics_random.hpp"

namespace astromic::analyses::statistics {

SampleSummary summarize_samples(const std::vector<SampleOutcome>& outcomes, std::size_t weight) {
  SampleSummary s;
  s.samples = outcomes.size() * weight;
  for (const auto& o : outcomes) {
    if (!o.converged) {
      s.unconverged += weight;
      continue;
    }
    s.mu.push_back(o.mu_bar);
    if (o.mu_bar > 0.0) s.flutter += weight;
  }
  s.converged = s.mu.size() * weight;
  if (!s.mu.empty()) {
    double sum = 0.0;
    for (double m : s.mu) sum += m;
    s.mu_mean = sum / static_cast<double>(s.mu.size());
    s.p_flutter = static_cast<double>(s.flutter) / static_cast<double>(s.converged);
  }
  std::sort(s.mu.begin(), s.mu.end());
  std::tie(s.wilson_low, s.wilson_high) = wilson(s.flutter, s.converged);
  s.mu_p05 = percentile(s.mu, 0.05);
  s.mu_p50 = percentile(s.mu, 0.5);
  s.mu_p95 = percentile(s.mu, 0.95);
  return s;
}

void check_unconverged(const SampleSummary& summary, double max_fraction, const std::string& group,
                       const std::string& units) {
  if (summary.unconverged == 0) return;
  if (static_cast<double>(summary.unconverged) <=
      max_fraction * static_cast<double>(summary.samples))
    return;
  std::ostringstream o;
  o << group << ": " << summary.unconverged << " of " << summary.samples
    << " samples did not converge, more than max_unconverged_fraction = " << max_fraction
    << " allows (" << units << ")";
  throw ConvergenceError(o.str());
}

void add_counts(results::Json& j, const SampleSummary& summary) {
  j.set("converged", static_cast<std::int64_t>(summary.converged));
  j.set("unconverged", static_cast<std::int64_t>(summary.unconverged));
  j.set("flutter_count", static_cast<std::int64_t>(summary.flutter));
  j.set("p_flutter", summary.p_flutter);
  j.set("wilson_95", results::Json::numbers({summary.wilson_low, summary.wilson_high}));
}

}  // namespace astromic::analyses::statistics
