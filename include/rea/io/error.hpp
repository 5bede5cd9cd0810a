// rea::io error and warning conventions.
//
// Every reader in rea::io reports bad input by throwing InputError. The message always names
// the file, where in it the problem is (line number, C3D byte offset or parameter, XML element)
// and what was expected, so a user can open the file and fix it. Problems with an obvious
// standard repair (a header row count that disagrees with the data, for instance) are repaired
// instead and described in a warning appended to the caller's Warnings vector (if one is given).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rea::io {

/// Thrown for any malformed, truncated or inconsistent input file.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Human-readable descriptions of the repairs a reader made; callers print or log them.
using Warnings = std::vector<std::string>;

}  // namespace rea::io
