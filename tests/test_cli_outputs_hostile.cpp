// (Linked as a cli test: it only runs the rea_ik command.)
// Output names that would leave output.dir or that hold control bytes stop rea_ik at the
// config line, before anything is read or written.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/hostile.hpp"

namespace {

namespace fs = std::filesystem;

rea::test::CommandResult runIk(const rea::test::ScratchDir& dir, const std::string& name_yaml) {
  const std::string models = std::string(REA_SOURCE_DIR) + "/models/";
  const std::string config = dir.file("run.yaml");
  rea::test::writeFile(config, "ik:\n  model: " + models + "rea_1bjm.urdf\n  marker_set: " + models +
                                   "rea_1bjm_markers.yaml\n  output:\n    dir: out\n    name: " + name_yaml +
                                   "\ntrial:\n  markers: walk.trc\n");
  return rea::test::runCommand(rea::test::binary("rea_ik") + " --config " + config);
}

TEST(OutputsHostile, NameWithParentDirectoryIsAConfigErrorAtItsLine) {
  rea::test::ScratchDir dir("ik_name_dotdot");
  const auto r = runIk(dir, "../../escaped");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("run.yaml:6: ik.output.name"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("path separator"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

TEST(OutputsHostile, NulInTheNameIsAConfigErrorPrintedEscaped) {
  rea::test::ScratchDir dir("ik_name_nul");
  const auto r = runIk(dir, "\"walk\\0one\"");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("ik.output.name"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("walk\\x00one"), std::string::npos) << r.output;
}

}  // namespace
