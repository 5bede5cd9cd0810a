// Run configs that are ambiguous or hostile, generated here: repeated keys, control bytes in
// strings, alias bombs, deep nesting, oversized text. Each is a ConfigError naming the file
// and line; none crashes or hangs.
#include <gtest/gtest.h>

#include "rea/config/config.hpp"

namespace {

using rea::config::ConfigError;
using rea::config::ConfigNode;

std::string errorOf(const std::string& text, const std::string& key = "") {
  try {
    const ConfigNode root = ConfigNode::parse(text, "run.yaml");
    if (!key.empty()) root[key].string();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << text.substr(0, 80);
  return "";
}

void expectMentions(const std::string& message, const std::vector<std::string>& parts) {
  for (const auto& part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "'" << message << "' lacks '" << part << "'";
}

TEST(ConfigHostile, RepeatedKeyIsAnErrorNamingBothLines) {
  expectMentions(errorOf("ik:\n  output:\n    dir: a\n    name: x\n    dir: b\n"),
                 {"run.yaml:5:", "key 'dir' appears twice", "first on line 3"});
}

TEST(ConfigHostile, RepeatedKeyInAFlowMapIsAnError) {
  expectMentions(errorOf("filter: {markers_hz: 6, markers_hz: 12}\n"), {"run.yaml:1:", "'markers_hz'"});
}

TEST(ConfigHostile, ControlBytesInAStringAreAnErrorAndPrintEscaped) {
  expectMentions(errorOf("name: \"walk\\0one\"\n", "name"),
                 {"run.yaml:1: name", "without control bytes", "walk\\x00one"});
}

TEST(ConfigHostile, AliasBombIsRefused) {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i)
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + std::string("*a") + std::to_string(i - 1) +
            ", *a" + std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + ", *a" + std::to_string(i - 1) + "]\n";
  expectMentions(errorOf(text), {"run.yaml", "more than 100000 values"});
}

TEST(ConfigHostile, DeepNestingIsAnErrorNotACrash) {
  const std::string text = "a: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  expectMentions(errorOf(text), {"run.yaml"});
}

TEST(ConfigHostile, OversizedTextIsRefused) {
  const std::string text = "# " + std::string(2u << 20, 'x') + "\na: 1\n";
  expectMentions(errorOf(text), {"run.yaml", "more than the limit of 1048576"});
}

TEST(ConfigHostile, OrdinaryConfigStillParses) {
  const ConfigNode root = ConfigNode::parse("ik:\n  output: {dir: out, name: walk\\tone}\n", "ok.yaml");
  EXPECT_EQ(root["ik"]["output"]["dir"].string(), "out");
}

}  // namespace
