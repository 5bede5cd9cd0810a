// One way in for every command: -h and --help print the usage on stdout and exit 0, --version
// exits 0, an unknown option is "program: error: unknown option ..." on stderr with the nearest
// allowed option suggested, exit 2; rea-batch.sh follows the same.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/hostile.hpp"

namespace {

using rea::test::runCommand;

const std::vector<std::string> kPrograms = {"rea_calibrate",   "rea_track",         "rea_ik",       "rea_scale",
                                            "rea_model",       "rea_synth",         "rea_dynamics", "rea_manifest",
                                            "rea_compare_mot", "rea_compare_params"};

TEST(Commands, HelpOnStdoutExitZeroForEveryCommand) {
  for (const std::string& p : kPrograms)
    for (const char* flag : {"--help", "-h"}) {
      // The group's stream alone reaches runCommand (which captures stdout and stderr).
      const auto out = runCommand("(" + rea::test::binary(p) + " " + flag + " 2>/dev/null)");
      EXPECT_EQ(out.status, 0) << p << " " << flag << ": " << out.output;
      EXPECT_NE(out.output.find("usage"), std::string::npos) << p << " " << flag << ": " << out.output;
      const auto err = runCommand("(" + rea::test::binary(p) + " " + flag + " >/dev/null)");
      EXPECT_EQ(err.output, "") << p << " " << flag << " wrote to stderr";
    }
}

TEST(Commands, VersionExitsZeroNamingTheProgram) {
  for (const std::string& p : kPrograms) {
    const auto r = runCommand(rea::test::binary(p) + " --version");
    EXPECT_EQ(r.status, 0) << p << ": " << r.output;
    EXPECT_EQ(r.output.rfind(p + " ", 0), 0u) << p << ": " << r.output;
  }
}

TEST(Commands, UnknownOptionsAreErrorsWithASuggestion) {
  for (const std::string p : {"rea_calibrate", "rea_track", "rea_ik", "rea_scale"}) {
    const auto r = runCommand("(" + rea::test::binary(p) + " --confg run.yaml >/dev/null)");
    EXPECT_EQ(r.status, 2) << p << ": " << r.output;
    EXPECT_EQ(r.output.rfind(p + ": error: unknown option --confg; did you mean --config?", 0), 0u)
        << p << ": " << r.output;
  }
  const auto far = runCommand(rea::test::binary("rea_ik") + " --zzzzzzzz 1");
  EXPECT_EQ(far.status, 2);
  EXPECT_EQ(far.output.find("did you mean"), std::string::npos) << far.output;  // nothing near
}

TEST(Commands, BatchScriptHelpAndBadJobs) {
  const std::string batch = "bash " + std::string(REA_SOURCE_DIR) + "/scripts/rea-batch.sh";
  const auto help = runCommand("(" + batch + " --help 2>/dev/null)");
  EXPECT_EQ(help.status, 0) << help.output;
  EXPECT_NE(help.output.find("usage: scripts/rea-batch.sh"), std::string::npos) << help.output;
  for (const char* jobs : {"99999999999999999999", "0", "-3", "two", "007"}) {
    const auto r = runCommand(batch + " manifest.yaml --jobs " + jobs);
    EXPECT_EQ(r.status, 2) << jobs << ": " << r.output;
    EXPECT_NE(r.output.find("rea-batch: error: --jobs expects a whole number in 1..4096"), std::string::npos)
        << jobs << ": " << r.output;
  }
}

}  // namespace
