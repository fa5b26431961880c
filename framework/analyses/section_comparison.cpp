// Beam versus typical sections (Kaza & Kielb Fig. 4): the tuned cascade's
// eigenvalues from the configured structural model (the beam) and from
// typical sections derived from the same blade at several span stations,
// with the rms distance between each section's eigenvalues and the beam's.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses {

namespace {

// One eigenvalue per interblade phase index: the lowest-frequency mode of
// interest whose dominant phase it is.
std::map<int, std::complex<double>> by_phase(const CascadeModesResult& r) {
  std::map<int, std::complex<double>> out;
  for (const auto& m : r.modes) {
    if (!m.converged) continue;
    const std::complex<double> lambda(m.summary.mu_bar, m.summary.nu_bar);
    auto it = out.find(m.summary.ibpa_index);
    if (it == out.end() || lambda.imag() < it->second.imag()) out[m.summary.ibpa_index] = lambda;
  }
  return out;
}

void run_comparison(AnalysisRun& run) {
  const model::Study& beam = run.study;
  const ParameterSet& p = beam.analysis_parameters;
  const OperatingPoint op = *beam.operating_point;
  CascadeModesSettings settings = read_mode_settings(p);
  if (!settings.reference_frequency_rad_s) {
    settings.reference_frequency_rad_s = first_torsion_frequency(beam, op);
  }
  const std::vector<double> stations = p.get_real_array("span_stations");
  const std::string section_plugin = p.get_string("section_plugin");

  run.progress.report("section_comparison: beam model");
  const CascadeModesResult beam_modes = cascade_modes(beam, op, settings);
  const auto beam_by_phase = by_phase(beam_modes);

  // The sections are derived from the beam's own blade definition.
  const model::PluginUse* structure_use = nullptr;
  for (const auto& use : beam.uses) {
    if (use.section == "structure") structure_use = &use;
  }
  const plugins::PluginRecord& record =
      beam.registry.require(section_plugin, PluginKind::structural_model);
  ParameterSet base;
  for (const auto& spec : record.descriptor.parameters) {
    if (spec.default_value) base.set(spec.name, *spec.default_value);
  }
  for (const auto& [key, value] : structure_use->parameters.values()) {
    if (key.rfind("blade.", 0) == 0) base.set(key, value);
  }
  base.set("mode", std::string("derived_from_blade"));
  if (structure_use->parameters.has("modes.flap")) {
    base.set("beam_modes", structure_use->parameters.values().at("modes.flap"));
  }

  std::vector<std::string> unconverged = unconverged_modes(beam_modes, "beam: ");
  results::CsvTable table;
  table.columns = {"span_station",     "rms_distance",         "rms_distance_unstable_phases",
                   "max_mu_bar",       "torsion_frequency_hz", "phases_compared",
                   "unconverged_modes"};
  results::Json sections = results::Json::array();
  std::ostringstream beam_data;
  beam_data << "# mu_bar nu_bar ibpa_deg (beam)\n";
  for (const auto& m : beam_modes.modes) {
    beam_data << results::format_number(m.summary.mu_bar) << " "
              << results::format_number(m.summary.nu_bar) << " " << m.summary.ibpa_deg << "\n";
  }
  run.out.write_text("beam.dat", beam_data.str());
  std::string plot_lines =
      "'beam.dat' using 1:2 with points pt 7 ps 1.6 lc rgb 'black' title 'beam model'";
  std::optional<double> best_rms, best_station;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    ParameterSet params = base;
    params.set("span_fraction", stations[i]);
    run.progress.report("section_comparison: typical section at eta = " +
                        std::to_string(stations[i]));
    model::Study section;
    section.doc = beam.doc;  // for locating config errors found while solving
    section.analysis = beam.analysis;
    section.uses = beam.uses;
    for (auto& use : section.uses) {
      if (use.section == "structure") {
        use.record = &record;
        use.parameters = params;
      }
    }
    section.structure = beam.registry.create_as<StructuralModel>(record, params);
    section.mistuning = beam.mistuning;
    section.solver = beam.solver;
    section.aero = beam.aero;
    section.threads = beam.threads;
    section.operating_point = op;
    const CascadeModesResult modes = cascade_modes(section, op, settings);
    const auto section_by_phase = by_phase(modes);
    double sum = 0, sum_unstable = 0, max_mu = NAN;
    int count = 0, count_unstable = 0;
    for (const auto& [phase, lambda] : beam_by_phase) {
      auto it = section_by_phase.find(phase);
      if (it == section_by_phase.end()) continue;
      const double d2 = std::norm(it->second - lambda);
      sum += d2;
      ++count;
      if (lambda.real() > 0) {
        sum_unstable += d2;
        ++count_unstable;
      }
    }
    for (const auto& m : modes.modes)
      if (m.converged)
        max_mu = std::isnan(max_mu) ? m.summary.mu_bar : std::max(max_mu, m.summary.mu_bar);
    const std::vector<std::string> station_unconverged =
        unconverged_modes(modes, "eta " + results::format_number(stations[i]) + ": ");
    unconverged.insert(unconverged.end(), station_unconverged.begin(), station_unconverged.end());
    // No phase in common: no distance (null in results.json, with the reason).
    const double rms = count ? std::sqrt(sum / count) : NAN;
    const double rms_unstable = count_unstable ? std::sqrt(sum_unstable / count_unstable) : NAN;
    if (count && (!best_rms || rms < *best_rms)) {
      best_rms = rms;
      best_station = stations[i];
    }
    const double torsion_hz = modes.modes.empty() ? NAN : modes.modes.front().summary.frequency_hz;
    table.add_row({results::format_number(stations[i]), results::format_number(rms),
                   results::format_number(rms_unstable), results::format_number(max_mu),
                   results::format_number(torsion_hz), std::to_string(count),
                   std::to_string(station_unconverged.size())});
    results::Json s = results::Json::object();
    s.set("span_station", stations[i]);
    s.set("rms_distance", rms);
    if (!count) {
      s.set("rms_distance_missing_because",
            "no converged mode shares an interblade phase with the beam's converged modes");
    }
    s.set("rms_distance_unstable_phases", rms_unstable);
    s.set("max_mu_bar", max_mu);
    s.set("converged", station_unconverged.empty());
    s.set("eigenvalues", eigenvalues_json(modes));
    sections.push(std::move(s));
    std::ostringstream data;
    data << "# mu_bar nu_bar ibpa_deg (typical section at eta = " << stations[i] << ")\n";
    for (const auto& m : modes.modes) {
      data << results::format_number(m.summary.mu_bar) << " "
           << results::format_number(m.summary.nu_bar) << " " << m.summary.ibpa_deg << "\n";
    }
    const std::string file = "section_" + std::to_string(i + 1) + ".dat";
    run.out.write_text(file, data.str());
    plot_lines +=
        ", '" + file + "' using 1:2 with points pt " + std::to_string(4 + 2 * (i % 5)) +
        " ps 1.2 title 'typical section, {/Symbol h} = " + results::format_number(stations[i]) +
        "'";
  }
  run.out.write_text("comparison.csv", table.to_string());
  run.out.write_text("eigenvalues.csv", eigenvalues_csv(beam_modes).to_string());
  run.results.set("reference_frequency_rad_s", beam_modes.omega0_rad_s);
  run.results.set("beam_eigenvalues", eigenvalues_json(beam_modes));
  run.results.set("strips", strips_json(beam_modes.strips));
  run.results.set("sections", std::move(sections));
  if (best_rms) {
    run.results.set("best_span_station", *best_station);
    run.results.set("best_rms_distance", *best_rms);
  } else {
    const std::string why =
        "no span station has a converged mode at an interblade phase of the beam's converged modes";
    if (!settings.report_unconverged) throw DomainError("section_comparison: " + why);
    run.results.set("best_span_station", nullptr);
    run.results.set("best_rms_distance", nullptr);
    run.results.set("best_missing_because", why);
    unconverged.push_back("best_rms_distance: " + why);
  }
  record_convergence(run, unconverged);

  std::ostringstream body;
  body << "set title " << plots::quoted("Beam vs typical sections: " + run.study.name) << "\n"
       << "set xlabel 'real part {/Symbol m} (> 0: flutter)'\n"
       << "set ylabel '{/Symbol n} = {/Symbol w}/{/Symbol w}_0 ({/Symbol w}_0 = "
       << results::format_number(beam_modes.omega0_rad_s) << " rad/s)'\n"
       << "set grid\nset key outside right top\n"
       << "set xrange [*<0:0<*]\n"
       << "set arrow from 0, graph 0 to 0, graph 1 nohead lw 2 lc rgb '#444444'\n"
       << "plot " << plot_lines << "\n";
  const auto plot = plots::render(run.out.path(""), "comparison", body.str(), 1200, 750);
  if (!plot.rendered) run.progress.report(plot.message);
}

// The section plugin must be a structural model other than [structure]'s
// that derives a typical section from the blade definition.
void check_comparison(model::SectionCheck& check) {
  check_mode_settings(check);
  const auto& p = check.values();
  if (p.has("span_stations") && p.get_real_array("span_stations").empty()) {
    check.error("span_stations", "no span station: give one or more span fractions in [0, 1]");
  }
  if (!p.has("section_plugin")) return;
  const std::string name = p.get_string("section_plugin");
  const auto& registry = check.study().registry;
  const plugins::PluginRecord* record = registry.find(name);
  if (!record || record->descriptor.kind != PluginKind::structural_model) {
    std::vector<std::string> names;
    for (const auto* r : registry.list(PluginKind::structural_model))
      names.push_back(r->descriptor.name);
    const std::string hint = config::did_you_mean(name, names);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    check.error("section_plugin", "no structural_model plugin named '" + name + "'" +
                                      (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                                      "; found: " + list);
    return;
  }
  if (name == model::plugin_name(check.study(), "structure")) {
    check.error("section_plugin", "'" + name +
                                      "' is the [structure] plugin: the beam would be compared "
                                      "with itself (use a typical-section plugin)");
    return;
  }
  bool has_span = false, derives = false;
  for (const auto& spec : record->descriptor.parameters) {
    if (spec.name == "span_fraction") has_span = true;
    if (spec.name == "mode" && std::find(spec.choices.begin(), spec.choices.end(),
                                         "derived_from_blade") != spec.choices.end())
      derives = true;
  }
  if (!has_span || !derives) {
    check.error("section_plugin", "plugin '" + name +
                                      "' cannot derive a typical section from the blade (it "
                                      "declares no span_fraction and mode = derived_from_blade)");
  }
}

}  // namespace

AnalysisEntry section_comparison_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "section_comparison";
  entry.definition.description =
      "eigenvalues of the configured (beam) model against typical sections derived from the same "
      "blade at several span stations (paper Fig. 4)";
  entry.definition.parameters = {
      {"span_stations",
       ParameterType::real_array,
       "1",
       ParameterValue{std::vector<double>{0.5, 0.6, 0.7, 0.75, 0.8, 0.9}},
       0.0,
       1.0,
       {},
       "span fractions eta of the typical sections"},
      {"section_plugin",
       ParameterType::string,
       "",
       ParameterValue{std::string("typical_section")},
       {},
       {},
       {},
       "structural plugin that derives a section from the blade definition"},
  };
  for (auto& spec : mode_settings_parameters()) entry.definition.parameters.push_back(spec);
  entry.definition.needs_operating_point = true;
  entry.definition.needs_aero = true;
  entry.definition.check = check_comparison;
  entry.run = run_comparison;
  return entry;
}

}  // namespace astromic::analyses
