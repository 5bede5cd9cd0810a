// Every command answers --version with its name, the project version and the git commit it
// was built from — checked against git itself where the source is a checkout: a commit of this
// tree (HEAD or, for a build older than the last commit, an ancestor; HEAD itself in CI) —
// and exits 0 without doing anything else.
#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <string>

#include "rea/cli/version.hpp"
#include "support/hostile.hpp"

namespace {

std::string git(const std::string& args) { return "git -C '" + std::string(REA_SOURCE_DIR) + "' " + args; }

/// `git rev-parse --short=12 HEAD` of the source tree, or "" outside a checkout.
std::string sourceCommit() {
  const auto r = rea::test::runCommand(git("rev-parse --short=12 HEAD"));
  if (r.status != 0 || r.output.size() < 12) return "";
  return r.output.substr(0, 12);
}

/// Whether `commit` is HEAD or one of its ancestors (a build older than the last commit).
bool isAncestorOfHead(const std::string& commit) {
  return rea::test::runCommand(git("merge-base --is-ancestor " + commit + " HEAD")).status == 0;
}

TEST(CliVersion, EveryCommandNamesVersionAndCommit) {
  const std::string head = sourceCommit();
  const std::regex line(R"(([a-z_]+) (\d+\.\d+\.\d+) \(commit ([0-9a-f]{12}(-dirty)?|unknown)\)\n)");
  for (const char* app : {"rea_calibrate", "rea_track", "rea_scale", "rea_ik", "rea_model", "rea_synth", "rea_dynamics",
                          "rea_compare_mot", "rea_compare_params"}) {
    const auto r = rea::test::runCommand(rea::test::binary(app) + " --version");
    EXPECT_EQ(r.status, 0) << app << ": " << r.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(r.output, m, line)) << app << ": '" << r.output << "'";
    EXPECT_EQ(m[1].str(), app);
    EXPECT_EQ(m[2].str(), rea::cli::version());
    if (head.empty()) continue;
    // A build made before the last commit reports that older commit; CI builds what it tests.
    const std::string built = m[3].str().substr(0, 12);
    EXPECT_TRUE(isAncestorOfHead(built)) << app << ": " << built << " is no commit of this tree";
    if (std::getenv("CI") && std::string(std::getenv("CI")) == "true") {
      EXPECT_EQ(built, head) << app;
    }
  }
}

}  // namespace
