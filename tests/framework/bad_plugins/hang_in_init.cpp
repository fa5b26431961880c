// Never returns from its static initialisation: listing plugins must give
// up on it after the probe timeout.
#include <astromic/plugin.hpp>
#include <chrono>
#include <thread>

namespace {
struct HangOnLoad {
  HangOnLoad() {
    while (true) std::this_thread::sleep_for(std::chrono::seconds(1));
  }
} hang_on_load;

const astromic::PluginEntry& entry() {
  static const astromic::PluginEntry e{
      {"hang_in_init", astromic::PluginKind::aero_model, "1.0.0", "hangs when loaded", {}},
      nullptr};
  return e;
}
}  // namespace

ASTROMIC_EXPORT_PLUGIN(entry)
