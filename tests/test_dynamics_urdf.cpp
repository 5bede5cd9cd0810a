// URDF loading checked through the dynamics: every joint type loads with the right coordinates,
// and merging fixed joints gives exactly the dynamics of the unmerged tree with those joints
// held still.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"
#include "support/random_urdf.hpp"

namespace {

using rea::MatX;
using rea::Vec3;
using rea::VecX;
using rea::dynamics::Data;
using rea::model::Model;

const Vec3<double> kGravity(0.0, -9.81, 0.0);
const std::string kUrdfDir = std::string(REA_SOURCE_DIR) + "/tests/urdf";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every fixed joint turned into a revolute joint, so that holding it at q = 0, q̇ = 0 must
/// reproduce the merged model.
std::string unfix(const std::string& urdf) {
  return std::regex_replace(urdf, std::regex("type=\"fixed\">"),
                            "type=\"revolute\"><axis xyz=\"0.3 -0.5 0.8\"/>"
                            "<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/>");
}

/// M and bias of `merged` equal the rows/columns of `full` that belong to merged's joints.
void expectMergedEqualsHeldStill(const Model& merged, const Model& full, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 0.8);
  VecX<double> q(merged.nv()), qd(merged.nv());
  for (int i = 0; i < merged.nv(); ++i) {
    q[i] = nd(rng);
    qd[i] = nd(rng);
  }
  std::vector<int> map(merged.nv());
  VecX<double> qf = VecX<double>::Zero(full.nv()), qdf = VecX<double>::Zero(full.nv());
  for (int i = 0; i < merged.nv(); ++i) {
    map[i] = full.jointIndex(merged.joints[i].name);
    qf[map[i]] = q[i];
    qdf[map[i]] = qd[i];
  }
  Data<double> dm(merged), df(full);
  rea::dynamics::massMatrixAndBias(merged, merged.parameters, dm, q, qd, kGravity);
  rea::dynamics::massMatrixAndBias(full, full.parameters, df, qf, qdf, kGravity);
  const double scale = std::max(1.0, dm.M.cwiseAbs().maxCoeff());
  for (int i = 0; i < merged.nv(); ++i) {
    EXPECT_NEAR(dm.bias[i], df.bias[map[i]], 1e-10 * std::max(1.0, std::abs(df.bias[map[i]])));
    for (int j = 0; j < merged.nv(); ++j) EXPECT_NEAR(dm.M(i, j), df.M(map[i], map[j]), 1e-12 * scale);
  }
}

TEST(UrdfMerge, FixedJointsMergeIntoTheirParentExactly) {
  for (unsigned seed : {31u, 32u, 33u, 34u}) {
    rea::test::RandomTreeOptions o;
    o.seed = seed;
    o.six_dof_root = seed % 2;
    const std::string urdf = rea::test::randomTreeUrdf(o);
    ASSERT_NE(urdf.find("type=\"fixed\""), std::string::npos);
    const Model merged = rea::model::loadUrdfString(urdf, "merged");
    const Model full = rea::model::loadUrdfString(unfix(urdf), "full");
    ASSERT_GT(full.nv(), merged.nv());
    expectMergedEqualsHeldStill(merged, full, seed);
  }
}

TEST(UrdfMerge, HandWrittenFixedChainsMerge) {
  const std::string urdf = readFile(kUrdfDir + "/fixed_joints_merge.urdf");
  const Model merged = rea::model::loadUrdfString(urdf, "fixed_joints_merge.urdf");
  const Model full = rea::model::loadUrdfString(unfix(urdf), "unfixed");
  ASSERT_GE(full.nv(), merged.nv() + 3);
  expectMergedEqualsHeldStill(merged, full, 5);
  // Links welded to the world belong to no body; links on fixed joints report their pose.
  EXPECT_EQ(merged.link(merged.root_link).body, -1);
}

TEST(UrdfLoad, EveryHandWrittenModelLoadsWithOneCoordinatePerMovableJoint) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kUrdfDir)) {
    if (entry.path().extension() != ".urdf") continue;
    ++files;
    const std::string text = readFile(entry.path().string());
    const std::regex movable("type=\"(revolute|continuous|prismatic)\"");
    const long expected =
        std::distance(std::sregex_iterator(text.begin(), text.end(), movable), std::sregex_iterator());
    const Model m = rea::model::loadUrdfFile(entry.path().string());
    EXPECT_EQ(m.nv(), expected) << entry.path();
    for (int i = 0; i < m.nv(); ++i) {
      EXPECT_LT(m.joints[i].parent, i) << "not topologically ordered: " << entry.path();
      EXPECT_NEAR(m.joints[i].axis.norm(), 1.0, 1e-15);
    }
  }
  EXPECT_GE(files, 5);
}

TEST(UrdfLoad, CoordinatesFollowTheFileOrder) {
  const Model m = rea::model::loadUrdfFile(kUrdfDir + "/biped_explicit_base.urdf");
  ASSERT_TRUE(m.hasSixDofRoot());
  const std::string text = readFile(kUrdfDir + "/biped_explicit_base.urdf");
  size_t last = 0;
  for (int i = 0; i < 6; ++i) {
    const size_t at = text.find("name=\"" + m.joints[i].name + "\"");
    EXPECT_GT(at, last);
    last = at;
  }
}

}  // namespace

namespace {

TEST(UrdfLoad, PlacementsStayExactAtGimbalLock) {
  // Origins with pitch at ±90° (as in many robot URDFs), alone and composed through fixed joints.
  const std::string urdf = R"(<robot name="lock">
    <link name="a"/>
    <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <link name="c"/>
    <link name="d"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
      <origin xyz="0.1 0 0.2" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="0" velocity="0"/></joint>
    <joint name="f" type="fixed"><parent link="b"/><child link="c"/>
      <origin xyz="0 0 0.1" rpy="1.57079632679 0 1.57079632679"/></joint>
    <joint name="j2" type="revolute"><parent link="c"/><child link="d"/>
      <origin xyz="0.05 0 0" rpy="0.3 1.5707963 -0.2"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="0" velocity="0"/></joint>
  </robot>)";
  const Model m = rea::model::loadUrdfString(urdf, "lock.urdf");
  ASSERT_EQ(m.nv(), 2);
  using rea::Mat3;
  const Mat3<double> R1 = rea::rpyToMatrix(Vec3<double>(-1.57079632679, -1.57079632679, 0));
  const Mat3<double> Rf = rea::rpyToMatrix(Vec3<double>(1.57079632679, 0, 1.57079632679));
  const Mat3<double> R2 = Rf * rea::rpyToMatrix(Vec3<double>(0.3, 1.5707963, -0.2));
  EXPECT_LT((m.parameters.joints[0].X.R - R1).norm(), 1e-12);
  EXPECT_LT((m.parameters.joints[1].X.R - R2).norm(), 1e-12);
  EXPECT_LT((m.parameters.joints[1].X.p - Vec3<double>(0, 0, 0.1) - Rf * Vec3<double>(0.05, 0, 0)).norm(), 1e-15);
}

}  // namespace
