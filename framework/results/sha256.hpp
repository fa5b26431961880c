// SHA-256 (FIPS 180-4, through OpenSSL's EVP digests) for the manifest:
// plugin files and configs are identified by content, so a results folder
// says exactly what produced it.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace astromic::results {

/// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);
/// Digest of a file's contents, read in blocks; "" when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace astromic::results
