// Plots are gnuplot scripts written beside their data and rendered to PNG
// and SVG, so a user can restyle any figure by editing its .gp file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace astromic::model {
struct Study;
}

namespace astromic::plots {

struct PlotResult {
  bool rendered = false;
  std::string message;  ///< why not, when not rendered
};

/// Writes `<stem>.gp` into `dir` (body: gnuplot commands that read data
/// files in `dir`, without terminal/output lines) and renders `<stem>.png`
/// and `<stem>.svg`. A missing gnuplot is reported, not fatal.
PlotResult render(const std::filesystem::path& dir, const std::string& stem,
                  const std::string& body, int width_px = 1000, int height_px = 700);

/// Quotes a string for a gnuplot script.
std::string quoted(const std::string& text);

/// A quoted two-line plot title: `what` above the config's `description`
/// (its `name` when it has none), so every figure says which study it shows.
std::string study_title(const std::string& what, const model::Study& study);
/// The config's description, else its name.
std::string study_caption(const model::Study& study);

/// A number for a label: `significant` digits, never an exponent for
/// magnitudes below 1e6 (1391.1 -> "1391", 0.0123456 -> "0.01235").
std::string label_number(double value, int significant = 4);

/// Straight lines y = slope x through the origin (Campbell engine orders),
/// labelled where each leaves the plot box [x_min, x_max] x [0, y_max]: on
/// the right edge, or on the top edge for steep lines. A label closer to one
/// already placed than about a text height (right edge) or a label width
/// (top edge) is left out: the line stays, unlabelled.
struct LineLabel {
  std::string text;
  double x = 0, y = 0;
  bool on_top = false;  ///< leaves through the top edge
};
std::vector<LineLabel> place_line_labels(const std::vector<double>& slopes,
                                         const std::vector<std::string>& texts, double x_min,
                                         double x_max, double y_max);
/// gnuplot `set label` commands for place_line_labels' result, numbered
/// from `first_tag`: just outside the box (right of it, or above it), clear
/// of the curves; the plot needs `set rmargin 6` and room above the box.
std::string line_label_commands(const std::vector<LineLabel>& labels, int first_tag,
                                const std::string& colour = "#666666");

/// Marks of special points on a plot: gnuplot plot clauses for a data file
/// with columns x y kind (kind a word, e.g. onset/switch/resonance), one
/// clause per kind present, each with its own point type and a key entry.
/// Kinds: "switch" (transonic-rule switch), "resonance" (acoustic
/// resonance), "jump" (mu_bar jumps), anything else drawn as a plain dot.
std::string kind_marks(const std::string& data_file, const std::vector<std::string>& kinds,
                       int x_column = 1, int y_column = 2, int kind_column = 3);

/// A special abscissa on a sweep plot (V-g: where a strip's model switches,
/// or an acoustic resonance).
struct PointMark {
  double x = 0;
  std::string kind;  ///< "switch", "resonance"
};
/// Dotted vertical lines at each mark (grey: switch, purple: resonance) and
/// one explaining label right of the plot (below an outside key); arrow and
/// label tags from `first_tag`. Marks of one kind closer than 1 % of their
/// span to one already drawn share its line.
std::string vertical_marks(const std::vector<PointMark>& marks, int first_tag);

}  // namespace astromic::plots
