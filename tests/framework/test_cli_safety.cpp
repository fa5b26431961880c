// The command line against careless or hostile use: --force never removes
// what astromic did not write and is refused before any analysis runs; the
// config's name is a plain folder name; configs and the files they name are
// read only from regular files of bounded size (no hang on a FIFO, no
// /dev/zero read to the memory limit); --threads, --set and ASTROMIC_SIMD
// are validated. Every refusal is exit code 2.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "results/results_writer.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace astromic::testing;  // the CLI helpers of test_support.hpp

namespace {

// Bounded, so that a hang is a failure and not a stuck test suite.
astromic::testing::CliResult run_bounded(const std::string& args, const fs::path& cwd,
                                         const std::string& env = "") {
  return run_cli(args, cwd, env + " timeout 60");
}

void expect_refused(const astromic::testing::CliResult& r, const std::string& words) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  // Refused before the analysis started (--progress would show it).
  EXPECT_EQ(r.err.find("running "), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("results written"), std::string::npos) << r.out;
}

}  // namespace

TEST(CliSafety, ForceRefusesWhatAstromicDidNotWrite) {
  const fs::path dir = fresh_dir("cli_force_refusals");
  write_text(dir / "case.toml", section_config());
  write_text(dir / "user" / "thesis.tex", "precious");
  expect_refused(run_bounded("run case.toml -o user --force --progress", dir),
                 "not an astromic results folder");
  EXPECT_EQ(read_text(dir / "user" / "thesis.tex"), "precious");
  write_text(dir / "notes.txt", "precious");
  expect_refused(run_bounded("run case.toml -o notes.txt --force --progress", dir),
                 "is a regular file");
  EXPECT_EQ(read_text(dir / "notes.txt"), "precious");
  expect_refused(run_bounded("run case.toml -o /dev/null --force --progress", dir), "is a device");
  EXPECT_FALSE(fs::exists("/dev/.null.lock"));
  fs::create_directory_symlink(dir / "user", dir / "link");
  expect_refused(run_bounded("run case.toml -o link --force --progress", dir), "symbolic link");
  expect_refused(run_bounded("run case.toml -o link/ --force --progress", dir), "symbolic link");
  EXPECT_EQ(read_text(dir / "user" / "thesis.tex"), "precious");
  for (const char* where : {".", "./", "..", "/", "user/.."}) {
    expect_refused(run_bounded(std::string("run case.toml --progress --force -o ") + where, dir),
                   "is the current folder, a parent of it or the root");
  }
  // The config's own folder, even when astromic wrote it (config.resolved.toml
  // run again into its own results folder), and the working directory.
  ASSERT_EQ(run_bounded("run case.toml -o res", dir).exit_code, 0);
  expect_refused(run_bounded("run res/config.resolved.toml -o res --force --progress", dir),
                 "holds the config file");
  fs::create_directories(dir / "res" / "inside");
  write_text(dir / "res" / "inside" / "case.toml", section_config());
  expect_refused(run_bounded("run case.toml -o ../../res --force --progress", dir / "res/inside"),
                 "holds the current working directory");
  // Its own results folder is replaced, through a trailing slash too.
  fs::remove_all(dir / "res" / "inside");
  const auto replaced = run_bounded("run case.toml -o res/ --force", dir);
  EXPECT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_TRUE(astromic::results::is_astromic_results_folder(dir / "res"));
  EXPECT_NE(read_text(dir / "res" / "manifest.json").find("\"results_format\""), std::string::npos);
}

TEST(CliSafety, NameMustBeAPlainFolderName) {
  const fs::path dir = fresh_dir("cli_name");
  fs::create_directories(dir / "victim");
  write_text(dir / "victim" / "keep.txt", "precious");
  for (const std::string& name : std::vector<std::string>{
           "/tmp/astromic_abs", "../victim", "..", ".", "", "a/b", (dir / "victim").string()}) {
    std::string text = section_config();
    text.replace(text.find("\"section_flutter\""), 17, "\"" + name + "\"");
    write_text(dir / "case.toml", text);
    const auto check = run_bounded("check case.toml", dir);
    EXPECT_EQ(check.exit_code, 2) << name << ": " << check.err;
    EXPECT_NE(check.err.find("case.toml:3:8: name:"), std::string::npos) << name << check.err;
    if (name.find('/') != std::string::npos) {  // run refuses as check does; a few suffice
      expect_refused(run_bounded("run case.toml --force --progress", dir), "name");
    }
  }
  const auto set = run_bounded("check case.toml --set name=../victim", dir);
  EXPECT_EQ(set.exit_code, 2) << set.err;
  EXPECT_NE(set.err.find("--set name=../victim"), std::string::npos) << set.err;
  EXPECT_EQ(read_text(dir / "victim" / "keep.txt"), "precious");
  EXPECT_FALSE(fs::exists("/tmp/astromic_abs"));
}

TEST(CliSafety, ConcurrentRunIntoTheSameFolderIsRefused) {
  const fs::path dir = fresh_dir("cli_lock");
  write_text(dir / "case.toml", section_config());
  {
    // Another run holds the folder (this process, between start and commit).
    astromic::results::ResultsWriter holder(dir / "out", false);
    const auto second = run_bounded("run case.toml -o out --force --progress", dir);
    expect_refused(second, "another astromic run");
    EXPECT_FALSE(fs::exists(dir / "out"));
    holder.write_text("results.json", "{}");
    holder.commit();
  }
  const auto after = run_bounded("run case.toml -o out --force", dir);
  EXPECT_EQ(after.exit_code, 0) << after.err;
}

TEST(CliSafety, TwoSimultaneousRunsNeverBothWrite) {
  const fs::path dir = fresh_dir("cli_race");
  write_text(dir / "case.toml", section_config());
  ASSERT_EQ(run_bounded("run case.toml -o out", dir).exit_code, 0);
  // Both started at once; each either writes or is refused, and the folder
  // is a complete results folder at the end.
  const std::string cli = std::string("'") + ASTROMIC_CLI + "'";
  const std::string script =
      "for i in 1 2; do (" + cli +
      " run case.toml -o out --force > a$i.txt 2>&1; echo $? >> codes.txt) & (" + cli +
      " run case.toml -o out --force > b$i.txt 2>&1; echo $? >> codes.txt) & wait; done";
  ASSERT_EQ(std::system(("cd '" + dir.string() + "' && " + script).c_str()), 0);
  const std::string codes = read_text(dir / "codes.txt");
  for (char c : codes) EXPECT_TRUE(c == '0' || c == '2' || c == '\n') << codes;
  EXPECT_TRUE(astromic::results::is_astromic_results_folder(dir / "out"));
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos) << e.path();
  }
}

TEST(CliSafety, InputsAreRegularFilesOfBoundedSize) {
  const fs::path dir = fresh_dir("cli_inputs");
  ASSERT_EQ(mkfifo((dir / "fifo.toml").c_str(), 0600), 0);
  expect_refused(run_bounded("check fifo.toml", dir), "FIFO");
  expect_refused(run_bounded("run fifo.toml --progress", dir), "FIFO");
  fs::create_directories(dir / "folder.toml");
  expect_refused(run_bounded("check folder.toml", dir), "is a directory");
  expect_refused(run_bounded("check /dev/zero", dir), "character device");
  // Includes: each refused at the include line.
  const std::string base = section_config();
  const auto with_include = [&](const std::string& target) {
    std::string text = base;
    const std::string anchor = "plugin = \"typical_section\"";
    text.replace(text.find(anchor), anchor.size(), anchor + "\ninclude = \"" + target + "\"");
    write_text(dir / "case.toml", text);
    return run_bounded("check case.toml", dir);
  };
  expect_refused(with_include("fifo.toml"), "FIFO");
  expect_refused(with_include("/dev/zero"), "character device");
  expect_refused(with_include("folder.toml"), "is a directory");
  {
    std::ofstream(dir / "big.toml") << "# big\n";
    fs::resize_file(dir / "big.toml", 17u * 1024u * 1024u);  // sparse: no 17 MB written
  }
  const auto big = with_include("big.toml");
  expect_refused(big, "limit for input files");
  EXPECT_NE(big.err.find("case.toml:"), std::string::npos) << big.err;
  // A file a plugin reads (a "path" parameter), with the key's location.
  write_text(dir / "mistuned.toml", base +
                                        "\n[mistuning]\nplugin = \"explicit\"\n"
                                        "family = \"torsion\"\ncsv_file = \"fifo.toml\"\n");
  const auto csv = run_bounded("check mistuned.toml", dir);
  expect_refused(csv, "FIFO");
  EXPECT_NE(csv.err.find("mistuning.csv_file"), std::string::npos) << csv.err;
}

TEST(CliSafety, ThreadsSetAndEnvironmentAreValidated) {
  const fs::path dir = fresh_dir("cli_knobs");
  write_text(dir / "case.toml", section_config());
  for (const char* threads : {"-3", "0", "100000", "1025"}) {
    const auto r = run_bounded(std::string("run case.toml --progress --threads=") + threads, dir);
    expect_refused(r, "1..1024");
  }
  EXPECT_EQ(run_bounded("run case.toml -o ok --threads 3", dir).exit_code, 0);
  const auto newline =
      run_bounded("check case.toml --set \"description=$(printf 'first\\nsecond')\"", dir);
  expect_refused(newline, "--set description=first\\nsecond");
  EXPECT_NE(newline.err.find("newline"), std::string::npos) << newline.err;
  const auto simd = run_bounded("check case.toml", dir, "ASTROMIC_SIMD=avx3");
  expect_refused(simd, "ASTROMIC_SIMD");
  EXPECT_NE(simd.err.find("avx512, avx2, baseline"), std::string::npos) << simd.err;
  EXPECT_EQ(run_bounded("check case.toml", dir, "ASTROMIC_SIMD=baseline").exit_code, 0);
}
