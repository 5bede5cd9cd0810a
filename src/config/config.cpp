#include "rea/config/config.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace rea::config {
namespace {

int lineOf(const YAML::Node& node, int fallback) {
  if (!node.IsDefined()) return fallback;
  const int line = node.Mark().line;  // 0-based; -1 when unknown
  return line >= 0 ? line + 1 : fallback;
}

std::string joinKey(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string shorten(const std::string& s) { return s.size() <= 40 ? s : s.substr(0, 37) + "..."; }

std::string kindName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + shorten(node.Scalar()) + "'";
    default:
      return "nothing";
  }
}

// Levenshtein distance, to suggest the intended key for a typo.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string joinList(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

constexpr std::size_t kMaxConfigBytes = 1u << 20;
constexpr std::size_t kMaxConfigNodes = 100000;

/// yaml-cpp keeps both entries of a repeated key (lookups see the first); aliases share nodes,
/// so a walk counts visits to stop an alias bomb. Iterative, so depth costs no stack.
void rejectDuplicateKeys(const YAML::Node& root, const std::string& name) {
  std::vector<YAML::Node> todo{root};
  std::size_t visited = 0;
  while (!todo.empty()) {
    const YAML::Node node = todo.back();
    todo.pop_back();
    if (++visited > kMaxConfigNodes)
      throw ConfigError(name + ": more than " + std::to_string(kMaxConfigNodes) +
                        " values (aliases expanding?); a run config is far smaller");
    if (node.IsSequence())
      for (const auto& element : node) todo.push_back(element);
    if (!node.IsMap()) continue;
    std::map<std::string, int> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      todo.push_back(it->second);
      if (!it->first.IsScalar()) continue;
      const int line = lineOf(it->first, 0);
      const auto [prev, fresh] = seen.emplace(it->first.Scalar(), line);
      if (!fresh)
        throw ConfigError(name + ":" + std::to_string(line) + ": key '" + it->first.Scalar() +
                          "' appears twice in one map (first on line " + std::to_string(prev->second) + "); keep one");
    }
  }
}

/// Config text is typed by hand: a control byte (a NUL, an escape) is never meant, and a NUL
/// would cut a file name short in the OS.
bool hasControlByte(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && c != '\t') || u == 0x7f;
  });
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<const Source> source, YAML::Node node, std::string key_path, int line)
    : source_(std::move(source)), node_(std::move(node)), key_path_(std::move(key_path)), line_(line) {}

ConfigNode ConfigNode::load(const std::string& file) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(file, ec);
  if (!ec && bytes > kMaxConfigBytes)
    throw ConfigError(file + ": " + std::to_string(bytes) + " bytes, more than the limit of " +
                      std::to_string(kMaxConfigBytes) + " for a run config");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file + ": cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::path dir = std::filesystem::path(file).parent_path();
  return parse(text.str(), file, dir.empty() ? "." : dir.string());
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& name, const std::string& base_dir) {
  auto source = std::make_shared<const Source>(Source{name, base_dir});
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(name + ": " + std::to_string(text.size()) + " bytes, more than the limit of " +
                      std::to_string(kMaxConfigBytes) + " for a run config");
  try {
    YAML::Node root = YAML::Load(text);
    rejectDuplicateKeys(root, name);
    return ConfigNode(source, root, "", lineOf(root, 1));
  } catch (const YAML::Exception& e) {
    std::string message = name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg;
    throw ConfigError(message);
  }
}

bool ConfigNode::present() const { return node_.IsDefined() && !node_.IsNull(); }
bool ConfigNode::isMap() const { return node_.IsMap(); }
bool ConfigNode::isSequence() const { return node_.IsSequence(); }
bool ConfigNode::isScalar() const { return node_.IsScalar(); }

std::size_t ConfigNode::size() const { return (node_.IsMap() || node_.IsSequence()) ? node_.size() : 0; }

std::string ConfigNode::file() const { return source_ ? source_->file : "<config>"; }
std::string ConfigNode::baseDir() const { return source_ ? source_->baseDir : "."; }
int ConfigNode::line() const { return line_; }

std::string ConfigNode::where() const {
  std::string out = file();
  if (line_ > 0) out += ":" + std::to_string(line_);
  if (!key_path_.empty()) out += ": " + key_path_;
  return out;
}

void ConfigNode::fail(const std::string& message) const { throw ConfigError(where() + ": " + message); }

void ConfigNode::failExpected(const char* expected) const {
  if (!present()) fail(std::string("missing value: expected ") + expected);
  fail(std::string("expected ") + expected + ", got " + kindName(node_));
}

ConfigNode ConfigNode::child(const YAML::Node& node, const std::string& key_path) const {
  return ConfigNode(source_, node, key_path, lineOf(node, line_));
}

bool ConfigNode::has(const std::string& key) const { return optional(key).present(); }

ConfigNode ConfigNode::optional(const std::string& key) const {
  const std::string path = joinKey(key_path_, key);
  if (!present()) return ConfigNode(source_, YAML::Node(YAML::NodeType::Undefined), path, line_);
  if (!node_.IsMap()) failExpected(("a map (looking up '" + key + "')").c_str());
  // Iterate rather than node_[key]: a const lookup of an absent key yields a node without a mark.
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      ConfigNode out = child(it->second, path);
      if (!it->second.IsDefined() || it->second.IsNull()) out.line_ = lineOf(it->first, line_);
      return out;
    }
  }
  return ConfigNode(source_, YAML::Node(YAML::NodeType::Undefined), path, line_);
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  ConfigNode out = optional(key);
  if (!out.present()) {
    ConfigNode at = *this;  // a null value is reported at its key's line
    at.line_ = out.line_;
    at.fail("missing required field '" + key + "'");
  }
  return out;
}

ConfigNode ConfigNode::operator[](std::size_t index) const {
  if (!node_.IsSequence()) failExpected("a sequence");
  if (index >= node_.size()) {
    fail("expected at least " + std::to_string(index + 1) + " elements, got " + std::to_string(node_.size()));
  }
  return child(node_[index], key_path_ + "[" + std::to_string(index) + "]");
}

std::string ConfigNode::scalarOrFail(const char* expected) const {
  if (!node_.IsScalar()) failExpected(expected);
  return node_.Scalar();
}

double ConfigNode::number() const {
  const std::string text = scalarOrFail("a number");
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double value = 0;
  in >> value;
  if (in.fail() || !(in >> std::ws).eof()) failExpected("a number");
  if (!std::isfinite(value)) failExpected("a finite number");
  return value;
}

double ConfigNode::positive() const {
  scalarOrFail("a positive number");
  try {
    const double value = number();
    if (value > 0) return value;
  } catch (const ConfigError&) {}
  failExpected("a positive number");
}

double ConfigNode::nonNegative() const {
  scalarOrFail("a non-negative number");
  try {
    const double value = number();
    if (value >= 0) return value;
  } catch (const ConfigError&) {}
  failExpected("a non-negative number");
}

int ConfigNode::integer() const {
  const std::string text = scalarOrFail("an integer");
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  const bool whole = !text.empty() && end && *end == '\0';
  if (!whole || errno == ERANGE || value < INT_MIN || value > INT_MAX) failExpected("an integer");
  return static_cast<int>(value);
}

bool ConfigNode::boolean() const {
  scalarOrFail("true or false");
  bool value = false;
  if (!YAML::convert<bool>::decode(node_, value)) failExpected("true or false");
  return value;
}

std::string ConfigNode::string() const {
  const std::string text = scalarOrFail("a string");
  if (hasControlByte(text)) fail("expected text without control bytes, got '" + text + "'");
  return text;
}

std::string ConfigNode::path() const {
  const std::string text = scalarOrFail("a file path");
  if (text.empty()) failExpected("a file path");
  if (hasControlByte(text)) fail("expected a file path without control bytes, got '" + text + "'");
  std::filesystem::path p(text);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (std::filesystem::path(baseDir()) / p).lexically_normal().string();
}

std::vector<double> ConfigNode::numbers(std::size_t expected) const {
  if (!node_.IsSequence()) {
    failExpected(expected ? ("a sequence of " + std::to_string(expected) + " numbers").c_str()
                          : "a sequence of numbers");
  }
  if (expected && node_.size() != expected) {
    fail("expected " + std::to_string(expected) + " numbers, got " + std::to_string(node_.size()));
  }
  std::vector<double> out;
  for (const ConfigNode& element : elements()) out.push_back(element.number());
  return out;
}

std::vector<std::string> ConfigNode::strings() const {
  std::vector<std::string> out;
  for (const ConfigNode& element : elements()) out.push_back(element.string());
  return out;
}

std::vector<std::pair<std::string, ConfigNode>> ConfigNode::entries() const {
  std::vector<std::pair<std::string, ConfigNode>> out;
  if (!present()) return out;
  if (!node_.IsMap()) failExpected("a map");
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    ConfigNode key = child(it->first, key_path_);
    if (!it->first.IsScalar()) key.fail("expected a scalar key, got " + kindName(it->first));
    const std::string name = it->first.Scalar();
    ConfigNode value = child(it->second, joinKey(key_path_, name));
    if (!it->second.IsDefined() || it->second.IsNull()) value.line_ = key.line_;
    out.emplace_back(name, value);
  }
  return out;
}

std::vector<ConfigNode> ConfigNode::elements() const {
  if (!node_.IsSequence()) failExpected("a sequence");
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.push_back(child(node_[i], key_path_ + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  for (const auto& entry : entries()) out.push_back(entry.first);
  return out;
}

void ConfigNode::rejectUnknownKeys(std::initializer_list<std::string> allowed) const {
  rejectUnknownKeys(std::vector<std::string>(allowed));
}

void ConfigNode::rejectUnknownKeys(const std::vector<std::string>& allowed) const {
  for (const auto& [key, value] : entries()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string hint;
    std::size_t best = 3;  // suggest only near misses
    for (const auto& candidate : allowed) {
      const std::size_t d = editDistance(key, candidate);
      if (d < best) best = d, hint = "; did you mean '" + candidate + "'?";
    }
    ConfigNode at = *this;  // report at the key's line, under the parent's path
    at.line_ = value.line_;
    at.fail("unknown key '" + key + "'" + hint + " (allowed: " + joinList(allowed) + ")");
  }
}

}  // namespace rea::config
