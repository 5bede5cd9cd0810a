// Marker-set YAML: round trip, group inference, and errors naming file, line, marker and field.
#include <gtest/gtest.h>

#include <fstream>

#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(REA_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& text) {
  try {
    rea::model::loadMarkerSet(writeTemp("bad_markers.yaml", text));
  } catch (const rea::model::ModelError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MarkerSet, ShippedSetRoundTripsAndMatchesItsModel) {
  const std::string dir = std::string(REA_SOURCE_DIR) + "/models/";
  const rea::model::MarkerSet set = rea::model::loadMarkerSet(dir + "rea_1bjm_markers.yaml");
  set.checkAgainst(rea::model::loadUrdfFile(dir + "rea_1bjm.urdf"));
  const std::string copy = std::string(REA_BINARY_DIR) + "/markers_copy.yaml";
  rea::model::saveMarkerSet(set, copy, "copy");
  const rea::model::MarkerSet back = rea::model::loadMarkerSet(copy);
  ASSERT_EQ(back.markers.size(), set.markers.size());
  for (size_t i = 0; i < set.markers.size(); ++i) {
    EXPECT_EQ(back.markers[i].name, set.markers[i].name);
    EXPECT_EQ(back.markers[i].body, set.markers[i].body);
    EXPECT_EQ(back.markers[i].group, set.markers[i].group);
    EXPECT_EQ(back.markers[i].static_only, set.markers[i].static_only);
    EXPECT_LT((back.markers[i].offset - set.markers[i].offset).norm(), 1e-9);
  }
}

TEST(MarkerSet, GroupIsInferredFromTheBody) {
  const auto set = rea::model::loadMarkerSet(writeTemp("infer.yaml",
                                                       "markers:\n  LKNE: {body: femur_l, offset: [0, -0.4, -0.05]}\n"
                                                       "  LHEE: {body: calcn_l, offset: [-0.02, 0.02, 0]}\n"));
  EXPECT_EQ(set.markers[0].group, "thigh");
  EXPECT_EQ(set.markers[1].group, "foot");
}

TEST(MarkerSet, ErrorsNameFileLineMarkerAndField) {
  std::string e = errorOf("markers:\n  LKNE: {offset: [0, 0, 0]}\n");
  EXPECT_NE(e.find("bad_markers.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'LKNE'"), std::string::npos) << e;
  EXPECT_NE(e.find("'body'"), std::string::npos) << e;
  e = errorOf("markers:\n  LKNE: {body: femur_l, offset: [0, 0]}\n");
  EXPECT_NE(e.find("offset"), std::string::npos) << e;
  e = errorOf("markers:\n  LKNE: {body: femur_l, offset: [0, zero, 0]}\n");
  EXPECT_NE(e.find("offset[1]"), std::string::npos) << e;
  e = errorOf("markers: [1, 2]\n");
  EXPECT_NE(e.find("'markers' map"), std::string::npos) << e;
  e = errorOf("markers:\n  A: {body: x, offset: [0, 0, 0]\n");
  EXPECT_NE(e.find("not valid YAML"), std::string::npos) << e;
  const auto set =
      rea::model::loadMarkerSet(writeTemp("unknown_body.yaml", "markers:\n  A: {body: wing, offset: [0, 0, 0]}\n"));
  try {
    set.checkAgainst(rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf"));
    FAIL();
  } catch (const rea::model::ModelError& err) {
    EXPECT_NE(std::string(err.what()).find("'wing'"), std::string::npos);
  }
}

}  // namespace
