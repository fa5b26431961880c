// A plugin library's code never runs in the process that lists it: a
// library that crashes, ends the process or hangs while loading is refused
// with a message naming its file, and only what uses it is affected. A
// folder entry that cannot be read (a symlink loop) is skipped with a
// warning.
#include <gtest/gtest.h>

#include <chrono>

#include "loader/plugin_probe.hpp"
#include "loader/plugin_registry.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace astromic::testing;  // the CLI helpers of test_support.hpp

namespace {

fs::path hostile(const std::string& name) {
  return fs::path(ASTROMIC_HOSTILE_PLUGIN_DIR) / (name + ".so");
}

const astromic::plugins::RejectedPlugin* refusal(const astromic::plugins::PluginRegistry& r,
                                                 const fs::path& file) {
  for (const auto& x : r.rejected())
    if (x.file == file.string()) return &x;
  return nullptr;
}

TEST(PluginIsolation, CrashExitAndHangInInitAreRefusedNamingTheFile) {
  astromic::plugins::PluginRegistry registry;
  registry.set_probe_timeout(std::chrono::milliseconds(1500));
  const auto start = std::chrono::steady_clock::now();
  registry.scan_directory(ASTROMIC_HOSTILE_PLUGIN_DIR);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::pair<const char*, const char*> expected[] = {
      {"crash_in_init", "crashed while loading (signal 11"},
      {"exit_in_init", "ended the process while loading (exit status 0"},
      {"hang_in_init", "did not finish loading within 1.5"}};
  for (const auto& [name, words] : expected) {
    const auto* r = refusal(registry, hostile(name));
    ASSERT_NE(r, nullptr) << name;
    EXPECT_NE(r->reason.find(words), std::string::npos) << name << ": " << r->reason;
    EXPECT_EQ(registry.find(name), nullptr);
  }
  EXPECT_EQ(registry.warnings().size(), 3u);
  // The three are read at once: the hang costs one timeout, not more.
  EXPECT_LT(seconds, 6.0);
}

TEST(PluginIsolation, ListingRunsNoPluginCodeInTheHost) {
  astromic::plugins::PluginRegistry registry;
  registry.scan_directory(fs::path(ASTROMIC_CLI).parent_path().parent_path() / "plugins");
  const auto* record = registry.find("smith_subsonic");
  ASSERT_NE(record, nullptr);
  EXPECT_EQ(record->create, nullptr) << "listed, not loaded";
  EXPECT_EQ(record->library, nullptr);
  EXPECT_FALSE(record->descriptor.parameters.empty());
  astromic::ParameterSet p;
  for (const auto& spec : record->descriptor.parameters)
    if (spec.default_value) p.set(spec.name, *spec.default_value);
  const auto object = registry.create(*record, p);  // loads it now
  EXPECT_NE(record->create, nullptr);
  EXPECT_NE(record->library, nullptr);
}

TEST(PluginIsolation, DescriptorSurvivesThePipe) {
  astromic::PluginDescriptor d{"x", astromic::PluginKind::solver, "2.1.0", "desc", {}};
  astromic::ParameterSpec a;
  a.name = "a.b";
  a.type = astromic::ParameterType::real_array;
  a.unit = "m";
  a.default_value = astromic::ParameterValue{std::vector<double>{1.5, -2}};
  a.minimum = -3;
  a.choices = {"p", "q"};
  a.description = "with \"quotes\"";
  a.required = true;
  astromic::ParameterSpec b;
  b.name = "s";
  b.type = astromic::ParameterType::string_array;
  b.default_value = astromic::ParameterValue{std::vector<std::string>{"u", ""}};
  b.maximum = 7;
  d.parameters = {a, b};
  astromic::PluginDescriptor back;
  ASSERT_TRUE(astromic::plugins::decode_descriptor(astromic::plugins::encode_descriptor(d), back));
  EXPECT_EQ(back.name, "x");
  EXPECT_EQ(back.kind, astromic::PluginKind::solver);
  ASSERT_EQ(back.parameters.size(), 2u);
  EXPECT_EQ(back.parameters[0].default_value, a.default_value);
  EXPECT_EQ(back.parameters[0].minimum, a.minimum);
  EXPECT_FALSE(back.parameters[0].maximum);
  EXPECT_EQ(back.parameters[0].choices, a.choices);
  EXPECT_TRUE(back.parameters[0].required);
  EXPECT_EQ(back.parameters[1].default_value, b.default_value);
  EXPECT_EQ(back.parameters[1].maximum, b.maximum);
  std::string cut = astromic::plugins::encode_descriptor(d);
  cut.pop_back();
  EXPECT_FALSE(astromic::plugins::decode_descriptor(cut, back));
}

// Through the CLI: a folder on ASTROMIC_PLUGIN_PATH holding a library that
// crashes on load, one that exits on load and a symlink loop.
TEST(PluginIsolation, BadLibrariesOnThePathAffectOnlyWhatUsesThem) {
  const fs::path dir = fresh_dir("isolation_cli");
  const fs::path folder = dir / "plugins";
  fs::create_directories(folder);
  fs::create_symlink(hostile("crash_in_init"), folder / "crash_in_init.so");
  fs::create_symlink(hostile("exit_in_init"), folder / "exit_in_init.so");
  fs::create_symlink(folder / "loop.so", folder / "loop.so");
  const std::string env = "ASTROMIC_PLUGIN_PATH='" + folder.string() + "'";

  const auto plugins = run_cli("plugins", dir, env);
  EXPECT_EQ(plugins.exit_code, 0) << plugins.err;
  EXPECT_NE(plugins.out.find("theodorsen"), std::string::npos) << plugins.out;
  EXPECT_NE(plugins.out.find("refused: " + (folder / "crash_in_init.so").string() + ": crashed"),
            std::string::npos)
      << plugins.out;
  EXPECT_NE(
      plugins.out.find("refused: " + (folder / "exit_in_init.so").string() + ": ended the process"),
      std::string::npos)
      << plugins.out;
  EXPECT_NE(plugins.err.find("warning: plugin folder entry " + (folder / "loop.so").string()),
            std::string::npos)
      << plugins.err;

  write_text(dir / "case.toml", read_text(fs::path(ASTROMIC_TEST_CONFIG_DIR) / "section.toml"));
  const auto check = run_cli("check case.toml", dir, env);
  EXPECT_EQ(check.exit_code, 0) << check.err;
  const auto run = run_cli("run case.toml -o out", dir, env);
  EXPECT_EQ(run.exit_code, 0) << run.err;

  // A config that names the crashing plugin is refused, naming the file.
  std::string text = read_text(dir / "case.toml");
  text.replace(text.find("\"theodorsen\""), 12, "\"crash_in_init\"");
  write_text(dir / "crash.toml", text);
  const auto uses = run_cli("check crash.toml", dir, env);
  EXPECT_EQ(uses.exit_code, 2) << uses.err;
  EXPECT_NE(uses.err.find("crash_in_init.so: crashed while loading"), std::string::npos)
      << uses.err;
}

}  // namespace
