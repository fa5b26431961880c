#include "analyses/run_study.hpp"

#include <unistd.h>

#include <astromic/version.hpp>
#include <ctime>
#include <optional>

#include "build_info.hpp"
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

results::Json manifest_json(const model::Study& study, const RunRequest& request,
                            std::chrono::system_clock::time_point start) {
  results::Json manifest = results::Json::object();
  manifest.set("astromic_version", ASTROMIC_VERSION);
  manifest.set("git_commit", ASTROMIC_GIT_COMMIT);
  manifest.set("sdk_abi_version", ASTROMIC_SDK_ABI_VERSION);
  manifest.set("command_line", request.command_line);
  results::Json configs = results::Json::array();
  for (const auto& file : study.doc.files_read()) {
    results::Json c = results::Json::object();
    c.set("file", fs::weakly_canonical(file).string());
    c.set("sha256", results::sha256_file(file));
    configs.push(std::move(c));
  }
  manifest.set("config_files", std::move(configs));
  if (!request.config_file.empty())
    manifest.set("config_sha256", results::sha256_file(request.config_file));
  results::Json plugin_list = results::Json::array();
  for (const auto& use : study.uses) {
    results::Json p = plugin_json(*use.record);
    p.set("section", use.section);
    plugin_list.push(std::move(p));
  }
  manifest.set("plugins", std::move(plugin_list));
  manifest.set("threads", study.threads);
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
  results::ResultsWriter writer(request.output_dir, request.force);
  const Progress progress(request.progress);
  const AnalysisEntry* analysis = find_analysis(study.analysis);
  if (!analysis) throw std::logic_error("no analysis named '" + study.analysis + "'");
  results::Json results = results::Json::object();
  results.set("name", study.name);
  results.set("analysis", study.analysis);
  writer.write_text("config.resolved.toml", study.resolved_toml());
  AnalysisRun run{study, writer, results, progress};
  progress.report("running " + study.analysis + " for " + study.name);
  analysis->run(run);
  writer.write_text("results.json", results.dump() + "\n");
  writer.write_text("manifest.json", manifest_json(study, request, start).dump() + "\n");
  writer.commit();
}

}  // namespace astromic::analyses
