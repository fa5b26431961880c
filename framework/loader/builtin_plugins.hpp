// Plugins linked statically into a binary (tests; no library loading).
#pragma once

#include <astromic/plugin.hpp>
#include <vector>

namespace astromic::plugins {

std::vector<const PluginEntry*> builtin_plugin_entries();

}  // namespace astromic::plugins
