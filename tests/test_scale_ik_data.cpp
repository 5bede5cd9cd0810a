// The whole marker pipeline on both shared trials: static calibration (rea_scale's library),
// then inverse kinematics over one gait cycle with the shipped run configs. Targets: better
// than OpenSim 4.6's IK on the same cycles in every segment group it reports,
// every frame within OpenSim's best-practice limits (RMS < 20 mm, max < 40 mm), each foot within
// 2 mm of its free-body best case, model mass within 2 % of the force-plate mass.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "rea/ik/ik_config.hpp"
#include "rea/scale/scale.hpp"
#include "support/shared_data.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;

struct Case {
  const char* scale_config;
  const char* ik_config;
  const char* static_trial;  // under shared/
  const char* name;
  std::map<std::string, double> opensim_rms;  // mm per segment group, OpenSim 4.6 IK (data notes)
};

void runCase(const Case& c) {
  REA_REQUIRE_SHARED(trial, c.static_trial);
  // Static calibration into the build tree.
  prep::ScaleConfig sc = prep::loadScaleConfig(std::string(REA_SOURCE_DIR) + "/config/" + c.scale_config);
  sc.static_trial = trial;
  const prep::ScaleResult scaled = prep::calibrate(sc);
  const std::string dir = std::string(REA_BINARY_DIR) + "/ik_data_" + c.name;
  fs::create_directories(dir);
  {
    std::FILE* f = std::fopen((dir + "/model.urdf").c_str(), "w");
    ASSERT_TRUE(f);
    std::fputs(scaled.urdf.c_str(), f);
    std::fclose(f);
  }
  model::saveMarkerSet(scaled.markers, dir + "/markers.yaml");

  const config::ConfigNode root = config::ConfigNode::load(std::string(REA_SOURCE_DIR) + "/config/" + c.ik_config);
  prep::IkRunConfig cfg = prep::parseIkConfig(root["ik"]);
  cfg.model_path = dir + "/model.urdf";
  cfg.marker_set_path = dir + "/markers.yaml";
  const prep::Trial t = prep::loadTrial(root["trial"]);
  const prep::IkRunResult r = prep::runIk(cfg, t);

  const prep::ErrorStats all = prep::groupStats(r.sequence, "all");
  for (const auto& [group, opensim] : c.opensim_rms)
    EXPECT_LT(1000 * prep::groupStats(r.sequence, group).rms, opensim) << c.name << " " << group;
  EXPECT_LT(all.worst_frame_rms, 0.020) << c.name << ": worst frame RMS";
  EXPECT_LT(all.max, 0.040) << c.name << ": largest marker error";
  EXPECT_EQ(r.sequence.unconverged_frames, 0);
  int feet = 0;
  for (const prep::BestCaseRow& b : r.best_case) {
    EXPECT_GT(b.best.rms, 0.0);
    EXPECT_GE(b.ik.rms, b.best.rms - 1e-12) << "a free body cannot do worse than the model";
    if (b.name.size() < 5 || b.name.compare(b.name.size() - 5, 5, "_foot") != 0) continue;
    ++feet;  // whole-foot clusters (all foot markers): the IK target
    EXPECT_LT(b.ik.rms - b.best.rms, 0.002) << c.name << " " << b.name;
  }
  EXPECT_EQ(feet, 2);
  ASSERT_GT(r.force_plate_mass, 0.0);
  EXPECT_NEAR(r.model_mass / r.force_plate_mass, 1.0, 0.02) << c.name;
  // Refining the T-pose-affected offsets must help, never hurt.
  EXPECT_LT(all.rms, prep::groupStats(r.static_offsets, "all").rms);
}

TEST(IkSharedData, WalkingSubject01OneGaitCycle) {
  runCase({"scale_walking_subject01.yaml",
           "ik_walking_subject01.yaml",
           "data/walking-subject01/subject01_static.trc",
           "walking",
           {{"pelvis", 7.8},
            {"thigh", 18.2},
            {"shank", 9.4},
            {"foot", 8.3},
            {"trunk", 52.3},
            {"leg", 11.4},
            {"all", 21.6}}});
}

TEST(IkSharedData, RunningSubject02OneGaitCycle) {
  runCase({"scale_running_subject02.yaml",
           "ik_running_subject02.yaml",
           "data/running-subject02/subject02_static.trc",
           "running",
           {{"pelvis", 15.4},
            {"thigh", 18.3},
            {"shank", 10.4},
            {"foot", 8.7},
            {"arm", 41.8},
            {"trunk", 44.4},
            {"leg", 12.6},
            {"all", 24.6}}});
}

}  // namespace
