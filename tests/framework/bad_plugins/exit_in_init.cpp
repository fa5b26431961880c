// Ends the process (exit status 0) in its static initialisation: a host that
// loads it in-process would stop, silently "successfully".
#include <astromic/plugin.hpp>
#include <cstdlib>

namespace {
struct ExitOnLoad {
  ExitOnLoad() { std::exit(0); }
} exit_on_load;

const astromic::PluginEntry& entry() {
  static const astromic::PluginEntry e{
      {"exit_in_init", astromic::PluginKind::aero_model, "1.0.0", "exits when loaded", {}},
      nullptr};
  return e;
}
}  // namespace

ASTROMIC_EXPORT_PLUGIN(entry)
