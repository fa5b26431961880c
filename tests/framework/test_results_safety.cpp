// The results writer under kills and concurrent runs: a SIGKILL at any step
// of writing or replacing a results folder leaves the old or the new results
// under the destination name (at once, or after the next run's recovery),
// nothing is left behind after that recovery, and a second writer of the
// same folder is refused while the first holds it. Only folders astromic
// wrote are replaced.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

#include "results/results_writer.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using astromic::results::is_astromic_results_folder;
using astromic::results::ResultsDestinationError;
using astromic::results::ResultsExistError;
using astromic::results::ResultsWriter;
using astromic::testing::fresh_dir;
using astromic::testing::read_text;
using astromic::testing::write_text;

namespace {

void write_results(const fs::path& destination, const std::string& tag, bool force) {
  ResultsWriter writer(destination, force);
  writer.write_text("results.json", tag);
  writer.write_text("tables/data.csv", tag + "\n1,2\n");
  writer.commit();
}

std::string g_kill_step;

// Writes `tag` into `destination` (with --force) in a child process that
// kills itself at `step`; true when it died there.
bool killed_at(const fs::path& destination, const std::string& tag, const std::string& step,
               bool exchange) {
  const pid_t pid = fork();
  if (pid == 0) {
    g_kill_step = step;
    ResultsWriter::test_without_exchange = !exchange;
    ResultsWriter::test_step_hook = [](std::string_view s) {
      if (s == g_kill_step) raise(SIGKILL);
    };
    try {
      write_results(destination, tag, true);
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

struct KillCase {
  const char* step;
  bool exchange;
  bool new_expected;  ///< the new results, not the old, survive
};

void PrintTo(const KillCase& c, std::ostream* os) {
  *os << c.step << (c.exchange ? " (exchange)" : " (two renames)");
}

class KillDuringReplacement : public ::testing::TestWithParam<KillCase> {};

}  // namespace

TEST_P(KillDuringReplacement, OldOrNewResultsSurviveAndNothingIsLeft) {
  const KillCase c = GetParam();
  const fs::path dir = fresh_dir(std::string("kill_") + c.step + (c.exchange ? "_x" : "_r"));
  const fs::path destination = dir / "out";
  write_results(destination, "old", false);
  ASSERT_TRUE(killed_at(destination, "new", c.step, c.exchange)) << c.step;
  // With the atomic exchange the destination is never missing.
  if (c.exchange || fs::exists(destination)) {
    const std::string now = read_text(destination / "results.json");
    EXPECT_TRUE(now == "old" || now == "new") << now;
  }
  // The next writer of the same folder recovers: restores moved-aside old
  // results, removes the dead process's temporary folders.
  { ResultsWriter recovery(destination, true); }
  EXPECT_EQ(read_text(destination / "results.json"), c.new_expected ? "new" : "old");
  EXPECT_EQ(read_text(destination / "tables" / "data.csv"),
            std::string(c.new_expected ? "new" : "old") + "\n1,2\n");
  EXPECT_TRUE(is_astromic_results_folder(destination));
  EXPECT_EQ(names_in(dir), std::set<std::string>{"out"});
}

INSTANTIATE_TEST_SUITE_P(
    Steps, KillDuringReplacement,
    ::testing::Values(KillCase{"created", true, false}, KillCase{"written", true, false},
                      KillCase{"exchanged", true, true}, KillCase{"removing-old", true, true},
                      KillCase{"created", false, false}, KillCase{"written", false, false},
                      KillCase{"moved-old-aside", false, false},
                      KillCase{"moved-new-in", false, true}, KillCase{"removing-old", false, true}),
    [](const auto& info) {
      return std::string(info.param.step == std::string("removing-old")      ? "removing_old"
                         : info.param.step == std::string("moved-old-aside") ? "moved_old_aside"
                         : info.param.step == std::string("moved-new-in")    ? "moved_new_in"
                                                                             : info.param.step) +
             (info.param.exchange ? "_exchange" : "_two_renames");
    });

TEST(ResultsSafety, KilledFirstWriteLeavesNothingAfterRecovery) {
  const fs::path dir = fresh_dir("kill_first");
  ASSERT_TRUE(killed_at(dir / "out", "new", "written", true));
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_GE(names_in(dir).size(), 1u);  // the dead process's temporary folder
  write_results(dir / "out", "second", false);
  EXPECT_EQ(read_text(dir / "out" / "results.json"), "second");
  EXPECT_EQ(names_in(dir), std::set<std::string>{"out"});
}

TEST(ResultsSafety, SecondWriterOfOneFolderIsRefusedWhileTheFirstRuns) {
  const fs::path dir = fresh_dir("lock");
  const fs::path destination = dir / "out";
  {
    ResultsWriter first(destination, false);
    first.write_text("results.json", "first");
    try {
      ResultsWriter second(destination, true);
      ADD_FAILURE() << "a second writer of the same folder was allowed";
    } catch (const ResultsDestinationError& e) {
      EXPECT_NE(std::string(e.what()).find("another astromic run"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::to_string(getpid())), std::string::npos);
    }
    // Another folder beside it is independent.
    write_results(dir / "other", "other", false);
    first.commit();
  }
  EXPECT_EQ(read_text(destination / "results.json"), "first");
  write_results(destination, "again", true);  // the lock is free again
  EXPECT_EQ(read_text(destination / "results.json"), "again");
  EXPECT_EQ(names_in(dir), (std::set<std::string>{"out", "other"}));
}

TEST(ResultsSafety, ForceReplacesOnlyAstromicFolders) {
  const fs::path dir = fresh_dir("force_only_ours");
  write_text(dir / "user" / "thesis.tex", "precious");
  EXPECT_THROW(ResultsWriter(dir / "user", true), ResultsDestinationError);
  EXPECT_EQ(read_text(dir / "user" / "thesis.tex"), "precious");
  write_text(dir / "file.txt", "precious");
  EXPECT_THROW(ResultsWriter(dir / "file.txt", true), ResultsDestinationError);
  ASSERT_EQ(mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_THROW(ResultsWriter(dir / "fifo", true), ResultsDestinationError);
  // A link is never followed, not even to an astromic folder.
  write_results(dir / "ours", "ours", false);
  fs::create_directory_symlink(dir / "ours", dir / "link_to_ours");
  fs::create_directory_symlink(dir / "user", dir / "link_to_user");
  EXPECT_THROW(ResultsWriter(dir / "link_to_ours", true), ResultsDestinationError);
  EXPECT_THROW(ResultsWriter(dir / "link_to_user", true), ResultsDestinationError);
  EXPECT_EQ(read_text(dir / "user" / "thesis.tex"), "precious");
  EXPECT_EQ(read_text(dir / "ours" / "results.json"), "ours");
  for (const char* bad : {".", "..", "/", "./", "a/.."}) {
    EXPECT_THROW(ResultsWriter(bad, true), ResultsDestinationError) << bad;
  }
  // A manifest without the marker is not enough; with it, --force works,
  // also through a trailing slash.
  write_text(dir / "fake" / "manifest.json", "{\"name\": \"x\"}");
  EXPECT_THROW(ResultsWriter(dir / "fake", true), ResultsDestinationError);
  write_results(dir / "ours/", "replaced", true);
  EXPECT_EQ(read_text(dir / "ours" / "results.json"), "replaced");
  EXPECT_THROW(ResultsWriter(dir / "ours", false), ResultsExistError);
  // A folder holding a config being read is not replaced.
  EXPECT_THROW(ResultsWriter(dir / "ours", true, {dir / "ours" / "sub" / "case.toml"}),
               ResultsDestinationError);
  // No lock files or temporary folders are left by the refusals.
  EXPECT_EQ(names_in(dir), (std::set<std::string>{"user", "file.txt", "fifo", "ours",
                                                  "link_to_ours", "link_to_user", "fake"}));
}

TEST(ResultsSafety, LeftoversOfLiveProcessesAndForeignFoldersAreKept) {
  const fs::path dir = fresh_dir("leftovers");
  // Named like our temporary folder, but of a live process (pid 1) and of a
  // folder that astromic did not write: both must survive.
  write_text(dir / ".out.partial-1" / "x", "live");
  write_text(dir / ".out.partial-999999999" / "thesis.tex", "precious");
  write_results(dir / "out", "new", false);
  EXPECT_EQ(read_text(dir / ".out.partial-1" / "x"), "live");
  EXPECT_EQ(read_text(dir / ".out.partial-999999999" / "thesis.tex"), "precious");
}
