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
  for (const auto& part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "message '" << message << "' does not mention '" << part << "'";
}

TEST(UrdfErrors, NotXml) { expectMentions(errorOf("not_xml.urdf"), {"not_xml.urdf", "XML"}); }

TEST(UrdfErrors, JointWithMissingChildLink) {
  expectMentions(errorOf("joint_missing_child_link.urdf"), {"joint_missing_child_link.urdf", "ghost", "j1"});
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
  expectMentions(errorOf("negative_mass.urdf"), {"link 'arm'", "line", "<mass>", "value=\"-2.0\"", "from 0"});
}

/// The joined load warnings of a file that must load.
std::string warningsOf(const rea::model::Model& m) {
  std::string all;
  for (const auto& w : m.warnings) all += w + "\n";
  return all;
}

TEST(UrdfWarnings, InertiaNotPositiveSemiDefiniteLoadsWithAWarning) {
  // Impossible, but common on tiny links of robot URDFs that other tools accept.
  const rea::model::Model m =
      rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/tests/urdf/suspect/inertia_not_positive_definite.urdf");
  ASSERT_EQ(m.warnings.size(), 1u);
  expectMentions(warningsOf(m), {"inertia_not_positive_definite.urdf", "link 'arm'", "line",
                                 "not positive semi-definite", "used as given"});
}

TEST(UrdfErrors, MissingFile) {
  expectMentions(errorOf("does_not_exist.urdf"), {"does_not_exist.urdf", "cannot open"});
}

TEST(UrdfWarnings, MimicOfAnUnknownJointIsIgnoredWithAWarning) {
  const std::string urdf = R"(<robot name="m">
    <link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="0" velocity="0"/><mimic joint="nowhere"/></joint></robot>)";
  const rea::model::Model m = rea::model::loadUrdfString(urdf, "mimic.urdf");
  EXPECT_TRUE(m.couplings.empty());
  expectMentions(warningsOf(m), {"mimic.urdf", "joint 'j'", "nowhere", "independent"});
}

TEST(UrdfLoad, MimicChainsResolveToTheirRoot) {
  const std::string link =
      R"(<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>)";
  const std::string lim = R"(<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="0" velocity="0"/>)";
  const std::string urdf = "<robot name='c'><link name='a'/><link name='b'>" + link + "</link><link name='c'>" + link +
                           "</link><link name='d'>" + link +
                           "</link>"
                           "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/>" +
                           lim +
                           "</joint>"
                           "<joint name='j2' type='revolute'><parent link='b'/><child link='c'/>" +
                           lim +
                           "<mimic joint='j1' multiplier='2' offset='0.1'/></joint>"
                           "<joint name='j3' type='revolute'><parent link='c'/><child link='d'/>" +
                           lim + "<mimic joint='j2' multiplier='-3' offset='0.5'/></joint></robot>";
  const rea::model::Model m = rea::model::loadUrdfString(urdf, "chain.urdf");
  ASSERT_EQ(m.couplings.size(), 2u);
  const auto& c = m.couplings[1];  // j3 = -3 (2 j1 + 0.1) + 0.5
  EXPECT_EQ(m.joints[c.dependent].name, "j3");
  EXPECT_EQ(m.joints[c.independent].name, "j1");
  EXPECT_DOUBLE_EQ(c.multiplier, -6.0);
  EXPECT_DOUBLE_EQ(c.offset, 0.2);
}

TEST(UrdfErrors, WrongRootElement) {
  EXPECT_THROW(rea::model::loadUrdfString("<sdf version='1.6'/>", "x.sdf"), rea::model::ModelError);
}

}  // namespace
