// A study is a validated config with its plugins created: the single object
// an analysis works from (config -> plugins -> assembled problem -> solver).
#pragma once

#include <astromic/astromic.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/config_document.hpp"
#include "loader/plugin_registry.hpp"
#include "model/aero_matrices.hpp"

namespace astromic::model {

/// One plugin selected by a config section.
struct PluginUse {
  std::string section;  ///< e.g. "structure", "aero.subsonic"
  const plugins::PluginRecord* record = nullptr;
  ParameterSet parameters;
};

struct Study;
class SectionCheck;

/// The checks of an analysis section that its parameter table cannot state:
/// rules between keys (start < stop, one of two spellings), lengths, and
/// references to plugins. Run while the Study is built, so `check` refuses
/// exactly what `run` would.
using AnalysisCheck = void (*)(SectionCheck& check);

/// An analysis: its parameters (the `[<name>]` section) and what it needs.
struct AnalysisDefinition {
  std::string name;
  std::string description;
  std::vector<ParameterSpec> parameters;
  bool needs_operating_point = false;
  bool needs_aero = false;
  AnalysisCheck check = nullptr;
};

struct Study {
  config::ConfigDocument doc;
  std::string name;
  std::string analysis;
  ParameterSet analysis_parameters;
  ParameterSet aero_settings;  ///< [aero] transonic rule keys
  std::optional<OperatingPoint> operating_point;
  plugins::PluginRegistry registry;
  std::vector<PluginUse> uses;

  std::shared_ptr<StructuralModel> structure;
  std::shared_ptr<MistuningPattern> mistuning;
  std::shared_ptr<CascadeSolver> solver;
  std::shared_ptr<AeroMatrixBuilder> aero;  ///< null when the analysis needs no aero
  int threads = 2;

  /// Every value with defaults filled in (config.resolved.toml).
  std::string resolved_toml() const;
};

/// What an AnalysisCheck sees: the study as far as it is built (registry,
/// plugin selections, the section's values with defaults) and a way to
/// report an issue at a key of the section with its file:line:column.
class SectionCheck {
 public:
  SectionCheck(const Study& study, std::string section, config::IssueList& issues);
  const Study& study() const { return study_; }
  const ParameterSet& values() const;
  /// The key has a valid value (given or default); false after a type or
  /// range error already reported for it.
  bool has(const std::string& key) const { return values().has(key); }
  /// The key is written in the config (or --set), not a default.
  bool given(const std::string& key) const;
  /// An issue at `key` of this section ("" = the section itself).
  void error(const std::string& key, const std::string& message);
  const std::string& section() const { return section_; }

 private:
  const Study& study_;
  std::string section_;
  config::IssueList& issues_;
};

struct StudyOptions {
  std::vector<std::string> overrides;        ///< --set key=value
  bool scan_plugin_directories = true;       ///< false: built-ins only (tests)
  std::vector<const PluginEntry*> builtins;  ///< added before scanning
  int threads = 0;  ///< 0: hardware concurrency (at most 2 used by default)
};

/// Loads, validates and instantiates. Throws config::ConfigError listing
/// every issue (file:line:column, key, message).
Study load_study(const std::filesystem::path& file, const StudyOptions& options,
                 const std::vector<AnalysisDefinition>& analyses);
Study load_study_text(const std::string& text, const std::string& name, const StudyOptions& options,
                      const std::vector<AnalysisDefinition>& analyses);

/// Top-level keys and [operating_point] parameters (for docs and describe).
std::vector<ParameterSpec> top_level_parameters();
std::vector<ParameterSpec> operating_point_parameters();
std::vector<ParameterSpec> aero_parameters();

/// study.structure->assemble, refused (DomainError naming the plugin and
/// the case) when a matrix holds NaN or infinity.
BladeMatrices assemble_blade(const Study& study, const OperatingPoint& op,
                             const BladeModification& mod);
/// study.solver->solve, refused (DomainError naming the solver) when an
/// eigenvalue or eigenvector holds NaN or infinity.
std::vector<CascadeEigenpair> solve_checked(const Study& study, const CascadeProblem& problem);
/// The name of the plugin of `section` ("structure", "solver", ...), or "?".
std::string plugin_name(const Study& study, const std::string& section);

/// Blades of the cascade at an operating point, mistuning applied; blades
/// with identical modifications are assembled once.
struct AssembledCascade {
  std::vector<BladeMatrices> blades;
  MistuningSymmetry symmetry = MistuningSymmetry::tuned;
};
AssembledCascade assemble_cascade(const Study& study, const OperatingPoint& op);

/// Eq. (15) at reference frequency omega0 with aero evaluated at omega_aero.
/// With `phases`, only those aero blocks are computed; with
/// `strip_omega_rad_s`, each strip at its own frequency (see AeroMatrixBuilder).
CascadeProblem make_problem(const Study& study, const AssembledCascade& cascade,
                            const OperatingPoint& op, double omega0_rad_s, double omega_aero_rad_s,
                            std::vector<StripAeroReport>* report = nullptr,
                            const std::vector<int>* phases = nullptr,
                            Accuracy accuracy = Accuracy::exact,
                            const std::vector<double>* strip_omega_rad_s = nullptr);

}  // namespace astromic::model
