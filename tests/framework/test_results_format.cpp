// The JSON output format: results.json, manifest.json and `coefficients
// --json` keep the bytes the hand-written writer produced before the move to
// nlohmann-json (files in tests/framework/expected/, made by that writer),
// and numbers are written in the shortest form that reads back exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "results/json.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using astromic::results::format_number;
using astromic::results::Json;
using namespace astromic::testing;

namespace {

const fs::path kExpected = fs::path(ASTROMIC_SOURCE_DIR) / "tests/framework/expected";
const fs::path kConfigs = fs::path(ASTROMIC_SOURCE_DIR) / "configs/nasa_fan";

// Parsed by nlohmann (an independent reader) and written again by ours.
std::string rewritten(const std::string& text) {
  return Json(nlohmann::ordered_json::parse(text)).dump() + "\n";
}

// The manifest without what differs between runs and machines.
std::string stable_manifest(const std::string& text) {
  auto m = nlohmann::ordered_json::parse(text);
  for (const char* key :
       {"git_commit", "command_line", "start_time_utc", "end_time_utc", "host", "threads"})
    m.at(key) = "";
  for (auto& c : m.at("config_files")) c.at("file") = "";
  for (auto& p : m.at("plugins")) p.at("file") = p.at("sha256") = "";
  return Json(m).dump();
}

// Significant digits of a decimal such as "-2.5e-300" or "0.001".
int significant_digits(const std::string& text) {
  std::string mantissa = text.substr(0, text.find('e'));
  std::string digits;
  for (char c : mantissa)
    if (c >= '0' && c <= '9') digits += c;
  digits.erase(0, digits.find_first_not_of('0'));
  if (mantissa.find('.') == std::string::npos) digits.erase(digits.find_last_not_of('0') + 1);
  return static_cast<int>(digits.size());
}

}  // namespace

TEST(ResultsFormat, ExpectedFilesReadBackToTheSameBytes) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kExpected)) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    const std::string text = read_text(entry.path());
    EXPECT_EQ(rewritten(text), text) << entry.path();
  }
  EXPECT_GE(files, 6);
}

TEST(ResultsFormat, CampbellRunGivesTheExpectedBytes) {
  const fs::path dir = fresh_dir("format_campbell");
  const auto run =
      run_cli("run '" + (kConfigs / "campbell.toml").string() + "' -o out --threads 2", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_text(dir / "out/results.json"), read_text(kExpected / "campbell.results.json"));
  EXPECT_EQ(stable_manifest(read_text(dir / "out/manifest.json")),
            stable_manifest(read_text(kExpected / "campbell.manifest.json")));
}

TEST(ResultsFormat, DesignPointRunGivesTheExpectedBytes) {
  const fs::path dir = fresh_dir("format_design_point");
  const auto run = run_cli(
      "run '" + (kConfigs / "tuned_design_point.toml").string() + "' -o out --threads 2", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_text(dir / "out/results.json"),
            read_text(kExpected / "tuned_design_point.results.json"));
}

TEST(ResultsFormat, CoefficientsJsonGivesTheExpectedBytes) {
  const fs::path dir = fresh_dir("format_coefficients");
  const auto run = run_cli(
      "coefficients --aero theodorsen --mach 0 --reduced-frequency 0.5 --gap-chord 1 "
      "--ibpa-deg 0 --json",
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, read_text(kExpected / "coefficients_theodorsen.json"));
}

TEST(ResultsFormat, NumbersAreShortestAndReadBackExactly) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 1391.1, 5e-324,
                   std::numeric_limits<double>::max(), 330.95199729850276}) {
    const std::string text = format_number(x);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << text;
    // Shortest: with one significant digit fewer no decimal reads back as x.
    const int digits = significant_digits(text);
    if (digits > 1) {
      char fewer[64];
      std::snprintf(fewer, sizeof fewer, "%.*e", digits - 2, x);
      EXPECT_NE(std::strtod(fewer, nullptr), x) << text << " vs " << fewer;
    }
  }
  // Integral doubles without a fraction, exponents as the C library writes them.
  EXPECT_EQ(format_number(300.0), "300");
  EXPECT_EQ(format_number(1e22), "1e+22");
  EXPECT_EQ(format_number(1e-5), "1e-05");
  EXPECT_EQ(format_number(0.001), "0.001");
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(Json(0.1 + 0.2).dump(), "0.30000000000000004");
  // Integers exactly, also beyond 2^53 (seeds).
  EXPECT_EQ(Json(std::int64_t{9007199254740993}).dump(), "9007199254740993");
  EXPECT_EQ(Json(std::size_t{28}).dump(), "28");
}

TEST(ResultsFormat, NonFiniteNumbersAreNull) {
  // An analysis without a value (e.g. no phase in common) writes NaN, which
  // reads as null; it says why in a neighbouring key.
  EXPECT_EQ(format_number(std::nan("")), "null");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(Json::numbers({1.0, -std::numeric_limits<double>::infinity()}).dump(), "[1, null]");
}

TEST(ResultsFormat, LayoutKeyOrderAndEscapes) {
  Json j = Json::object();
  j.set("b", 1);
  j.set("a", Json::numbers({1.5, 2}));
  j.set("b", "replaced in place");
  Json rows = Json::array();
  rows.push(Json::object());
  rows.push(Json::numbers({}));
  j.set("rows", std::move(rows));
  j.set("text", "quote \" backslash \\ newline \n tab \t bell \x07");
  EXPECT_EQ(j.dump(0),
            "{\"b\":\"replaced in place\",\"a\":[1.5, 2],\"rows\":[{},[]],"
            "\"text\":\"quote \\\" backslash \\\\ newline \\n tab \\t bell \\u0007\"}");
  EXPECT_EQ(j.dump(),
            "{\n  \"b\": \"replaced in place\",\n  \"a\": [1.5, 2],\n  \"rows\": [\n    {},\n"
            "    []\n  ],\n  \"text\": \"quote \\\" backslash \\\\ newline \\n tab \\t bell "
            "\\u0007\"\n}");
  // Bytes that are not UTF-8 (a path, say) do not abort writing results.
  EXPECT_EQ(Json(std::string("a\xff")).dump(), "\"a\xEF\xBF\xBD\"");
  EXPECT_THROW(Json::array().set("k", 1), std::logic_error);
  EXPECT_THROW(Json::object().push(1), std::logic_error);
}
