#include <algorithm>
#include <astromic/errors.hpp>
#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>

#include "mistuning_common.hpp"

namespace astromic::mistuning {

namespace {

std::string trim(const std::string& s) {
  std::size_t begin = 0, end = s.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(s[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(s[end - 1]))) --end;
  return s.substr(begin, end - begin);
}

// Locale-independent and strict: the whole field must be the number.
bool parse_number(const std::string& field, double& value) {
  const std::string t = trim(field);
  if (t.empty()) return false;
  const char* first = t.data();
  if (*first == '+') ++first;  // from_chars refuses a leading '+'
  const auto [ptr, ec] = std::from_chars(first, t.data() + t.size(), value);
  return ec == std::errc() && ptr == t.data() + t.size();
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

}  // namespace

std::vector<double> read_scale_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError("csv_file", "cannot open csv_file '" + path + "'");
  std::vector<double> scales;
  std::string line;
  int line_number = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::vector<std::string> fields = split_fields(t);
    const auto where = [&]() {
      std::ostringstream w;
      w << "csv_file '" << path << "', line " << line_number << " (blade row " << scales.size()
        << ")";
      return w.str();
    };
    double first = 0.0;
    if (header_allowed && !parse_number(fields.front(), first)) {
      header_allowed = false;  // a header line: skip it, once
      continue;
    }
    header_allowed = false;
    if (fields.size() != 1 && fields.size() != 2) {
      throw ParameterError("csv_file", where() + ": expected 'scale' or 'blade,scale', got " +
                                           std::to_string(fields.size()) + " fields");
    }
    double scale = 0.0;
    if (!parse_number(fields.back(), scale)) {
      throw ParameterError("csv_file", where() + ": '" + trim(fields.back()) + "' is not a number");
    }
    if (fields.size() == 2) {
      double blade = 0.0;
      if (!parse_number(fields.front(), blade) || blade != static_cast<double>(scales.size())) {
        throw ParameterError("csv_file", where() + ": blade index '" + trim(fields.front()) +
                                             "' should be " + std::to_string(scales.size()) +
                                             " (rows in blade order, counted from 0)");
      }
    }
    if (!(scale > 0.0) || !std::isfinite(scale)) {
      throw ParameterError("csv_file",
                           where() + ": scale " + trim(fields.back()) + " must be finite and > 0");
    }
    scales.push_back(scale);
  }
  if (scales.empty()) throw ParameterError("csv_file", "csv_file '" + path + "' has no rows");
  return scales;
}

ExplicitPattern::ExplicitPattern(Target target, std::vector<double> scales, std::string source)
    : target_(std::move(target)), scales_(std::move(scales)), source_(std::move(source)) {}

std::vector<BladeModification> ExplicitPattern::modifications(int blade_count) const {
  if (static_cast<std::size_t>(std::max(blade_count, 0)) != scales_.size()) {
    throw ParameterError(source_, "'" + source_ + "' has " + std::to_string(scales_.size()) +
                                      " blade scales but the rotor has " +
                                      std::to_string(blade_count) + " blades");
  }
  std::vector<BladeModification> out;
  out.reserve(scales_.size());
  for (double scale : scales_) out.push_back(target_.modification(scale));
  return out;
}

namespace {
Plugin* create_explicit(const ParameterSet& parameters) {
  Target target = detail::parse_target(parameters, true);
  const bool has_list = parameters.has("scales");
  const std::string csv = parameters.get_string("csv_file");
  if (has_list == !csv.empty()) {
    throw ParameterError(has_list ? "csv_file" : "scales",
                         "give exactly one of 'scales' (a list, one per blade) and 'csv_file'");
  }
  if (!has_list) return new ExplicitPattern(std::move(target), read_scale_csv(csv), "csv_file");
  const std::vector<double> scales = parameters.get_real_array("scales");
  if (scales.empty()) throw ParameterError("scales", "'scales' is empty");
  for (std::size_t s = 0; s < scales.size(); ++s) {
    detail::check_scale(scales[s], "scales", "scales[" + std::to_string(s) + "]");
  }
  return new ExplicitPattern(std::move(target), scales, "scales");
}

std::vector<ParameterSpec> explicit_parameters() {
  std::vector<ParameterSpec> specs = detail::target_parameters(true);
  specs.push_back(parameter_spec("scales", ParameterType::real_array, "1", std::nullopt, 0.0,
                                 std::nullopt,
                                 "one scale factor per blade, s = 0 .. N-1; give this or "
                                 "csv_file"));
  specs.push_back(parameter_spec(
      "csv_file", ParameterType::string, "path", std::string(), std::nullopt, std::nullopt,
      "CSV file with one row per blade in blade order ('scale' or 'blade,scale', blade from 0; "
      "optional header, '#' comments), relative to the config file; give this or scales"));
  return specs;
}
}  // namespace

const PluginEntry& explicit_mistuning_entry() {
  static const PluginEntry entry{
      PluginDescriptor{"explicit", PluginKind::mistuning_pattern, "1.0.0",
                       "Per-blade scale factors from a list or a CSV file", explicit_parameters()},
      &create_explicit};
  return entry;
}

}  // namespace astromic::mistuning
