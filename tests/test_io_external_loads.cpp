#include "rea/io/external_loads.hpp"
#include "rea/io/xml.hpp"
#include "rea/io/xml_limits.hpp"

#include "test_io_util.hpp"

using namespace rea::io;
using rea_io_test::TempDir;

namespace {

const char* kXml = R"(<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="30516">
  <!-- a comment with <tags> inside -->
  <ExternalLoads name="Ex">
    <objects>
      <ExternalForce name="right">
        <isDisabled> false </isDisabled>
        <applied_to_body> calcn_r </applied_to_body>
        <force_expressed_in_body>ground</force_expressed_in_body>
        <point_expressed_in_body>ground</point_expressed_in_body>
        <force_identifier>ground_force_v</force_identifier>
        <point_identifier>ground_force_p</point_identifier>
        <torque_identifier>ground_torque_</torque_identifier>
        <data_source_name>Unassigned</data_source_name>
      </ExternalForce>
      <ExternalForce name="left">
        <applied_to_body>calcn_l</applied_to_body>
        <force_identifier>1_ground_force_v</force_identifier>
        <point_identifier>1_ground_force_p</point_identifier>
        <torque_identifier></torque_identifier>
      </ExternalForce>
    </objects>
    <groups />
    <datafile> grf.mot </datafile>
  </ExternalLoads>
</OpenSimDocument>
)";

const char* kMot =
    "grf\nversion=1\nnRows=2\nnColumns=16\ninDegrees=no\nendheader\n"
    "time\tground_force_vx\tground_force_vy\tground_force_vz\tground_force_px\tground_force_py\t"
    "ground_force_pz\t1_ground_force_vx\t1_ground_force_vy\t1_ground_force_vz\t1_ground_force_px\t"
    "1_ground_force_py\t1_ground_force_pz\tground_torque_x\tground_torque_y\tground_torque_z\n"
    "0\t1\t2\t3\t4\t5\t6\t7\t8\t9\t10\t11\t12\t13\t14\t15\n"
    "0.1\t-1\t-2\t-3\t-4\t-5\t-6\t-7\t-8\t-9\t-10\t-11\t-12\t-13\t-14\t-15\n";

// Time-weighted mean of the summed vertical force over [t0, t1] (trapezoid rule).
double meanVerticalForce(const GroundReactions& gr, double t0, double t1) {
  const Eigen::Matrix3Xd total = gr.totalForce();
  double integral = 0;
  for (int i = 0; i + 1 < gr.numSamples(); ++i) {
    const double a = std::max(gr.times[i], t0), b = std::min(gr.times[i + 1], t1);
    if (b <= a) continue;
    const double dt = gr.times[i + 1] - gr.times[i];
    auto at = [&](double t) {
      const double u = (t - gr.times[i]) / dt;
      return (1 - u) * total(1, i) + u * total(1, i + 1);
    };
    integral += 0.5 * (at(a) + at(b)) * (b - a);
  }
  return integral / (t1 - t0);
}

}  // namespace

TEST(Xml, ParsesElementsTextAttributesEntities) {
  const auto root = parseXml(
      "<?xml version='1.0'?><a x=\"1 &amp; 2\"><b>t&lt;&#65;</b><c/>"
      "<b><![CDATA[<raw>]]></b></a>",
      "mem");
  EXPECT_EQ(root->name, "a");
  EXPECT_EQ(root->attribute("x"), "1 & 2");
  ASSERT_EQ(root->childrenNamed("b").size(), 2u);
  EXPECT_EQ(root->child("b")->text, "t<A");
  EXPECT_EQ(root->childrenNamed("b")[1]->text, "<raw>");
  EXPECT_NE(root->child("c"), nullptr);
}

TEST(Xml, MalformedInputNamesSourceAndLine) {
  // tinyxml2 reports the line where the unclosed element starts.
  EXPECT_INPUT_ERROR(parseXml("<a>\n<b>\n</a>", "f.xml"), "f.xml:2:", "not closed", "name=b");
  EXPECT_INPUT_ERROR(parseXml("<a>\n<b>", "f.xml"), "f.xml:2:", "not closed", "name=b");
  EXPECT_INPUT_ERROR(parseXml("<a>&bogus;</a>", "f.xml"), "unknown entity");
  EXPECT_INPUT_ERROR(parseXml("<a x=1/>", "f.xml"), "quoted");
  EXPECT_INPUT_ERROR(parseXml("", "f.xml"), "root element");
  EXPECT_INPUT_ERROR(parseXml("<a/><b/>", "f.xml"), "after the root");
  EXPECT_INPUT_ERROR(parseXml("<a><!-- x </a>", "f.xml"), "unterminated comment");
}

TEST(Xml, HostileInputIsRefusedBeforeParsing) {
  std::string deep = "<ExternalLoads>";
  for (int i = 0; i < 100000; ++i) deep += "<x>";
  EXPECT_INPUT_ERROR(parseXml(deep, "deep.xml"), "deep.xml: byte", "nested more than 64 deep");
  EXPECT_INPUT_ERROR(parseXml("<!DOCTYPE a [<!ENTITY e \"x\">]>\n<a>&e;</a>", "ent.xml"), "ent.xml: byte 0 (line 1)",
                     "entities are not accepted");
  const std::string big = "<a>" + std::string(rea::io::XmlLimits{}.max_bytes, ' ') + "</a>";
  EXPECT_INPUT_ERROR(parseXml(big, "big.xml"), "big.xml:", "more than the limit of 16777216 bytes");
}

TEST(ExternalLoadsRead, ForcesIdentifiersAndDatafile) {
  TempDir tmp;
  const ExternalLoads el = readExternalLoads(tmp.write("el.xml", kXml));
  EXPECT_EQ(el.name, "Ex");
  EXPECT_EQ(el.datafile, "grf.mot");
  ASSERT_EQ(el.forces.size(), 2u);
  EXPECT_EQ(el.forces[0].appliedToBody, "calcn_r");  // surrounding blanks trimmed
  EXPECT_EQ(el.forces[0].forceIdentifier, "ground_force_v");
  EXPECT_EQ(el.forces[0].torqueIdentifier, "ground_torque_");
  EXPECT_EQ(el.forces[1].forceExpressedInBody, "ground");  // default
  EXPECT_TRUE(el.forces[1].torqueIdentifier.empty());
}

TEST(ExternalLoadsRead, MapsColumnsToBodies) {
  TempDir tmp;
  const GroundReactions gr = loadGroundReactions(tmp.write("el.xml", kXml), tmp.write("grf.mot", kMot));
  ASSERT_EQ(gr.numSamples(), 2);
  const AppliedForce& r = gr.onBody("calcn_r");
  const AppliedForce& l = gr.onBody("calcn_l");
  EXPECT_EQ(r.name, "right");
  EXPECT_EQ(r.force.col(0), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r.point.col(1), Eigen::Vector3d(-4, -5, -6));
  EXPECT_EQ(r.torque.col(0), Eigen::Vector3d(13, 14, 15));
  EXPECT_EQ(l.force.col(0), Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(l.point.col(0), Eigen::Vector3d(10, 11, 12));
  EXPECT_EQ(l.torque.col(1), Eigen::Vector3d::Zero());  // no torque identifier
  EXPECT_EQ(gr.totalForce().col(1), Eigen::Vector3d(-8, -10, -12));
  EXPECT_INPUT_ERROR(gr.onBody("pelvis"), "pelvis", "calcn_r");
}

TEST(ExternalLoadsErrors, UnknownColumnsAndBadXml) {
  TempDir tmp;
  const std::string mot = tmp.write("grf.mot", kMot);
  std::string xml = kXml;
  xml.replace(xml.find("1_ground_force_p<"), 16, "2_ground_force_p");
  const std::string p = tmp.write("bad.xml", xml);
  EXPECT_INPUT_ERROR(loadGroundReactions(p, mot), "grf.mot", "left", "2_ground_force_p", "2_ground_force_px",
                     "does not have");
  std::string noBody = kXml;
  noBody.replace(noBody.find("<applied_to_body>calcn_l</applied_to_body>"), 42, "");
  EXPECT_INPUT_ERROR(readExternalLoads(tmp.write("nb.xml", noBody)), "nb.xml:", "left", "applied_to_body");
  EXPECT_INPUT_ERROR(readExternalLoads(tmp.write("x.xml", "<OpenSimDocument><Model/></OpenSimDocument>")),
                     "x.xml:1:", "ExternalLoads");
  EXPECT_INPUT_ERROR(readExternalLoads(tmp.write("t.xml", "<ExternalLoads><objects>")), "t.xml:1:", "not closed");
  std::string local = kXml;
  local.replace(local.find("<force_expressed_in_body>ground"), 31, "<force_expressed_in_body>tibia");
  EXPECT_INPUT_ERROR(loadGroundReactions(tmp.write("loc.xml", local), mot), "tibia", "ground");
}

TEST(GroundReactionsRealData, WalkingMapsAndWeighsTheSubject) {
  REA_REQUIRE_SHARED(xml, "data/walking-subject01/subject01_walk1_grf.xml");
  REA_REQUIRE_SHARED(mot, "data/walking-subject01/subject01_walk1_grf.mot");
  Warnings w;
  const GroundReactions gr = loadGroundReactions(xml, mot, &w);
  EXPECT_TRUE(w.empty());
  ASSERT_EQ(gr.forces.size(), 2u);
  EXPECT_EQ(gr.forces[0].body, "calcn_r");
  EXPECT_EQ(gr.forces[1].body, "calcn_l");
  EXPECT_EQ(gr.numSamples(), 1501);
  // First sample: right vertical force 745.466 N, left 20.49 N (from the file).
  EXPECT_NEAR(gr.onBody("calcn_r").force(1, 0), 745.4661142, 1e-7);
  EXPECT_NEAR(gr.onBody("calcn_l").force(1, 0), 20.49185173, 1e-8);
  EXPECT_NEAR(gr.onBody("calcn_l").torque(2, 0), 6.88030347, 1e-8);
  // Mean vertical force over one full cycle (right heel strike 0.618 s -> 1.853 s) is the
  // body weight: 72.9 kg per the force plates.
  const double mean = meanVerticalForce(gr, 0.618, 1.853);
  EXPECT_NEAR(mean / (72.9 * 9.81), 1.0, 0.03) << "mean Fy " << mean << " N";
}

TEST(GroundReactionsRealData, RunningMapsRepairsAndWeighsTheSubject) {
  REA_REQUIRE_SHARED(xml, "data/running-subject02/External_Loads.xml");
  REA_REQUIRE_SHARED(mot, "data/running-subject02/subject02_running_grf.mot");
  Warnings w;
  const GroundReactions gr = loadGroundReactions(xml, mot, &w);
  EXPECT_FALSE(w.empty());  // the 901-row header is repaired
  EXPECT_EQ(gr.numSamples(), 601);
  EXPECT_EQ(gr.forces[0].body, "calcn_r");
  EXPECT_EQ(gr.forces[1].body, "calcn_l");
  // One cycle (right heel strike 1.117 s -> 1.783 s): at 60 Hz the impact peaks are coarsely
  // sampled and single strides differ, so one cycle is within 5 % (measured +3.6 %); the two
  // cycles from the heel strike at 0.400 s average out to within 2 % (measured +0.4 %).
  const double mean = meanVerticalForce(gr, 1.117, 1.783);
  EXPECT_NEAR(mean / (65.9 * 9.81), 1.0, 0.05) << "mean Fy " << mean << " N";
  const double mean2 = meanVerticalForce(gr, 0.400, 1.783);
  EXPECT_NEAR(mean2 / (65.9 * 9.81), 1.0, 0.02) << "mean Fy " << mean2 << " N";
}
