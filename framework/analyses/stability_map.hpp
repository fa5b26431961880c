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

struct LineMap {
  double fixed = 0.0;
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

/// Steps after the breakpoints, for any mu_bar(x): the initial samples
/// (scan and breakpoint pairs, besides those in `samples`), the refinement
/// and the intervals. `evaluate` gives the sample at x; `blades` pairs phase
/// r with r + N/2 for mistuned modes. map_line uses it with the cascade;
/// tests use it with closed-form functions.
LineMap map_samples(const LineSpec& spec, const std::vector<Breakpoint>& breakpoints, int blades,
                    const std::function<MapSample(double)>& evaluate,
                    std::map<double, MapSample> samples = {}, int evaluations = 0);

/// A line map as bytes and back (model::ByteWriter): what a work unit of
/// the distributed boundary returns. Eigenvectors are left out (nothing
/// after the map reads them); everything else round-trips exactly.
std::string encode_line_map(const LineMap& map);
LineMap decode_line_map(const std::string& bytes);

/// The breakpoints alone (exposed for tests).
std::vector<Breakpoint> line_breakpoints(const model::Study& study, const LineSpec& spec,
                                         const CascadeModesSettings& settings);

}  // namespace astromic::analyses
