// Stability map along one sweep line (rotor speed at fixed axial Mach, or
// axial Mach at fixed speed): every interval where the least stable mode of
// interest has mu_bar > 0, with its kind, found by breakpoints placed in
// closed form and an adaptive refinement with an error control on mu_bar
// (docs/theory/flutter-boundary.md). One line is one independent unit of
// work: map_line depends only on its arguments.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analyses/cascade_modes.hpp"

namespace astromic::analyses {

struct LineSpec {
  bool over_speed = true;  ///< true: x is the rotor speed (rad/s); false: the axial Mach
  double fixed = 0.0;      ///< the other coordinate
  double lo = 0.0, hi = 0.0;
  int scan_points = 6;
  double tolerance = 1e-3;       ///< relative width below which a bracket is final
  double sustained_width = 0.0;  ///< absolute, in units of x
  double mu_floor = 2e-5;        ///< |mu_bar| below this is not a certain sign
  int max_evaluations = 400;
  int tracked_modes = 3;  ///< least stable modes kept per sample (V-g / V-f)
  /// Samples between two solved ones solve only the phases that can hold
  /// the least stable mode there (docs/theory/flutter-boundary.md). Off by
  /// default here (callers such as mistuning_design keep full samples);
  /// flutter_boundary's `selective_samples` key defaults to true.
  bool selective_samples = false;
};

/// Where mu_bar is not smooth along the line, known before any eigen-solve.
struct Breakpoint {
  enum class Kind { transonic, resonance };
  Kind kind = Kind::transonic;
  double x = 0.0;
  int strip = 0;
  double span_fraction = 0.0;
  double mach_limit = 0.0;  ///< transonic: the chordwise Mach crossed there
  int phase_index = -1;     ///< resonance: the phase r that meets it
  double ibpa_deg = 0.0;
  double frequency_hz = 0.0;  ///< resonance: the mode frequency used
};

struct MapSample {
  double x = 0.0;
  double mu_bar = 0.0;
  CascadeMode critical;
  std::vector<CascadeMode> least_stable;  ///< up to tracked_modes, least stable first
  std::vector<std::string> strip_models;  ///< "theory | rule" per strip
  std::vector<double> strip_span;
  bool unconverged = false;  ///< a mode did not converge and may be the least stable
  std::string unconverged_note;
  /// Phases solved here, ascending (alternate: both of each block); empty:
  /// all (a full sample).
  std::vector<int> phases;
  /// Per phase index: an upper bound of mu_bar over its modes of interest
  /// (CascadeModesResult::phase_bound); for a phase not solved here, the
  /// smooth bound the selection left it out with (without the allowance for
  /// a resonance within reach, which the next selection adds again where it
  /// applies). Empty: not known (no selection next to this sample).
  std::vector<double> phase_bound;
};

struct UnstableInterval {
  double start = 0.0, end = 0.0;  ///< first and last unstable samples' brackets (x units)
  double width = 0.0;
  double peak_mu_bar = 0.0;
  CascadeMode critical;  ///< at the peak
  double start_mu_bar = 0.0;
  CascadeMode start_mode;            ///< at the first unstable sample
  std::string kind;                  ///< onset | switch | resonance
  std::string start_kind, end_kind;  ///< of each edge (range_start / range_end at the range)
  std::string entered_from;          ///< below | above: the edge the kind belongs to
  std::string detail;                ///< strip, models, phase, resonance in words
  bool sustained = false;
  bool unconverged = false;  ///< a sample deciding it had an unconverged mode
};

/// Where a line's solves went (diagnostics: printed per line to stderr
/// when ASTROMIC_MAP_COUNTS is set; not part of the byte form).
struct MapSampleCounts {
  int scan = 0;             ///< the regular scan
  int jump_pairs = 0;       ///< the pairs straddling a strip reaching chordwise Mach 1
  int resonance_pairs = 0;  ///< the pairs straddling a kept resonance
  int root_brackets = 0, root_bracket_samples = 0;  ///< TOMS 748 on a sign change
  int jump_brackets = 0, jump_bracket_samples = 0;  ///< the same with a jump inside
  int curvature_bisections = 0;  ///< same-sign pairs bisected by the error control
  int resonance_bisections = 0;  ///< the same with an end within 4 tol of a resonance
  int reselect_solves = 0;       ///< extra solves of the selection's a-posteriori check
  int placement_solves = 0;      ///< single-mode solves placing a resonance (not samples)
};

struct LineMap {
  double fixed = 0.0;
  MapSampleCounts counts;
  std::vector<Breakpoint> breakpoints;
  std::vector<MapSample> samples;  ///< ascending x
  std::vector<UnstableInterval> intervals;
  int sustained = -1;  ///< index into intervals
  int first = -1;      ///< first interval of any kind
  int evaluations = 0;
  bool unconverged = false;  ///< some sample had an unconverged mode
};

/// The map of one line. Throws ConvergenceError when the refinement needs
/// more than spec.max_evaluations solves.
LineMap map_line(const model::Study& study, const LineSpec& spec,
                 const CascadeModesSettings& settings);

/// The sample at x with only `phases` solved (empty: all phases).
using PhaseEvaluator = std::function<MapSample(double x, const std::vector<int>& phases)>;

/// What the phase selection of a map's samples needs besides the samples.
struct PhaseSelection {
  bool enabled = false;
  /// Alternate mistuning: phases r and r + N/2 form one block, selected
  /// together. (General mistuning: no selection, enabled = false.)
  bool paired = false;
  /// Every acoustic resonance on the line, of any strip and phase (not only
  /// the breakpoints kept), and how far (units of x) its placement may be
  /// off: a phase with one within reach of [a, b] is always solved.
  std::vector<Breakpoint> resonances;
  double resonance_reach = 0.0;
  /// Every mode lives on one block (tuned; alternate with N even), so a
  /// block's mu_bar is smooth wherever no resonance of that block is near,
  /// whatever the other blocks do: an unstable pair is then certain when
  /// one block's own mode stays above zero between its samples
  /// (docs/theory/flutter-boundary.md). Independent of `enabled`.
  bool blocks_smooth = false;
  /// The resonances of `resonances` that are not breakpoints: placed only
  /// to within resonance_reach (a breakpoint's is placed at its own mode's
  /// frequency, to the tolerance).
  std::vector<Breakpoint> unplaced_resonances;
};

/// Steps after the breakpoints, for any mu_bar(x): the initial samples
/// (scan and breakpoint pairs, besides those in `samples`), the refinement
/// and the intervals. `evaluate` gives the sample at x; `blades` pairs phase
/// r with r + N/2 for mistuned modes. With `selection` enabled (and
/// spec.selective_samples), a sample between two with phase bounds solves
/// only the phases selected from them. map_line uses it with the cascade;
/// tests use it with closed-form functions.
LineMap map_samples(const LineSpec& spec, const std::vector<Breakpoint>& breakpoints, int blades,
                    const PhaseEvaluator& evaluate, std::map<double, MapSample> samples = {},
                    int evaluations = 0, const PhaseSelection& selection = {});
/// The same with every sample solved in full.
LineMap map_samples(const LineSpec& spec, const std::vector<Breakpoint>& breakpoints, int blades,
                    const std::function<MapSample(double)>& evaluate,
                    std::map<double, MapSample> samples = {}, int evaluations = 0);

/// The phases a sample at x between the solved samples a < x < b must solve
/// (ascending; empty: all) and, for every phase left out, in `bound_out`
/// (size N) its smooth bound: the line through its bounds at a and b plus
/// its curvature term, and in `allowance_out` what a resonance within reach
/// may add to it (docs/theory/flutter-boundary.md). `before_a` / `after_b`
/// (may be null) give the curvature; `breaks_between` says a jump of every
/// phase lies between two x. Exposed for tests.
std::vector<int> select_phases(double x, const MapSample& a, const MapSample& b,
                               const MapSample* before_a, const MapSample* after_b, int blades,
                               const PhaseSelection& selection,
                               const std::function<bool(double, double)>& breaks_between,
                               std::vector<double>& bound_out, std::vector<double>& allowance_out);

/// The margin every phase left out keeps, by its bound, below the least
/// stable mu_bar solved (docs/theory/flutter-boundary.md).
inline constexpr double kSelectionSafety = 5e-4;
/// What a spike lifts a phase by next to one of its resonances (1e-3 to
/// 2e-3 on the paper's rotors): added to the bound of a phase with a
/// resonance within reach.
inline constexpr double kResonanceAllowance = 3e-3;

/// A line map as bytes and back (model::ByteWriter): what a work unit of
/// the distributed boundary returns. Eigenvectors are left out (nothing
/// after the map reads them); everything else round-trips exactly.
std::string encode_line_map(const LineMap& map);
LineMap decode_line_map(const std::string& bytes);

/// The breakpoints alone (exposed for tests).
std::vector<Breakpoint> line_breakpoints(const model::Study& study, const LineSpec& spec,
                                         const CascadeModesSettings& settings);

}  // namespace astromic::analyses
