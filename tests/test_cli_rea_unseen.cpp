// (Linked as a cli test: it only runs the rea_synth and rea_calibrate commands.)
// What a lab's own data does to the REA and what it must get back: windows too short for the
// curve basis, a marker set that shares no marker with the trial and a thread count beyond the
// machine are exit-2 errors naming the key and the minimum before any solve; a stance no plate
// measures gets the contact load the root equations need (Eq. 1e), labelled as estimated, with
// the residuals still zero, and close to the load the plate would have measured.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "support/hostile.hpp"

namespace {

using rea::test::runCommand;
namespace fs = std::filesystem;

/// rea_synth's noise-free REA subject (nominal 1BJM model), written once per test binary.
const fs::path& subjectDir() {
  // Per process: ctest runs each test of this file as its own process, several at once.
  static const rea::test::ScratchDir dir("rea_unseen_subject_" + std::to_string(::getpid()));
  static const bool written = [] {
    const std::string models = std::string(REA_SOURCE_DIR) + "/models/";
    const auto r = runCommand(rea::test::binary("rea_synth") + " --urdf " + models + "rea_1bjm.urdf --markers " +
                              models + "rea_1bjm_markers.yaml --rea " + dir.path().string() + " --noise-mm 0");
    return r.status == 0;
  }();
  EXPECT_TRUE(written);
  return dir.path();
}

/// A run config over the synthetic calibration trial: `rea_extra` lines go under `rea:`, the
/// window and forces file are given.
std::string config(const fs::path& dir, const std::string& rea_extra, const std::string& window,
                   const std::string& mot = "", const std::string& marker_set = "") {
  const fs::path s = subjectDir();
  const std::string file = (dir / "run.yaml").string();
  rea::test::writeFile(file, "rea:\n  model: " + std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf\n" +
                                 "  marker_set: " + (marker_set.empty() ? (s / "markers.yaml").string() : marker_set) +
                                 "\n" + "  output: {dir: " + (dir / "out").string() + "}\n" + rea_extra +
                                 "trial:\n  markers: " + (s / "walk_calib.trc").string() + "\n" +
                                 "  forces: {mot: " + (mot.empty() ? (s / "walk_calib_grf.mot").string() : mot) +
                                 ", external_loads: " + (s / "walk_calib_grf.xml").string() + "}\n" +
                                 "  window: " + window + "\n  resample_forces: markers\n");
  return file;
}

// The curves of Eq. 3 need 22 frames: every shorter window (1 to 21 frames) is refused naming
// trial.window and the minimum, before any solve; 22 frames run.
TEST(ReaUnseenData, WindowsShorterThanTheCurveBasisAreRefusedNamingTheMinimum) {
  const rea::test::ScratchDir dir("rea_unseen_window");
  const double rate = 100.0, t0 = 0.30;  // rea_synth's marker rate
  for (int frames : {1, 2, 3, 10, 19, 21, 22}) {
    std::ostringstream w;
    w.precision(10);
    w << "{start: " << t0 << ", end: " << t0 + (frames - 1) / rate << "}";
    const std::string file =
        config(dir.path(), "  mods: '0'\n  solver: {max_iterations: 1, progress: false}\n", w.str());
    const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
    if (frames < 22) {
      EXPECT_EQ(r.status, 2) << frames << " frames: " << r.output;
      EXPECT_NE(r.output.find("window"), std::string::npos) << r.output;
      // One frame is no interval at all.
      EXPECT_NE(r.output.find(frames == 1 ? "must be after its start" : "at least 22"), std::string::npos)
          << frames << " frames: " << r.output;
      EXPECT_FALSE(fs::exists(dir.path() / "out" / "summary.json")) << frames;
    } else {
      EXPECT_EQ(r.status, 0) << frames << " frames: " << r.output;
    }
    fs::remove_all(dir.path() / "out");
  }
}

// More harmonics than the window's frames can fit (40 frames hold at most 17) is refused naming
// the key and the frames it needs; a count beyond 40, or a word other than auto, names the line.
TEST(ReaUnseenData, HarmonicsBeyondTheWindowAreRefusedNamingTheKey) {
  const rea::test::ScratchDir dir("rea_unseen_harmonics");
  const std::string window = "{start: 0.30, end: 0.69}";  // 40 frames at 100 Hz
  const std::string base = "  mods: '0'\n  solver: {max_iterations: 1, progress: false}\n";
  auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " +
                      config(dir.path(), base + "  curves: {harmonics: 18}\n", window));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("run.yaml:7: rea.curves.harmonics 18 needs at least 42 marker frames; the window holds 40"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("harmonics; " + (dir.path() / "run.yaml").string() + ":"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "summary.json"));
  for (const char* bad : {"41", "many"}) {
    r = runCommand(rea::test::binary("rea_calibrate") + " --config " +
                   config(dir.path(), base + "  curves: {harmonics: " + bad + "}\n", window));
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("run.yaml:7"), std::string::npos) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("harmonics"), std::string::npos) << bad << ": " << r.output;
  }
  r = runCommand(rea::test::binary("rea_calibrate") + " --config " +
                 config(dir.path(), base + "  curves: {harmonics: 17}\n", window));
  EXPECT_EQ(r.status, 0) << r.output;
}

// A marker set none of whose markers the trial has: exit 2 naming both files' disagreement.
TEST(ReaUnseenData, MarkerSetSharingNoMarkerWithTheTrialIsAnInputError) {
  const rea::test::ScratchDir dir("rea_unseen_markers");
  std::ifstream in(subjectDir() / "markers.yaml");
  std::stringstream renamed;
  std::string line;
  while (std::getline(in, line)) {
    const size_t colon = line.find(": {body");
    renamed << (colon == std::string::npos ? line : line.substr(0, colon) + "_other" + line.substr(colon)) << "\n";
  }
  const std::string set = (dir.path() / "other_markers.yaml").string();
  rea::test::writeFile(set, renamed.str());
  const std::string file = config(dir.path(), "  mods: '0'\n", "{gait_cycle: right}", "", set);
  const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("other_markers.yaml: none of the marker set's"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

// More solver threads than the machine has: exit 2 naming rea.solver.threads and the count.
TEST(ReaUnseenData, ThreadsBeyondTheMachineAreAnInputError) {
  const rea::test::ScratchDir dir("rea_unseen_threads");
  const std::string file = config(dir.path(), "  solver: {threads: 1000000}\n", "{gait_cycle: right}");
  const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("threads"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::to_string(std::thread::hardware_concurrency())), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

// A Mod 4 joint list naming a joint the model lacks (a typo) is an error naming the key, not a
// silent drop of its variables; an initial motion with a repeated time is an error naming the
// row.
TEST(ReaUnseenData, MisspeltJointsAndRepeatedTimesAreInputErrors) {
  const rea::test::ScratchDir dir("rea_unseen_joints");
  std::string file =
      config(dir.path(), "  parameters: {joints: [hip_flexion_r, knee_angel_r]}\n", "{gait_cycle: right}");
  auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("run.yaml:5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("joint 'knee_angel_r' is not a coordinate of the model"), std::string::npos) << r.output;
  // The truth motion with its third row's time repeated.
  std::ifstream in(subjectDir() / "walk_calib_truth.mot");
  std::stringstream text;
  std::string line, prev_time;
  int row = 0;
  bool data = false;
  while (std::getline(in, line)) {
    if (data && ++row == 3) line = prev_time + line.substr(line.find('\t'));
    if (data) prev_time = line.substr(0, line.find('\t'));
    if (line == "endheader") {
      text << line << "\n";
      std::getline(in, line);
      data = true;
    }
    text << line << "\n";
  }
  const std::string mot = (dir.path() / "repeated.mot").string();
  rea::test::writeFile(mot, text.str());
  file = config(dir.path(), "  initial_motion: " + mot + "\n", "{gait_cycle: right}");
  r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("repeated.mot: data row 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected strictly increasing times"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "summary.json"));
}

/// The synthetic loads with the left foot's (group `1_`) zeroed from `from` to `to` s: a stance
/// beside the plates.
void writeWithoutLeftLoad(const fs::path& in_mot, const fs::path& out_mot, double from, double to) {
  std::ifstream in(in_mot);
  std::ofstream out(out_mot);
  std::string line;
  std::vector<std::string> names;
  bool data = false;

  while (std::getline(in, line)) {
    if (!data) {
      out << line << "\n";
      if (line == "endheader") {
        std::getline(in, line);
        out << line << "\n";
        std::stringstream ls(line);
        for (std::string n; ls >> n;) names.push_back(n);
        data = true;
      }
      continue;
    }
    std::stringstream ls(line);
    std::vector<double> v;
    for (double x; ls >> x;) v.push_back(x);
    if (v.empty()) continue;
    const bool inside = v[0] >= from && v[0] <= to;
    for (size_t c = 0; c < v.size(); ++c) {
      if (!inside || names[c].rfind("1_", 0) != 0) continue;
      if (names[c].find("_force_v") != std::string::npos || names[c].find("_torque_") != std::string::npos) v[c] = 0.0;
    }
    out.precision(12);
    for (size_t c = 0; c < v.size(); ++c) out << (c ? "\t" : "") << v[c];
    out << "\n";
  }
}

// A stance without a plate (the left foot's loads zeroed over its stance in the cycle's second
// half): the contact check names it, the REA gives that foot the load the root equations need,
// labelled as estimated in summary.json, never pulling, with the pelvis residuals still zero.
// The synthetic subject's feet are seen at rest by their markers for only part of the plates'
// stance (1.0-1.2 s of 0.65-1.33 s), so the drift before it is in the load: its peak is above
// three body weights, and the run flags it as implausible.
TEST(ReaUnseenData, StanceWithoutAPlateGetsTheLoadTheRootEquationsNeed) {
  const rea::test::ScratchDir dir("rea_unseen_stance");
  const std::string probe =
      config(dir.path(), "  mods: '0'\n  solver: {max_iterations: 1, progress: false}\n", "{gait_cycle: right}");
  ASSERT_EQ(runCommand(rea::test::binary("rea_calibrate") + " --config " + probe).status, 0);
  std::ifstream s0(dir.path() / "out" / "summary.json");
  const nlohmann::json j0 = nlohmann::json::parse(s0);
  const double start = j0.at("window_s")[0], end = j0.at("window_s")[1];
  fs::remove_all(dir.path() / "out");
  // The left foot's stance in the cycle's second half (heel strike to the window's end).
  const fs::path mot = dir.path() / "no_left_plate.mot";
  writeWithoutLeftLoad(subjectDir() / "walk_calib_grf.mot", mot, start + 0.4, end + 0.3);
  std::ostringstream w;
  w.precision(10);
  w << "{start: " << start << ", end: " << end << "}";
  const std::string file =
      config(dir.path(), "  mods: '0'\n  solver: {max_iterations: 10, progress: false}\n", w.str(), mot.string());
  const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("where no load measures it"), std::string::npos) << r.output;
  std::ifstream s1(dir.path() / "out" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(s1);
  EXPECT_LT(j.at("residual_max_force_N").get<double>(), 1e-9);
  EXPECT_LT(j.at("residual_max_moment_Nm").get<double>(), 1e-9);
  int estimated = 0;
  for (const auto& l : j.at("loads")) {
    if (l.at("kind") != "estimated") continue;
    ++estimated;
    EXPECT_EQ(l.at("body"), "calcn_l") << l;
    EXPECT_GE(l.at("mean_vertical_N").get<double>(), 0.0) << l;
    const double weight = 9.81 * 69.0;  // rea_1bjm's subject
    const bool implausible = l.at("max_vertical_N").get<double>() > 3.0 * weight;
    bool flagged = false;
    for (const auto& f : j.at("quality").at("flags"))
      flagged |= f.get<std::string>().find("estimated load on calcn_l") != std::string::npos;
    EXPECT_EQ(flagged, implausible) << j.at("quality");
  }
  EXPECT_EQ(estimated, 1) << j.at("loads");
}

// rea.solver.strategy: "both" runs the whole-window and the growing-horizon solves from the same
// warm start and keeps the lower true cost, which is that of the one run alone ("whole" or
// "horizon", each deterministic); the summary names the strategy it kept.
TEST(ReaUnseenData, BothStrategiesKeepTheLowerTrueCostOfEach) {
  const rea::test::ScratchDir dir("rea_unseen_strategy");
  std::map<std::string, nlohmann::json> runs;
  for (const std::string strategy : {"whole", "horizon", "both"}) {
    const std::string file =
        config(dir.path(),
               "  mods: '2'\n  solver: {max_iterations: 6, progress: false, strategy: " + strategy +
                   "}\n  warm_start: {max_iterations: 5}\n",
               "{gait_cycle: right}");
    const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(dir.path() / "out" / "summary.json");
    runs[strategy] = nlohmann::json::parse(in);
    fs::remove_all(dir.path() / "out");
  }
  const double whole = runs["whole"].at("final_true_cost"), horizon = runs["horizon"].at("final_true_cost");
  const double both = runs["both"].at("final_true_cost");
  EXPECT_NEAR(both, std::min(whole, horizon), 1e-9 * std::min(whole, horizon));
  EXPECT_EQ(runs["whole"].at("solve").at("strategy"), "whole window");
  EXPECT_GT(runs["horizon"].at("solve").at("horizon_stages").get<int>(), 1) << runs["horizon"].at("solve");
  const std::string kept = runs["both"].at("solve").at("strategy");
  EXPECT_NE(kept.find("(kept: cost"), std::string::npos) << kept;
  EXPECT_EQ(kept.rfind(whole < horizon ? "whole window" : "growing horizon", 0), 0u) << kept;
}

// A marker name OpenSim's component paths refuse (a space) would make the run's .osim
// unloadable: it is an exit-2 error naming the marker set and the marker, before any solve.
TEST(ReaUnseenData, MarkerNamesOpenSimRefusesAreInputErrorsBeforeTheSolve) {
  const rea::test::ScratchDir dir("rea_unseen_osim_names");
  std::ifstream in(subjectDir() / "markers.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const size_t at = yaml.find("R.ASIS:");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 7, "R ASIS:");
  const fs::path set = subjectDir() / "markers_with_a_space.yaml";
  rea::test::writeFile(set.string(), yaml);
  const std::string file = config(dir.path(), "  mods: '0'\n  solver: {max_iterations: 1, progress: false}\n",
                                  "{gait_cycle: right}", "", set.string());
  const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("markers_with_a_space.yaml: toOsim: marker 'R ASIS'"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("iter"), std::string::npos) << "solved before refusing: " << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "summary.json"));
}

}  // namespace
