// The parts of the `mistuning_design` analysis (docs/theory/sensitivities.md,
// section 7) that its outputs share and the tests call directly: the
// evaluation of a pattern by full frequency-iterated runs, the flutter
// boundary of a pattern along the rotor speed at the design axial Mach
// (stability_map.hpp's map_line), its robustness under random scatter (the
// per-sample solver of mistuning_statistics_solver.hpp) and the discrete
// design with k blade types.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_statistics_aero_table.hpp"
#include "analyses/mistuning_statistics_summary.hpp"
#include "analyses/sensitivities.hpp"
#include "analyses/stability_map.hpp"

namespace astromic::analyses::design {

/// Per-blade modifications given directly, with the symmetry they have.
class DesignPattern final : public MistuningPattern {
 public:
  DesignPattern(std::vector<BladeModification> mods, MistuningSymmetry symmetry)
      : mods_(std::move(mods)), symmetry_(symmetry) {}
  std::vector<BladeModification> modifications(int) const override { return mods_; }
  MistuningSymmetry symmetry() const override { return symmetry_; }

 private:
  std::vector<BladeModification> mods_;
  MistuningSymmetry symmetry_;
};

/// The symmetry of a pattern, to 1e-9, with the pattern snapped to the exact
/// symmetric one (the optimiser's rounding would otherwise make an alternate
/// pattern general and cost the full solve).
MistuningSymmetry snap_symmetry(std::vector<double>& delta);

/// +size on even blades (s = 0, 2, ...), -size on odd ones.
std::vector<double> alternate_pattern(int blades, double size);
/// max |delta| or rms.
double size_of(const std::vector<double>& delta, bool rms);
/// 0.05 -> "5".
std::string percent_label(double fraction);
/// 4 significant digits, for summary.md (the CSV files keep every digit).
std::string short_text(double x);

struct Evaluation {
  double worst_mu = -1e300;  ///< over modes and operating points
  /// Per constraint slot (operating point, then the top modes by mu_bar).
  std::vector<double> mu;
  std::vector<std::vector<double>> gradient;  ///< d mu / d delta_b per slot
  std::vector<CascadeModesResult> runs;       ///< per operating point
};

/// Full frequency-iterated runs of a pattern delta_b (added to the
/// parameter of the config's own blades) at every operating point, with the
/// sensitivities of the `slots` least stable modes of each as gradients.
class Evaluator {
 public:
  Evaluator(model::Study& study, std::vector<OperatingPoint> ops, BladeParameter parameter,
            CascadeModesSettings settings, std::size_t slots, const Progress& progress);

  int blades() const { return blades_; }
  std::size_t constraint_count() const { return slots_ * ops_.size(); }
  int evaluations() const { return evaluations_; }
  const BladeParameter& parameter() const { return parameter_; }
  const std::vector<OperatingPoint>& operating_points() const { return ops_; }

  std::vector<BladeModification> modifications(const std::vector<double>& delta) const;
  /// `override_settings`: e.g. every mode of interest for a verification.
  Evaluation evaluate(std::vector<double> delta, bool gradients,
                      const CascadeModesSettings* override_settings = nullptr);

 private:
  const Progress& progress_;
  model::Study& study_;
  std::vector<OperatingPoint> ops_;
  BladeParameter parameter_;
  CascadeModesSettings settings_;
  std::size_t slots_;
  int blades_ = 0;
  std::vector<BladeModification> base_;
  int evaluations_ = 0;
};

/// mu_bar is O(1e-3): the optimiser sees mu / kMuScale.
inline constexpr double kMuScale = 1e-3;

/// What NLopt's constraint callbacks see: x = (variables, then t or s). The
/// variables are the blades' changes, or with `assignment` (blade -> type)
/// one value per blade type (the discrete design). The last evaluation is
/// kept: NLopt asks for constraints and gradients at the same x.
struct ConstraintContext {
  Evaluator* evaluator = nullptr;
  int variables = 0;
  std::vector<int> assignment;  ///< empty: variable b is blade b's change
  double margin = 0.0;          ///< problem B: mu_bar <= -margin
  /// The blade pattern of the variables x[0 .. variables - 1].
  std::vector<double> pattern(const double* x) const;
  const Evaluation& at(const double* x);
  const Evaluation& at(const std::vector<double>& variables) { return at(variables.data()); }
  /// d(mu_i / kMuScale) / d x_j into grad[i * n + j], j < variables (the
  /// blades of a type summed); the other entries of the row are zeroed.
  void gradient_row(const Evaluation& e, unsigned i, unsigned n, double* grad) const;

 private:
  std::vector<double> last_x_;
  Evaluation last_;
  bool have_ = false;
};

/// NLopt inequality mconstraint of problem A (continuous and discrete):
/// mu_i / kMuScale + t <= 0, t = x[n - 1]; `data` is a ConstraintContext.
void margin_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                        void* data);

/// The analysis itself (mistuning_design.cpp; its parameter table is in
/// mistuning_design_entry.cpp).
void run_mistuning_design(AnalysisRun& run);

// ---------------------------------------------------------------------------
// Flutter boundary of a pattern (mistuning_design_outputs.cpp).

struct SustainedBoundary {
  bool found = false;                          ///< a sustained unstable interval in the range
  double speed_rad_s = std::nan("");           ///< its start: the sustained boundary
  double first_unstable_rad_s = std::nan("");  ///< first unstable interval of any width
  std::string kind;                            ///< onset | switch | resonance (map_line)
  std::string reason;                          ///< when not found
  double ibpa_deg = 0.0, frequency_hz = 0.0;   ///< critical mode at the boundary
  int evaluations = 0;
  bool converged = true;  ///< no sample up to the boundary had an unconverged mode
};

/// The sustained flutter boundary in rotor speed of the cascade with the
/// given blades (spec.over_speed must be true; spec.fixed is the axial
/// Mach), by map_line. `study.mistuning` is restored on return.
SustainedBoundary sustained_boundary(model::Study& study,
                                     const std::vector<BladeModification>& mods,
                                     MistuningSymmetry symmetry, const LineSpec& spec,
                                     const CascadeModesSettings& settings);

// ---------------------------------------------------------------------------
// Robustness under random scatter (mistuning_design_outputs.cpp).

struct ScatterSettings {
  std::string property = "GJ";  ///< the structural property scattered
  double spread = 0.0;          ///< standard deviation of the normal factor
  std::size_t samples = 10;
  std::uint64_t seed = 1;
  std::uint64_t spread_index = 0;  ///< Philox counter word (statistics stream)
  /// More unconverged samples than this share of a spread fail the run.
  double max_unconverged_fraction = statistics::kDefaultMaxUnconvergedFraction;
  CascadeModesSettings modes;
  /// The operating point's aerodynamics tabulated in frequency (the
  /// statistics' table); null: exact aerodynamics, whose per-sample mode
  /// ranking is cruder (docs/validation.md).
  const statistics::AeroTable* table = nullptr;
};

struct ScatterResult : statistics::SampleSummary {
  /// Spread 0: every sample is the nominal pattern, solved once.
  bool deterministic = false;
};

/// P(flutter) of the pattern `mods` with blade b's property multiplied by
/// an independent normal factor 1 + spread z (the mistuning_statistics
/// stream: statistics::sample_factors with the same seed, spread index and
/// sample index give the same factors, so two patterns are compared on
/// the same draws), each sample solved by statistics::least_stable_mode.
ScatterResult scatter_probability(const model::Study& study, const OperatingPoint& op,
                                  double omega0_rad_s, const std::vector<BladeModification>& mods,
                                  MistuningSymmetry nominal_symmetry, const ScatterSettings& s);

// ---------------------------------------------------------------------------
// Reports of the analysis (mistuning_design_outputs.cpp).

/// A pattern the analysis reports on: the optimum of one delta_max, the
/// alternate pattern of the same size, the discrete optimum.
struct DesignedPattern {
  double delta_max = 0.0;
  std::string name;  ///< optimum | alternate | <k>_types
  std::vector<double> delta;
  double verified_mu = 0.0;  ///< worst mu_bar at the design point, full run
};

/// The sustained boundary of the tuned cascade and of every pattern along
/// the rotor speed at `spec.fixed` (the design axial Mach): boundary_shift.csv,
/// results.json "boundary_shift", boundary_shift.png; returns summary.md's
/// section.
std::string report_boundary_shift(AnalysisRun& run, Evaluator& evaluator,
                                  const std::vector<DesignedPattern>& patterns,
                                  const LineSpec& spec, const CascadeModesSettings& settings);

/// P(flutter) of every pattern under each spread (scatter_probability, the
/// same draws for every pattern): robustness.csv, results.json "robustness",
/// p_flutter_design.png; returns summary.md's section.
std::string report_robustness(AnalysisRun& run, Evaluator& evaluator,
                              const std::vector<DesignedPattern>& patterns,
                              const std::vector<double>& spreads, const ScatterSettings& base);

// ---------------------------------------------------------------------------
// Discrete design with k blade types (mistuning_design_discrete.cpp).

/// Assignments of k types to N blades (a[s] in 0..k-1, each type used),
/// periodic with a period p dividing N, p <= period_max, one per class
/// under rotation of the blade row (the cascade's symmetry: a rotated
/// pattern has the same eigenvalues; a mirrored one does not) and, with
/// `relabel`, permutation of the type labels (once the values are optimised
/// per type, relabelling gives the same design; at fixed screening values it
/// does not). Canonical form: the lexicographically smallest member of the
/// class. Sorted by period, then lexicographically.
std::vector<std::vector<int>> type_assignments(int blades, int types, int period_max, bool relabel);
/// The canonical member of an assignment's class (as type_assignments).
std::vector<int> canonical_assignment(const std::vector<int>& a, int types, bool relabel);

/// The smallest period of an assignment.
int period_of(const std::vector<int>& assignment);

/// "0101..." (types as digits).
std::string assignment_text(const std::vector<int>& assignment);

/// delta_b = values[a_b].
std::vector<double> typed_pattern(const std::vector<int>& assignment,
                                  const std::vector<double>& values);

/// Screening values of the k types: evenly spaced from +delta_max to
/// -delta_max (k = 2: +-delta_max, so the alternate assignment is the
/// alternate pattern).
std::vector<double> screening_values(int types, double delta_max);

struct TypedCandidate {
  std::vector<int> assignment;
  int period = 0;
  double screened_mu = 0.0;  ///< worst mu_bar at the screening values
  bool optimised = false;
  std::vector<double> values;  ///< optimised k values (screening values if not optimised)
  double optimiser_mu = std::nan("");
  double verified_mu = std::nan("");  ///< full run, every mode of interest
  int evaluations = 0;
  std::string status;
};

struct DiscreteSettings {
  int types = 2;
  int period_max = 8;
  int candidates = 3;  ///< best screened assignments whose values are optimised
  double delta_max = 0.05;
  int max_evaluations = 10;
  std::string algorithm = "LD_SLSQP";
};

/// Every assignment (classes under rotation) screened by a
/// full run (`screen`: only its least stable mode is needed) at the
/// screening values; the best of each of the `candidates`
/// best relabelling classes gets its k values optimised by NLopt (epigraph form of
/// max min(-mu_bar), gradient = the sum of the blades' sensitivities over
/// each type) and are verified by a full run of every mode of interest
/// (`verify`). Sorted: optimised ones by verified mu_bar first.
std::vector<TypedCandidate> discrete_design(Evaluator& evaluator, const DiscreteSettings& s,
                                            const CascadeModesSettings& screen,
                                            const CascadeModesSettings& verify,
                                            const Progress& progress);

}  // namespace astromic::analyses::design
