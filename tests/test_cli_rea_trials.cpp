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

}  // namespace
