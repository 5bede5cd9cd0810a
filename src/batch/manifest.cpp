#include "rea/batch/manifest.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "rea/config/config.hpp"
#include "rea/io/atomic_file.hpp"
#include "rea/scale/scale.hpp"
#include "rea/trial/trial.hpp"
#include "rea/elim/outputs.hpp"
#include "rea/elim/run_schema.hpp"
#include "rea/ik/ik_config.hpp"

namespace rea::batch {

namespace fs = std::filesystem;
using config::ConfigError;
using config::ConfigNode;

namespace {

// The keys whose scalar values the rea_* config parsers read as file paths (ConfigNode::path):
// relative ones are made absolute when a config moves to the batch's folder. The rea:, ik:,
// trial: and scale: sections' come from their schemas; those inside structures of their own
// (trial.forces, scale.motion_trial, scale.forces) are listed.
std::set<std::string> pathKeys() {
  std::set<std::string> keys = {"mot", "external_loads", "c3d", "markers", "file"};
  for (const auto& schema_keys : {::rea::elim::runConfigSchema().pathKeys(), prep::ikConfigSchema().pathKeys(),
                                  prep::trialSchema().pathKeys(), prep::scaleConfigSchema().pathKeys()})
    keys.insert(schema_keys.begin(), schema_keys.end());
  return keys;
}
const std::set<std::string> kPathKeys = pathKeys();

const char* const kKinds[] = {"scale", "ik", "calibrate", "track"};

std::string absolute(const std::string& base_dir, const std::string& p) {
  const fs::path path(p);
  return fs::absolute(path.is_absolute() ? path : fs::path(base_dir) / path).lexically_normal().string();
}

/// `over` merged into `base`: maps key by key, anything else replaced (deep copies).
YAML::Node merged(const YAML::Node& base, const YAML::Node& over) {
  // IsDefined first: a missing key of a const node is an "invalid" node that throws on IsMap.
  if (!over.IsDefined() || over.IsNull()) return base.IsDefined() ? YAML::Clone(base) : YAML::Node();
  if (!base.IsDefined() || !base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (auto it = over.begin(); it != over.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    out[key] = merged(base[key], it->second);
  }
  return out;
}

/// A name that is safe as a folder and in step ids.
std::string checkedName(const ConfigNode& node) {
  const std::string name = node.string();
  const bool ok = !name.empty() && name != "." && name != ".." && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  if (!ok) node.fail("expected a name of letters, digits, '_', '-' and '.', got '" + name + "'");
  return name;
}

/// A path of the manifest that must name an existing file.
std::string existingFile(const ConfigNode& node) {
  const std::string p = absolute(".", node.path());
  if (!fs::is_regular_file(p)) node.fail("no such file: " + p);
  if (p.find('|') != std::string::npos || p.find('\t') != std::string::npos)
    node.fail("a path with '|' or a tab cannot go into the plan");
  return p;
}

void collectNamedFiles(const YAML::Node& node, std::vector<std::string>& out) {
  if (node.IsSequence())
    for (const YAML::Node& e : node) collectNamedFiles(e, out);
  if (!node.IsMap()) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (key == "output") continue;        // what the step writes, not what it reads
    const YAML::Node value = it->second;  // a copy: it-> is a proxy that dies with the statement
    if (value.IsScalar() && kPathKeys.count(key)) {
      const std::string p = value.as<std::string>();
      if (fs::path(p).is_absolute() && fs::is_regular_file(p) && p.find('|') == std::string::npos &&
          p.find('\t') == std::string::npos)
        out.push_back(p);
    } else {
      collectNamedFiles(value, out);
    }
  }
}

/// The existing files a step's config names as inputs (its path keys outside `output:`).
std::vector<std::string> namedInputFiles(const YAML::Node& doc) {
  std::vector<std::string> out;
  collectNamedFiles(doc, out);
  return out;
}

/// The base config of one step kind: `configs.<kind>` of the subject, else of `defaults`.
struct Bases {
  std::map<std::string, ConfigNode> config;     ///< kind -> the node naming the file
  std::map<std::string, YAML::Node> overrides;  ///< kind -> merged overrides (defaults, subject)
};

YAML::Node loadBase(const ConfigNode& file_node) {
  const std::string file = existingFile(file_node);
  const ConfigNode base = ConfigNode::load(file);
  if (!base.isMap()) file_node.fail("expected a run config (a YAML map): " + file);
  YAML::Node doc = YAML::Clone(base.yaml());
  absolutizePaths(doc, fs::path(file).parent_path().string());
  return doc;
}

/// `overrides: {scale: {...}, ik: {...}, calibrate: {...}, track: {...}}`, checked.
std::map<std::string, YAML::Node> readOverrides(const ConfigNode& node, const std::string& dir) {
  std::map<std::string, YAML::Node> out;
  if (!node.present()) return out;
  node.rejectUnknownKeys({"scale", "ik", "calibrate", "track"});
  for (const auto& [kind, v] : node.entries()) {
    if (!v.isMap()) v.fail("expected a map of run-config keys, merged into the " + kind + " config");
    YAML::Node doc = YAML::Clone(v.yaml());
    absolutizePaths(doc, dir);
    out[kind] = doc;
  }
  return out;
}

Bases readBases(const ConfigNode& node, Bases inherited, const std::string& dir) {
  if (node.has("configs")) {
    const ConfigNode c = node["configs"];
    c.rejectUnknownKeys({"scale", "ik", "calibrate", "track"});
    // `none` drops a step kind the defaults name (e.g. no rea_ik: the REA's own IK).
    for (const auto& [kind, v] : c.entries()) {
      if (v.present() && v.isScalar() && v.string() == "none")
        inherited.config.erase(kind);
      else
        inherited.config[kind] = v;
    }
  }
  for (auto& [kind, doc] : readOverrides(node.optional("overrides"), dir))
    inherited.overrides[kind] = merged(inherited.overrides[kind], doc);
  return inherited;
}

std::string emit(const YAML::Node& doc, const std::string& header) {
  YAML::Emitter e;
  e << doc;
  return "# " + header + "\n" + e.c_str() + "\n";
}

struct TrialSpec {
  std::string name, task;
  YAML::Node trial;                             ///< the trial: node, paths absolute
  std::map<std::string, YAML::Node> overrides;  ///< kind -> document fragment
  std::vector<std::string> files;               ///< the trial's input files
};

/// The files a trial node names (prep::trialFiles: markers, forces.*), each checked to exist.
std::vector<std::string> trialInputs(const ConfigNode& trial) {
  trial["markers"];  // required: names the key when it is missing
  std::vector<std::string> out;
  for (const auto& [role, path] : prep::trialFiles(trial)) {
    const std::string p = absolute(".", path);
    if (!fs::is_regular_file(p)) trial.fail(role + ": no such file: " + p);
    if (p.find('|') != std::string::npos || p.find('\t') != std::string::npos)
      trial.fail(role + ": a path with '|' or a tab cannot go into the plan");
    out.push_back(p);
  }
  return out;
}

TrialSpec readTrial(const ConfigNode& node, const std::string& dir, const YAML::Node& lab_frame) {
  node.rejectUnknownKeys({"name", "task", "trial", "overrides"});
  TrialSpec t;
  t.name = checkedName(node["name"]);
  t.task = node.get("task", std::string());
  const ConfigNode trial = node["trial"];
  if (!trial.isMap()) trial.fail("expected the trial's `trial:` section (markers, forces, window, ...)");
  t.files = trialInputs(trial);
  t.trial = YAML::Clone(trial.yaml());
  absolutizePaths(t.trial, dir);
  const YAML::Node& given = t.trial;  // const: looking a key up must not add it
  if (!lab_frame.IsNull() && !given["lab_frame"]) t.trial["lab_frame"] = YAML::Clone(lab_frame);
  t.overrides = readOverrides(node.optional("overrides"), dir);
  return t;
}

/// What the subject's steps build on.
struct SubjectSpec {
  std::string name;
  Bases bases;
  std::string model, marker_set, static_trial;  ///< absolute; model empty when scaled
  YAML::Node subject, lab_frame;                ///< null when the manifest gives none
  std::vector<TrialSpec> trials;
  std::vector<std::string> calibrate;
};

/// The step's config: base, then overrides (defaults < subject < trial), then `owned` (the
/// batch's inputs and outputs) on top.
YAML::Node stepConfig(const SubjectSpec& s, const std::string& kind, const TrialSpec* t, const YAML::Node& owned) {
  const std::string base_kind = kind == "track" && !s.bases.config.count("track") ? "calibrate" : kind;
  YAML::Node doc = loadBase(s.bases.config.at(base_kind));
  auto subject_over = s.bases.overrides.find(kind);
  if (subject_over != s.bases.overrides.end()) doc = merged(doc, subject_over->second);
  if (t) {
    auto trial_over = t->overrides.find(kind);
    if (trial_over != t->overrides.end()) doc = merged(doc, trial_over->second);
  }
  return merged(doc, owned);
}

class Planner {
 public:
  explicit Planner(const std::string& manifest) : manifest_(fs::absolute(manifest).lexically_normal().string()) {}

  Plan run() {
    const ConfigNode root = ConfigNode::load(manifest_);
    root.rejectUnknownKeys({"output_dir", "defaults", "subjects"});
    dir_ = fs::path(manifest_).parent_path().string();
    plan_.manifest = manifest_;
    plan_.output_dir = absolute(dir_, root["output_dir"].string());
    Bases defaults;
    if (root.has("defaults")) {
      root["defaults"].rejectUnknownKeys({"configs", "overrides"});
      defaults = readBases(root["defaults"], defaults, dir_);
    }
    const ConfigNode subjects = root["subjects"];
    if (!subjects.isSequence() || subjects.size() == 0) subjects.fail("expected a non-empty list of subjects");
    std::set<std::string> names;
    for (const ConfigNode& node : subjects.elements()) {
      SubjectSpec s = readSubject(node, defaults);
      if (!names.insert(s.name).second) node["name"].fail("subject '" + s.name + "' listed twice");
      addSteps(s);
    }
    return plan_;
  }

 private:
  SubjectSpec readSubject(const ConfigNode& node, const Bases& defaults) {
    node.rejectUnknownKeys({"name", "mass_kg", "height_m", "sex", "model", "marker_set", "lab_frame", "static",
                            "configs", "overrides", "calibrate", "trials"});
    SubjectSpec s;
    s.name = checkedName(node["name"]);
    s.bases = readBases(node, defaults, dir_);
    s.marker_set = existingFile(node["marker_set"]);
    if (node.has("lab_frame")) s.lab_frame = YAML::Clone(node["lab_frame"].yaml());
    const bool scaled = s.bases.config.count("scale") > 0;
    if (scaled == node.has("model"))
      node.fail(scaled ? "a subject scaled from its static trial (configs.scale) takes no 'model'"
                       : "expected 'model' (the subject's URDF) or configs.scale (scale it)");
    if (scaled) {
      s.static_trial = existingFile(node["static"]);
      YAML::Node subject;
      subject["mass_kg"] = node["mass_kg"].positive();
      subject["height_m"] = node["height_m"].positive();
      subject["sex"] = node["sex"].string();
      subject["name"] = s.name;
      s.subject = subject;
    } else {
      s.model = existingFile(node["model"]);
    }
    if (!s.bases.config.count("calibrate"))
      node.fail("expected configs.calibrate (here or in defaults): the base rea_calibrate config");
    const ConfigNode trials = node["trials"];
    if (!trials.isSequence() || trials.size() == 0) trials.fail("expected a non-empty list of trials");
    std::set<std::string> seen;
    for (const ConfigNode& t : trials.elements()) {
      s.trials.push_back(readTrial(t, dir_, s.lab_frame));
      if (!seen.insert(s.trials.back().name).second) t["name"].fail("trial listed twice in subject " + s.name);
    }
    s.calibrate = node.has("calibrate") ? node["calibrate"].strings() : std::vector<std::string>{s.trials.front().name};
    if (s.calibrate.empty()) node["calibrate"].fail("expected at least one calibration trial");
    std::set<std::string> listed;
    for (const std::string& c : s.calibrate) {
      if (!seen.count(c)) node["calibrate"].fail("no trial named '" + c + "' in subject " + s.name);
      if (!listed.insert(c).second)
        node["calibrate"].fail("trial '" + c + "' listed twice (each calibration trial once)");
    }
    return s;
  }

  std::string subjectDir(const SubjectSpec& s) const { return plan_.output_dir + "/" + s.name; }

  Step& add(Step st, const YAML::Node& doc) {
    // Every file the config names outside its outputs is an input too (a base config's
    // rea.initial_motion, a model named in an override): editing it must re-run the step.
    for (const std::string& f : namedInputFiles(doc))
      if (std::find(st.inputs.begin(), st.inputs.end(), f) == st.inputs.end()) st.inputs.push_back(f);
    st.config = plan_.output_dir + "/" + st.subject + "/configs/" + st.kind + (st.trial.empty() ? "" : "_" + st.trial) +
                ".yaml";
    st.config_text = emit(doc, "generated by rea_manifest from " + manifest_ + " (step " + st.id + ")");
    plan_.steps.push_back(std::move(st));
    return plan_.steps.back();
  }

  void addSteps(const SubjectSpec& s) {
    const std::string sd = subjectDir(s);
    std::string model = s.model, markers = s.marker_set, scale_id;
    if (!s.static_trial.empty()) addScale(s, sd, &model, &markers, &scale_id);
    const bool ik = s.bases.config.count("ik") > 0;
    std::map<std::string, std::string> motion, refined;  // trial -> ik outputs
    if (ik)
      for (const TrialSpec& t : s.trials) addIk(s, t, sd, model, markers, scale_id, &motion[t.name], &refined[t.name]);
    addCalibrate(s, sd, model, markers, scale_id, motion, refined);
    for (const TrialSpec& t : s.trials)
      if (std::find(s.calibrate.begin(), s.calibrate.end(), t.name) == s.calibrate.end()) addTrack(s, t, sd, motion);
  }

  void addScale(const SubjectSpec& s, const std::string& sd, std::string* model, std::string* markers,
                std::string* id) {
    Step st{s.name + "/scale", "scale", s.name, "", "", {}, "rea_scale", "", "", sd + "/scale", "", {}, {}, ""};
    YAML::Node owned;
    owned["scale"]["static_trial"] = s.static_trial;
    owned["scale"]["marker_set"] = s.marker_set;
    owned["scale"]["subject"] = YAML::Clone(s.subject);
    if (!s.lab_frame.IsNull()) owned["scale"]["lab_frame"] = YAML::Clone(s.lab_frame);
    *model = st.out_dir + "/" + s.name + ".urdf";
    *markers = st.out_dir + "/" + s.name + "_markers.yaml";
    owned["scale"]["output"]["urdf"] = *model;
    owned["scale"]["output"]["markers"] = *markers;
    owned["scale"]["output"]["report"] = st.out_dir + "/" + s.name + "_scale.txt";
    st.done_file = *model;
    st.summary = st.out_dir + "/" + s.name + "_scale" +
                 ::rea::elim::stepOutputName(::rea::elim::scaleOutputFiles(), "summary", "");
    st.inputs = {s.static_trial, s.marker_set};
    *id = add(st, stepConfig(s, "scale", nullptr, owned)).id;
  }

  void addIk(const SubjectSpec& s, const TrialSpec& t, const std::string& sd, const std::string& model,
             const std::string& markers, const std::string& scale_id, std::string* motion, std::string* refined) {
    Step st{s.name + "/ik/" + t.name, "ik", s.name, t.name, t.task, {}, "rea_ik", "", "",
            sd + "/ik/" + t.name,     "",   {},     {},     ""};
    if (!scale_id.empty()) st.deps.push_back(scale_id);
    YAML::Node owned;
    owned["ik"]["model"] = model;
    owned["ik"]["marker_set"] = markers;
    owned["ik"]["output"]["dir"] = st.out_dir;
    owned["ik"]["output"]["name"] = t.name;
    owned["trial"] = YAML::Clone(t.trial);
    const YAML::Node doc = stepConfig(s, "ik", &t, owned);
    *motion = st.out_dir + "/" + t.name + "_ik.mot";
    // rea_ik re-estimates listed markers' offsets (ik.refine_offsets): the REA starts from those.
    if (doc["ik"]["refine_offsets"]) *refined = st.out_dir + "/" + t.name + "_ik_markers_refined.yaml";
    st.done_file = *motion;
    st.summary =
        st.out_dir + "/" + ::rea::elim::stepOutputName(::rea::elim::ikOutputFiles(), "summary", t.name + "_ik");
    st.inputs = t.files;
    st.inputs.push_back(model);
    st.inputs.push_back(markers);
    add(st, doc);
  }

  void addCalibrate(const SubjectSpec& s, const std::string& sd, const std::string& model, const std::string& markers,
                    const std::string& scale_id, const std::map<std::string, std::string>& motion,
                    const std::map<std::string, std::string>& refined) {
    Step st{s.name + "/calibrate", "calibrate", s.name, "", "", {}, "rea_calibrate", "", "",
            sd + "/calibrate",     "",          {},     {}, ""};
    if (!scale_id.empty()) st.deps.push_back(scale_id);
    const TrialSpec* only = nullptr;
    std::vector<const TrialSpec*> calib;
    for (const std::string& c : s.calibrate)
      for (const TrialSpec& t : s.trials)
        if (t.name == c) calib.push_back(&t);
    if (calib.size() == 1) only = calib.front();
    for (const TrialSpec* t : calib) st.calibration_trials.emplace_back(t->name, t->task);
    // The calibration's task, when its trials share one (the report groups by task).
    st.task = calib.front()->task;
    for (const TrialSpec* t : calib)
      if (t->task != st.task) st.task.clear();
    const std::string first = calib.front()->name;
    const std::string set = refined.count(first) && !refined.at(first).empty() ? refined.at(first) : markers;
    YAML::Node owned;
    owned["rea"]["model"] = model;
    owned["rea"]["marker_set"] = set;
    owned["rea"]["output"]["dir"] = st.out_dir;
    owned["rea"]["output"]["name"] = s.name;
    st.inputs = {model, set};
    for (const TrialSpec* t : calib) {
      if (motion.count(t->name)) {
        st.deps.push_back(s.name + "/ik/" + t->name);
        st.inputs.push_back(motion.at(t->name));
      }
      st.inputs.insert(st.inputs.end(), t->files.begin(), t->files.end());
    }
    YAML::Node doc = stepConfig(s, "calibrate", only, owned);
    // Each calibration trial's `trial:` is merged into the base config's, as for the IK and
    // tracking steps: all of a subject's trials are conditioned alike (filter, thresholds, ...).
    const YAML::Node base_trial = YAML::Clone(doc["trial"]);
    if (only) {
      doc["trial"] = merged(base_trial, only->trial);
      if (motion.count(only->name)) doc["rea"]["initial_motion"] = motion.at(only->name);
    } else {
      doc.remove("trial");
      YAML::Node list(YAML::NodeType::Sequence);
      for (const TrialSpec* t : calib) {
        YAML::Node e;
        e["name"] = t->name;
        e["trial"] = merged(base_trial, t->trial);
        if (motion.count(t->name)) e["initial_motion"] = motion.at(t->name);
        list.push_back(e);
      }
      doc["trials"] = list;
    }
    st.done_file = st.out_dir + "/summary.json";
    st.summary = st.done_file;
    add(st, doc);
  }

  void addTrack(const SubjectSpec& s, const TrialSpec& t, const std::string& sd,
                const std::map<std::string, std::string>& motion) {
    Step st{s.name + "/track/" + t.name, "track", s.name, t.name, t.task, {s.name + "/calibrate"}, "rea_track", "", "",
            sd + "/track/" + t.name,     "",      {},     {},     ""};
    const std::string calib = sd + "/calibrate/" + s.name;
    YAML::Node owned;
    owned["rea"]["model"] = calib + "_calibrated.urdf";
    owned["rea"]["marker_set"] = calib + "_calibrated_markers.yaml";
    owned["rea"]["output"]["dir"] = st.out_dir;
    owned["rea"]["output"]["name"] = t.name;
    owned["trial"] = YAML::Clone(t.trial);
    if (motion.count(t.name)) {
      owned["rea"]["initial_motion"] = motion.at(t.name);
      st.deps.push_back(s.name + "/ik/" + t.name);
    }
    YAML::Node doc = stepConfig(s, "track", &t, owned);
    // rea_track keeps the calibrated parameters: Mod 4 is not one of its modifications.
    if (doc["rea"]["mods"]) {
      std::string mods = doc["rea"]["mods"].as<std::string>();
      mods.erase(std::remove(mods.begin(), mods.end(), '4'), mods.end());
      doc["rea"]["mods"] = mods.empty() ? std::string("none") : mods;
    }
    st.done_file = st.out_dir + "/summary.json";
    st.summary = st.done_file;
    st.inputs = t.files;
    st.inputs.push_back(calib + "_calibrated.urdf");
    st.inputs.push_back(calib + "_calibrated_markers.yaml");
    if (motion.count(t.name)) st.inputs.push_back(motion.at(t.name));
    add(st, doc);
  }

  std::string manifest_, dir_;
  Plan plan_;
};

std::string joined(const std::vector<std::string>& items, char sep) {
  std::string out;
  for (size_t k = 0; k < items.size(); ++k) out += (k ? std::string(1, sep) : "") + items[k];
  return out;
}

void writeText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  io::AtomicFile f(path);
  std::fputs(text.c_str(), f.stream());
  f.commit();
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\')
      out += std::string("\\") + char(c);
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else
      out += char(c);
  }
  return out + "\"";
}

/// The status file's seconds as a JSON number (0 when it holds none).
std::string secondsOf(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= 0.0) || v > 1e9) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

/// The path relative to the batch root (batch.json's paths are).
std::string relative(const Plan& plan, const std::string& p) {
  return fs::path(p).lexically_relative(plan.output_dir).string();
}

}  // namespace

void absolutizePaths(YAML::Node node, const std::string& base_dir) {
  if (node.IsSequence()) {
    for (YAML::Node e : node) absolutizePaths(e, base_dir);
    return;
  }
  if (!node.IsMap()) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    YAML::Node value = it->second;
    if (value.IsScalar() && kPathKeys.count(it->first.as<std::string>()))
      value = absolute(base_dir, value.as<std::string>());
    else
      absolutizePaths(value, base_dir);
  }
}

Plan planBatch(const std::string& manifest_path) { return Planner(manifest_path).run(); }

std::string stepFileName(const std::string& id) {
  // '+' is in no subject or trial name (checkedName), so distinct ids get distinct file names.
  std::string out = id;
  std::replace(out.begin(), out.end(), '/', '+');
  return out;
}

void writePlan(const Plan& plan) {
  std::ostringstream tsv;
  for (const Step& st : plan.steps) {
    writeText(st.config, st.config_text);
    // "-" for an empty field: a shell's `read` merges consecutive tabs.
    const auto field = [](const std::string& v) { return v.empty() ? std::string("-") : v; };
    tsv << st.id << '\t' << st.kind << '\t' << st.subject << '\t' << field(st.trial) << '\t' << field(st.task) << '\t'
        << field(joined(st.deps, ',')) << '\t' << st.program << '\t' << st.config << '\t' << st.out_dir << '\t'
        << st.done_file << '\t' << field(joined(st.inputs, '|')) << '\n';
  }
  writeText(plan.output_dir + "/.batch/plan.tsv", tsv.str());
}

std::string batchJson(const Plan& plan, const std::string& started, const std::string& finished) {
  std::ostringstream o;
  o << "{\n  \"manifest\": " << jsonString(plan.manifest) << ",\n  \"started\": " << jsonString(started)
    << ",\n  \"finished\": " << jsonString(finished) << ",\n  \"steps\": [";
  for (size_t k = 0; k < plan.steps.size(); ++k) {
    const Step& st = plan.steps[k];
    std::string status = "not_run", reason, seconds = "0";
    std::ifstream in(plan.output_dir + "/.batch/status/" + stepFileName(st.id) + ".tsv");
    std::string line;
    if (in && std::getline(in, line)) {
      std::istringstream fields(line);
      std::getline(fields, status, '\t');
      std::getline(fields, reason, '\t');
      std::getline(fields, seconds, '\t');
    }
    // A step up to date from an older build may lack its summary: named only if it exists.
    const bool has_summary =
        !st.summary.empty() && (status == "done" || status == "skipped") && std::filesystem::exists(st.summary);
    o << (k ? "," : "") << "\n    {\"id\": " << jsonString(st.id) << ", \"subject\": " << jsonString(st.subject)
      << ", \"trial\": " << (st.trial.empty() ? "null" : jsonString(st.trial))
      << ", \"task\": " << (st.task.empty() ? "null" : jsonString(st.task)) << ", \"step\": " << jsonString(st.kind)
      << ", \"status\": " << jsonString(status) << ", \"reason\": " << (reason.empty() ? "null" : jsonString(reason))
      << ", \"log\": " << jsonString("logs/" + stepFileName(st.id) + ".log")
      << ", \"out_dir\": " << jsonString(relative(plan, st.out_dir))
      << ", \"summary\": " << (has_summary ? jsonString(relative(plan, st.summary)) : "null")
      << ", \"seconds\": " << secondsOf(seconds);
    if (st.kind == "calibrate") {
      o << ", \"trials\": [";
      for (size_t t = 0; t < st.calibration_trials.size(); ++t) {
        const auto& [name, task] = st.calibration_trials[t];
        o << (t ? ", " : "") << "{\"trial\": " << jsonString(name)
          << ", \"task\": " << (task.empty() ? "null" : jsonString(task)) << "}";
      }
      o << "]";
    }
    o << "}";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

}  // namespace rea::batch
