#include "plots/gnuplot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>

#include "model/study.hpp"

namespace astromic::plots {

namespace fs = std::filesystem;

std::string quoted(const std::string& text) {
  // Enhanced text: "_{...}" is a deliberate subscript, any other "_" (names
  // such as rotor_speed_rad_s) is printed as it is.
  std::string out = "'";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\'') {
      out += "''";
    } else if (c == '_' && (i + 1 >= text.size() || text[i + 1] != '{')) {
      out += "\\_";
    } else {
      out += c;
    }
  }
  return out + "'";
}

namespace {
// A file name: no enhanced-text escaping.
std::string file_name(const std::string& name) { return "'" + name + "'"; }

// Free text (a config's description): every enhanced-text special character
// printed as it is.
std::string quoted_literal(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "''";
    } else if (c == '_' || c == '^' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}') {
      out += '\\';
      out += c;
    } else {
      out += c;
    }
  }
  return out + "'";
}
}  // namespace

std::string study_caption(const model::Study& study) {
  if (const auto* d = study.doc.find("description"); d && d->is_string()) {
    const std::string text = d->as_string()->get();
    if (!text.empty()) return text;
  }
  return study.name;
}

std::string study_title(const std::string& what, const model::Study& study) {
  // A gnuplot string expression: the first line may use enhanced text
  // ({/Symbol m}, _{0}), the second is the user's text as written.
  return quoted(what) + ".\"\\n\"." + quoted_literal(study_caption(study));
}

std::string label_number(double value, int significant) {
  if (!std::isfinite(value)) return std::isnan(value) ? "NaN" : (value > 0 ? "inf" : "-inf");
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", std::max(1, significant), value);
  std::string text = buffer;
  if (text.find('e') != std::string::npos && std::abs(value) < 1e6 && std::abs(value) >= 1) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
    text = buffer;
  }
  return text;
}

std::vector<LineLabel> place_line_labels(const std::vector<double>& slopes,
                                         const std::vector<std::string>& texts, double x_min,
                                         double x_max, double y_max) {
  // Spacing a label needs, as a share of the axis: about one text line of a
  // 700-pixel figure vertically, a short label ("12E") horizontally.
  constexpr double kMinDy = 0.045, kMinDx = 0.05;
  std::vector<LineLabel> right, top;
  std::vector<std::size_t> order(slopes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return slopes[a] < slopes[b]; });
  const double width = x_max - x_min;
  if (!(width > 0) || !(y_max > 0)) return {};
  for (const std::size_t i : order) {
    if (!(slopes[i] > 0) || i >= texts.size()) continue;
    const double y_end = slopes[i] * x_max;
    if (y_end <= y_max) {
      // Too close to the one below: left out (the lowest lines keep theirs).
      if (y_end < kMinDy * y_max) continue;
      if (!right.empty() && y_end - right.back().y < kMinDy * y_max) continue;
      right.push_back({texts[i], x_max, y_end, false});
      continue;
    }
    const double x = y_max / slopes[i];
    if (x <= x_min + kMinDx * width) continue;
    // Leaving through the top, steeper lines further left: compare with the
    // last placed top label, and with the corner, where the topmost
    // right-edge label sits.
    if (!top.empty() && top.back().x - x < kMinDx * width) continue;
    if (top.empty() && !right.empty() && right.back().y > (1 - kMinDy) * y_max &&
        x_max - x < kMinDx * width)
      continue;
    top.push_back({texts[i], x, y_max, true});
  }
  right.insert(right.end(), top.begin(), top.end());
  return right;
}

std::string line_label_commands(const std::vector<LineLabel>& labels, int first_tag,
                                const std::string& colour) {
  std::ostringstream out;
  out.precision(10);
  int tag = first_tag;
  for (const auto& l : labels) {
    out << "set label " << tag++ << " " << quoted(l.text) << " at " << l.x << "," << l.y
        << (l.on_top ? " center offset 0,0.7" : " left offset 0.6,0") << " front textcolor rgb '"
        << colour << "'\n";
  }
  return out.str();
}

std::string kind_marks(const std::string& data_file, const std::vector<std::string>& kinds,
                       int x_column, int y_column, int kind_column) {
  struct Style {
    const char* kind;
    const char* point;
    const char* title;
  };
  static const Style styles[] = {
      {"switch", "pt 6 ps 2.5 lw 2 lc rgb 'black'", "set by a transonic-rule switch"},
      {"resonance", "pt 8 ps 2.2 lw 2 lc rgb '#9467bd'", "at an acoustic resonance"},
      {"jump", "pt 12 ps 2.2 lw 2 lc rgb '#d62728'", "mu jumps (no smooth root)"},
  };
  std::ostringstream out;
  std::vector<std::string> done;
  for (const auto& kind : kinds) {
    if (std::find(done.begin(), done.end(), kind) != done.end()) continue;
    done.push_back(kind);
    const Style* style = nullptr;
    for (const auto& s : styles)
      if (kind == s.kind) style = &s;
    if (!style) continue;
    out << (out.tellp() > 0 ? ", " : "") << file_name(data_file) << " using " << x_column
        << ":(strcol(" << kind_column << ") eq '" << kind << "' ? $" << y_column
        << " : NaN) with points " << style->point << " title " << quoted(style->title);
  }
  return out.str();
}

PlotResult render(const fs::path& dir, const std::string& stem, const std::string& body,
                  int width_px, int height_px) {
  const fs::path script = dir / (stem + ".gp");
  {
    std::ofstream out(script);
    out << "# Rendered by astromic; run `gnuplot " << stem << ".gp` in this folder to redo.\n"
        << "set encoding utf8\n"
        << "set terminal pngcairo size " << width_px << "," << height_px
        << " enhanced font 'DejaVu Sans,12'\n"
        << "set output " << file_name(stem + ".png") << "\n"
        << body << "\n"
        << "set terminal svg size " << width_px << "," << height_px
        << " enhanced font 'DejaVu Sans,12' background '#ffffff'\n"
        << "set output " << file_name(stem + ".svg") << "\n"
        << "reset session\n"
        << body << "\n"
        << "unset output\n";
  }
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    return {false, "gnuplot not found: " + script.string() + " written but not rendered"};
  }
  const std::string command =
      "cd '" + dir.string() + "' && gnuplot " + stem + ".gp > " + stem + ".gnuplot.log 2>&1";
  if (std::system(command.c_str()) != 0) {
    return {false, "gnuplot failed on " + script.string() + " (see " + stem + ".gnuplot.log)"};
  }
  std::error_code ec;
  if (fs::exists(dir / (stem + ".gnuplot.log")) &&
      fs::file_size(dir / (stem + ".gnuplot.log"), ec) == 0) {
    fs::remove(dir / (stem + ".gnuplot.log"), ec);
  }
  return {true, ""};
}

std::string vertical_marks(const std::vector<PointMark>& marks, int first_tag) {
  if (marks.empty()) return "";
  double lo = marks.front().x, hi = marks.front().x;
  for (const auto& m : marks) {
    lo = std::min(lo, m.x);
    hi = std::max(hi, m.x);
  }
  std::ostringstream out;
  out.precision(10);
  std::vector<PointMark> drawn;
  int tag = first_tag;
  for (const auto& m : marks) {
    bool near = false;
    for (const auto& d : drawn)
      near = near || (d.kind == m.kind && std::abs(d.x - m.x) <= 0.01 * std::max(hi - lo, 1e-12));
    if (near) continue;
    drawn.push_back(m);
    const bool resonance = m.kind == "resonance";
    out << "set arrow " << tag << " from " << m.x << ", graph 0 to " << m.x
        << ", graph 1 nohead dt 3 lw 1.2 lc rgb '" << (resonance ? "#9467bd" : "#555555")
        << "' back\n";
    ++tag;
  }
  // One legend for all lines, right of the plot below the key (no label per
  // line: the switches of several strips crowd together).
  out << "set label " << tag
      << " \"dotted lines:\\ntransonic-rule switch\\nof a strip (grey),\\nacoustic resonance"
         "\\n(purple)\" at graph 1.04, graph 0.35 left font ',9' textcolor rgb '#555555'\n";
  return out.str();
}

}  // namespace astromic::plots
