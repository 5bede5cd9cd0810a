// URDF writer: what toUrdf writes loads back to the same model, with the given parameters.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/model/urdf_writer.hpp"
#include "support/random_urdf.hpp"

namespace {

using rea::Vec3;
using rea::VecX;
using rea::model::Model;
using rea::model::Parameters;

const Vec3<double> kGravity(0.0, -9.81, 0.0);
constexpr double kTol = 1e-12;

std::vector<std::string> shippedAndTestUrdfs() {
  std::vector<std::string> out;
  for (const char* m : {"rea_1bjm.urdf", "rea_2bjm_d.urdf", "rea_2bjm_i.urdf"})
    out.push_back(std::string(REA_SOURCE_DIR) + "/models/" + m);
  for (const auto& e : std::filesystem::directory_iterator(std::string(REA_SOURCE_DIR) + "/tests/urdf"))
    if (e.path().extension() == ".urdf") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<double> flat(const Parameters<double>& p) {
  std::vector<double> x(size_t(p.size()));
  p.toVector(x.data());
  return x;
}

/// Every parameter moved by a few percent (masses and inertias scaled, so they stay physical).
Parameters<double> perturbed(const Model& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Parameters<double> p = m.parameters;
  for (auto& j : p.joints)
    j.set(j.xyz + 0.01 * Vec3<double>(u(rng), u(rng), u(rng)), j.rpy + 0.05 * Vec3<double>(u(rng), u(rng), u(rng)));
  for (auto& b : p.bodies) {
    if (b.mass <= 0) continue;
    rea::Mat3<double> I = b.inertia * (1.0 + 0.05 * u(rng));
    I(0, 1) = I(1, 0) = I(0, 1) + 1e-4 * u(rng);  // stays positive definite
    b.set(b.mass * (1.0 + 0.05 * u(rng)), b.com + 0.01 * Vec3<double>(u(rng), u(rng), u(rng)), I);
  }
  return p;
}

void expectSameStructure(const Model& a, const Model& b, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.coordinateNames(), b.coordinateNames());
  ASSERT_EQ(a.root_link, b.root_link);
  for (int i = 0; i < a.nv(); ++i) {
    const auto &ja = a.joints[i], &jb = b.joints[i];
    EXPECT_EQ(ja.child_link, jb.child_link);
    EXPECT_EQ(ja.parent, jb.parent);
    EXPECT_EQ(ja.type, jb.type);
    EXPECT_EQ(ja.axis_kind, jb.axis_kind);
    EXPECT_LT((ja.axis - jb.axis).norm(), kTol) << ja.name;
    EXPECT_EQ(ja.lower, jb.lower) << ja.name;
    EXPECT_EQ(ja.upper, jb.upper) << ja.name;
  }
  ASSERT_EQ(a.couplings.size(), b.couplings.size());
  for (size_t k = 0; k < a.couplings.size(); ++k) {
    EXPECT_EQ(a.couplings[k].dependent, b.couplings[k].dependent);
    EXPECT_EQ(a.couplings[k].independent, b.couplings[k].independent);
    EXPECT_EQ(a.couplings[k].multiplier, b.couplings[k].multiplier);
    EXPECT_EQ(a.couplings[k].offset, b.couplings[k].offset);
  }
  ASSERT_EQ(a.links.size(), b.links.size());
  for (const auto& [name, fa] : a.links) {
    ASSERT_TRUE(b.links.count(name)) << name;
    const auto& fb = b.links.at(name);
    EXPECT_EQ(fa.body, fb.body) << name;
    EXPECT_LT((fa.pose_in_body.p - fb.pose_in_body.p).norm(), kTol) << name;
    EXPECT_LT((fa.pose_in_body.R - fb.pose_in_body.R).norm(), kTol) << name;
  }
}

void expectSameParameters(const Parameters<double>& a, const Parameters<double>& b) {
  const std::vector<double> xa = flat(a), xb = flat(b);
  ASSERT_EQ(xa.size(), xb.size());
  // Orientations as rotations: rpy near ±π may come back as the same angle 2π apart.
  for (size_t i = 0; i < a.joints.size(); ++i) {
    EXPECT_LT((a.joints[i].xyz - b.joints[i].xyz).norm(), kTol) << "joint " << i;
    EXPECT_LT((a.joints[i].X.R - b.joints[i].X.R).norm(), kTol) << "joint " << i;
  }
  for (size_t k = Parameters<double>::bodyOffsetFor(int(a.joints.size()), 0); k < xa.size(); ++k)
    EXPECT_NEAR(xa[k], xb[k], kTol * std::max(1.0, std::abs(xa[k]))) << "parameter " << k;
}

/// M and bias at random states, model a with parameters pa against model b with its own.
void expectSameDynamics(const Model& a, const Parameters<double>& pa, const Model& b, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 0.7);
  rea::dynamics::Data<double> da(a), db(b);
  for (int trial = 0; trial < 5; ++trial) {
    VecX<double> q(a.nv()), qd(a.nv());
    for (int i = 0; i < a.nv(); ++i) {
      q[i] = nd(rng);
      qd[i] = nd(rng);
    }
    rea::dynamics::massMatrixAndBias(a, pa, da, q, qd, kGravity);
    rea::dynamics::massMatrixAndBias(b, b.parameters, db, q, qd, kGravity);
    const double scale = std::max(1.0, da.M.cwiseAbs().maxCoeff());
    EXPECT_LT((da.M - db.M).cwiseAbs().maxCoeff(), 1e-11 * scale);
    const double bscale = std::max(1.0, da.bias.cwiseAbs().maxCoeff());
    EXPECT_LT((da.bias - db.bias).cwiseAbs().maxCoeff(), 1e-11 * bscale);
  }
}

TEST(UrdfWriter, RoundTripKeepsStructureParametersAndDynamics) {
  const std::vector<std::string> files = shippedAndTestUrdfs();
  ASSERT_GE(files.size(), 9u);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const Model m = rea::model::loadUrdfFile(file);
    const Model back = rea::model::loadUrdfString(rea::model::toUrdf(m, m.parameters), "written");
    expectSameStructure(m, back, "nominal");
    expectSameParameters(m.parameters, back.parameters);
    expectSameDynamics(m, m.parameters, back, 3);
  }
}

TEST(UrdfWriter, WrittenFileCarriesPerturbedParameters) {
  for (const std::string& file : shippedAndTestUrdfs()) {
    SCOPED_TRACE(file);
    const Model m = rea::model::loadUrdfFile(file);
    const Parameters<double> p = perturbed(m, 11);
    const Model back = rea::model::loadUrdfString(rea::model::toUrdf(m, p), "written");
    expectSameStructure(m, back, "perturbed");
    expectSameParameters(p, back.parameters);
    expectSameDynamics(m, p, back, 5);
    // The new numbers are really there: the nominal ones no longer match.
    const std::vector<double> xn = flat(m.parameters), xb = flat(back.parameters);
    double moved = 0;
    for (size_t k = 0; k < xn.size(); ++k) moved = std::max(moved, std::abs(xn[k] - xb[k]));
    EXPECT_GT(moved, 1e-3);
  }
}

TEST(UrdfWriter, RandomTreesRoundTrip) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    rea::test::RandomTreeOptions o;
    o.seed = seed;
    o.six_dof_root = seed % 2 == 0;
    const Model m = rea::model::loadUrdfString(rea::test::RandomUrdf(o).build(), "random");
    const Parameters<double> p = perturbed(m, seed);
    const Model back = rea::model::loadUrdfString(rea::model::toUrdf(m, p), "written");
    expectSameStructure(m, back, "random " + std::to_string(seed));
    expectSameParameters(p, back.parameters);
    expectSameDynamics(m, p, back, seed);
  }
}

TEST(UrdfWriter, CommentIsValidXmlAndNamesAreEscaped) {
  Model m = rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/tests/urdf/prismatic_mix.urdf");
  m.name = "a&b<\"c\">";
  const std::string text = rea::model::toUrdf(m, m.parameters, "calibrated -- by rea->REA & co-");
  // No "--" inside a comment and none before its closing "-->".
  EXPECT_NE(text.find("<!-- calibrated - - by rea->REA & co-  -->"), std::string::npos) << text.substr(0, 200);
  const Model back = rea::model::loadUrdfString(text);
  EXPECT_EQ(back.name, m.name);
  EXPECT_EQ(back.nv(), m.nv());
}

TEST(UrdfWriter, RefusesParametersOfAnotherSize) {
  const Model m = rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf");
  Parameters<double> p = m.parameters;
  p.bodies.pop_back();
  EXPECT_THROW(rea::model::toUrdf(m, p), rea::model::ModelError);
}

TEST(UrdfWriter, RefusesJointsOutOfDepthFirstOrder) {
  const Model m = rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/tests/urdf/branching_tree.urdf");
  ASSERT_GE(m.nv(), 3);
  // A breadth-first model: root -> A (0), root -> B (1), A -> C (2).
  Model bfs = m;
  bfs.joints.resize(3);
  bfs.joints[0].parent = -1;
  bfs.joints[1].parent = -1;
  bfs.joints[2].parent = 0;
  bfs.parameters.joints.resize(3);
  bfs.parameters.bodies.resize(3);
  bfs.couplings.clear();
  EXPECT_THROW(rea::model::toUrdf(bfs, bfs.parameters), rea::model::ModelError);
}

TEST(UrdfWriter, SaveWritesTheTextAtomically) {
  const Model m = rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf");
  const std::string dir = std::string(REA_BINARY_DIR) + "/test_urdf_writer";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/out.urdf";
  rea::model::saveUrdf(m, m.parameters, path, "saved");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), rea::model::toUrdf(m, m.parameters, "saved"));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_EQ(rea::model::loadUrdfFile(path).nv(), m.nv());
}

}  // namespace
