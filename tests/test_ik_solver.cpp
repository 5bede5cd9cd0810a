// Inverse kinematics on synthetic frames made from known poses of the shipped full-body models:
// the solver must recover the pose (exactly without noise), respect couplings and limits, and
// the rigid-body fit must recover known transforms.
#include <gtest/gtest.h>

#include <random>

#include "rea/dynamics/algorithms.hpp"
#include "rea/dynamics/coupling.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/io/storage.hpp"
#include "rea/ik/ik.hpp"
#include "rea/ik/ik_run.hpp"

namespace {

using rea::Vec3;
using rea::VecX;
const std::string kModels = std::string(REA_SOURCE_DIR) + "/models/";

struct Subject {
  rea::model::Model model;
  rea::model::MarkerSet markers;
  std::vector<std::string> names;
};

Subject load(const std::string& variant) {
  Subject s;
  s.model = rea::model::loadUrdfFile(kModels + "rea_" + variant + ".urdf");
  s.markers = rea::model::loadMarkerSet(kModels + "rea_" + variant + "_markers.yaml");
  for (const auto& m : s.markers.markers)
    if (!m.static_only) s.names.push_back(m.name);
  return s;
}

/// A gait-like pose: pelvis somewhere in the lab, joints within ±0.5 rad, couplings honoured.
VecX<double> randomPose(const rea::model::Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const rea::dynamics::CoordinateReduction red(model);
  VecX<double> r(red.nReduced());
  for (int i = 0; i < r.size(); ++i) r[i] = u(rng);
  r[0] = 2.0 + u(rng);
  r[1] = 0.95;
  r[4] = 1.0;  // heading: pelvis_rotation
  VecX<double> q;
  red.expandPositions(r, q);
  return q;
}

/// Marker positions (3 x names) at q, straight from the marker set and forward kinematics.
Eigen::Matrix3Xd markersAt(const Subject& s, const VecX<double>& q) {
  rea::dynamics::Data<double> d(s.model);
  rea::dynamics::forwardKinematics(s.model, s.model.parameters, d, q);
  Eigen::Matrix3Xd out(3, s.names.size());
  for (size_t k = 0; k < s.names.size(); ++k) {
    const auto& def = s.markers.markers[s.markers.find(s.names[k])];
    const auto& link = s.model.link(def.body);
    out.col(k) = rea::dynamics::pointPosition(d, link.body,
                                              Vec3<double>(link.pose_in_body.R * def.offset + link.pose_in_body.p));
  }
  return out;
}

TEST(FrameIk, RecoversAKnownPoseFromScratch) {
  for (const std::string variant : {"1bjm", "2bjm_d"}) {
    const Subject s = load(variant);
    rea::prep::IkOptions opt;
    opt.joint_limits = false;
    const rea::prep::FrameIk ik(s.model, s.markers, s.names, {}, opt);
    const VecX<double> truth = randomPose(s.model, 7);
    const Eigen::Matrix3Xd frame = markersAt(s, truth);
    VecX<double> q;
    const auto r = ik.solveFromScratch(frame, q);
    double max_err = 0;
    for (double e : r.errors) max_err = std::max(max_err, e);
    EXPECT_LT(max_err, 1e-6) << variant;
    EXPECT_LT((q - truth).cwiseAbs().maxCoeff(), 1e-4) << variant;
    // Couplings hold in the solution.
    for (const auto& c : s.model.couplings)
      EXPECT_NEAR(q[c.dependent], c.multiplier * q[c.independent] + c.offset, 1e-12);
  }
}

TEST(FrameIk, WarmStartTracksAMotionAndSkipsMissingMarkers) {
  const Subject s = load("1bjm");
  rea::prep::IkOptions opt;
  opt.joint_limits = false;  // the random poses need not respect them
  const rea::prep::FrameIk ik(s.model, s.markers, s.names, {}, opt);
  const VecX<double> a = randomPose(s.model, 8), b = randomPose(s.model, 9);
  VecX<double> q;
  ik.solveFromScratch(markersAt(s, a), q);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (int step = 1; step <= 5; ++step) {
    const VecX<double> truth = a + (b - a) * step / 5.0;
    Eigen::Matrix3Xd frame = markersAt(s, truth);
    for (int k = 0; k < frame.cols(); ++k)
      for (int c = 0; c < 3; ++c) frame(c, k) += noise(rng);
    frame.col(step).setConstant(std::numeric_limits<double>::quiet_NaN());
    const auto r = ik.solve(frame, q);
    EXPECT_TRUE(std::isnan(r.errors[step]));
    double sum = 0;
    int n = 0;
    for (double e : r.errors)
      if (!std::isnan(e)) sum += e * e, ++n;
    EXPECT_LT(std::sqrt(sum / n), 0.005);  // ~ the 2 mm per-axis noise
  }
}

TEST(FrameIk, JointLimitsAreRespected) {
  const Subject s = load("1bjm");
  VecX<double> truth = randomPose(s.model, 10);
  const int knee = s.model.jointIndex("knee_angle_r");
  truth[knee] = s.model.joints[knee].upper + 0.3;  // beyond the limit
  const rea::prep::FrameIk ik(s.model, s.markers, s.names, {});
  VecX<double> q;
  ik.solveFromScratch(markersAt(s, truth), q);
  EXPECT_LE(q[knee], s.model.joints[knee].upper + 1e-9);
}

TEST(FrameIk, WeightsFollowMarkerThenGroupThenDefault) {
  rea::prep::MarkerWeights w;
  w.default_weight = 1;
  w.groups["foot"] = 10;
  w.markers["R.Heel"] = 100;
  rea::model::MarkerDef heel{"R.Heel", "calcn_r", {}, "foot", false};
  rea::model::MarkerDef toe{"R.Toe.Tip", "calcn_r", {}, "foot", false};
  rea::model::MarkerDef asis{"R.ASIS", "pelvis", {}, "pelvis", false};
  EXPECT_EQ(w.of(heel), 100);
  EXPECT_EQ(w.of(toe), 10);
  EXPECT_EQ(w.of(asis), 1);
}

TEST(RigidFit, RecoversAKnownTransformAndRejectsCollinearPoints) {
  const rea::Mat3<double> R = Eigen::AngleAxisd(0.7, Vec3<double>(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Vec3<double> p(1.0, 0.2, -0.4);
  std::vector<Vec3<double>> local = {{0, 0, 0}, {0.1, 0, 0}, {0.05, 0.08, 0}, {0.02, 0.03, 0.06}};
  std::vector<Vec3<double>> measured;
  for (const auto& l : local) measured.push_back(R * l + p);
  const rea::prep::RigidFit fit = rea::prep::fitRigidBody(local, measured);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.R - R).norm(), 1e-12);
  EXPECT_LT((fit.p - p).norm(), 1e-12);
  EXPECT_NEAR(fit.R.determinant(), 1.0, 1e-12);
  const std::vector<Vec3<double>> line = {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}};
  EXPECT_FALSE(rea::prep::fitRigidBody(line, line).ok);
}

}  // namespace

namespace {

TEST(IkSequence, StatisticsOutputsAndFreeBodyBestCase) {
  const Subject s = load("1bjm");
  rea::prep::IkOptions opt;
  opt.joint_limits = false;
  const rea::prep::FrameIk ik(s.model, s.markers, s.names, {}, opt);
  rea::io::MarkerTable table;
  table.names = s.names;
  table.rate = 60.0;
  const VecX<double> a = randomPose(s.model, 11), b = randomPose(s.model, 12);
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (int f = 0; f < 6; ++f) {
    Eigen::Matrix3Xd frame = markersAt(s, a + (b - a) * f / 5.0);
    for (int k = 0; k < frame.cols(); ++k) frame.col(k) += Vec3<double>(noise(rng), noise(rng), noise(rng));
    table.frames.push_back(frame);
  }
  table.times = Eigen::VectorXd::LinSpaced(6, 0.0, 5.0 / 60.0);
  const rea::prep::IkSequence seq = rea::prep::solveSequence(ik, table);
  ASSERT_EQ(seq.q.rows(), 6);
  // Group statistics: "all" covers every sample; "leg" is the union of its four groups.
  const auto all = rea::prep::groupStats(seq, "all");
  EXPECT_EQ(all.samples, 6 * int(seq.markers.size()));
  int leg = 0;
  for (const std::string g : {"pelvis", "thigh", "shank", "foot"}) leg += rea::prep::groupStats(seq, g).samples;
  EXPECT_EQ(rea::prep::groupStats(seq, "leg").samples, leg);
  EXPECT_GE(all.max, all.worst_frame_rms);
  EXPECT_GE(all.worst_frame_rms, all.rms);
  // The free-body fit of a foot cluster can only do better than the whole-model fit.
  const std::vector<std::string> hindfoot = {"R.Heel", "R.Midfoot.Sup", "R.Midfoot.Lat"};
  const auto best = rea::prep::statsOf(rea::prep::freeBodyErrors(ik, table, hindfoot));
  EXPECT_LE(best.rms, rea::prep::markerStats(seq, hindfoot).rms + 1e-12);
  EXPECT_GT(best.rms, 0.0);
  // The .mot round trip: degrees for rotational coordinates.
  const std::string mot = std::string(REA_BINARY_DIR) + "/test_ik_sequence.mot";
  rea::prep::writeIkMot(seq, mot);
  const rea::io::Storage back = rea::io::readStorage(mot);
  EXPECT_TRUE(back.inDegrees);
  const int knee = s.model.jointIndex("knee_angle_r");
  EXPECT_NEAR(back.column("knee_angle_r")[3], seq.q(3, knee) * 180.0 / M_PI, 1e-8);
  EXPECT_NEAR(back.column("pelvis_tx")[3], seq.q(3, 0), 1e-10);
}

}  // namespace
