// Crashes (SIGSEGV) in its static initialisation, before any entry is
// called: listing plugins must survive it and name this file.
#include <astromic/plugin.hpp>
#include <csignal>

namespace {
struct CrashOnLoad {
  CrashOnLoad() { std::raise(SIGSEGV); }
} crash_on_load;

const astromic::PluginEntry& entry() {
  static const astromic::PluginEntry e{
      {"crash_in_init", astromic::PluginKind::aero_model, "1.0.0", "crashes when loaded", {}},
      nullptr};
  return e;
}
}  // namespace

ASTROMIC_EXPORT_PLUGIN(entry)
