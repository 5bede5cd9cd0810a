// The `ik:` section of an rea_ik config, declared once (config/schema.hpp): parseIkConfig,
// rea_ik --print-config, docs/config.md and the batch's path keys come from this table.
#include "rea/ik/ik_config.hpp"

#include <set>

#include "rea/io/output_set.hpp"

namespace rea::prep {

namespace {

using config::ConfigNode;
using config::quoted;
using config::show;
using config::showList;
using config::showPath;
using Ic = IkRunConfig;

std::string showClusters(const std::map<std::string, std::vector<std::string>>& m) {
  std::string s = "{";
  for (const auto& [k, v] : m) s += (s.size() > 1 ? ", " : "") + k + ": " + showList(v);
  return s + "}";
}

void declareInputs(config::Schema<Ic>& s) {
  s.path(
      "model", true, "the subject model (URDF)", [](Ic& c, const std::string& v) { c.model_path = v; },
      [](const Ic& c) { return showPath(c.model_path); });
  s.path(
      "marker_set", true, "its marker set (YAML: marker -> body, offset, group)",
      [](Ic& c, const std::string& v) { c.marker_set_path = v; },
      [](const Ic& c) { return showPath(c.marker_set_path); });
  s.number(
      "weights.default", "", config::atLeast(0), "weight of a marker no group or marker entry names",
      [](Ic& c, double v) { c.weights.default_weight = v; },
      [](const Ic& c) { return show(c.weights.default_weight); });
  s.structure(
      "weights.groups", "weight per marker group (pelvis, thigh, shank, foot, arm, trunk)",
      [](Ic& c, const ConfigNode& n) {
        for (const auto& [k, v] : config::weightMap(n)) c.weights.groups[k] = v;
      },
      [](const Ic& c) { return config::showMap(c.weights.groups); });
  s.structure(
      "weights.markers", "weight per marker name",
      [](Ic& c, const ConfigNode& n) {
        for (const auto& [k, v] : config::weightMap(n)) c.weights.markers[k] = v;
      },
      [](const Ic& c) { return config::showMap(c.weights.markers); });
  s.boolean(
      "joint_limits", "keep each frame's coordinates within the model's joint limits",
      [](Ic& c, bool v) { c.options.joint_limits = v; }, [](const Ic& c) { return show(c.options.joint_limits); });
}

void declareChecks(config::Schema<Ic>& s) {
  s.structure(
      "best_case",
      "free-body best cases: name -> at least 3 distinct markers fitted as one rigid body (the best any model "
      "could track them)",
      [](Ic& c, const ConfigNode& n) {
        if (!n.isMap()) n.fail("expected a map of cluster name -> list of markers");
        for (const auto& [name, list] : n.entries()) {
          const std::vector<std::string> markers = list.strings();
          if (std::set<std::string>(markers.begin(), markers.end()).size() < 3)
            list.fail("a free-body cluster needs at least 3 distinct markers");
          c.best_case[name] = markers;
        }
      },
      [](const Ic& c) { return showClusters(c.best_case); });
  s.structure(
      "refine_offsets.markers",
      "markers whose offsets are re-estimated from this trial (e.g. acromion markers a T-pose static trial "
      "misplaces)",
      [](Ic& c, const ConfigNode& n) { c.refine_markers = n.strings(); },
      [](const Ic& c) { return showList(c.refine_markers); });
  s.integer(
      "refine_offsets.iterations", "", {1, 100, false, false, ""}, "IK and offset re-estimation passes",
      [](Ic& c, int v) { c.refine_iterations = v; }, [](const Ic& c) { return show(c.refine_iterations); });
  s.rule([](const Ic& c, const ConfigNode& node) {
    if (node.has("refine_offsets") && c.refine_markers.empty())
      node["refine_offsets"].fail("expected refine_offsets.markers, a non-empty list of markers");
  });
}

void declareOutputs(config::Schema<Ic>& s) {
  s.path(
      "output.dir", true, "where the files go (docs/outputs.md)", [](Ic& c, const std::string& v) { c.output_dir = v; },
      [](const Ic& c) { return showPath(c.output_dir); });
  s.text(
      "output.name", {}, "the files' stem (<name>_ik.mot, ...)", [](Ic& c, const std::string& v) { c.output_name = v; },
      [](const Ic& c) { return quoted(c.output_name); });
  s.rule([](const Ic& c, const ConfigNode& node) {
    try {
      if (c.output_name.empty()) throw io::InputError("output name is empty");
      io::checkOutputName(c.output_name + "_ik_markers_refined.yaml");
    } catch (const io::InputError& e) {
      node["output"]["name"].fail(std::string("expected a plain, non-empty file name stem: ") + e.what());
    }
  });
}

config::Schema<Ic> buildSchema() {
  config::Schema<Ic> s("ik");
  declareInputs(s);
  declareChecks(s);
  declareOutputs(s);
  return s;
}

}  // namespace

const config::Schema<IkRunConfig>& ikConfigSchema() {
  static const config::Schema<IkRunConfig> s = buildSchema();
  return s;
}

IkRunConfig parseIkConfig(const config::ConfigNode& n) { return ikConfigSchema().parse(n, IkRunConfig{}); }

std::string printIkConfig(const IkRunConfig& c) { return ikConfigSchema().print(c); }

std::string ikConfigMarkdown() {
  return "## The `ik:` section (rea_ik)\n\n"
         "Generated from the schema (`src/ik/ik_schema.cpp`); `rea_ik --config FILE --print-config` prints the\n"
         "effective section, and the `trial:` section below.\n\n" +
         ikConfigSchema().markdown(IkRunConfig{});
}

}  // namespace rea::prep
