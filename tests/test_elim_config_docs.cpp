// The config's reference (docs/config.md) is generated from the schema it documents: a key added,
// removed or changed in src/elim/run_schema.cpp without regenerating the file fails here
// (regenerate: build/rea_calibrate --config-docs > docs/config.md). The printed effective config
// parses back to the same options.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "rea/config/config.hpp"
#include "rea/elim/run_schema.hpp"

namespace {

TEST(RunConfigSchema, DocsConfigMdIsTheSchemasOwn) {
  std::ifstream in(std::string(REA_SOURCE_DIR) + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), rea::elim::runConfigMarkdown())
      << "docs/config.md is stale: build/rea_calibrate --config-docs > docs/config.md";
}

TEST(RunConfigSchema, PrintedConfigParsesBackToTheSameConfig) {
  const std::string yaml =
      "rea:\n  model: m.urdf\n  marker_set: s.yaml\n  mods: '123'\n"
      "  solver: {max_iterations: 37, horizon: {start_s: 0.5}}\n"
      "  parameters: {com_mm: 4, joints: [knee_angle_r]}\n"
      "  weights: {roles: {thigh: 5}, markers: {R.Heel: 50}}\n"
      "  best_case: {foot: [a, b, c]}\n"
      "  output: {dir: out, name: walk}\n";
  const rea::config::ConfigNode root = rea::config::ConfigNode::parse(yaml, "run.yaml", "/base");
  const rea::elim::RunConfig a = rea::elim::parseRunConfig(root["rea"]);
  const std::string printed = rea::elim::printRunConfig(a);
  const rea::config::ConfigNode back = rea::config::ConfigNode::parse(printed, "printed.yaml", "/base");
  const rea::elim::RunConfig b = rea::elim::parseRunConfig(back["rea"]);
  EXPECT_EQ(rea::elim::printRunConfig(b), printed);
  EXPECT_EQ(b.solver.max_iterations, 37);
  EXPECT_DOUBLE_EQ(b.solver.horizon_start_s, 0.5);
  EXPECT_DOUBLE_EQ(b.mod4.com_m, 0.004);
  EXPECT_EQ(b.mods.label(), a.mods.label());
  EXPECT_EQ(b.best_case.at("foot").size(), 3u);
  EXPECT_EQ(b.output_name, "walk");
  EXPECT_EQ(b.model_path, "/base/m.urdf");
  // Every key of the schema is in the printed config, defaults filled.
  for (const auto& k : rea::elim::runConfigSchema().keys()) {
    const std::string last = k.path.substr(k.path.rfind('.') + 1);
    EXPECT_NE(printed.find(last + ":"), std::string::npos) << k.path;
  }
}

}  // namespace
