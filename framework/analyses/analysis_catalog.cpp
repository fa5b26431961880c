#include <algorithm>
#include <cstdio>
#include <iostream>

#include "analyses/analysis.hpp"

namespace astromic::analyses {

void Progress::report(const std::string& line) const {
  if (enabled_) std::cerr << "astromic: " << line << std::endl;
}

void Progress::warn(const std::string& line) const {
  std::cerr << "astromic: warning: " << line << std::endl;
}

void record_convergence(AnalysisRun& run, const std::vector<std::string>& unconverged) {
  run.results.set("converged", unconverged.empty());
  results::Json list = results::Json::array();
  for (const auto& line : unconverged) {
    list.push(line);
    run.progress.warn(run.study.analysis + ": " + line);
  }
  run.results.set("unconverged", std::move(list));
}

std::string progress_text(double elapsed_s, long done_since_start, long done, long total) {
  std::string text = std::to_string(done) + "/" + std::to_string(total);
  if (total > 0) text += " (" + std::to_string(100 * done / total) + " %)";
  if (done_since_start > 0 && elapsed_s > 0 && done < total) {
    const double left_s =
        elapsed_s / static_cast<double>(done_since_start) * static_cast<double>(total - done);
    char buffer[32];
    if (left_s < 90) {
      std::snprintf(buffer, sizeof buffer, "%.0f s", std::max(1.0, left_s));
    } else if (left_s < 5400) {
      std::snprintf(buffer, sizeof buffer, "%.0f min", left_s / 60);
    } else {
      std::snprintf(buffer, sizeof buffer, "%.1f h", left_s / 3600);
    }
    text += ", about " + std::string(buffer) + " left";
  }
  return text;
}

void Progress::step(const std::string& what, long done, long total) const {
  if (!enabled_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!first_step_) {
    first_step_ = now;
    first_done_ = done;
  }
  const double elapsed = std::chrono::duration<double>(now - *first_step_).count();
  report(what + ": " + progress_text(elapsed, done - first_done_, done, total));
}

const std::vector<AnalysisEntry>& analysis_catalog() {
  static const std::vector<AnalysisEntry> catalog = {campbell_analysis(),
                                                     stability_analysis(),
                                                     flutter_boundary_analysis(),
                                                     section_comparison_analysis(),
                                                     sensitivities_analysis(),
                                                     mistuning_design_analysis(),
                                                     mistuning_statistics_analysis()};
  return catalog;
}

std::vector<model::AnalysisDefinition> analysis_definitions() {
  std::vector<model::AnalysisDefinition> out;
  for (const auto& entry : analysis_catalog()) out.push_back(entry.definition);
  return out;
}

const AnalysisEntry* find_analysis(const std::string& name) {
  for (const auto& entry : analysis_catalog()) {
    if (entry.definition.name == name) return &entry;
  }
  return nullptr;
}

}  // namespace astromic::analyses
