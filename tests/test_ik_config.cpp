// The ik: section's schema (src/ik/ik_schema.cpp): the printed effective section parses back to
// the same options, and bad values are refused naming file, line and key before any IK runs.
#include <gtest/gtest.h>

#include <string>

#include "rea/config/config.hpp"
#include "rea/ik/ik_config.hpp"

namespace {

rea::prep::IkRunConfig parse(const std::string& ik_body) {
  const auto root = rea::config::ConfigNode::parse("ik:\n" + ik_body, "ik.yaml", "/base");
  return rea::prep::parseIkConfig(root["ik"]);
}

const char* kMinimal = "  model: m.urdf\n  marker_set: s.yaml\n  output: {dir: out}\n";

std::string refusal(const std::string& extra) {
  try {
    parse(std::string(kMinimal) + extra);
  } catch (const rea::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(IkConfigSchema, PrintedSectionParsesBackToTheSameOptions) {
  const rea::prep::IkRunConfig a = parse(
      "  model: m.urdf\n  marker_set: s.yaml\n  weights: {default: 2, groups: {foot: 10}, markers: {R.Heel: 50}}\n"
      "  joint_limits: false\n  best_case: {foot: [a, b, c]}\n"
      "  refine_offsets: {markers: [A, B], iterations: 5}\n  output: {dir: out, name: walk}\n");
  const std::string printed = rea::prep::printIkConfig(a);
  const auto back = rea::config::ConfigNode::parse(printed, "printed.yaml", "/elsewhere");
  const rea::prep::IkRunConfig b = rea::prep::parseIkConfig(back["ik"]);
  EXPECT_EQ(rea::prep::printIkConfig(b), printed);
  EXPECT_EQ(b.model_path, "/base/m.urdf");
  EXPECT_DOUBLE_EQ(b.weights.default_weight, 2.0);
  EXPECT_DOUBLE_EQ(b.weights.groups.at("foot"), 10.0);
  EXPECT_FALSE(b.options.joint_limits);
  EXPECT_EQ(b.best_case.at("foot").size(), 3u);
  EXPECT_EQ(b.refine_markers.size(), 2u);
  EXPECT_EQ(b.refine_iterations, 5);
  EXPECT_EQ(b.output_name, "walk");
  for (const auto& k : rea::prep::ikConfigSchema().keys())
    EXPECT_NE(printed.find(k.path.substr(k.path.rfind('.') + 1) + ":"), std::string::npos) << k.path;
}

TEST(IkConfigSchema, DefaultsAreTheStructsOwn) {
  const rea::prep::IkRunConfig c = parse(kMinimal);
  EXPECT_EQ(c.output_name, "ik");
  EXPECT_EQ(c.refine_iterations, 3);
  EXPECT_TRUE(c.options.joint_limits);
  EXPECT_DOUBLE_EQ(c.weights.default_weight, 1.0);
}

TEST(IkConfigSchema, BadValuesAreRefusedNamingTheKey) {
  EXPECT_NE(refusal("  weights: {default: -1}\n").find("ik.weights.default"), std::string::npos);
  EXPECT_NE(refusal("  weights: {groups: {foot: -3}}\n").find("foot"), std::string::npos);
  EXPECT_NE(refusal("  refine_offsets: {markers: [A], iterations: 0}\n").find("ik.refine_offsets.iterations"),
            std::string::npos);
  EXPECT_NE(refusal("  refine_offsets: {iterations: 2}\n").find("refine_offsets.markers"), std::string::npos);
  EXPECT_NE(refusal("  best_case: {foot: [a, a, a]}\n").find("3 distinct markers"), std::string::npos);
  EXPECT_NE(refusal("  joint_limit: true\n").find("joint_limits"), std::string::npos);  // the suggestion
  EXPECT_EQ(refusal(""), "");  // the minimal section itself parses
  const std::string empty_name = [] {
    try {
      parse("  model: m.urdf\n  marker_set: s.yaml\n  output: {dir: out, name: ''}\n");
    } catch (const rea::config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(empty_name.find("ik.output.name"), std::string::npos) << empty_name;
  const std::string no_model = [] {
    try {
      parse("  marker_set: s.yaml\n  output: {dir: out}\n");
    } catch (const rea::config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(no_model.find("model"), std::string::npos) << no_model;
  EXPECT_NE(refusal("  weights: {default: -1}\n").find("ik.yaml:"), std::string::npos);
}

}  // namespace
