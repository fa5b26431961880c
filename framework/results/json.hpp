// The JSON of results.json, manifest.json and `--json` output: a value held
// by nlohmann::ordered_json (keys stay in insertion order) and written in
// one fixed layout, so the same run gives the same bytes:
// - objects one key per line, indented by 2;
// - arrays of scalars on one line, "[1, 2.5, \"a\"]"; other arrays one
//   element per line;
// - numbers in the shortest form that reads back as the same double
//   (std::to_chars), integers exactly, -0 as 0, NaN and infinity as null
//   (an analysis that has no value writes null and says why).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace astromic::results {

class Json {
 public:
  Json();  ///< null
  Json(std::nullptr_t);
  Json(bool b);
  Json(int i);
  Json(std::int64_t i);
  Json(std::size_t i);
  Json(double x);
  Json(const char* s);
  Json(std::string s);
  /// Any value already parsed or built with nlohmann::ordered_json.
  explicit Json(nlohmann::ordered_json value);
  Json(const Json& other);
  Json(Json&& other) noexcept;  ///< leaves `other` fit only to be destroyed or assigned
  Json& operator=(const Json& other);
  Json& operator=(Json&& other) noexcept;
  ~Json();

  static Json object();
  static Json array();
  static Json numbers(const std::vector<double>& values);

  /// Object: sets (or replaces, in place) a member. Otherwise std::logic_error.
  void set(const std::string& key, Json value);
  /// Array: appends. Otherwise std::logic_error.
  void push(Json value);

  const nlohmann::ordered_json& value() const { return *value_; }
  /// The layout above; indent 0 writes everything on one line.
  std::string dump(int indent = 2) const;

 private:
  // Behind a pointer so that only json.cpp (and code that uses value())
  // compiles nlohmann's header, which costs seconds per file.
  std::unique_ptr<nlohmann::ordered_json> value_;
};

/// Shortest decimal that reads back as the same double; -0 as "0"; NaN and
/// infinity as "null". Also used for numbers in CSV files and messages.
std::string format_number(double x);

}  // namespace astromic::results
