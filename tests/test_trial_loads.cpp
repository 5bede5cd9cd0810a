// Ground reactions: COP masking, resampling, lab-to-model rotation.
#include "rea/trial/filter.hpp"
#include "rea/trial/frames.hpp"
#include "rea/trial/loads.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>

using namespace rea::prep;
using rea::io::AppliedForce;
using rea::io::GroundReactions;

namespace {

// One foot, vertical force given per sample, COP stale (a constant far away) while unloaded.
GroundReactions foot(const std::vector<double>& fy, double rate = 100) {
  const int n = static_cast<int>(fy.size());
  GroundReactions g;
  g.times = Eigen::VectorXd::LinSpaced(n, 0, (n - 1) / rate);
  AppliedForce f;
  f.name = "right";
  f.body = "calcn_r";
  f.force = Eigen::Matrix3Xd::Zero(3, n);
  f.point = Eigen::Matrix3Xd::Constant(3, n, 9.0);
  f.torque = Eigen::Matrix3Xd::Constant(3, n, 0.5);
  for (int s = 0; s < n; ++s) {
    f.force(1, s) = fy[s];
    f.force(0, s) = 0.1 * fy[s];
    if (fy[s] > 20) f.point.col(s) = Eigen::Vector3d(0.01 * s, 0, 0.1);
  }
  g.forces.push_back(f);
  return g;
}

}  // namespace

TEST(CopMasking, UnloadedSamplesAreZeroWithHeldFiniteCop) {
  GroundReactions g = foot({0, -8.5, 10, 30, 400, 600, 25, 19, 0, 100, 0});
  const LoadedFlags loaded = loadedSamples(g, 20);
  EXPECT_EQ(loaded[0], (std::vector<bool>{0, 0, 0, 1, 1, 1, 1, 0, 0, 1, 0}));
  maskUnloaded(g, loaded);
  const AppliedForce& f = g.forces[0];
  EXPECT_TRUE(f.force.allFinite() && f.point.allFinite() && f.torque.allFinite());
  for (int s : {0, 1, 2, 7, 8, 10}) {
    EXPECT_EQ(f.force.col(s).norm(), 0.0) << s;
    EXPECT_EQ(f.torque.col(s).norm(), 0.0) << s;
  }
  EXPECT_EQ(f.point.col(0), f.point.col(3));  // before the first contact: first loaded COP
  EXPECT_EQ(f.point.col(2), f.point.col(3));
  EXPECT_EQ(f.point.col(7), f.point.col(6));  // after: last loaded COP
  EXPECT_EQ(f.point.col(8), f.point.col(6));
  EXPECT_EQ(f.point.col(10), f.point.col(9));
  EXPECT_EQ(f.force(1, 4), 400.0);
  EXPECT_EQ(f.torque(2, 4), 0.5);
}

TEST(CopMasking, NanCopAndNeverLoadedStayFinite) {
  GroundReactions g = foot({0, 50, 50, 50, 0});
  g.forces[0].point.col(1).setConstant(std::nan(""));  // a plate's own threshold
  g.forces.push_back(foot({0, 0, 0, 0, 0}).forces[0]);
  g.forces[1].point.setConstant(std::nan(""));
  g.forces[1].force(0, 2) = std::nan("");
  Warnings w;
  maskUnloaded(g, loadedSamples(g, 20), &w);
  EXPECT_EQ(g.forces[0].point.col(1), g.forces[0].point.col(2));
  EXPECT_TRUE(g.forces[1].point.allFinite() && g.forces[1].force.allFinite());
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("never loaded"), std::string::npos);
}

TEST(Resampling, ExactOnLinearSignals) {
  GroundReactions g = foot(std::vector<double>(101, 0.0));
  for (int s = 0; s < 101; ++s) {
    const double t = g.times[s];
    g.forces[0].force.col(s) = Eigen::Vector3d(3 * t - 1, 700 + 50 * t, -2 * t);
    g.forces[0].point.col(s) = Eigen::Vector3d(0.5 * t, 0, 0.1);
  }
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(337, 0.0, 1.0);  // finer, irregular
  const GroundReactions r = resampleGroundReactions(g, grid, 0);
  for (int j = 0; j < grid.size(); ++j) {
    const double t = grid[j];
    EXPECT_LT((r.forces[0].force.col(j) - Eigen::Vector3d(3 * t - 1, 700 + 50 * t, -2 * t)).norm(), 1e-9);
    EXPECT_NEAR(r.forces[0].point(0, j), 0.5 * t, 1e-12);
  }
  EXPECT_EQ(r.times, grid);
}

TEST(Resampling, GridOutsideTheDataIsAnError) {
  const GroundReactions g = foot(std::vector<double>(101, 0.0));  // 0..1 s
  Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(11, 0.5, 1.1);
  try {
    resampleGroundReactions(g, grid, 0);
    FAIL() << "no error";
  } catch (const rea::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("extends beyond the force data"), std::string::npos);
  }
  EXPECT_THROW(resampleGroundReactions(g, Eigen::VectorXd::LinSpaced(5, -0.1, 0.5), 0), rea::io::InputError);
  EXPECT_NO_THROW(resampleGroundReactions(g, Eigen::VectorXd::LinSpaced(5, 0, 1.00005), 0));
}

TEST(Resampling, CoarserGridIsLowPassedFirstUnlessAlreadyFiltered) {
  const int n = 6001;  // 10 s at 600 Hz, 50 Hz vibration on 1 Hz gait-like force
  GroundReactions g = foot(std::vector<double>(n, 0.0), 600);
  for (int s = 0; s < n; ++s)
    g.forces[0].force(1, s) = 700 + 100 * std::sin(2 * M_PI * g.times[s]) + 50 * std::sin(2 * M_PI * 50 * g.times[s]);
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(601, 0, 10);  // 60 Hz
  Warnings w;
  const GroundReactions r = resampleGroundReactions(g, grid, 0, &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("before resampling"), std::string::npos);
  for (int j = 60; j < 540; ++j)  // 50 Hz would alias to 10 Hz without the filter
    EXPECT_NEAR(r.forces[0].force(1, j), 700 + 100 * std::sin(2 * M_PI * grid[j]), 1.0) << j;
  w.clear();
  resampleGroundReactions(g, grid, 6, &w);  // caller already filtered at 6 Hz
  EXPECT_TRUE(w.empty());
}

TEST(Resampling, LoadedFlags) {
  const Eigen::VectorXd from = Eigen::VectorXd::LinSpaced(5, 0, 4);
  const Eigen::VectorXd to = Eigen::VectorXd::LinSpaced(9, 0, 4);
  const LoadedFlags r = resampleLoaded({{false, false, true, true, false}}, from, to);
  EXPECT_EQ(r[0], (std::vector<bool>{0, 0, 0, 1, 1, 1, 1, 1, 0}));
}

TEST(Frames, AxesAndOrthogonality) {
  EXPECT_EQ(labToModel("Y", "X"), Eigen::Matrix3d::Identity());
  EXPECT_EQ(axisVector("-z"), Eigen::Vector3d(0, 0, -1));
  EXPECT_THROW(axisVector("W"), std::invalid_argument);
  EXPECT_THROW(labToModel("Y", "-Y"), std::invalid_argument);
  EXPECT_THROW(labToModel("Z", "Z"), std::invalid_argument);
  // Z-up lab walking along +Y: lab up (0,0,1) -> model Y, lab +Y -> model X forward.
  const Eigen::Matrix3d R = labToModel("Z", "Y");
  EXPECT_LT((R * Eigen::Vector3d(0, 0, 1) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((R * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
}

TEST(Frames, RoundTripOnMarkersAndLoadsForEverySignedAxisPair) {
  const char* axes[] = {"X", "-X", "Y", "-Y", "Z", "-Z"};
  GroundReactions g0 = foot({0, 50, 500, 50, 0});
  rea::io::MarkerTable m0;
  m0.names = {"A", "B"};
  m0.frames = {Eigen::Matrix3Xd::Random(3, 2), Eigen::Matrix3Xd::Constant(3, 2, std::nan(""))};
  for (const char* up : axes) {
    for (const char* fwd : axes) {
      if (std::abs(axisVector(up).dot(axisVector(fwd))) > 0.5) continue;
      const Eigen::Matrix3d R = labToModel(up, fwd);
      EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-15);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
      GroundReactions g = g0;
      rea::io::MarkerTable m = m0;
      rotateGroundReactions(g, R);
      rotateMarkers(m, R);
      // Moments p x f rotate with the frame.
      EXPECT_LT((g.forces[0].point.col(2).cross(g.forces[0].force.col(2)) -
                 R * g0.forces[0].point.col(2).cross(g0.forces[0].force.col(2)))
                    .norm(),
                1e-9);
      rotateGroundReactions(g, R.transpose());
      rotateMarkers(m, R.transpose());
      EXPECT_LT((g.forces[0].force - g0.forces[0].force).norm(), 1e-12);
      EXPECT_LT((g.forces[0].point - g0.forces[0].point).norm(), 1e-12);
      EXPECT_LT((m.frames[0] - m0.frames[0]).norm(), 1e-12);
      EXPECT_TRUE(m.frames[1].hasNaN());
    }
  }
}
