// docs/outputs.md describes the output contract of include/rea/elim/outputs.hpp: one table row per
// role with its suffix and whether only a calibration writes it, in the contract's order.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "rea/elim/outputs.hpp"

namespace {

TEST(OutputContract, DocsTableMatchesTheDeclaredFiles) {
  std::ifstream in(std::string(REA_SOURCE_DIR) + "/docs/outputs.md");
  ASSERT_TRUE(in) << "docs/outputs.md missing";
  const std::regex row(R"(^\| `(\w+)` \| `([^`]+)` \| (yes|no) \|)");
  std::vector<std::string> roles;
  std::string line;
  size_t k = 0;
  const auto& files = rea::elim::outputFiles();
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
  EXPECT_EQ(rea::elim::outputName("motion", "walk"), "walk_rea.mot");
  EXPECT_THROW(rea::elim::outputName("no_such_role", "walk"), std::out_of_range);
}

/// The rows `| `role` | `suffix` | written |` of the table after `heading` (up to the next table).
std::vector<std::vector<std::string>> stepRows(const std::string& heading_start) {
  std::ifstream in(std::string(REA_SOURCE_DIR) + "/docs/outputs.md");
  const std::regex row(R"(^\| `(\w+)` \| `([^`]*)` \| ([^|]+) \|)");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool after = false, in_table = false;
  while (std::getline(in, line)) {
    if (!after) {
      after = line.rfind(heading_start, 0) == 0;
      continue;
    }
    std::smatch m;
    if (std::regex_search(line, m, row)) {
      in_table = true;
      std::string written = m[3].str();
      written.erase(written.find_last_not_of(' ') + 1);
      rows.push_back({m[1].str(), m[2].str(), written});
    } else if (in_table) {
      break;
    }
  }
  return rows;
}

void expectRowsMatch(const std::string& heading, const std::vector<rea::elim::StepOutputFile>& files) {
  const auto rows = stepRows(heading);
  ASSERT_EQ(rows.size(), files.size()) << "docs/outputs.md, the table after '" << heading << "'";
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][0], files[k].role);
    EXPECT_EQ(rows[k][1], files[k].suffix) << rows[k][0];
    EXPECT_EQ(rows[k][2], files[k].written) << rows[k][0];
  }
}

TEST(OutputContract, DocsTablesMatchTheIkAndScaleFiles) {
  expectRowsMatch("rea_ik writes", rea::elim::ikOutputFiles());
  expectRowsMatch("rea_scale's model", rea::elim::scaleOutputFiles());
  EXPECT_EQ(rea::elim::stepOutputName(rea::elim::ikOutputFiles(), "summary", "walk_ik"), "walk_ik_summary.json");
  EXPECT_THROW(rea::elim::stepOutputName(rea::elim::ikOutputFiles(), "no_such_role", "x"), std::out_of_range);
}

}  // namespace
