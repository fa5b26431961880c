#include "config/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

namespace astromic::config {

namespace {

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string mib(std::uintmax_t bytes) {
  std::ostringstream out;
  out.precision(3);
  out << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
  return out.str();
}

std::optional<std::string> problem_of(const struct stat& st, std::uintmax_t max_bytes) {
  if (!S_ISREG(st.st_mode)) return "is " + kind_of(st.st_mode) + ", not a regular file";
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    return "is " + mib(static_cast<std::uintmax_t>(st.st_size)) + ", more than the " +
           mib(max_bytes) + " limit for input files";
  }
  return std::nullopt;
}

std::string errno_problem(int error) {
  if (error == ENOENT) return "does not exist";
  return std::string("cannot be read: ") + std::strerror(error);
}

}  // namespace

std::optional<std::string> input_file_problem(const std::filesystem::path& file,
                                              std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return errno_problem(errno);
  return problem_of(st, max_bytes);
}

std::string read_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  if (auto problem = input_file_problem(file, max_bytes)) throw InputFileError(*problem);
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw InputFileError(errno_problem(errno));
  struct CloseOnExit {
    int fd;
    ~CloseOnExit() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputFileError(errno_problem(errno));
  if (auto problem = problem_of(st, max_bytes)) throw InputFileError(*problem);
  std::string text;
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputFileError(errno_problem(errno));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {
      throw InputFileError("grew beyond the " + mib(max_bytes) +
                           " limit for input files while read");
    }
  }
  return text;
}

}  // namespace astromic::config
