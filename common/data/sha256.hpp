#pragma once
/// @file sha256.hpp
/// @brief SHA-256 (FIPS 180-4) of files, for model provenance. Self-contained so the core
/// library needs no crypto dependency.

#include <string>

namespace gaitcast {

/// Lower-case hex digest of a byte string.
std::string sha256_hex(const std::string& bytes);
/// Digest of a file's content; throws std::runtime_error when it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace gaitcast
