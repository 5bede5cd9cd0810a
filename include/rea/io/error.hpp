// rea::io error and warning conventions.
//
// Every reader in rea::io reports bad input by throwing InputError. The message always names
// the file, where in it the problem is (line number, C3D byte offset or parameter, XML element)
// and what was expected, so a user can open the file and fix it. Problems with an obvious
// standard repair (a header row count that disagrees with the data, for instance) are repaired
// instead and described in a warning appended to the caller's Warnings vector (if one is given).
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace rea::io {

/// Control bytes (other than newline and tab) as \xHH, so a NUL or an escape sequence taken
/// from a file cannot cut a message short or rewrite the terminal.
inline std::string escapeControlBytes(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out.push_back(c);
    }
  }
  return out;
}

/// Thrown for any malformed, truncated or inconsistent input file. Control bytes in the
/// message are escaped.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(escapeControlBytes(what)) {}
};

/// Human-readable descriptions of the repairs a reader made; callers print or log them.
using Warnings = std::vector<std::string>;

}  // namespace rea::io
