#include "results/json.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace astromic::results {

using nlohmann::ordered_json;

std::string format_number(double x) {
  if (!std::isfinite(x)) return "null";
  if (x == 0.0) return "0";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}

Json::Json() : value_(std::make_unique<ordered_json>()) {}
Json::Json(std::nullptr_t) : Json() {}
Json::Json(bool b) : value_(std::make_unique<ordered_json>(b)) {}
Json::Json(int i) : value_(std::make_unique<ordered_json>(i)) {}
Json::Json(std::int64_t i) : value_(std::make_unique<ordered_json>(i)) {}
Json::Json(std::size_t i) : value_(std::make_unique<ordered_json>(i)) {}
Json::Json(double x) : value_(std::make_unique<ordered_json>(x)) {}
Json::Json(const char* s) : value_(std::make_unique<ordered_json>(s)) {}
Json::Json(std::string s) : value_(std::make_unique<ordered_json>(std::move(s))) {}
Json::Json(ordered_json value) : value_(std::make_unique<ordered_json>(std::move(value))) {}
Json::Json(const Json& other) : value_(std::make_unique<ordered_json>(*other.value_)) {}
Json::Json(Json&& other) noexcept = default;
Json& Json::operator=(const Json& other) {
  if (this != &other) value_ = std::make_unique<ordered_json>(*other.value_);
  return *this;
}
Json& Json::operator=(Json&& other) noexcept = default;
Json::~Json() = default;

Json Json::object() { return Json(ordered_json::object()); }
Json Json::array() { return Json(ordered_json::array()); }

Json Json::numbers(const std::vector<double>& values) {
  ordered_json a = ordered_json::array();
  for (double v : values) a.push_back(v);
  return Json(std::move(a));
}

void Json::set(const std::string& key, Json value) {
  if (!value_->is_object()) throw std::logic_error("Json::set on a non-object");
  (*value_)[key] = std::move(*value.value_);
}

void Json::push(Json value) {
  if (!value_->is_array()) throw std::logic_error("Json::push on a non-array");
  value_->push_back(std::move(*value.value_));
}

namespace {

void write(std::string& out, const ordered_json& v, int indent, int depth);

void write_scalar(std::string& out, const ordered_json& v) {
  if (v.is_number_float()) {
    out += format_number(v.get<double>());
  } else {
    // Strings escaped by nlohmann; bytes that are not UTF-8 (a path, say)
    // become U+FFFD rather than an exception after the analysis ran.
    out += v.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
  }
}

void write(std::string& out, const ordered_json& v, int indent, int depth) {
  if (!v.is_structured()) {
    write_scalar(out, v);
    return;
  }
  if (v.empty()) {
    out += v.is_array() ? "[]" : "{}";
    return;
  }
  const std::string pad(static_cast<std::size_t>(indent * (depth + 1)), ' ');
  const std::string close_pad(static_cast<std::size_t>(indent * depth), ' ');
  const char* newline = indent > 0 ? "\n" : "";
  if (v.is_array()) {
    const bool scalars =
        std::none_of(v.begin(), v.end(), [](const ordered_json& e) { return e.is_structured(); });
    if (scalars) {  // numbers and short values stay on one line: tables read better
      out += "[";
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) out += ", ";
        write_scalar(out, v[i]);
      }
      out += "]";
      return;
    }
    out += "[";
    out += newline;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out += pad;
      write(out, v[i], indent, depth + 1);
      if (i + 1 < v.size()) out += ",";
      out += newline;
    }
    out += close_pad + "]";
    return;
  }
  out += "{";
  out += newline;
  std::size_t i = 0;
  for (const auto& [key, member] : v.items()) {
    out += pad;
    write_scalar(out, ordered_json(key));
    out += indent > 0 ? ": " : ":";
    write(out, member, indent, depth + 1);
    if (++i < v.size()) out += ",";
    out += newline;
  }
  out += close_pad + "}";
}

}  // namespace

std::string Json::dump(int indent) const {
  std::string out;
  write(out, *value_, indent, 0);
  return out;
}

}  // namespace astromic::results
