// Flutter boundary (Kaza & Kielb Fig. 6): for each axial Mach number the
// rotor speed at which the least stable mode crosses mu_bar = 0 (or, with
// sweep = "axial_mach", for each speed the Mach number), found by a scan
// that brackets the first crossing and TOMS 748 inside the bracket.
#include <algorithm>
#include <atomic>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <iomanip>
#include <map>
#include <numbers>
#include <sstream>
#include <thread>
#include <tuple>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "model/parallel.hpp"
#include "model/strip_flow.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses {

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);

struct Evaluation {
  double mu_bar = 0.0;
  CascadeMode critical;
  std::vector<std::string> strip_theories;  ///< "theory at M x" per strip
  std::vector<std::string> strip_rules;     ///< theory and transonic rule applied, per strip
  std::vector<double> strip_span;
};

Evaluation least_stable(const model::Study& study, double rotor_speed_rad_s, double axial_mach,
                        const CascadeModesSettings& settings) {
  OperatingPoint op = study.operating_point.value_or(OperatingPoint{});
  op.rotor_speed_rad_s = rotor_speed_rad_s;
  op.axial_mach = axial_mach;
  const CascadeModesResult r = cascade_modes(study, op, settings);
  if (r.least_stable < 0)
    throw DomainError("no mode of interest found (check [flutter_boundary] families)");
  Evaluation e;
  e.critical = r.modes[r.least_stable];
  e.mu_bar = e.critical.summary.mu_bar;
  for (const auto& strip : r.strips) {
    std::ostringstream theory;
    theory << strip.theory << " at M " << std::setprecision(4) << strip.mach_used;
    e.strip_theories.push_back(theory.str());
    e.strip_rules.push_back(strip.theory + " | " + strip.rule);
  }
  for (const auto& strip : r.strips) e.strip_span.push_back(strip.span_fraction);
  return e;
}

// Where the least stable mu_bar jumps across zero, says so and names the
// strips whose aerodynamic theory or transonic rule changes there (the rule
// switches a strip from the subsonic theory at its upper limit to the
// supersonic theory at its lower limit). A jump: the change across the final
// bracket [a, b] is ten times what the slopes on either side (secants through
// the two evaluations nearest the bracket on that side) explain.
std::string describe_jump(const std::map<double, Evaluation>& seen, double a, double b) {
  const auto ia = seen.find(a), ib = seen.find(b);
  if (ia == seen.end() || ib == seen.end()) return "";
  const Evaluation& below = ia->second;
  const Evaluation& above = ib->second;
  double slope = 0.0;
  if (ia != seen.begin()) {
    const auto left = std::prev(ia);
    slope = std::max(slope, std::abs((below.mu_bar - left->second.mu_bar) / (a - left->first)));
  }
  if (const auto right = std::next(ib); right != seen.end())
    slope = std::max(slope, std::abs((right->second.mu_bar - above.mu_bar) / (right->first - b)));
  const double jump = above.mu_bar - below.mu_bar;
  if (std::abs(jump) <= 10.0 * slope * (b - a) + 1e-7) return "";
  std::ostringstream os;
  os << "mu_bar jumps from " << results::format_number(below.mu_bar) << " to "
     << results::format_number(above.mu_bar) << " across the crossing (not a smooth root)";
  std::string changed;
  for (std::size_t i = 0; i < below.strip_theories.size() && i < above.strip_theories.size(); ++i) {
    if (below.strip_rules[i] == above.strip_rules[i]) continue;
    std::ostringstream span;
    span << std::setprecision(3) << below.strip_span[i];
    changed += (changed.empty() ? "" : "; ") + std::string("span ") + span.str() + ": " +
               below.strip_theories[i] + " -> " + above.strip_theories[i];
  }
  if (!changed.empty()) os << "; aerodynamics change at " << changed;
  return os.str();
}

struct BoundaryPoint {
  double fixed = 0.0;  ///< the swept-over quantity (Mach or speed)
  bool found = false;
  std::string note;
  double rotor_speed_rad_s = 0.0;
  double axial_mach = 0.0;
  CascadeMode critical;
  int evaluations = 0;
  std::string jump;  ///< non-empty when mu_bar is discontinuous at the crossing
};

// Speeds (or axial Mach numbers) in (lo, hi) at which a strip's chordwise
// Mach number passes 1: there the aerodynamics switch between the subsonic
// and the supersonic theory and mu_bar may jump. Found by a scan and
// bisection on the strip flow alone (no aerodynamics evaluated).
std::vector<double> theory_switches(const model::Study& study, bool over_speed, double fixed,
                                    double lo, double hi) {
  if (!study.aero) return {};
  OperatingPoint op = study.operating_point.value_or(OperatingPoint{});
  auto at = [&](double x) {
    OperatingPoint o = op;
    o.rotor_speed_rad_s = over_speed ? x : fixed;
    o.axial_mach = over_speed ? fixed : x;
    return o;
  };
  const BladeMatrices blade = study.structure->assemble(at(0.5 * (lo + hi)), BladeModification{});
  std::vector<double> out;
  constexpr int kScan = 64;
  for (const StripStation& strip : blade.strips) {
    auto excess = [&](double x) { return model::strip_flow(strip, at(x)).chordwise_mach - 1.0; };
    double x0 = lo, f0 = excess(lo);
    for (int i = 1; i <= kScan; ++i) {
      const double x1 = lo + (hi - lo) * i / kScan, f1 = excess(x1);
      if ((f0 < 0.0) != (f1 < 0.0)) {
        double a = x0, b = x1, fa = f0;
        for (int it = 0; it < 60 && b - a > 1e-12 * std::abs(b); ++it) {
          const double m = 0.5 * (a + b), fm = excess(m);
          if ((fm < 0.0) == (fa < 0.0)) {
            a = m;
            fa = fm;
          } else {
            b = m;
          }
        }
        out.push_back(0.5 * (a + b));
      }
      x0 = x1;
      f0 = f1;
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

BoundaryPoint find_crossing(const model::Study& study, bool over_speed, double fixed, double lo,
                            double hi, int scan_points, double rel_tol,
                            const CascadeModesSettings& settings) {
  BoundaryPoint point;
  point.fixed = fixed;
  std::map<double, Evaluation> seen;
  auto f = [&](double x) {
    ++point.evaluations;
    Evaluation e = over_speed ? least_stable(study, x, fixed, settings)
                              : least_stable(study, fixed, x, settings);
    seen[x] = e;
    return e;
  };
  // A regular scan brackets the first crossing. Switches of theory inside
  // that bracket are then probed with a tight pair of points around each
  // (upper point first): a jump of mu_bar across zero there is found in two
  // evaluations instead of a bisection. Like any scan, this may miss an
  // unstable pocket narrower than the scan step.
  std::vector<double> xs;
  for (int i = 0; i < scan_points; ++i) xs.push_back(lo + (hi - lo) * i / (scan_points - 1));
  const std::vector<double> switches = theory_switches(study, over_speed, fixed, lo, hi);
  Evaluation previous = f(xs[0]);
  if (previous.mu_bar > 0) {
    point.note = "unstable already at the lower end of the search range";
    return point;
  }
  for (std::size_t i = 1; i < xs.size(); ++i) {
    const Evaluation current = f(xs[i]);
    if (current.mu_bar > 0) {
      double a0 = xs[i - 1], b0 = xs[i], fa = previous.mu_bar, fb = current.mu_bar;
      for (double x_switch : switches) {
        const double half_width = 0.25 * rel_tol * std::abs(x_switch);
        const double below = x_switch - half_width, above = x_switch + half_width;
        if (!(below > a0 && above < b0)) continue;
        const double f_above = f(above).mu_bar;
        if (f_above <= 0) {
          a0 = above;
          fa = f_above;
          continue;
        }
        const double f_below = f(below).mu_bar;
        if (f_below > 0) {
          b0 = below;
          fb = f_below;
        } else {
          a0 = below;
          fa = f_below;
          b0 = above;
          fb = f_above;
        }
        break;
      }
      auto tolerance = [&](double a, double b) { return std::abs(b - a) <= rel_tol * std::abs(b); };
      double a = a0, b = b0;
      if (!tolerance(a0, b0)) {
        std::uintmax_t max_iter = 60;
        // |mu_bar| below 1e-7 is beneath what the aerodynamic tolerance
        // resolves: treat it as the root (TOMS 748 stops on an exact zero
        // instead of polishing mu_bar to rounding level).
        std::tie(a, b) = boost::math::tools::toms748_solve(
            [&](double x) {
              const double mu = f(x).mu_bar;
              return std::abs(mu) < 1e-7 ? 0.0 : mu;
            },
            a0, b0, fa, fb, tolerance, max_iter);
        if (max_iter >= 60) {
          throw ConvergenceError("flutter boundary: root finder did not converge at " +
                                 std::to_string(fixed));
        }
      }
      point.jump = describe_jump(seen, a, b);
      // A jump has no root to check: report the first unstable point; a
      // smooth crossing is reported at the end of the final bracket (within
      // the tolerance of the root) with the smaller |mu_bar|.
      auto at_point = [&](double x) {  // TOMS 748 returns evaluated ends
        const auto known = seen.find(x);
        return known != seen.end() ? known->second : f(x);
      };
      const Evaluation end_a = at_point(a), end_b = at_point(b);
      const bool a_closer = std::abs(end_a.mu_bar) <= std::abs(end_b.mu_bar);
      const double x = point.jump.empty() && a_closer ? a : b;
      const Evaluation& at = x == a ? end_a : end_b;
      point.found = true;
      point.critical = at.critical;
      point.rotor_speed_rad_s = over_speed ? x : fixed;
      point.axial_mach = over_speed ? fixed : x;
      return point;
    }
    previous = current;
  }
  point.note = "stable over the whole search range";
  return point;
}

std::vector<double> list_or_range(const ParameterSet& p, const std::string& list_key,
                                  const std::string& prefix) {
  if (p.has(list_key)) return p.get_real_array(list_key);
  const double start = p.get_real(prefix + "_start"), stop = p.get_real(prefix + "_stop");
  const int n = static_cast<int>(p.get_int(prefix + "_points"));
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(n == 1 ? start : start + (stop - start) * i / (n - 1));
  return out;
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
  const int scan = static_cast<int>(p.get_int("scan_points"));
  const double tol = p.get_real("tolerance");

  std::vector<BoundaryPoint> points(fixed.size());
  model::parallel_for(fixed.size(), run.study.threads, [&](std::size_t i) {
    points[i] = find_crossing(run.study, over_speed, fixed[i], lo, hi, scan, tol, settings);
    run.progress.report("flutter_boundary: point " + std::to_string(i + 1) + "/" +
                        std::to_string(fixed.size()) + " done");
  });

  const auto geometry = run.study.structure->geometry();
  results::CsvTable csv;
  csv.columns = {
      "axial_mach",           "rotor_speed_rad_s", "rotor_speed_rpm", "tip_relative_mach",
      "flutter_frequency_hz", "ibpa_deg",          "family",          "mu_bar_check",
      "evaluations",          "crossing"};
  results::Json boundary = results::Json::array();
  results::Json missing = results::Json::array();
  results::Json changes = results::Json::array();
  std::ostringstream data;
  data << "# rotor_speed_rpm axial_mach tip_relative_mach\n";
  std::string previous_mode;
  for (const auto& pt : points) {
    if (!pt.found) {
      results::Json m = results::Json::object();
      m.set(over_speed ? "axial_mach" : "rotor_speed_rad_s", pt.fixed);
      m.set("reason", pt.note);
      missing.push(std::move(m));
      continue;
    }
    OperatingPoint op;
    op.rotor_speed_rad_s = pt.rotor_speed_rad_s;
    op.axial_mach = pt.axial_mach;
    op.speed_of_sound_m_s = run.study.operating_point.value_or(OperatingPoint{}).speed_of_sound_m_s;
    const double tip_mach = model::tip_relative_mach(op, geometry.tip_radius_m);
    const auto& s = pt.critical.summary;
    csv.add_row(
        {results::format_number(pt.axial_mach), results::format_number(pt.rotor_speed_rad_s),
         results::format_number(pt.rotor_speed_rad_s * kRpmPerRadS),
         results::format_number(tip_mach), results::format_number(s.frequency_hz),
         results::format_number(s.ibpa_deg), to_string(s.family), results::format_number(s.mu_bar),
         std::to_string(pt.evaluations), pt.jump.empty() ? "smooth" : "jump"});
    results::Json j = results::Json::object();
    j.set("axial_mach", pt.axial_mach);
    j.set("rotor_speed_rad_s", pt.rotor_speed_rad_s);
    j.set("rotor_speed_rpm", pt.rotor_speed_rad_s * kRpmPerRadS);
    j.set("tip_relative_mach", tip_mach);
    j.set("flutter_frequency_hz", s.frequency_hz);
    j.set("ibpa_deg", s.ibpa_deg);
    j.set("family", to_string(s.family));
    j.set("blade_participation", results::Json::numbers(s.blade_participation));
    j.set("evaluations", pt.evaluations);
    j.set("crossing", pt.jump.empty() ? "smooth" : "jump");
    if (!pt.jump.empty()) {
      j.set("jump", pt.jump);
      run.progress.report("flutter_boundary: at " + results::format_number(pt.fixed) + ": " +
                          pt.jump);
    }
    boundary.push(std::move(j));
    std::ostringstream mode;
    mode << to_string(s.family) << " at IBPA " << s.ibpa_deg << " deg";
    if (!previous_mode.empty() && mode.str() != previous_mode) {
      results::Json c = results::Json::object();
      c.set(over_speed ? "axial_mach" : "rotor_speed_rad_s", pt.fixed);
      c.set("from", previous_mode);
      c.set("to", mode.str());
      changes.push(std::move(c));
    }
    previous_mode = mode.str();
    data << results::format_number(pt.rotor_speed_rad_s * kRpmPerRadS) << " "
         << results::format_number(pt.axial_mach) << " " << results::format_number(tip_mach)
         << "\n";
  }
  run.out.write_text("boundary.csv", csv.to_string());
  run.out.write_text("boundary.dat", data.str());
  run.results.set("sweep", over_speed ? "rotor_speed" : "axial_mach");
  run.results.set("boundary", std::move(boundary));
  run.results.set("no_crossing", std::move(missing));
  run.results.set("critical_mode_changes", std::move(changes));

  std::ostringstream body;
  body << "set title " << plots::quoted("Flutter boundary: " + run.study.name) << "\n"
       << "set xlabel 'rotor speed (rev/min)'\nset ylabel 'axial Mach number at flutter'\n"
       << "set grid\nset key bottom left\nset offsets graph 0.05, graph 0.05, graph 0.08, graph "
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
  body << "plot 'boundary.dat' using 1:2 with linespoints lw 2 pt 7 title 'boundary (unstable "
          "above/right)'"
       << extra << "\n";
  const auto plot = plots::render(run.out.path(""), "boundary", body.str());
  if (!plot.rendered) run.progress.report(plot.message);

  if (p.get_bool("stability_map")) {
    const auto speeds = list_or_range(p, "map_rotor_speed_rad_s", "map_rotor_speed");
    const auto machs = list_or_range(p, "map_axial_mach", "map_axial_mach");
    std::vector<double> values(speeds.size() * machs.size());
    model::parallel_for(values.size(), run.study.threads, [&](std::size_t c) {
      values[c] =
          least_stable(run.study, speeds[c / machs.size()], machs[c % machs.size()], settings)
              .mu_bar;
    });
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
        << "set title " << plots::quoted("Least stable mu (> 0 unstable): " + run.study.name)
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
      "rotor speed (or axial Mach) at which the least stable mode crosses mu = 0";
  auto& params = entry.definition.parameters;
  params = {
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
       "evenly spaced points that bracket the first crossing"},
      {"tolerance",
       ParameterType::real,
       "1",
       ParameterValue{1e-4},
       1e-10,
       0.1,
       {},
       "relative width of the final bracket"},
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
