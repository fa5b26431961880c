// The V-g / V-f plot of one sweep line of the flutter boundary.
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>

#include "analyses/flutter_boundary_internal.hpp"
#include "plots/gnuplot.hpp"

namespace astromic::analyses {

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);

std::string csv_number(double v) { return results::format_number(v); }

}  // namespace

void plot_vg_line(AnalysisRun& run, const LineMap& line, std::size_t index, bool over_speed) {
  const std::string stem = "vg_line" + std::to_string(index + 1);
  // One data block per mode (phase and family), so gnuplot draws each mode's
  // own curve; points where it is not among the least stable are left out.
  std::map<std::pair<int, std::string>, std::vector<std::tuple<double, double, double, double>>>
      by_mode;
  for (const auto& s : line.samples) {
    for (const auto& m : s.least_stable) {
      by_mode[{m.summary.ibpa_index, to_string(m.summary.family)}].emplace_back(
          over_speed ? s.x * kRpmPerRadS : s.x, m.summary.mu_bar, m.summary.damping_ratio,
          m.summary.frequency_hz);
    }
  }
  std::ostringstream data, envelope;
  std::vector<std::string> titles;
  for (const auto& [key, points] : by_mode) {
    std::ostringstream title;
    title << key.second << " r=" << key.first;
    titles.push_back(title.str());
    for (const auto& [x, mu, zeta, f] : points)
      data << csv_number(x) << " " << csv_number(mu) << " " << csv_number(zeta) << " "
           << csv_number(f) << "\n";
    data << "\n\n";
  }
  for (const auto& s : line.samples)
    envelope << csv_number(over_speed ? s.x * kRpmPerRadS : s.x) << " " << csv_number(s.mu_bar)
             << " " << csv_number(s.critical.summary.frequency_hz) << "\n";
  run.out.write_text(stem + ".dat", data.str());
  run.out.write_text(stem + "_least_stable.dat", envelope.str());
  std::ostringstream body;
  std::ostringstream fixed;
  fixed << (over_speed ? "axial Mach " : "rotor speed ") << plots::label_number(line.fixed)
        << (over_speed ? "" : " rad/s");
  const std::string xlabel = over_speed ? "rotor speed (rev/min)" : "axial Mach number";
  body << "set multiplot layout 2,1 title "
       << plots::study_title("V-g / V-f at " + fixed.str() + " (shaded: {/Symbol m} > 0)",
                             run.study)
       << "\nset grid\nset key outside right top\n";
  int object = 1;
  for (const auto& iv : line.intervals) {
    const double a = over_speed ? iv.start * kRpmPerRadS : iv.start;
    const double b = over_speed ? iv.end * kRpmPerRadS : iv.end;
    // A spike narrower than a pixel stays visible: at least 0.2 % of the axis.
    const double span = line.samples.back().x - line.samples.front().x;
    const double pad = 0.002 * (over_speed ? span * kRpmPerRadS : span);
    body << "set object " << object++ << " rect from " << csv_number(a - pad) << ", graph 0 to "
         << csv_number(b + pad) << ", graph 1 back fc rgb '"
         << (iv.sustained ? "#f4a582" : "#fddbc7") << "' fs solid 0.6 noborder\n";
  }
  std::vector<plots::PointMark> marks;  // where a strip's model switches or a resonance lies
  for (const auto& b : line.breakpoints)
    marks.push_back({over_speed ? b.x * kRpmPerRadS : b.x,
                     b.kind == Breakpoint::Kind::transonic ? "switch" : "resonance"});
  body << plots::vertical_marks(marks, 100);
  body << "set xlabel " << plots::quoted(xlabel) << "\nset ylabel '{/Symbol m} (> 0: flutter)'\n"
       << "plot 'vg_line" << index + 1
       << "_least_stable.dat' using 1:2 with lines lw 3 lc rgb 'black' title 'least stable'";
  for (std::size_t m = 0; m < titles.size(); ++m)
    body << ", '" << stem << ".dat' index " << m << " using 1:2 with points pt 7 ps 0.6 title "
         << plots::quoted(titles[m]);
  body << "\nset ylabel 'frequency (Hz)'\nplot 'vg_line" << index + 1
       << "_least_stable.dat' using 1:3 with lines lw 3 lc rgb 'black' title 'least stable'";
  for (std::size_t m = 0; m < titles.size(); ++m)
    body << ", '" << stem << ".dat' index " << m << " using 1:4 with points pt 7 ps 0.6 title "
         << plots::quoted(titles[m]);
  body << "\nunset multiplot\n";
  const auto plot = plots::render(run.out.path(""), stem, body.str(), 1100, 900);
  if (!plot.rendered) run.progress.report(plot.message);
}

}  // namespace astromic::analyses
