// Parts of the mistuning_statistics analysis shared by its source files
// (mistuning_statistics.cpp: the run, its tables and results;
// _settings.cpp: the parameter table and the settings; _units.cpp: what one
// unit is and its exact solve; _outputs.cpp: sample records, the rerun of
// one unit, the plots). Not part of any interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_statistics_aero_table.hpp"
#include "analyses/mistuning_statistics_random.hpp"
#include "analyses/mistuning_statistics_summary.hpp"

namespace astromic::analyses::statistics_run {

using statistics::FactorLaw;

/// The parameter table of [mistuning_statistics].
std::vector<ParameterSpec> statistics_parameters();

struct Settings {
  CascadeModesSettings modes;
  std::vector<std::string> properties, families, patterns;
  FactorLaw law;
  std::vector<double> spreads;
  std::size_t samples = 0;
  std::uint64_t seed = 1;
  std::string intentional_property;
  double odd_scale = 1.1, even_scale = 0.9;
  std::vector<OperatingPoint> points;
  bool aero_table = true;
  double table_lo = 0.85, table_hi = 1.15, table_tolerance = 1e-6;
  std::int64_t rerun = -1;
  std::size_t verify = 0;
  double max_unconverged_fraction = statistics::kDefaultMaxUnconvergedFraction;
};

Settings read_settings(const model::Study& study);

// Unit index u = ((point * patterns + pattern) * spreads + spread) * samples + sample.
struct Unit {
  std::size_t point = 0, pattern = 0, spread = 0, sample = 0;
};

Unit unit_of(std::size_t u, const Settings& s);
std::size_t unit_count(const Settings& s);
std::vector<double> factors_of(const Unit& unit, const Settings& s, int blades);
std::vector<BladeModification> modifications_of(const Unit& unit, const std::vector<double>& f,
                                                const Settings& s, int blades);
MistuningSymmetry symmetry_of(const Unit& unit, const Settings& s);
std::vector<BladeMatrices> assemble(const model::Study& study, const OperatingPoint& op,
                                    const std::vector<BladeModification>& mods);

/// The exact frequency-iterated solve (every mode of interest iterated with
/// the configured aerodynamics, model::iterate_frequencies): the reference
/// of the fast path, and the plain stability rerun of one sample.
CascadeModesResult exact_solve(const model::Study& study, const OperatingPoint& op, double omega0,
                               std::vector<BladeMatrices> blades, MistuningSymmetry symmetry,
                               const CascadeModesSettings& settings);

struct SampleRecord {
  std::vector<double> factors;
  bool found = false, converged = false;
  double mu_bar = 0, damping_ratio = 0, frequency_hz = 0, ibpa_deg = 0, participation = 0;
  std::string family;
  std::int64_t modes_iterated = 0, exact_aero = 0;
  std::string failure;  ///< why the sample did not converge
  double prediction_error = 0.0;
};

std::string encode_record(const SampleRecord& r);
SampleRecord decode_record(const std::string& bytes);

inline std::string n2s(double x) { return results::format_number(x); }

struct PointSetup {
  double omega0 = 0.0;
  std::unique_ptr<statistics::AeroTable> table;
  std::vector<double> reference_mu;  ///< per pattern: nominal pattern, exact solve
  std::vector<std::string> reference_family;
};

/// The plain exact solve of unit [mistuning_statistics] sample, written as a
/// stability run's eigenvalues.
void run_rerun(AnalysisRun& run, const Settings& s, const std::vector<PointSetup>& setups);

/// P(flutter) and the mu_bar distribution against spread.
void write_plots(AnalysisRun& run, const Settings& s, const std::vector<SampleRecord>& records);

}  // namespace astromic::analyses::statistics_run
