// rea::config: a thin layer over yaml-cpp that remembers where every value came from.
//
// Why: a run config is written by hand, and a bad value must be reported the way a compiler
// reports a bad line -- file, line, key path, what was expected and what was found:
//
//   run.yaml:12: filter.markers_hz: expected a positive number, got 'six'
//
// A ConfigNode is cheap to copy (it shares the parsed document). Accessors convert strictly
// (no silent truncation of 2.5 to 2, no "yes" accepted as a number) and throw ConfigError.
// A key whose value is empty/null (`window:`) counts as absent: has() is false, get() falls
// back, operator[] reports it missing.
#pragma once

#include <yaml-cpp/yaml.h>

#include "rea/io/error.hpp"

#include <cstddef>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace rea::config {

/// Thrown for any unreadable, malformed or invalid configuration; the message starts with
/// "file:line: key.path: ". Control bytes in the message are escaped.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error(io::escapeControlBytes(what)) {}
};

class ConfigNode {
 public:
  /// An empty, absent node (present() is false).
  ConfigNode() = default;

  /// Parses a YAML file. Relative paths inside it (path()) resolve against its directory.
  static ConfigNode load(const std::string& file);
  /// Parses YAML text; `name` stands for the file in messages, `base_dir` resolves path().
  static ConfigNode parse(const std::string& text, const std::string& name = "<config>",
                          const std::string& base_dir = ".");

  /// False for a node returned by optional() whose key is absent or null.
  bool present() const;
  bool isMap() const;
  bool isSequence() const;
  bool isScalar() const;
  /// Number of map entries or sequence elements (0 for scalars and absent nodes).
  std::size_t size() const;

  /// True if this is a map holding `key` with a non-null value.
  bool has(const std::string& key) const;
  /// Required child: throws ConfigError naming the missing field.
  ConfigNode operator[](const std::string& key) const;
  /// Required sequence element.
  ConfigNode operator[](std::size_t index) const;
  /// Child that may be absent: check present() before converting.
  ConfigNode optional(const std::string& key) const;

  double number() const;       ///< finite number
  double positive() const;     ///< finite number > 0
  double nonNegative() const;  ///< finite number >= 0
  int integer() const;         ///< whole number in int range
  bool boolean() const;        ///< true/false/yes/no/on/off
  std::string string() const;  ///< scalar text
  /// Non-empty file path; a relative one is resolved against the config file's directory.
  std::string path() const;
  /// Sequence of numbers; with expected > 0 the length must be exactly `expected`.
  std::vector<double> numbers(std::size_t expected = 0) const;
  std::vector<std::string> strings() const;

  /// Typed value (T: double, int, bool, std::string, std::vector<double>,
  /// std::vector<std::string>).
  template <class T>
  T as() const;
  /// Value of an optional key, or `fallback` when absent.
  template <class T>
  T get(const std::string& key, T fallback) const {
    ConfigNode child = optional(key);
    return child.present() ? child.as<T>() : fallback;
  }
  std::string get(const std::string& key, const char* fallback) const { return get<std::string>(key, fallback); }

  /// Map entries in file order (an absent node has none). Throws if this is not a map.
  std::vector<std::pair<std::string, ConfigNode>> entries() const;
  /// Sequence elements. Throws if this is not a sequence.
  std::vector<ConfigNode> elements() const;
  /// Keys of a map, in file order.
  std::vector<std::string> keys() const;

  /// Throws for the first key not in `allowed` (so typos are errors, with a suggestion).
  void rejectUnknownKeys(std::initializer_list<std::string> allowed) const;
  void rejectUnknownKeys(const std::vector<std::string>& allowed) const;

  /// "file:line: key.path" (or "file:line" at the root): the prefix of every message.
  std::string where() const;
  std::string keyPath() const { return key_path_; }
  std::string file() const;
  /// Directory relative paths resolve against.
  std::string baseDir() const;
  /// 1-based line of this node (of the parent for absent nodes), 0 if unknown.
  int line() const;

  /// Throws ConfigError(where() + ": " + message).
  [[noreturn]] void fail(const std::string& message) const;

  /// The underlying yaml-cpp node, for code that needs more than the accessors.
  const YAML::Node& yaml() const { return node_; }

 private:
  struct Source {
    std::string file;
    std::string baseDir;
  };
  ConfigNode(std::shared_ptr<const Source> source, YAML::Node node, std::string key_path, int line);
  ConfigNode child(const YAML::Node& node, const std::string& key_path) const;
  std::string scalarOrFail(const char* expected) const;
  [[noreturn]] void failExpected(const char* expected) const;

  std::shared_ptr<const Source> source_;
  YAML::Node node_{YAML::NodeType::Undefined};
  std::string key_path_;
  int line_ = 0;  // 1-based, 0 unknown
};

template <class T>
T ConfigNode::as() const {
  if constexpr (std::is_same_v<T, double>) {
    return number();
  } else if constexpr (std::is_same_v<T, int>) {
    return integer();
  } else if constexpr (std::is_same_v<T, bool>) {
    return boolean();
  } else if constexpr (std::is_same_v<T, std::string>) {
    return string();
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    return numbers();
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    return strings();
  } else {
    static_assert(!sizeof(T*), "ConfigNode::as: unsupported type");
  }
}

}  // namespace rea::config
