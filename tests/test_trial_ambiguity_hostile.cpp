// Ambiguous inputs, generated here: duplicate marker names, two ExternalForces on the same
// columns, a marker-set group the tools do not know, and a segment whose markers are missing
// for the whole window (its coordinates must be reported undetermined, not solved as zero).
#include <gtest/gtest.h>

#include <cmath>

#include "rea/io/external_loads.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/trial/markers.hpp"
#include "rea/trial/undetermined.hpp"
#include "support/hostile.hpp"

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

void expectMentions(const std::string& message, const std::vector<std::string>& parts) {
  for (const auto& part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "'" << message << "' lacks '" << part << "'";
}

rea::io::MarkerTable table(const std::vector<std::string>& names, int frames = 5) {
  rea::io::MarkerTable m;
  m.rate = 100;
  m.names = names;
  m.sourceUnits = "mm";
  m.times = Eigen::VectorXd::LinSpaced(frames, 0, (frames - 1) / 100.0);
  for (int f = 0; f < frames; ++f) m.frames.push_back(Eigen::Matrix3Xd::Constant(3, int(names.size()), 0.5));
  return m;
}

TEST(AmbiguityHostile, DuplicateMarkerNamesInATrcAreAnError) {
  rea::test::ScratchDir dir("dup_trc");
  const std::string path = dir.file("walk.trc");
  rea::io::writeTrc(path, table({"RASI", "LASI", "RASI"}));
  expectMentions(errorOf([&] { rea::prep::readMarkerFile(path); }),
                 {path, "marker name 'RASI' appears twice", "markers 1 and 3"});
}

TEST(AmbiguityHostile, TwoExternalForcesOnTheSameColumnsAreAnError) {
  rea::test::ScratchDir dir("dup_force");
  const std::string path = dir.file("grf.xml");
  std::string xml = "<ExternalLoads name=\"x\"><objects>\n";
  for (const char* name : {"right", "left"})
    xml += std::string("<ExternalForce name=\"") + name +
           "\"><applied_to_body>calcn_r</applied_to_body>"
           "<force_identifier>ground_force_v</force_identifier><point_identifier>ground_force_p"
           "</point_identifier></ExternalForce>\n";
  rea::test::writeFile(path, xml + "</objects></ExternalLoads>\n");
  expectMentions(
      errorOf([&] { rea::io::readExternalLoads(path); }),
      {path + ":3:", "\"left\" reads the same force columns (ground_force_v) as \"right\" on line 2", "applied twice"});
}

TEST(AmbiguityHostile, UnknownMarkerSetGroupIsAnError) {
  rea::test::ScratchDir dir("bad_group");
  const std::string path = dir.file("set.yaml");
  rea::test::writeFile(path, "markers:\n  RASI: {body: pelvis, offset: [0, 0, 0.1], group: pelvic}\n");
  expectMentions(errorOf([&] { rea::model::loadMarkerSet(path); }),
                 {path + ":2", "marker 'RASI'", "group 'pelvic'", "expected pelvis, thigh"});
}

TEST(AmbiguityHostile, CoordinatesOfSegmentsWithoutPresentMarkersAreUndetermined) {
  // A 4-link chain l0 -> l1 -> l2 -> l3 (joints j1..j3); markers on l1 and l3, the l3 one
  // missing in every frame: j2 and j3 move only l2 and l3, so nothing determines them.
  const rea::model::Model model = rea::model::loadUrdfString(rea::test::chainUrdf(4, "revolute"), "c");
  rea::model::MarkerSet set;
  set.markers = {{"M1", "l1", {}, "", false}, {"M3", "l3", {}, "", false}};
  rea::io::MarkerTable t = table({"M1", "M3"});
  for (auto& frame : t.frames) frame.col(1).setConstant(NAN);
  EXPECT_EQ(rea::prep::undeterminedCoordinates(model, set, t), (std::vector<int>{1, 2}));
  t.frames[2].col(1).setConstant(0.5);  // seen once: the whole chain is determined
  EXPECT_TRUE(rea::prep::undeterminedCoordinates(model, set, t).empty());
}

}  // namespace
