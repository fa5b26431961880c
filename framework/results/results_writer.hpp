// Writes a results folder atomically: everything goes to a temporary
// sibling folder that is moved into place only when the run succeeded, so a
// failed or killed run leaves no partial results and never damages older
// ones.
//
// Safety rules (docs/architecture.md, "Results"):
// - a lock file `.NAME.lock` beside the destination is held from the start
//   to the commit, so two runs into one folder never both write it (the
//   second is refused);
// - only a folder astromic wrote (its manifest.json carries the
//   `results_format` marker) is ever replaced; a user folder, a file, a
//   device, a symbolic link, the working directory or a folder holding the
//   config is refused;
// - the replacement is one atomic exchange of the two folders (Linux
//   renameat2 RENAME_EXCHANGE); where that is not available the old folder is
//   moved aside first and the next run into the same destination puts it
//   back if the process died in between;
// - temporary folders of dead processes are removed by the next run.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "results/json.hpp"

namespace astromic::results {

/// The destination cannot be used (exit code 2): a bad name, a folder that
/// is not astromic's, a concurrent run, a folder that cannot be created.
class ResultsDestinationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The destination exists and replacing it was not asked for.
class ResultsExistError : public ResultsDestinationError {
 public:
  using ResultsDestinationError::ResultsDestinationError;
};

/// Key and value that mark a manifest.json as written by ResultsWriter.
inline constexpr const char* kResultsFormatKey = "results_format";
inline constexpr const char* kResultsFormat = "astromic-results/1";

/// True when `dir` is a real folder (not a symbolic link) holding a
/// manifest.json written by astromic.
bool is_astromic_results_folder(const std::filesystem::path& dir);

class ResultsWriter {
 public:
  /// Takes the destination's lock, restores or removes what interrupted
  /// runs left beside it, and creates the temporary folder. `overwrite`
  /// (--force) allows replacing an existing astromic results folder; nothing
  /// else is ever replaced. `protected_paths` (the config files read) must
  /// not lie inside the destination. Throws ResultsExistError or
  /// ResultsDestinationError.
  ResultsWriter(std::filesystem::path final_dir, bool overwrite,
                const std::vector<std::filesystem::path>& protected_paths = {});
  ~ResultsWriter();  ///< removes the temporary folder unless committed
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// Path of `name` inside the temporary folder.
  std::filesystem::path path(const std::string& name) const;
  void write_text(const std::string& name, const std::string& content) const;
  /// A manifest object that already carries the results_format marker; add
  /// keys and pass it to write_manifest.
  static Json manifest_header();
  void write_manifest(const Json& manifest) const;
  const std::filesystem::path& final_dir() const { return final_dir_; }
  /// Moves the temporary folder into place (replacing an old results
  /// folder, which is checked again first) and releases the lock. Writes a
  /// minimal manifest.json when none was written.
  void commit();

  /// Test hook: called with the name of each step of the writer
  /// ("created", "exchanged", "moved-old-aside", "moved-new-in",
  /// "removing-old", ...), so that a test can kill the process there.
  static inline void (*test_step_hook)(std::string_view step) = nullptr;
  /// Test switch: use the two-rename fallback instead of RENAME_EXCHANGE.
  static inline bool test_without_exchange = false;

 private:
  void lock_destination();
  void unlock_destination() noexcept;
  void recover_interrupted_runs();
  void check_replaceable(const std::vector<std::filesystem::path>& protected_paths) const;
  void step(std::string_view name) const;

  std::filesystem::path final_dir_;  ///< as given, for messages
  std::filesystem::path parent_;     ///< canonical folder that holds the destination
  std::string leaf_;                 ///< destination's name inside parent_
  std::filesystem::path temp_dir_;
  std::vector<std::filesystem::path> protected_paths_;
  int parent_fd_ = -1;
  int lock_fd_ = -1;
  bool overwrite_ = false;
  bool committed_ = false;
};

/// A CSV table; the header row holds the column names, which carry units.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  void add_row(std::vector<std::string> row) { rows.push_back(std::move(row)); }
  std::string to_string() const;
};

/// Writes text to `file` through a temporary file and a rename.
void write_file_atomically(const std::filesystem::path& file, const std::string& content);

}  // namespace astromic::results
