#include "loader/create_aero_model.hpp"

#include "config/config_document.hpp"

namespace astromic::plugins {

std::shared_ptr<AeroModel> create_aero_model(const PluginRegistry& registry,
                                             const std::string& name,
                                             const std::string& parameter_toml,
                                             const std::string& source_name) {
  const PluginRecord& record = registry.require(name, PluginKind::aero_model);
  const auto doc = config::ConfigDocument::parse(parameter_toml, source_name);
  config::IssueList issues;
  const ParameterSet values =
      config::validate_section(doc, "", record.descriptor.parameters, {}, issues);
  issues.throw_if_any();
  return registry.create_as<AeroModel>(record, values);
}

}  // namespace astromic::plugins
