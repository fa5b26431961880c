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
// interest whose dominant phase it is. `unconverged_phases` gets the phases
// whose lowest mode did not converge (they are not compared, and said so).
std::map<int, std::complex<double>> by_phase(const CascadeModesResult& r,
                                             std::map<int, double>* unconverged_phases = nullptr) {
  std::map<int, std::complex<double>> out;
  std::map<int, std::pair<double, bool>> lowest;  // nu_bar, converged
  for (const auto& m : r.modes) {
    const std::complex<double> lambda(m.summary.mu_bar, m.summary.nu_bar);
    auto low = lowest.find(m.summary.ibpa_index);
    if (low == lowest.end() || lambda.imag() < low->second.first)
      lowest[m.summary.ibpa_index] = {lambda.imag(), m.converged};
    if (!m.converged) continue;
    auto it = out.find(m.summary.ibpa_index);
    if (it == out.end() || lambda.imag() < it->second.imag()) out[m.summary.ibpa_index] = lambda;
  }
  // A phase whose lowest mode did not converge must not be represented by
  // a higher converged one.
  for (const auto& [phase, low] : lowest) {
    if (low.second) continue;
    out.erase(phase);
    if (unconverged_phases) (*unconverged_phases)[phase] = 0.0;
  }
  if (unconverged_phases) {
    for (auto& [phase, deg] : *unconverged_phases) {
      for (const auto& m : r.modes)
        if (m.summary.ibpa_index == phase) deg = m.summary.ibpa_deg;
    }
  }
  return out;
}

// The comparison's metric (docs/theory/typical-section.md): the rms of
// |lambda_section - lambda_beam| over the phases at which the beam is
// unstable, where flutter is decided; the rms over every phase beside it.
constexpr const char* kMetric = "rms_distance_unstable_phases";
constexpr const char* kMetricDefinition =
    "rms over the interblade phases at which the beam's mode is unstable (mu_bar > 0) of "
    "|lambda_section - lambda_beam|, lambda = mu_bar + i nu_bar, one mode per phase (the "
    "lowest-frequency mode of interest); phases whose mode did not converge on either side are "
    "not compared and are listed";
constexpr const char* kOtherMetric = "rms_distance";
constexpr const char* kOtherDefinition = "the same rms over every phase both models have";

struct StationResult {
  double eta = 0.0;
  double rms = NAN, rms_unstable = NAN;
  int compared = 0, compared_unstable = 0;
  std::vector<std::string> unconverged;   ///< modes of this station that did not converge
  std::vector<std::string> not_compared;  ///< beam phases left out, with why
};

// Gnuplot panels, one per span station: the beam's eigenvalues beside the
// section's, each pair of the same phase joined, the station's two
// distances in its title; shared axes so the panels compare.
void write_comparison_plot(AnalysisRun& run, const CascadeModesResult& beam_modes,
                           const std::vector<StationResult>& stations,
                           const std::optional<double>& best_station, double lo_mu, double hi_mu,
                           double lo_nu, double hi_nu) {
  const std::size_t n = stations.size();
  const std::size_t columns = n <= 3 ? n : (n <= 4 ? 2 : 3);
  const std::size_t rows = (n + columns - 1) / columns;
  const double pad_mu = 0.08 * (hi_mu - lo_mu), pad_nu = 0.08 * (hi_nu - lo_nu);
  std::ostringstream body;
  const std::string first_line =
      "Beam (●) vs typical section (○) at each span station {/Symbol h}, {/Symbol "
      "w}_{0} = " +
      plots::label_number(beam_modes.omega0_rad_s, 5) +
      " rad/s; lines join the same phase (dark: beam unstable)";
  std::string metric_line =
      "metric: rms |{/Symbol l}_{section} - {/Symbol l}_{beam}| over the beam's unstable phases";
  if (best_station) metric_line += ", best at {/Symbol h} = " + plots::label_number(*best_station);
  body << "set multiplot layout " << rows << "," << columns << " title "
       << plots::quoted(first_line) << ".\"\\n\"." << plots::study_title(metric_line, run.study)
       << "\n"
       << "set grid\nunset key\n"
       << "set xrange [" << std::min(lo_mu - pad_mu, -pad_mu) << ":"
       << std::max(hi_mu + pad_mu, pad_mu) << "]\n"
       << "set yrange [" << lo_nu - pad_nu << ":" << hi_nu + pad_nu << "]\n"
       << "set xlabel '{/Symbol m} (> 0: flutter)'\n"
       << "set ylabel '{/Symbol n} = {/Symbol w}/{/Symbol w}_{0}'\n"
       << "set arrow 1 from 0, graph 0 to 0, graph 1 nohead lw 2 lc rgb '#444444'\n"
       << "set xtics font ',9'\nset ytics font ',9'\n";
  for (std::size_t i = 0; i < n; ++i) {
    const StationResult& st = stations[i];
    const bool best = best_station && *best_station == st.eta;
    std::string title = "{/Symbol h} = " + plots::label_number(st.eta) + ": rms " +
                        (std::isnan(st.rms_unstable) ? std::string("n/a")
                                                     : plots::label_number(st.rms_unstable, 3)) +
                        " (unstable phases), " +
                        (std::isnan(st.rms) ? std::string("n/a") : plots::label_number(st.rms, 3)) +
                        " (all)";
    if (best) title += ", best";
    if (!st.not_compared.empty())
      title += ", " + std::to_string(st.not_compared.size()) + " phase(s) not compared";
    const std::string pairs = "pairs_" + std::to_string(i + 1) + ".dat";
    const std::string section = "section_" + std::to_string(i + 1) + ".dat";
    body << "set title " << plots::quoted(title) << " textcolor rgb '"
         << (best ? "#b2182b" : "black") << "' font ',10'\n"
         << "plot '" << pairs
         << "' using 1:2:($1 > 0 ? NaN : $3-$1):($4-$2) with vectors nohead lc rgb '#cccccc', '"
         << pairs << "' using 1:2:($1 > 0 ? $3-$1 : NaN):($4-$2) with vectors nohead lw 1.5 "
         << "lc rgb '#555555', 'beam.dat' using 1:2 with points pt 7 ps 1.0 lc rgb 'black', '"
         << section << "' using 1:2 with points pt 6 ps 1.2 lw 2 lc rgb '#d6604d'\n";
  }
  body << "unset multiplot\n";
  const auto plot =
      plots::render(run.out.path(""), "comparison", body.str(),
                    static_cast<int>(430 * columns + 80), static_cast<int>(380 * rows + 110));
  if (!plot.rendered) run.progress.report(plot.message);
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
  const long steps = static_cast<long>(stations.size()) + 1;

  run.progress.report("section_comparison: beam model");
  const CascadeModesResult beam_modes = cascade_modes(beam, op, settings);
  std::map<int, double> beam_unconverged_phases;
  const auto beam_by_phase = by_phase(beam_modes, &beam_unconverged_phases);
  run.progress.step("section_comparison: beam and span stations solved", 1, steps);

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

  const std::vector<std::string> beam_unconverged = unconverged_modes(beam_modes, "beam: ");
  std::vector<std::string> unconverged = beam_unconverged;
  results::CsvTable table;
  table.columns = {"span_station",
                   kMetric,
                   kOtherMetric,
                   "max_mu_bar",
                   "torsion_frequency_hz",
                   "phases_compared",
                   "unstable_phases_compared",
                   "phases_not_compared",
                   "unconverged_modes"};
  results::Json sections = results::Json::array();
  std::ostringstream beam_data;
  beam_data << "# mu_bar nu_bar ibpa_deg (beam)\n";
  double lo_mu = 0, hi_mu = 0, lo_nu = 1e300, hi_nu = -1e300;
  auto extend = [&](double mu, double nu) {
    lo_mu = std::min(lo_mu, mu);
    hi_mu = std::max(hi_mu, mu);
    lo_nu = std::min(lo_nu, nu);
    hi_nu = std::max(hi_nu, nu);
  };
  for (const auto& m : beam_modes.modes) {
    beam_data << results::format_number(m.summary.mu_bar) << " "
              << results::format_number(m.summary.nu_bar) << " " << m.summary.ibpa_deg << "\n";
    extend(m.summary.mu_bar, m.summary.nu_bar);
  }
  run.out.write_text("beam.dat", beam_data.str());
  std::vector<StationResult> results_by_station;
  std::optional<double> best_rms, best_station, best_all_rms, best_all_station;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    ParameterSet params = base;
    params.set("span_fraction", stations[i]);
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
    std::map<int, double> section_unconverged_phases;
    const auto section_by_phase = by_phase(modes, &section_unconverged_phases);
    StationResult st;
    st.eta = stations[i];
    const std::string where = "eta " + results::format_number(stations[i]) + ": ";
    double sum = 0, sum_unstable = 0, max_mu = NAN;
    std::ostringstream pairs;
    pairs << "# beam mu_bar nu_bar, section mu_bar nu_bar, ibpa index (same phase)\n";
    for (const auto& [phase, lambda] : beam_by_phase) {
      auto it = section_by_phase.find(phase);
      if (it == section_by_phase.end()) {
        const bool unconverged_there = section_unconverged_phases.count(phase) > 0;
        st.not_compared.push_back("IBPA index " + std::to_string(phase) +
                                  (unconverged_there
                                       ? ": the section's mode did not converge"
                                       : ": the section has no mode of interest at this phase"));
        continue;
      }
      const double d2 = std::norm(it->second - lambda);
      sum += d2;
      ++st.compared;
      if (lambda.real() > 0) {
        sum_unstable += d2;
        ++st.compared_unstable;
      }
      pairs << results::format_number(lambda.real()) << " " << results::format_number(lambda.imag())
            << " " << results::format_number(it->second.real()) << " "
            << results::format_number(it->second.imag()) << " " << phase << "\n";
    }
    for (const auto& [phase, deg] : beam_unconverged_phases) {
      st.not_compared.push_back("IBPA " + results::format_number(deg) +
                                " deg: the beam's mode did not converge");
    }
    for (const auto& m : modes.modes)
      if (m.converged)
        max_mu = std::isnan(max_mu) ? m.summary.mu_bar : std::max(max_mu, m.summary.mu_bar);
    st.unconverged = unconverged_modes(modes, where);
    unconverged.insert(unconverged.end(), st.unconverged.begin(), st.unconverged.end());
    // No phase in common: no distance (null in results.json, with the reason).
    st.rms = st.compared ? std::sqrt(sum / st.compared) : NAN;
    st.rms_unstable = st.compared_unstable ? std::sqrt(sum_unstable / st.compared_unstable) : NAN;
    if (st.compared_unstable && (!best_rms || st.rms_unstable < *best_rms)) {
      best_rms = st.rms_unstable;
      best_station = stations[i];
    }
    if (st.compared && (!best_all_rms || st.rms < *best_all_rms)) {
      best_all_rms = st.rms;
      best_all_station = stations[i];
    }
    const double torsion_hz = modes.modes.empty() ? NAN : modes.modes.front().summary.frequency_hz;
    table.add_row({results::format_number(stations[i]), results::format_number(st.rms_unstable),
                   results::format_number(st.rms), results::format_number(max_mu),
                   results::format_number(torsion_hz), std::to_string(st.compared),
                   std::to_string(st.compared_unstable), std::to_string(st.not_compared.size()),
                   std::to_string(st.unconverged.size())});
    results::Json s = results::Json::object();
    s.set("span_station", stations[i]);
    s.set(kMetric, st.rms_unstable);
    if (!st.compared_unstable) {
      s.set(std::string(kMetric) + "_missing_because",
            st.compared ? "the beam has no unstable converged mode at a phase the section has"
                        : "no converged mode shares an interblade phase with the beam's");
    }
    s.set(kOtherMetric, st.rms);
    if (!st.compared) {
      s.set("rms_distance_missing_because",
            "no converged mode shares an interblade phase with the beam's converged modes");
    }
    s.set("phases_compared", st.compared);
    s.set("unstable_phases_compared", st.compared_unstable);
    results::Json skipped = results::Json::array();
    for (const auto& line : st.not_compared) skipped.push(line);
    s.set("phases_not_compared", std::move(skipped));
    s.set("max_mu_bar", max_mu);
    s.set("converged", st.unconverged.empty());
    s.set("unconverged_count", st.unconverged.size());
    results::Json names = results::Json::array();
    for (const auto& line : st.unconverged) names.push(line);
    s.set("unconverged_modes", std::move(names));
    s.set("eigenvalues", eigenvalues_json(modes));
    sections.push(std::move(s));
    std::ostringstream data;
    data << "# mu_bar nu_bar ibpa_deg (typical section at eta = " << stations[i] << ")\n";
    for (const auto& m : modes.modes) {
      data << results::format_number(m.summary.mu_bar) << " "
           << results::format_number(m.summary.nu_bar) << " " << m.summary.ibpa_deg << "\n";
      extend(m.summary.mu_bar, m.summary.nu_bar);
    }
    run.out.write_text("section_" + std::to_string(i + 1) + ".dat", data.str());
    run.out.write_text("pairs_" + std::to_string(i + 1) + ".dat", pairs.str());
    results_by_station.push_back(std::move(st));
    run.progress.step("section_comparison: beam and span stations solved", static_cast<long>(i) + 2,
                      steps);
  }
  run.out.write_text("comparison.csv", table.to_string());
  run.out.write_text("eigenvalues.csv", eigenvalues_csv(beam_modes).to_string());
  run.results.set("reference_frequency_rad_s", beam_modes.omega0_rad_s);
  results::Json metric = results::Json::object();
  metric.set("name", kMetric);
  metric.set("definition", kMetricDefinition);
  metric.set("also_reported", kOtherMetric);
  metric.set("also_reported_definition", kOtherDefinition);
  run.results.set("metric", std::move(metric));
  if (best_rms) {
    run.results.set("best_span_station", *best_station);
    run.results.set(std::string("best_") + kMetric, *best_rms);
  } else {
    run.results.set("best_span_station", nullptr);
    run.results.set(std::string("best_") + kMetric, nullptr);
    run.results.set("best_missing_because",
                    "no span station shares a phase at which the beam's converged mode is "
                    "unstable (mu_bar > 0); the all-phase distance is beside it");
  }
  if (best_all_rms) {
    run.results.set("best_span_station_all_phases", *best_all_station);
    run.results.set("best_rms_distance_all_phases", *best_all_rms);
  } else {
    const std::string why =
        "no span station has a converged mode at an interblade phase of the beam's converged modes";
    if (!settings.report_unconverged) throw DomainError("section_comparison: " + why);
    run.results.set("best_span_station_all_phases", nullptr);
    run.results.set("best_rms_distance_all_phases", nullptr);
    unconverged.push_back("best_rms_distance_all_phases: " + why);
  }
  run.results.set("beam_eigenvalues", eigenvalues_json(beam_modes));
  run.results.set("beam_unconverged_count", beam_unconverged.size());
  run.results.set("strips", strips_json(beam_modes.strips));
  run.results.set("sections", std::move(sections));
  std::size_t unconverged_mode_count = beam_unconverged.size();
  for (const auto& st : results_by_station) unconverged_mode_count += st.unconverged.size();
  run.results.set("unconverged_count", unconverged_mode_count);
  record_convergence(run, unconverged);
  write_comparison_plot(run, beam_modes, results_by_station, best_station, lo_mu, hi_mu, lo_nu,
                        hi_nu);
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
