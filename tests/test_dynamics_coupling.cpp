// Coupled coordinates (URDF <mimic>): the reduced equations of the paper's 2BJM-D model equal the
// 32-DOF 2BJM-I model restricted to q_thoracic = q_lumbar, and equal the Lagrangian of the
// reduced system computed independently from energies by finite differences.
#include <gtest/gtest.h>

#include <random>
#include <regex>

#include "rea/dynamics/algorithms.hpp"
#include "rea/dynamics/coupling.hpp"
#include "rea/model/urdf_loader.hpp"
#include "support/random_urdf.hpp"

namespace {

using rea::MatX;
using rea::Vec3;
using rea::VecX;
using rea::dynamics::CoordinateReduction;
using rea::dynamics::Data;
using rea::model::Model;

const Vec3<double> kGravity(0.0, -9.81, 0.0);
const std::string kModels = std::string(REA_SOURCE_DIR) + "/models/";

double relErr(const MatX<double>& a, const MatX<double>& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// Reduced M and bias of a model with couplings, at reduced state (qr, qdr).
struct Reduced {
  MatX<double> M;
  VecX<double> bias;
};

Reduced reducedDynamics(const Model& m, const VecX<double>& qr, const VecX<double>& qdr) {
  const CoordinateReduction red(m);
  VecX<double> q, qd;
  red.expandPositions(qr, q);
  red.expandVelocities(qdr, qd);
  Data<double> d(m);
  rea::dynamics::massMatrixAndBias(m, m.parameters, d, q, qd, kGravity);
  Reduced out;
  red.reduceMatrix(d.M, out.M);
  red.reduceVector(d.bias, out.bias);
  return out;
}

/// Energies of the full model evaluated along the coupling, as functions of reduced coordinates.
double reducedKinetic(const Model& m, const VecX<double>& qr, const VecX<double>& qdr) {
  const CoordinateReduction red(m);
  VecX<double> q, qd;
  red.expandPositions(qr, q);
  red.expandVelocities(qdr, qd);
  Data<double> d(m);
  return rea::dynamics::kineticEnergy(m, m.parameters, d, q, qd);
}

double reducedPotential(const Model& m, const VecX<double>& qr) {
  const CoordinateReduction red(m);
  VecX<double> q;
  red.expandPositions(qr, q);
  Data<double> d(m);
  rea::dynamics::forwardKinematics(m, m.parameters, d, q);
  return rea::dynamics::potentialEnergy(m, m.parameters, d, kGravity);
}

void expectReducedLagrangian(const Model& m, unsigned seed) {
  const CoordinateReduction red(m);
  const int n = red.nReduced();
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 0.4);
  VecX<double> qr(n), qdr(n);
  for (int i = 0; i < n; ++i) {
    qr[i] = nd(rng);
    qdr[i] = nd(rng);
  }
  const Reduced r = reducedDynamics(m, qr, qdr);
  // M_r is the Hessian of T_r (polarization, exact for a quadratic form).
  MatX<double> H(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const VecX<double> ei = VecX<double>::Unit(n, i), ej = VecX<double>::Unit(n, j);
      H(i, j) = reducedKinetic(m, qr, ei + ej) - reducedKinetic(m, qr, ei) - reducedKinetic(m, qr, ej);
    }
  EXPECT_LT(relErr(r.M, H), 1e-12);
  // bias_r = Ṁ_r q̇_r − ∂T_r/∂q_r + ∂V_r/∂q_r.
  const double h = 1e-6;
  const MatX<double> Mdot =
      (reducedDynamics(m, qr + h * qdr, qdr).M - reducedDynamics(m, qr - h * qdr, qdr).M) / (2 * h);
  VecX<double> dT(n), dV(n);
  for (int k = 0; k < n; ++k) {
    const VecX<double> e = VecX<double>::Unit(n, k) * h;
    dT[k] = (reducedKinetic(m, qr + e, qdr) - reducedKinetic(m, qr - e, qdr)) / (2 * h);
    dV[k] = (reducedPotential(m, qr + e) - reducedPotential(m, qr - e)) / (2 * h);
  }
  EXPECT_LT(relErr(r.bias, Mdot * qdr - dT + dV), 1e-7);
}

TEST(Coupling, TwoBackJointDependentModelHas29IndependentCoordinates) {
  const Model m = rea::model::loadUrdfFile(kModels + "rea_2bjm_d.urdf");
  ASSERT_EQ(m.nv(), 32);
  ASSERT_EQ(m.couplings.size(), 3u);
  const CoordinateReduction red(m);
  EXPECT_EQ(red.nReduced(), 29);
  for (const auto& c : m.couplings) {
    EXPECT_EQ(m.joints[c.dependent].name.rfind("thoracic_", 0), 0u);
    EXPECT_EQ(m.joints[c.independent].name.rfind("lumbar_", 0), 0u);
    EXPECT_EQ(c.multiplier, 1.0);
  }
}

TEST(Coupling, TwoBackJointDependentEqualsIndependentModelWithThoracicHeldToLumbar) {
  const Model dep = rea::model::loadUrdfFile(kModels + "rea_2bjm_d.urdf");
  const Model ind = rea::model::loadUrdfFile(kModels + "rea_2bjm_i.urdf");
  ASSERT_TRUE(ind.couplings.empty());
  const CoordinateReduction red(dep);
  const MatX<double> G = red.matrixG();
  std::mt19937 rng(3);
  std::normal_distribution<double> nd(0.0, 0.4);
  VecX<double> qr(red.nReduced()), qdr(red.nReduced());
  for (int i = 0; i < qr.size(); ++i) {
    qr[i] = nd(rng);
    qdr[i] = nd(rng);
  }
  const Reduced r = reducedDynamics(dep, qr, qdr);
  // The 32-DOF model, loaded from its own file, at the coupled state, reduced by hand: Gᵀ M G.
  VecX<double> q(32), qd(32);
  for (int i = 0; i < 32; ++i) {
    const int k = ind.jointIndex(dep.joints[i].name);
    ASSERT_EQ(k, i);
  }
  red.expandPositions(qr, q);
  red.expandVelocities(qdr, qd);
  Data<double> d(ind);
  rea::dynamics::massMatrixAndBias(ind, ind.parameters, d, q, qd, kGravity);
  EXPECT_LT(relErr(r.M, G.transpose() * d.M * G), 1e-13);
  EXPECT_LT(relErr(r.bias, G.transpose() * d.bias), 1e-13);
}

TEST(Coupling, TwoBackJointDependentEqualsItsReducedLagrangian) {
  expectReducedLagrangian(rea::model::loadUrdfFile(kModels + "rea_2bjm_d.urdf"), 4);
}

TEST(Coupling, GeneralMultiplierAndOffsetEqualTheReducedLagrangian) {
  rea::test::RandomTreeOptions o;
  o.seed = 41;
  o.six_dof_root = true;
  std::string urdf = rea::test::randomTreeUrdf(o);
  // Couple j7 to j2 with a multiplier and an offset.
  urdf = std::regex_replace(urdf, std::regex("(<joint name=\"j7\"[^]*?)</joint>"),
                            "$1<mimic joint=\"j2\" multiplier=\"-0.6\" offset=\"0.25\"/></joint>");
  const Model m = rea::model::loadUrdfString(urdf, "mimic");
  ASSERT_EQ(m.couplings.size(), 1u);
  EXPECT_DOUBLE_EQ(m.couplings[0].multiplier, -0.6);
  EXPECT_DOUBLE_EQ(m.couplings[0].offset, 0.25);
  expectReducedLagrangian(m, 5);
}

}  // namespace
