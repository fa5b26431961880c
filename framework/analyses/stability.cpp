// Stability at one operating point: the cascade eigenvalues of the modes of
// interest (Kaza & Kielb Figs. 4-5), their blade participation, and plots.
#include <cmath>
#include <numbers>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_table.hpp"
#include "analyses/mode_shapes.hpp"
#include "model/strip_flow.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses {

namespace {

void write_root_locus(AnalysisRun& run, const CascadeModesResult& r) {
  std::ostringstream data;
  data << "# mu_bar nu_bar ibpa_deg family_index\n";
  for (const auto& m : r.modes) {
    data << results::format_number(m.summary.mu_bar) << " "
         << results::format_number(m.summary.nu_bar) << " "
         << results::format_number(m.summary.ibpa_deg) << " " << static_cast<int>(m.summary.family)
         << "\n";
  }
  run.out.write_text("root_locus.dat", data.str());
  std::ostringstream body;
  body << "set title "
       << plots::study_title("Eigenvalues i sqrt({/Symbol g}) = {/Symbol m} + i {/Symbol n}",
                             run.study)
       << "\nset xlabel 'real part {/Symbol m} (> 0: flutter)'\n"
       << "set ylabel 'imaginary part {/Symbol n} = {/Symbol w}/{/Symbol w}_0 ({/Symbol w}_0 = "
       << plots::label_number(r.omega0_rad_s, 5) << " rad/s)'\n"
       << "set grid\nset cblabel 'interblade phase angle (deg) of the modes of interest'\n"
       << "set cbrange [0:360]\nset palette defined (0 '#1f77b4', 90 '#2ca02c', 180 '#ffbf00', "
          "270 '#d62728', 360 '#1f77b4')\n"
       << "set xrange [*<0:0<*]\n"
       << "set arrow from 0, graph 0 to 0, graph 1 nohead lw 2 lc rgb '#444444'\n"
       << "plot 'root_locus.dat' using 1:2:3 with points pt 7 ps 1.3 palette notitle\n";
  const auto plot = plots::render(run.out.path(""), "root_locus", body.str());
  if (!plot.rendered) run.progress.report(plot.message);
}

void write_participation(AnalysisRun& run, const CascadeModesResult& r) {
  if (r.least_stable < 0) return;
  const auto& m = r.modes[r.least_stable];
  std::ostringstream data;
  data << "# blade participation (amplitude, max 1) of the least stable mode\n";
  for (std::size_t b = 0; b < m.summary.blade_participation.size(); ++b) {
    data << b + 1 << " " << results::format_number(m.summary.blade_participation[b]) << "\n";
  }
  run.out.write_text("participation.dat", data.str());
  const std::string title =
      "Blade participation, least stable mode: " + plots::label_number(m.summary.frequency_hz) +
      " Hz, IBPA " + plots::label_number(m.summary.ibpa_deg) +
      " deg, {/Symbol m} = " + plots::label_number(m.summary.mu_bar, 3);
  std::ostringstream body;
  body << "set title " << plots::study_title(title, run.study) << "\n"
       << "set xlabel 'blade (numbered from 1)'\nset ylabel 'amplitude (max = 1)'\n"
       << "set yrange [0:1.1]\nset xrange [0:" << m.summary.blade_participation.size() + 1 << "]\n"
       << "set style fill solid 0.8\nset boxwidth 0.7\nset grid y\n"
       << "plot 'participation.dat' using 1:2 with boxes lc rgb '#1f77b4' notitle\n";
  const auto plot = plots::render(run.out.path(""), "participation", body.str());
  if (!plot.rendered) run.progress.report(plot.message);
}

void run_stability(AnalysisRun& run) {
  const OperatingPoint op = *run.study.operating_point;
  CascadeModesSettings settings = read_mode_settings(run.study.analysis_parameters);
  run.progress.report("stability: solving the cascade eigenproblem");
  // The frequency iteration is most of the run: one step per mode iterated.
  settings.iteration.mode_done = [&run](std::size_t done, std::size_t total) {
    run.progress.step("stability: frequency iteration, modes", static_cast<long>(done),
                      static_cast<long>(total));
  };
  const CascadeModesResult r = cascade_modes(run.study, op, settings);

  run.out.write_text("eigenvalues.csv", eigenvalues_csv(r).to_string());
  results::Json& results = run.results;
  results::Json point = results::Json::object();
  point.set("rotor_speed_rad_s", op.rotor_speed_rad_s);
  point.set("rotor_speed_rpm", op.rotor_speed_rad_s * 30.0 / std::numbers::pi);
  point.set("axial_mach", op.axial_mach);
  const auto geometry = run.study.structure->geometry();
  point.set("tip_relative_mach", model::tip_relative_mach(op, geometry.tip_radius_m));
  results.set("operating_point", std::move(point));
  results.set("reference_frequency_rad_s", r.omega0_rad_s);
  results.set("blade_count", geometry.blade_count);
  results.set("mistuning_symmetry", to_string(r.cascade.symmetry));
  results.set("mistuning", write_mistuning_table(run));
  results.set("strips", strips_json(r.strips));
  results.set("eigenvalues", eigenvalues_json(r));
  const std::vector<std::string> unconverged = unconverged_modes(r);
  record_convergence(run, unconverged);
  if (r.least_stable >= 0) {
    const auto& m = r.modes[r.least_stable];
    results::Json worst = results::Json::object();
    worst.set("mode", r.least_stable + 1);
    worst.set("mu_bar", m.summary.mu_bar);
    worst.set("frequency_hz", m.summary.frequency_hz);
    worst.set("ibpa_deg", m.summary.ibpa_deg);
    worst.set("family", to_string(m.summary.family));
    if (!unconverged.empty()) worst.set("among", "converged modes only");
    results.set("least_stable", std::move(worst));
  }
  // An unstable converged mode settles it; otherwise a mode that did not
  // converge leaves the answer open.
  if (r.least_stable >= 0 && r.modes[r.least_stable].summary.mu_bar > 0.0) {
    results.set("stable", false);
  } else if (r.least_stable >= 0 && unconverged.empty()) {
    results.set("stable", true);
  } else {
    results.set("stable", nullptr);
    results.set("stable_unknown_because",
                std::to_string(unconverged.size()) + " mode(s) of interest did not converge");
  }
  write_root_locus(run, r);
  write_participation(run, r);
  write_cascade_mode_shapes(run, r);
}

}  // namespace

AnalysisEntry stability_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "stability";
  entry.definition.description =
      "cascade eigenvalues at one operating point (root locus, blade participation)";
  entry.definition.parameters = mode_settings_parameters();
  entry.definition.needs_operating_point = true;
  entry.definition.needs_aero = true;
  entry.definition.check = check_mode_settings;
  entry.run = run_stability;
  return entry;
}

}  // namespace astromic::analyses
