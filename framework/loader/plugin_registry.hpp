// Finds plugins (built in, or shared libraries loaded with Boost.DLL),
// checks their ABI handshake and creates their objects. An object created
// from a shared library keeps that library loaded for as long as it lives.
//
// Listing a folder runs none of its libraries' code in this process: each
// library is loaded in a child process (fork) that sends back its handshake
// and descriptor through a pipe. A library whose code crashes, ends the
// process or hangs (past a timeout) while loading is refused, naming the
// file; the others are listed from what their child sent. A library is
// loaded into this process only when one of its plugins' objects is created.
#pragma once

#include <astromic/plugin.hpp>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace boost::dll {
class shared_library;
}

namespace astromic::plugins {

struct PluginRecord {
  PluginDescriptor descriptor;
  /// Null for a library plugin until its library is loaded into this
  /// process (PluginRegistry::create does that on first use).
  mutable PluginFactory create = nullptr;
  std::string file;    ///< "built-in" for statically linked plugins
  std::string sha256;  ///< of the library file; "" for built-ins
  mutable std::shared_ptr<boost::dll::shared_library> library;
};

struct RejectedPlugin {
  std::string file;
  std::string reason;
};

/// A plugin was asked for by a name that is not there, or is of another kind.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a library must look like before any of its code runs; "" when it
/// matches `host`, else a list of the differences.
std::string compare_abi(const PluginAbi& plugin, const PluginAbi& host);

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(PluginRegistry&&) noexcept;
  PluginRegistry& operator=(PluginRegistry&&) noexcept;

  void add_builtin(const PluginEntry& entry);
  /// Lists every shared library (*.so) in `dir`, each read in a child
  /// process. Libraries that are not astromic plugins, fail the handshake,
  /// or crash, exit or hang while loading are recorded in rejected(); an
  /// entry that cannot be read (a symlink loop) is skipped with a warning.
  void scan_directory(const std::filesystem::path& dir);
  /// Lists one library (as scan_directory); returns the reason it was
  /// refused, or "".
  std::string load_library(const std::filesystem::path& file);
  /// How long a library may take to load in its child process.
  void set_probe_timeout(std::chrono::milliseconds timeout) { probe_timeout_ = timeout; }

  const std::vector<std::string>& searched_directories() const { return searched_; }
  const std::vector<RejectedPlugin>& rejected() const { return rejected_; }
  /// Folder entries skipped and libraries refused for crashing, exiting or
  /// hanging, one line each (make_registry prints them on stderr).
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::vector<const PluginRecord*> list(std::optional<PluginKind> kind = std::nullopt) const;
  const PluginRecord* find(const std::string& name) const;
  /// Throws PluginError naming every folder searched and the plugins found.
  const PluginRecord& require(const std::string& name, PluginKind kind) const;

  /// Creates the plugin's object, loading its library on first use; its
  /// deleter holds the library. ParameterError from the factory passes
  /// through; anything else thrown becomes PluginError naming the plugin.
  std::shared_ptr<Plugin> create(const PluginRecord& record, const ParameterSet& parameters) const;

  template <class Interface>
  std::shared_ptr<Interface> create_as(const PluginRecord& record,
                                       const ParameterSet& parameters) const {
    return std::static_pointer_cast<Interface>(create(record, parameters));
  }

 private:
  void probe_and_add(const std::vector<std::filesystem::path>& files);
  void load_into_process(const PluginRecord& record) const;

  std::vector<std::unique_ptr<PluginRecord>> records_;
  std::vector<RejectedPlugin> rejected_;
  std::vector<std::string> searched_;
  std::vector<std::string> warnings_;
  std::chrono::milliseconds probe_timeout_{10000};
};

/// Folders searched, in order: `config_paths` (already absolute), every
/// folder in ASTROMIC_PLUGIN_PATH, the build's plugin folder and the
/// install's (both found relative to the running executable).
std::vector<std::filesystem::path> plugin_search_path(const std::vector<std::string>& config_paths);

/// Registry with every folder of plugin_search_path() scanned; its
/// warnings() are printed on stderr.
PluginRegistry make_registry(const std::vector<std::string>& config_paths);

}  // namespace astromic::plugins
