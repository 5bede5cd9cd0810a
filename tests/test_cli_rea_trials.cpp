// (Linked as a cli test: it only runs the rea_calibrate command.)
// rea_calibrate's `trials:` list (several calibration trials sharing the model parameters):
// malformed lists are input errors (exit 2) that name the file, the line and the key, before
// any data is read, and nothing is written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "support/hostile.hpp"

namespace {

using rea::test::runCommand;
namespace fs = std::filesystem;

struct Case {
  const char* what;
  const char* body;    ///< the config after the rea: section
  const char* expect;  ///< text the message must hold
  int line;            ///< the line it must name (0: any)
};

const char* kRea =
    "rea:\n"
    "  model: model.urdf\n"
    "  marker_set: markers.yaml\n"
    "  output: {dir: out}\n";

TEST(ReaTrialsConfig, MalformedTrialListsAreInputErrorsNamingFileLineAndKey) {
  const rea::test::ScratchDir dir("rea_trials");
  const Case cases[] = {
      {"both", "trial: {markers: a.trc}\ntrials:\n  - trial: {markers: a.trc}\n",
       "expected exactly one of 'trial' (one trial) or 'trials'", 0},
      {"neither", "", "expected exactly one of 'trial' (one trial) or 'trials'", 0},
      {"empty list", "trials: []\n", "expected a non-empty list", 5},
      {"not a list", "trials: {trial: {markers: a.trc}}\n", "expected a non-empty list", 5},
      {"unknown key", "trials:\n  - trial: {markers: a.trc}\n    initial_motoin: ik.mot\n",
       "did you mean 'initial_motion'", 7},
      {"path in name", "trials:\n  - name: ../up\n    trial: {markers: a.trc}\n", "contains a path separator", 6},
  };
  for (const Case& c : cases) {
    const std::string file = (dir.path() / "run.yaml").string();
    rea::test::writeFile(file, std::string(kRea) + c.body);
    const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
    EXPECT_EQ(r.status, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find("run.yaml"), std::string::npos) << c.what << ": " << r.output;
    if (c.line > 0) {
      EXPECT_NE(r.output.find("run.yaml:" + std::to_string(c.line)), std::string::npos) << c.what << ": " << r.output;
    }
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << c.what;
  }
}

// Values that parse but mean nothing are refused at the door, each naming file, line and key:
// a negative iteration cap, integrator tolerances of 1e10, bounds that would let a mass or an
// inertia go negative (or be zero: an infeasible box), a centre-of-mass bound of a kilometre, a
// best case naming one marker three times, an empty output name.
TEST(ReaRunConfig, MeaninglessValuesAreInputErrorsNamingFileLineAndKey) {
  const rea::test::ScratchDir dir("rea_config_values");
  const std::string rea =
      "rea:\n"
      "  model: model.urdf\n"
      "  marker_set: markers.yaml\n";
  const Case cases[] = {
      {"warm start cap", "  warm_start: {max_iterations: -5}\n", "expected a whole number in 0..100000", 4},
      {"rtol", "  integrator: {type: cvodes, rtol: 1e10}\n", "expected a number in (0, 0.01]", 4},
      {"atol", "  integrator: {type: cvodes, atol: 1e10}\n", "expected a number in (0, 0.01]", 4},
      {"mass fraction 1.5", "  parameters: {mass_fraction: 1.5}\n", "keeps every mass and inertia positive", 4},
      {"mass fraction 0", "  parameters: {mass_fraction: 0}\n", "expected a number in (0, 0.9]", 4},
      {"inertia fraction", "  parameters: {inertia_fraction: 2}\n", "expected a number in (0, 0.9]", 4},
      {"com", "  parameters: {com_mm: 1e6}\n", "expected a number in (0, 100]", 4},
      {"best case", "  best_case: {foot: [R.Heel, R.Heel, R.Heel]}\n", "at least 3 distinct markers", 4},
      {"best case repeat", "  best_case: {foot: [R.Heel, R.Toe, R.Mid, R.Heel]}\n", "more than once", 4},
      {"empty name", "  output: {dir: out, name: ''}\n", "expected a plain, non-empty file name stem", 4},
  };
  for (const Case& c : cases) {
    const std::string file = (dir.path() / "run.yaml").string();
    std::string body = rea + c.body;
    if (std::string(c.body).find("output:") == std::string::npos) body += "  output: {dir: out}\n";
    rea::test::writeFile(file, body + "trial: {markers: a.trc}\n");
    const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
    EXPECT_EQ(r.status, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find("run.yaml:" + std::to_string(c.line)), std::string::npos) << c.what << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << c.what;
  }
}

// rea.load_registration: a mode it does not know is a config error naming file, line and key.
TEST(ReaLoadRegistrationConfig, UnknownModeIsAnInputError) {
  const rea::test::ScratchDir dir("rea_registration_mode");
  const std::string file = (dir.path() / "run.yaml").string();
  rea::test::writeFile(file, std::string(kRea) + "  load_registration: {mode: always}\n" + "trial: {markers: a.trc}\n");
  const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("run.yaml:5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected none, mean_residuals or least_squares, got 'always'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

/// rea_synth's noise-free REA subject (nominal 1BJM model) into `dir`.
void writeSyntheticSubject(const fs::path& dir) {
  const std::string models = std::string(REA_SOURCE_DIR) + "/models/";
  const auto synth = runCommand(rea::test::binary("rea_synth") + " --urdf " + models + "rea_1bjm.urdf --markers " +
                                models + "rea_1bjm_markers.yaml --rea " + dir.string() + " --noise-mm 0");
  ASSERT_EQ(synth.status, 0) << synth.output;
}

// A registration beyond its limits is not applied: the per-track fit gives way to the one
// registration of all tracks, that to the loads as measured, each step a warning in the log and
// in summary.json naming the key's file and line, the offset asked for and the limits (the
// synthetic subject's trial with the nominal model, whose residuals ask a small nonzero offset).
TEST(ReaLoadRegistrationConfig, OffsetBeyondTheLimitLeavesTheLoadsAsMeasuredAndSaysSo) {
  const rea::test::ScratchDir dir("rea_registration_limit");
  const std::string models = std::string(REA_SOURCE_DIR) + "/models/";
  ASSERT_NO_FATAL_FAILURE(writeSyntheticSubject(dir.path() / "subject"));
  for (const std::string mode : {"mean_residuals", "least_squares"}) {
    const std::string file = (dir.path() / "run.yaml").string();
    rea::test::writeFile(file,
                         "rea:\n"
                         "  model: " +
                             models +
                             "rea_1bjm.urdf\n"
                             "  marker_set: subject/markers.yaml\n"
                             "  load_registration: {mode: " +
                             mode +
                             ", max_cop_mm: 0.001}\n"
                             "  mods: '0'\n"
                             "  solver: {max_iterations: 2, progress: false}\n"
                             "  output: {dir: out_" +
                             mode +
                             "}\n"
                             "trial:\n"
                             "  markers: subject/walk_calib.trc\n"
                             "  forces: {mot: subject/walk_calib_grf.mot, external_loads: subject/walk_calib_grf.xml}\n"
                             "  window: {gait_cycle: right}\n"
                             "  resample_forces: markers\n");
    const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
    ASSERT_EQ(r.status, 0) << mode << ": " << r.output;
    EXPECT_NE(r.output.find("run.yaml:4"), std::string::npos) << mode << ": " << r.output;
    EXPECT_NE(r.output.find("the loads are used as measured"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("one registration of all tracks") != std::string::npos, mode == "least_squares")
        << r.output;
    std::ifstream in(dir.path() / ("out_" + mode) / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    int registration_warnings = 0;
    for (const auto& w : j.at("warnings"))
      if (w.at("code") == "registration") {
        ++registration_warnings;
        EXPECT_NE(w.at("message").get<std::string>().find("max_cop_mm 0.001"), std::string::npos) << w;
      }
    EXPECT_EQ(registration_warnings, mode == "least_squares" ? 2 : 1);
    for (const auto& l : j.at("loads")) EXPECT_EQ(l.at("kind"), "measured") << l;
  }
}

/// `mot` with the named columns' values replaced by nan (as rea_ik writes coordinates no
/// marker observes).
std::string withNanColumns(const std::string& mot, const std::vector<std::string>& names) {
  std::ifstream in(mot);
  std::stringstream out;
  std::string line;
  std::vector<bool> blank;
  bool data = false;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, '\t');) fields.push_back(f);
    if (!data && !fields.empty() && fields[0] == "time") {
      for (const std::string& f : fields) blank.push_back(std::find(names.begin(), names.end(), f) != names.end());
      data = true;
      out << line << "\n";
      continue;
    }
    if (data)
      for (size_t k = 0; k < fields.size() && k < blank.size(); ++k)
        if (blank[k]) fields[k] = "nan";
    for (size_t k = 0; k < fields.size(); ++k) out << (k ? "\t" : "") << fields[k];
    out << "\n";
  }
  return out.str();
}

// A lower-body marker set's initial motion (rea_ik leaves the arms nan): the REA holds those
// coordinates at 0 with a warning each and runs; rea.best_case clusters are checked before
// the solve (at least 3 markers, each in the trial, one body), exit 2 naming the key.
TEST(ReaInitialMotion, UnobservedCoordinatesAreHeldAndBestCaseClustersChecked) {
  const rea::test::ScratchDir dir("rea_unobserved");
  const std::string subject = (dir.path() / "subject").string();
  ASSERT_NO_FATAL_FAILURE(writeSyntheticSubject(subject));
  const std::vector<std::string> arms = {"arm_flex_r", "arm_add_r", "arm_rot_r", "elbow_flex_r",
                                         "arm_flex_l", "arm_add_l", "arm_rot_l", "elbow_flex_l"};
  rea::test::writeFile((dir.path() / "ik.mot").string(), withNanColumns(subject + "/walk_calib_truth.mot", arms));
  auto config = [&](const std::string& extra) {
    const std::string file = (dir.path() / "run.yaml").string();
    rea::test::writeFile(file,
                         "rea:\n"
                         "  model: subject/true_model.urdf\n"
                         "  marker_set: subject/markers.yaml\n"
                         "  initial_motion: ik.mot\n"
                         "  mods: none\n"
                         "  solver: {max_iterations: 2, progress: false}\n" +
                             extra +
                             "  output: {dir: out}\n"
                             "trial:\n"
                             "  markers: subject/walk_calib.trc\n"
                             "  forces: {mot: subject/walk_calib_grf.mot, external_loads: subject/walk_calib_grf.xml}\n"
                             "  window: {gait_cycle: right}\n");
    return file;
  };
  const auto ok = runCommand(rea::test::binary("rea_calibrate") + " --config " + config(""));
  ASSERT_EQ(ok.status, 0) << ok.output;
  for (const std::string& a : arms)
    EXPECT_NE(ok.output.find("coordinate '" + a + "' has no value in the window"), std::string::npos) << a;
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "summary.json"));
  fs::remove_all(dir.path() / "out");

  const struct {
    const char* what;
    const char* best_case;
    const char* expect;
  } bad[] = {
      {"two markers", "  best_case: {right_hindfoot: [R.Heel, R.Midfoot.Sup]}\n",
       "expected at least 3 distinct markers"},
      {"not in the trial", "  best_case: {right_hindfoot: [R.Heel, R.Midfoot.Sup, R.Nowhere]}\n",
       "rea.best_case.right_hindfoot: marker 'R.Nowhere' is not in both"},
      {"two bodies", "  best_case: {right_hindfoot: [R.Heel, R.Midfoot.Sup, L.Heel]}\n",
       "marker 'L.Heel' is on another body"},
  };
  for (const auto& b : bad) {
    const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + config(b.best_case));
    EXPECT_EQ(r.status, 2) << b.what << ": " << r.output;
    EXPECT_NE(r.output.find(b.expect), std::string::npos) << b.what << ": " << r.output;
    EXPECT_NE(r.output.find("run.yaml"), std::string::npos) << b.what << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << b.what;
  }
}

// summary.json's provenance: the program, its version and commit (as --version prints them),
// and every file the run read with its SHA-256 — checked against coreutils' sha256sum; a
// changed input changes its recorded hash and nothing else's.
TEST(ReaProvenance, SummaryRecordsProgramCommitAndEveryInputsHash) {
  const rea::test::ScratchDir dir("rea_provenance");
  ASSERT_NO_FATAL_FAILURE(writeSyntheticSubject(dir.path() / "subject"));
  const std::string file = (dir.path() / "run.yaml").string();
  rea::test::writeFile(file,
                       "rea:\n"
                       "  model: subject/true_model.urdf\n"
                       "  marker_set: subject/markers.yaml\n"
                       "  initial_motion: subject/walk_calib_truth.mot\n"
                       "  mods: none\n"
                       "  solver: {max_iterations: 1, progress: false}\n"
                       "  output: {dir: out}\n"
                       "trial:\n"
                       "  markers: subject/walk_calib.trc\n"
                       "  forces: {mot: subject/walk_calib_grf.mot, external_loads: subject/walk_calib_grf.xml}\n"
                       "  window: {gait_cycle: right}\n");
  auto run = [&] {
    const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
    EXPECT_EQ(r.status, 0) << r.output;
    return YAML::LoadFile((dir.path() / "out" / "summary.json").string())["provenance"];
  };
  const YAML::Node p = run();
  ASSERT_TRUE(p.IsMap());
  const std::string version = runCommand(rea::test::binary("rea_calibrate") + " --version").output;
  EXPECT_EQ("rea_calibrate " + p["version"].as<std::string>() + " (commit " + p["commit"].as<std::string>() + ")\n",
            version);
  std::map<std::string, std::string> hashes;
  for (const YAML::Node& f : p["files"]) {
    const std::string path = f["path"].as<std::string>(), sha = f["sha256"].as<std::string>();
    EXPECT_EQ(sha, runCommand("sha256sum '" + path + "'").output.substr(0, 64)) << path;
    hashes[f["role"].as<std::string>()] = sha;
  }
  for (const char* role : {"config", "model", "marker_set", "initial_motion", "trial.markers", "trial.forces.mot",
                           "trial.forces.external_loads"})
    EXPECT_EQ(hashes.count(role), 1u) << role;
  // One more line in the ground reactions' XML (a comment): its hash alone changes.
  { std::ofstream(dir.path() / "subject" / "walk_calib_grf.xml", std::ios::app) << "<!-- edited -->\n"; }
  fs::remove_all(dir.path() / "out");
  for (const YAML::Node& f : run()["files"]) {
    const std::string role = f["role"].as<std::string>();
    if (role == "trial.forces.external_loads") {
      EXPECT_NE(f["sha256"].as<std::string>(), hashes[role]);
    } else {
      EXPECT_EQ(f["sha256"].as<std::string>(), hashes[role]) << role;
    }
  }
}

}  // namespace
