// The new-lab default (config/new_lab.yaml) is one config: each shared trial's copy in
// config/new_lab/ differs from it only in the files, the lab's axes and the window, so every
// figure of docs/results/new-lab.md comes from the same settings.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

namespace {

namespace fs = std::filesystem;

/// The config without the keys a lab fills in (files, axes, window), as YAML text.
std::string settingsOf(const fs::path& file) {
  YAML::Node n = YAML::LoadFile(file.string());
  for (const char* k : {"model", "marker_set", "output"}) n["rea"].remove(k);
  for (const char* k : {"markers", "forces", "lab_frame", "window"}) n["trial"].remove(k);
  YAML::Emitter out;
  out << n;
  return out.c_str();
}

TEST(NewLabConfig, EveryTrialsCopyDiffersOnlyInFilesAxesAndWindow) {
  const fs::path dir = fs::path(REA_SOURCE_DIR) / "config";
  const std::string base = settingsOf(dir / "new_lab.yaml");
  ASSERT_NE(base.find("mods"), std::string::npos) << base;
  int copies = 0;
  for (const auto& e : fs::directory_iterator(dir / "new_lab")) {
    if (e.path().extension() != ".yaml") continue;
    ++copies;
    EXPECT_EQ(settingsOf(e.path()), base) << e.path();
    // The keys a lab fills in are there, and no others were added beside them.
    const YAML::Node n = YAML::LoadFile(e.path().string());
    for (const char* k : {"model", "marker_set", "output"}) EXPECT_TRUE(n["rea"][k]) << e.path() << " rea." << k;
    for (const char* k : {"markers", "forces", "window"}) EXPECT_TRUE(n["trial"][k]) << e.path() << " trial." << k;
  }
  EXPECT_GE(copies, 7);  // five trials: two walking and two running cycles, three more labs
}

}  // namespace
