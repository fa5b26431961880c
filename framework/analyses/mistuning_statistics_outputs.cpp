// What the statistics write besides their tables: one sample's record as
// bytes (a work unit's result), the plain rerun of one unit, and the plots
// of P(flutter) and of the mu_bar distribution against spread.
#include <algorithm>
#include <sstream>

#include "analyses/mistuning_statistics_run.hpp"
#include "analyses/mistuning_statistics_solver.hpp"
#include "model/distributed.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses::statistics_run {

using statistics::percentile;
using statistics::wilson;

std::string encode_record(const SampleRecord& r) {
  model::ByteWriter w;
  w.reals(r.factors).integer(r.found).integer(r.converged);
  w.real(r.mu_bar)
      .real(r.damping_ratio)
      .real(r.frequency_hz)
      .real(r.ibpa_deg)
      .real(r.participation);
  w.text(r.family).integer(r.modes_iterated).integer(r.exact_aero).text(r.failure);
  w.real(r.prediction_error);
  return w.take();
}

SampleRecord decode_record(const std::string& bytes) {
  model::ByteReader in(bytes);
  SampleRecord r;
  r.factors = in.reals();
  r.found = in.integer() != 0;
  r.converged = in.integer() != 0;
  r.mu_bar = in.real();
  r.damping_ratio = in.real();
  r.frequency_hz = in.real();
  r.ibpa_deg = in.real();
  r.participation = in.real();
  r.family = in.text();
  r.modes_iterated = in.integer();
  r.exact_aero = in.integer();
  r.failure = in.text();
  r.prediction_error = in.real();
  return r;
}

void run_rerun(AnalysisRun& run, const Settings& s, const std::vector<PointSetup>& setups) {
  const std::size_t u = static_cast<std::size_t>(s.rerun);
  if (u >= unit_count(s))
    throw ParameterError("sample", "sample " + std::to_string(u) + " is beyond the last unit " +
                                       std::to_string(unit_count(s) - 1));
  const int blades = run.study.structure->geometry().blade_count;
  const Unit unit = unit_of(u, s);
  const OperatingPoint& op = s.points[unit.point];
  const std::vector<double> f = factors_of(unit, s, blades);
  auto r = exact_solve(run.study, op, setups[unit.point].omega0,
                       assemble(run.study, op, modifications_of(unit, f, s, blades)),
                       symmetry_of(unit, s), s.modes);
  run.out.write_text("eigenvalues.csv", eigenvalues_csv(r).to_string());
  results::Json& j = run.results;
  results::Json which = results::Json::object();
  which.set("unit", static_cast<std::int64_t>(u));
  which.set("operating_point", static_cast<std::int64_t>(unit.point));
  which.set("pattern", s.patterns[unit.pattern]);
  which.set("spread", s.spreads[unit.spread]);
  which.set("spread_index", static_cast<std::int64_t>(unit.spread));
  which.set("sample", static_cast<std::int64_t>(unit.sample));
  which.set("seed", static_cast<std::int64_t>(s.seed));
  which.set("factors", results::Json::numbers(f));
  j.set("rerun", std::move(which));
  j.set("reference_frequency_rad_s", r.omega0_rad_s);
  j.set("eigenvalues", eigenvalues_json(r));
  if (r.least_stable >= 0) {
    const auto& m = r.modes[static_cast<std::size_t>(r.least_stable)];
    results::Json worst = results::Json::object();
    worst.set("mu_bar", m.summary.mu_bar);
    worst.set("frequency_hz", m.summary.frequency_hz);
    worst.set("ibpa_deg", m.summary.ibpa_deg);
    worst.set("family", to_string(m.summary.family));
    worst.set("participation_ratio",
              statistics::participation_ratio(m.summary.blade_participation));
    j.set("least_stable", std::move(worst));
    j.set("stable", m.summary.mu_bar <= 0.0);
  }
}

void write_plots(AnalysisRun& run, const Settings& s, const std::vector<SampleRecord>& records) {
  // P(flutter) against spread, the Wilson interval as a band.
  std::ostringstream data;
  const std::size_t curves = s.points.size() * s.patterns.size();
  for (std::size_t c = 0; c < curves; ++c) {
    data << "# curve " << c << ": spread_percent p_flutter wilson_low wilson_high\n";
    for (std::size_t k = 0; k < s.spreads.size(); ++k) {
      std::size_t flutter = 0, n = 0;
      for (std::size_t i = 0; i < s.samples; ++i) {
        const auto& r = records[(c * s.spreads.size() + k) * s.samples + i];
        if (!r.found || !r.converged) continue;
        ++n;
        if (r.mu_bar > 0.0) ++flutter;
      }
      const auto [lo, hi] = wilson(flutter, n);
      data << n2s(100.0 * s.spreads[k]) << " "
           << n2s(n ? static_cast<double>(flutter) / static_cast<double>(n) : 0.0) << " " << n2s(lo)
           << " " << n2s(hi) << "\n";
    }
    data << "\n\n";
  }
  run.out.write_text("p_flutter.dat", data.str());
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd"};
  auto label = [&](std::size_t c) {
    std::string l = s.patterns[c % s.patterns.size()] + " + random";
    if (s.points.size() > 1) {
      std::ostringstream o;
      o.precision(4);
      o << l << ", " << s.points[c / s.patterns.size()].rotor_speed_rad_s << " rad/s";
      l = o.str();
    }
    return l;
  };
  std::ostringstream body;
  body << "set title "
       << plots::study_title(
              "Probability of flutter (" + std::to_string(s.samples) + " samples per point)",
              run.study)
       << "\nset xlabel 'random spread (" << statistics::to_string(s.law.distribution)
       << "), % of nominal'\nset ylabel 'P(flutter) (band: 95 % Wilson interval)'\n"
       << "set yrange [-0.02:1.02]\nset grid\nset key outside right top\n"
       << "set style fill transparent solid 0.2 noborder\nplot ";
  for (std::size_t c = 0; c < curves; ++c) {
    const char* colour = colours[c % 5];
    body << (c ? ", \\\n  " : "") << "'p_flutter.dat' index " << c
         << " using 1:3:4 with filledcurves lc rgb '" << colour << "' notitle, \\\n  "
         << "'p_flutter.dat' index " << c << " using 1:2 with linespoints lw 2 pt 7 lc rgb '"
         << colour << "' title " << plots::quoted(label(c));
  }
  body << "\n";
  if (const auto plot = plots::render(run.out.path(""), "p_flutter", body.str()); !plot.rendered)
    run.progress.report(plot.message);

  // Distribution of mu_bar: every sample, and the 5/50/95 percentiles.
  std::ostringstream points, bars;
  const double width = s.spreads.size() > 1 ? 100.0 * (s.spreads.back() - s.spreads.front()) /
                                                  static_cast<double>(s.spreads.size() - 1)
                                            : 1.0;
  for (std::size_t c = 0; c < curves; ++c) {
    const double offset =
        (static_cast<double>(c) - 0.5 * static_cast<double>(curves - 1)) * 0.18 * width;
    points << "# curve " << c << ": spread_percent(offset) mu_bar\n";
    bars << "# curve " << c << ": spread_percent(offset) p05 p50 p95\n";
    for (std::size_t k = 0; k < s.spreads.size(); ++k) {
      std::vector<double> mu;
      for (std::size_t i = 0; i < s.samples; ++i) {
        const auto& r = records[(c * s.spreads.size() + k) * s.samples + i];
        if (!r.found || !r.converged) continue;
        mu.push_back(r.mu_bar);
        points << n2s(100.0 * s.spreads[k] + offset) << " " << n2s(r.mu_bar) << "\n";
      }
      std::sort(mu.begin(), mu.end());
      if (!mu.empty())
        bars << n2s(100.0 * s.spreads[k] + offset) << " " << n2s(percentile(mu, 0.05)) << " "
             << n2s(percentile(mu, 0.5)) << " " << n2s(percentile(mu, 0.95)) << "\n";
    }
    points << "\n\n";
    bars << "\n\n";
  }
  run.out.write_text("mu_samples.dat", points.str());
  run.out.write_text("mu_percentiles.dat", bars.str());
  std::ostringstream dist;
  dist << "set title " << plots::study_title("Least stable mu_bar per sample", run.study)
       << "\nset xlabel 'random spread, % of nominal'\n"
       << "set ylabel 'least stable {/Symbol m} (> 0: flutter); bars: 5/50/95 %'\n"
       << "set grid\nset key outside right top\nset xzeroaxis lw 2 lc rgb '#444444'\nplot ";
  for (std::size_t c = 0; c < curves; ++c) {
    const char* colour = colours[c % 5];
    dist << (c ? ", \\\n  " : "") << "'mu_samples.dat' index " << c
         << " using 1:2 with points pt 7 ps 0.4 lc rgb '" << colour << "' title "
         << plots::quoted(label(c)) << ", \\\n  'mu_percentiles.dat' index " << c
         << " using 1:3:2:4 with yerrorbars lw 2 pt 5 ps 1.2 lc rgb '" << colour << "' notitle";
  }
  dist << "\n";
  if (const auto plot = plots::render(run.out.path(""), "mu_distribution", dist.str());
      !plot.rendered)
    run.progress.report(plot.message);
}

}  // namespace astromic::analyses::statistics_run
