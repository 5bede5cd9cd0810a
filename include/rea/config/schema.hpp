// A config section's keys declared once: dotted key, kind, unit, range, whether it is a path, one
// line of documentation, how it sets the options struct and how it shows the value. From the one
// table: parsing with range checks (file:line: key: expected ..., unknown keys with a
// suggestion), the effective config with defaults filled (--print-config), the Markdown
// reference (docs/config.md, checked by a test) and the list of path keys (the batch's).
//
//   Schema<RunConfig> s("rea");
//   s.integer("solver.max_iterations", "", {0, 100000}, "iterations of the enhanced solve",
//             [](RunConfig& c, int v) { c.solver.max_iterations = v; },
//             [](const RunConfig& c) { return show(c.solver.max_iterations); });
//   RunConfig c = s.parse(node, RunConfig{});
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rea/config/config.hpp"

namespace rea::config {

/// An interval of allowed numbers; open ends exclude the bound.
struct Range {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string why;  ///< what the range protects, quoted in the error

  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const;
};

/// A number shown as YAML (shortest round-trip form).
std::string show(double v);
std::string show(int v);
std::string show(bool v);
std::string quoted(const std::string& s);
/// A path as YAML: absolute (the printed config reads the same from anywhere), ~ when unset.
std::string showPath(const std::string& p);
/// {name: value, ...} and [a, b, ...] as YAML flow collections.
std::string showMap(const std::map<std::string, double>& m);
std::string showPairs(const std::vector<std::pair<std::string, double>>& m);
std::string showList(const std::vector<std::string>& v);

/// A map of names to weights, each a finite number >= 0 (in the file's order).
std::vector<std::pair<std::string, double>> weightMap(const ConfigNode& node);

/// Ranges of the schemas: [lo, inf), (lo, inf).
Range atLeast(double lo);
Range above(double lo);

enum class Kind { Number, Integer, Boolean, Text, Path, Structure };

template <class C>
class Schema {
 public:
  struct Key {
    std::string path;  ///< dotted, within the section
    Kind kind;
    std::string unit;  ///< "s", "mm", "N m", ... ("" for none)
    Range range;
    bool required = false;
    std::string doc;
    std::function<void(C&, const ConfigNode&)> set;  ///< after the kind and range checks
    std::function<std::string(const C&)> get;        ///< the value as YAML
  };

  explicit Schema(std::string section) : section_(std::move(section)) {}

  void number(const std::string& path, const std::string& unit, Range r, const std::string& doc,
              std::function<void(C&, double)> set, std::function<std::string(const C&)> get) {
    add({path, Kind::Number, unit, r, false, doc, [set, r](C& c, const ConfigNode& n) { set(c, checkedNumber(n, r)); },
         get});
  }
  /// A number whose setter also keeps the node (for messages naming its place later).
  void numberAt(const std::string& path, const std::string& unit, Range r, const std::string& doc,
                std::function<void(C&, double, const ConfigNode&)> set, std::function<std::string(const C&)> get) {
    add({path, Kind::Number, unit, r, false, doc,
         [set, r](C& c, const ConfigNode& n) { set(c, checkedNumber(n, r), n); }, get});
  }
  void integer(const std::string& path, const std::string& unit, Range r, const std::string& doc,
               std::function<void(C&, int)> set, std::function<std::string(const C&)> get) {
    add({path, Kind::Integer, unit, r, false, doc,
         [set, r](C& c, const ConfigNode& n) { set(c, checkedInteger(n, r)); }, get});
  }
  void boolean(const std::string& path, const std::string& doc, std::function<void(C&, bool)> set,
               std::function<std::string(const C&)> get) {
    add({path, Kind::Boolean, "", Range(), false, doc, [set](C& c, const ConfigNode& n) { set(c, n.boolean()); }, get});
  }
  /// A scalar text; `choices` non-empty: one of them.
  void text(const std::string& path, std::vector<std::string> choices, const std::string& doc,
            std::function<void(C&, const std::string&)> set, std::function<std::string(const C&)> get) {
    std::string d = doc;
    if (!choices.empty()) d += " (one of: " + join(choices, ", ") + ")";
    add({path, Kind::Text, "", Range(), false, d,
         [set, choices](C& c, const ConfigNode& n) {
           const std::string v = n.string();
           if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end())
             n.fail("expected " + alternatives(choices) + ", got '" + v + "'");
           set(c, v);
         },
         get});
  }
  /// A file path, relative to the config file's directory.
  void path(const std::string& path, bool required, const std::string& doc,
            std::function<void(C&, const std::string&)> set, std::function<std::string(const C&)> get) {
    add({path, Kind::Path, "", Range(), required, doc, [set](C& c, const ConfigNode& n) { set(c, n.path()); }, get});
  }
  /// A key whose value is a list or a map of its own (read by `set`, which checks it).
  void structure(const std::string& path, const std::string& doc, std::function<void(C&, const ConfigNode&)> set,
                 std::function<std::string(const C&)> get) {
    add({path, Kind::Structure, "", Range(), false, doc, set, get});
  }
  /// A key of any kind whose setter reads the node itself (to keep its place for later messages,
  /// or to check what the plain kinds cannot); `range` is shown, not checked.
  void custom(const std::string& path, Kind kind, const std::string& unit, bool required, const std::string& doc,
              std::function<void(C&, const ConfigNode&)> set, std::function<std::string(const C&)> get) {
    add({path, kind, unit, Range(), required, doc, set, get});
  }
  /// A rule across keys, checked after every key is read (`node` is the section).
  void rule(std::function<void(const C&, const ConfigNode&)> check) { rules_.push_back(check); }

  /// The section's options: `start` with every key of `node` applied, every rule checked.
  C parse(const ConfigNode& node, C start) const {
    if (!node.isMap()) node.fail("expected a map of keys");
    walk(node, "", start);
    for (const Key& k : keys_)
      if (k.required && !present(node, k.path)) node.fail("missing required key '" + k.path + "'");
    for (const auto& r : rules_) r(start, node);
    return start;
  }

  /// The effective config as YAML: every key with its value (defaults filled).
  std::string print(const C& c) const {
    std::ostringstream out;
    out << section_ << ":\n";
    std::vector<std::string> open;
    for (const Key& k : keys_) {
      const std::vector<std::string> parts = split(k.path);
      size_t common = 0;
      while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
      open.resize(common);
      for (size_t i = common; i + 1 < parts.size(); ++i) {
        out << std::string(2 * (i + 1), ' ') << parts[i] << ":\n";
        open.push_back(parts[i]);
      }
      out << std::string(2 * parts.size(), ' ') << parts.back() << ": " << k.get(c) << "\n";
    }
    return out.str();
  }

  /// The reference table in Markdown, defaults from `defaults`.
  std::string markdown(const C& defaults) const {
    std::ostringstream out;
    out << "| key | kind | unit | default | allowed | what |\n|---|---|---|---|---|---|\n";
    for (const Key& k : keys_) {
      std::string def = k.required ? "required" : k.get(defaults);
      for (char& ch : def)
        if (ch == '|') ch = '/';
      std::string doc;
      for (char ch : k.doc) doc += ch == '|' ? std::string("\\|") : std::string(1, ch);  // a cell, not a column
      out << "| `" << section_ << "." << k.path << "` | " << kindName(k.kind) << " | " << k.unit << " | `" << def
          << "` | " << (k.kind == Kind::Number || k.kind == Kind::Integer ? k.range.text() : "") << " | " << doc
          << " |\n";
    }
    return out.str();
  }

  /// The last component of every path key (what the batch makes absolute).
  std::set<std::string> pathKeys() const {
    std::set<std::string> out;
    for (const Key& k : keys_)
      if (k.kind == Kind::Path) out.insert(split(k.path).back());
    return out;
  }

  const std::vector<Key>& keys() const { return keys_; }

 private:
  void add(Key k) { keys_.push_back(std::move(k)); }

  static std::string join(const std::vector<std::string>& v, const std::string& sep) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
    return s;
  }
  static std::string alternatives(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : i + 1 == v.size() ? " or " : ", ") + v[i];
    return s;
  }
  static std::vector<std::string> split(const std::string& path) {
    std::vector<std::string> out;
    std::stringstream ss(path);
    for (std::string part; std::getline(ss, part, '.');) out.push_back(part);
    return out;
  }
  static const char* kindName(Kind k) {
    switch (k) {
      case Kind::Number:
        return "number";
      case Kind::Integer:
        return "integer";
      case Kind::Boolean:
        return "boolean";
      case Kind::Text:
        return "text";
      case Kind::Path:
        return "path";
      case Kind::Structure:
        return "list / map";
    }
    return "";
  }
  static double checkedNumber(const ConfigNode& n, const Range& r) {
    const double v = n.number();
    if (!r.contains(v)) {
      std::ostringstream m;
      const std::string t = r.text();
      m << "expected a number " << (t[0] == '(' || t[0] == '[' ? "in " : "") << t
        << (r.why.empty() ? "" : " (" + r.why + ")") << ", got " << show(v);
      n.fail(m.str());
    }
    return v;
  }
  static int checkedInteger(const ConfigNode& n, const Range& r) {
    const int v = n.integer();
    if (!r.contains(v)) {
      std::ostringstream m;
      if (std::isinf(r.hi))
        m << "expected a whole number >= " << show(r.lo);
      else
        m << "expected a whole number in " << show(r.lo) << ".." << show(r.hi);
      m << (r.why.empty() ? "" : " (" + r.why + ")") << ", got " << v;
      n.fail(m.str());
    }
    return v;
  }
  // Recursive, never assigning a ConfigNode: assignment of the YAML nodes beneath writes
  // through to the document.
  static bool present(const ConfigNode& node, const std::string& path) {
    const size_t dot = path.find('.');
    const std::string head = path.substr(0, dot);
    if (!node.isMap() || !node.has(head)) return false;
    return dot == std::string::npos || present(node[head], path.substr(dot + 1));
  }

  /// Applies each entry of `node` (at `prefix`): a declared key, or a group of them; anything else
  /// is an unknown key (with a suggestion among this level's names).
  void walk(const ConfigNode& node, const std::string& prefix, C& c) const {
    std::vector<std::string> names;
    for (const Key& k : keys_)
      if (k.path.rfind(prefix, 0) == 0) {
        const std::string rest = k.path.substr(prefix.size());
        const std::string name = rest.substr(0, rest.find('.'));
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
      }
    node.rejectUnknownKeys(names);
    for (const auto& [name, child] : node.entries()) {
      const std::string path = prefix + name;
      const Key* key = nullptr;
      for (const Key& k : keys_)
        if (k.path == path) key = &k;
      if (key) {
        if (child.present()) key->set(c, child);
      } else {
        if (!child.isMap()) child.fail("expected a map of keys");
        walk(child, path + ".", c);
      }
    }
  }

  std::string section_;
  std::vector<Key> keys_;
  std::vector<std::function<void(const C&, const ConfigNode&)>> rules_;
};

}  // namespace rea::config
