// (Linked as a cli test: it only runs the rea_calibrate command.)
// rea_calibrate's `trials:` list (several calibration trials sharing the model parameters):
// malformed lists are input errors (exit 2) that name the file, the line and the key, before
// any data is read, and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/hostile.hpp"

namespace {

using rea::test::runCommand;
namespace fs = std::filesystem;

struct Case {
  const char* what;
  const char* body;     ///< the config after the rea: section
  const char* expect;   ///< text the message must hold
  int line;             ///< the line it must name (0: any)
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
      {"path in name", "trials:\n  - name: ../up\n    trial: {markers: a.trc}\n",
       "contains a path separator", 6},
  };
  for (const Case& c : cases) {
    const std::string file = (dir.path() / "run.yaml").string();
    rea::test::writeFile(file, std::string(kRea) + c.body);
    const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
    EXPECT_EQ(r.status, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find("run.yaml"), std::string::npos) << c.what << ": " << r.output;
    if (c.line > 0) {
      EXPECT_NE(r.output.find("run.yaml:" + std::to_string(c.line)), std::string::npos)
          << c.what << ": " << r.output;
    }
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << c.what;
  }
}

// rea.load_registration: a mode it does not know is a config error naming file, line and key.
TEST(ReaLoadRegistrationConfig, UnknownModeIsAnInputError) {
  const rea::test::ScratchDir dir("rea_registration_mode");
  const std::string file = (dir.path() / "run.yaml").string();
  rea::test::writeFile(file, std::string(kRea) + "  load_registration: {mode: always}\n" +
                                 "trial: {markers: a.trc}\n");
  const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("run.yaml:5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected none or mean_residuals, got 'always'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

// A registration beyond its limits is refused before the solve: exit 2, the config key's file
// and line, the offset asked for and the limits, nothing written (the synthetic subject's
// trial with the nominal model, whose mean residuals ask for a small but nonzero offset).
TEST(ReaLoadRegistrationConfig, OffsetBeyondTheLimitIsRefusedNamingTheKey) {
  const rea::test::ScratchDir dir("rea_registration_limit");
  const std::string models = std::string(REA_SOURCE_DIR) + "/models/";
  const std::string subject = (dir.path() / "subject").string();
  const auto synth = runCommand(rea::test::binary("rea_synth") + " --urdf " + models +
                                "rea_1bjm.urdf --markers " + models +
                                "rea_1bjm_markers.yaml --rea " + subject + " --noise-mm 0");
  ASSERT_EQ(synth.status, 0) << synth.output;
  const std::string file = (dir.path() / "run.yaml").string();
  rea::test::writeFile(file, "rea:\n"
                             "  model: " + models + "rea_1bjm.urdf\n"
                             "  marker_set: subject/markers.yaml\n"
                             "  load_registration: {mode: mean_residuals, max_cop_mm: 0.001}\n"
                             "  output: {dir: out}\n"
                             "trial:\n"
                             "  markers: subject/walk_calib.trc\n"
                             "  forces: {mot: subject/walk_calib_grf.mot, external_loads: subject/walk_calib_grf.xml}\n"
                             "  window: {gait_cycle: right}\n"
                             "  resample_forces: markers\n");
  const auto r = runCommand(rea::test::binary("rea_calibrate") + " --config " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("run.yaml:4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("centre-of-pressure offset of"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("max_cop_mm 0.001"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

}  // namespace
