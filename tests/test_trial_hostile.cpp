// Values no lab produces, written into generated trial files: a marker 1e9 mm away, a force of
// 1e300 N, a centre of pressure 1e6 m off, infinities. Markers are masked with a warning that
// names file, marker and frame; loads are refused naming file, sample and load; the ranges are
// overridable in the trial config.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "rea/io/plausibility.hpp"
#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"
#include "rea/trial/trial.hpp"
#include "support/hostile.hpp"

namespace {

using rea::config::ConfigNode;

/// A 2 s, 100 Hz trial: markers A and B (B at `b_x` metres in frame 50), two feet with
/// `force_y` newtons at sample 120 and a centre of pressure of `cop_x` metres there.
struct Files {
  std::string trc, mot, xml;
};

Files writeTrial(const rea::test::ScratchDir& dir, double b_x, double force_y, double cop_x) {
  rea::io::MarkerTable m;
  m.rate = 100;
  m.names = {"A", "B"};
  m.sourceUnits = "mm";
  const int n = 201;
  m.times = Eigen::VectorXd::LinSpaced(n, 0, 2);
  for (int f = 0; f < n; ++f) {
    Eigen::Matrix3Xd p(3, 2);
    p << 1, 2, 0.9, 1.0, 0.001 * f, -0.1;
    if (f == 50) p(0, 1) = b_x;
    m.frames.push_back(p);
  }
  Files out{dir.file("walk.trc"), dir.file("walk_grf.mot"), dir.file("walk_grf.xml")};
  rea::io::writeTrc(out.trc, m);
  rea::io::Storage st;
  st.name = "grf";
  st.time = m.times;
  for (const char* prefix : {"ground_force_v", "ground_force_p", "1_ground_force_v", "1_ground_force_p"})
    for (const char* axis : {"x", "y", "z"}) st.labels.push_back(std::string(prefix) + axis);
  st.data = Eigen::MatrixXd::Zero(n, 12);
  st.data.col(1).setConstant(350);
  st.data.col(7).setConstant(350);
  st.data(120, 1) = force_y;
  st.data(120, 3) = cop_x;
  rea::io::writeStorage(out.mot, st);
  std::string xml = "<?xml version=\"1.0\"?>\n<OpenSimDocument><ExternalLoads name=\"x\"><objects>\n";
  for (const auto& [name, body, prefix] : {std::tuple{"right", "calcn_r", ""}, std::tuple{"left", "calcn_l", "1_"}})
    xml += std::string("<ExternalForce name=\"") + name + "\"><applied_to_body>" + body +
           "</applied_to_body><force_identifier>" + prefix +
           "ground_force_v</force_identifier>"
           "<point_identifier>" +
           prefix + "ground_force_p</point_identifier></ExternalForce>\n";
  rea::test::writeFile(out.xml, xml + "</objects></ExternalLoads></OpenSimDocument>\n");
  return out;
}

ConfigNode trialConfig(const Files& f, const std::string& extra = "") {
  return ConfigNode::parse(
      "markers: " + f.trc + "\nforces: {mot: " + f.mot + ", external_loads: " + f.xml + "}\n" + extra, "run.yaml");
}

std::string errorOf(const ConfigNode& node) {
  try {
    rea::prep::loadTrial(node);
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "trial loaded without error";
  return "";
}

bool anyContains(const rea::io::Warnings& w, const std::vector<std::string>& parts) {
  for (const auto& s : w) {
    bool all = true;
    for (const auto& p : parts) all = all && s.find(p) != std::string::npos;
    if (all) return true;
  }
  return false;
}

TEST(TrialHostile, PlausibleTrialLoadsWithoutMasking) {
  rea::test::ScratchDir dir("trial_ok");
  const Files f = writeTrial(dir, 2.0, 350, 0.1);
  rea::io::Warnings w;
  const rea::prep::Trial t = rea::prep::loadTrial(trialConfig(f), &w);
  EXPECT_FALSE(anyContains(w, {"masked"}));
  EXPECT_TRUE(t.markers.frames[50].allFinite());
}

TEST(TrialHostile, MarkerAMillionMetresAwayIsMaskedWithAWarning) {
  rea::test::ScratchDir dir("trial_marker");
  const Files f = writeTrial(dir, 1e6, 350, 0.1);  // 1e9 mm in the file
  rea::io::Warnings w;
  const rea::prep::Trial t = rea::prep::loadTrial(trialConfig(f), &w);
  EXPECT_TRUE(anyContains(w, {f.trc, "marker B", "frame 51", "masked as missing", "trial.plausibility.marker_m"}));
  EXPECT_LT((t.markers.frames[49].col(1) - t.markers.frames[51].col(1)).norm(), 0.01);
  for (const auto& frame : t.markers.frames)
    EXPECT_LT(frame.array().isFinite().select(frame.array().abs(), 0).maxCoeff(), 10.0);
}

TEST(TrialHostile, MarkerRangeIsOverridableInTheConfig) {
  rea::test::ScratchDir dir("trial_marker_override");
  const Files f = writeTrial(dir, 30.0, 350, 0.1);  // a 30 m coordinate: beyond the default
  rea::io::Warnings w;
  rea::prep::loadTrial(trialConfig(f, "plausibility: {marker_m: 50}\n"), &w);
  EXPECT_FALSE(anyContains(w, {"masked"}));
  rea::io::Warnings w2;
  rea::prep::loadTrial(trialConfig(f), &w2);
  EXPECT_TRUE(anyContains(w2, {"marker B", "masked"}));
}

TEST(TrialHostile, ForceOf1e300IsRefusedNamingFileSampleAndLoad) {
  rea::test::ScratchDir dir("trial_force");
  const Files f = writeTrial(dir, 2.0, 1e300, 0.1);
  const std::string e = errorOf(trialConfig(f));
  for (const char* part : {"walk_grf.mot", "sample 121", "t = 1.2 s", "load right (calcn_r) force y = 1e+300 N",
                           "trial.plausibility.force_n"})
    EXPECT_NE(e.find(part), std::string::npos) << e << " lacks " << part;
}

TEST(TrialHostile, CopAMillionMetresOffIsRefused) {
  rea::test::ScratchDir dir("trial_cop");
  const Files f = writeTrial(dir, 2.0, 350, 1e6);
  const std::string e = errorOf(trialConfig(f));
  EXPECT_NE(e.find("centre of pressure x = 1e+06 m"), std::string::npos) << e;
  EXPECT_NE(e.find("trial.plausibility.cop_m"), std::string::npos) << e;
}

TEST(TrialHostile, BadPlausibilityOverrideIsAConfigError) {
  rea::test::ScratchDir dir("trial_bad_override");
  const Files f = writeTrial(dir, 2.0, 350, 0.1);
  EXPECT_NE(errorOf(trialConfig(f, "plausibility: {force_n: -1}\n")).find("plausibility.force_n"), std::string::npos);
  EXPECT_NE(errorOf(trialConfig(f, "plausibility: {forces_n: 1}\n")).find("did you mean 'force_n'"), std::string::npos);
}

TEST(Plausibility, InfiniteValuesAreBeyondAnyRange) {
  rea::io::MarkerTable m;
  m.names = {"A"};
  m.times = Eigen::VectorXd::LinSpaced(2, 0, 0.01);
  m.frames = {Eigen::Matrix3Xd::Zero(3, 1), Eigen::Matrix3Xd::Constant(3, 1, INFINITY)};
  rea::io::Warnings w;
  EXPECT_EQ(rea::io::maskImplausibleMarkers(m, {}, "x.c3d", &w), 1);
  EXPECT_TRUE(std::isnan(m.frames[1](0, 0)));
  rea::io::GroundReactions g;
  g.times = m.times;
  g.forces.push_back(
      {"plate 1", "calcn_r", Eigen::Matrix3Xd::Zero(3, 2), Eigen::Matrix3Xd::Zero(3, 2), Eigen::Matrix3Xd::Zero(3, 2)});
  g.forces[0].point(2, 1) = -INFINITY;
  EXPECT_THROW(rea::io::checkPlausibleLoads(g, {}, "x.c3d"), rea::io::InputError);
  g.forces[0].point(2, 1) = NAN;  // an undefined COP (no contact) is not implausible
  EXPECT_NO_THROW(rea::io::checkPlausibleLoads(g, {}, "x.c3d"));
  g.forces[0].force(0, 0) = NAN;  // a NaN force is
  EXPECT_THROW(rea::io::checkPlausibleLoads(g, {}, "x.c3d"), rea::io::InputError);
}

}  // namespace
