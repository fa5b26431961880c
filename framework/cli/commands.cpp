#include "cli/commands.hpp"

#include <unistd.h>

#include <astromic/version.hpp>
#include <boost/program_options.hpp>
#include <chrono>
#include <ctime>
#include <iostream>

#include "analyses/analysis.hpp"
#include "build_info.hpp"
#include "model/distributed.hpp"
#include "results/sha256.hpp"

namespace astromic::cli {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

constexpr auto kStyle = po::command_line_style::unix_style ^ po::command_line_style::allow_guessing;

const char* kGeneralHelp = R"(astromic - flutter of mistuned turbomachinery blade rows

usage: astromic COMMAND [options]

commands:
  run CONFIG [-o DIR] [--set KEY=VALUE]... [--force] [--progress]
                      run the analysis a config names; results in DIR
                      (default results/<config name>/)
  check CONFIG [--set KEY=VALUE]...
                      validate a config (and its plugins) without running it
  plugins [--kind KIND] [--json]
                      list the plugins found and where
  describe PLUGIN     a plugin's parameters (name, type, unit, default, range)
  coefficients --aero NAME --mach M --reduced-frequency K --gap-chord S
               --stagger-deg X --ibpa-deg SIGMA --pivot A [--json] [-o DIR]
                      cascade aero coefficients; any number may be a sweep
                      START:STOP:STEP (then a CSV and a plot are written)
  help [COMMAND]      this text, or a command's options
  --version           version, git commit and SDK ABI

exit codes: 0 success, 1 the analysis failed (e.g. no convergence),
            2 usage or config error
)";

std::string iso_time_utc(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string host_name() {
  char buffer[256] = {0};
  if (gethostname(buffer, sizeof(buffer) - 1) != 0) return "unknown";
  return buffer;
}

void print_config_error(const config::ConfigError& error) {
  for (const auto& issue : error.issues()) std::cerr << "error: " << format_issue(issue) << "\n";
  std::cerr << "astromic: " << error.issues().size() << " config error"
            << (error.issues().size() == 1 ? "" : "s") << "; nothing was run\n";
}

struct ConfigOptions {
  std::string config;
  std::vector<std::string> overrides;
  std::string output;
  bool force = false;
  bool progress = false;
  int threads = 0;
};

po::options_description config_options(ConfigOptions& o, bool for_run) {
  po::options_description desc("options");
  desc.add_options()("set", po::value(&o.overrides)->composing(),
                     "override a config value: KEY.PATH=VALUE (TOML value)");
  if (for_run) {
    desc.add_options()("output,o", po::value(&o.output), "results folder")(
        "force", po::bool_switch(&o.force), "replace an existing results folder")(
        "progress", po::bool_switch(&o.progress), "progress on stderr even when not a terminal")(
        "threads", po::value(&o.threads), "worker threads (default: the config's, else all cores)");
  }
  return desc;
}

bool parse_config_command(const std::vector<std::string>& args, ConfigOptions& o, bool for_run,
                          const char* name) {
  po::options_description desc = config_options(o, for_run);
  po::options_description hidden;
  hidden.add_options()("config", po::value(&o.config));
  po::options_description all;
  all.add(desc).add(hidden);
  po::positional_options_description positional;
  positional.add("config", 1);
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(args).options(all).positional(positional).style(kStyle).run(),
              vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "astromic " << name << ": " << e.what() << "\n" << desc;
    return false;
  }
  if (o.config.empty()) {
    std::cerr << "astromic " << name << ": a CONFIG file is required\n" << desc;
    return false;
  }
  return true;
}

model::StudyOptions study_options(const ConfigOptions& o) {
  model::StudyOptions options;
  options.overrides = o.overrides;
  options.threads = o.threads;
  return options;
}

results::Json plugin_json(const plugins::PluginRecord& r) {
  results::Json j = results::Json::object();
  j.set("name", r.descriptor.name);
  j.set("kind", to_string(r.descriptor.kind));
  j.set("version", r.descriptor.version);
  j.set("description", r.descriptor.description);
  j.set("file", r.file);
  j.set("sha256", r.sha256);
  return j;
}

}  // namespace

int command_check(const std::vector<std::string>& args) {
  ConfigOptions o;
  if (!parse_config_command(args, o, false, "check")) return kExitUsage;
  try {
    const model::Study study =
        model::load_study(o.config, study_options(o), analyses::analysis_definitions());
    std::cout << o.config << ": ok (analysis " << study.analysis << ")\n";
    for (const auto& use : study.uses) {
      std::cout << "  [" << use.section << "] " << use.record->descriptor.name << " "
                << use.record->descriptor.version << "  (" << use.record->file << ")\n";
    }
    return kExitOk;
  } catch (const config::ConfigError& e) {
    print_config_error(e);
    return kExitUsage;
  }
}

int command_run(const std::vector<std::string>& args, const std::string& command_line) {
  ConfigOptions o;
  if (!parse_config_command(args, o, true, "run")) return kExitUsage;
  const auto start = std::chrono::system_clock::now();
  std::optional<model::Study> study;
  try {
    study.emplace(model::load_study(o.config, study_options(o), analyses::analysis_definitions()));
  } catch (const config::ConfigError& e) {
    print_config_error(e);
    return kExitUsage;
  }
  const fs::path out_dir =
      o.output.empty() ? fs::path("results") / study->name : fs::path(o.output);
  std::optional<results::ResultsWriter> writer;
  // With MPI only rank 0 writes the results folder; the other ranks write
  // into a private scratch folder that is never committed.
  const bool writes = model::world_rank() == 0;
  bool writer_ok = true;
  try {
    if (writes) {
      writer.emplace(out_dir, o.force);
    } else {
      writer.emplace(
          fs::temp_directory_path() / ("astromic-rank-" + std::to_string(model::world_rank()) +
                                       "-" + std::to_string(::getpid())),
          true);
    }
  } catch (const results::ResultsExistError& e) {
    std::cerr << "astromic run: " << e.what() << "\n";
    writer_ok = false;
  }
  if (!model::broadcast_flag(writer_ok) || !writer_ok) return kExitUsage;
  const analyses::Progress progress(o.progress || isatty(STDERR_FILENO));
  const analyses::AnalysisEntry* analysis = analyses::find_analysis(study->analysis);
  results::Json results = results::Json::object();
  results.set("name", study->name);
  results.set("analysis", study->analysis);
  try {
    writer->write_text("config.resolved.toml", study->resolved_toml());
    analyses::AnalysisRun run{*study, *writer, results, progress};
    progress.report("running " + study->analysis + " for " + study->name);
    analysis->run(run);
  } catch (const config::ConfigError& e) {
    print_config_error(e);
    return kExitUsage;
  } catch (const ParameterError& e) {
    std::cerr << "astromic run: " << e.key() << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const ConvergenceError& e) {
    std::cerr << "astromic run: did not converge: " << e.what() << "\nno results were written\n";
    return kExitAnalysisFailed;
  } catch (const std::exception& e) {
    std::cerr << "astromic run: analysis failed: " << e.what() << "\nno results were written\n";
    return kExitAnalysisFailed;
  }
  writer->write_text("results.json", results.dump() + "\n");

  results::Json manifest = results::Json::object();
  manifest.set("astromic_version", ASTROMIC_VERSION);
  manifest.set("git_commit", ASTROMIC_GIT_COMMIT);
  manifest.set("sdk_abi_version", ASTROMIC_SDK_ABI_VERSION);
  manifest.set("command_line", command_line);
  results::Json configs = results::Json::array();
  for (const auto& file : study->doc.files_read()) {
    results::Json c = results::Json::object();
    c.set("file", fs::weakly_canonical(file).string());
    c.set("sha256", results::sha256_file(file));
    configs.push(std::move(c));
  }
  manifest.set("config_files", std::move(configs));
  manifest.set("config_sha256", results::sha256_file(o.config));
  results::Json plugin_list = results::Json::array();
  for (const auto& use : study->uses) {
    results::Json p = plugin_json(*use.record);
    p.set("section", use.section);
    plugin_list.push(std::move(p));
  }
  manifest.set("plugins", std::move(plugin_list));
  manifest.set("threads", study->threads);
  manifest.set("mpi_ranks", model::world_size());
  manifest.set("start_time_utc", iso_time_utc(start));
  manifest.set("end_time_utc", iso_time_utc(std::chrono::system_clock::now()));
  manifest.set("host", host_name());
  writer->write_text("manifest.json", manifest.dump() + "\n");
  if (!writes) return kExitOk;  // the scratch folder goes with the writer
  writer->commit();
  std::cout << "results written to " << out_dir.string() << "\n";
  return kExitOk;
}

int command_plugins(const std::vector<std::string>& args) {
  std::string kind_name;
  bool json = false;
  po::options_description desc("options");
  desc.add_options()("kind", po::value(&kind_name),
                     "structural_model | aero_model | mistuning_pattern | solver")(
      "json", po::bool_switch(&json), "machine-readable output");
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(args).options(desc).style(kStyle).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "astromic plugins: " << e.what() << "\n" << desc;
    return kExitUsage;
  }
  std::optional<PluginKind> kind;
  if (!kind_name.empty()) {
    for (PluginKind k : {PluginKind::structural_model, PluginKind::aero_model,
                         PluginKind::mistuning_pattern, PluginKind::solver}) {
      if (kind_name == to_string(k)) kind = k;
    }
    if (!kind) {
      std::cerr << "astromic plugins: unknown kind '" << kind_name
                << "' (structural_model, aero_model, mistuning_pattern, solver)\n";
      return kExitUsage;
    }
  }
  const plugins::PluginRegistry registry = plugins::make_registry({});
  if (json) {
    results::Json out = results::Json::object();
    results::Json list = results::Json::array();
    for (const auto* r : registry.list(kind)) list.push(plugin_json(*r));
    out.set("plugins", std::move(list));
    results::Json dirs = results::Json::array();
    for (const auto& d : registry.searched_directories()) dirs.push(d);
    out.set("searched", std::move(dirs));
    results::Json refused = results::Json::array();
    for (const auto& r : registry.rejected()) {
      results::Json item = results::Json::object();
      item.set("file", r.file);
      item.set("reason", r.reason);
      refused.push(std::move(item));
    }
    out.set("refused", std::move(refused));
    std::cout << out.dump() << "\n";
    return kExitOk;
  }
  for (const auto* r : registry.list(kind)) {
    std::cout << r->descriptor.name << "  [" << to_string(r->descriptor.kind) << "] "
              << r->descriptor.version << "  " << r->descriptor.description << "\n      " << r->file
              << "\n";
  }
  std::cout << "folders searched:\n";
  for (const auto& d : registry.searched_directories()) std::cout << "  " << d << "\n";
  for (const auto& r : registry.rejected()) {
    std::cout << "refused: " << r.file << ": " << r.reason << "\n";
  }
  return kExitOk;
}

int command_describe(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::cerr << "usage: astromic describe PLUGIN\n";
    return kExitUsage;
  }
  const plugins::PluginRegistry registry = plugins::make_registry({});
  const plugins::PluginRecord* r = registry.find(args[0]);
  if (!r) {
    std::vector<std::string> names;
    for (const auto* p : registry.list()) names.push_back(p->descriptor.name);
    const std::string hint = config::did_you_mean(args[0], names);
    std::cerr << "astromic describe: no plugin named '" << args[0] << "'"
              << (hint.empty() ? "" : " (did you mean '" + hint + "'?)") << "\n";
    return kExitUsage;
  }
  const auto& d = r->descriptor;
  std::cout << d.name << " " << d.version << " (" << to_string(d.kind) << ")\n  " << d.description
            << "\n  file: " << r->file << "\n\nparameters:\n";
  for (const auto& p : d.parameters) {
    std::cout << "  " << p.name << "  (" << to_string(p.type);
    if (!p.unit.empty()) std::cout << ", " << p.unit;
    std::cout << ")";
    if (p.default_value)
      std::cout << "  default " << to_string(*p.default_value);
    else if (p.required)
      std::cout << "  required";
    if (p.minimum || p.maximum) {
      std::cout << "  range [" << (p.minimum ? to_string(ParameterValue{*p.minimum}) : "-inf")
                << ", " << (p.maximum ? to_string(ParameterValue{*p.maximum}) : "inf") << "]";
    }
    if (!p.choices.empty()) {
      std::cout << "  one of:";
      for (const auto& c : p.choices) std::cout << " " << c;
    }
    std::cout << "\n      " << p.description << "\n";
  }
  return kExitOk;
}

namespace {

std::string markdown_table(const std::vector<ParameterSpec>& specs) {
  std::string out =
      "| key | type | unit | default | range | description |\n|---|---|---|---|---|---|\n";
  for (const auto& p : specs) {
    std::string range;
    if (p.minimum || p.maximum) {
      range = "[" + (p.minimum ? to_string(ParameterValue{*p.minimum}) : std::string("-inf")) +
              ", " + (p.maximum ? to_string(ParameterValue{*p.maximum}) : std::string("inf")) + "]";
    }
    if (!p.choices.empty()) {
      for (const auto& c : p.choices) range += (range.empty() ? "" : ", ") + ("`" + c + "`");
    }
    std::string description = p.description;
    for (auto& c : description) {
      if (c == '|') c = '/';
    }
    out += "| `" + p.name + "` | " + to_string(p.type) + " | " + p.unit + " | " +
           (p.default_value ? "`" + to_string(*p.default_value) + "`"
                            : (p.required ? std::string("required") : std::string("-"))) +
           " | " + range + " | " + description + " |\n";
  }
  return out;
}

}  // namespace

/// Every config key of the framework and of the plugins found, as Markdown
/// (docs/configs.md is this output; a test keeps the two equal).
int command_config_reference() {
  std::string out =
      "# Config reference\n\n"
      "Generated by `astromic config-reference` from the parameter tables that also validate\n"
      "configs; a test fails when this file and the code disagree. Units are SI.\n\n"
      "## Top level\n\n" +
      markdown_table(model::top_level_parameters()) + "\n## `[operating_point]`\n\n" +
      markdown_table(model::operating_point_parameters()) +
      "\n## `[aero]`\n\nPlugins are chosen in `[aero.subsonic]` and `[aero.supersonic]` "
      "(key `plugin`, then the plugin's own keys).\n\n" +
      markdown_table(model::aero_parameters());
  for (const auto& a : analyses::analysis_catalog()) {
    out += "\n## Analysis `" + a.definition.name + "` (section `[" + a.definition.name + "]`)\n\n" +
           a.definition.description + "\n\n" + markdown_table(a.definition.parameters);
  }
  const plugins::PluginRegistry registry = plugins::make_registry({});
  for (PluginKind kind : {PluginKind::structural_model, PluginKind::aero_model,
                          PluginKind::mistuning_pattern, PluginKind::solver}) {
    for (const auto* r : registry.list(kind)) {
      out += "\n## Plugin `" + r->descriptor.name + "` (" + to_string(kind) + ", " +
             r->descriptor.version + ")\n\n" + r->descriptor.description + "\n\n" +
             (r->descriptor.parameters.empty() ? std::string("No parameters.\n")
                                               : markdown_table(r->descriptor.parameters));
    }
  }
  std::cout << out;
  return kExitOk;
}

int dispatch(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  if (args.empty()) {
    std::cerr << kGeneralHelp;
    return kExitUsage;
  }
  const std::string command = args.front();
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "--version" || command == "version") {
    std::cout << "astromic " << ASTROMIC_VERSION << " (git " << ASTROMIC_GIT_COMMIT << ", SDK "
              << ASTROMIC_SDK_VERSION_STRING << ", ABI " << ASTROMIC_SDK_ABI_VERSION << ")\n";
    return kExitOk;
  }
  if (command == "help" || command == "--help" || command == "-h") {
    if (!rest.empty() && rest[0] == "run") {
      std::cout << "astromic run CONFIG [-o DIR] [--set KEY=VALUE]... [--force] [--progress]\n\n"
                   "analyses (the config's `analysis` key):\n";
      for (const auto& a : analyses::analysis_catalog()) {
        std::cout << "  " << a.definition.name << "  " << a.definition.description << "\n";
        for (const auto& p : a.definition.parameters) {
          std::cout << "      [" << a.definition.name << "] " << p.name << " (" << to_string(p.type)
                    << (p.unit.empty() ? "" : ", " + p.unit) << ")  " << p.description << "\n";
        }
      }
      return kExitOk;
    }
    if (!rest.empty() && rest[0] == "coefficients") return command_coefficients({"--help"}, "");
    std::cout << kGeneralHelp;
    return kExitOk;
  }
  if (command == "run") return command_run(rest, command_line);
  if (command == "check") return command_check(rest);
  if (command == "plugins") return command_plugins(rest);
  if (command == "describe") return command_describe(rest);
  if (command == "coefficients") return command_coefficients(rest, command_line);
  if (command == "config-reference") return command_config_reference();
  const std::string hint = config::did_you_mean(
      command, {"run", "check", "plugins", "describe", "coefficients", "help"});
  std::cerr << "astromic: unknown command '" << command << "'"
            << (hint.empty() ? "" : " (did you mean '" + hint + "'?)") << "\n\n"
            << kGeneralHelp;
  return kExitUsage;
}

}  // namespace astromic::cli
