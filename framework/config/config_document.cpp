#include "config/config_document.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "config/input_file.hpp"

namespace astromic::config {

namespace fs = std::filesystem;

SourceLocation location_of(const toml::source_region& region) {
  SourceLocation where;
  where.file = region.path ? *region.path : std::string("<config>");
  where.line = static_cast<int>(region.begin.line);
  where.column = static_cast<int>(region.begin.column);
  return where;
}

SourceLocation location_of(const toml::node& node) { return location_of(node.source()); }

namespace {

toml::table parse_text_or_throw(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& error) {
    IssueList issues;
    issues.add(location_of(error.source()), "",
               "TOML syntax error: " + std::string(error.description()));
    issues.throw_if_any();
  }
  return {};
}

// Replaces every `include = "file"` inside `table` (recursively) by the keys
// of that file. `stack` holds the files being included, to refuse cycles.
void expand_includes(toml::table& table, const fs::path& base_dir, std::vector<fs::path>& stack,
                     std::vector<std::string>& files_read, IssueList& issues) {
  if (auto* include = table.get("include")) {
    const SourceLocation where = location_of(*include);
    if (!include->is_string()) {
      issues.add(where, "include", "'include' must be a string (a TOML file path)");
    } else {
      const fs::path target = base_dir / include->as_string()->get();
      const fs::path canonical = fs::weakly_canonical(target);
      std::optional<std::string> text;
      try {
        text = read_input_file(target);
      } catch (const InputFileError& error) {
        issues.add(where, "include",
                   "included file '" + target.string() + "' " + std::string(error.what()));
      }
      if (!text) {
        // reported above
      } else if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
        issues.add(where, "include", "include cycle through '" + target.string() + "'");
      } else {
        try {
          toml::table included = toml::parse(*text, target.string());
          files_read.push_back(target.string());
          stack.push_back(canonical);
          expand_includes(included, target.parent_path(), stack, files_read, issues);
          stack.pop_back();
          for (auto&& [key, node] : included) {
            if (!table.contains(key.str())) table.insert(key, std::move(node));
          }
        } catch (const toml::parse_error& error) {
          issues.add(location_of(error.source()), "",
                     "TOML syntax error: " + std::string(error.description()));
        }
      }
    }
    table.erase("include");
  }
  for (auto&& [key, node] : table) {
    if (auto* sub = node.as_table()) expand_includes(*sub, base_dir, stack, files_read, issues);
  }
}

// The --set argument as shown in messages: control characters escaped, so
// that a value holding a newline is visible as such.
std::string shown_argument(const std::string& assignment) {
  std::string out;
  for (char c : assignment) {
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f)
      out += "\\x" + std::string(1, "0123456789abcdef"[(c >> 4) & 0xf]) +
             std::string(1, "0123456789abcdef"[c & 0xf]);
    else
      out += c;
  }
  return out;
}

void apply_override(toml::table& root, const std::string& assignment, IssueList& issues) {
  const SourceLocation where{"--set " + shown_argument(assignment), 0, 0};
  // TOML would read only the first line of a value and drop the rest
  // silently; a control character in a key or value is always a mistake.
  if (shown_argument(assignment) != assignment) {
    issues.add(where, "",
               "an override must be one line: this --set argument holds a newline or another "
               "control character");
    return;
  }
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    issues.add(where, "", "an override must look like key.path=value");
    return;
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + text, "--set " + assignment);
  } catch (const toml::parse_error&) {
    // A bare word such as smith_subsonic is meant as a string; parsed as one
    // so that its errors point at this --set argument.
    std::string quoted = "\"";
    for (const char c : text) {
      if (c == '"' || c == '\\') quoted += '\\';
      quoted += c;
    }
    try {
      parsed = toml::parse("value = " + quoted + "\"", "--set " + assignment);
    } catch (const toml::parse_error&) {
      toml::table fallback;
      fallback.insert("value", text);
      parsed = std::move(fallback);
    }
  }
  toml::table* table = &root;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) {
      issues.add(where, key, "empty component in the key path");
      return;
    }
    if (dot == std::string::npos) {
      table->insert_or_assign(part, std::move(*parsed.get("value")));
      return;
    }
    auto* next = table->get(part);
    if (!next) {
      table->insert(part, toml::table{});
      next = table->get(part);
    }
    if (!next->is_table()) {
      issues.add(where, key, "'" + key.substr(0, dot) + "' is a value, not a table");
      return;
    }
    table = next->as_table();
    start = dot + 1;
  }
}

void collect_leaves(const toml::table& table, const std::string& prefix, std::vector<Leaf>& out,
                    IssueList& issues, const std::string& section) {
  for (auto&& [key, node] : table) {
    const std::string name =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const auto* sub = node.as_table()) {
      collect_leaves(*sub, name, out, issues, section);
      continue;
    }
    if (const auto* array = node.as_array();
        array && !array->empty() && array->front().is_table()) {
      issues.add(location_of(node), section.empty() ? name : section + "." + name,
                 "arrays of tables are not supported here");
      continue;
    }
    out.push_back({name, &node, location_of(node), location_of(key.source())});
  }
}

}  // namespace

ConfigDocument ConfigDocument::parse(const std::string& text, const std::string& name,
                                     const std::vector<std::string>& overrides) {
  ConfigDocument doc;
  doc.file_ = name;
  doc.files_read_.push_back(name);
  doc.root_ = std::make_shared<toml::table>(parse_text_or_throw(text, name));
  IssueList issues;
  std::vector<fs::path> stack{fs::weakly_canonical(fs::path(name))};
  expand_includes(*doc.root_, fs::path(name).parent_path(), stack, doc.files_read_, issues);
  for (const auto& assignment : overrides) apply_override(*doc.root_, assignment, issues);
  issues.throw_if_any();
  return doc;
}

ConfigDocument ConfigDocument::load(const fs::path& file,
                                    const std::vector<std::string>& overrides) {
  std::string text;
  try {
    text = read_input_file(file);
  } catch (const InputFileError& error) {
    IssueList issues;
    issues.add({file.string(), 0, 0}, "", "config file " + std::string(error.what()));
    issues.throw_if_any();
  }
  return parse(text, file.string(), overrides);
}

const toml::node* ConfigDocument::find(const std::string& key_path) const {
  if (key_path.empty()) return root_.get();
  const toml::node* node = root_.get();
  std::size_t start = 0;
  while (node) {
    const auto dot = key_path.find('.', start);
    const std::string part = key_path.substr(start, dot == std::string::npos ? dot : dot - start);
    const auto* table = node->as_table();
    node = table ? table->get(part) : nullptr;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node;
}

SourceLocation ConfigDocument::location(const std::string& key_path) const {
  std::string path = key_path;
  while (true) {
    const toml::node* node = find(path);
    if (node && node->source().begin.line > 0) return location_of(*node);
    const auto dot = path.rfind('.');
    if (dot == std::string::npos) break;
    path = path.substr(0, dot);
  }
  return {file_.string(), 1, 1};
}

std::vector<Leaf> ConfigDocument::leaves(const std::string& section, IssueList& issues) const {
  std::vector<Leaf> out;
  if (const auto* node = find(section)) {
    if (const auto* table = node->as_table()) collect_leaves(*table, "", out, issues, section);
  }
  return out;
}

namespace {

std::string range_text(const ParameterSpec& spec) {
  std::ostringstream out;
  out.precision(10);
  out << "[" << (spec.minimum ? std::to_string(*spec.minimum) : std::string("-inf")) << ", "
      << (spec.maximum ? std::to_string(*spec.maximum) : std::string("inf")) << "]";
  std::string text = out.str();
  // std::to_string prints six decimals; trim trailing zeros for readability.
  std::string trimmed;
  for (std::size_t i = 0; i < text.size(); ++i) {
    trimmed += text[i];
    if (text[i] == '.') {
      std::size_t j = i + 1;
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
      std::string digits = text.substr(i + 1, j - i - 1);
      while (!digits.empty() && digits.back() == '0') digits.pop_back();
      if (digits.empty()) trimmed.pop_back();
      trimmed += digits;
      i = j - 1;
    }
  }
  return trimmed;
}

bool in_range(double x, const ParameterSpec& spec) {
  if (!std::isfinite(x)) return false;
  if (spec.minimum && x < *spec.minimum) return false;
  if (spec.maximum && x > *spec.maximum) return false;
  return true;
}

const char* toml_type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a real number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

}  // namespace

std::optional<ParameterValue> convert_value(const Leaf& leaf, const std::string& full_key,
                                            const ParameterSpec& spec, IssueList& issues) {
  const toml::node& node = *leaf.node;
  auto wrong = [&](const char* expected) {
    issues.add(leaf.where, full_key,
               std::string("expected ") + expected + ", got " + toml_type_name(node));
    return std::optional<ParameterValue>{};
  };
  auto out_of_range = [&](double x) {
    std::ostringstream value;
    value.precision(10);
    value << x;
    issues.add(leaf.where, full_key,
               "value " + value.str() + " is outside the allowed range " + range_text(spec) +
                   (spec.unit.empty() || spec.unit == "1" ? "" : " " + spec.unit));
    return std::optional<ParameterValue>{};
  };
  switch (spec.type) {
    case ParameterType::boolean:
      if (!node.is_boolean()) return wrong("a boolean");
      return ParameterValue{node.as_boolean()->get()};
    case ParameterType::integer: {
      if (!node.is_integer()) return wrong("an integer");
      const std::int64_t v = node.as_integer()->get();
      if (!in_range(static_cast<double>(v), spec)) return out_of_range(static_cast<double>(v));
      return ParameterValue{v};
    }
    case ParameterType::real: {
      if (!node.is_number()) return wrong("a number");
      const double v = node.is_integer() ? static_cast<double>(node.as_integer()->get())
                                         : node.as_floating_point()->get();
      if (!in_range(v, spec)) return out_of_range(v);
      return ParameterValue{v};
    }
    case ParameterType::string: {
      if (!node.is_string()) return wrong("a string");
      std::string v = node.as_string()->get();
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end()) {
        std::string list;
        for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
        const std::string hint = did_you_mean(v, spec.choices);
        issues.add(leaf.where, full_key,
                   "'" + v + "' is not one of: " + list +
                       (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
        return std::nullopt;
      }
      if (spec.unit == "path" && !v.empty()) {
        // Relative to the file that sets it (an included file, or the
        // config), not to the working directory; --set values stay as given.
        const auto& file = node.source().path;
        const fs::path given(v);
        if (given.is_relative() && file && !file->empty())
          v = (fs::path(*file).parent_path() / given).lexically_normal().string();
        // A "path" parameter names a file a plugin reads: refuse here, with
        // the location, what the plugin could not read safely.
        if (auto problem = input_file_problem(v)) {
          issues.add(leaf.where, full_key, "file '" + v + "' " + *problem);
          return std::nullopt;
        }
      }
      return ParameterValue{std::move(v)};
    }
    case ParameterType::real_array: {
      const auto* array = node.as_array();
      if (!array) return wrong("an array of numbers");
      std::vector<double> values;
      for (const auto& element : *array) {
        if (!element.is_number()) return wrong("an array of numbers");
        const double v = element.is_integer() ? static_cast<double>(element.as_integer()->get())
                                              : element.as_floating_point()->get();
        if (!in_range(v, spec)) return out_of_range(v);
        values.push_back(v);
      }
      return ParameterValue{std::move(values)};
    }
    case ParameterType::string_array: {
      const auto* array = node.as_array();
      if (!array) return wrong("an array of strings");
      std::vector<std::string> values;
      for (const auto& element : *array) {
        if (!element.is_string()) return wrong("an array of strings");
        values.push_back(element.as_string()->get());
      }
      return ParameterValue{std::move(values)};
    }
  }
  return std::nullopt;
}

ParameterSet validate_section(const ConfigDocument& doc, const std::string& section,
                              const std::vector<ParameterSpec>& specs,
                              const std::vector<std::string>& reserved, IssueList& issues) {
  ParameterSet result;
  std::vector<std::string> names;
  for (const auto& spec : specs) names.push_back(spec.name);
  std::set<std::string> given;
  const auto qualified = [&](const std::string& name) {
    return section.empty() ? name : section + "." + name;
  };
  for (const Leaf& leaf : doc.leaves(section, issues)) {
    if (std::find(reserved.begin(), reserved.end(), leaf.name) != reserved.end()) continue;
    bool reserved_table = false;
    for (const auto& r : reserved) {
      if (leaf.name.compare(0, r.size() + 1, r + ".") == 0) reserved_table = true;
    }
    if (reserved_table) continue;
    const auto spec = std::find_if(specs.begin(), specs.end(),
                                   [&](const ParameterSpec& s) { return s.name == leaf.name; });
    if (spec == specs.end()) {
      const std::string hint = did_you_mean(leaf.name, names);
      // A key set by --set has no source of its own; its value has.
      issues.add(
          leaf.key_where.line > 0 ? leaf.key_where : leaf.where, qualified(leaf.name),
          "unknown key" + (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)"));
      continue;
    }
    given.insert(leaf.name);
    if (auto value = convert_value(leaf, qualified(leaf.name), *spec, issues)) {
      result.set(leaf.name, std::move(*value));
    }
  }
  for (const auto& spec : specs) {
    if (given.count(spec.name)) continue;
    if (spec.default_value) {
      result.set(spec.name, *spec.default_value);
    } else if (spec.required) {
      issues.add(doc.location(qualified(spec.name)), qualified(spec.name),
                 "missing required key (" + spec.description + ")");
    }
  }
  return result;
}

void insert_value(toml::table& table, const std::string& dotted_name, const ParameterValue& value) {
  toml::table* target = &table;
  std::string name = dotted_name;
  for (auto dot = name.find('.'); dot != std::string::npos; dot = name.find('.')) {
    const std::string part = name.substr(0, dot);
    if (!target->contains(part)) target->insert(part, toml::table{});
    target = target->get(part)->as_table();
    name = name.substr(dot + 1);
  }
  struct Visitor {
    toml::table* t;
    const std::string& n;
    void operator()(bool v) const { t->insert_or_assign(n, v); }
    void operator()(std::int64_t v) const { t->insert_or_assign(n, v); }
    void operator()(double v) const { t->insert_or_assign(n, v); }
    void operator()(const std::string& v) const { t->insert_or_assign(n, v); }
    void operator()(const std::vector<double>& v) const {
      toml::array a;
      for (double x : v) a.push_back(x);
      t->insert_or_assign(n, std::move(a));
    }
    void operator()(const std::vector<std::string>& v) const {
      toml::array a;
      for (const auto& x : v) a.push_back(x);
      t->insert_or_assign(n, std::move(a));
    }
  };
  std::visit(Visitor{target, name}, value);
}

}  // namespace astromic::config
