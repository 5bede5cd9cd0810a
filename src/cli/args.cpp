#include "rea/cli/args.hpp"

#include "rea/cli/version.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <iostream>
#include <new>
#include <stdexcept>
#include <vector>

namespace rea::cli {

namespace {

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// "; did you mean --x?" for the nearest allowed option within two edits, else "".
std::string suggestion(const std::string& key, const std::vector<std::string>& allowed) {
  std::string best;
  size_t distance = 3;
  for (const std::string& a : allowed) {
    const size_t d = editDistance(key, a);
    if (d < distance) distance = d, best = a;
  }
  return best.empty() ? "" : "; did you mean --" + best + "?";
}

}  // namespace

Args::Args(int argc, char** argv, const std::vector<std::string>& allowed) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h") arg = "--help";
    if (arg.rfind("--", 0) != 0) throw ArgError("unexpected argument '" + arg + "'");
    arg = arg.substr(2);
    std::string key = arg, val;
    const size_t eq = arg.find('=');
    if (eq != std::string::npos) {
      key = arg.substr(0, eq);
      val = arg.substr(eq + 1);
    } else if (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) {
      val = argv[++i];
    }
    bool known = key == "help" || key == "version";
    for (const auto& a : allowed) known = known || a == key;
    if (!known) throw ArgError("unknown option --" + key + suggestion(key, allowed));
    values_[key] = val;
  }
}

std::string Args::required(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end() || it->second.empty()) throw ArgError("missing --" + key);
  return it->second;
}

std::string Args::value(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

namespace {
double parseNumber(const std::string& key, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw ArgError("--" + key + ": '" + text + "' is not a finite number");
  return v;
}
}  // namespace

double Args::number(const std::string& key) const { return parseNumber(key, required(key)); }

std::vector<std::string> Args::list(const std::string& key) const {
  std::vector<std::string> out;
  const std::string s = value(key, "");
  size_t start = 0;
  while (!s.empty() && start <= s.size()) {
    const size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<double> Args::numbers(const std::string& key, const std::vector<double>& fallback) const {
  if (!has(key)) return fallback;
  std::vector<double> out;
  for (const auto& item : list(key)) out.push_back(parseNumber(key, item));
  return out;
}

std::string programName(const std::string& argv0) {
  const size_t slash = argv0.find_last_of('/');
  return slash == std::string::npos ? argv0 : argv0.substr(slash + 1);
}

int runMain(int argc, char** argv, const char* usage, const std::vector<std::string>& allowed,
            const std::function<int(const Args&)>& body) {
  const std::string prog = programName(argc > 0 ? argv[0] : "rea");
  try {
    const Args args(argc, argv, allowed);
    if (args.has("help")) {
      std::cout << usage;
      return kExitOk;
    }
    if (args.has("version")) {
      std::cout << versionLine(prog) << "\n";
      return kExitOk;
    }
    return body(args);
  } catch (const ArgError& e) {
    std::cerr << prog << ": error: " << e.what() << "\n" << usage;
    return kExitInput;
  } catch (const std::out_of_range& e) {
    // An index or a lookup past what exists (vector::at, map::at, an unknown output role): a
    // broken invariant of the program, not of the input (whose errors name file and field).
    std::cerr << prog << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::length_error& e) {
    std::cerr << prog << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::bad_alloc&) {
    std::cerr << prog << ": internal error: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    // The library's errors name bad input (file, line or field): exit 2 as for bad arguments,
    // so scripts can tell input problems from failed solves (1) and crashes.
    std::cerr << prog << ": error: " << e.what() << "\n";
    return kExitInput;
  }
}

std::string versionLine(const std::string& program) {
  return programName(program) + " " + version() + " (commit " + commit() + ")";
}

}  // namespace rea::cli
