#include "results/results_writer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "config/input_file.hpp"

namespace astromic::results {

namespace fs = std::filesystem;

namespace {

// Marks a temporary folder as ours from its creation until the manifest is
// written; removed just before the folder is moved into place.
constexpr const char* kPartialMarker = ".astromic-partial";
constexpr const char* kManifest = "manifest.json";
constexpr std::uintmax_t kMaxManifestBytes = 1u << 20;

std::string shown(const fs::path& p) { return "'" + p.string() + "'"; }

std::string errno_text() { return std::strerror(errno); }

[[noreturn]] void refuse(const std::string& message) { throw ResultsDestinationError(message); }

bool lstat_path(const fs::path& p, struct stat& st) { return ::lstat(p.c_str(), &st) == 0; }

std::string kind_of(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a folder";
}

bool manifest_is_ours(const fs::path& dir) {
  const fs::path manifest = dir / kManifest;
  struct stat st {};
  if (!lstat_path(manifest, st) || !S_ISREG(st.st_mode)) return false;
  std::string text;
  try {
    text = config::read_input_file(manifest, kMaxManifestBytes);
  } catch (const config::InputFileError&) {
    return false;
  }
  const auto manifest_json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!manifest_json.is_object()) return false;
  const auto marker = manifest_json.find(kResultsFormatKey);
  if (marker != manifest_json.end()) return *marker == kResultsFormat;
  // Run folders written before the marker existed: the manifest's own keys.
  return manifest_json.contains("astromic_version") && manifest_json.contains("command_line") &&
         manifest_json.contains("config_sha256");
}

bool is_empty_folder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_empty(dir, ec) && !ec;
}

// A temporary folder of ours: marked, already holding its manifest, or
// empty (created, killed before the marker was written).
bool is_our_partial_folder(const fs::path& dir) {
  struct stat st {};
  if (!lstat_path(dir, st) || !S_ISDIR(st.st_mode)) return false;
  struct stat marker {};
  if (lstat_path(dir / kPartialMarker, marker) && S_ISREG(marker.st_mode)) return true;
  // Left by a version that wrote no marker: config.resolved.toml came first.
  struct stat resolved {};
  if (lstat_path(dir / "config.resolved.toml", resolved) && S_ISREG(resolved.st_mode)) return true;
  return manifest_is_ours(dir) || is_empty_folder(dir);
}

// Removes a folder of ours so that, killed at any point, what is left is
// still recognisable as ours: the marker files go last.
bool remove_our_folder(const fs::path& dir, const std::function<void()>& halfway = {}) noexcept {
  try {
    std::error_code ec;
    std::vector<fs::path> entries;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name != kManifest && name != kPartialMarker) entries.push_back(it->path());
    }
    for (const auto& entry : entries) fs::remove_all(entry, ec);  // links removed, not followed
    if (halfway) halfway();
    fs::remove(dir / kPartialMarker, ec);
    fs::remove(dir / kManifest, ec);
    return fs::remove(dir, ec) && !ec;
  } catch (...) {
    return false;
  }
}

// ".NAME.lock", ".NAME.partial-PID" or ".NAME.partial-PID.old": the
// writer's own files beside a destination NAME, which it removes.
bool looks_like_working_file(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return false;
  if (name.size() > 5 && name.compare(name.size() - 5, 5, ".lock") == 0) return true;
  std::string tail = name;
  if (tail.size() > 4 && tail.compare(tail.size() - 4, 4, ".old") == 0)
    tail.resize(tail.size() - 4);
  const auto pos = tail.rfind(".partial-");
  if (pos == std::string::npos || pos + 9 == tail.size()) return false;
  return std::all_of(tail.begin() + static_cast<long>(pos) + 9, tail.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

bool process_is_alive(long pid) {
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// `outer` is `inner` or one of its parents (both canonical).
bool contains(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin();
  auto i = inner.begin();
  for (; o != outer.end(); ++o, ++i) {
    if (i == inner.end() || *o != *i) return false;
  }
  return true;
}

// Swaps two names in one folder atomically; false when the file system or
// kernel cannot (then the caller falls back to two renames).
bool exchange_names(int dir_fd, const std::string& a, const std::string& b) {
#if defined(__linux__) && defined(RENAME_EXCHANGE)
  if (::renameat2(dir_fd, a.c_str(), dir_fd, b.c_str(), RENAME_EXCHANGE) == 0) return true;
  if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP || errno == EOPNOTSUPP) return false;
  refuse("cannot swap the new results into place: " + errno_text());
#else
  (void)dir_fd;
  (void)a;
  (void)b;
  return false;
#endif
}

// Renames `from` to `to` unless `to` exists.
void rename_without_replacing(int dir_fd, const std::string& from, const std::string& to) {
#if defined(__linux__) && defined(RENAME_NOREPLACE)
  if (::renameat2(dir_fd, from.c_str(), dir_fd, to.c_str(), RENAME_NOREPLACE) == 0) return;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP && errno != EOPNOTSUPP) {
    refuse("cannot move the new results into place: " + errno_text());
  }
#endif
  // Without RENAME_NOREPLACE: the destination lock keeps other astromic runs
  // out, and rename() refuses to replace a non-empty folder.
  struct stat st {};
  if (::fstatat(dir_fd, to.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0) {
    refuse("the results folder appeared while the analysis ran; not replaced");
  }
  if (::renameat(dir_fd, from.c_str(), dir_fd, to.c_str()) != 0) {
    refuse("cannot move the new results into place: " + errno_text());
  }
}

}  // namespace

bool is_astromic_results_folder(const fs::path& dir) {
  struct stat st {};
  return lstat_path(dir, st) && S_ISDIR(st.st_mode) && manifest_is_ours(dir);
}

ResultsWriter::ResultsWriter(fs::path final_dir, bool overwrite,
                             const std::vector<fs::path>& protected_paths)
    : final_dir_(std::move(final_dir)), overwrite_(overwrite) {
  // "out/", "out/." and "a/../out" name the folder out; ".", ".." and "/"
  // name no folder that could be created or replaced.
  fs::path normal = final_dir_.lexically_normal();
  if (normal.filename().empty() && normal.has_relative_path()) normal = normal.parent_path();
  leaf_ = normal.filename().string();
  if (leaf_.empty() || leaf_ == "." || leaf_ == "..") {
    refuse("results folder " + shown(final_dir_) +
           " is the current folder, a parent of it or the root, not a results folder; name a "
           "folder to create, e.g. -o results/NAME");
  }
  if (leaf_.size() > 200) refuse("results folder name " + shown(leaf_) + " is too long");
  if (looks_like_working_file(leaf_)) {
    refuse("results folder " + shown(final_dir_) +
           " is named like the lock file or temporary folder of another results folder; choose "
           "another name");
  }
  const fs::path parent = normal.has_parent_path() ? normal.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) {
    refuse("cannot create the folder " + shown(parent) + " for results folder " +
           shown(final_dir_) + ": " + ec.message());
  }
  parent_ = fs::canonical(parent, ec);
  if (ec) refuse("cannot use the folder " + shown(parent) + ": " + ec.message());
  parent_fd_ = ::open(parent_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (parent_fd_ < 0) refuse("cannot open the folder " + shown(parent) + ": " + errno_text());
  for (const auto& p : protected_paths) protected_paths_.push_back(fs::weakly_canonical(p, ec));
  const auto check_existing = [this] {
    struct stat st {};
    if (::fstatat(parent_fd_, leaf_.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return;
    if (!overwrite_) {
      throw ResultsExistError("results folder " + shown(final_dir_) +
                              " exists; use --force to replace it or -o to choose another");
    }
    check_replaceable(protected_paths_);
  };
  try {
    // Before the lock too, so that a refused destination (say /dev/null)
    // does not even get a lock file beside it.
    check_existing();
    lock_destination();
    recover_interrupted_runs();
    check_existing();
    const std::string temp_name = "." + leaf_ + ".partial-" + std::to_string(::getpid());
    temp_dir_ = parent_ / temp_name;
    if (::mkdirat(parent_fd_, temp_name.c_str(), 0777) != 0) {
      const std::string reason = errno_text();
      temp_dir_.clear();
      refuse("cannot create a folder in " + shown(parent_) + " for results folder " +
             shown(final_dir_) + ": " + reason);
    }
    std::ofstream(temp_dir_ / kPartialMarker) << ::getpid() << "\n";
    step("created");
  } catch (...) {
    if (!temp_dir_.empty()) remove_our_folder(temp_dir_);
    unlock_destination();
    ::close(parent_fd_);
    throw;
  }
}

ResultsWriter::~ResultsWriter() {
  if (!committed_ && !temp_dir_.empty()) remove_our_folder(temp_dir_);
  unlock_destination();
  if (parent_fd_ >= 0) ::close(parent_fd_);
}

void ResultsWriter::step(std::string_view name) const {
  if (test_step_hook) test_step_hook(name);
}

void ResultsWriter::lock_destination() {
  const std::string name = "." + leaf_ + ".lock";
  // The lock file is removed at the end of a run, so the file locked must
  // still be the one named `name` (another run may have removed and
  // recreated it between our open and our flock): compare the inodes.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd =
        ::openat(parent_fd_, name.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      refuse("cannot create the lock file " + shown(parent_ / name) + " for results folder " +
             shown(final_dir_) + ": " + errno_text());
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      char holder[32] = {0};
      const ssize_t n = ::pread(fd, holder, sizeof(holder) - 1, 0);
      std::string pid = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "";
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      ::close(fd);
      if (error == EWOULDBLOCK) {
        refuse("another astromic run" + (pid.empty() ? std::string() : " (process " + pid + ")") +
               " is writing results folder " + shown(final_dir_) +
               "; wait for it to finish or choose another folder with -o");
      }
      errno = error;
      refuse("cannot lock " + shown(parent_ / name) + ": " + errno_text());
    }
    struct stat held {};
    struct stat named {};
    if (::fstat(fd, &held) == 0 &&
        ::fstatat(parent_fd_, name.c_str(), &named, AT_SYMLINK_NOFOLLOW) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      lock_fd_ = fd;
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) != 0 ||
          ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
        // the pid is only for the message of a refused second run
      }
      return;
    }
    ::close(fd);
  }
  refuse("cannot lock " + shown(parent_ / name) + ": it keeps being replaced");
}

void ResultsWriter::unlock_destination() noexcept {
  if (lock_fd_ < 0) return;
  const std::string name = "." + leaf_ + ".lock";
  ::unlinkat(parent_fd_, name.c_str(), 0);  // while still holding it; see lock_destination
  ::close(lock_fd_);
  lock_fd_ = -1;
}

void ResultsWriter::recover_interrupted_runs() {
  // Called with the lock held: no other astromic run is writing here, so a
  // temporary folder of a process that no longer exists was left by a kill.
  const std::string prefix = "." + leaf_ + ".partial-";
  struct Leftover {
    std::string name;
    long pid = 0;
    bool old = false;  ///< old results moved aside by an interrupted replacement
  };
  std::vector<Leftover> leftovers;
  std::error_code ec;
  for (auto it = fs::directory_iterator(parent_, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    std::string digits = name.substr(prefix.size());
    const bool old = digits.size() > 4 && digits.compare(digits.size() - 4, 4, ".old") == 0;
    if (old) digits.resize(digits.size() - 4);
    if (digits.empty() || digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    leftovers.push_back({name, std::stol(digits), old});
  }
  std::stable_partition(leftovers.begin(), leftovers.end(),
                        [](const Leftover& l) { return l.old; });
  for (const auto& l : leftovers) {
    if (l.pid != ::getpid() && process_is_alive(l.pid)) continue;
    const fs::path path = parent_ / l.name;
    struct stat st {};
    const bool destination_missing =
        ::fstatat(parent_fd_, leaf_.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0 && errno == ENOENT;
    if (l.old && destination_missing && is_astromic_results_folder(path) &&
        ::renameat(parent_fd_, l.name.c_str(), parent_fd_, leaf_.c_str()) == 0) {
      std::cerr << "astromic: restored results folder " << shown(final_dir_)
                << ", which a replacement killed midway (process " << l.pid << ") had left in "
                << shown(path) << "\n";
      continue;
    }
    if (l.old && !destination_missing && !is_astromic_results_folder(parent_ / leaf_)) {
      std::cerr << "astromic: warning: kept " << shown(path)
                << ", old results that a killed replacement had moved aside, because "
                << shown(final_dir_) << " is now something else\n";
      continue;
    }
    if (is_our_partial_folder(path)) {
      remove_our_folder(path);
    } else {
      std::cerr << "astromic: warning: left " << shown(path)
                << " alone: it is named like a temporary results folder but astromic did not "
                   "write it\n";
    }
  }
}

void ResultsWriter::check_replaceable(const std::vector<fs::path>& protected_paths) const {
  const fs::path destination = parent_ / leaf_;
  struct stat st {};
  if (::fstatat(parent_fd_, leaf_.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return;
  const std::string rule =
      "; --force replaces only a results folder astromic wrote: move or delete it yourself, or "
      "choose another folder with -o";
  if (S_ISLNK(st.st_mode)) {
    refuse("results folder " + shown(final_dir_) +
           " is a symbolic link, which --force does not follow" + rule);
  }
  if (!S_ISDIR(st.st_mode)) {
    refuse("results folder " + shown(final_dir_) + " is " + kind_of(st.st_mode) + rule);
  }
  std::error_code ec;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  if (!cwd.empty() && contains(destination, cwd)) {
    refuse("results folder " + shown(final_dir_) + " holds the current working directory" + rule);
  }
  for (const auto& p : protected_paths) {
    if (!p.empty() && contains(destination, p)) {
      refuse("results folder " + shown(final_dir_) + " holds the config file " + shown(p) + rule);
    }
  }
  if (!is_astromic_results_folder(destination)) {
    refuse("results folder " + shown(final_dir_) +
           " exists but is not an astromic results folder (no manifest.json marked \"" +
           std::string(kResultsFormatKey) + "\": \"" + kResultsFormat + "\")" + rule);
  }
}

fs::path ResultsWriter::path(const std::string& name) const { return temp_dir_ / name; }

void ResultsWriter::write_text(const std::string& name, const std::string& content) const {
  const fs::path file = path(name);
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

Json ResultsWriter::manifest_header() {
  Json manifest = Json::object();
  manifest.set(kResultsFormatKey, kResultsFormat);
  return manifest;
}

void ResultsWriter::write_manifest(const Json& manifest) const {
  write_text(kManifest, manifest.dump() + "\n");
}

void ResultsWriter::commit() {
  if (committed_) return;
  std::error_code ec;
  if (!fs::exists(temp_dir_ / kManifest, ec)) write_manifest(manifest_header());
  if (!is_astromic_results_folder(temp_dir_)) {
    throw std::logic_error("manifest.json lacks the results_format marker");
  }
  fs::remove(temp_dir_ / kPartialMarker, ec);  // the manifest marks it from here
  step("written");
  const std::string temp_name = temp_dir_.filename().string();
  struct stat st {};
  if (::fstatat(parent_fd_, leaf_.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
    rename_without_replacing(parent_fd_, temp_name, leaf_);
    committed_ = true;
    step("renamed");
    unlock_destination();
    return;
  }
  if (!overwrite_) {
    throw ResultsExistError("results folder " + shown(final_dir_) +
                            " appeared while the analysis ran; not replaced (use --force)");
  }
  check_replaceable(protected_paths_);  // again: it may have changed while the analysis ran
  if (!test_without_exchange && exchange_names(parent_fd_, temp_name, leaf_)) {
    committed_ = true;
    step("exchanged");  // the new results are in place; the old ones are in temp_dir_
    remove_our_folder(temp_dir_, [this] { step("removing-old"); });
  } else {
    // Two renames: a kill between them leaves the destination missing and
    // the old results in `old_name`, which the next run puts back.
    const std::string old_name = temp_name + ".old";
    if (::renameat(parent_fd_, leaf_.c_str(), parent_fd_, old_name.c_str()) != 0) {
      refuse("cannot move the old results folder " + shown(final_dir_) + " aside: " + errno_text());
    }
    step("moved-old-aside");
    if (::renameat(parent_fd_, temp_name.c_str(), parent_fd_, leaf_.c_str()) != 0) {
      const std::string reason = errno_text();
      if (::renameat(parent_fd_, old_name.c_str(), parent_fd_, leaf_.c_str()) != 0) {
        // the next run restores it
      }
      refuse("cannot move the new results into " + shown(final_dir_) + ": " + reason);
    }
    committed_ = true;
    step("moved-new-in");
    remove_our_folder(parent_ / old_name, [this] { step("removing-old"); });
  }
  unlock_destination();
}

namespace {
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

std::string CsvTable::to_string() const {
  std::string out;
  auto line = [&](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + csv_field(fields[i]);
    out += "\n";
  };
  line(columns);
  for (const auto& row : rows) line(row);
  return out;
}

void write_file_atomically(const fs::path& file, const std::string& content) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  const fs::path temp = file.string() + ".partial-" + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary);
    out << content;
    if (!out) throw std::runtime_error("cannot write " + temp.string());
  }
  fs::rename(temp, file);
}

}  // namespace astromic::results
