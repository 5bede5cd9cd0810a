#include "rea/config/schema.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace rea::config {

std::string show(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  char buf[64];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string show(int v) { return std::to_string(v); }
std::string show(bool v) { return v ? "true" : "false"; }

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string showPath(const std::string& p) {
  return p.empty() ? "~" : quoted(std::filesystem::absolute(p).lexically_normal().string());
}

std::string showMap(const std::map<std::string, double>& m) {
  std::string s = "{";
  for (const auto& [k, v] : m) s += (s.size() > 1 ? ", " : "") + k + ": " + show(v);
  return s + "}";
}

std::string showPairs(const std::vector<std::pair<std::string, double>>& m) {
  std::string s = "{";
  for (const auto& [k, v] : m) s += (s.size() > 1 ? ", " : "") + k + ": " + show(v);
  return s + "}";
}

std::string showList(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s + "]";
}

std::vector<std::pair<std::string, double>> weightMap(const ConfigNode& node) {
  if (!node.isMap()) node.fail("expected a map of names to weights");
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [key, value] : node.entries()) out.emplace_back(key, value.nonNegative());
  return out;
}

Range atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false, ""}; }
Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false, ""}; }

std::string Range::text() const {
  if (std::isinf(lo) && std::isinf(hi)) return "any";
  if (std::isinf(hi)) return std::string(lo_open ? "> " : ">= ") + show(lo);
  if (std::isinf(lo)) return std::string(hi_open ? "< " : "<= ") + show(hi);
  return std::string(lo_open ? "(" : "[") + show(lo) + ", " + show(hi) + (hi_open ? ")" : "]");
}

}  // namespace rea::config
