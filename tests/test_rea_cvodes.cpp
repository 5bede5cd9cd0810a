// The CVODES rollout against the RK4 one on the 1BJM model standing on its right foot and
// tracking smooth curves: RK4 converges at fourth order, CVODES agrees with its limit to about
// its tolerance, both keep the pelvis residual at rounding level, and divergence and solver
// failures throw DivergenceError naming a coordinate.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>

#include "rea/model/urdf_loader.hpp"
#include "rea/rea/rollout.hpp"

namespace {

using rea::rea::ClosedLoopModel;
using rea::rea::DesignPoint;
using rea::rea::DivergenceError;
using rea::rea::GroundLoads;
using rea::rea::IntegratorOptions;
using rea::rea::Rollout;

constexpr double kPi = 3.14159265358979323846;

/// The model's weight carried by the right heel, constant over the window; `nan_from` > 0
/// makes the force NaN from that time on.
GroundLoads weightOnRightFoot(const rea::model::Model& model, double nan_from = 0.0) {
  GroundLoads loads;
  loads.times = Eigen::Vector3d(0.0, nan_from > 0 ? nan_from : 0.5, 1.0);
  GroundLoads::Track track;
  track.name = "right";
  track.link = "calcn_r";
  track.body = model.link("calcn_r").body;
  const int samples = int(loads.times.size());
  track.force = Eigen::Matrix3Xd::Zero(3, samples);
  track.force.row(1).setConstant(model.totalMass() * 9.80665);
  if (nan_from > 0) track.force(1, samples - 1) = std::numeric_limits<double>::quiet_NaN();
  track.point = Eigen::Vector3d(0.05, 0.0, 0.08).replicate(1, samples);
  track.torque = Eigen::Matrix3Xd::Zero(3, samples);
  loads.add(track);
  return loads;
}

/// The 1BJM model standing, tracking a few harmonics from its initial state, kp = 100, kv = 20.
struct Standing {
  explicit Standing(double nan_load_from = 0.0)
      : model(rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf")),
        cl(model, weightOnRightFoot(model, nan_load_from)) {
    const int n = cl.n();
    point.q0 = Eigen::VectorXd::Zero(n);
    point.v0 = Eigen::VectorXd::Zero(n);
    set(point.q0, "pelvis_ty", 0.95);
    set(point.q0, "hip_flexion_r", 0.15);
    set(point.q0, "knee_angle_r", -0.2);
    set(point.q0, "ankle_angle_r", 0.05);
    set(point.q0, "lumbar_extension", -0.05);
    set(point.q0, "elbow_flex_l", 0.3);
    set(point.v0, "hip_flexion_l", 0.1);
    set(point.v0, "pelvis_tx", 0.05);
    point.curves.omega = 2.0 * kPi;
    point.curves.q0 = point.q0;
    point.curves.v0 = point.v0;
    point.curves.a = Eigen::MatrixXd::Zero(n, rea::rea::kCurveTerms);
    point.curves.a(index("hip_flexion_r"), 4) = 3.0;    // cos ωt
    point.curves.a(index("knee_angle_r"), 5) = -4.0;    // sin ωt
    point.curves.a(index("lumbar_extension"), 1) = 0.5; // t
    point.curves.a(index("arm_flex_r"), 7) = 2.0;       // sin 2ωt
    point.curves.a(index("pelvis_tx"), 6) = 0.3;        // cos 2ωt
    point.kp = Eigen::VectorXd::Constant(n, 100.0);
    point.kv = Eigen::VectorXd::Constant(n, 20.0);
    point.params = model.parameters;
    times = Eigen::VectorXd::LinSpaced(101, 0.0, 1.0);
  }

  int index(const std::string& joint) const {
    return cl.reduction.reducedIndexOf(model.jointIndex(joint));
  }
  void set(Eigen::VectorXd& x, const std::string& joint, double value) const {
    x[index(joint)] = value;
  }
  bool isCoordinate(const std::string& name) const {
    for (int j = 0; j < cl.n(); ++j)
      if (model.joints[cl.reduction.independent()[j]].name == name) return true;
    return false;
  }

  rea::model::Model model;  // first: cl points at it
  ClosedLoopModel cl;
  DesignPoint point;
  Eigen::VectorXd times;
};

IntegratorOptions cvodes() {
  IntegratorOptions o;
  o.kind = rea::rea::Integrator::Cvodes;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return o;
}

double qDiff(const Rollout& a, const Rollout& b) { return (a.q - b.q).cwiseAbs().maxCoeff(); }
double vDiff(const Rollout& a, const Rollout& b) { return (a.v - b.v).cwiseAbs().maxCoeff(); }

// RK4 with 64 substeps is the reference: its truncation error is 8⁴ times below that of 8
// substeps, about 1e-12 here.
TEST(ReaCvodes, AgreesWithRk4WhichConvergesAtFourthOrder) {
  const Standing s;
  const Rollout cv = rea::rea::rolloutCvodes(s.cl, s.point, s.times, cvodes());
  const Rollout rk4 = rea::rea::rolloutRk4(s.cl, s.point, s.times, 4);
  const Rollout rk8 = rea::rea::rolloutRk4(s.cl, s.point, s.times, 8);
  const Rollout ref = rea::rea::rolloutRk4(s.cl, s.point, s.times, 64);
  ASSERT_EQ(cv.q.rows(), 101);
  ASSERT_EQ(cv.q.cols(), s.cl.n());
  EXPECT_TRUE(cv.q.row(0).transpose() == s.point.q0);
  // The motion is not trivial: it moves well away from the initial pose.
  EXPECT_GT((cv.q.row(100) - cv.q.row(0)).cwiseAbs().maxCoeff(), 0.05);
  const double e4 = qDiff(rk4, ref), e8 = qDiff(rk8, ref);
  std::cout << "RK4 q error: 4 substeps " << e4 << ", 8 substeps " << e8 << ", ratio " << e4 / e8
            << "; CVODES - RK4(8): q " << qDiff(cv, rk8) << ", v " << vDiff(cv, rk8)
            << "; CVODES - RK4(64): q " << qDiff(cv, ref) << ", v " << vDiff(cv, ref)
            << "; CVODES RHS evaluations " << cv.stages << "\n";
  EXPECT_GT(e4 / e8, 13.0);
  EXPECT_LT(e4 / e8, 19.0);
  EXPECT_GT(vDiff(rk4, ref) / vDiff(rk8, ref), 13.0);
  EXPECT_LT(vDiff(rk4, ref) / vDiff(rk8, ref), 19.0);
  EXPECT_LT(qDiff(cv, ref), 3e-9);
  EXPECT_LT(vDiff(cv, ref), 3e-8);
  EXPECT_LT(qDiff(cv, rk8), 1.5e-8);
  // Tighter tolerances close in on the same solution, so the two integrate the same loop.
  IntegratorOptions tight = cvodes();
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  const Rollout cv_tight = rea::rea::rolloutCvodes(s.cl, s.point, s.times, tight);
  std::cout << "CVODES (rtol 1e-12) - RK4(64): q " << qDiff(cv_tight, ref) << ", v "
            << vDiff(cv_tight, ref) << "\n";
  EXPECT_LT(qDiff(cv_tight, ref), 1e-10);
  EXPECT_LT(vDiff(cv_tight, ref), 1e-9);
}

TEST(ReaCvodes, ResidualLoadStaysAtRoundingLevel) {
  const Standing s;
  const Rollout cv = rea::rea::rolloutCvodes(s.cl, s.point, s.times, cvodes());
  const Rollout rk = rea::rea::rolloutRk4(s.cl, s.point, s.times, 4);
  std::cout << "max residual: CVODES " << cv.max_residual_force << " N, "
            << cv.max_residual_moment << " N m; RK4 " << rk.max_residual_force << " N, "
            << rk.max_residual_moment << " N m\n";
  for (const Rollout* r : {&cv, &rk}) {
    EXPECT_LT(r->max_residual_force, 1e-9);
    EXPECT_LT(r->max_residual_moment, 1e-9);
  }
  // Every frame is evaluated on top of CVODES's own evaluations.
  EXPECT_GT(cv.stages, 101);
  EXPECT_EQ(rk.stages, 100 * 4 * 4 + 1);
}

TEST(ReaCvodes, DispatchesOnTheIntegratorKind) {
  const Standing s;
  const Rollout a = rea::rea::rollout(s.cl, s.point, s.times, cvodes());
  const Rollout b = rea::rea::rolloutCvodes(s.cl, s.point, s.times, cvodes());
  EXPECT_EQ(qDiff(a, b), 0.0);
  EXPECT_EQ(a.stages, b.stages);
}

TEST(ReaCvodes, RunawayLoopThrowsDivergenceNamingACoordinate) {
  Standing s;
  s.point.kp.setConstant(-1e6);
  try {
    rea::rea::rolloutCvodes(s.cl, s.point, s.times, cvodes());
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    std::cout << e.what() << "\n";
    EXPECT_TRUE(s.isCoordinate(e.dof())) << e.dof();
    EXPECT_GT(e.time(), 0.0);
    EXPECT_LT(e.time(), 0.2);
    EXPECT_NE(std::string(e.what()).find(e.dof()), std::string::npos);
  }
}

TEST(ReaCvodes, NonFiniteInitialStateThrowsNamingItsCoordinate) {
  Standing s;
  s.set(s.point.q0, "knee_angle_l", std::nan(""));
  try {
    rea::rea::rolloutCvodes(s.cl, s.point, s.times, cvodes());
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_EQ(e.dof(), "knee_angle_l");
    EXPECT_EQ(e.time(), 0.0);
  }
}

TEST(ReaCvodes, SolverFailureThrowsDivergenceWithTheFlagName) {
  Standing s(0.5);  // the ground force turns NaN at t = 0.5 s
  try {
    rea::rea::rolloutCvodes(s.cl, s.point, s.times, cvodes());
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    std::cout << e.what() << "\n";
    EXPECT_NE(std::string(e.what()).find("CV_"), std::string::npos) << e.what();
    EXPECT_TRUE(s.isCoordinate(e.dof())) << e.dof();
    EXPECT_GT(e.time(), 0.45);
    EXPECT_LE(e.time(), 0.5);
  }
}

TEST(ReaCvodes, RefusesFrameTimesNotStartingAtZero) {
  const Standing s;
  const Eigen::VectorXd late = s.times.array() + 0.1;
  EXPECT_THROW(rea::rea::rolloutCvodes(s.cl, s.point, late, cvodes()), std::invalid_argument);
}

}  // namespace
