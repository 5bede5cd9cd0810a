// segmentFrames / segmentShapes: a body's origin and quaternion place any point fixed in it where
// forward kinematics does, and each shape is the solid ellipsoid of its body's mass and inertia.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/elim/segment_frames.hpp"

namespace {

const rea::model::Model& model() {
  static const rea::model::Model m = rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf");
  return m;
}

TEST(SegmentFrames, OriginAndQuaternionPlaceBodyPointsAsForwardKinematics) {
  const auto& m = model();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  Eigen::MatrixXd q(3, m.nv());
  for (Eigen::Index f = 0; f < q.rows(); ++f)
    for (int j = 0; j < m.nv(); ++j) q(f, j) = u(rng);
  const rea::io::Storage s = rea::elim::segmentFrames(m, m.parameters, Eigen::Vector3d(0.0, 0.01, 0.02), q);
  ASSERT_EQ(s.numColumns(), 7 * m.nv());
  rea::dynamics::Data<double> data(m);
  const Eigen::Vector3d local(0.03, -0.2, 0.05);
  for (Eigen::Index f = 0; f < q.rows(); ++f) {
    rea::dynamics::forwardKinematics<double>(m, m.parameters, data, q.row(f).transpose());
    for (int i = 0; i < m.nv(); ++i) {
      const Eigen::Matrix<double, 1, 7> r = s.data.row(f).segment<7>(7 * i);
      const Eigen::Quaterniond rot(r[3], r[4], r[5], r[6]);
      EXPECT_NEAR(rot.norm(), 1.0, 1e-12);
      const Eigen::Vector3d placed = r.head<3>().transpose() + rot * local;
      EXPECT_LT((placed - rea::dynamics::pointPosition<double>(data, i, local)).norm(), 1e-12)
          << m.joints[size_t(i)].child_link << " frame " << f;
    }
  }
  EXPECT_EQ(s.labels.front(), m.joints.front().child_link + "_x");
}

TEST(SegmentShapes, EachIsTheSolidEllipsoidOfItsBodysInertia) {
  const auto& m = model();
  int massive = 0, exact = 0;
  for (const rea::elim::SegmentShape& sh : rea::elim::segmentShapes(m, m.parameters)) {
    if (sh.mass <= 0.0) continue;
    ++massive;
    // A solid ellipsoid of mass m with semi-axis vectors a_k has central inertia
    // m/5 Σ_k (|a_k|² I − a_k a_kᵀ); it must equal the body's where no axis was clamped at 5 mm.
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    bool clamped = false;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = sh.semi_axes.col(k);
      clamped = clamped || a.norm() <= 0.005 + 1e-12;
      I += sh.mass / 5.0 * (a.squaredNorm() * Eigen::Matrix3d::Identity() - a * a.transpose());
    }
    int body = -1;
    for (int i = 0; i < m.nv(); ++i)
      if (m.joints[size_t(i)].child_link == sh.link) body = i;
    ASSERT_GE(body, 0);
    if (!clamped) {
      ++exact;
      EXPECT_LT((I - m.parameters.bodies[size_t(body)].inertia).norm(), 1e-9) << sh.link;
    }
    EXPECT_LT((sh.centre - m.parameters.bodies[size_t(body)].com).norm(), 1e-15) << sh.link;
  }
  EXPECT_GE(massive, 10);
  EXPECT_GE(exact, massive / 2) << "too few bodies with an ellipsoid's inertia to check";
}

}  // namespace
