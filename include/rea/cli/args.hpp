// Command-line parsing shared by the thin apps: --key=value or --key value, every key checked
// against the app's list so a typo is an error, not a silently ignored option.
#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace rea::cli {

class ArgError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  Args(int argc, char** argv, const std::vector<std::string>& allowed);

  bool has(const std::string& key) const { return values_.count(key) > 0; }
  std::string required(const std::string& key) const;
  std::string value(const std::string& key, const std::string& fallback) const;
  double number(const std::string& key) const;
  /// Comma-separated strings; an empty value gives an empty list.
  std::vector<std::string> list(const std::string& key) const;
  /// Comma-separated numbers, each checked; `fallback` when the key is absent.
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback = {}) const;

 private:
  std::map<std::string, std::string> values_;
};

/// Exit codes of every command (docs/commands.md).
constexpr int kExitOk = 0;         ///< success
constexpr int kExitFailed = 1;     ///< the solve failed or diverged, a write failed
constexpr int kExitInput = 2;      ///< bad input or arguments: the message names file, line or field
constexpr int kExitInternal = 70;  ///< a broken invariant of the program (EX_SOFTWARE): a bug

/// The program's name without its directory.
std::string programName(const std::string& argv0);

/// Parses arguments and runs `body`; prints usage on stdout for --help / -h (exit 0) and the
/// version line for --version (cli/version.hpp). Errors go to stderr as "program: error: ...":
/// ArgError (with the usage; unknown options with the nearest allowed one) and input errors exit
/// 2; std::out_of_range, length_error and bad_alloc (lookups past what exists, a bug) are
/// "program: internal error: ..." with exit 70. Never lets an exception escape.
int runMain(int argc, char** argv, const char* usage, const std::vector<std::string>& allowed,
            const std::function<int(const Args&)>& body);

}  // namespace rea::cli
