// rea_manifest's plan: moved configs read the same files (checked with the real rea_scale,
// rea_ik and rea_* parsers on every shipped config), overrides merge in the documented order
// and never move the batch's own inputs and outputs, steps and dependencies are those of the
// manifest, and a bad manifest is an error naming file, line and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "rea/batch/manifest.hpp"
#include "rea/config/config.hpp"
#include "rea/ik/ik_config.hpp"
#include "rea/scale/scale.hpp"
#include "rea/trial/trial.hpp"
#include "rea/elim/run.hpp"
#include "support/hostile.hpp"

namespace {

namespace fs = std::filesystem;
using rea::config::ConfigNode;

/// Every file path a shipped config's parser reads, by role (resolved as the parser does).
std::map<std::string, std::string> pathsRead(const std::string& file) {
  const ConfigNode root = ConfigNode::load(file);
  std::map<std::string, std::string> out;
  const std::string name = fs::path(file).filename().string();
  if (name.rfind("scale_", 0) == 0) {
    const rea::prep::ScaleConfig c = rea::prep::parseScaleConfig(root);
    out = {{"static", c.static_trial}, {"markers", c.marker_set},         {"placement", c.placement_trial},
           {"urdf", c.output_urdf},    {"out_markers", c.output_markers}, {"report", c.output_report}};
    if (c.force_plates) out["forces"] = c.force_plates->file;
    return out;
  }
  if (name.rfind("ik_", 0) == 0) {
    const rea::prep::IkRunConfig c = rea::prep::parseIkConfig(root["ik"]);
    out = {{"model", c.model_path}, {"markers", c.marker_set_path}, {"dir", c.output_dir}};
  } else {
    const rea::elim::RunConfig c = rea::elim::parseRunConfig(root["rea"]);
    out = {
        {"model", c.model_path}, {"markers", c.marker_set_path}, {"motion", c.initial_motion}, {"dir", c.output_dir}};
  }
  if (root.has("trial"))
    for (const auto& [role, p] : rea::prep::trialFiles(root["trial"])) out["trial." + role] = p;
  return out;
}

std::string normal(const std::string& p) { return p.empty() ? p : fs::absolute(p).lexically_normal().string(); }

// Every shipped config, moved to another folder with absolutizePaths, reads the same files.
TEST(BatchManifest, MovedConfigsReadTheSameFiles) {
  const rea::test::ScratchDir dir("batch_moved");
  int checked = 0;
  for (const auto& e : fs::directory_iterator(std::string(REA_SOURCE_DIR) + "/config")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".yaml" || name.rfind("batch", 0) == 0) continue;
    YAML::Node doc = YAML::LoadFile(e.path().string());
    rea::batch::absolutizePaths(doc, e.path().parent_path().string());
    const fs::path moved = dir.path() / "elsewhere" / name;
    fs::create_directories(moved.parent_path());
    YAML::Emitter em;
    em << doc;
    std::ofstream(moved) << em.c_str() << "\n";
    std::map<std::string, std::string> before = pathsRead(e.path().string()), after = pathsRead(moved.string());
    ASSERT_EQ(before.size(), after.size()) << name;
    for (const auto& [role, p] : before) EXPECT_EQ(normal(after[role]), normal(p)) << name << " " << role;
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

/// A base config and a manifest in `dir`; returns the plan.
struct Fixture {
  explicit Fixture(const std::string& name) : dir("batch_" + name) { writeInputs(); }
  rea::test::ScratchDir dir;  // one per test: ctest runs the tests in parallel
  std::string path(const std::string& p) const { return (dir.path() / p).string(); }
  void file(const std::string& name, const std::string& text) const {
    fs::create_directories(fs::path(path(name)).parent_path());
    std::ofstream(path(name)) << text;
  }
  void writeInputs() const {
    for (const char* f : {"m.urdf", "set.yaml", "a.trc", "b.trc", "a.mot", "a.xml", "static.trc"}) file(f, "x\n");
    file("base/rea.yaml",
         "rea:\n  model: none.urdf\n  marker_set: none.yaml\n  mods: 1234\n"
         "  solver: {max_iterations: 40, threads: 2}\n  output: {dir: here, name: x}\n"
         "trial: {filter: {markers_hz: 6}}\n");
    file("base/ik.yaml",
         "ik:\n  model: none.urdf\n  marker_set: none.yaml\n  refine_offsets: {markers: [A]}\n"
         "  output: {dir: here}\n");
  }
  rea::batch::Plan plan(const std::string& subjects, const std::string& defaults = "") const {
    file("manifest.yaml",
         "output_dir: out\ndefaults:\n  configs: {calibrate: base/rea.yaml, ik: base/ik.yaml}\n"
         "  overrides: {calibrate: {rea: {solver: {max_iterations: 5}}}, track: {rea: {solver: {max_iterations: "
         "6}}}}\n" +
             defaults + "subjects:\n" + subjects);
    return rea::batch::planBatch(path("manifest.yaml"));
  }
  static const rea::batch::Step& step(const rea::batch::Plan& p, const std::string& id) {
    for (const auto& s : p.steps)
      if (s.id == id) return s;
    throw std::runtime_error("no step " + id);
  }
};

const char* kSubject =
    "  - name: s1\n    model: m.urdf\n    marker_set: set.yaml\n    lab_frame: {up: Z, forward: X}\n"
    "    overrides: {track: {rea: {solver: {threads: 1}}}}\n"
    "    trials:\n"
    "      - {name: a, task: walking, trial: {markers: a.trc, forces: {mot: a.mot, external_loads: a.xml}}}\n"
    "      - {name: b, task: running, trial: {markers: b.trc, lab_frame: {up: Y, forward: X}},\n"
    "         overrides: {track: {rea: {solver: {max_iterations: 7}, output: {dir: /stolen}}}}}\n";

TEST(BatchManifest, StepsDependenciesAndOverrides) {
  const Fixture fx("steps");
  const rea::batch::Plan plan = fx.plan(kSubject);
  std::vector<std::string> ids;
  for (const auto& s : plan.steps) ids.push_back(s.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"s1/ik/a", "s1/ik/b", "s1/calibrate", "s1/track/b"}));
  const auto& track = Fixture::step(plan, "s1/track/b");
  EXPECT_EQ(track.deps, (std::vector<std::string>{"s1/calibrate", "s1/ik/b"}));
  EXPECT_EQ(Fixture::step(plan, "s1/calibrate").deps, (std::vector<std::string>{"s1/ik/a"}));
  const YAML::Node t = YAML::Load(track.config_text);
  // defaults < subject < trial; the batch's own keys win over every override.
  EXPECT_EQ(t["rea"]["solver"]["max_iterations"].as<int>(), 7);
  EXPECT_EQ(t["rea"]["solver"]["threads"].as<int>(), 1);
  EXPECT_EQ(t["rea"]["output"]["dir"].as<std::string>(), fx.path("out/s1/track/b"));
  EXPECT_EQ(t["rea"]["model"].as<std::string>(), fx.path("out/s1/calibrate/s1_calibrated.urdf"));
  EXPECT_EQ(t["rea"]["initial_motion"].as<std::string>(), fx.path("out/s1/ik/b/b_ik.mot"));
  EXPECT_EQ(t["rea"]["mods"].as<std::string>(), "123");             // rea_track: no Mod 4
  EXPECT_EQ(t["trial"]["lab_frame"]["up"].as<std::string>(), "Y");  // the trial's own
  EXPECT_EQ(t["trial"]["filter"]["markers_hz"].as<int>(), 6);       // kept from the base
  const YAML::Node c = YAML::Load(Fixture::step(plan, "s1/calibrate").config_text);
  EXPECT_EQ(c["rea"]["solver"]["max_iterations"].as<int>(), 5);
  EXPECT_EQ(c["rea"]["mods"].as<std::string>(), "1234");
  EXPECT_EQ(c["trial"]["lab_frame"]["up"].as<std::string>(), "Z");  // the subject's
  // rea_ik refines offsets in the base ik config: the REA starts from the refined set.
  EXPECT_EQ(c["rea"]["marker_set"].as<std::string>(), fx.path("out/s1/ik/a/a_ik_markers_refined.yaml"));
  EXPECT_EQ(c["trial"]["markers"].as<std::string>(), fx.path("a.trc"));
  // A step's inputs are everything it reads: here the trial's files and the ik output.
  const auto& in = Fixture::step(plan, "s1/calibrate").inputs;
  for (const char* f : {"a.trc", "a.mot", "a.xml", "out/s1/ik/a/a_ik.mot", "m.urdf"})
    EXPECT_NE(std::find(in.begin(), in.end(), fx.path(f)), in.end()) << f;
}

TEST(BatchManifest, SeveralCalibrationTrialsAndNoIk) {
  const Fixture fx("several");
  std::string subject = kSubject;
  subject += "    calibrate: [a, b]\n    configs: {ik: none}\n";
  const rea::batch::Plan plan = fx.plan(subject);
  ASSERT_EQ(plan.steps.size(), 1u);  // both trials calibrate together, nothing left to track
  const YAML::Node c = YAML::Load(plan.steps[0].config_text);
  EXPECT_FALSE(c["trial"]);
  ASSERT_TRUE(c["trials"].IsSequence());
  EXPECT_EQ(c["trials"].size(), 2u);
  EXPECT_EQ(c["trials"][1]["name"].as<std::string>(), "b");
  EXPECT_FALSE(c["rea"]["initial_motion"]);
  EXPECT_EQ(c["rea"]["marker_set"].as<std::string>(), fx.path("set.yaml"));
}

// The calibrate step merges each calibration trial into the base config's `trial:` (as the IK
// and tracking steps do), so one subject's trials are all conditioned alike.
TEST(BatchManifest, CalibrationTrialsMergeTheBaseTrialSection) {
  const Fixture fx("calib_merge");
  const YAML::Node one = YAML::Load(Fixture::step(fx.plan(kSubject), "s1/calibrate").config_text);
  EXPECT_EQ(one["trial"]["filter"]["markers_hz"].as<int>(), 6);  // from base/rea.yaml
  EXPECT_EQ(one["trial"]["markers"].as<std::string>(), fx.path("a.trc"));
  std::string subject = kSubject;
  subject += "    calibrate: [a, b]\n";
  const YAML::Node two = YAML::Load(Fixture::step(fx.plan(subject), "s1/calibrate").config_text);
  ASSERT_TRUE(two["trials"].IsSequence());
  for (const YAML::Node& t : two["trials"]) EXPECT_EQ(t["trial"]["filter"]["markers_hz"].as<int>(), 6);
  EXPECT_EQ(two["trials"][1]["trial"]["lab_frame"]["up"].as<std::string>(), "Y");  // b's own
}

// batch.json names a calibration's trials and tasks in the run's order (the report reads them
// instead of guessing them from the IK steps' folders).
TEST(BatchManifest, BatchJsonNamesTheCalibrationTrials) {
  const Fixture fx("batch_json_trials");
  std::string subject = kSubject;
  subject += "    calibrate: [b, a]\n";
  const std::string json = rea::batch::batchJson(fx.plan(subject), "", "");
  EXPECT_NE(
      json.find("\"trials\": [{\"trial\": \"b\", \"task\": \"running\"}, {\"trial\": \"a\", \"task\": \"walking\"}]"),
      std::string::npos)
      << json;
}

// A file named only in a base config (no IK step: the base's rea.initial_motion) is one of the
// step's inputs, so editing it changes the step's key; the outputs it names are not.
TEST(BatchManifest, FilesNamedInTheBaseConfigAreInputs) {
  const Fixture fx("base_files");
  fx.file("motion.mot", "x\n");
  fx.file("base/rea.yaml",
          "rea:\n  model: none.urdf\n  marker_set: none.yaml\n  initial_motion: ../motion.mot\n"
          "  output: {dir: ../a.trc, name: x}\n");
  std::string subject = kSubject;
  subject += "    configs: {ik: none}\n";
  const rea::batch::Plan plan = fx.plan(subject);
  for (const char* id : {"s1/calibrate", "s1/track/b"}) {
    const auto& in = Fixture::step(plan, id).inputs;
    EXPECT_NE(std::find(in.begin(), in.end(), fx.path("motion.mot")), in.end()) << id;
    EXPECT_EQ(std::count(in.begin(), in.end(), fx.path("a.trc")), std::string(id) == "s1/calibrate" ? 1 : 0)
        << id << ": an output path counted as an input, or an input twice";
  }
}

// Step ids map to file names one to one: subject "a" tracking trial "calibrate" and subject
// "a__ik" calibrating would share "a__ik__calibrate" if '/' became "__".
TEST(BatchManifest, StepFileNamesAreDistinctForDistinctIds) {
  const std::string ids[] = {"a/ik/calibrate", "a__ik/calibrate", "a_/_ik/calibrate", "a/track/b", "a/track_b"};
  std::set<std::string> names;
  for (const std::string& id : ids) {
    const std::string name = rea::batch::stepFileName(id);
    EXPECT_EQ(name.find('/'), std::string::npos) << name;
    names.insert(name);
  }
  EXPECT_EQ(names.size(), std::size(ids));
}

TEST(BatchManifest, BadManifestsNameFileLineAndKey) {
  const struct {
    std::string subjects, expect;
  } cases[] = {
      {"  - name: s1\n    model: m.urdf\n    marker_set: nowhere.yaml\n    trials: [{name: a, trial: {markers: "
       "a.trc}}]\n",
       "manifest.yaml:8: subjects[0].marker_set: no such file"},
      {"  - name: s1\n    modle: m.urdf\n", "manifest.yaml:7: subjects[0]: unknown key 'modle'; did you mean 'model'?"},
      {"  - name: s/1\n    model: m.urdf\n", "subjects[0].name: expected a name of letters"},
      {"  - name: s1\n    model: m.urdf\n    marker_set: set.yaml\n    calibrate: [c]\n"
       "    trials: [{name: a, trial: {markers: a.trc}}]\n",
       "subjects[0].calibrate: no trial named 'c'"},
      {"  - name: s1\n    model: m.urdf\n    marker_set: set.yaml\n    calibrate: [a, a]\n"
       "    trials: [{name: a, trial: {markers: a.trc}}]\n",
       "subjects[0].calibrate: trial 'a' listed twice"},
      {"  - name: s1\n    model: m.urdf\n    marker_set: set.yaml\n"
       "    trials: [{name: a, trial: {markers: a.trc}}, {name: a, trial: {markers: b.trc}}]\n",
       "trial listed twice"},
      {"  - name: s1\n    marker_set: set.yaml\n    trials: [{name: a, trial: {markers: a.trc}}]\n",
       "expected 'model' (the subject's URDF) or configs.scale"},
  };
  for (const auto& c : cases) {
    const Fixture fx("bad");
    try {
      fx.plan(c.subjects);
      ADD_FAILURE() << "accepted: " << c.subjects;
    } catch (const rea::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}

}  // namespace
