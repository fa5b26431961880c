#include "cli/commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <astromic/version.hpp>
#include <boost/program_options.hpp>
#include <cstdlib>
#include <iostream>

#include "analyses/analysis.hpp"
#include "analyses/run_study.hpp"
#include "build_info.hpp"

namespace astromic::cli {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

constexpr auto kStyle = po::command_line_style::unix_style ^ po::command_line_style::allow_guessing;

const char* kGeneralHelp = R"(astromic - flutter of mistuned turbomachinery blade rows

usage: astromic COMMAND [options]

commands:
  run CONFIG [-o DIR] [--set KEY=VALUE]... [--force] [--progress]
             [--threads N]
                      run the analysis a config names; results in DIR
                      (default results/<config name>/); N worker threads
                      (default: the config's `threads`, else all cores)
  check CONFIG [--set KEY=VALUE]...
                      validate a config (and its plugins) without running it
  plugins [--kind KIND] [--json]
                      list the plugins found and where
  describe PLUGIN     a plugin's parameters (name, type, unit, default, range)
  coefficients --aero NAME --mach M --reduced-frequency K --gap-chord S
               --stagger-deg X --ibpa-deg SIGMA --pivot A [--json] [-o DIR]
                      cascade aero coefficients; any number may be a sweep
                      START:STOP:STEP (then a CSV and a plot are written)
  config-reference    every config key, analysis and plugin parameter
                      (markdown; docs/configs.md is its output)
  help [COMMAND]      this text, or a command's options (also COMMAND --help)
  --version           version, git commit and SDK ABI

exit codes: 0 success, 1 the analysis failed (e.g. no convergence),
            2 usage or config error
)";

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
  int threads = 0;  ///< 0: not given
};

// --threads: more threads than this only costs memory (each holds its own
// aero work space) and start-up time; 0 and negative counts are mistakes.
constexpr int kMaxThreads = 1024;

bool threads_option_valid(const po::variables_map& vm, const ConfigOptions& o, const char* name) {
  if (!vm.count("threads")) return true;
  if (o.threads >= 1 && o.threads <= kMaxThreads) return true;
  std::cerr << "astromic " << name << ": --threads " << o.threads
            << " is outside the allowed range 1.." << kMaxThreads
            << " (leave it out for the config's `threads`, else all cores)\n";
  return false;
}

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
    if (!threads_option_valid(vm, o, name)) return false;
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

// The study's name names its results folder (results/NAME), so it must be
// one plain folder name: no path, nothing that climbs out of results/.
void check_study_name(const model::Study& study, const std::vector<std::string>& overrides) {
  const std::string& name = study.name;
  const toml::node* given = study.doc.find("name");
  std::string value;  // as shown in the message: control characters escaped
  for (char c : given && given->is_string() ? given->as_string()->get() : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      value += c == '\n' ? std::string("\\n")
                         : "\\x" + std::string(1, "0123456789abcdef"[(c >> 4) & 0xf]) +
                               std::string(1, "0123456789abcdef"[c & 0xf]);
    else
      value += c;
  }
  std::string problem;
  if (name.empty() || (given && given->is_string() && given->as_string()->get().empty()))
    problem = "is empty";
  else if (name == "." || name == "..")
    problem = "is '" + name + "', which names no folder of its own";
  else if (name.find('/') != std::string::npos)
    problem = "contains '/': it must be a plain folder name, not a path (use -o for a path)";
  else if (name.size() > 200)
    problem = "is longer than 200 characters";
  else if (std::any_of(name.begin(), name.end(),
                       [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    problem = "contains a control character";
  if (problem.empty()) return;
  config::IssueList issues;
  std::string set_argument;
  for (const auto& o : overrides) {
    if (o.compare(0, 5, "name=") == 0) set_argument = o;
  }
  if (!set_argument.empty()) {
    issues.add({"--set " + set_argument, 0, 0}, "name",
               "'" + value + "' " + problem + " (it names the results folder results/NAME)");
  } else if (given) {
    issues.add(study.doc.location("name"), "name",
               "'" + value + "' " + problem + " (it names the results folder results/NAME)");
  } else {
    issues.add({study.doc.file().string(), 0, 0}, "name",
               "the default name, the config file's stem '" + name + "', " + problem +
                   "; set `name` in the config");
  }
  issues.throw_if_any();
}

// Environment variables astromic reads: an unknown value is refused at
// start-up rather than silently ignored.
bool environment_valid() {
  const char* simd = std::getenv("ASTROMIC_SIMD");
  if (!simd || !*simd) return true;
  const std::string value = simd;
  for (const char* allowed : {"avx512", "avx2", "baseline"}) {
    if (value == allowed) return true;
  }
  std::cerr << "astromic: ASTROMIC_SIMD='" << value
            << "' is not one of: avx512, avx2, baseline (unset it for the best instruction set "
               "of this processor)\n";
  return false;
}

}  // namespace

int command_check(const std::vector<std::string>& args) {
  ConfigOptions o;
  if (!parse_config_command(args, o, false, "check")) return kExitUsage;
  try {
    const model::Study study =
        model::load_study(o.config, study_options(o), analyses::analysis_definitions());
    check_study_name(study, o.overrides);
    analyses::check_work_limit(study);
    std::cout << o.config << ": ok (analysis " << study.analysis << ")\n";
    std::cout << "  work: " << analyses::work_summary(study) << "\n";
    for (const auto& use : study.uses) {
      std::cout << "  [" << use.section << "] " << use.record->descriptor.name << " "
                << use.record->descriptor.version << "  (" << use.record->file << ")\n";
    }
    // What the structural plugin derived from its input (e.g. normalised
    // section properties of a blade given in SI).
    if (study.structure) {
      std::string summary = study.structure->summary();
      for (std::size_t start = 0; start < summary.size();) {
        const std::size_t end = std::min(summary.find('\n', start), summary.size());
        std::cout << "    " << summary.substr(start, end - start) << "\n";
        start = end + 1;
      }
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
  std::optional<model::Study> study;
  try {
    study.emplace(model::load_study(o.config, study_options(o), analyses::analysis_definitions()));
    check_study_name(*study, o.overrides);
  } catch (const config::ConfigError& e) {
    print_config_error(e);
    return kExitUsage;
  }
  analyses::RunRequest request;
  request.output_dir = o.output.empty() ? fs::path("results") / study->name : fs::path(o.output);
  request.force = o.force;
  request.progress = o.progress || isatty(STDERR_FILENO);
  request.report_work_units = true;
  request.command_line = command_line;
  request.config_file = o.config;
  try {
    analyses::run_study(*study, request);
  } catch (const results::ResultsDestinationError& e) {
    std::cerr << "astromic run: " << e.what() << "\n";
    return kExitUsage;
  } catch (const analyses::ResultsCommitError& e) {
    std::cerr << "astromic run: " << e.what() << "\n";
    return kExitAnalysisFailed;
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
  std::cout << "results written to " << request.output_dir.string() << "\n";
  return kExitOk;
}

po::options_description plugins_options(std::string& kind_name, bool& json) {
  po::options_description desc("options");
  desc.add_options()("kind", po::value(&kind_name),
                     "structural_model | aero_model | mistuning_pattern | solver")(
      "json", po::bool_switch(&json), "machine-readable output");
  return desc;
}

int command_plugins(const std::vector<std::string>& args) {
  std::string kind_name;
  bool json = false;
  po::options_description desc = plugins_options(kind_name, json);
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
    for (const auto* r : registry.list(kind)) list.push(analyses::plugin_json(*r));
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

const std::vector<std::string>& command_names() {
  static const std::vector<std::string> names = {
      "run", "check", "plugins", "describe", "coefficients", "config-reference", "help"};
  return names;
}

// `astromic help COMMAND` and `astromic COMMAND --help`: usage and options.
int command_help(const std::string& command) {
  ConfigOptions o;
  if (command == "run") {
    std::cout << "usage: astromic run CONFIG [-o DIR] [--set KEY=VALUE]... [--force] [--progress] "
                 "[--threads N]\n\nruns the analysis the config names; results in DIR (default "
                 "results/<config name>/)\n\n"
              << config_options(o, true) << "\nanalyses (the config's `analysis` key):\n";
    for (const auto& a : analyses::analysis_catalog()) {
      std::cout << "  " << a.definition.name << "  " << a.definition.description << "\n";
      for (const auto& p : a.definition.parameters) {
        std::cout << "      [" << a.definition.name << "] " << p.name << " (" << to_string(p.type)
                  << (p.unit.empty() ? "" : ", " + p.unit) << ")  " << p.description << "\n";
      }
    }
    return kExitOk;
  }
  if (command == "check") {
    std::cout << "usage: astromic check CONFIG [--set KEY=VALUE]...\n\nvalidates a config and "
                 "its plugins without running it; prints the plugins used and what the "
                 "structural model derived from its input\n\n"
              << config_options(o, false);
    return kExitOk;
  }
  if (command == "plugins") {
    std::string kind;
    bool json = false;
    std::cout << "usage: astromic plugins [--kind KIND] [--json]\n\nlists the plugins found, "
                 "where, and the files refused (with the reason)\n\n"
              << plugins_options(kind, json);
    return kExitOk;
  }
  if (command == "describe") {
    std::cout << "usage: astromic describe PLUGIN\n\nprints a plugin's parameters (name, type, "
                 "unit, default, range, description)\n";
    return kExitOk;
  }
  if (command == "coefficients") {
    std::cout << "usage: astromic coefficients --aero NAME --mach M --reduced-frequency K "
                 "--gap-chord S --stagger-deg X --ibpa-deg SIGMA --pivot A [--json] [-o DIR]\n\n"
                 "cascade aero coefficients; any number may be a sweep START:STOP:STEP\n\n";
    return command_coefficients({"--help"}, "");
  }
  if (command == "config-reference") {
    std::cout << "usage: astromic config-reference\n\nprints every top-level key, analysis and "
                 "plugin parameter as markdown (docs/configs.md is this output); no options\n";
    return kExitOk;
  }
  if (command == "help") {
    std::cout << "usage: astromic help [COMMAND]\n\nthe general help, or COMMAND's usage and "
                 "options; commands: run, check, plugins, describe, coefficients, "
                 "config-reference, help\n";
    return kExitOk;
  }
  const std::string hint = config::did_you_mean(command, command_names());
  std::cerr << "astromic help: unknown command '" << command << "'"
            << (hint.empty() ? "" : " (did you mean '" + hint + "'?)") << "\n";
  return kExitUsage;
}

int dispatch(int argc, char** argv) {
  if (!environment_valid()) return kExitUsage;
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
    if (!rest.empty()) {
      return command_help(rest[0] == "--help" || rest[0] == "-h" ? "help" : rest[0]);
    }
    std::cout << kGeneralHelp;
    return kExitOk;
  }
  const auto& names = command_names();
  if (std::find(names.begin(), names.end(), command) != names.end() &&
      std::any_of(rest.begin(), rest.end(),
                  [](const std::string& a) { return a == "--help" || a == "-h"; })) {
    return command_help(command);
  }
  if (command == "run") return command_run(rest, command_line);
  if (command == "check") return command_check(rest);
  if (command == "plugins") return command_plugins(rest);
  if (command == "describe") return command_describe(rest);
  if (command == "coefficients") return command_coefficients(rest, command_line);
  if (command == "config-reference") return command_config_reference();
  const std::string hint = config::did_you_mean(command, command_names());
  std::cerr << "astromic: unknown command '" << command << "'"
            << (hint.empty() ? "" : " (did you mean '" + hint + "'?)") << "\n\n"
            << kGeneralHelp;
  return kExitUsage;
}

}  // namespace astromic::cli
