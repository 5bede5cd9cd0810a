// SHA-256 (FIPS 180-4) of bytes and of files, for the provenance summary.json records: the
// hash of every input and config a result was made from.
#pragma once

#include <string>

namespace rea::io {

/// Lower-case hex SHA-256 of `bytes`.
std::string sha256Hex(const std::string& bytes);

/// Lower-case hex SHA-256 of the file's contents; throws InputError naming the file when it
/// cannot be read.
std::string sha256OfFile(const std::string& path);

}  // namespace rea::io
