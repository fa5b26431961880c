// Reading the files a config names (the config, its includes, tables such as
// a mistuning CSV). Only regular files are read, and only up to a size
// limit, so that a FIFO, a directory, a device such as /dev/zero or a huge
// file is refused with a message instead of hanging or exhausting memory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace astromic::config {

/// Largest input file astromic reads: configs and tables are a few kB; the
/// limit only has to stop a mistaken /dev/zero or a multi-GB file.
inline constexpr std::uintmax_t kMaxInputFileBytes = 16u * 1024u * 1024u;

/// Why `file` cannot be read as an input ("is a FIFO, not a regular file",
/// "does not exist", "is 20.1 MiB, more than the 16 MiB limit", ...), or
/// nothing when it can. Looks at the file with stat only: never opens it.
std::optional<std::string> input_file_problem(const std::filesystem::path& file,
                                              std::uintmax_t max_bytes = kMaxInputFileBytes);

/// Thrown by read_input_file; what() is the reason, without the file name.
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The bytes of a regular file of at most `max_bytes`. Checks with stat
/// before opening (opening a FIFO or a device can block or act), opens
/// without blocking and without becoming a controlling terminal, then checks
/// the opened file again (it may have been replaced in between) and reads at
/// most `max_bytes` (it may be growing). Throws InputFileError.
std::string read_input_file(const std::filesystem::path& file,
                            std::uintmax_t max_bytes = kMaxInputFileBytes);

}  // namespace astromic::config
