// Residual elimination (paper Eq. 1) in the closed loop: at random states of the 1BJM and
// 2BJM-D models with ground reactions on both feet, the accelerations closedLoopAcceleration
// returns satisfy the six root rows to rounding, the change from the desired accelerations
// (Eq. 2) is the minimum-norm one (pseudo-inverse from a complete orthogonal decomposition,
// range of Aᵀ from an SVD), the root rows are those of the dynamics module, and the null-space
// projector is the orthogonal projector onto null(A).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>

#include <cmath>
#include <iostream>
#include <random>
#include <string>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/elim/closed_loop.hpp"
#include "rea/elim/elimination.hpp"
#include "rea/elim/feedback.hpp"

namespace {

namespace R = rea::elim;
namespace dyn = rea::dynamics;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using rea::Vec6;

const std::string kModels = std::string(REA_SOURCE_DIR) + "/models/";

/// Both feet loaded, loads changing over [0, 0.2] s (three samples, linear in between).
R::GroundLoads twoFeet(const rea::model::Model& model) {
  R::GroundLoads loads;
  loads.times = Eigen::Vector3d(0.0, 0.1, 0.2);
  const char* links[2] = {"calcn_r", "calcn_l"};
  const char* names[2] = {"right", "left"};
  for (int i = 0; i < 2; ++i) {
    R::GroundLoads::Track tr;
    tr.name = names[i];
    tr.link = links[i];
    tr.body = model.link(links[i]).body;
    const double s = i == 0 ? 1.0 : -1.0;
    tr.force.resize(3, 3);
    tr.force << 40 * s, 25, -15 * s, 520 - 200 * i, 380, 240 + 150 * i, 12 * s, -8, 20 * s;
    tr.point.resize(3, 3);
    tr.point << 0.10, 0.14, 0.18, 0.0, 0.0, 0.0, 0.09 * s, 0.095 * s, 0.1 * s;
    tr.torque = MatrixXd::Zero(3, 3);
    tr.torque.row(1) << 1.5 * s, -2.0, 0.5 * s;
    loads.add(tr);
  }
  return loads;
}

struct RandomState {
  double t;
  VectorXd q, v;  // reduced
  R::CurvePoint ref;
  VectorXd kp, kv;
};

RandomState randomState(const R::ClosedLoopModel& cl, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = cl.n();
  RandomState s;
  s.t = 0.1 + 0.1 * u(rng);
  s.q.resize(n);
  s.v.resize(n);
  for (int j = 0; j < n; ++j) {
    s.q[j] = j == 1 ? 0.9 + 0.1 * u(rng) : j < 3 ? 0.3 * u(rng) : j < 6 ? 0.4 * u(rng) : 0.8 * u(rng);
    s.v[j] = 1.5 * u(rng);
  }
  s.ref.q = s.q + VectorXd::NullaryExpr(n, [&] { return 0.05 * u(rng); });
  s.ref.v = s.v + VectorXd::NullaryExpr(n, [&] { return 0.3 * u(rng); });
  s.ref.a = VectorXd::NullaryExpr(n, [&] { return 10.0 * u(rng); });
  s.kp = VectorXd::NullaryExpr(n, [&] { return 10.0 + 990.0 * (0.5 + 0.5 * u(rng)); });
  s.kv = s.kp.unaryExpr([](double k) { return R::criticalVelocityGain(k); });
  return s;
}

/// q̈* of Eq. 2, written out here.
VectorXd desired(const RandomState& s) {
  return s.ref.a + s.kv.cwiseProduct(s.ref.v - s.v) + s.kp.cwiseProduct(s.ref.q - s.q);
}

double maxAbs(const MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

TEST(ReaGroundLoads, InterpolatesLinearlyAndClamps) {
  const rea::model::Model model = rea::model::loadUrdfFile(kModels + "rea_1bjm.urdf");
  const R::GroundLoads loads = twoFeet(model);
  dyn::Wrenches<double> w(2);
  loads.at(0.025, w);
  for (int i = 0; i < 2; ++i) {
    const R::GroundLoads::Track& tr = loads.tracks[i];
    EXPECT_EQ(w[i].body, tr.body);
    EXPECT_LT((w[i].force - (0.75 * tr.force.col(0) + 0.25 * tr.force.col(1))).norm(), 1e-12);
    // Applied at the origin with the interpolated moment about it (p × f + τ at the samples).
    EXPECT_EQ(w[i].point, Eigen::Vector3d::Zero());
    auto m0 = [&](int s) {
      return Eigen::Vector3d(Eigen::Vector3d(tr.point.col(s)).cross(Eigen::Vector3d(tr.force.col(s))) +
                             tr.torque.col(s));
    };
    EXPECT_LT((w[i].moment - (0.75 * m0(0) + 0.25 * m0(1))).norm(), 1e-12);
    EXPECT_LT((loads.pointAt(0.025, i) - (0.75 * tr.point.col(0) + 0.25 * tr.point.col(1))).norm(), 1e-15);
  }
  loads.at(0.17, w);
  EXPECT_LT((w[1].force - (0.3 * loads.tracks[1].force.col(1) + 0.7 * loads.tracks[1].force.col(2))).norm(), 1e-12);
  loads.at(-0.5, w);
  EXPECT_EQ(w[0].force, Eigen::Vector3d(loads.tracks[0].force.col(0)));
  loads.at(3.0, w);
  EXPECT_EQ(w[1].force, Eigen::Vector3d(loads.tracks[1].force.col(2)));
}

// 1BJM (no couplings, so reduced = full coordinates).
TEST(ReaElimination, RootRowsSatisfiedWithMinimumNormChange1bjm) {
  const rea::model::Model model = rea::model::loadUrdfFile(kModels + "rea_1bjm.urdf");
  const R::ClosedLoopModel cl(model, twoFeet(model));
  ASSERT_EQ(cl.n(), model.nv());
  const int n = cl.n();
  R::ClosedLoopWork<double> work(cl);
  dyn::Data<double> ref_data(model);
  dyn::Wrenches<double> wrenches(2);
  std::mt19937 rng(2015);
  double worst_abs = 0, worst_rel = 0, worst_load = 0, worst_pinv = 0, worst_range = 0;
  double worst_rows = 0, smallest_star_load = 1e300;
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const RandomState s = randomState(cl, rng);
    VectorXd qdd(n);
    R::closedLoopAcceleration<double>(cl, model.parameters, s.t, s.q, s.v, s.ref, s.kp, s.kv, work, qdd);
    const MatrixXd A = work.A;
    const Vec6<double> b = work.b;

    // The root rows are the dynamics module's: A = M[0:6, :], b = bias[0:6] − Q_ext[0:6].
    cl.loads.at(s.t, wrenches);
    dyn::massMatrixAndBias(model, model.parameters, ref_data, s.q, s.v, cl.gravity);
    dyn::externalGeneralizedForces(model, ref_data, wrenches);
    const double rows =
        std::max(maxAbs(A - ref_data.M.topRows(6)), maxAbs(b - (ref_data.bias.head(6) - ref_data.Q_ext.head(6))));
    EXPECT_LT(rows, 1e-10 * (1 + maxAbs(ref_data.M)));
    worst_rows = std::max(worst_rows, rows);
    EXPECT_GT(ref_data.Q_ext.head(6).norm(), 100.0);  // the loads do act

    // A q̈ + b = 0 to rounding, absolutely and relative to |b|.
    const double res = (A * qdd + b).cwiseAbs().maxCoeff();
    EXPECT_LT(res, 1e-9);
    EXPECT_LT(res, 1e-12 * b.cwiseAbs().maxCoeff());
    worst_abs = std::max(worst_abs, res);
    worst_rel = std::max(worst_rel, res / b.cwiseAbs().maxCoeff());
    double force = -1, moment = -1;
    R::residualLoad(work, qdd, &force, &moment);
    EXPECT_LT(force, 1e-9);
    EXPECT_LT(moment, 1e-9);
    EXPECT_GE(force, 0.0);
    worst_load = std::max({worst_load, force, moment});

    // residualLoad is the root wrench of A q̈ + b: at q̈* (before elimination) it is large.
    const VectorXd star = desired(s);
    const Vec6<double> r_star = A * star + b;
    const Vec6<double> w_star = dyn::rootWrench(work.data, r_star);
    double f_star = 0, m_star = 0;
    R::residualLoad(work, star, &f_star, &m_star);
    EXPECT_NEAR(f_star, w_star.tail<3>().norm(), 1e-9 * (1 + f_star));
    EXPECT_NEAR(m_star, w_star.head<3>().norm(), 1e-9 * (1 + m_star));
    smallest_star_load = std::min(smallest_star_load, f_star);

    // δq̈ = −A⁺(A q̈* + b), the pseudo-inverse (minimum-norm) solution.
    const VectorXd delta = qdd - star;
    const MatrixXd Apinv = A.completeOrthogonalDecomposition().pseudoInverse();
    const VectorXd delta_ref = -Apinv * r_star;
    const double e_pinv = (delta - delta_ref).norm() / delta_ref.norm();
    EXPECT_LT(e_pinv, 1e-10);
    worst_pinv = std::max(worst_pinv, e_pinv);
    // ... which lies in the range of Aᵀ: V Vᵀ δ = δ with V the right singular vectors.
    const Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeThinV);
    ASSERT_EQ(svd.rank(), 6);
    const MatrixXd V = svd.matrixV();
    const double e_range = (delta - V * (V.transpose() * delta)).norm() / delta.norm();
    EXPECT_LT(e_range, 1e-12);
    worst_range = std::max(worst_range, e_range);
    // ... and equals −Aᵀ y with the multiplier the loop keeps.
    EXPECT_LT((delta + A.transpose() * work.y).norm(), 1e-12 * delta.norm());

    // Eliminating again changes nothing (q̈ already satisfies the root rows).
    VectorXd again = qdd;
    R::eliminateResiduals<double>(work.A, work.b, again);
    EXPECT_LT((again - qdd).cwiseAbs().maxCoeff(), 1e-12 * (1 + qdd.cwiseAbs().maxCoeff()));

    // The projector: symmetric, idempotent, A P = 0, rank n − 6, equal to I − V Vᵀ.
    MatrixXd P;
    R::rootNullProjector(work.A, P);
    ASSERT_EQ(P.rows(), n);
    ASSERT_EQ(P.cols(), n);
    EXPECT_LT(maxAbs(P - P.transpose()), 1e-14);
    EXPECT_LT(maxAbs(P * P - P), 1e-12);
    EXPECT_LT(maxAbs(A * P), 1e-12 * maxAbs(A));
    EXPECT_NEAR(P.trace(), n - 6.0, 1e-12);
    EXPECT_LT(maxAbs(P - (MatrixXd::Identity(n, n) - V * V.transpose())), 1e-12);
    // q̈ = P q̈* − A⁺ b (the decomposition the sensitivities use).
    EXPECT_LT((qdd - (P * star - Apinv * b)).norm(), 1e-10 * qdd.norm());
  }
  std::cout << "1BJM, 20 random states: |A q̈ + b| max " << worst_abs << " (relative to |b| " << worst_rel
            << "), residual load max " << worst_load << " N / N m, δq̈ vs pinv " << worst_pinv << ", outside range(Aᵀ) "
            << worst_range << ", root rows vs dynamics " << worst_rows
            << "; smallest residual force before elimination " << smallest_star_load << " N\n";
  EXPECT_GT(smallest_star_load, 1.0);  // the states are not trivially balanced
}

// The Jet instantiation computes the same accelerations (values) as the double one.
TEST(ReaElimination, JetAccelerationsEqualDoubleOnes) {
  const rea::model::Model model = rea::model::loadUrdfFile(kModels + "rea_1bjm.urdf");
  const R::ClosedLoopModel cl(model, twoFeet(model));
  const int n = cl.n();
  std::mt19937 rng(5);
  const RandomState s = randomState(cl, rng);
  R::ClosedLoopWork<double> work(cl);
  R::ClosedLoopWork<R::Jet8> jwork(cl);
  VectorXd qdd(n);
  R::closedLoopAcceleration<double>(cl, model.parameters, s.t, s.q, s.v, s.ref, s.kp, s.kv, work, qdd);
  const rea::model::Parameters<R::Jet8> jp = model.parameters.cast<R::Jet8>();
  rea::VecX<R::Jet8> jq = s.q.cast<R::Jet8>(), jv = s.v.cast<R::Jet8>(), jqdd(n);
  R::closedLoopAcceleration<R::Jet8>(cl, jp, s.t, jq, jv, s.ref, s.kp, s.kv, jwork, jqdd);
  for (int j = 0; j < n; ++j) {
    EXPECT_NEAR(jqdd[j].a, qdd[j], 1e-11 * (1 + std::abs(qdd[j])));
    EXPECT_EQ(jqdd[j].v.cwiseAbs().maxCoeff(), 0.0);  // nothing seeded
  }
}

// 2BJM-D: the thoracic joints follow the lumbar ones (q = G q_r). The reduced root rows are
// A G, and the full-coordinate accelerations G q̈_r satisfy the full model's six root rows.
TEST(ReaElimination, CoupledModelSatisfiesFullRootRows2bjmD) {
  const rea::model::Model model = rea::model::loadUrdfFile(kModels + "rea_2bjm_d.urdf");
  const R::ClosedLoopModel cl(model, twoFeet(model));
  ASSERT_EQ(model.couplings.size(), 3u);
  ASSERT_EQ(cl.n(), model.nv() - 3);
  const int n = cl.n();
  const MatrixXd G = cl.reduction.matrixG();
  R::ClosedLoopWork<double> work(cl);
  dyn::Data<double> full(model);
  dyn::Wrenches<double> wrenches(2);
  std::mt19937 rng(99);
  double worst = 0, worst_pinv = 0;
  for (int trial = 0; trial < 12; ++trial) {
    SCOPED_TRACE("state " + std::to_string(trial));
    const RandomState s = randomState(cl, rng);
    VectorXd qdd(n);
    R::closedLoopAcceleration<double>(cl, model.parameters, s.t, s.q, s.v, s.ref, s.kp, s.kv, work, qdd);
    VectorXd q_full, v_full;
    cl.reduction.expandPositions(s.q, q_full);
    cl.reduction.expandVelocities(s.v, v_full);
    cl.loads.at(s.t, wrenches);
    dyn::rootRows(model, model.parameters, full, q_full, v_full, cl.gravity, wrenches);
    const MatrixXd A_full = full.root_A;
    const Vec6<double> b_full = full.root_b;
    EXPECT_LT(maxAbs(work.A - A_full * G), 1e-12 * maxAbs(A_full));
    EXPECT_LT(maxAbs(work.b - b_full), 1e-12 * maxAbs(b_full));
    const VectorXd qdd_full = G * qdd;
    const double res = (A_full * qdd_full + b_full).cwiseAbs().maxCoeff();
    EXPECT_LT(res, 1e-9);
    EXPECT_LT(res, 1e-12 * b_full.cwiseAbs().maxCoeff());
    worst = std::max(worst, res);
    // Coupled coordinates move together.
    for (const rea::model::Coupling& c : model.couplings)
      EXPECT_DOUBLE_EQ(qdd_full[c.dependent], c.multiplier * qdd_full[c.independent]);
    double force = 0, moment = 0;
    R::residualLoad(work, qdd, &force, &moment);
    EXPECT_LT(force, 1e-9);
    EXPECT_LT(moment, 1e-9);
    // Minimum norm in the reduced coordinates.
    const VectorXd star = desired(s);
    const MatrixXd Ar = work.A;
    const VectorXd delta_ref = -Ar.completeOrthogonalDecomposition().pseudoInverse() * (Ar * star + work.b);
    const double e = (qdd - star - delta_ref).norm() / delta_ref.norm();
    EXPECT_LT(e, 1e-10);
    worst_pinv = std::max(worst_pinv, e);
    MatrixXd P;
    R::rootNullProjector(work.A, P);
    EXPECT_LT(maxAbs(P * P - P), 1e-12);
    EXPECT_LT(maxAbs(Ar * P), 1e-12 * maxAbs(Ar));
    EXPECT_LT(maxAbs(P - P.transpose()), 1e-14);
  }
  std::cout << "2BJM-D, 12 random states: full root rows |A G q̈_r + b| max " << worst << ", δq̈ vs pinv " << worst_pinv
            << "\n";
}

}  // namespace
