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
