#include "rea/model/marker_set.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace rea::model {

int MarkerSet::find(const std::string& name) const {
  for (size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == name) return int(i);
  return -1;
}

void MarkerSet::checkAgainst(const Model& model) const {
  for (const MarkerDef& m : markers)
    if (!model.links.count(m.body))
      throw ModelError(source + ": marker '" + m.name + "': body '" + m.body + "' is not a link of model " +
                       model.source);
}

namespace {

/// The report group of a marker whose set names none, from its body's OpenSim-style name.
std::string groupOfBody(const std::string& body) {
  const std::pair<const char*, const char*> prefixes[] = {
      {"pelvis", "pelvis"}, {"femur", "thigh"}, {"tibia", "shank"}, {"talus", "foot"},
      {"calcn", "foot"},    {"toes", "foot"},   {"humerus", "arm"}, {"ulna", "arm"},
      {"radius", "arm"},    {"hand", "arm"},    {"torso", "trunk"}, {"lower_torso", "trunk"}};
  for (const auto& [prefix, group] : prefixes)
    if (body.rfind(prefix, 0) == 0) return group;
  return "";
}

std::string at(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? file + ":" + std::to_string(mark.line + 1) : file;
}

/// The segment groups the IK weights and reports use; any other name would be silently ignored.
std::string knownGroup(const std::string& where, const YAML::Node& group) {
  const char* known[] = {"pelvis", "thigh", "shank", "foot", "arm", "trunk"};
  const std::string g = group.IsScalar() ? group.Scalar() : std::string("(not a name)");
  for (const char* k : known)
    if (g == k) return g;
  throw ModelError(where + ": group '" + g +
                   "' is not one the tools know (expected pelvis, "
                   "thigh, shank, foot, arm or trunk)");
}

MarkerDef parseMarker(const std::string& file, const std::string& name, const YAML::Node& n) {
  const std::string where = at(file, n) + ": marker '" + name + "'";
  if (!n.IsMap()) throw ModelError(where + ": expected a map {body, offset, ...}");
  MarkerDef m;
  m.name = name;
  if (!n["body"] || !n["body"].IsScalar()) throw ModelError(where + ": missing field 'body'");
  m.body = n["body"].as<std::string>();
  const YAML::Node off = n["offset"];
  if (!off || !off.IsSequence() || off.size() != 3)
    throw ModelError(where + ": field 'offset' must be a list of 3 numbers (metres)");
  for (int k = 0; k < 3; ++k) {
    try {
      m.offset[k] = off[k].as<double>();
    } catch (const YAML::Exception&) {
      throw ModelError(where + ": offset[" + std::to_string(k) + "] is not a number");
    }
    if (!std::isfinite(m.offset[k])) throw ModelError(where + ": offset is not finite");
  }
  m.group = n["group"] ? knownGroup(where, n["group"]) : groupOfBody(m.body);
  if (n["static_only"]) {
    try {
      m.static_only = n["static_only"].as<bool>();
    } catch (const YAML::Exception&) {
      throw ModelError(where + ": field 'static_only' must be true or false");
    }
  }
  return m;
}

}  // namespace

MarkerSet loadMarkerSet(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ModelError(path + ": cannot open marker-set file");
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML (" + e.msg + ")");
  }
  MarkerSet set;
  set.source = path;
  if (!root.IsMap() || !root["markers"] || !root["markers"].IsMap())
    throw ModelError(path + ": expected a top-level map with a 'markers' map");
  if (root["model"]) set.model = root["model"].as<std::string>();
  for (const auto& kv : root["markers"]) {
    if (!kv.first.IsScalar()) throw ModelError(at(path, kv.first) + ": expected a marker name as key");
    const std::string name = kv.first.Scalar();
    if (set.find(name) >= 0) throw ModelError(at(path, kv.first) + ": marker '" + name + "' is listed twice");
    set.markers.push_back(parseMarker(path, name, kv.second));
  }
  if (set.markers.empty()) throw ModelError(path + ": the marker set lists no markers");
  return set;
}

void saveMarkerSet(const MarkerSet& set, const std::string& path, const std::string& comment) {
  std::ostringstream out;
  out.precision(9);
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  if (!set.model.empty()) out << "model: " << set.model << "\n";
  out << "markers:\n";
  for (const MarkerDef& m : set.markers) {
    out << "  " << m.name << ": {body: " << m.body << ", offset: [" << m.offset.x() << ", " << m.offset.y() << ", "
        << m.offset.z() << "]";
    if (!m.group.empty()) out << ", group: " << m.group;
    if (m.static_only) out << ", static_only: true";
    out << "}\n";
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << out.str();
    if (!f.good()) throw ModelError(path + ": cannot write marker-set file");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw ModelError(path + ": cannot move the written file into place");
  }
}

}  // namespace rea::model
