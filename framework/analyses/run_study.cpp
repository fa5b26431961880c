#include "analyses/run_study.hpp"

#include <unistd.h>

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

// A sweep can run for hours: say before it starts how much work it is.
void report_work_units(const model::Study& study) {
  const ParameterSet& p = study.analysis_parameters;
  const auto count = [&](const std::string& list_key, const std::string& points_key) {
    if (p.has(list_key)) return static_cast<long>(p.get_real_array(list_key).size());
    return p.has(points_key) ? static_cast<long>(p.get_int(points_key)) : 0L;
  };
  std::string work;
  if (study.analysis == "campbell" && p.has("points")) {
    work = std::to_string(p.get_int("points")) + " rotor speeds";
  } else if (study.analysis == "flutter_boundary" && p.has("scan_points")) {
    const bool over_speed = p.has("sweep") && p.get_string("sweep") == "rotor_speed";
    const long points = over_speed ? count("axial_mach", "axial_mach_points")
                                   : count("rotor_speed_rad_s", "rotor_speed_points");
    work = std::to_string(points) + (points == 1 ? " boundary point" : " boundary points") +
           ", each a scan of " + std::to_string(p.get_int("scan_points")) +
           " stability solves and a bisection";
    if (p.has("stability_map") && p.get_bool("stability_map")) {
      const long speeds = count("map_rotor_speed_rad_s", "map_rotor_speed_points");
      const long machs = count("map_axial_mach", "map_axial_mach_points");
      work += ", then a stability map of " + std::to_string(speeds) + " x " +
              std::to_string(machs) + " = " + std::to_string(speeds * machs) + " solves";
    }
  }
  if (work.empty()) return;
  std::cerr << "astromic run: " << study.analysis << ": " << work << ", on " << study.threads
            << " thread" << (study.threads == 1 ? "" : "s") << "\n";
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

}  // namespace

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
  if (request.report_work_units) report_work_units(study);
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
