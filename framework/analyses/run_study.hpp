// One analysis run from a loaded Study to a committed results folder: the
// path shared by the `astromic run` command and the Python API, so both
// write the same files (config.resolved.toml, the analysis' tables and
// plots, results.json, manifest.json).
#pragma once

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "analyses/analysis.hpp"

namespace astromic::analyses {

/// results.json "schema_version": raised when a key changes meaning or is
/// removed (adding keys keeps it). 2: mode shapes, blade participation.
inline constexpr int kResultsSchemaVersion = 2;

struct RunRequest {
  std::filesystem::path output_dir;
  bool force = false;                 ///< replace an existing results folder
  bool progress = false;              ///< progress lines on stderr
  bool report_work_units = false;     ///< say on stderr how much work a sweep is
  std::string command_line;           ///< recorded in manifest.json
  std::filesystem::path config_file;  ///< empty for a config given as text
};

/// The finished results could not be moved into place (exit code 1; the
/// destination keeps what it held).
class ResultsCommitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How much work a study is, in work units (independent solves: samples x
/// spreads x patterns x points, boundary lines x scan points, Campbell
/// speeds, ...), said by `check` and `run` before any work starts.
struct WorkEstimate {
  long long units = 1;
  std::string description;  ///< the factors, e.g. "100 samples x 2 spreads x ..."
  std::string key;          ///< the analysis key that sets the size ("" if none)
};
WorkEstimate estimate_work(const model::Study& study);

/// Top-level config key that bounds a study's work units, and its default:
/// at the statistics' target speed (10,000 samples in 10 minutes) the
/// default is about 100 minutes; beyond it a study is refused unless asked for.
inline constexpr const char* kMaxWorkUnitsKey = "max_work_units";
inline constexpr long long kDefaultMaxWorkUnits = 100000;
long long max_work_units(const model::Study& study);
/// Throws config::ConfigError (exit 2), at the analysis key that sets the
/// size, when the study is above max_work_units.
void check_work_limit(const model::Study& study);
/// "N work units (factors), on T threads; limit max_work_units = L".
std::string work_summary(const model::Study& study);

/// How a plugin is described in manifest.json and `astromic plugins --json`.
results::Json plugin_json(const plugins::PluginRecord& record);

/// Runs the study's analysis and commits the results folder. Throws
/// results::ResultsDestinationError (or its ResultsExistError) before any
/// work when the folder may not be written; ConfigError, ParameterError,
/// ConvergenceError or DomainError from the analysis, ConfigError above
/// max_work_units (before any work), ResultsCommitError
/// from the final move (then nothing is left behind).
void run_study(model::Study& study, const RunRequest& request);

}  // namespace astromic::analyses
