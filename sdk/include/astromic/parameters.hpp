// Parameter tables: every plugin declares its parameters once (name, type,
// unit, default, range, description). The same table drives config
// validation, `astromic describe` and docs/configs.md.
#pragma once

#include <astromic/errors.hpp>
#include <astromic/version.hpp>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace astromic {

enum class ParameterType { boolean, integer, real, string, real_array, string_array };

ASTROMIC_SDK_API const char* to_string(ParameterType type);

using ParameterValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                    std::vector<std::string>>;

/// Human-readable rendering of a value, e.g. `2.5`, `"GJ"`, `[0.1, 0.2]`.
ASTROMIC_SDK_API std::string to_string(const ParameterValue& value);

/// One declared parameter. `name` is a dotted path below the plugin's table
/// ("modes.flap", "blade.sections.eta"). Bounds apply to every element of an
/// array. A parameter without default and with `required` set must be given.
struct ParameterSpec {
  std::string name;
  ParameterType type = ParameterType::real;
  /// SI unit, "1" for nondimensional, "" when meaningless; "path" for a
  /// string naming a file: a relative path is resolved by the framework
  /// against the directory of the config file that sets it.
  std::string unit;
  std::optional<ParameterValue> default_value;
  std::optional<double> minimum;     ///< inclusive lower bound (numbers)
  std::optional<double> maximum;     ///< inclusive upper bound (numbers)
  std::vector<std::string> choices;  ///< allowed strings, empty = any
  std::string description;
  bool required = false;
};

/// The spec of a parameter with no list of choices that need not be given
/// (the common case of a parameter table). The strings are moved in:
/// assigning literals to the std::string members trips a GCC 12 -Wrestrict
/// false positive at -O2 (GCC bug 105329).
inline ParameterSpec parameter_spec(std::string name, ParameterType type, std::string unit,
                                    std::optional<ParameterValue> default_value,
                                    std::optional<double> minimum, std::optional<double> maximum,
                                    std::string description) {
  return ParameterSpec{
      std::move(name),        type, std::move(unit), std::move(default_value), minimum, maximum, {},
      std::move(description), false};
}

/// Validated values handed to a plugin's factory: every declared parameter
/// with a default is present. Getters throw ParameterError naming the key.
class ASTROMIC_SDK_API ParameterSet {
 public:
  void set(const std::string& name, ParameterValue value);
  bool has(const std::string& name) const;

  bool get_bool(const std::string& name) const;
  std::int64_t get_int(const std::string& name) const;
  double get_real(const std::string& name) const;  ///< integers convert
  const std::string& get_string(const std::string& name) const;
  std::vector<double> get_real_array(const std::string& name) const;
  const std::vector<std::string>& get_string_array(const std::string& name) const;

  const std::map<std::string, ParameterValue>& values() const { return values_; }

  /// Parameters whose name starts with `prefix + "."`, prefix stripped.
  ParameterSet subset(const std::string& prefix) const;

 private:
  const ParameterValue& find(const std::string& name) const;
  std::map<std::string, ParameterValue> values_;
};

}  // namespace astromic
