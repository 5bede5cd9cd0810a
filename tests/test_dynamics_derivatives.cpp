// Analytic derivatives of the whole-body force (dynamics/derivatives.hpp) against Jets of the
// recursive Newton–Euler pass and of the composite inertias (both checked against finite
// differences in test_dynamics_jet), on random trees with a six-DOF root and on the shipped
// full-body model; and the identity they rest on: root rows = St · whole-body force.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "rea/dynamics/algorithms.hpp"
#include "rea/dynamics/derivatives.hpp"
#include "rea/model/urdf_loader.hpp"
#include "support/random_urdf.hpp"

namespace {

using rea::Vec3;
using rea::Vec6;
using rea::VecX;
using rea::dynamics::Data;
using Jet = rea::dynamics::Jet8;
using rea::model::Model;

const Vec3<double> kGravity(0.0, -9.81, 0.0);

struct State {
  VecX<double> q, qd, qdd;
  Vec6<double> y;
};

State randomState(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 0.8);
  State s{VecX<double>(n), VecX<double>(n), VecX<double>(n), Vec6<double>()};
  for (int i = 0; i < n; ++i) {
    s.q[i] = nd(rng);
    s.qd[i] = 2.0 * nd(rng);
    s.qdd[i] = 5.0 * nd(rng);
  }
  for (int i = 0; i < 6; ++i) s.y[i] = nd(rng);
  return s;
}

/// ∂F/∂q, ∂F/∂q̇ (6 x 2n) and ∂(A'ᵀy)/∂q (n x n) by Jets, 8 directions per pass.
void jetDerivatives(const Model& model, const State& s, Eigen::MatrixXd& dF, Eigen::MatrixXd& dAty) {
  const int n = model.nv();
  dF.setZero(6, 2 * n);
  dAty.setZero(n, n);
  Data<Jet> d(model);
  const rea::model::Parameters<Jet> params = model.parameters.cast<Jet>();
  for (int d0 = 0; d0 < 2 * n; d0 += 8) {
    VecX<Jet> q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) {
      q[i] = Jet(s.q[i]);
      qd[i] = Jet(s.qd[i]);
      qdd[i] = Jet(s.qdd[i]);
    }
    for (int k = 0; k < 8 && d0 + k < 2 * n; ++k) {
      const int dir = d0 + k;
      if (dir < n)
        q[dir].v[k] = 1.0;
      else
        qd[dir - n].v[k] = 1.0;
    }
    rea::dynamics::inverseDynamics(model, params, d, q, qd, qdd, kGravity, {});
    const std::vector<Vec6<Jet>> f = d.f;  // rootRows below overwrites the forces
    rea::dynamics::rootRows(model, params, d, q, qd, kGravity, {});
    for (int k = 0; k < 8 && d0 + k < 2 * n; ++k) {
      const int dir = d0 + k;
      for (int r = 0; r < 6; ++r) dF(r, dir) = f[0][r].v[k];
      if (dir >= n) continue;
      for (int j = 0; j < n; ++j) {
        const Vec6<Jet> Yy = rea::mulInertia(d.Ycrb[j], Vec6<Jet>(s.y.cast<Jet>()));
        dAty(j, dir) = d.Sw[j].dot(Yy).v[k];
      }
    }
  }
}

double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

void checkModel(const Model& model, unsigned seed) {
  const int n = model.nv();
  const State s = randomState(n, seed);
  Data<double> data(model);
  rea::dynamics::rootRows(model, model.parameters, data, s.q, s.qd, kGravity, {});
  ASSERT_TRUE(rea::dynamics::rootChainIsMassless(data));
  rea::dynamics::WholeBodyForceDerivatives<double> out(n);
  rea::dynamics::wholeBodyForceDerivatives(model, data, s.qd, s.qdd, kGravity, s.y, out);

  // The identity: A q̈ + b = St F, F the subtree force of the first body.
  Eigen::Matrix<double, 6, 6> St;
  for (int j = 0; j < 6; ++j) St.row(j) = data.Sw[j].transpose();
  const Vec6<double> rows = data.root_A * s.qdd + data.root_b;
  EXPECT_LT((rows - St * out.F[0]).norm(), 1e-9 * std::max(1.0, rows.norm()));

  Eigen::MatrixXd dF_jet, dAty_jet;
  jetDerivatives(model, s, dF_jet, dAty_jet);
  Eigen::MatrixXd dF(6, 2 * n);
  dF << out.dF_dq, out.dF_dv;
  EXPECT_LT(relErr(dF, dF_jet), 1e-11) << "whole-body force derivatives";
  EXPECT_LT(relErr(out.dAty_dq, dAty_jet), 1e-11) << "A'ᵀy derivatives";
  // Not trivially zero: the derivatives carry the dynamics.
  EXPECT_GT(dF_jet.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_GT(dAty_jet.cwiseAbs().maxCoeff(), 0.1);
}

TEST(WholeBodyForceDerivatives, EqualJetsOnRandomTrees) {
  for (unsigned seed : {31u, 32u, 33u, 34u}) {
    rea::test::RandomTreeOptions o;
    o.seed = seed;
    o.six_dof_root = true;
    o.joints = 14;
    const Model model = rea::model::loadUrdfString(rea::test::randomTreeUrdf(o), "random");
    SCOPED_TRACE(seed);
    checkModel(model, seed);
  }
}

TEST(WholeBodyForceDerivatives, EqualJetsOnTheFullBodyModel) {
  const Model model = rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf");
  checkModel(model, 7u);
}

// Moving a joint's placement (origin xyz, rpy) displaces its subtree by placementScrew: the
// force and A'ᵀy derivatives for that screw equal Jets seeded on the placement parameters.
TEST(WholeBodyForceDerivatives, PlacementDisplacementsEqualJets) {
  const Model model = rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf");
  const int n = model.nv();
  const State s = randomState(n, 11);
  Data<double> data(model);
  rea::dynamics::rootRows(model, model.parameters, data, s.q, s.qd, kGravity, {});
  rea::dynamics::WholeBodyForceDerivatives<double> wb(n);
  rea::dynamics::wholeBodyForceDerivatives(model, data, s.qd, s.qdd, kGravity, s.y, wb);
  double worst = 0.0, largest = 0.0;
  int checked = 0;
  for (int k = 6; k < n; k += 3) {
    for (int m0 = 0; m0 < 6; m0 += 3) {
      // Jets: directions 0–2 seed parameters m0..m0+2 of joint k.
      rea::model::Parameters<Jet> params = model.parameters.cast<Jet>();
      Vec3<Jet> xyz = params.joints[k].xyz, rpy = params.joints[k].rpy;
      for (int c = 0; c < 3; ++c) (m0 == 0 ? xyz : rpy)[c].v[c] = 1.0;
      params.joints[k].set(xyz, rpy);
      Data<Jet> jd(model);
      const VecX<Jet> q = s.q.cast<Jet>(), qd = s.qd.cast<Jet>(), qdd = s.qdd.cast<Jet>();
      rea::dynamics::inverseDynamics(model, params, jd, q, qd, qdd, kGravity, {});
      const std::vector<Vec6<Jet>> f = jd.f;
      rea::dynamics::rootRows(model, params, jd, q, qd, kGravity, {});
      for (int c = 0; c < 3; ++c) {
        const Vec6<double> xi = rea::dynamics::placementScrew(model, model.parameters, data, k, m0 + c);
        Vec6<double> dF;
        VecX<double> dAty;
        rea::dynamics::subtreeDisplacementDerivatives(model, data, wb, k, xi, s.y, dF, dAty);
        for (int r = 0; r < 6; ++r) {
          worst = std::max(worst, std::abs(dF[r] - f[0][r].v[c]));
          largest = std::max(largest, std::abs(f[0][r].v[c]));
        }
        for (int j = 0; j < n; ++j) {
          const Vec6<Jet> Yy = rea::mulInertia(jd.Ycrb[j], Vec6<Jet>(s.y.cast<Jet>()));
          const double jet = jd.Sw[j].dot(Yy).v[c];
          worst = std::max(worst, std::abs(dAty[j] - jet));
          largest = std::max(largest, std::abs(jet));
        }
        ++checked;
      }
    }
  }
  std::cout << checked << " placement parameters: max |analytic − Jet| " << worst << " (largest derivative " << largest
            << ")\n";
  EXPECT_GT(largest, 1.0);
  EXPECT_LT(worst, 1e-11 * largest);
}

TEST(WholeBodyForceDerivatives, MassiveRootChainIsDetected) {
  rea::test::RandomTreeOptions o;
  o.seed = 5;
  o.six_dof_root = true;
  Model model = rea::model::loadUrdfString(rea::test::randomTreeUrdf(o), "random");
  Data<double> data(model);
  const State s = randomState(model.nv(), 5);
  rea::dynamics::rootRows(model, model.parameters, data, s.q, s.qd, kGravity, {});
  EXPECT_TRUE(rea::dynamics::rootChainIsMassless(data));
  model.parameters.bodies[2].set(1.0, Vec3<double>(0.0, 0.1, 0.0), Eigen::Matrix3d::Identity() * 0.01);
  rea::dynamics::rootRows(model, model.parameters, data, s.q, s.qd, kGravity, {});
  EXPECT_FALSE(rea::dynamics::rootChainIsMassless(data));
}

}  // namespace
