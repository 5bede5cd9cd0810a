// Physics checks of the dynamics core on random trees (every joint type, arbitrary axes and
// inertial frames, merged fixed links): each algorithm is compared with an independent
// computation (energy, momentum, finite differences), never with stored numbers.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"
#include "support/random_urdf.hpp"

namespace {

using rea::MatX;
using rea::Vec3;
using rea::Vec6;
using rea::VecX;
using rea::dynamics::Data;
using rea::model::Model;

const Vec3<double> kGravity(0.0, -9.81, 0.0);

Model randomModel(unsigned seed, bool root6, int joints = 14) {
  rea::test::RandomTreeOptions o;
  o.seed = seed;
  o.six_dof_root = root6;
  o.joints = joints;
  return rea::model::loadUrdfString(rea::test::randomTreeUrdf(o), "random");
}

VecX<double> randomVector(int n, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> d(0.0, scale);
  VecX<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

double relErr(const MatX<double>& a, const MatX<double>& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// A test model: a random tree ("random:SEED" or "random:SEED:root6") or a shipped model file.
Model namedModel(const std::string& name) {
  if (name.rfind("random:", 0) == 0)
    return randomModel(unsigned(std::stoul(name.substr(7))), name.find(":root6") != std::string::npos);
  return rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/" + name);
}

class Core : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model = namedModel(GetParam());
    rng.seed(1000 + unsigned(GetParam().size()));
    q = randomVector(model.nv(), rng);
    qd = randomVector(model.nv(), rng);
    qdd = randomVector(model.nv(), rng);
  }
  MatX<double> massMatrix(const VecX<double>& at) {
    Data<double> d(model);
    rea::dynamics::crba(model, model.parameters, d, at);
    return d.M;
  }
  double kinetic(const VecX<double>& at, const VecX<double>& vel) {
    Data<double> d(model);
    return rea::dynamics::kineticEnergy(model, model.parameters, d, at, vel);
  }
  double potential(const VecX<double>& at) {
    Data<double> d(model);
    rea::dynamics::forwardKinematics(model, model.parameters, d, at);
    return rea::dynamics::potentialEnergy(model, model.parameters, d, kGravity);
  }
  Model model;
  std::mt19937 rng;
  VecX<double> q, qd, qdd;
};

TEST_P(Core, MassMatrixIsSymmetricPositiveDefinite) {
  const MatX<double> M = massMatrix(q);
  EXPECT_LT(relErr(M, M.transpose()), 1e-14);
  Eigen::LLT<MatX<double>> llt(M);
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST_P(Core, MassMatrixIsTheHessianOfKineticEnergy) {
  // T is quadratic in q̇, so polarization gives M exactly: M_ij = T(e_i + e_j) − T(e_i) − T(e_j).
  const int n = model.nv();
  MatX<double> H(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const VecX<double> ei = VecX<double>::Unit(n, i), ej = VecX<double>::Unit(n, j);
      H(i, j) = kinetic(q, ei + ej) - kinetic(q, ei) - kinetic(q, ej);
    }
  EXPECT_LT(relErr(massMatrix(q), H), 1e-12);
}

TEST_P(Core, InverseDynamicsIsMassMatrixTimesAccelerationPlusBias) {
  Data<double> d(model);
  rea::dynamics::massMatrixAndBias(model, model.parameters, d, q, qd, kGravity);
  const VecX<double> expected = d.M * qdd + d.bias;
  rea::dynamics::inverseDynamics(model, model.parameters, d, q, qd, qdd, kGravity, {});
  EXPECT_LT(relErr(d.tau, expected), 1e-12);
}

TEST_P(Core, BiasEqualsLagrangianTermsFromFiniteDifferencesOfEnergy) {
  // Lagrange at q̈ = 0: bias = Ṁ q̇ − ∂T/∂q + ∂V/∂q, with Ṁ = Σ_k ∂M/∂q_k q̇_k.
  const int n = model.nv();
  const double h = 1e-6;
  const MatX<double> Mdot = (massMatrix(q + h * qd) - massMatrix(q - h * qd)) / (2 * h);
  VecX<double> dT(n), dV(n);
  for (int k = 0; k < n; ++k) {
    const VecX<double> e = VecX<double>::Unit(n, k) * h;
    dT[k] = (kinetic(q + e, qd) - kinetic(q - e, qd)) / (2 * h);
    dV[k] = (potential(q + e) - potential(q - e)) / (2 * h);
  }
  Data<double> d(model);
  rea::dynamics::bias(model, model.parameters, d, q, qd, kGravity);
  EXPECT_LT(relErr(d.bias, Mdot * qd - dT + dV), 1e-7);
}

TEST_P(Core, PointJacobianMatchesFiniteDifferences) {
  const int body = model.nv() - 1;
  const Vec3<double> local(0.1, -0.2, 0.05);
  Data<double> d(model);
  rea::dynamics::forwardKinematics(model, model.parameters, d, q);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J;
  rea::dynamics::pointJacobian(model, d, body, rea::dynamics::pointPosition(d, body, local), J);
  const double h = 1e-7;
  for (int k = 0; k < model.nv(); ++k) {
    const VecX<double> e = VecX<double>::Unit(model.nv(), k) * h;
    rea::dynamics::forwardKinematics(model, model.parameters, d, q + e);
    const Vec3<double> plus = rea::dynamics::pointPosition(d, body, local);
    rea::dynamics::forwardKinematics(model, model.parameters, d, q - e);
    const Vec3<double> minus = rea::dynamics::pointPosition(d, body, local);
    EXPECT_LT((J.col(k) - (plus - minus) / (2 * h)).norm(), 1e-7) << "column " << k;
  }
}

TEST_P(Core, ExternalWrenchMapsThroughTheJacobianTranspose) {
  // A force at a point does work f·(J q̇); a free moment does work m·ω.
  const int body = model.nv() - 1;
  rea::dynamics::ExternalWrench<double> w;
  w.body = body;
  w.force = Vec3<double>(3.0, -40.0, 7.0);
  w.moment = Vec3<double>(0.5, 1.5, -2.0);
  Data<double> d(model);
  rea::dynamics::forwardKinematics(model, model.parameters, d, q);
  w.point = rea::dynamics::pointPosition(d, body, Vec3<double>(0.02, 0.1, -0.3));
  rea::dynamics::externalGeneralizedForces(model, d, {w});
  Eigen::Matrix<double, 3, Eigen::Dynamic> J;
  rea::dynamics::pointJacobian(model, d, body, w.point, J);
  VecX<double> expected = J.transpose() * w.force;
  for (int j = body; j >= 0; j = model.joints[j].parent)
    expected[j] += d.Sw[j].head<3>().dot(w.moment);  // angular Jacobian column
  EXPECT_LT(relErr(d.Q_ext, expected), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, Core,
                         ::testing::Values("random:1", "random:2", "random:3:root6", "random:4:root6",
                                           "random:5:root6"));
INSTANTIATE_TEST_SUITE_P(FullBodyModels, Core,
                         ::testing::Values("models/rea_1bjm.urdf", "models/rea_2bjm_d.urdf", "models/rea_2bjm_i.urdf"));

/// Classical RK4 on q̈ = M⁻¹(−bias): the state is [q; q̇].
void rk4Step(const Model& model, Data<double>& d, VecX<double>& q, VecX<double>& qd, double dt, const Vec3<double>& g) {
  auto accel = [&](const VecX<double>& qq, const VecX<double>& vv) {
    rea::dynamics::massMatrixAndBias(model, model.parameters, d, qq, vv, g);
    return VecX<double>(d.M.llt().solve(-d.bias));
  };
  const VecX<double> k1v = accel(q, qd), k1q = qd;
  const VecX<double> k2v = accel(q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v), k2q = qd + 0.5 * dt * k1v;
  const VecX<double> k3v = accel(q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v), k3q = qd + 0.5 * dt * k2v;
  const VecX<double> k4v = accel(q + dt * k3q, qd + dt * k3v), k4q = qd + dt * k3v;
  q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
  qd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

TEST(Conservation, EnergyIsConservedInFreeFallUnderGravity) {
  const Model model = randomModel(7, true, 8);
  Data<double> d(model);
  std::mt19937 rng(7);
  VecX<double> q = randomVector(model.nv(), rng, 0.3), qd = randomVector(model.nv(), rng, 0.5);
  auto energy = [&] {
    const double T = rea::dynamics::kineticEnergy(model, model.parameters, d, q, qd);
    return T + rea::dynamics::potentialEnergy(model, model.parameters, d, kGravity);
  };
  const double E0 = energy();
  double drift = 0.0;
  for (int step = 0; step < 500; ++step) {
    rk4Step(model, d, q, qd, 1e-3, kGravity);
    drift = std::max(drift, std::abs(energy() - E0));
  }
  // Free fall gains ~ m g² t²/2 of kinetic energy: conserving the sum is a real check.
  EXPECT_LT(drift, 1e-6 * (std::abs(E0) + model.totalMass() * 9.81 * 9.81 * 0.125));
}

TEST(Conservation, MomentumIsConservedWithoutGravity) {
  const Model model = randomModel(8, true, 8);
  Data<double> d(model);
  std::mt19937 rng(8);
  VecX<double> q = randomVector(model.nv(), rng, 0.3), qd = randomVector(model.nv(), rng, 0.5);
  const Vec3<double> zero = Vec3<double>::Zero();
  const Vec6<double> h0 = rea::dynamics::momentum(model, model.parameters, d, q, qd);
  double drift = 0.0;
  for (int step = 0; step < 500; ++step) {
    rk4Step(model, d, q, qd, 1e-3, zero);
    drift = std::max(drift, (rea::dynamics::momentum(model, model.parameters, d, q, qd) - h0).norm());
  }
  EXPECT_GT(h0.norm(), 1.0);
  EXPECT_LT(drift, 1e-7 * h0.norm());
}

TEST(RootRows, EqualTheWholeBodyNewtonEulerBalance) {
  // Root residual wrench = dh/dt − gravity wrench − external wrenches, with dh/dt from central
  // differences of the momentum along q(t) = q + t q̇ + t²/2 q̈.
  unsigned seed = 10;
  for (const std::string name :
       {"random:11:root6", "random:12:root6", "random:13:root6", "models/rea_1bjm.urdf", "models/rea_2bjm_i.urdf"}) {
    const Model model = namedModel(name);
    ASSERT_TRUE(model.hasSixDofRoot()) << name;
    std::mt19937 rng(++seed);
    const int n = model.nv();
    const VecX<double> q = randomVector(n, rng, 0.5), qd = randomVector(n, rng), qdd = randomVector(n, rng);
    Data<double> d(model);
    rea::dynamics::forwardKinematics(model, model.parameters, d, q);
    // Ground reactions under the feet for the full-body models, on leaf bodies otherwise.
    const bool feet = model.links.count("calcn_r") > 0;
    std::vector<rea::dynamics::ExternalWrench<double>> ext(2);
    ext[0].body = feet ? model.link("calcn_r").body : n - 1;
    ext[0].force = Vec3<double>(10, 300, -20);
    ext[0].point = rea::dynamics::pointPosition(d, ext[0].body, Vec3<double>(0.1, -0.05, 0.02));
    ext[0].moment = Vec3<double>(0, 4, 1);
    ext[1].body = feet ? model.link("calcn_l").body : n - 3;
    ext[1].force = Vec3<double>(-5, 200, 15);
    ext[1].point = rea::dynamics::pointPosition(d, ext[1].body, Vec3<double>(0.0, 0.0, 0.1));

    rea::dynamics::rootRows(model, model.parameters, d, q, qd, kGravity, ext);
    const Vec6<double> residual = d.root_A * qdd + d.root_b;
    const Vec6<double> W = rea::dynamics::rootWrench(d, residual);

    const double h = 1e-5;
    auto hAt = [&](double t) {
      return rea::dynamics::momentum(model, model.parameters, d, q + t * qd + 0.5 * t * t * qdd, qd + t * qdd);
    };
    const Vec6<double> hdot = (hAt(h) - hAt(-h)) / (2 * h);
    rea::dynamics::forwardKinematics(model, model.parameters, d, q);
    const double m = model.totalMass();
    const Vec3<double> c = rea::dynamics::centerOfMass(model, model.parameters, d);
    Vec6<double> applied;
    applied << c.cross(m * kGravity), m * kGravity;
    for (const auto& w : ext) {
      applied.head<3>() += w.moment + w.point.cross(w.force);
      applied.tail<3>() += w.force;
    }
    EXPECT_LT((W - (hdot - applied)).norm(), 1e-6 * hdot.norm()) << name;
    // And the rows are the first six rows of the full equations of motion.
    rea::dynamics::inverseDynamics(model, model.parameters, d, q, qd, qdd, kGravity, ext);
    EXPECT_LT((residual - d.tau.head<6>()).norm(), 1e-10 * d.tau.head<6>().norm());
  }
}

}  // namespace
