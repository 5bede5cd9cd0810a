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
#include "rea/elim/rollout.hpp"
#include "support/standing_rea.hpp"

namespace {

using rea::elim::DivergenceError;
using rea::elim::IntegratorOptions;
using rea::elim::Rollout;

using rea::test::Standing;

IntegratorOptions cvodes() {
  IntegratorOptions o;
  o.kind = rea::elim::Integrator::Cvodes;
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
  const Rollout cv = rea::elim::rolloutCvodes(s.cl, s.point, s.times, cvodes());
  const Rollout rk4 = rea::elim::rolloutRk4(s.cl, s.point, s.times, 4);
  const Rollout rk8 = rea::elim::rolloutRk4(s.cl, s.point, s.times, 8);
  const Rollout ref = rea::elim::rolloutRk4(s.cl, s.point, s.times, 64);
  ASSERT_EQ(cv.q.rows(), 101);
  ASSERT_EQ(cv.q.cols(), s.cl.n());
  EXPECT_TRUE(cv.q.row(0).transpose() == s.point.q0);
  // The motion is not trivial: it moves well away from the initial pose.
  EXPECT_GT((cv.q.row(100) - cv.q.row(0)).cwiseAbs().maxCoeff(), 0.05);
  const double e4 = qDiff(rk4, ref), e8 = qDiff(rk8, ref);
  std::cout << "RK4 q error: 4 substeps " << e4 << ", 8 substeps " << e8 << ", ratio " << e4 / e8
            << "; CVODES - RK4(8): q " << qDiff(cv, rk8) << ", v " << vDiff(cv, rk8) << "; CVODES - RK4(64): q "
            << qDiff(cv, ref) << ", v " << vDiff(cv, ref) << "; CVODES RHS evaluations " << cv.stages << "\n";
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
  const Rollout cv_tight = rea::elim::rolloutCvodes(s.cl, s.point, s.times, tight);
  std::cout << "CVODES (rtol 1e-12) - RK4(64): q " << qDiff(cv_tight, ref) << ", v " << vDiff(cv_tight, ref) << "\n";
  EXPECT_LT(qDiff(cv_tight, ref), 1e-10);
  EXPECT_LT(vDiff(cv_tight, ref), 1e-9);
}

TEST(ReaCvodes, ResidualLoadStaysAtRoundingLevel) {
  const Standing s;
  const Rollout cv = rea::elim::rolloutCvodes(s.cl, s.point, s.times, cvodes());
  const Rollout rk = rea::elim::rolloutRk4(s.cl, s.point, s.times, 4);
  std::cout << "max residual: CVODES " << cv.max_residual_force << " N, " << cv.max_residual_moment << " N m; RK4 "
            << rk.max_residual_force << " N, " << rk.max_residual_moment << " N m\n";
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
  const Rollout a = rea::elim::rollout(s.cl, s.point, s.times, cvodes());
  const Rollout b = rea::elim::rolloutCvodes(s.cl, s.point, s.times, cvodes());
  EXPECT_EQ(qDiff(a, b), 0.0);
  EXPECT_EQ(a.stages, b.stages);
}

TEST(ReaCvodes, RunawayLoopThrowsDivergenceNamingACoordinate) {
  Standing s;
  s.point.kp.setConstant(-1e6);
  try {
    rea::elim::rolloutCvodes(s.cl, s.point, s.times, cvodes());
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
    rea::elim::rolloutCvodes(s.cl, s.point, s.times, cvodes());
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_EQ(e.dof(), "knee_angle_l");
    EXPECT_EQ(e.time(), 0.0);
  }
}

TEST(ReaCvodes, SolverFailureThrowsDivergenceWithTheFlagName) {
  Standing s(0.5);  // the ground force turns NaN at t = 0.5 s
  try {
    rea::elim::rolloutCvodes(s.cl, s.point, s.times, cvodes());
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
  EXPECT_THROW(rea::elim::rolloutCvodes(s.cl, s.point, late, cvodes()), std::invalid_argument);
}

}  // namespace
