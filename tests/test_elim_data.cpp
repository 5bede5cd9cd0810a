// The REA on the shared walking and running cycles, from rea's own static calibration and IK
// (the shipped configs): residuals eliminated at every stage and frame, and the enhanced REA
// (Mods 1-4, few iterations to keep the suite short; scripts/bench-rea.sh runs it to the end)
// tracking the markers and the feet better than the original REA.
#include <gtest/gtest.h>

#include <filesystem>

#include "rea/ik/ik_config.hpp"
#include "rea/scale/scale.hpp"
#include "rea/elim/run.hpp"
#include "support/shared_data.hpp"

namespace {

namespace fs = std::filesystem;
namespace R = rea::elim;

struct Case {
  const char* name;
  const char* scale_config;
  const char* ik_config;
  const char* rea_config;
  const char* static_trial;
};

/// Scale and IK into the build tree, as rea_scale and rea_ik would; returns the directory.
std::string prepare(const Case& c, const std::string& static_trial) {
  rea::prep::ScaleConfig sc = rea::prep::loadScaleConfig(std::string(REA_SOURCE_DIR) + "/config/" + c.scale_config);
  sc.static_trial = static_trial;
  const rea::prep::ScaleResult scaled = rea::prep::calibrate(sc);
  const std::string dir = std::string(REA_BINARY_DIR) + "/rea_data_" + c.name;
  fs::create_directories(dir);
  std::FILE* f = std::fopen((dir + "/model.urdf").c_str(), "w");
  std::fputs(scaled.urdf.c_str(), f);
  std::fclose(f);
  rea::model::saveMarkerSet(scaled.markers, dir + "/markers.yaml");
  const rea::config::ConfigNode root =
      rea::config::ConfigNode::load(std::string(REA_SOURCE_DIR) + "/config/" + c.ik_config);
  rea::prep::IkRunConfig ik = rea::prep::parseIkConfig(root["ik"]);
  ik.model_path = dir + "/model.urdf";
  ik.marker_set_path = dir + "/markers.yaml";
  const rea::prep::IkRunResult r = rea::prep::runIk(ik, rea::prep::loadTrial(root["trial"]));
  rea::prep::writeIkMot(r.sequence, dir + "/ik.mot");
  rea::model::saveMarkerSet(r.marker_set, dir + "/markers_refined.yaml");
  return dir;
}

R::RunResult runMods(const Case& c, const std::string& dir, const char* mods, int iterations) {
  const rea::config::ConfigNode root =
      rea::config::ConfigNode::load(std::string(REA_SOURCE_DIR) + "/config/" + c.rea_config);
  R::RunConfig cfg = R::parseRunConfig(root["rea"]);
  cfg.model_path = dir + "/model.urdf";
  cfg.marker_set_path = dir + "/markers_refined.yaml";
  cfg.initial_motion = dir + "/ik.mot";
  cfg.mods = R::ModSwitches::parse(mods);
  cfg.solver.max_iterations = iterations;
  cfg.solver.progress = false;
  return R::runRea(cfg, rea::prep::parseTrialSpec(root["trial"]));
}

double rms(const R::RunResult& r, const char* group) { return 1000 * rea::prep::groupStats(r.rea, group).rms; }

void runCase(const Case& c) {
  REA_REQUIRE_SHARED(static_trial, c.static_trial);
  const std::string dir = prepare(c, static_trial);
  const R::RunResult original = runMods(c, dir, "none", 30);
  const R::RunResult enhanced = runMods(c, dir, "1234", 15);
  std::cout << c.name << ": all-marker RMS original " << rms(original, "all") << " mm, enhanced "
            << rms(enhanced, "all") << " mm, IK " << 1000 * rea::prep::groupStats(enhanced.ik, "all").rms
            << " mm; foot " << rms(original, "foot") << " -> " << rms(enhanced, "foot") << " mm\n";
  for (const R::RunResult* r : {&original, &enhanced}) {
    EXPECT_LT(r->rollout.max_residual_force, 1e-9) << c.name;
    EXPECT_LT(r->rollout.max_residual_moment, 1e-9) << c.name;
  }
  EXPECT_LT(rms(enhanced, "all"), rms(original, "all")) << c.name;
  EXPECT_LT(rms(enhanced, "foot"), rms(original, "foot")) << c.name;
  EXPECT_EQ(enhanced.variables.size(), 793u);
}

TEST(ReaData, WalkingCycle) {
  runCase({"walking", "scale_walking_subject01.yaml", "ik_walking_subject01.yaml", "rea_walking_subject01.yaml",
           "data/walking-subject01/subject01_static.trc"});
}

// The walking cycle with its loads registered to the markers (rea.load_registration, the
// registered config, one registration per foot fitted to the IK motion's residual moments): the
// registration zeroes the IK motion's mean residual moment, and the enhanced REA run to the
// config's iterations (and its Mod 1 weights) reaches 12 mm all-marker RMS, tracks every marker
// group better than the original REA on the same loads, with each hindfoot within 1 mm of its
// free-body best case (the targets).
TEST(ReaData, WalkingCycleWithRegisteredLoads) {
  const Case c{"walking", "scale_walking_subject01.yaml", "ik_walking_subject01.yaml",
               "rea_walking_subject01_registered.yaml", "data/walking-subject01/subject01_static.trc"};
  REA_REQUIRE_SHARED(static_trial, c.static_trial);
  const std::string dir = prepare(c, static_trial);
  const R::RunResult original = runMods(c, dir, "none", 40);
  const R::RunResult enhanced = runMods(c, dir, "1234", 40);
  ASSERT_TRUE(enhanced.registration.has_value());
  const Eigen::RowVector3d mean = enhanced.initial_residuals.data.rightCols(3).colwise().mean();
  for (const R::TrackRegistration& g : enhanced.registration->tracks)
    std::cout << "registered walking, " << g.load << ": COP offset " << 1000 * g.cop_offset.transpose() << " mm, yaw "
              << g.yaw_moment_at_weight << " N m\n";
  std::cout << "registered walking: mean moment " << enhanced.unregistered_mean_moment.transpose() << " -> " << mean
            << " N m; all-marker RMS " << rms(original, "all") << " -> " << rms(enhanced, "all") << " mm\n";
  EXPECT_LE(rms(enhanced, "all"), 12.0);  // the walking target
  EXPECT_GT(enhanced.unregistered_mean_moment.norm(), 5.0);
  EXPECT_LT(mean.norm(), 1e-6);
  for (const R::RunResult* r : {&original, &enhanced}) {
    EXPECT_LT(r->rollout.max_residual_force, 1e-9);
    EXPECT_LT(r->rollout.max_residual_moment, 1e-9);
  }
  for (const char* g : {"pelvis", "thigh", "shank", "foot", "arm", "trunk", "all"}) {
    ASSERT_GT(rms(original, g), 0.0) << g;
    EXPECT_LT(rms(enhanced, g), rms(original, g)) << g;
  }
  ASSERT_EQ(enhanced.best_case.size(), 2u);
  for (const rea::prep::BestCaseRow& row : enhanced.best_case) {
    std::cout << row.name << ": best " << 1000 * row.best.rms << " mm, REA " << 1000 * row.ik.rms << " mm\n";
    EXPECT_LT(row.ik.rms - row.best.rms, 1e-3) << row.name;
  }
}

TEST(ReaData, RunningCycle) {
  runCase({"running", "scale_running_subject02.yaml", "ik_running_subject02.yaml", "rea_running_subject02.yaml",
           "data/running-subject02/subject02_static.trc"});
}

}  // namespace
