// The analyses a config can run. Each reads the Study, writes its tables
// and plots into the results folder and fills results.json.
#pragma once

#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "model/study.hpp"
#include "results/json.hpp"
#include "results/results_writer.hpp"

namespace astromic::analyses {

/// Progress lines on stderr, only when wanted (a terminal, or --progress).
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  void report(const std::string& line) const;
  /// Always on stderr, progress or not: what a user must not miss (numbers
  /// that did not converge).
  void warn(const std::string& line) const;
  bool enabled() const { return enabled_; }
  /// "WHAT: done/total (P %), about T left": the estimate extrapolates the
  /// time since the first step() call of this Progress (done counted from it).
  /// Safe to call from worker threads.
  void step(const std::string& what, long done, long total) const;

 private:
  bool enabled_ = false;
  mutable std::mutex mutex_;
  mutable std::optional<std::chrono::steady_clock::time_point> first_step_;
  mutable long first_done_ = 0;
};

/// "done/total (P %), about T left" (T as "12 s", "3 min", "1.5 h"); the
/// estimate is left out until one step has taken measurable time.
std::string progress_text(double elapsed_s, long done_since_start, long done, long total);

struct AnalysisRun {
  model::Study& study;
  results::ResultsWriter& out;
  results::Json& results;  ///< object; the analysis adds its entries
  const Progress& progress;
};

using AnalysisFunction = void (*)(AnalysisRun& run);

/// Every analysis states whether its numbers converged: results.json gets
/// "converged" (true when `unconverged` is empty) and "unconverged" (one
/// line per number that did not), and each line goes to stderr. Only
/// reached with unconverged_modes = "report"; otherwise such a run fails.
void record_convergence(AnalysisRun& run, const std::vector<std::string>& unconverged);

struct AnalysisEntry {
  model::AnalysisDefinition definition;
  AnalysisFunction run = nullptr;
};

const std::vector<AnalysisEntry>& analysis_catalog();
std::vector<model::AnalysisDefinition> analysis_definitions();
const AnalysisEntry* find_analysis(const std::string& name);

// Defined in their own files.
AnalysisEntry campbell_analysis();
AnalysisEntry stability_analysis();
AnalysisEntry flutter_boundary_analysis();
AnalysisEntry section_comparison_analysis();
AnalysisEntry sensitivities_analysis();
AnalysisEntry mistuning_design_analysis();
AnalysisEntry mistuning_statistics_analysis();

/// Checks of [flutter_boundary] (flutter_boundary_checks.cpp).
void check_flutter_boundary(model::SectionCheck& check);

}  // namespace astromic::analyses
