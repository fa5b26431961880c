#include "analyses/run_study.hpp"

#include <unistd.h>

#include <algorithm>
#include <astromic/version.hpp>
#include <ctime>
#include <exception>
#include <iostream>
#include <optional>

#include "build_info.hpp"
#include "config/input_file.hpp"
#include "model/distributed.hpp"
#include "results/sha256.hpp"

namespace astromic::analyses {

namespace fs = std::filesystem;

namespace {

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

// The hash of a config file for the manifest, read with the same limits as
// the config itself (it may have been replaced while the analysis ran).
std::string input_sha256(const fs::path& file) {
  try {
    return results::sha256_hex(config::read_input_file(file));
  } catch (const config::InputFileError& e) {
    return std::string("unreadable: ") + e.what();
  }
}

results::Json manifest_json(const model::Study& study, const RunRequest& request,
                            std::chrono::system_clock::time_point start,
                            const std::string& resolved_toml) {
  results::Json manifest = results::ResultsWriter::manifest_header();
  manifest.set("astromic_version", ASTROMIC_VERSION);
  manifest.set("git_commit", ASTROMIC_GIT_COMMIT);
  manifest.set("sdk_abi_version", ASTROMIC_SDK_ABI_VERSION);
  manifest.set("command_line", request.command_line);
  results::Json configs = results::Json::array();
  for (const auto& file : study.doc.files_read()) {
    results::Json c = results::Json::object();
    c.set("file", fs::weakly_canonical(file).string());
    c.set("sha256", input_sha256(file));
    configs.push(std::move(c));
  }
  manifest.set("config_files", std::move(configs));
  if (!request.config_file.empty())
    manifest.set("config_sha256", input_sha256(request.config_file));
  // The config as run (after --set and includes): config.resolved.toml.
  manifest.set("effective_config_sha256", results::sha256_hex(resolved_toml));
  results::Json plugin_list = results::Json::array();
  for (const auto& use : study.uses) {
    results::Json p = plugin_json(*use.record);
    p.set("section", use.section);
    plugin_list.push(std::move(p));
  }
  manifest.set("plugins", std::move(plugin_list));
  manifest.set("threads", study.threads);
  manifest.set("mpi_ranks", model::world_size());
  manifest.set("start_time_utc", iso_time_utc(start));
  manifest.set("end_time_utc", iso_time_utc(std::chrono::system_clock::now()));
  manifest.set("host", host_name());
  return manifest;
}

// The number of values of a sweep axis: the explicit list when it is given,
// else the range's point count (0 when neither applies).
long long axis_size(const ParameterSet& p, const std::string& list_key,
                    const std::string& points_key) {
  if (p.has(list_key) && !p.get_real_array(list_key).empty())
    return static_cast<long long>(p.get_real_array(list_key).size());
  return p.has(points_key) ? static_cast<long long>(p.get_int(points_key)) : 0;
}

long long int_or(const ParameterSet& p, const std::string& key, long long fallback) {
  return p.has(key) ? static_cast<long long>(p.get_int(key)) : fallback;
}

}  // namespace

WorkEstimate estimate_work(const model::Study& study) {
  const ParameterSet& p = study.analysis_parameters;
  WorkEstimate w;
  const std::string& a = study.analysis;
  if (a == "campbell") {
    w.units = std::max(1LL, int_or(p, "points", 1));
    w.description = std::to_string(w.units) + " rotor speeds, an in-vacuo modal solve each";
    w.key = "points";
  } else if (a == "flutter_boundary") {
    const bool over_speed = p.has("sweep") && p.get_string("sweep") == "rotor_speed";
    const long long lines =
        std::max(1LL, over_speed ? axis_size(p, "axial_mach", "axial_mach_points")
                                 : axis_size(p, "rotor_speed_rad_s", "rotor_speed_points"));
    const long long scan = std::max(1LL, int_or(p, "scan_points", 1));
    w.units = lines * scan;
    w.description = std::to_string(lines) + (lines == 1 ? " boundary line" : " boundary lines") +
                    " x " + std::to_string(scan) +
                    " scan points (stability solves; refinement and bisection add to them)";
    w.key = "scan_points";
    if (p.has("stability_map") && p.get_bool("stability_map")) {
      const long long speeds = axis_size(p, "map_rotor_speed_rad_s", "map_rotor_speed_points");
      const long long machs = axis_size(p, "map_axial_mach", "map_axial_mach_points");
      w.units += speeds * machs;
      w.description += ", then a stability map of " + std::to_string(speeds) + " x " +
                       std::to_string(machs) + " solves";
    }
  } else if (a == "section_comparison") {
    const long long stations =
        p.has("span_stations") ? static_cast<long long>(p.get_real_array("span_stations").size())
                               : 0;
    w.units = 1 + stations;
    w.description = "the beam and " + std::to_string(stations) + " typical sections";
    w.key = "span_stations";
  } else if (a == "mistuning_design") {
    const long long points =
        1 + (p.has("extra_operating_points")
                 ? static_cast<long long>(p.get_real_array("extra_operating_points").size() / 2)
                 : 0);
    const long long starts = 1 + int_or(p, "random_starts", 0);
    const long long evaluations = int_or(p, "max_evaluations", 1);
    w.units = points * starts * evaluations;
    w.description = "at most " + std::to_string(starts) + " starts x " +
                    std::to_string(evaluations) + " evaluations x " + std::to_string(points) +
                    " operating points";
    w.key = "max_evaluations";
  } else if (a == "mistuning_statistics") {
    const long long samples = int_or(p, "samples", 1);
    const long long spreads =
        p.has("spreads") ? static_cast<long long>(p.get_real_array("spreads").size()) : 1;
    const long long patterns =
        p.has("intentional") ? static_cast<long long>(p.get_string_array("intentional").size()) : 1;
    const long long points =
        std::max(1LL, p.has("rotor_speeds_rad_s")
                          ? static_cast<long long>(p.get_real_array("rotor_speeds_rad_s").size())
                          : 1LL);
    w.units = samples * spreads * patterns * points + int_or(p, "verify_samples", 0);
    w.description = std::to_string(samples) + " samples x " + std::to_string(spreads) +
                    " spreads x " + std::to_string(patterns) + " patterns x " +
                    std::to_string(points) + " operating points";
    w.key = "samples";
  } else {
    w.units = 1;
    w.description = "one solve";
  }
  return w;
}

long long max_work_units(const model::Study& study) {
  const toml::node* node = study.doc.find(kMaxWorkUnitsKey);
  if (node && node->is_integer()) return node->as_integer()->get();
  return kDefaultMaxWorkUnits;
}

void check_work_limit(const model::Study& study) {
  const WorkEstimate w = estimate_work(study);
  const long long limit = max_work_units(study);
  if (w.units <= limit) return;
  const std::string key = study.analysis + "." + w.key;
  const bool given = !w.key.empty() && study.doc.find(key);
  config::IssueList issues;
  issues.add(given ? study.doc.location(key) : study.doc.location(study.analysis),
             given ? key : study.analysis,
             "the study is " + std::to_string(w.units) + " work units (" + w.description +
                 "), more than max_work_units = " + std::to_string(limit) +
                 "; make it smaller, or raise the limit (top-level `max_work_units = N` or "
                 "--set max_work_units=N) if you mean it");
  issues.throw_if_any();
}

std::string work_summary(const model::Study& study) {
  const WorkEstimate w = estimate_work(study);
  return std::to_string(w.units) + (w.units == 1 ? " work unit" : " work units") + " (" +
         w.description + "), on " + std::to_string(study.threads) +
         (study.threads == 1 ? " thread" : " threads") +
         "; limit max_work_units = " + std::to_string(max_work_units(study));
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

void run_study(model::Study& study, const RunRequest& request) {
  const auto start = std::chrono::system_clock::now();
  check_work_limit(study);  // before anything is created or computed
  std::vector<fs::path> config_files;
  for (const auto& file : study.doc.files_read()) config_files.emplace_back(file);
  // With MPI only rank 0 writes the results folder; the other ranks compute
  // their share into a private scratch folder that is never committed. All
  // ranks learn whether rank 0 may write before any work starts.
  const bool writes = model::world_rank() == 0;
  std::optional<results::ResultsWriter> writer;
  std::exception_ptr refused;
  try {
    if (writes) {
      writer.emplace(request.output_dir, request.force, config_files);
    } else {
      writer.emplace(
          fs::temp_directory_path() / ("astromic-rank-" + std::to_string(model::world_rank()) +
                                       "-" + std::to_string(::getpid())),
          true);
    }
  } catch (const results::ResultsDestinationError&) {
    refused = std::current_exception();
  }
  if (!model::broadcast_flag(!refused)) {
    if (refused) std::rethrow_exception(refused);
    throw results::ResultsDestinationError("rank 0 cannot write the results folder");
  }
  const Progress progress(request.progress);
  const AnalysisEntry* analysis = find_analysis(study.analysis);
  if (!analysis) throw std::logic_error("no analysis named '" + study.analysis + "'");
  results::Json results = results::Json::object();
  results.set("schema_version", kResultsSchemaVersion);
  results.set("name", study.name);
  results.set("analysis", study.analysis);
  const std::string resolved_toml = study.resolved_toml();
  writer->write_text("config.resolved.toml", resolved_toml);
  AnalysisRun run{study, *writer, results, progress};
  progress.report("running " + study.analysis + " for " + study.name);
  if (request.report_work_units)
    std::cerr << "astromic run: " << study.analysis << ": " << work_summary(study) << "\n";
  analysis->run(run);
  writer->write_text("results.json", results.dump() + "\n");
  writer->write_manifest(manifest_json(study, request, start, resolved_toml));
  if (!writes) return;  // the scratch folder goes with the writer
  try {
    writer->commit();
  } catch (const std::exception& e) {
    throw ResultsCommitError("the results could not be moved into " + request.output_dir.string() +
                             ": " + e.what());
  }
}

}  // namespace astromic::analyses
