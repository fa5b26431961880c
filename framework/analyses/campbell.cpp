// Campbell diagram: in-vacuo natural frequencies of one blade against rotor
// speed, each mode followed across speeds by eigenvector correlation and
// labelled by its dominant kinetic-energy family at the first speed.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/modal.hpp"
#include "analyses/mode_shapes.hpp"
#include "eigen/mode_tracking.hpp"
#include "model/distributed.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses {

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);

void run_campbell(AnalysisRun& run) {
  const ParameterSet& p = run.study.analysis_parameters;
  double start = p.get_real("rotor_speed_start_rad_s");
  double stop = p.get_real("rotor_speed_stop_rad_s");
  if (p.has("rotor_speed_stop_rpm")) stop = p.get_real("rotor_speed_stop_rpm") / kRpmPerRadS;
  if (p.has("rotor_speed_start_rpm")) start = p.get_real("rotor_speed_start_rpm") / kRpmPerRadS;
  if (!(stop > start)) {
    throw ParameterError("campbell.rotor_speed_stop_rad_s",
                         "campbell: the stop speed must exceed the start speed");
  }
  const int points = static_cast<int>(p.get_int("points"));
  const int wanted = static_cast<int>(p.get_int("modes"));
  const std::vector<std::string> families = p.get_string_array("families");
  const std::vector<double> engine_orders = p.get_real_array("engine_orders");

  OperatingPoint op = run.study.operating_point.value_or(OperatingPoint{});
  std::vector<double> speeds(points);
  for (int i = 0; i < points; ++i) speeds[i] = start + (stop - start) * i / (points - 1);

  // frequency[mode_id][speed], mode ids in frequency order at the first speed.
  std::vector<std::vector<double>> frequency;
  std::vector<std::string> labels;
  Eigen::MatrixXcd previous;
  int modes = 0;
  // The in-vacuo modes at each speed are independent work units (threads,
  // MPI ranks); the tracking across speeds runs in speed order after.
  auto solve_speed = [&](std::size_t i) {
    OperatingPoint at = op;
    at.rotor_speed_rad_s = speeds[i];
    const InVacuoModes m =
        in_vacuo_modes(model::assemble_blade(run.study, at, BladeModification{}));
    model::ByteWriter w;
    const Eigen::Index n = m.omega_rad_s.size();
    w.integer(n);
    for (Eigen::Index j = 0; j < n; ++j) w.real(m.omega_rad_s[j]);
    w.integer(m.shapes.rows());
    for (Eigen::Index j = 0; j < m.shapes.size(); ++j) w.real(m.shapes.data()[j]);
    for (const auto& f : m.family_fraction) w.real(f[0]).real(f[1]).real(f[2]);
    return w.take();
  };
  const auto solved = model::distributed_for(
      static_cast<std::size_t>(points), run.study.threads, solve_speed,
      [&](std::size_t i) { return "rotor speed " + results::format_number(speeds[i]) + " rad/s"; });
  for (int i = 0; i < points; ++i) {
    InVacuoModes m;
    {
      model::ByteReader in(solved[static_cast<std::size_t>(i)]);
      const Eigen::Index n = in.integer();
      m.omega_rad_s.resize(n);
      for (Eigen::Index j = 0; j < n; ++j) m.omega_rad_s[j] = in.real();
      const Eigen::Index rows = in.integer();
      m.shapes.resize(rows, n);
      for (Eigen::Index j = 0; j < m.shapes.size(); ++j) m.shapes.data()[j] = in.real();
      m.family_fraction.resize(static_cast<std::size_t>(n));
      for (auto& f : m.family_fraction) f = {in.real(), in.real(), in.real()};
    }
    const Eigen::MatrixXcd shapes = m.shapes.cast<std::complex<double>>();
    if (i == 0) {
      // The lowest `modes` of the requested families: a family not asked
      // for (a high 1E) neither appears nor sets the plot's frequency range.
      const std::vector<std::string> all_labels = family_labels(m);
      std::vector<Eigen::Index> kept;
      for (Eigen::Index j = 0; j < m.omega_rad_s.size() && static_cast<int>(kept.size()) < wanted;
           ++j) {
        const std::string family = to_string(dominant_family(m.family_fraction[j]));
        if (std::find(families.begin(), families.end(), family) != families.end())
          kept.push_back(j);
      }
      if (kept.empty()) {
        throw ParameterError("campbell.families",
                             "campbell: no in-vacuo mode of the requested families");
      }
      modes = static_cast<int>(kept.size());
      frequency.assign(modes, std::vector<double>(points));
      previous.resize(shapes.rows(), modes);
      for (int k = 0; k < modes; ++k) {
        labels.push_back(all_labels[kept[k]]);
        frequency[k][0] = m.omega_rad_s[kept[k]];
        previous.col(k) = shapes.col(kept[k]);
      }
      continue;
    }
    // Follow each tracked mode into this speed's modes (all of them, so a
    // tracked mode can cross an untracked one).
    const eigen::ModeMatch match = eigen::track_modes(previous, shapes);
    Eigen::MatrixXcd next = previous;
    for (Eigen::Index j = 0; j < shapes.cols(); ++j) {
      const int id = match.previous_index[j];
      if (id < 0 || id >= modes) continue;
      frequency[id][i] = m.omega_rad_s[j];
      next.col(id) = shapes.col(j);
    }
    previous = next;
    run.progress.step("campbell", i + 1, points);
  }

  results::CsvTable csv;
  csv.columns = {"rotor_speed_rad_s", "rotor_speed_rpm", "mode_id", "label",
                 "frequency_hz",      "frequency_rad_s"};
  std::ostringstream data;
  data << "# rotor_speed_rpm then frequency_hz of each mode\n";
  for (int i = 0; i < points; ++i) {
    data << results::format_number(speeds[i] * kRpmPerRadS);
    for (int j = 0; j < modes; ++j) {
      csv.add_row({results::format_number(speeds[i]),
                   results::format_number(speeds[i] * kRpmPerRadS), std::to_string(j + 1),
                   labels[j], results::format_number(frequency[j][i] / (2 * std::numbers::pi)),
                   results::format_number(frequency[j][i])});
      data << " " << results::format_number(frequency[j][i] / (2 * std::numbers::pi));
    }
    data << "\n";
  }
  run.out.write_text("campbell.csv", csv.to_string());
  run.out.write_text("campbell.dat", data.str());

  results::Json campbell = results::Json::object();
  campbell.set("rotor_speed_rad_s", results::Json::numbers(speeds));
  results::Json list = results::Json::array();
  for (int j = 0; j < modes; ++j) {
    results::Json mode = results::Json::object();
    mode.set("mode_id", j + 1);
    mode.set("label", labels[j]);
    std::vector<double> hz(points);
    for (int i = 0; i < points; ++i) hz[i] = frequency[j][i] / (2 * std::numbers::pi);
    mode.set("frequency_hz", results::Json::numbers(hz));
    list.push(std::move(mode));
  }
  campbell.set("modes", std::move(list));
  campbell.set("engine_orders", results::Json::numbers(engine_orders));
  // Shapes of the tracked modes at the top speed (mode ids as above).
  campbell.set(
      "mode_shapes",
      write_spanwise_mode_shapes(
          run, previous, labels, "mode_shapes",
          "Mode shapes at " + std::to_string(std::lround(stop * kRpmPerRadS)) + " rev/min"));
  run.results.set("campbell", std::move(campbell));
  record_convergence(run, {});  // the in-vacuo eigenproblem either succeeds or throws

  double top_hz = 0;
  for (const auto& f : frequency) {
    for (double w : f) top_hz = std::max(top_hz, w / (2 * std::numbers::pi));
  }
  std::ostringstream body;
  const double rpm_min = start * kRpmPerRadS, rpm_max = stop * kRpmPerRadS;
  const double y_max = 1.1 * top_hz;
  std::vector<double> slopes;
  std::vector<std::string> eo_texts;
  for (const double eo : engine_orders) {
    slopes.push_back(eo / 60.0);
    eo_texts.push_back(plots::label_number(eo) + "E");
  }
  body << "set title " << plots::study_title("Campbell diagram", run.study) << "\n"
       << "set xlabel 'rotor speed (rev/min)'\nset ylabel 'frequency (Hz)'\n"
       << "set grid\nset key outside bottom center horizontal\n"
       << "set rmargin 7\nset tmargin 5\nset bmargin 5.5\n"  // engine-order labels outside
       << "set xrange [" << rpm_min << ":" << rpm_max << "]\n"
       << "set yrange [0:" << y_max << "]\n"
       << plots::line_label_commands(
              plots::place_line_labels(slopes, eo_texts, rpm_min, rpm_max, y_max), 1);
  body << "plot ";
  for (std::size_t e = 0; e < engine_orders.size(); ++e) {
    body << engine_orders[e] << "*x/60.0 with lines dt 2 lc rgb '#aaaaaa' notitle, ";
  }
  for (int j = 0; j < modes; ++j) {
    body << "'campbell.dat' using 1:" << j + 2 << " with linespoints lw 2 pt 7 ps 0.5 title "
         << plots::quoted(labels[j]) << (j + 1 < modes ? ", " : "");
  }
  body << "\n";
  const auto plot = plots::render(run.out.path(""), "campbell", body.str());
  if (!plot.rendered) run.progress.report(plot.message);
}

// Each end of the speed range in one unit only; start below stop.
void check_campbell(model::SectionCheck& check) {
  const auto& p = check.values();
  std::optional<double> end[2];
  const char* names[2] = {"start", "stop"};
  for (int i = 0; i < 2; ++i) {
    const std::string rad_s = std::string("rotor_speed_") + names[i] + "_rad_s";
    const std::string rpm = std::string("rotor_speed_") + names[i] + "_rpm";
    if (check.given(rad_s) && check.given(rpm)) {
      check.error(rpm, "give " + rad_s + " or " + rpm + ", not both");
      continue;
    }
    if (p.has(rpm)) {
      end[i] = p.get_real(rpm) / kRpmPerRadS;
    } else if (p.has(rad_s)) {
      end[i] = p.get_real(rad_s);
    }
  }
  if (check.has("families")) {
    const std::vector<std::string> known = {"flap", "edge", "torsion"};
    const auto& families = p.get_string_array("families");
    if (families.empty()) check.error("families", "no mode family: give flap, edge or torsion");
    for (const auto& f : families) {
      if (std::find(known.begin(), known.end(), f) != known.end()) continue;
      const std::string hint = config::did_you_mean(f, known);
      check.error("families", "family '" + f + "' is not one of flap, edge, torsion" +
                                  (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
  }
  if (end[0] && end[1] && !(*end[1] > *end[0])) {
    const std::string stop_key =
        p.has("rotor_speed_stop_rpm") ? "rotor_speed_stop_rpm" : "rotor_speed_stop_rad_s";
    check.error(stop_key, "the speed range is reversed or empty: stop " +
                              results::format_number(*end[1]) + " rad/s must exceed start " +
                              results::format_number(*end[0]) + " rad/s");
  }
}

}  // namespace

AnalysisEntry campbell_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "campbell";
  entry.definition.description =
      "in-vacuo natural frequencies against rotor speed (Campbell diagram)";
  entry.definition.parameters = {
      {"rotor_speed_start_rad_s",
       ParameterType::real,
       "rad/s",
       ParameterValue{0.0},
       0.0,
       1e5,
       {},
       "first rotor speed"},
      {"rotor_speed_stop_rad_s",
       ParameterType::real,
       "rad/s",
       ParameterValue{600.0},
       0.0,
       1e5,
       {},
       "last rotor speed"},
      {"rotor_speed_start_rpm",
       ParameterType::real,
       "rev/min",
       {},
       0.0,
       1e6,
       {},
       "first rotor speed (instead of rotor_speed_start_rad_s)"},
      {"rotor_speed_stop_rpm",
       ParameterType::real,
       "rev/min",
       {},
       0.0,
       1e6,
       {},
       "last rotor speed (instead of rotor_speed_stop_rad_s)"},
      {"points",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{61}},
       2.0,
       10000.0,
       {},
       "number of rotor speeds"},
      {"modes",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{6}},
       1.0,
       100.0,
       {},
       "number of modes reported (lowest of `families` at the first speed)"},
      {"families",
       ParameterType::string_array,
       "",
       ParameterValue{std::vector<std::string>{"flap", "edge", "torsion"}},
       {},
       {},
       {},
       "mode families reported and plotted (dominant kinetic energy at the first speed): flap, "
       "edge, torsion"},
      {"engine_orders",
       ParameterType::real_array,
       "1",
       ParameterValue{std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8}},
       0.0,
       200.0,
       {},
       "engine-order lines drawn on the diagram"},
  };
  entry.definition.check = check_campbell;
  entry.run = run_campbell;
  return entry;
}

}  // namespace astromic::analyses
