#include "loader/plugin_registry.hpp"

#include <algorithm>
#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>

#include "loader/plugin_probe.hpp"
#include "results/sha256.hpp"

namespace astromic::plugins {

namespace fs = std::filesystem;

std::string compare_abi(const PluginAbi& plugin, const PluginAbi& host) {
  std::string diff;
  auto add = [&](const std::string& what) { diff += (diff.empty() ? "" : "; ") + what; };
  if (plugin.abi_version != host.abi_version) {
    add("SDK ABI version " + std::to_string(plugin.abi_version) + " (host " +
        std::to_string(host.abi_version) + ")");
    return diff;  // other fields may not even exist in that layout
  }
  if (plugin.eigen_max_align_bytes != host.eigen_max_align_bytes) {
    add("EIGEN_MAX_ALIGN_BYTES " + std::to_string(plugin.eigen_max_align_bytes) + " (host " +
        std::to_string(host.eigen_max_align_bytes) +
        "; build both without CPU-specific flags such as -march=native)");
  }
  if (plugin.sizeof_matrixxcd != host.sizeof_matrixxcd ||
      plugin.sizeof_string != host.sizeof_string) {
    add("layout of Eigen/std types differs");
  }
  if (std::strncmp(plugin.compiler, host.compiler, sizeof(host.compiler)) != 0) {
    add(std::string("compiler '") + std::string(plugin.compiler, strnlen(plugin.compiler, 64)) +
        "' (host '" + host.compiler + "')");
  }
  return diff;
}

PluginRegistry::PluginRegistry() = default;
PluginRegistry::~PluginRegistry() = default;
PluginRegistry::PluginRegistry(PluginRegistry&&) noexcept = default;
PluginRegistry& PluginRegistry::operator=(PluginRegistry&&) noexcept = default;

void PluginRegistry::add_builtin(const PluginEntry& entry) {
  if (find(entry.descriptor.name)) return;
  auto record = std::make_unique<PluginRecord>();
  record->descriptor = entry.descriptor;
  record->create = entry.create;
  record->file = "built-in";
  records_.push_back(std::move(record));
}

namespace {

// The exports, read from the file without running any of its code.
std::string check_exports(const fs::path& file) {
  try {
    boost::dll::library_info info(file);
    const auto symbols = info.symbols();
    for (const char* needed : {"astromic_plugin_abi", "astromic_plugin_entry"}) {
      if (std::find(symbols.begin(), symbols.end(), needed) == symbols.end()) {
        return std::string("not an astromic plugin: it exports no '") + needed +
               "' (use ASTROMIC_EXPORT_PLUGIN)";
      }
    }
  } catch (const std::exception& e) {
    return std::string("not a readable shared library: ") + e.what();
  }
  return "";
}

std::string canonical_or_given(const fs::path& file) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(file, ec);
  return ec ? file.string() : canonical.string();
}

std::mutex& load_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void PluginRegistry::probe_and_add(const std::vector<fs::path>& files) {
  std::vector<fs::path> candidates;
  for (const auto& file : files) {
    if (std::string reason = check_exports(file); !reason.empty()) {
      rejected_.push_back({file.string(), reason});
    } else {
      candidates.push_back(file);
    }
  }
  for (ProbeResult& probe : probe_libraries(candidates, probe_timeout_)) {
    std::string reason = probe.reason;
    if (reason.empty()) {
      if (const PluginRecord* existing = find(probe.descriptor.name)) {
        reason = "plugin '" + probe.descriptor.name + "' is already provided by " + existing->file;
      }
    }
    if (!reason.empty()) {
      rejected_.push_back({probe.file.string(), reason});
      if (probe.hostile)
        warnings_.push_back("plugin library " + probe.file.string() + ": " + reason);
      continue;
    }
    auto record = std::make_unique<PluginRecord>();
    record->descriptor = std::move(probe.descriptor);
    record->file = canonical_or_given(probe.file);
    record->sha256 = results::sha256_file(probe.file);
    records_.push_back(std::move(record));
  }
}

std::string PluginRegistry::load_library(const fs::path& file) {
  const std::size_t before = rejected_.size();
  probe_and_add({file});
  return rejected_.size() > before ? rejected_.back().reason : std::string();
}

// Only now does the library's code run in this process: its child ran the
// same steps, so a failure here means the library behaves differently the
// second time.
void PluginRegistry::load_into_process(const PluginRecord& record) const {
  std::lock_guard lock(load_mutex());
  if (record.create) return;
  const std::string where = "plugin '" + record.descriptor.name + "' (" + record.file + ")";
  auto library = std::make_shared<boost::dll::shared_library>();
  try {
    library->load(record.file, boost::dll::load_mode::rtld_local | boost::dll::load_mode::rtld_now);
  } catch (const std::exception& e) {
    throw PluginError(where + " cannot be loaded: " + e.what());
  }
  const auto& abi = library->get<const PluginAbi>("astromic_plugin_abi");
  if (std::string diff = compare_abi(abi, current_abi()); !diff.empty()) {
    throw PluginError(where + ": ABI mismatch: " + diff);
  }
  const PluginEntry* entry = nullptr;
  try {
    entry = library->get<const PluginEntry*()>("astromic_plugin_entry")();
  } catch (...) {
    throw PluginError(where + ": its entry function threw");
  }
  if (!entry || !entry->create || entry->descriptor.name != record.descriptor.name ||
      entry->descriptor.kind != record.descriptor.kind) {
    throw PluginError(where + ": its entry differs from what it declared when listed");
  }
  record.library = std::move(library);
  record.create = entry->create;
}

void PluginRegistry::scan_directory(const fs::path& dir) {
  searched_.push_back(dir.string());
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    // A folder that does not exist is normal (the install's, in a build).
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
      warnings_.push_back("plugin folder " + dir.string() + ": " + ec.message() + "; skipped");
    return;
  }
  std::vector<fs::path> files;
  fs::directory_iterator it(dir, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    std::error_code entry_ec;
    const bool regular = it->is_regular_file(entry_ec);
    if (entry_ec) {
      // E.g. a symlink loop: that entry only, never the whole command.
      warnings_.push_back("plugin folder entry " + it->path().string() + ": " + entry_ec.message() +
                          "; skipped");
      continue;
    }
    if (regular && it->path().extension() == ".so") files.push_back(it->path());
  }
  if (ec) warnings_.push_back("plugin folder " + dir.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());  // deterministic precedence
  probe_and_add(files);
}

std::vector<const PluginRecord*> PluginRegistry::list(std::optional<PluginKind> kind) const {
  std::vector<const PluginRecord*> out;
  for (const auto& r : records_) {
    if (!kind || r->descriptor.kind == *kind) out.push_back(r.get());
  }
  std::sort(out.begin(), out.end(), [](const PluginRecord* a, const PluginRecord* b) {
    return a->descriptor.name < b->descriptor.name;
  });
  return out;
}

const PluginRecord* PluginRegistry::find(const std::string& name) const {
  for (const auto& r : records_) {
    if (r->descriptor.name == name) return r.get();
  }
  return nullptr;
}

const PluginRecord& PluginRegistry::require(const std::string& name, PluginKind kind) const {
  if (const PluginRecord* record = find(name)) {
    if (record->descriptor.kind != kind) {
      throw PluginError("plugin '" + name + "' is a " + to_string(record->descriptor.kind) +
                        ", not a " + to_string(kind) + " (" + record->file + ")");
    }
    return *record;
  }
  std::string message = "no " + std::string(to_string(kind)) + " plugin named '" + name + "'.";
  message += "\n  folders searched:";
  for (const auto& dir : searched_) message += "\n    " + dir;
  if (searched_.empty()) message += " (none)";
  message += "\n  " + std::string(to_string(kind)) + " plugins found:";
  bool any = false;
  for (const PluginRecord* r : list(kind)) {
    message += "\n    " + r->descriptor.name + "  (" + r->file + ")";
    any = true;
  }
  if (!any) message += " none";
  for (const auto& rejected : rejected_) {
    message += "\n  refused: " + rejected.file + ": " + rejected.reason;
  }
  throw PluginError(message);
}

std::shared_ptr<Plugin> PluginRegistry::create(const PluginRecord& record,
                                               const ParameterSet& parameters) const {
  if (!record.create) load_into_process(record);
  Plugin* raw = nullptr;
  try {
    raw = record.create(parameters);
  } catch (const ParameterError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError("plugin '" + record.descriptor.name +
                      "' failed to create its object: " + e.what());
  } catch (...) {
    throw PluginError("plugin '" + record.descriptor.name +
                      "' failed to create its object (non-standard exception)");
  }
  if (!raw) throw PluginError("plugin '" + record.descriptor.name + "' returned no object");
  // The deleter is host code; capturing the library keeps the plugin's code
  // mapped until the object (and its vtable) are gone.
  std::shared_ptr<Plugin> object(raw, [library = record.library](Plugin* p) { delete p; });
  if (object->kind() != record.descriptor.kind) {
    throw PluginError("plugin '" + record.descriptor.name + "' declares kind " +
                      to_string(record.descriptor.kind) + " but created a " +
                      to_string(object->kind()));
  }
  return object;
}

std::vector<fs::path> plugin_search_path(const std::vector<std::string>& config_paths) {
  std::vector<fs::path> dirs;
  for (const auto& p : config_paths) dirs.emplace_back(p);
  if (const char* env = std::getenv("ASTROMIC_PLUGIN_PATH")) {
    std::string value = env;
    std::size_t start = 0;
    while (start <= value.size()) {
      const auto colon = value.find(':', start);
      const std::string part =
          value.substr(start, colon == std::string::npos ? colon : colon - start);
      if (!part.empty()) dirs.emplace_back(part);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  const fs::path exe_dir = boost::dll::program_location().parent_path().string();
  dirs.push_back(canonical_or_given(exe_dir / ".." / "plugins"));
  dirs.push_back(canonical_or_given(exe_dir / ".." / "lib" / "astromic" / "plugins"));
  return dirs;
}

PluginRegistry make_registry(const std::vector<std::string>& config_paths) {
  PluginRegistry registry;
  std::vector<fs::path> seen;
  for (const auto& dir : plugin_search_path(config_paths)) {
    if (std::find(seen.begin(), seen.end(), dir) != seen.end()) continue;
    seen.push_back(dir);
    registry.scan_directory(dir);
  }
  for (const auto& line : registry.warnings()) std::cerr << "astromic: warning: " << line << "\n";
  return registry;
}

}  // namespace astromic::plugins
