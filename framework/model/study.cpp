#include "model/study.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <thread>

namespace astromic::model {

namespace fs = std::filesystem;
using config::IssueList;

std::vector<ParameterSpec> top_level_parameters() {
  return {
      {"name",
       ParameterType::string,
       "",
       ParameterValue{std::string()},
       {},
       {},
       {},
       "name of the study; default: the config file's stem (names the results folder)"},
      {"analysis",
       ParameterType::string,
       "",
       {},
       {},
       {},
       {},
       "which analysis to run (see `astromic help run`)",
       true},
      {"description",
       ParameterType::string,
       "",
       ParameterValue{std::string()},
       {},
       {},
       {},
       "free text, copied to the results"},
      {"plugin_paths",
       ParameterType::string_array,
       "",
       ParameterValue{std::vector<std::string>{}},
       {},
       {},
       {},
       "extra folders searched for plugin libraries, relative to this file"},
      {"threads",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{0}},
       0.0,
       64.0,
       {},
       "worker threads for independent work; 0 = all cores"},
      {"max_work_units",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{100000}},
       1.0,
       9.0e18,
       {},
       "largest study `check` and `run` accept, in work units (independent solves: samples x "
       "spreads x patterns x points, boundary lines x scan points, Campbell speeds)"},
  };
}

std::vector<ParameterSpec> operating_point_parameters() {
  return {
      {"rotor_speed_rad_s",
       ParameterType::real,
       "rad/s",
       {},
       0.0,
       1e5,
       {},
       "rotor speed (give this or rotor_speed_rpm)"},
      {"rotor_speed_rpm",
       ParameterType::real,
       "rev/min",
       {},
       0.0,
       1e6,
       {},
       "rotor speed (give this or rotor_speed_rad_s)"},
      {"axial_mach",
       ParameterType::real,
       "1",
       ParameterValue{0.0},
       0.0,
       0.99,
       {},
       "axial inflow Mach number"},
      {"speed_of_sound_m_s",
       ParameterType::real,
       "m/s",
       ParameterValue{340.3},
       1.0,
       2000.0,
       {},
       "speed of sound of the inflow (Kaza & Kielb Table II: 340.3)"},
      {"air_density_kg_m3",
       ParameterType::real,
       "kg/m^3",
       ParameterValue{1.0},
       1e-6,
       100.0,
       {},
       "air density (Kaza & Kielb Table II: 1.0)"},
  };
}

std::vector<ParameterSpec> aero_parameters() {
  return {
      {"transonic_rule",
       ParameterType::boolean,
       "",
       ParameterValue{true},
       {},
       {},
       {},
       "replace strips near M = 1 by the nearest valid Mach number (Kaza & Kielb II.D)"},
      {"transonic_treatment",
       ParameterType::string,
       "",
       ParameterValue{std::string("switch")},
       {},
       {},
       {"switch", "blend"},
       "switch (the paper): subsonic theory at subsonic_limit for M < 1, supersonic theory at "
       "supersonic_limit for M >= 1 (coefficients jump at M = 1); blend: coefficients "
       "interpolated linearly in M between those two, continuous (docs/theory/assembly.md)"},
      {"subsonic_limit",
       ParameterType::real,
       "1",
       ParameterValue{0.9},
       0.5,
       0.999,
       {},
       "strips with subsonic_limit <= M < 1 use the subsonic theory at subsonic_limit"},
      {"supersonic_limit",
       ParameterType::real,
       "1",
       ParameterValue{1.1},
       1.001,
       2.0,
       {},
       "strips with 1 <= M <= supersonic_limit use the supersonic theory at supersonic_limit"},
  };
}

namespace {

const std::vector<std::string> kPluginSections = {"operating_point", "structure", "aero",
                                                  "mistuning", "solver"};

std::vector<std::string> section_names(const std::vector<AnalysisDefinition>& analyses) {
  std::vector<std::string> names = kPluginSections;
  for (const auto& a : analyses) names.push_back(a.name);
  return names;
}

std::string plugin_name_of(const config::ConfigDocument& doc, const std::string& section,
                           const std::string& fallback, IssueList& issues) {
  const toml::node* node = doc.find(section + ".plugin");
  if (!node) {
    if (fallback.empty()) {
      issues.add(doc.location(section), section + ".plugin",
                 "missing required key: which plugin this section uses");
    }
    return fallback;
  }
  if (!node->is_string()) {
    issues.add(config::location_of(*node), section + ".plugin",
               "expected a string (a plugin name)");
    return "";
  }
  return node->as_string()->get();
}

// Validates one plugin section; records the use. Returns false on issues.
bool select_plugin(Study& study, const std::string& section, PluginKind kind,
                   const std::string& fallback, IssueList& issues) {
  const std::string name = plugin_name_of(study.doc, section, fallback, issues);
  if (name.empty()) return false;
  const plugins::PluginRecord* record = nullptr;
  try {
    record = &study.registry.require(name, kind);
  } catch (const plugins::PluginError& e) {
    std::vector<std::string> names;
    for (const auto* r : study.registry.list(kind)) names.push_back(r->descriptor.name);
    const std::string hint = config::did_you_mean(name, names);
    issues.add(study.doc.location(section + ".plugin"), section + ".plugin",
               (hint.empty() ? std::string() : "did you mean '" + hint + "'? ") + e.what());
    return false;
  }
  PluginUse use;
  use.section = section;
  use.record = record;
  use.parameters = config::validate_section(study.doc, section, record->descriptor.parameters,
                                            {"plugin"}, issues);
  study.uses.push_back(std::move(use));
  return true;
}

template <class Interface>
std::shared_ptr<Interface> instantiate(Study& study, const PluginUse& use, IssueList& issues) {
  try {
    return study.registry.create_as<Interface>(*use.record, use.parameters);
  } catch (const ParameterError& e) {
    const std::string key = use.section + "." + e.key();
    issues.add(study.doc.location(key), key, e.what());
  } catch (const std::exception& e) {
    issues.add(study.doc.location(use.section), use.section, e.what());
  }
  return nullptr;
}

// A second instance of an aero plugin for ranking modes (Accuracy::screening):
// its boolean parameter `screening` set when it declares one, else its
// `tolerance` raised to 1e-3; null (the configured instance serves) when it
// declares neither or the instance cannot be made.
std::shared_ptr<AeroModel> screening_instance(Study& study, const PluginUse& use) {
  constexpr double kScreeningTolerance = 1e-3;
  ParameterSet parameters = use.parameters;
  bool changed = false;
  for (const ParameterSpec& spec : use.record->descriptor.parameters) {
    if (spec.name == "screening" && spec.type == ParameterType::boolean) {
      parameters.set("screening", true);
      changed = true;
    }
  }
  if (!changed) {
    for (const ParameterSpec& spec : use.record->descriptor.parameters) {
      if (spec.name != "tolerance" || spec.type != ParameterType::real) continue;
      if (spec.maximum && *spec.maximum < kScreeningTolerance) continue;
      if (parameters.has("tolerance") && parameters.get_real("tolerance") >= kScreeningTolerance)
        continue;
      parameters.set("tolerance", kScreeningTolerance);
      changed = true;
    }
  }
  if (!changed) return nullptr;
  try {
    return study.registry.create_as<AeroModel>(*use.record, parameters);
  } catch (const std::exception&) {
    return nullptr;
  }
}

Study build_study(config::ConfigDocument doc, const StudyOptions& options,
                  const std::vector<AnalysisDefinition>& analyses) {
  Study study;
  study.doc = std::move(doc);
  IssueList issues;

  // Top-level keys: sections we know, plain keys from the table.
  const std::vector<std::string> sections = section_names(analyses);
  std::vector<std::string> known = sections;
  for (const auto& spec : top_level_parameters()) known.push_back(spec.name);
  for (auto&& [key, node] : study.doc.root()) {
    const std::string k(key.str());
    if (node.is_table() && std::find(sections.begin(), sections.end(), k) == sections.end()) {
      const std::string hint = config::did_you_mean(k, known);
      issues.add(config::location_of(key.source()), k,
                 "unknown section" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
  }
  std::vector<ParameterSpec> top = top_level_parameters();
  std::vector<std::string> analysis_names;
  for (const auto& a : analyses) analysis_names.push_back(a.name);
  for (auto& spec : top) {
    if (spec.name == "analysis") spec.choices = analysis_names;
  }
  std::vector<std::string> reserved = sections;
  const ParameterSet top_values = config::validate_section(study.doc, "", top, reserved, issues);
  study.name = top_values.has("name") ? top_values.get_string("name") : "";
  if (study.name.empty()) study.name = study.doc.file().stem().string();
  study.analysis = top_values.has("analysis") ? top_values.get_string("analysis") : "";
  const auto threads = top_values.has("threads") ? top_values.get_int("threads") : 0;
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  study.threads =
      options.threads > 0 ? options.threads : (threads > 0 ? static_cast<int>(threads) : hardware);

  // Plugins: built-ins first, then the folders (config paths are relative to it).
  for (const PluginEntry* entry : options.builtins) study.registry.add_builtin(*entry);
  if (options.scan_plugin_directories) {
    std::vector<std::string> config_paths;
    if (top_values.has("plugin_paths")) {
      for (const auto& p : top_values.get_string_array("plugin_paths")) {
        const fs::path path =
            fs::path(p).is_absolute() ? fs::path(p) : study.doc.file().parent_path() / p;
        std::error_code ec;  // a symlink loop: searched as written, skipped with a warning
        const fs::path canonical = fs::weakly_canonical(path, ec);
        config_paths.push_back(ec ? path.lexically_normal().string() : canonical.string());
      }
    }
    plugins::PluginRegistry scanned = plugins::make_registry(config_paths);
    for (const PluginEntry* entry : options.builtins) scanned.add_builtin(*entry);
    study.registry = std::move(scanned);
  }

  const auto analysis = std::find_if(analyses.begin(), analyses.end(),
                                     [&](const auto& a) { return a.name == study.analysis; });
  if (analysis != analyses.end()) {
    study.analysis_parameters =
        config::validate_section(study.doc, analysis->name, analysis->parameters, {}, issues);
  }
  for (const auto& a : analyses) {
    if (a.name != study.analysis && study.doc.find(a.name)) {
      issues.add(
          study.doc.location(a.name), a.name,
          "section for analysis '" + a.name + "' but this config runs '" + study.analysis + "'");
    }
  }

  // A section replaced by a value (`operating_point = 5`, `--set solver=x`)
  // would otherwise be skipped as reserved and run on defaults.
  std::vector<std::string> tables = sections;
  tables.push_back("aero.subsonic");
  tables.push_back("aero.supersonic");
  for (const auto& name : tables) {
    const toml::node* node = study.doc.find(name);
    if (node && !node->is_table()) {
      issues.add(config::location_of(*node), name,
                 "expected a table (the [" + name + "] section), got a value");
    }
  }

  const bool needs_op = analysis != analyses.end() && analysis->needs_operating_point;
  const bool needs_aero = analysis != analyses.end() && analysis->needs_aero;
  if (study.doc.find("operating_point") || needs_op) {
    const ParameterSet op = config::validate_section(study.doc, "operating_point",
                                                     operating_point_parameters(), {}, issues);
    OperatingPoint point;
    if (op.has("rotor_speed_rad_s") && op.has("rotor_speed_rpm")) {
      issues.add(study.doc.location("operating_point.rotor_speed_rpm"),
                 "operating_point.rotor_speed_rpm",
                 "give either rotor_speed_rad_s or rotor_speed_rpm, not both");
    } else if (op.has("rotor_speed_rad_s")) {
      point.rotor_speed_rad_s = op.get_real("rotor_speed_rad_s");
    } else if (op.has("rotor_speed_rpm")) {
      point.rotor_speed_rad_s = op.get_real("rotor_speed_rpm") * 2.0 * std::numbers::pi / 60.0;
    } else if (needs_op && !study.doc.find("operating_point.rotor_speed_rad_s") &&
               !study.doc.find("operating_point.rotor_speed_rpm")) {
      // Not a default of 0: a rotor at rest is rarely what was meant.
      issues.add(study.doc.location("operating_point"), "operating_point.rotor_speed_rad_s",
                 "missing required key: analysis '" + study.analysis +
                     "' needs the rotor speed (rotor_speed_rad_s or rotor_speed_rpm)");
    }
    if (op.has("axial_mach")) point.axial_mach = op.get_real("axial_mach");
    if (op.has("speed_of_sound_m_s")) point.speed_of_sound_m_s = op.get_real("speed_of_sound_m_s");
    if (op.has("air_density_kg_m3")) point.air_density_kg_m3 = op.get_real("air_density_kg_m3");
    study.operating_point = point;
  }

  select_plugin(study, "structure", PluginKind::structural_model, "", issues);
  select_plugin(study, "mistuning", PluginKind::mistuning_pattern, "tuned", issues);
  select_plugin(study, "solver", PluginKind::solver, "auto_solver", issues);
  ParameterSet aero_values;
  if (study.doc.find("aero") || needs_aero) {
    aero_values = config::validate_section(study.doc, "aero", aero_parameters(),
                                           {"subsonic", "supersonic"}, issues);
    select_plugin(study, "aero.subsonic", PluginKind::aero_model, "", issues);
    if (study.doc.find("aero.supersonic")) {
      select_plugin(study, "aero.supersonic", PluginKind::aero_model, "", issues);
    }
  }
  if (analysis != analyses.end() && analysis->check) {
    SectionCheck check(study, analysis->name, issues);
    analysis->check(check);
  }
  issues.throw_if_any();

  AeroModels aero;
  for (const PluginUse& use : study.uses) {
    if (use.section == "structure")
      study.structure = instantiate<StructuralModel>(study, use, issues);
    if (use.section == "mistuning")
      study.mistuning = instantiate<MistuningPattern>(study, use, issues);
    if (use.section == "solver") study.solver = instantiate<CascadeSolver>(study, use, issues);
    if (use.section == "aero.subsonic") {
      aero.subsonic = instantiate<AeroModel>(study, use, issues);
      aero.subsonic_screening = screening_instance(study, use);
      aero.subsonic_name = use.record->descriptor.name;
    }
    if (use.section == "aero.supersonic") {
      aero.supersonic = instantiate<AeroModel>(study, use, issues);
      aero.supersonic_screening = screening_instance(study, use);
      aero.supersonic_name = use.record->descriptor.name;
    }
  }
  study.aero_settings = aero_values;
  if (aero.subsonic) {
    aero.rule.enabled = aero_values.get_bool("transonic_rule");
    aero.rule.subsonic_limit = aero_values.get_real("subsonic_limit");
    aero.rule.supersonic_limit = aero_values.get_real("supersonic_limit");
    if (aero_values.get_string("transonic_treatment") == "blend") {
      aero.rule.treatment = TransonicTreatment::blend;
      if (!aero.rule.enabled) {
        issues.add(study.doc.location("aero.transonic_treatment"), "aero.transonic_treatment",
                   "transonic_treatment = \"blend\" needs transonic_rule = true");
      }
      // The blend evaluates the subsonic theory at subsonic_limit and the
      // supersonic one at supersonic_limit on every strip of its band: both
      // plugins must accept those Mach numbers (probed on a cascade that
      // leaves the Mach number the only possible objection).
      AeroCase probe;
      probe.reduced_frequency = 0.5;
      probe.stagger_rad = 1.3;
      probe.mach = aero.rule.subsonic_limit;
      if (const std::string problem = aero.subsonic->check(probe); !problem.empty()) {
        issues.add(study.doc.location("aero.subsonic_limit"), "aero.subsonic_limit",
                   "the blend evaluates the subsonic theory at subsonic_limit = " +
                       std::to_string(aero.rule.subsonic_limit) + ", which " + aero.subsonic_name +
                       " refuses: " + problem);
      }
      probe.mach = aero.rule.supersonic_limit;
      if (aero.supersonic) {
        if (const std::string problem = aero.supersonic->check(probe); !problem.empty()) {
          issues.add(study.doc.location("aero.supersonic_limit"), "aero.supersonic_limit",
                     "the blend evaluates the supersonic theory at supersonic_limit = " +
                         std::to_string(aero.rule.supersonic_limit) + ", which " +
                         aero.supersonic_name + " refuses: " + problem);
        }
      }
    }
    study.aero = std::make_shared<AeroMatrixBuilder>(std::move(aero), study.threads);
  }
  if (study.structure && study.mistuning) {
    // Property names are the structural model's business; check them now,
    // before any analysis work, so a typo is a config error.
    try {
      const auto mods = study.mistuning->modifications(study.structure->geometry().blade_count);
      const auto names = study.structure->property_names();
      for (const auto& mod : mods) {
        for (const auto& [property, scale] : mod.property_scale) {
          if (std::find(names.begin(), names.end(), property) == names.end()) {
            std::string list;
            for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
            const std::string hint = config::did_you_mean(property, names);
            issues.add(study.doc.location("mistuning"), "mistuning",
                       "property '" + property + "' is not one of the structural model's: " + list +
                           (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
            break;
          }
        }
        if (!issues.empty()) break;
      }
    } catch (const ParameterError& e) {
      issues.add(study.doc.location("mistuning." + e.key()), "mistuning." + e.key(), e.what());
    } catch (const DomainError& e) {
      // The pattern cannot serve this blade row (an odd blade count for
      // alternate mistuning, a random draw <= 0): a config error, found now.
      issues.add(study.doc.location("mistuning"), "mistuning",
                 std::string(e.what()) + " (blade_count " +
                     std::to_string(study.structure->geometry().blade_count) +
                     " from [structure])");
    }
  }
  issues.throw_if_any();
  return study;
}

}  // namespace

Study load_study(const fs::path& file, const StudyOptions& options,
                 const std::vector<AnalysisDefinition>& analyses) {
  return build_study(config::ConfigDocument::load(file, options.overrides), options, analyses);
}

Study load_study_text(const std::string& text, const std::string& name, const StudyOptions& options,
                      const std::vector<AnalysisDefinition>& analyses) {
  return build_study(config::ConfigDocument::parse(text, name, options.overrides), options,
                     analyses);
}

std::string Study::resolved_toml() const {
  toml::table root;
  root.insert("name", name);
  root.insert("analysis", analysis);
  if (const auto* d = doc.find("description"); d && d->is_string()) {
    root.insert("description", d->as_string()->get());
  }
  if (operating_point) {
    toml::table op;
    op.insert("rotor_speed_rad_s", operating_point->rotor_speed_rad_s);
    op.insert("axial_mach", operating_point->axial_mach);
    op.insert("speed_of_sound_m_s", operating_point->speed_of_sound_m_s);
    op.insert("air_density_kg_m3", operating_point->air_density_kg_m3);
    root.insert("operating_point", std::move(op));
  }
  for (const PluginUse& use : uses) {
    config::insert_value(root, use.section + ".plugin", use.record->descriptor.name);
    for (const auto& [key, value] : use.parameters.values()) {
      config::insert_value(root, use.section + "." + key, value);
    }
  }
  for (const auto& [key, value] : aero_settings.values()) {
    config::insert_value(root, "aero." + key, value);
  }
  for (const auto& [key, value] : analysis_parameters.values()) {
    config::insert_value(root, analysis + "." + key, value);
  }
  std::ostringstream out;
  out << "# Resolved by astromic: every default filled in.\n" << toml::toml_formatter{root} << "\n";
  return out.str();
}

SectionCheck::SectionCheck(const Study& study, std::string section, config::IssueList& issues)
    : study_(study), section_(std::move(section)), issues_(issues) {}

const ParameterSet& SectionCheck::values() const { return study_.analysis_parameters; }

bool SectionCheck::given(const std::string& key) const {
  return study_.doc.find(section_ + "." + key) != nullptr;
}

void SectionCheck::error(const std::string& key, const std::string& message) {
  const std::string full = key.empty() ? section_ : section_ + "." + key;
  issues_.add(study_.doc.location(full), full, message);
}

std::string plugin_name(const Study& study, const std::string& section) {
  for (const PluginUse& use : study.uses) {
    if (use.section == section) return use.record->descriptor.name;
  }
  return "?";
}

namespace {

template <class Matrix>
bool all_finite(const Matrix& m) {
  return m.allFinite();
}

std::string describe_point(const OperatingPoint& op) {
  std::ostringstream os;
  os.precision(10);
  os << "rotor speed " << op.rotor_speed_rad_s << " rad/s, axial Mach " << op.axial_mach;
  return os.str();
}

// A mistuning plugin's scales must be finite and positive, its damping
// ratios finite and non-negative.
void check_modifications(const Study& study, const std::vector<BladeModification>& mods) {
  for (std::size_t b = 0; b < mods.size(); ++b) {
    auto refuse = [&](const std::string& what, const std::string& name, double value) {
      std::ostringstream os;
      os << "mistuning plugin '" << plugin_name(study, "mistuning") << "' gave blade " << b << " "
         << what << " '" << name << "' = " << value;
      throw DomainError(os.str());
    };
    for (const auto& [name, scale] : mods[b].property_scale)
      if (!std::isfinite(scale) || scale <= 0.0) refuse("property scale", name, scale);
    for (const auto& [name, scale] : mods[b].frequency_scale)
      if (!std::isfinite(scale) || scale <= 0.0) refuse("frequency scale", name, scale);
    for (const auto& [name, zeta] : mods[b].damping_ratio)
      if (!std::isfinite(zeta) || zeta < 0.0) refuse("damping ratio", name, zeta);
  }
}

}  // namespace

BladeMatrices assemble_blade(const Study& study, const OperatingPoint& op,
                             const BladeModification& mod) {
  BladeMatrices blade = study.structure->assemble(op, mod);
  std::string bad;
  if (!all_finite(blade.mass)) bad = "mass matrix";
  if (bad.empty() && !all_finite(blade.stiffness)) bad = "stiffness matrix";
  for (int f = 0; f < 3 && bad.empty(); ++f) {
    if (!all_finite(blade.family_mass[f])) bad = "family mass matrix";
  }
  for (std::size_t j = 0; j < blade.strips.size() && bad.empty(); ++j) {
    const StripStation& s = blade.strips[j];
    if (!std::isfinite(s.radius_m) || !std::isfinite(s.semichord_m) || !std::isfinite(s.weight_m) ||
        !std::isfinite(s.stagger_rad) || !std::isfinite(s.gap_chord) || !std::isfinite(s.pivot) ||
        !all_finite(s.plunge_m) || !all_finite(s.pitch_rad)) {
      bad = "strip " + std::to_string(j) + " data";
    }
  }
  if (!bad.empty()) {
    throw DomainError("structural plugin '" + plugin_name(study, "structure") +
                      "' returned NaN or "
                      "infinity in its " +
                      bad + " at " + describe_point(op));
  }
  return blade;
}

std::vector<CascadeEigenpair> solve_checked(const Study& study, const CascadeProblem& problem) {
  std::vector<CascadeEigenpair> pairs = study.solver->solve(problem);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    if (!std::isfinite(p.gamma.real()) || !std::isfinite(p.gamma.imag()) ||
        !all_finite(p.wave_coordinates) || !all_finite(p.blade_coordinates)) {
      std::ostringstream os;
      os << "solver plugin '" << plugin_name(study, "solver") << "' returned NaN or infinity in "
         << "eigenpair " << i + 1 << " of " << pairs.size() << " (gamma = " << p.gamma << ", "
         << problem.blade_count << " blades, omega0 " << problem.reference_frequency_rad_s
         << " rad/s)";
      throw DomainError(os.str());
    }
  }
  return pairs;
}

AssembledCascade assemble_cascade(const Study& study, const OperatingPoint& op) {
  const int n = study.structure->geometry().blade_count;
  AssembledCascade cascade;
  const std::vector<BladeModification> mods =
      study.mistuning ? study.mistuning->modifications(n) : std::vector<BladeModification>(n);
  if (static_cast<int>(mods.size()) != n) {
    throw DomainError("mistuning pattern returned " + std::to_string(mods.size()) +
                      " blades, the structure has " + std::to_string(n));
  }
  check_modifications(study, mods);
  cascade.symmetry = study.mistuning ? study.mistuning->symmetry() : MistuningSymmetry::tuned;
  // Identical modifications give identical blades: assemble each once.
  auto same = [](const BladeModification& a, const BladeModification& b) {
    return a.property_scale == b.property_scale && a.frequency_scale == b.frequency_scale &&
           a.damping_ratio == b.damping_ratio;
  };
  std::vector<int> first_with(n, -1);
  cascade.blades.resize(n);
  for (int s = 0; s < n; ++s) {
    for (int t = 0; t < s; ++t) {
      if (first_with[t] == t && same(mods[t], mods[s])) {
        first_with[s] = t;
        break;
      }
    }
    if (first_with[s] < 0) {
      first_with[s] = s;
      cascade.blades[s] = assemble_blade(study, op, mods[s]);
    } else {
      cascade.blades[s] = cascade.blades[first_with[s]];
    }
  }
  return cascade;
}

CascadeProblem make_problem(const Study& study, const AssembledCascade& cascade,
                            const OperatingPoint& op, double omega0_rad_s, double omega_aero_rad_s,
                            std::vector<StripAeroReport>* report, const std::vector<int>* phases,
                            Accuracy accuracy, const std::vector<double>* strip_omega_rad_s) {
  CascadeProblem problem;
  problem.blade_count = static_cast<int>(cascade.blades.size());
  problem.reference_frequency_rad_s = omega0_rad_s;
  problem.symmetry = cascade.symmetry;
  if (phases) problem.wanted_phases = *phases;
  for (const auto& blade : cascade.blades) {
    problem.mass.push_back(blade.mass);
    problem.stiffness.push_back(blade.stiffness);
  }
  const Eigen::Index dofs = cascade.blades.front().mass.rows();
  if (study.aero) {
    // Mistuning changes stiffness or mass, not the mode-shape kinematics of
    // the strips: blade 0's strips stand for every blade.
    problem.aero = study.aero->build(cascade.blades.front(), op, problem.blade_count,
                                     omega_aero_rad_s, report, phases, accuracy, strip_omega_rad_s);
  } else {
    problem.aero.assign(problem.blade_count, Eigen::MatrixXcd::Zero(dofs, dofs));
  }
  return problem;
}

}  // namespace astromic::model
