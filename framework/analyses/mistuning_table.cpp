#include "analyses/mistuning_table.hpp"

#include <map>
#include <string>

namespace astromic::analyses {

results::Json write_mistuning_table(AnalysisRun& run) {
  const model::Study& study = run.study;
  const int blades = study.structure->geometry().blade_count;
  const std::vector<BladeModification> mods = study.mistuning->modifications(blades);
  results::CsvTable csv;
  csv.columns = {"blade", "s", "kind", "name", "value"};
  results::Json by_blade = results::Json::object();
  for (std::size_t b = 0; b < mods.size(); ++b) {
    results::Json one = results::Json::object();
    const std::pair<const char*, const std::map<std::string, double>*> kinds[] = {
        {"property_scale", &mods[b].property_scale},
        {"frequency_scale", &mods[b].frequency_scale},
        {"damping_ratio", &mods[b].damping_ratio}};
    for (const auto& [kind, values] : kinds) {
      if (values->empty()) continue;
      results::Json entries = results::Json::object();
      for (const auto& [name, value] : *values) {
        csv.add_row(
            {std::to_string(b + 1), std::to_string(b), kind, name, results::format_number(value)});
        entries.set(name, value);
      }
      one.set(kind, std::move(entries));
    }
    by_blade.set(std::to_string(b + 1), std::move(one));
  }
  run.out.write_text("mistuning.csv", csv.to_string());
  results::Json entry = results::Json::object();
  entry.set("plugin", model::plugin_name(study, "mistuning"));
  entry.set("file", "mistuning.csv");
  entry.set("blade_numbering", "blades keyed from 1; s = blade - 1 as in docs/theory/mistuning.md");
  entry.set("blades", std::move(by_blade));
  return entry;
}

}  // namespace astromic::analyses
