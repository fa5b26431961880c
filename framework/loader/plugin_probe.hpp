// Reading a plugin library without running its code in this process: the
// library is loaded in a child process (fork), which checks the handshake,
// calls the entry function and sends the descriptor back through a pipe.
// A child that crashes, ends early or outlives the timeout marks its library
// refused; this process is never affected.
#pragma once

#include <astromic/plugin.hpp>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace astromic::plugins {

struct ProbeResult {
  std::filesystem::path file;
  std::string reason;    ///< why the library is refused; "" when accepted
  bool hostile = false;  ///< refused because it crashed, exited or hung
  PluginDescriptor descriptor;
};

/// Probes every file at once, each in its own child; results in file order.
std::vector<ProbeResult> probe_libraries(const std::vector<std::filesystem::path>& files,
                                         std::chrono::milliseconds timeout);

/// The descriptor as bytes and back (the pipe's format; exposed for tests).
std::string encode_descriptor(const PluginDescriptor& descriptor);
bool decode_descriptor(const std::string& bytes, PluginDescriptor& descriptor);

}  // namespace astromic::plugins
