// The `sensitivities` analysis: a stability run (tuned or mistuned), then for
// every mode of interest the derivatives of mu_bar and nu_bar with respect to
// each blade's properties (docs/theory/sensitivities.md), a plot per critical
// mode, and for a tuned cascade the second-order coefficients of mistuning.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/sensitivities.hpp"
#include "model/parallel.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses {

namespace {

std::vector<BladeParameter> read_parameters(const ParameterSet& p) {
  std::vector<BladeParameter> out;
  for (const auto& text : p.get_string_array("parameters"))
    out.push_back(parse_blade_parameter(text, "parameters"));
  if (out.empty()) throw ParameterError("parameters", "parameters must name at least one property");
  return out;
}

// Delta(mu, nu) per unit |dhat_m|^2, along the frequency iteration.
MuNu per_harmonic(const SecondOrderModel& model, int m, bool with_iteration) {
  std::complex<double> dgamma = model.c[m];
  if (with_iteration) {
    dgamma += model.dgamma_domega_aero * model.omega0_rad_s * mu_nu_change(model.gamma, dgamma).nu /
              model.frequency_feedback;
  }
  return mu_nu_change(model.gamma, dgamma);
}

void plot_mode(AnalysisRun& run, const ModeSensitivity& s, const CascadeMode& mode, int number,
               const std::vector<BladeParameter>& parameters) {
  const std::string stem = "sensitivity_mode_" + std::to_string(number);
  std::ostringstream data;
  data << "# blade (from 0)";
  for (const auto& p : parameters) data << " dmu_bar/d" << p.label() << " dnu_bar/d" << p.label();
  data << "\n";
  const std::size_t blades = s.total.front().size();
  for (std::size_t b = 0; b < blades; ++b) {
    data << b;
    for (std::size_t k = 0; k < parameters.size(); ++k)
      data << " " << results::format_number(s.total[k][b].mu) << " "
           << results::format_number(s.total[k][b].nu);
    data << "\n";
  }
  run.out.write_text(stem + ".dat", data.str());
  std::ostringstream title;
  title.precision(4);
  title << "mode " << number << ": " << mode.summary.frequency_hz << " Hz, IBPA "
        << mode.summary.ibpa_deg << " deg, mu = " << mode.summary.mu_bar;
  // One row per parameter (their units differ): d mu left, d nu right.
  std::ostringstream body;
  body << "set multiplot layout " << parameters.size() << ",2 title "
       << plots::study_title(title.str(), run.study)
       << "\nset grid\nset key off\nset xrange [-0.5:" << blades - 0.5 << "]\n"
       << "set xlabel 'blade s (from 0)'\nset format y '%.2g'\n";
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const std::string label = parameters[k].label();
    body << "set ylabel " << plots::quoted("d{/Symbol m}/d " + label) << "\nplot '" << stem
         << ".dat' using 1:" << 2 + 2 * k << " with linespoints pt 7 lc rgb '#d62728'\n"
         << "set ylabel " << plots::quoted("d{/Symbol n}/d " + label) << "\nplot '" << stem
         << ".dat' using 1:" << 3 + 2 * k << " with linespoints pt 7 lc rgb '#1f77b4'\n";
  }
  body << "unset multiplot\n";
  const auto plot = plots::render(run.out.path(""), stem, body.str(), 1100,
                                  80 + 230 * static_cast<int>(parameters.size()));
  if (!plot.rendered) run.progress.report(plot.message);
}

void run_sensitivities(AnalysisRun& run) {
  const model::Study& study = run.study;
  const OperatingPoint op = *study.operating_point;
  const CascadeModesSettings settings = read_mode_settings(study.analysis_parameters);
  const std::vector<BladeParameter> parameters = read_parameters(study.analysis_parameters);
  const double matrix_step = study.analysis_parameters.get_real("matrix_step");
  const double frequency_step = study.analysis_parameters.get_real("aero_frequency_step");
  const int plot_count = static_cast<int>(study.analysis_parameters.get_int("plot_modes"));
  run.progress.report("sensitivities: solving the cascade eigenproblem");
  const CascadeModesResult r = cascade_modes(study, op, settings);
  const int blades = static_cast<int>(r.cascade.blades.size());
  const std::vector<BladeModification> mods = study.mistuning
                                                  ? study.mistuning->modifications(blades)
                                                  : std::vector<BladeModification>(blades);
  const BladeDerivatives derivatives(*study.structure, op, mods, parameters, matrix_step);
  const bool iterated = settings.frequency_iteration && study.aero;

  run.progress.report("sensitivities: " + std::to_string(r.modes.size()) + " modes");
  std::vector<ModeSensitivity> sens(r.modes.size());
  model::parallel_for(r.modes.size(), study.threads, [&](std::size_t i) {
    if (!r.modes[i].converged) return;
    sens[i] = mode_sensitivity(study, op, r.cascade, derivatives, r.omega0_rad_s, r.modes[i].pair,
                               r.modes[i].omega_aero_rad_s, iterated, frequency_step);
  });

  run.out.write_text("eigenvalues.csv", eigenvalues_csv(r).to_string());
  results::CsvTable csv;
  csv.columns = {"mode",
                 "blade",
                 "property",
                 "dmu_bar",
                 "dnu_bar",
                 "dmu_bar_fixed_frequency",
                 "dnu_bar_fixed_frequency"};
  results::Json list = results::Json::array();
  for (std::size_t i = 0; i < r.modes.size(); ++i) {
    if (!r.modes[i].converged) continue;
    const ModeSensitivity& s = sens[i];
    results::Json e = results::Json::object();
    e.set("mode", static_cast<int>(i + 1));
    e.set("mu_bar", r.modes[i].summary.mu_bar);
    e.set("nu_bar", r.modes[i].summary.nu_bar);
    e.set("ibpa_deg", r.modes[i].summary.ibpa_deg);
    e.set("dgamma_domega_aero_per_rad_s",
          results::Json::numbers({s.dgamma_domega_aero.real(), s.dgamma_domega_aero.imag()}));
    e.set("frequency_feedback", s.frequency_feedback);
    results::Json sums = results::Json::object();
    for (std::size_t k = 0; k < parameters.size(); ++k) {
      double mu = 0.0, nu = 0.0;
      for (int b = 0; b < blades; ++b) {
        mu += s.total[k][b].mu;
        nu += s.total[k][b].nu;
        csv.add_row(
            {std::to_string(i + 1), std::to_string(b), parameters[k].label(),
             results::format_number(s.total[k][b].mu), results::format_number(s.total[k][b].nu),
             results::format_number(s.fixed[k][b].mu), results::format_number(s.fixed[k][b].nu)});
      }
      sums.set(parameters[k].label(), results::Json::numbers({mu, nu}));
    }
    e.set("all_blades_dmu_dnu", std::move(sums));
    list.push(std::move(e));
  }
  run.out.write_text("sensitivities.csv", csv.to_string());

  results::Json& results = run.results;
  results.set("reference_frequency_rad_s", r.omega0_rad_s);
  results.set("blade_count", blades);
  results.set("mistuning_symmetry", to_string(r.cascade.symmetry));
  results.set("derivative",
              iterated ? "total: along the converged frequency iteration (columns dmu_bar, "
                         "dnu_bar); at fixed aero frequency in the *_fixed_frequency columns"
                       : "at fixed aero frequency (no frequency iteration)");
  results::Json names = results::Json::array();
  for (const auto& p : parameters) names.push(results::Json(p.label()));
  results.set("parameters", std::move(names));
  results.set("eigenvalues", eigenvalues_json(r));
  results.set("sensitivities", std::move(list));

  // Critical modes: least stable first.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < r.modes.size(); ++i)
    if (r.modes[i].converged) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return r.modes[a].summary.mu_bar > r.modes[b].summary.mu_bar;
  });
  for (int k = 0; k < plot_count && k < static_cast<int>(order.size()); ++k)
    plot_mode(run, sens[order[k]], r.modes[order[k]], static_cast<int>(order[k] + 1), parameters);

  // Tuned: the second-order (quadratic) effect of a zero-mean pattern on the
  // least stable mode, per harmonic m of the pattern.
  if (r.cascade.symmetry == MistuningSymmetry::tuned && r.least_stable >= 0) {
    const CascadeMode& m = r.modes[r.least_stable];
    results::CsvTable second;
    second.columns = {"property",          "m",
                      "partner_ibpa_deg",  "dmu_bar_per_dhat2",
                      "dnu_bar_per_dhat2", "dgamma_fixed_re",
                      "dgamma_fixed_im"};
    results::Json json = results::Json::object();
    json.set("mode", r.least_stable + 1);
    for (std::size_t k = 0; k < parameters.size(); ++k) {
      const SecondOrderModel model =
          second_order_model(study, op, r.cascade, derivatives, k, r.omega0_rad_s, m.pair,
                             m.omega_aero_rad_s, frequency_step);
      for (int h = 0; h < blades; ++h) {
        const MuNu d = per_harmonic(model, h, iterated);
        second.add_row({parameters[k].label(), std::to_string(h),
                        results::format_number(360.0 * ((model.phase + h) % blades) / blades),
                        results::format_number(d.mu), results::format_number(d.nu),
                        results::format_number(model.c[h].real()),
                        results::format_number(model.c[h].imag())});
      }
      if (blades % 2 == 0) {
        json.set(parameters[k].label() + "_alternate_dmu_bar_per_a2",
                 per_harmonic(model, blades / 2, iterated).mu);
      }
    }
    run.out.write_text("second_order.csv", second.to_string());
    results.set("second_order", std::move(json));
  }
}

}  // namespace

AnalysisEntry sensitivities_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "sensitivities";
  entry.definition.description =
      "derivatives of every mode's mu_bar and nu_bar with respect to each blade's properties "
      "(left/right eigenvector perturbation, along the frequency iteration)";
  entry.definition.parameters = mode_settings_parameters();
  entry.definition.parameters.push_back(
      {"parameters",
       ParameterType::string_array,
       "",
       ParameterValue{std::vector<std::string>{"GJ", "EIxx", "EIzz", "m"}},
       {},
       {},
       {},
       "per-blade quantities: a structural property name (its scale factor), frequency:FAMILY "
       "(frequency scale) or damping:FAMILY (damping ratio)"});
  entry.definition.parameters.push_back({"plot_modes",
                                         ParameterType::integer,
                                         "1",
                                         ParameterValue{std::int64_t{2}},
                                         0.0,
                                         1000.0,
                                         {},
                                         "plots for this many least stable modes"});
  entry.definition.parameters.push_back(
      {"matrix_step",
       ParameterType::real,
       "1",
       ParameterValue{1e-4},
       1e-8,
       1e-1,
       {},
       "relative step of the central differences of the structural assembly"});
  entry.definition.parameters.push_back(
      {"aero_frequency_step",
       ParameterType::real,
       "1",
       ParameterValue{1e-4},
       1e-8,
       1e-1,
       {},
       "relative step of the central difference of the aero matrices in frequency"});
  entry.definition.needs_operating_point = true;
  entry.definition.needs_aero = true;
  entry.run = run_sensitivities;
  return entry;
}

}  // namespace astromic::analyses
