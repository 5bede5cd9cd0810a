// OpenSim writer: the .osim parses, names and counts are the model's, masses and inertias are
// the parameters', and each joint's offset frames reproduce the URDF joint transform.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "rea/model/marker_set.hpp"
#include "rea/model/osim_writer.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/model/xml_text.hpp"

namespace {

using rea::Mat3;
using rea::Vec3;
using rea::model::Model;
using tinyxml2::XMLElement;

std::string source(const std::string& rel) { return std::string(REA_SOURCE_DIR) + "/" + rel; }

std::vector<std::string> testUrdfs() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(source("tests/urdf")))
    if (e.path().extension() == ".urdf") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<double> numbers(const XMLElement* e) {
  std::istringstream in(e && e->GetText() ? e->GetText() : "");
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

Vec3<double> vec3(const XMLElement* e) {
  const std::vector<double> v = numbers(e);
  EXPECT_EQ(v.size(), 3u);
  return v.size() == 3 ? Vec3<double>(v[0], v[1], v[2]) : Vec3<double>::Zero();
}

/// All elements below `parent` named `name`, depth first.
void collect(const XMLElement* parent, const char* name, std::vector<const XMLElement*>& out) {
  for (const XMLElement* c = parent->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (std::string(c->Name()) == name) out.push_back(c);
    collect(c, name, out);
  }
}

std::vector<const XMLElement*> all(const XMLElement* parent, const char* name) {
  std::vector<const XMLElement*> out;
  collect(parent, name, out);
  return out;
}

/// OpenSim orientation: body-fixed X-Y-Z.
Mat3<double> orientation(const XMLElement* frame) {
  const Vec3<double> a = vec3(frame->FirstChildElement("orientation"));
  using Eigen::AngleAxisd;
  return (AngleAxisd(a.x(), Vec3<double>::UnitX()) * AngleAxisd(a.y(), Vec3<double>::UnitY()) *
          AngleAxisd(a.z(), Vec3<double>::UnitZ()))
      .toRotationMatrix();
}

struct Parsed {
  tinyxml2::XMLDocument doc;
  const XMLElement* model = nullptr;
};

void parse(const std::string& xml, Parsed& p) {
  ASSERT_EQ(p.doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS);
  p.model = p.doc.FirstChildElement("OpenSimDocument")->FirstChildElement("Model");
  ASSERT_NE(p.model, nullptr);
}

const XMLElement* named(const std::vector<const XMLElement*>& v, const std::string& name) {
  for (const XMLElement* e : v)
    if (e->Attribute("name") && name == e->Attribute("name")) return e;
  return nullptr;
}

TEST(OsimWriter, ShippedModelsNamesCountsAndMasses) {
  for (const char* m : {"rea_1bjm", "rea_2bjm_d", "rea_2bjm_i"}) {
    SCOPED_TRACE(m);
    const Model model = rea::model::loadUrdfFile(source(std::string("models/") + m + ".urdf"));
    const auto markers = rea::model::loadMarkerSet(source(std::string("models/") + m + "_markers.yaml"));
    Parsed p;
    parse(rea::model::toOsim(model, model.parameters, markers), p);
    const auto bodies = all(p.model, "Body"), coords = all(p.model, "Coordinate");
    const auto pins = all(p.model, "PinJoint"), sliders = all(p.model, "SliderJoint");
    ASSERT_EQ(int(bodies.size()), model.nv());  // no merged links in these models
    ASSERT_EQ(int(coords.size()), model.nv());
    int prismatic = 0;
    double mass = 0.0;
    for (int i = 0; i < model.nv(); ++i) {
      EXPECT_EQ(coords[i]->Attribute("name"), model.joints[i].name);
      prismatic += model.joints[i].type == rea::model::JointType::Prismatic;
      const XMLElement* b = named(bodies, model.joints[i].child_link);
      ASSERT_NE(b, nullptr) << model.joints[i].child_link;
      mass += numbers(b->FirstChildElement("mass"))[0];
    }
    EXPECT_EQ(int(sliders.size()), prismatic);
    EXPECT_EQ(int(pins.size()), model.nv() - prismatic);
    EXPECT_NEAR(mass, model.totalMass(), 1e-12 * model.totalMass());
    const auto marks = all(p.model, "Marker");
    ASSERT_EQ(marks.size(), markers.markers.size());
    for (size_t k = 0; k < marks.size(); ++k) {
      EXPECT_EQ(marks[k]->Attribute("name"), markers.markers[k].name);
      EXPECT_EQ(std::string(marks[k]->FirstChildElement("socket_parent_frame")->GetText()),
                "/bodyset/" + markers.markers[k].body);
      EXPECT_TRUE(vec3(marks[k]->FirstChildElement("location")).isApprox(markers.markers[k].offset, 1e-15));
    }
    EXPECT_TRUE(vec3(p.model->FirstChildElement("gravity")).isApprox(Vec3<double>(0, -9.80665, 0), 0.0));
    EXPECT_EQ(all(p.model, "CoordinateCouplerConstraint").size(), model.couplings.size());
  }
}

TEST(OsimWriter, CouplingsAreLinearCouplers) {
  const Model model = rea::model::loadUrdfFile(source("models/rea_2bjm_d.urdf"));
  ASSERT_EQ(model.couplings.size(), 3u);
  Parsed p;
  parse(rea::model::toOsim(model, model.parameters, {}), p);
  const auto cc = all(p.model, "CoordinateCouplerConstraint");
  for (size_t k = 0; k < cc.size(); ++k) {
    const rea::model::Coupling& c = model.couplings[k];
    EXPECT_EQ(std::string(cc[k]->FirstChildElement("dependent_coordinate_name")->GetText()),
              model.joints[c.dependent].name);
    EXPECT_EQ(std::string(cc[k]->FirstChildElement("independent_coordinate_names")->GetText()),
              model.joints[c.independent].name);
    const std::vector<double> coef = numbers(all(cc[k], "coefficients")[0]);
    EXPECT_EQ(coef, (std::vector<double>{c.multiplier, c.offset}));
  }
}

/// Parent offset * motion about OpenSim's axis * child offset^T must be URDF origin * motion
/// about the URDF axis, and inertias must be the (rotated-frame) tensors of the parameters.
TEST(OsimWriter, OffsetFramesReproduceJointTransformsAndInertias) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (const std::string& path : testUrdfs()) {
    SCOPED_TRACE(path);
    const Model model = rea::model::loadUrdfFile(path);
    Parsed p;
    parse(rea::model::toOsim(model, model.parameters, {}), p);
    const auto bodies = all(p.model, "Body"), frames = all(p.model, "PhysicalOffsetFrame");
    for (int i = 0; i < model.nv(); ++i) {
      const rea::model::Joint& j = model.joints[i];
      const XMLElement* pf = named(frames, j.name + "_parent_offset");
      const XMLElement* cf = named(frames, j.name + "_child_offset");
      ASSERT_TRUE(pf && cf) << j.name;
      const double q = U(rng);
      const bool slide = j.type == rea::model::JointType::Prismatic;
      const Mat3<double> Rp = orientation(pf), Rc = orientation(cf);
      const Vec3<double> pp = vec3(pf->FirstChildElement("translation"));
      const auto& X = model.parameters.joints[i].X;
      if (slide) {
        EXPECT_TRUE((Rp * Rc.transpose()).isApprox(X.R, 1e-13));
        EXPECT_LT((pp + Rp * Vec3<double>(q, 0, 0) - (X.p + X.R * (q * j.axis))).norm(), 1e-13);
      } else {
        const Mat3<double> osim = Rp * Eigen::AngleAxisd(q, Vec3<double>::UnitZ()) * Rc.transpose();
        const Mat3<double> urdf = X.R * Eigen::AngleAxisd(q, j.axis.normalized());
        EXPECT_LT((osim - urdf).norm(), 1e-13) << j.name;
        EXPECT_LT((pp - X.p).norm(), 1e-15);
      }
      const auto& b = model.parameters.bodies[i];
      const XMLElement* body = named(bodies, j.child_link);
      ASSERT_NE(body, nullptr);
      const std::vector<double> I = numbers(body->FirstChildElement("inertia"));
      ASSERT_EQ(I.size(), 6u);
      const std::vector<double> expect = {b.inertia(0, 0), b.inertia(1, 1), b.inertia(2, 2),
                                          b.inertia(0, 1), b.inertia(0, 2), b.inertia(1, 2)};
      for (int k = 0; k < 6; ++k) EXPECT_EQ(I[k], expect[k]) << j.child_link << " " << k;
      EXPECT_TRUE(vec3(body->FirstChildElement("mass_center")).isApprox(b.com, 0.0));
    }
  }
}

TEST(OsimWriter, MergedLinksBecomeWeldedBodies) {
  const Model model = rea::model::loadUrdfFile(source("tests/urdf/fixed_joints_merge.urdf"));
  Parsed p;
  parse(rea::model::toOsim(model, model.parameters, {}), p);
  int merged = 0;
  for (const auto& [name, frame] : model.links) {
    bool is_body = name == model.root_link;
    for (const auto& j : model.joints) is_body = is_body || j.child_link == name;
    merged += !is_body;
  }
  ASSERT_GT(merged, 0);
  EXPECT_EQ(int(all(p.model, "WeldJoint").size()), merged);
  EXPECT_EQ(int(all(p.model, "Body").size()), model.nv() + merged);
}

TEST(OsimWriter, BadInputIsRefusedByName) {
  const Model model = rea::model::loadUrdfFile(source("models/rea_1bjm.urdf"));
  rea::model::MarkerSet set;
  set.source = "m.yaml";
  set.markers.push_back({"LASI", "no_such_link", Vec3<double>::Zero(), "pelvis", false});
  try {
    rea::model::toOsim(model, model.parameters, set);
    FAIL() << "a marker on a missing link was accepted";
  } catch (const rea::model::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("LASI"), std::string::npos) << e.what();
  }
  const std::string bad = "/nonexistent-rea-dir/out.osim";
  try {
    rea::model::saveOsim(model, model.parameters, {}, bad);
    FAIL() << "writing into a missing directory succeeded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(bad));
  auto params = model.parameters;
  params.bodies.pop_back();
  EXPECT_THROW(rea::model::toOsim(model, params, {}), rea::model::ModelError);
}

}  // namespace

namespace {

TEST(OsimWriter, ExternalLoadsNameBodiesAndColumns) {
  const Model model = rea::model::loadUrdfFile(source("models/rea_1bjm.urdf"));
  tinyxml2::XMLDocument doc;
  const std::string xml =
      rea::model::toOsimExternalLoads(model, {{"right", "calcn_r"}, {"left", "calcn_l"}}, "w_grf.sto");
  ASSERT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS);
  const XMLElement* loads = doc.FirstChildElement("OpenSimDocument")->FirstChildElement("ExternalLoads");
  ASSERT_NE(loads, nullptr);
  EXPECT_STREQ(loads->FirstChildElement("datafile")->GetText(), "w_grf.sto");
  const auto forces = all(loads, "ExternalForce");
  ASSERT_EQ(forces.size(), 2u);
  EXPECT_STREQ(forces[1]->FirstChildElement("applied_to_body")->GetText(), "calcn_l");
  EXPECT_STREQ(forces[1]->FirstChildElement("force_identifier")->GetText(), "left_force_v");
  EXPECT_STREQ(forces[1]->FirstChildElement("point_identifier")->GetText(), "left_point_p");
  EXPECT_STREQ(forces[1]->FirstChildElement("torque_identifier")->GetText(), "left_torque_");
  try {
    rea::model::toOsimExternalLoads(model, {{"right", "hoof_r"}}, "w_grf.sto");
    FAIL() << "a load on a missing body was accepted";
  } catch (const rea::model::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("hoof_r"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

// The display ellipsoid is the solid ellipsoid of the body's mass and inertia: built from a
// random ellipsoid turned by a random rotation, its radii and axes come back, and the inertia
// of the radii found equals the body's.
TEST(OsimWriter, DisplayEllipsoidHasTheBodysInertia) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(0.02, 0.3), angle(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double m = 0.5 + 10.0 * std::uniform_real_distribution<double>(0, 1)(rng);
    const Vec3<double> r(radius(rng), radius(rng), radius(rng));
    const Mat3<double> R = (Eigen::AngleAxisd(angle(rng), Vec3<double>(0.3, 1.0, -0.2).normalized()) *
                            Eigen::AngleAxisd(angle(rng), Vec3<double>::UnitX()))
                               .toRotationMatrix();
    const Vec3<double> principal(m * (r.y() * r.y() + r.z() * r.z()) / 5, m * (r.x() * r.x() + r.z() * r.z()) / 5,
                                 m * (r.x() * r.x() + r.y() * r.y()) / 5);
    rea::model::BodyInertia<double> b;
    b.mass = m;
    b.com = Vec3<double>(0.01, -0.2, 0.03);
    b.inertia = R * principal.asDiagonal() * R.transpose();
    const rea::model::DisplayEllipsoid e = rea::model::displayEllipsoid(b);
    EXPECT_NEAR(e.axes.determinant(), 1.0, 1e-12);
    const Vec3<double> q = e.radii;
    const Vec3<double> back(m * (q.y() * q.y() + q.z() * q.z()) / 5, m * (q.x() * q.x() + q.z() * q.z()) / 5,
                            m * (q.x() * q.x() + q.y() * q.y()) / 5);
    const Mat3<double> I = e.axes * back.asDiagonal() * e.axes.transpose();
    EXPECT_LT((I - b.inertia).norm(), 1e-10 * b.inertia.norm()) << trial;
  }
  rea::model::BodyInertia<double> rod;  // no ellipsoid has it (I_x > I_y + I_z): 5 mm there
  rod.mass = 1.0;
  rod.inertia = Vec3<double>(1.0, 0.1, 0.1).asDiagonal();
  EXPECT_DOUBLE_EQ(rea::model::displayEllipsoid(rod).radii.minCoeff(), 0.005);
}

// Every body with mass carries its ellipsoid on a frame at its centre of mass, in the .osim.
TEST(OsimWriter, BodiesCarryTheirDisplayShape) {
  const Model model = rea::model::loadUrdfFile(source("models/rea_1bjm.urdf"));
  Parsed p;
  parse(rea::model::toOsim(model, model.parameters, {}), p);
  int shaped = 0;
  for (const XMLElement* body : all(p.model, "Body")) {
    const XMLElement* mass = body->FirstChildElement("mass");
    const XMLElement* frame = body->FirstChildElement("components")
                                  ? body->FirstChildElement("components")->FirstChildElement("PhysicalOffsetFrame")
                                  : nullptr;
    if (numbers(mass).at(0) < 1e-6) continue;  // massless stand-ins: no shape
    ASSERT_NE(frame, nullptr) << body->Attribute("name");
    EXPECT_LT((vec3(frame->FirstChildElement("translation")) - vec3(body->FirstChildElement("mass_center"))).norm(),
              1e-15);
    const XMLElement* ell = frame->FirstChildElement("attached_geometry")->FirstChildElement("Ellipsoid");
    ASSERT_NE(ell, nullptr);
    EXPECT_GE(vec3(ell->FirstChildElement("radii")).minCoeff(), 0.005);
    ++shaped;
  }
  const auto massive = std::count_if(model.parameters.bodies.begin(), model.parameters.bodies.end(),
                                     [](const rea::model::BodyInertia<double>& b) { return b.mass > 0.0; });
  EXPECT_EQ(shaped, int(massive)) << "every body with mass";
  EXPECT_GT(shaped, 10);
}

// Names OpenSim's component paths refuse are refused, naming the body, joint or marker; text
// of any bytes (a model name, a comment) still makes well-formed XML.
TEST(OsimWriter, NamesOpenSimRefusesAreRefusedAndAnyBytesMakeWellFormedXml) {
  const Model model = rea::model::loadUrdfFile(source("models/rea_1bjm.urdf"));
  for (const std::string& bad : std::vector<std::string>{"L ASI", "L/ASI", "L*ASI", "L+ASI", "L\\ASI",
                                                         "L\x01"
                                                         "ASI"}) {
    rea::model::MarkerSet set;
    set.source = "m.yaml";
    set.markers.push_back({bad, "pelvis", Vec3<double>::Zero(), "pelvis", false});
    try {
      rea::model::toOsim(model, model.parameters, set);
      ADD_FAILURE() << "marker '" << bad << "' accepted";
    } catch (const rea::model::ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("m.yaml: toOsim: marker"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("OpenSim refuses"), std::string::npos) << e.what();
    }
  }
  Model renamed = model;
  renamed.joints.back().name = "elbow flex";
  EXPECT_THROW(rea::model::toOsim(renamed, renamed.parameters, {}), rea::model::ModelError);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 200; ++trial) {
    std::string junk;
    for (int k = 0; k < 40; ++k) junk += char(byte(rng));
    Model named = model;
    named.name = junk;
    tinyxml2::XMLDocument doc;
    EXPECT_EQ(doc.Parse(rea::model::toOsim(named, named.parameters, {}, junk).c_str()), tinyxml2::XML_SUCCESS) << trial;
    const std::string p = rea::model::xml::printable(junk);
    for (unsigned char c : p) EXPECT_TRUE(c >= 0x20 || c == '\t' || c == '\n' || c == '\r') << trial;
  }
  EXPECT_EQ(rea::model::xml::printable("R.ASIS \xc3\xa9t\xc3\xa9"), "R.ASIS \xc3\xa9t\xc3\xa9");  // UTF-8 kept
  EXPECT_EQ(rea::model::xml::printable("a\xff"
                                       "b\xc3"),
            "a?b?");
}

}  // namespace
