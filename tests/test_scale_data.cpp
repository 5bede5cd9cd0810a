// Static calibration on the two shared static trials (via the project's configs), and config
// errors that must name the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "rea/config/config.hpp"
#include "rea/scale/scale.hpp"
#include "support/shared_data.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;

using rea::test::sharedDir;

// The project's config with the static trial taken from REA_SHARED_DIR.
prep::ScaleConfig projectConfig(const std::string& config_name, const std::string& trial) {
  prep::ScaleConfig c = prep::loadScaleConfig(std::string(REA_SOURCE_DIR) + "/config/" + config_name);
  c.static_trial = sharedDir() + "/" + trial;
  return c;
}

struct OpenSimSubject {
  const char* config;
  const char* trial;
  double mass, thigh, shank;  // anthropometry.md §3: femur-to-tibia (norm) and tibia-to-talus
};

void checkSubject(const OpenSimSubject& s) {
  const prep::ScaleConfig c = projectConfig(s.config, s.trial);
  const prep::ScaleResult r = prep::calibrate(c);
  double mass = 0.0;
  for (const auto& l : r.description.links) mass += l.mass;
  EXPECT_NEAR(mass, s.mass, 1e-9);
  for (const std::string sx : {"_r", "_l"}) {
    EXPECT_NEAR(r.lengths.at("thigh" + sx) / s.thigh, 1.0, 0.10) << "thigh" << sx;
    EXPECT_NEAR(r.lengths.at("shank" + sx) / s.shank, 1.0, 0.10) << "shank" << sx;
    // Widths: the config's reference values (OpenSim marker distances of the same subject).
    for (const std::string w : {"knee_width", "ankle_width"})
      EXPECT_NEAR(r.lengths.at(w + sx) / c.reference.at(w + sx), 1.0, 0.10) << w << sx;
  }
  double sum = 0.0;
  int n = 0;
  for (const prep::MarkerResidual& m : r.residuals) {
    if (m.virtual_marker) continue;
    sum += m.after * m.after;
    ++n;
  }
  EXPECT_GT(n, 30);
  EXPECT_LT(std::sqrt(sum / n), 0.005) << "static RMS after calibration";
  EXPECT_TRUE(r.kept.empty());
  const std::string report = prep::formatReport(c, r);
  EXPECT_NE(report.find("Harrington"), std::string::npos);
  EXPECT_NE(report.find("reference: OpenSim"), std::string::npos);
}

TEST(ScaleSharedData, WalkingSubject01) {
  REA_REQUIRE_SHARED(shared_file_, "data/walking-subject01/subject01_static.trc");
  checkSubject({"scale_walking_subject01.yaml", "data/walking-subject01/subject01_static.trc", 72.6,
                std::hypot(0.0052, 0.4541), 0.4251});
}

TEST(ScaleSharedData, RunningSubject02) {
  REA_REQUIRE_SHARED(shared_file_, "data/running-subject02/subject02_static.trc");
  checkSubject({"scale_running_subject02.yaml", "data/running-subject02/subject02_static.trc", 65.9,
                std::hypot(0.0048, 0.4186), 0.4771});
}

// ------------------------------------------------------------------------------ bad configs

const char* kGood = R"(scale:
  static_trial: static.trc
  marker_set: markers.yaml
  subject: {mass_kg: 70, height_m: 1.8, sex: male}
  landmarks:
    pelvis: {right_asis: R.ASIS, left_asis: L.ASIS, sacrum: V.Sacral}
    knee_r: {lateral: R.Knee.Lat, medial: R.Knee.Med}
    knee_l: {lateral: L.Knee.Lat, medial: L.Knee.Med}
    ankle_r: {lateral: R.Ankle.Lat, medial: R.Ankle.Med}
    ankle_l: {lateral: L.Ankle.Lat, medial: L.Ankle.Med}
    foot_r: {heel: R.Heel, toe: R.Toe.Tip}
    foot_l: {heel: L.Heel, toe: L.Toe.Tip}
  output: {urdf: a.urdf, markers: a.yaml, report: a.txt}
)";

std::string errorOf(const std::string& text) {
  try {
    prep::parseScaleConfig(config::ConfigNode::parse(text, "bad.yaml", "/tmp"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ScaleConfigErrors, GoodConfigParses) {
  EXPECT_EQ(errorOf(kGood), "");
  const prep::ScaleConfig c = prep::parseScaleConfig(config::ConfigNode::parse(kGood, "good.yaml", "/data"));
  EXPECT_EQ(c.static_trial, "/data/static.trc");
  EXPECT_EQ(c.landmarks.right.knee.medial.marker, "R.Knee.Med");
  EXPECT_EQ(c.landmarks.hip_regression, prep::HipRegression::Harrington2007);
}

// The scale: section from its schema: the effective section printed (defaults filled, paths
// absolute) parses again from another folder to the same configuration and prints the same; the
// batch's path keys include the section's files.
TEST(ScaleConfigSchema, PrintedSectionRoundTrips) {
  const std::string text =
      replaced(kGood, "  output:", "  fit: {groups: {pelvis: 4}}\n  frames: {start: 0.5}\n  output:");
  const prep::ScaleConfig c = prep::parseScaleConfig(config::ConfigNode::parse(text, "good.yaml", "/data"));
  const std::string printed = prep::printScaleConfig(c);
  EXPECT_NE(printed.find("static_trial: '/data/static.trc'"), std::string::npos) << printed;
  EXPECT_NE(printed.find("joint_centre_weight: 100"), std::string::npos) << printed;
  const prep::ScaleConfig again = prep::parseScaleConfig(config::ConfigNode::parse(printed, "printed.yaml", "/else"));
  EXPECT_EQ(prep::printScaleConfig(again), printed);
  EXPECT_EQ(again.static_trial, c.static_trial);
  EXPECT_EQ(again.group_weights.at("pelvis"), 4.0);
  EXPECT_EQ(again.start_s, 0.5);
  EXPECT_EQ(again.landmarks.right.knee.medial.marker, "R.Knee.Med");
  for (const char* key : {"static_trial", "placement_trial", "marker_set", "urdf", "report"})
    EXPECT_EQ(prep::scaleConfigSchema().pathKeys().count(key), 1u) << key;
  // A misspelt key gets the nearest one.
  EXPECT_NE(errorOf(replaced(kGood, "  marker_set:", "  marker_sett: m.yaml\n  marker_set:")).find("did you mean"),
            std::string::npos);
}

TEST(ScaleConfigErrors, MissingField) {
  const std::string e = errorOf(replaced(kGood, "    foot_l: {heel: L.Heel, toe: L.Toe.Tip}\n", ""));
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("foot_l"), std::string::npos) << e;
  const std::string h = errorOf(replaced(kGood, "mass_kg: 70, ", ""));
  EXPECT_NE(h.find("bad.yaml:4"), std::string::npos) << h;
  EXPECT_NE(h.find("mass_kg"), std::string::npos) << h;
}

TEST(ScaleConfigErrors, UnknownKey) {
  const std::string e = errorOf(replaced(kGood, "sacrum: V.Sacral", "sacrum: V.Sacral, sacrun: X"));
  EXPECT_NE(e.find("bad.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'sacrun'"), std::string::npos) << e;
  const std::string top = errorOf(replaced(kGood, "  output:", "  outptu: 1\n  output:"));
  EXPECT_NE(top.find("outptu"), std::string::npos) << top;
}

TEST(ScaleConfigErrors, BadValues) {
  EXPECT_NE(errorOf(replaced(kGood, "height_m: 1.8", "height_m: tall")).find("subject.height_m"), std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "medial: R.Knee.Med", "width_m: 0")).find("knee_r.width_m"), std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "    knee_r:", "    hip_regression: davis\n    knee_r:")).find("davis"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "mass_kg: 70", "mass_kg: force_plates")).find("forces"), std::string::npos);
}

TEST(ScaleConfigErrors, LandmarkMarkerAbsentFromTrial) {
  REA_REQUIRE_SHARED(shared_file_, "data/walking-subject01/subject01_static.trc");
  const std::string dir = (fs::temp_directory_path() / "rea_scale_bad").string();
  fs::create_directories(dir);
  std::string text = replaced(kGood, "static.trc", sharedDir() + "/data/walking-subject01/subject01_static.trc");
  text = replaced(text, "markers.yaml", std::string(REA_SOURCE_DIR) + "/models/rea_1bjm_markers.yaml");
  text = replaced(text, "toe: R.Toe.Tip", "toe: R.Toe.Tipp");
  const std::string path = dir + "/absent.yaml";
  std::ofstream(path) << text;
  try {
    prep::calibrate(prep::loadScaleConfig(path));
    FAIL() << "expected ConfigError";
  } catch (const config::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ":11"), std::string::npos) << msg;
    EXPECT_NE(msg.find("foot_r.toe"), std::string::npos) << msg;
    EXPECT_NE(msg.find("R.Toe.Tipp"), std::string::npos) << msg;
  }
  fs::remove_all(dir);
}

}  // namespace
