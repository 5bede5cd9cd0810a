// Malformed or unsupported URDFs give a ModelError that names the file, the element and what
// was expected — never a crash or a half-built model.
#include <gtest/gtest.h>

#include "rea/model/urdf_loader.hpp"

namespace {

const std::string kBad = std::string(REA_SOURCE_DIR) + "/tests/urdf/bad/";

/// The error message for loading `file`; fails the test if loading succeeds.
std::string errorOf(const std::string& file) {
  try {
    rea::model::loadUrdfFile(kBad + file);
  } catch (const rea::model::ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " loaded without error";
  return "";
}

void expectMentions(const std::string& message, const std::vector<std::string>& parts) {
  for (const auto& part : parts) EXPECT_NE(message.find(part), std::string::npos)
      << "message '" << message << "' does not mention '" << part << "'";
}

TEST(UrdfErrors, NotXml) { expectMentions(errorOf("not_xml.urdf"), {"not_xml.urdf", "XML"}); }

TEST(UrdfErrors, JointWithMissingChildLink) {
  expectMentions(errorOf("joint_missing_child_link.urdf"),
                 {"joint_missing_child_link.urdf", "ghost", "j1"});
}

TEST(UrdfErrors, TwoRootLinks) {
  expectMentions(errorOf("two_roots.urdf"), {"two_roots.urdf", "root", "base_a", "base_b"});
}

TEST(UrdfErrors, FloatingJointIsUnsupported) {
  expectMentions(errorOf("floating_joint.urdf"),
                 {"floating_joint.urdf", "joint 'root'", "line", "prismatic + revolute"});
}

TEST(UrdfErrors, ZeroAxis) {
  expectMentions(errorOf("revolute_zero_axis.urdf"), {"joint 'j1'", "line", "<axis xyz>", "nonzero"});
}

TEST(UrdfErrors, NegativeMass) {
  expectMentions(errorOf("negative_mass.urdf"), {"link 'arm'", "line", "<mass value>", ">= 0"});
}

TEST(UrdfErrors, InertiaNotPositiveSemiDefinite) {
  expectMentions(errorOf("inertia_not_positive_definite.urdf"),
                 {"link 'arm'", "<inertia>", "positive semi-definite"});
}

TEST(UrdfErrors, MissingFile) {
  expectMentions(errorOf("does_not_exist.urdf"), {"does_not_exist.urdf", "cannot open"});
}

TEST(UrdfErrors, MimicOfAnUnknownJoint) {
  const std::string urdf = R"(<robot name="m">
    <link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="0" velocity="0"/><mimic joint="nowhere"/></joint></robot>)";
  try {
    rea::model::loadUrdfString(urdf, "mimic.urdf");
    FAIL() << "loaded";
  } catch (const rea::model::ModelError& e) {
    expectMentions(e.what(), {"mimic.urdf", "joint 'j'", "nowhere"});
  }
}

TEST(UrdfErrors, WrongRootElement) {
  EXPECT_THROW(rea::model::loadUrdfString("<sdf version='1.6'/>", "x.sdf"), rea::model::ModelError);
}

}  // namespace
