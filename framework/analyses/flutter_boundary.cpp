// Flutter boundary (Kaza & Kielb Fig. 6). Along each sweep line (rotor speed
// at a fixed axial Mach number, or the transpose) the stability map gives
// every interval with mu_bar > 0 and its kind (analyses/stability_map.hpp);
// the boundary is then a definition: the start of the first sustained
// interval, with the first instability of any kind beside it. With method =
// "first_crossing" each line is instead searched for the first sign change a
// regular scan brackets (analyses/flutter_boundary_first_crossing.hpp), the
// search the map replaced, kept to measure the map's cost beside it.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/flutter_boundary_first_crossing.hpp"
#include "analyses/flutter_boundary_internal.hpp"
#include "analyses/stability_map.hpp"
#include "model/distributed.hpp"
#include "model/parallel.hpp"
#include "model/strip_flow.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses {

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);

std::vector<double> list_or_range(const ParameterSet& p, const std::string& list_key,
                                  const std::string& prefix) {
  if (p.has(list_key)) return p.get_real_array(list_key);
  const double start = p.get_real(prefix + "_start"), stop = p.get_real(prefix + "_stop");
  const int n = static_cast<int>(p.get_int(prefix + "_points"));
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(n == 1 ? start : start + (stop - start) * i / (n - 1));
  return out;
}

std::string csv_number(double v) { return results::format_number(v); }

std::string participation_text(const std::vector<double>& p) {
  std::string out;
  for (double v : p) out += (out.empty() ? "" : " ") + results::format_number(v);
  return out;
}

results::Json mode_json(const CascadeMode& m) {
  results::Json j = results::Json::object();
  j.set("ibpa_deg", m.summary.ibpa_deg);
  j.set("family", to_string(m.summary.family));
  j.set("frequency_hz", m.summary.frequency_hz);
  j.set("mu_bar", m.summary.mu_bar);
  j.set("damping_ratio", m.summary.damping_ratio);
  j.set("blade_participation", results::Json::numbers(m.summary.blade_participation));
  return j;
}

void run_boundary(AnalysisRun& run) {
  const ParameterSet& p = run.study.analysis_parameters;
  const CascadeModesSettings settings = read_mode_settings(p);
  const bool over_speed = p.get_string("sweep") == "rotor_speed";
  const std::vector<double> fixed = over_speed
                                        ? list_or_range(p, "axial_mach", "axial_mach")
                                        : list_or_range(p, "rotor_speed_rad_s", "rotor_speed");
  const double lo = over_speed ? p.get_real("rotor_speed_min_rad_s") : p.get_real("axial_mach_min");
  const double hi = over_speed ? p.get_real("rotor_speed_max_rad_s") : p.get_real("axial_mach_max");
  if (!(hi > lo)) throw ParameterError("flutter_boundary", "the search range must have max > min");

  LineSpec base;
  base.over_speed = over_speed;
  base.lo = lo;
  base.hi = hi;
  base.scan_points = static_cast<int>(p.get_int("scan_points"));
  base.tolerance = p.get_real("tolerance");
  base.sustained_width = p.get_real("sustained_width") * (hi - lo);
  base.mu_floor = p.get_real("mu_bar_floor");
  base.max_evaluations = static_cast<int>(p.get_int("max_evaluations"));
  base.tracked_modes = static_cast<int>(p.get_int("vg_modes"));
  base.selective_samples = p.get_bool("selective_samples");
  const std::string method = p.get_string("method");
  const bool map_method = method == "map";

  std::atomic<long> lines_done{0};
  // One line per work unit (threads, MPI ranks), in a fixed order; every
  // line goes through its byte form, so one process and many give the same
  // maps.
  const auto mapped = model::distributed_for(
      fixed.size(), run.study.threads,
      [&](std::size_t i) {
        LineSpec spec = base;
        spec.fixed = fixed[i];
        std::string bytes =
            encode_line_map(map_method ? map_line(run.study, spec, settings)
                                       : first_crossing_line(run.study, spec, settings));
        run.progress.step("flutter_boundary: lines mapped", ++lines_done,
                          static_cast<long>(fixed.size()));
        return bytes;
      },
      [&](std::size_t i) {
        return (over_speed ? "axial Mach " : "rotor speed ") + results::format_number(fixed[i]) +
               (over_speed ? "" : " rad/s");
      });
  std::vector<LineMap> lines;
  for (const std::string& bytes : mapped) lines.push_back(decode_line_map(bytes));

  const auto geometry = run.study.structure->geometry();
  const double sound = run.study.operating_point.value_or(OperatingPoint{}).speed_of_sound_m_s;
  auto tip_mach_at = [&](double speed, double mach) {
    OperatingPoint op;
    op.rotor_speed_rad_s = speed;
    op.axial_mach = mach;
    op.speed_of_sound_m_s = sound;
    return model::tip_relative_mach(op, geometry.tip_radius_m);
  };
  const std::string fixed_key = over_speed ? "axial_mach" : "rotor_speed_rad_s";
  const std::string x_key = over_speed ? "rotor_speed_rad_s" : "axial_mach";

  results::CsvTable csv;
  csv.columns = {
      "axial_mach",           "rotor_speed_rad_s", "rotor_speed_rpm", "tip_relative_mach",
      "flutter_frequency_hz", "ibpa_deg",          "family",          "mu_bar_check",
      "evaluations",          "crossing",          "first_unstable",  "first_unstable_kind",
      "first_unstable_width", "converged"};
  results::CsvTable intervals_csv;
  intervals_csv.columns = {fixed_key,      "start",
                           "end",          "width",
                           "kind",         "entered_from",
                           "start_kind",   "end_kind",
                           "sustained",    "peak_mu_bar",
                           "ibpa_deg",     "family",
                           "frequency_hz", "blade_participation",
                           "converged",    "detail"};
  results::CsvTable vg_csv;
  vg_csv.columns = {fixed_key,      x_key,      "rank",   "mu_bar",   "damping_ratio",
                    "frequency_hz", "ibpa_deg", "family", "converged"};
  results::Json boundary = results::Json::array();
  results::Json missing = results::Json::array();
  results::Json changes = results::Json::array();
  results::Json maps = results::Json::array();
  std::ostringstream data, switches, shaded;
  data << "# rotor_speed_rpm axial_mach tip_relative_mach crossing (sustained boundary)\n";
  std::vector<std::string> crossing_kinds;
  switches << "# rotor_speed_rpm axial_mach: boundary points set by a transonic-rule switch\n";
  shaded << "# x_centre y dx dy sustained: unstable intervals (rpm and axial Mach)\n";
  std::string previous_mode;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const LineMap& line = lines[li];
    plot_vg_line(run, line, li, over_speed);
    for (const auto& s : line.samples) {
      for (std::size_t k = 0; k < s.least_stable.size(); ++k) {
        const auto& m = s.least_stable[k].summary;
        vg_csv.add_row({csv_number(line.fixed), csv_number(s.x), std::to_string(k + 1),
                        csv_number(m.mu_bar), csv_number(m.damping_ratio),
                        csv_number(m.frequency_hz), csv_number(m.ibpa_deg), to_string(m.family),
                        s.unconverged ? "false" : "true"});
      }
    }
    results::Json line_json = results::Json::object();
    line_json.set(fixed_key, line.fixed);
    line_json.set("evaluations", line.evaluations);
    line_json.set("converged", !line.unconverged);
    results::Json bps = results::Json::array();
    for (const auto& b : line.breakpoints) {
      results::Json j = results::Json::object();
      j.set(x_key, b.x);
      j.set("kind", b.kind == Breakpoint::Kind::transonic ? "transonic" : "resonance");
      j.set("span_fraction", b.span_fraction);
      if (b.kind == Breakpoint::Kind::transonic) {
        j.set("chordwise_mach", b.mach_limit);
      } else {
        j.set("ibpa_deg", b.ibpa_deg);
        j.set("frequency_hz", b.frequency_hz);
      }
      bps.push(std::move(j));
    }
    line_json.set("breakpoints", std::move(bps));
    results::Json ivs = results::Json::array();
    for (const auto& iv : line.intervals) {
      if (!map_method) break;  // the first crossing knows no interval
      const auto& s = iv.critical.summary;
      intervals_csv.add_row(
          {csv_number(line.fixed), csv_number(iv.start), csv_number(iv.end), csv_number(iv.width),
           iv.kind, iv.entered_from, iv.start_kind, iv.end_kind, iv.sustained ? "true" : "false",
           csv_number(iv.peak_mu_bar), csv_number(s.ibpa_deg), to_string(s.family),
           csv_number(s.frequency_hz), participation_text(s.blade_participation),
           iv.unconverged ? "false" : "true", iv.detail});
      results::Json j = results::Json::object();
      j.set("start", iv.start);
      j.set("end", iv.end);
      j.set("width", iv.width);
      j.set("kind", iv.kind);
      j.set("entered_from", iv.entered_from);
      j.set("start_kind", iv.start_kind);
      j.set("end_kind", iv.end_kind);
      j.set("sustained", iv.sustained);
      j.set("peak_mu_bar", iv.peak_mu_bar);
      j.set("critical_mode", mode_json(iv.critical));
      j.set("converged", !iv.unconverged);
      j.set("detail", iv.detail);
      ivs.push(std::move(j));
      const double a = over_speed ? iv.start * kRpmPerRadS : lines[li].fixed * kRpmPerRadS;
      const double b = over_speed ? iv.end * kRpmPerRadS : a;
      const double ya = over_speed ? line.fixed : iv.start, yb = over_speed ? line.fixed : iv.end;
      shaded << csv_number(0.5 * (a + b)) << " " << csv_number(0.5 * (ya + yb)) << " "
             << csv_number(std::max(0.5 * (b - a), over_speed ? 6.0 : 25.0)) << " "
             << csv_number(std::max(0.5 * (yb - ya), over_speed ? 0.012 : 0.002)) << " "
             << (iv.sustained ? 1 : 0) << "\n";
    }
    line_json.set("unstable_intervals", std::move(ivs));
    maps.push(std::move(line_json));

    const UnstableInterval* first = line.first >= 0 ? &line.intervals[line.first] : nullptr;
    // The boundary rests on every sample up to it: one with an unconverged
    // mode there may hide an earlier instability.
    bool unconverged = false;
    const double boundary_x =
        line.sustained >= 0 ? line.intervals[line.sustained].end : line.samples.back().x;
    for (const auto& s : line.samples)
      if (s.x <= boundary_x) unconverged = unconverged || s.unconverged;
    if (unconverged) {
      std::cerr << "flutter_boundary: at " << fixed_key << " = " << line.fixed
                << " the map rests on samples with unconverged modes (unconverged_modes = "
                   "report): the boundary there is flagged converged = false\n";
    }
    if (line.sustained < 0) {
      results::Json m = results::Json::object();
      m.set(fixed_key, line.fixed);
      m.set("reason", first ? "unstable only in intervals narrower than the sustained width"
                      : !map_method && line.samples.front().mu_bar > 0.0
                          ? "unstable already at the lower end of the search range"
                          : "stable over the whole search range");
      if (first) {
        m.set("first_unstable", first->start);
        m.set("first_unstable_kind", first->kind);
      }
      m.set("converged", !unconverged);
      missing.push(std::move(m));
      continue;
    }
    const UnstableInterval& iv = line.intervals[line.sustained];
    const double speed = over_speed ? iv.start : line.fixed;
    const double mach = over_speed ? line.fixed : iv.start;
    const double tip_mach = tip_mach_at(speed, mach);
    const auto& s = iv.start_mode.summary;
    csv.add_row({csv_number(mach), csv_number(speed), csv_number(speed * kRpmPerRadS),
                 csv_number(tip_mach), csv_number(s.frequency_hz), csv_number(s.ibpa_deg),
                 to_string(s.family), csv_number(iv.start_mu_bar), std::to_string(line.evaluations),
                 iv.kind, csv_number(first->start), first->kind,
                 map_method ? csv_number(first->width) : "", unconverged ? "false" : "true"});
    results::Json j = results::Json::object();
    j.set("axial_mach", mach);
    j.set("rotor_speed_rad_s", speed);
    j.set("rotor_speed_rpm", speed * kRpmPerRadS);
    j.set("tip_relative_mach", tip_mach);
    j.set("flutter_frequency_hz", s.frequency_hz);
    j.set("ibpa_deg", s.ibpa_deg);
    j.set("family", to_string(s.family));
    j.set("blade_participation", results::Json::numbers(s.blade_participation));
    j.set("mu_bar_check", iv.start_mu_bar);
    j.set("evaluations", line.evaluations);
    j.set("crossing", iv.kind);
    j.set("entered_from", iv.entered_from);
    j.set("detail", iv.detail);
    j.set("first_unstable", first->start);
    j.set("first_unstable_kind", first->kind);
    if (map_method) j.set("first_unstable_width", first->width);
    j.set("first_unstable_detail", first->detail);
    j.set("converged", !unconverged);
    boundary.push(std::move(j));
    if (iv.kind == "switch") {
      run.progress.report("flutter_boundary: at " + results::format_number(line.fixed) + ": " +
                          iv.detail);
      switches << csv_number(speed * kRpmPerRadS) << " " << csv_number(mach) << "\n";
    }
    std::ostringstream mode;
    mode << to_string(s.family) << " at IBPA " << s.ibpa_deg << " deg";
    if (!previous_mode.empty() && mode.str() != previous_mode) {
      results::Json c = results::Json::object();
      c.set(fixed_key, line.fixed);
      c.set("from", previous_mode);
      c.set("to", mode.str());
      changes.push(std::move(c));
    }
    previous_mode = mode.str();
    data << csv_number(speed * kRpmPerRadS) << " " << csv_number(mach) << " "
         << csv_number(tip_mach) << " " << iv.kind << "\n";
    crossing_kinds.push_back(iv.kind);
  }
  run.out.write_text("boundary.csv", csv.to_string());
  if (map_method) run.out.write_text("unstable_intervals.csv", intervals_csv.to_string());
  run.out.write_text("vg.csv", vg_csv.to_string());
  run.out.write_text("boundary.dat", data.str());
  run.out.write_text("switch_points.dat", switches.str());
  if (map_method) run.out.write_text("unstable_intervals.dat", shaded.str());
  run.results.set("method", method);
  run.results.set("sweep", over_speed ? "rotor_speed" : "axial_mach");
  run.results.set("sustained_width", base.sustained_width);
  run.results.set("boundary", std::move(boundary));
  run.results.set("no_crossing", std::move(missing));
  run.results.set("critical_mode_changes", std::move(changes));
  run.results.set("stability_lines", std::move(maps));

  std::ostringstream body;
  body << "set title " << plots::study_title("Flutter boundary", run.study) << "\n"
       << "set xlabel 'rotor speed (rev/min)'\nset ylabel 'axial Mach number at flutter'\n"
       << "set grid\nset key below\nset offsets graph 0.05, graph 0.05, graph 0.08, graph "
          "0.08\n";
  std::string extra;
  if (p.has("design_point")) {
    const auto dp = p.get_real_array("design_point");
    if (dp.size() == 2) {
      run.out.write_text("design_point.dat", results::format_number(dp[0]) + " " +
                                                 results::format_number(dp[1]) + "\n");
      extra =
          ", 'design_point.dat' using 1:2 with points pt 9 ps 2.5 lc rgb '#d62728' title 'design "
          "point'";
    }
  }
  body << "plot "
       << (map_method ? "'unstable_intervals.dat' using 1:2:3:4:($5 > 0 ? 0xf4a582 : 0xfddbc7) "
                        "with boxxyerror fs solid 0.6 noborder lc rgb variable title 'unstable "
                        "(mu > 0; pale: narrower than the sustained width)', "
                      : "")
       << "'boundary.dat' using 1:2 with linespoints lw 2 pt 7 lc rgb '#1f77b4' title "
       << (map_method ? "'sustained boundary'" : "'first crossing of the scan'");
  if (const std::string marks = plots::kind_marks("boundary.dat", crossing_kinds, 1, 2, 4);
      !marks.empty())
    body << ", " << marks;
  body << extra << "\n";
  const auto plot = plots::render(run.out.path(""), "boundary", body.str());
  if (!plot.rendered) run.progress.report(plot.message);

  if (p.get_bool("stability_map")) {
    const auto speeds = list_or_range(p, "map_rotor_speed_rad_s", "map_rotor_speed");
    const auto machs = list_or_range(p, "map_axial_mach", "map_axial_mach");
    auto point_of = [&](std::size_t c) {
      OperatingPoint op = run.study.operating_point.value_or(OperatingPoint{});
      op.rotor_speed_rad_s = speeds[c / machs.size()];
      op.axial_mach = machs[c % machs.size()];
      return op;
    };
    std::atomic<long> cells_done{0};
    const auto solved = model::distributed_for(
        speeds.size() * machs.size(), run.study.threads,
        [&](std::size_t c) {
          const CascadeModesResult r = cascade_modes(run.study, point_of(c), settings);
          if (r.least_stable < 0)
            throw DomainError("no converged mode of interest on the map grid");
          run.progress.step("flutter_boundary: stability map", ++cells_done,
                            static_cast<long>(speeds.size() * machs.size()));
          model::ByteWriter w;
          w.real(r.modes[r.least_stable].summary.mu_bar);
          return w.take();
        },
        [&](std::size_t c) {
          const OperatingPoint op = point_of(c);
          return "map point " + results::format_number(op.rotor_speed_rad_s) +
                 " rad/s, axial Mach " + results::format_number(op.axial_mach);
        });
    std::vector<double> values;
    for (const std::string& bytes : solved) values.push_back(model::ByteReader(bytes).real());
    std::ostringstream grid;
    results::CsvTable map_csv;
    map_csv.columns = {"rotor_speed_rad_s", "rotor_speed_rpm", "axial_mach", "mu_bar"};
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      for (std::size_t j = 0; j < machs.size(); ++j) {
        const double v = values[i * machs.size() + j];
        grid << results::format_number(speeds[i] * kRpmPerRadS) << " "
             << results::format_number(machs[j]) << " " << results::format_number(v) << "\n";
        map_csv.add_row({results::format_number(speeds[i]),
                         results::format_number(speeds[i] * kRpmPerRadS),
                         results::format_number(machs[j]), results::format_number(v)});
      }
      grid << "\n";
    }
    run.out.write_text("stability_map.dat", grid.str());
    run.out.write_text("stability_map.csv", map_csv.to_string());
    std::ostringstream map_body;
    map_body
        << "set title " << plots::study_title("Least stable {/Symbol m} (> 0 unstable)", run.study)
        << "\n"
        << "set xlabel 'rotor speed (rev/min)'\nset ylabel 'axial Mach number'\n"
        << "set view map\nset pm3d at b interpolate 4,4\nset palette defined (-1 '#2166ac', 0 "
           "'#f7f7f7', 1 '#b2182b')\n"
        << "set cblabel '{/Symbol m}'\nset key top right\n"
        << "splot 'stability_map.dat' using 1:2:3 with pm3d notitle, 'boundary.dat' using 1:2:(0) "
           "with linespoints lw 3 pt 7 lc rgb 'black' title 'boundary'\n";
    const auto map_plot = plots::render(run.out.path(""), "stability_map", map_body.str());
    if (!map_plot.rendered) run.progress.report(map_plot.message);
  }
}

}  // namespace

AnalysisEntry flutter_boundary_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "flutter_boundary";
  entry.definition.description =
      "stability map along each sweep line (every unstable interval, classified) and the "
      "sustained flutter boundary";
  auto& params = entry.definition.parameters;
  params = {
      {"method",
       ParameterType::string,
       "",
       ParameterValue{std::string("map")},
       {},
       {},
       {"map", "first_crossing"},
       "map: every unstable interval, the boundary by definition; first_crossing: the first sign "
       "change a regular scan of scan_points brackets, refined (depends on the scan; for cost "
       "comparisons)"},
      {"sweep",
       ParameterType::string,
       "",
       ParameterValue{std::string("rotor_speed")},
       {},
       {},
       {"rotor_speed", "axial_mach"},
       "rotor_speed: for each axial Mach find the speed; axial_mach: the transpose"},
      {"axial_mach",
       ParameterType::real_array,
       "1",
       {},
       0.0,
       0.99,
       {},
       "axial Mach numbers (sweep = rotor_speed)"},
      {"axial_mach_start",
       ParameterType::real,
       "1",
       ParameterValue{0.3},
       0.0,
       0.99,
       {},
       "range start when axial_mach is not given"},
      {"axial_mach_stop",
       ParameterType::real,
       "1",
       ParameterValue{0.7},
       0.0,
       0.99,
       {},
       "range stop"},
      {"axial_mach_points",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{10}},
       1.0,
       1000.0,
       {},
       "range points"},
      {"rotor_speed_min_rad_s",
       ParameterType::real,
       "rad/s",
       ParameterValue{100.0},
       0.0,
       1e5,
       {},
       "search range (sweep = rotor_speed)"},
      {"rotor_speed_max_rad_s",
       ParameterType::real,
       "rad/s",
       ParameterValue{600.0},
       0.0,
       1e5,
       {},
       "search range (sweep = rotor_speed)"},
      {"rotor_speed_rad_s",
       ParameterType::real_array,
       "rad/s",
       {},
       0.0,
       1e5,
       {},
       "rotor speeds (sweep = axial_mach)"},
      {"rotor_speed_start",
       ParameterType::real,
       "rad/s",
       ParameterValue{300.0},
       0.0,
       1e5,
       {},
       "range start when rotor_speed_rad_s is not given"},
      {"rotor_speed_stop",
       ParameterType::real,
       "rad/s",
       ParameterValue{500.0},
       0.0,
       1e5,
       {},
       "range stop"},
      {"rotor_speed_points",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{5}},
       1.0,
       1000.0,
       {},
       "range points"},
      {"axial_mach_min",
       ParameterType::real,
       "1",
       ParameterValue{0.2},
       0.0,
       0.99,
       {},
       "search range (sweep = axial_mach)"},
      {"axial_mach_max",
       ParameterType::real,
       "1",
       ParameterValue{0.8},
       0.0,
       0.99,
       {},
       "search range (sweep = axial_mach)"},
      {"scan_points",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{6}},
       2.0,
       1000.0,
       {},
       "evenly spaced initial samples of each line (the map refines from them and the breakpoints; "
       "its result does not depend on this count beyond the tolerance)"},
      {"tolerance",
       ParameterType::real,
       "1",
       ParameterValue{1e-4},
       1e-10,
       0.1,
       {},
       "relative width below which a bracket of the map (a root, or a pair of samples whose sign "
       "is not certain) is final"},
      {"sustained_width",
       ParameterType::real,
       "1",
       ParameterValue{0.04},
       0.0,
       1.0,
       {},
       "fraction of the search range: an unstable interval at least this wide, or one that "
       "lasts to the end of the range, is sustained (the boundary is the first such one)"},
      {"mu_bar_floor",
       ParameterType::real,
       "1",
       ParameterValue{2e-5},
       0.0,
       1e-2,
       {},
       "error of a sample's mu_bar (iteration tolerance and aero error): a sign closer to zero "
       "than this is not certain between samples"},
      {"max_evaluations",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{400}},
       4.0,
       1e6,
       {},
       "eigen-analyses per line before the map reports non-convergence"},
      {"vg_modes",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{3}},
       1.0,
       100.0,
       {},
       "least stable modes per sample written to vg.csv and the V-g / V-f plots"},
      {"selective_samples",
       ParameterType::boolean,
       "",
       ParameterValue{true},
       {},
       {},
       {},
       "a map sample between two solved ones solves only the phases that can hold the least "
       "stable mode there (tuned: single phases, alternate: pairs r, r + N/2; general mistuning: "
       "all); false: every sample solves every phase (docs/theory/flutter-boundary.md)"},
      {"design_point",
       ParameterType::real_array,
       "",
       {},
       0.0,
       1e6,
       {},
       "[rotor_speed_rpm, axial_mach] marked on the plot"},
      {"stability_map",
       ParameterType::boolean,
       "",
       ParameterValue{false},
       {},
       {},
       {},
       "also compute mu of the least stable mode on a grid"},
      {"map_rotor_speed_start",
       ParameterType::real,
       "rad/s",
       ParameterValue{200.0},
       0.0,
       1e5,
       {},
       "map grid"},
      {"map_rotor_speed_stop",
       ParameterType::real,
       "rad/s",
       ParameterValue{600.0},
       0.0,
       1e5,
       {},
       "map grid"},
      {"map_rotor_speed_points",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{9}},
       2.0,
       500.0,
       {},
       "map grid"},
      {"map_axial_mach_start",
       ParameterType::real,
       "1",
       ParameterValue{0.3},
       0.0,
       0.99,
       {},
       "map grid"},
      {"map_axial_mach_stop",
       ParameterType::real,
       "1",
       ParameterValue{0.7},
       0.0,
       0.99,
       {},
       "map grid"},
      {"map_axial_mach_points",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{9}},
       2.0,
       500.0,
       {},
       "map grid"},
  };
  for (auto& spec : mode_settings_parameters()) params.push_back(spec);
  entry.definition.needs_aero = true;
  entry.definition.check = check_flutter_boundary;  // flutter_boundary_checks.cpp
  entry.run = run_boundary;
  return entry;
}

}  // namespace astromic::analyses
