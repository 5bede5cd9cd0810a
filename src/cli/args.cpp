#include "rea/cli/args.hpp"

#include "rea/cli/version.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace rea::cli {

Args::Args(int argc, char** argv, const std::vector<std::string>& allowed) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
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
    if (!known) throw ArgError("unknown option --" + key);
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

int runMain(int argc, char** argv, const char* usage, const std::vector<std::string>& allowed,
            const std::function<int(const Args&)>& body) {
  const std::string prog = argc > 0 ? argv[0] : "rea";
  try {
    const Args args(argc, argv, allowed);
    if (args.has("help")) {
      std::cout << usage;
      return 0;
    }
    if (args.has("version")) {
      std::cout << versionLine(prog) << "\n";
      return 0;
    }
    return body(args);
  } catch (const ArgError& e) {
    std::cerr << prog << ": " << e.what() << "\n" << usage;
    return 2;
  } catch (const std::exception& e) {
    // Everything the library throws names bad input (file, line or field): exit 2 as for
    // bad arguments, so scripts can tell input problems from crashes.
    std::cerr << prog << ": error: " << e.what() << "\n";
    return 2;
  }
}

std::string versionLine(const std::string& program) {
  const size_t slash = program.find_last_of('/');
  const std::string name = slash == std::string::npos ? program : program.substr(slash + 1);
  return name + " " + version() + " (commit " + commit() + ")";
}

}  // namespace rea::cli
