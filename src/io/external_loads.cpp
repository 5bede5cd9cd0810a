#include "rea/io/external_loads.hpp"

#include "rea/io/xml.hpp"
#include "text_util.hpp"

#include <algorithm>

namespace rea::io {

using namespace detail;

namespace {

std::string textOf(const XmlElement& el, const char* childName) {
  const XmlElement* c = el.child(childName);
  return c ? c->trimmedText() : std::string();
}

/// Two enabled forces reading the same force (or torque) columns would apply one load twice.
void rejectSharedColumns(const ExternalLoads& loads, const ExternalForceSpec& s, int line,
                         const std::vector<int>& lines, const std::string& path) {
  if (s.disabled) return;
  for (std::size_t k = 0; k < loads.forces.size(); ++k) {
    const ExternalForceSpec& o = loads.forces[k];
    if (o.disabled) continue;
    const bool force = o.forceIdentifier == s.forceIdentifier;
    const bool torque = !s.torqueIdentifier.empty() && o.torqueIdentifier == s.torqueIdentifier;
    if (force || torque)
      throw InputError(path + ":" + std::to_string(line) + ": ExternalForce \"" + s.name + "\" reads the same " +
                       (force ? "force" : "torque") + " columns (" + (force ? s.forceIdentifier : s.torqueIdentifier) +
                       ") as \"" + o.name + "\" on line " + std::to_string(lines[k]) +
                       ": the load would be applied twice (expected one ExternalForce per load)");
  }
}

}  // namespace

ExternalLoads readExternalLoads(const std::string& path) {
  const auto root = readXmlFile(path);
  const XmlElement* el = root->name == "ExternalLoads" ? root.get() : root->child("ExternalLoads");
  if (!el)
    throw InputError(path + ":" + std::to_string(root->line) +
                     ": expected an <ExternalLoads> "
                     "element (inside <OpenSimDocument>), found <" +
                     root->name + ">");
  ExternalLoads loads;
  std::vector<int> lines;  // of each ExternalForce kept, for messages
  loads.name = el->attribute("name");
  loads.datafile = textOf(*el, "datafile");
  const XmlElement* objects = el->child("objects");
  if (!objects) throw InputError(path + ":" + std::to_string(el->line) + ": <ExternalLoads> has no <objects>");
  for (const auto& child : objects->children) {
    if (child->name != "ExternalForce") continue;
    const XmlElement& f = *child;
    const std::string where = path + ":" + std::to_string(f.line) + ": ExternalForce \"" + f.attribute("name") + "\": ";
    ExternalForceSpec s;
    s.name = f.attribute("name");
    s.appliedToBody = textOf(f, "applied_to_body");
    if (const auto v = textOf(f, "force_expressed_in_body"); !v.empty()) s.forceExpressedInBody = v;
    if (const auto v = textOf(f, "point_expressed_in_body"); !v.empty()) s.pointExpressedInBody = v;
    s.forceIdentifier = textOf(f, "force_identifier");
    s.pointIdentifier = textOf(f, "point_identifier");
    s.torqueIdentifier = textOf(f, "torque_identifier");
    s.dataSourceName = textOf(f, "data_source_name");
    const std::string disabled = toLower(textOf(f, "isDisabled"));
    const std::string applies = toLower(textOf(f, "appliesForce"));
    if (!disabled.empty() && disabled != "true" && disabled != "false")
      throw InputError(where + "isDisabled must be true or false, found " + quote(disabled));
    if (!applies.empty() && applies != "true" && applies != "false")
      throw InputError(where + "appliesForce must be true or false, found " + quote(applies));
    s.disabled = disabled == "true" || applies == "false";
    if (s.appliedToBody.empty())
      throw InputError(where + "<applied_to_body> is missing or empty (expected a body name)");
    if (s.forceIdentifier.empty())
      throw InputError(where +
                       "<force_identifier> is missing or empty (expected a column "
                       "prefix such as ground_force_v)");
    rejectSharedColumns(loads, s, f.line, lines, path);
    lines.push_back(f.line);
    loads.forces.push_back(std::move(s));
  }
  if (loads.forces.empty())
    throw InputError(path + ":" + std::to_string(objects->line) + ": <objects> holds no <ExternalForce>");
  return loads;
}

const AppliedForce& GroundReactions::onBody(const std::string& body) const {
  for (const auto& f : forces)
    if (f.body == body) return f;
  std::string have;
  for (const auto& f : forces) have += (have.empty() ? "" : ", ") + f.body;
  throw InputError("GroundReactions: no load is applied to body \"" + body + "\" (loads act on: " + have + ")");
}

Eigen::Matrix3Xd GroundReactions::totalForce() const {
  Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, numSamples());
  for (const auto& f : forces) sum += f.force;
  return sum;
}

GroundReactions groundReactionsFrom(const ExternalLoads& loads, const Storage& st, const std::string& source) {
  GroundReactions gr;
  gr.times = st.time;
  const Eigen::Index n = st.time.size();
  for (const auto& s : loads.forces) {
    if (s.disabled) continue;
    const std::string who = "ExternalForce \"" + s.name + "\" (" + s.appliedToBody + ")";
    for (const auto* frame : {&s.forceExpressedInBody, &s.pointExpressedInBody})
      if (*frame != "ground")
        throw InputError(who + ": expressed in body \"" + *frame +
                         "\"; only ground is "
                         "supported by rea::io (transform with the model first)");
    auto columns = [&](const std::string& prefix, const char* what) {
      Eigen::Matrix3Xd m(3, n);
      std::string missing;
      for (int k = 0; k < 3; ++k) {
        const std::string label = prefix + "xyz"[k];
        const int c = st.columnIndex(label);
        if (c < 0)
          missing += (missing.empty() ? "" : ", ") + label;
        else
          m.row(k) = st.data.col(c).transpose();
      }
      if (!missing.empty())
        throw InputError(source + ": " + who + " " + what + " identifier \"" + prefix + "\" needs column(s) " +
                         missing + ", which the file does not have");
      return m;
    };
    AppliedForce af;
    af.name = s.name;
    af.body = s.appliedToBody;
    af.force = columns(s.forceIdentifier, "force");
    if (s.pointIdentifier.empty())
      throw InputError(source + ": " + who +
                       " has no point_identifier; rea::io needs the point "
                       "of application (centre of pressure) columns");
    af.point = columns(s.pointIdentifier, "point");
    af.torque = s.torqueIdentifier.empty() ? Eigen::Matrix3Xd::Zero(3, n) : columns(s.torqueIdentifier, "torque");
    gr.forces.push_back(std::move(af));
  }
  if (gr.forces.empty()) throw InputError(source + ": every ExternalForce is disabled");
  return gr;
}

std::vector<std::string> groundReactionPrefixes(const Storage& st) {
  const std::string force = "ground_force_vx";
  std::vector<std::string> out;
  for (const std::string& label : st.labels) {
    if (label.size() < force.size() || label.compare(label.size() - force.size(), force.size(), force) != 0) continue;
    const std::string prefix = label.substr(0, label.size() - force.size());
    bool complete = true;
    for (const char* rest :
         {"ground_force_vy", "ground_force_vz", "ground_force_px", "ground_force_py", "ground_force_pz"})
      complete = complete && st.columnIndex(prefix + rest) >= 0;
    if (complete) out.push_back(prefix);
  }
  return out;
}

namespace {

std::string groupList(const std::vector<std::string>& prefixes) {
  std::string s;
  for (const std::string& p : prefixes) s += (s.empty() ? "" : ", ") + quote(p);
  return s.empty() ? "none" : s;
}

}  // namespace

GroundReactions groundReactionsFromPrefixes(const Storage& st,
                                            const std::vector<std::pair<std::string, std::string>>& prefix_body,
                                            const std::string& source) {
  const std::vector<std::string> found = groundReactionPrefixes(st);
  ExternalLoads loads;
  for (const auto& [prefix, body] : prefix_body) {
    if (std::find(found.begin(), found.end(), prefix) == found.end())
      throw InputError(source + ": no column group with prefix " + quote(prefix) + " (expected " + prefix +
                       "ground_force_vx/vy/vz and " + prefix +
                       "ground_force_px/py/pz; the file's groups: " + groupList(found) + ")");
    ExternalForceSpec spec;
    spec.name = prefix + "ground_force";
    spec.appliedToBody = body;
    spec.forceIdentifier = prefix + "ground_force_v";
    spec.pointIdentifier = prefix + "ground_force_p";
    for (const char* axis : {"x", "y", "z"})
      if (st.columnIndex(prefix + "ground_torque_" + axis) >= 0) spec.torqueIdentifier = prefix + "ground_torque_";
    loads.forces.push_back(spec);
  }
  if (loads.forces.empty())
    throw InputError(source + ": no load requested (the file's groups: " + groupList(found) + ")");
  return groundReactionsFrom(loads, st, source);
}

GroundReactions loadGroundReactions(const std::string& external_loads_xml, const std::string& mot_path,
                                    Warnings* warnings) {
  const ExternalLoads loads = readExternalLoads(external_loads_xml);
  const Storage st = readStorage(mot_path, warnings);
  return groundReactionsFrom(loads, st, mot_path + " (mapped by " + external_loads_xml + ")");
}

}  // namespace rea::io
