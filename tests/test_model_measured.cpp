// Subject-specific dimensions in the full-body generator (SubjectSpec::measured): measured
// lengths and hip centres replace the height-based ones per side, masses stay de Leva.
#include <gtest/gtest.h>

#include <stdexcept>

#include "rea/model/full_body_generator.hpp"

namespace {

using namespace rea::model;
using Eigen::Vector3d;

const GeneratedJoint& joint(const FullBodyDescription& d, const std::string& name) {
  for (const auto& j : d.joints)
    if (j.name == name) return j;
  throw std::out_of_range(name);
}

const GeneratedLink& link(const FullBodyDescription& d, const std::string& name) {
  for (const auto& l : d.links)
    if (l.name == name) return l;
  throw std::out_of_range(name);
}

double totalMass(const FullBodyDescription& d) {
  double m = 0.0;
  for (const auto& l : d.links) m += l.mass;
  return m;
}

SubjectSpec base() {
  SubjectSpec s;
  s.height_m = 1.80;
  s.mass_kg = 72.6;
  return s;
}

TEST(ModelMeasured, LengthsOverrideOneSideOnly) {
  SubjectSpec s = base();
  s.measured.right.thigh_m = 0.45;
  s.measured.right.shank_m = 0.41;
  s.measured.left.foot_m = 0.27;
  s.measured.left.upper_arm_m = 0.30;
  s.measured.left.forearm_m = 0.26;
  const FullBodyDescription plain = describeFullBody(base());
  const FullBodyDescription d = describeFullBody(s);
  EXPECT_NEAR(joint(d, "knee_angle_r").origin.norm(), 0.45, 1e-12);
  EXPECT_NEAR(joint(d, "ankle_angle_r").origin.norm(), 0.41, 1e-12);
  EXPECT_NEAR(joint(d, "knee_angle_l").origin.norm(), joint(plain, "knee_angle_l").origin.norm(), 1e-12);
  EXPECT_NEAR(joint(d, "elbow_flex_l").origin.norm(), 0.30, 1e-12);
  EXPECT_NEAR(d.landmarks.at("wrist_l").position.norm(), 0.26, 1e-12);
  const Vector3d foot = d.landmarks.at("toe_tip_l").position - d.landmarks.at("heel_l").position;
  EXPECT_NEAR(foot.norm(), 0.27, 1e-12);
  EXPECT_NEAR(d.segment_lengths.at("thigh_r"), 0.45, 1e-12);
  EXPECT_NEAR(d.segment_lengths.at("foot_l"), 0.27, 1e-12);
  EXPECT_NEAR(d.segment_lengths.at("thigh"), 0.45, 1e-12);
}

TEST(ModelMeasured, MassesStayDeLevaAndInertiaFollowsLength) {
  SubjectSpec s = base();
  s.measured.right.thigh_m = 0.47;
  const FullBodyDescription plain = describeFullBody(base());
  const FullBodyDescription d = describeFullBody(s);
  EXPECT_NEAR(totalMass(d), 72.6, 1e-12);
  EXPECT_DOUBLE_EQ(link(d, "femur_r").mass, link(plain, "femur_r").mass);
  const double ratio = 0.47 / plain.segment_lengths.at("thigh_r");
  EXPECT_NEAR(link(d, "femur_r").inertia.x() / link(plain, "femur_r").inertia.x(), ratio * ratio, 1e-12);
  EXPECT_NEAR(link(d, "femur_l").inertia.x(), link(plain, "femur_l").inertia.x(), 1e-15);
}

TEST(ModelMeasured, HipCentreOverride) {
  SubjectSpec s = base();
  s.measured.right.hip = Vector3d(-0.06, -0.07, 0.09);
  s.measured.left.hip = Vector3d(-0.065, -0.072, -0.085);
  const FullBodyDescription d = describeFullBody(s);
  EXPECT_EQ(joint(d, "hip_flexion_r").origin, Vector3d(-0.06, -0.07, 0.09));
  EXPECT_EQ(joint(d, "hip_flexion_l").origin, Vector3d(-0.065, -0.072, -0.085));
  EXPECT_EQ(d.landmarks.at("hip_l").position, Vector3d(-0.065, -0.072, -0.085));
}

TEST(ModelMeasured, ImplausibleValuesNameTheField) {
  SubjectSpec s = base();
  s.measured.left.shank_m = 0.05;
  try {
    describeFullBody(s);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("measured.shank_m_l"), std::string::npos) << e.what();
  }
  s = base();
  s.measured.right.hip = Vector3d(-0.07, -0.066, -0.08);  // wrong side
  try {
    describeFullBody(s);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("measured.hip_r"), std::string::npos) << e.what();
  }
}

}  // namespace
