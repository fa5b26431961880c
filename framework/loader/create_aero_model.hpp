// An aero plugin created from parameters given as text: the one path of
// `astromic coefficients` and the Python API.
#pragma once

#include <astromic/aero_model.hpp>
#include <memory>
#include <string>

#include "loader/plugin_registry.hpp"

namespace astromic::plugins {

/// The aero plugin `name` created with its parameters given as TOML text
/// (`key = value` lines, validated against its parameter table;
/// `source_name` names the text in messages, e.g. "--param"). Throws
/// config::ConfigError for bad parameters, std::runtime_error for an
/// unknown plugin.
std::shared_ptr<AeroModel> create_aero_model(const PluginRegistry& registry,
                                             const std::string& name,
                                             const std::string& parameter_toml,
                                             const std::string& source_name);

}  // namespace astromic::plugins
