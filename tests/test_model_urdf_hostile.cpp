// Hostile URDFs, generated here: cycles, multiple parents, huge chains, deep nesting, entity
// declarations, oversized files and numbers urdfdom would accept silently. Each must give a
// ModelError naming the file, the element and its line and what was expected; none may crash,
// recurse without bound or load as a model with NaN in it.
#include <gtest/gtest.h>

#include "rea/model/urdf_loader.hpp"
#include "support/hostile.hpp"

namespace {

using rea::test::chainUrdf;
using rea::test::goodInertial;
using rea::test::goodJoint;
using rea::test::twoLinkUrdf;

std::string errorOf(const std::string& xml) {
  try {
    rea::model::loadUrdfString(xml, "gen.urdf");
  } catch (const rea::model::ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded without error";
  return "";
}

void expectMentions(const std::string& message, const std::vector<std::string>& parts) {
  for (const auto& part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "message '" << message << "' does not mention '" << part << "'";
}

const char* kLinks = "<link name=\"r\"/><link name=\"a\"/><link name=\"b\"/>\n";

std::string joint(const std::string& name, const std::string& parent, const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"fixed\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/></joint>\n";
}

std::string robot(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"x\">\n" + body + "</robot>\n";
}

TEST(UrdfHostile, JointCycleGivingALinkTwoParentsIsAnError) {
  const std::string xml =
      robot(std::string(kLinks) + joint("ja", "r", "a") + joint("jb", "a", "b") + joint("jc", "b", "a"));
  expectMentions(errorOf(xml), {"gen.urdf", "link 'a'", "two parent joints", "'ja'", "'jc'", "line"});
}

TEST(UrdfHostile, SelfLoopIsAnError) {
  const std::string xml =
      robot(std::string(kLinks) + joint("ja", "r", "a") + joint("jb", "a", "b") + joint("loop", "b", "b"));
  expectMentions(errorOf(xml), {"joint 'loop'", "line", "same link 'b'"});
}

TEST(UrdfHostile, CycleDetachedFromTheRootIsAnError) {
  // Every link of the cycle has one parent, so only reachability tells.
  const std::string xml = robot(std::string(kLinks) + joint("ja", "a", "b") + joint("jb", "b", "a"));
  expectMentions(errorOf(xml), {"not connected to the root 'r'", "cycle", "link 'a'", "link 'b'"});
}

TEST(UrdfHostile, LongChainAtTheLimitLoadsWithoutRecursion) {
  const rea::model::Model m = rea::model::loadUrdfString(chainUrdf(rea::model::kUrdfMaxLinks), "c");
  EXPECT_EQ(m.links.size(), std::size_t(rea::model::kUrdfMaxLinks));
  EXPECT_EQ(m.nv(), 0);  // all fixed: merged into the world
}

TEST(UrdfHostile, RevoluteChainKeepsFileOrderOfCoordinates) {
  const rea::model::Model m = rea::model::loadUrdfString(chainUrdf(2000, "revolute"), "c");
  ASSERT_EQ(m.nv(), 1999);
  for (int i = 0; i < m.nv(); ++i) {
    EXPECT_EQ(m.joints[i].name, "j" + std::to_string(i + 1));
    EXPECT_EQ(m.joints[i].parent, i - 1);
  }
}

TEST(UrdfHostile, ChainAboveTheLinkLimitIsRefusedBeforeUrdfdomParsesIt) {
  expectMentions(errorOf(chainUrdf(rea::model::kUrdfMaxLinks + 1000)), {"gen.urdf", "line", "more than 10000 links"});
}

TEST(UrdfHostile, HundredThousandLinkChainIsRefusedByItsSize) {
  expectMentions(errorOf(chainUrdf(100000)), {"gen.urdf", "bytes, more than the limit of 16777216"});
}

TEST(UrdfHostile, TooManyJointsIsRefused) {
  std::string body = "<link name=\"r\"/>";
  for (int i = 0; i <= rea::model::kUrdfMaxJoints; ++i) body += joint("j" + std::to_string(i), "r", "r");
  expectMentions(errorOf(robot(body)), {"more than 10000 joints"});
}

TEST(UrdfHostile, DeepNestingIsRefusedWithAByteOffset) {
  std::string xml = "<robot name=\"x\"><link name=\"a\">";
  for (int i = 0; i < 100000; ++i) xml += "<n>";
  for (int i = 0; i < 100000; ++i) xml += "</n>";
  xml += "</link></robot>";
  expectMentions(errorOf(xml), {"gen.urdf", "byte", "line 1", "nested more than 64 deep"});
}

TEST(UrdfHostile, EntityDeclarationsAreRefused) {
  const std::string xml =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY a \"aaaaaaaa\">"
      "<!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;\">]>\n<robot name=\"&b;\">"
      "<link name=\"l\"/></robot>";
  expectMentions(errorOf(xml), {"gen.urdf", "line 2", "DOCTYPE", "entities are not accepted"});
}

TEST(UrdfHostile, OversizedFileIsRefusedBeforeReading) {
  rea::test::ScratchDir dir("urdf_oversized");
  const std::string path = dir.file("big.urdf");
  std::string xml = chainUrdf(2);
  xml.insert(xml.find("<robot"), "<!--" + std::string(rea::model::kUrdfXmlLimits().max_bytes, 'x') + "-->");
  rea::test::writeFile(path, xml);
  try {
    rea::model::loadUrdfFile(path);
    ADD_FAILURE() << "loaded";
  } catch (const rea::model::ModelError& e) {
    expectMentions(e.what(), {path, "bytes, more than the URDF limit of 16777216 bytes"});
  }
}

struct BadNumber {
  std::string inertial, joint_extra;
  std::vector<std::string> mentions;
};

class UrdfBadNumbers : public ::testing::TestWithParam<BadNumber> {};

TEST_P(UrdfBadNumbers, AreErrorsNamingElementAndLine) {
  const BadNumber& c = GetParam();
  expectMentions(errorOf(twoLinkUrdf(c.inertial, c.joint_extra)), c.mentions);
}

std::string inertialWith(const std::string& mass, const std::string& ixx) {
  return "<inertial><mass value=\"" + mass + "\"/><inertia ixx=\"" + ixx +
         "\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
}

INSTANTIATE_TEST_SUITE_P(
    Urdf, UrdfBadNumbers,
    ::testing::Values(
        BadNumber{
            inertialWith("nan", "0.1"), goodJoint(), {"link 'arm'", "<mass> (line 5)", "value=\"nan\"", "finite"}},
        BadNumber{inertialWith("heavy", "0.1"), goodJoint(), {"link 'arm'", "<mass> (line 5)", "\"heavy\""}},
        BadNumber{inertialWith("-1", "0.1"), goodJoint(), {"<mass> (line 5)", "from 0"}},
        // fuzz_urdf: urdfdom fails on this and leaks what it parsed; refused before it runs.
        BadNumber{"<inertial><mass vaplue=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" "
                  "ixz=\"0\" iyz=\"0\"/></inertial>",
                  goodJoint(),
                  {"link 'arm'", "<mass> (line 5)", "missing attribute value"}},
        BadNumber{inertialWith("1", "inf"), goodJoint(), {"link 'arm'", "<inertia> (line 5)", "ixx=\"inf\""}},
        BadNumber{goodInertial(),
                  "<origin xyz=\"1e300 0 0\"/>" + goodJoint(),
                  {"joint 'j1'", "<origin> (line 9)", "xyz=\"1e300 0 0\"", "3 finite numbers"}},
        BadNumber{goodInertial(),
                  "<origin xyz=\"0 0 0\" rpy=\"0 nan 0\"/>" + goodJoint(),
                  {"joint 'j1'", "<origin> (line 9)", "rpy="}},
        BadNumber{goodInertial(),
                  "<axis xyz=\"0 0 nan\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>",
                  {"joint 'j1'", "<axis> (line 9)"}},
        BadNumber{goodInertial(),
                  "<axis xyz=\"0 0 1\"/><limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>",
                  {"joint 'j1'", "<limit> (line 9)", "lower 1", "above upper -1", "lower <= upper"}},
        BadNumber{"<inertial><origin xyz=\"0 1e9 0\"/><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" "
                  "izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
                  goodJoint(),
                  {"link 'arm'", "<origin> (line 5)", "from -10000 to 10000 m"}}));

TEST(UrdfHostile, GoodTwoLinkModelLoads) {
  // The generator itself is sound: only the spliced element breaks the cases above.
  const rea::model::Model m = rea::model::loadUrdfString(twoLinkUrdf(goodInertial(), goodJoint()), "g");
  ASSERT_EQ(m.nv(), 1);
  EXPECT_DOUBLE_EQ(m.parameters.bodies[0].mass, 1.0);
}

}  // namespace
