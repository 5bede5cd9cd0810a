// docs/outputs.md describes the output contract of include/rea/rea/outputs.hpp: one table row per
// role with its suffix and whether only a calibration writes it, in the contract's order.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "rea/rea/outputs.hpp"

namespace {

TEST(OutputContract, DocsTableMatchesTheDeclaredFiles) {
  std::ifstream in(std::string(REA_SOURCE_DIR) + "/docs/outputs.md");
  ASSERT_TRUE(in) << "docs/outputs.md missing";
  const std::regex row(R"(^\| `(\w+)` \| `([^`]+)` \| (yes|no) \|)");
  std::vector<std::string> roles;
  std::string line;
  size_t k = 0;
  const auto& files = rea::rea::outputFiles();
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    ASSERT_LT(k, files.size()) << "docs/outputs.md has more roles than outputs.hpp: " << line;
    EXPECT_EQ(m[1].str(), files[k].role) << line;
    EXPECT_EQ(m[2].str(), files[k].suffix) << line;
    EXPECT_EQ(m[3].str() == "yes", files[k].calibration) << line;
    ++k;
  }
  EXPECT_EQ(k, files.size()) << "docs/outputs.md lacks roles of outputs.hpp";
  EXPECT_EQ(rea::rea::outputName("motion", "walk"), "walk_rea.mot");
  EXPECT_THROW(rea::rea::outputName("no_such_role", "walk"), std::out_of_range);
}

}  // namespace
