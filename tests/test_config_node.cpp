// Tests for rea::config::ConfigNode: values, locations in messages, paths, unknown keys.
#include "rea/config/config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

using rea::config::ConfigError;
using rea::config::ConfigNode;

namespace {

const char* kRun =
    "trial:\n"                                // 1
    "  markers: data/walk.trc\n"              // 2
    "  filter:\n"                             // 3
    "    markers_hz: six\n"                   // 4
    "    forces_hz: 6\n"                      // 5
    "    order: 4\n"                          // 6
    "  cop_threshold_n: -3\n"                 // 7
    "  window: {start: 0.618, end: 1.853}\n"  // 8
    "  axes: [1, 2.5, -3]\n"                  // 9
    "  names: [a, b]\n"                       // 10
    "  flag: yes\n"                           // 11
    "  empty:\n";                             // 12

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

}  // namespace

TEST(ConfigNode, ReadsTypedValues) {
  ConfigNode root = ConfigNode::parse(kRun, "run.yaml", "/base");
  ConfigNode trial = root["trial"];
  EXPECT_EQ(trial["filter"]["forces_hz"].positive(), 6.0);
  EXPECT_EQ(trial["filter"]["order"].integer(), 4);
  EXPECT_DOUBLE_EQ(trial["window"]["start"].number(), 0.618);
  EXPECT_EQ(trial["axes"].numbers(3), (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(trial["names"].strings(), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(trial["flag"].boolean());
  EXPECT_EQ(trial["markers"].path(), "/base/data/walk.trc");
  EXPECT_EQ(trial.get("cop_threshold_n", 20.0), -3.0);
  EXPECT_EQ(trial.get("missing", 20.0), 20.0);
  EXPECT_EQ(trial.get("empty", 7), 7);  // null counts as absent
  EXPECT_EQ(trial.get("missing", "dflt"), "dflt");
  EXPECT_FALSE(trial.has("empty"));
  EXPECT_TRUE(trial.has("filter"));
  EXPECT_FALSE(trial.optional("nope").present());
}

TEST(ConfigNode, MessagesNameFileLineAndKeyPath) {
  ConfigNode trial = ConfigNode::parse(kRun, "run.yaml")["trial"];
  EXPECT_EQ(messageOf([&] { trial["filter"]["markers_hz"].positive(); }),
            "run.yaml:4: trial.filter.markers_hz: expected a positive number, got 'six'");
  EXPECT_EQ(messageOf([&] { trial["cop_threshold_n"].positive(); }),
            "run.yaml:7: trial.cop_threshold_n: expected a positive number, got '-3'");
  EXPECT_EQ(messageOf([&] { trial["filter"]["gain"]; }), "run.yaml:4: trial.filter: missing required field 'gain'");
  EXPECT_EQ(messageOf([&] { trial["empty"]; }), "run.yaml:12: trial: missing required field 'empty'");
  EXPECT_EQ(messageOf([&] { trial["axes"].numbers(2); }), "run.yaml:9: trial.axes: expected 2 numbers, got 3");
  EXPECT_EQ(messageOf([&] { trial["axes"][1].integer(); }),
            "run.yaml:9: trial.axes[1]: expected an integer, got '2.5'");
  EXPECT_EQ(messageOf([&] { trial["window"].number(); }), "run.yaml:8: trial.window: expected a number, got a map");
  EXPECT_EQ(messageOf([&] { trial["names"][0].boolean(); }),
            "run.yaml:10: trial.names[0]: expected true or false, got 'a'");
  EXPECT_EQ(messageOf([&] { trial.optional("nope").number(); }),
            "run.yaml:2: trial.nope: missing value: expected a number");
  EXPECT_EQ(messageOf([&] { trial["markers"]["x"]; }),
            "run.yaml:2: trial.markers: expected a map (looking up 'x'), got 'data/walk.trc'");
}

TEST(ConfigNode, StrictNumbers) {
  ConfigNode n = ConfigNode::parse("{a: 1e3, b: 3x, c: .inf, d: 99999999999, e: ' 2 '}");
  EXPECT_EQ(n["a"].number(), 1000.0);
  EXPECT_THROW(n["b"].number(), ConfigError);
  EXPECT_THROW(n["c"].number(), ConfigError);   // not finite
  EXPECT_THROW(n["d"].integer(), ConfigError);  // out of int range
  EXPECT_THROW(n["a"].integer(), ConfigError);  // 1e3 is not written as an integer
  EXPECT_EQ(n["e"].number(), 2.0);
}

TEST(ConfigNode, RejectsUnknownKeysWithSuggestion) {
  ConfigNode f = ConfigNode::parse("filter:\n  markers_hz: 6\n  forces_hzz: 6\n", "run.yaml");
  const std::string msg = messageOf([&] { f["filter"].rejectUnknownKeys({"markers_hz", "forces_hz", "order"}); });
  EXPECT_EQ(msg,
            "run.yaml:3: filter: unknown key 'forces_hzz'; did you mean 'forces_hz'? "
            "(allowed: markers_hz, forces_hz, order)");
  EXPECT_NO_THROW(f["filter"].rejectUnknownKeys({"markers_hz", "forces_hzz"}));
  EXPECT_NO_THROW(f.optional("absent").rejectUnknownKeys({}));
}

TEST(ConfigNode, IteratesMapEntriesInOrder) {
  ConfigNode plates = ConfigNode::parse("c3d_plates: {2: calcn_l, 1: calcn_r}")["c3d_plates"];
  auto entries = plates.entries();
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].first, "2");
  EXPECT_EQ(entries[0].second.string(), "calcn_l");
  EXPECT_EQ(entries[1].second.keyPath(), "c3d_plates.1");
  EXPECT_EQ(plates.keys(), (std::vector<std::string>{"2", "1"}));
  EXPECT_EQ(plates.size(), 2u);
}

TEST(ConfigNode, SyntaxErrorsAndMissingFiles) {
  const std::string msg = messageOf([] { ConfigNode::parse("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
  EXPECT_THROW(ConfigNode::load("/nonexistent/run.yaml"), ConfigError);
}

TEST(ConfigNode, LoadResolvesPathsAgainstTheFileDirectory) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(REA_BINARY_DIR) / "test_config_node.d";
  fs::create_directories(dir);
  const fs::path file = dir / "run.yaml";
  std::ofstream(file) << "markers: ../data/walk.trc\nabs: /tmp/x.mot\n";
  ConfigNode root = ConfigNode::load(file.string());
  EXPECT_EQ(root["markers"].path(), (fs::path(REA_BINARY_DIR) / "data/walk.trc").string());
  EXPECT_EQ(root["abs"].path(), "/tmp/x.mot");
  EXPECT_EQ(root["abs"].where(), file.string() + ":2: abs");
}
