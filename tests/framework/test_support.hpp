// Helpers for tests that run the astromic command line.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace astromic::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

/// Runs the CLI with `args` (shell words), in `cwd`.
inline CliResult run_cli(const std::string& args, const std::filesystem::path& cwd,
                         const std::string& env = "") {
  const auto err_file = cwd / "stderr.txt";
  const std::string command = "cd '" + cwd.string() + "' && " + env + " '" + ASTROMIC_CLI + "' " +
                              args + " 2> '" + err_file.string() + "'";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) result.out += buffer.data();
  const int status = pipe ? pclose(pipe) : -1;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = read_text(err_file);
  return result;
}

/// `text` with the first `from` replaced by `to`; a test failure when `from`
/// is missing (the config the test edits has changed).
inline std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// 1-based line and column of the first `token` at or after the first
/// `context` in `text`.
inline std::pair<int, int> line_column(const std::string& text, const std::string& token,
                                       const std::string& context = "") {
  const auto pos = text.find(token, text.find(context));
  EXPECT_NE(pos, std::string::npos) << token;
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < pos && pos != std::string::npos; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, static_cast<int>(pos - line_start) + 1};
}

/// `check` and `run` of `dir`/case.toml (with `args`) are both refused:
/// exit 2, stderr holds `where` (a file:line:column), `key` (unless empty)
/// and `words`, no "internal error", and no results folder `dir`/out.
inline void expect_check_and_run_refuse(const std::filesystem::path& dir, const std::string& args,
                                        const std::string& where, const std::string& key,
                                        const std::string& words) {
  for (const std::string command : {"check case.toml ", "run case.toml -o out "}) {
    const auto result = run_cli(command + args, dir);
    EXPECT_EQ(result.exit_code, 2) << command << args << "\n" << result.err;
    EXPECT_NE(result.err.find(where), std::string::npos) << "expected '" << where << "' in:\n"
                                                         << result.err;
    if (!key.empty()) {
      EXPECT_NE(result.err.find(key), std::string::npos) << result.err;
    }
    EXPECT_NE(result.err.find(words), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find("internal error"), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "a refused config must leave no results";
  }
}

#ifdef ASTROMIC_TEST_CONFIG_DIR
/// tests/framework/configs/section.toml: a stability study of one typical
/// section with Theodorsen aerodynamics, cheap enough for any CLI test.
inline std::string section_config() {
  return read_text(std::filesystem::path(ASTROMIC_TEST_CONFIG_DIR) / "section.toml");
}
#endif

/// A fresh, empty temporary folder for one test.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("astromic_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace astromic::testing
