// (Linked as a cli test: it only runs the rea_dynamics command.)
// rea_dynamics on models too large to print or time naively: the summary times within a
// budget instead of a fixed 20,000 calls, and a matrix too large to print is refused with a
// message saying how to get it. Models are generated here.
#include <gtest/gtest.h>

#include <regex>

#include "support/hostile.hpp"

namespace {

using rea::test::runCommand;

std::string dynamics() { return rea::test::binary("rea_dynamics"); }

TEST(DynamicsHostile, SummaryOfAThousandLinkChainTimesFewerCallsThanTheOldFixedCount) {
  rea::test::ScratchDir dir("dyn_summary");
  const std::string urdf = dir.file("chain.urdf");
  rea::test::writeFile(urdf, rea::test::chainUrdf(1000, "revolute"));
  const auto r = runCommand(dynamics() + " --urdf " + urdf + " --summary");
  ASSERT_EQ(r.status, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.output, m, std::regex(R"(mass matrix 999x999 in [0-9.]+ us \(median, ([0-9]+) calls\))")))
      << r.output;
  EXPECT_GE(std::stoi(m[1]), 1);
  EXPECT_LT(std::stoi(m[1]), 20000);
}

TEST(DynamicsHostile, MatrixTooLargeToPrintIsRefusedWithTheWayToGetIt) {
  rea::test::ScratchDir dir("dyn_large");
  const std::string urdf = dir.file("chain.urdf");
  rea::test::writeFile(urdf, rea::test::chainUrdf(10000, "revolute"));
  const auto r = runCommand(dynamics() + " --urdf " + urdf);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("9999 coordinates"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--summary"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--large-output"), std::string::npos) << r.output;
}

TEST(DynamicsHostile, ChainBeyondTheLoaderLimitIsAnInputError) {
  rea::test::ScratchDir dir("dyn_huge");
  const std::string urdf = dir.file("chain.urdf");
  rea::test::writeFile(urdf, rea::test::chainUrdf(100000));
  const auto r = runCommand(dynamics() + " --urdf " + urdf + " --summary");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bytes, more than the URDF limit of 16777216 bytes"), std::string::npos) << r.output;
}

TEST(DynamicsHostile, BenchCountOutOfRangeIsAnArgumentError) {
  const std::string urdf = std::string(REA_SOURCE_DIR) + "/tests/urdf/branching_tree.urdf";
  const auto r = runCommand(dynamics() + " --urdf " + urdf + " --bench 1e12");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--bench needs a whole number of calls from 1 to 1e9"), std::string::npos) << r.output;
}

}  // namespace
