// Internal to the rollouts (RK4 in rollout.cpp, CVODES in rollout_cvodes.cpp): the double
// right-hand side of the closed loop with its residual bookkeeping, and the divergence check.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "rea/elim/closed_loop.hpp"
#include "rea/elim/layout.hpp"
#include "rea/elim/rollout.hpp"

namespace rea::elim::detail {

constexpr double kRunawayVelocity = 1e3;  // rad/s or m/s: no human motion comes near it

inline std::string reducedName(const ClosedLoopModel& cl, int j) {
  return cl.model->joints[cl.reduction.independent()[j]].name;
}

/// The coordinate with a non-finite value (first one) or else the largest |q̇|, which goes to
/// `worst_v` (infinity for non-finite).
inline int worstCoordinate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double* worst_v) {
  int worst = -1;
  *worst_v = 0.0;
  for (int j = 0; j < int(q.size()); ++j) {
    if (!std::isfinite(q[j]) || !std::isfinite(v[j])) {
      *worst_v = INFINITY;
      return j;
    }
    if (std::abs(v[j]) > *worst_v) {
      *worst_v = std::abs(v[j]);
      worst = j;
    }
  }
  return std::max(worst, 0);
}

/// Throws DivergenceError when the state at t is non-finite or runaway.
inline void checkState(const ClosedLoopModel& cl, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  double worst_v = 0.0;
  const int worst = worstCoordinate(q, v, &worst_v);
  if (worst_v <= kRunawayVelocity) return;
  std::ostringstream m;
  m.precision(4);
  m << "the closed loop diverged at t = " << t << " s of the window: coordinate " << reducedName(cl, worst) << " has "
    << (std::isfinite(worst_v) ? "velocity " + std::to_string(worst_v) : "a non-finite value");
  throw DivergenceError(m.str(), t, reducedName(cl, worst));
}

/// The double right-hand side with the residual-load bookkeeping every evaluation does.
class Rhs {
 public:
  Rhs(const ClosedLoopModel& cl, const DesignPoint& point)
      : cl_(cl), point_(point), work_(cl), ref_(cl.n(), point.curves.terms()), qdd_(cl.n()) {}
  const Eigen::VectorXd& operator()(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    point_.curves.evaluate(t, ref_);
    closedLoopAcceleration<double>(cl_, point_.params, t, q, v, ref_, point_.kp, point_.kv, work_, qdd_);
    double f = 0, m = 0;
    residualLoad(work_, qdd_, &f, &m);
    max_force = std::max(max_force, std::isfinite(f) ? f : INFINITY);
    max_moment = std::max(max_moment, std::isfinite(m) ? m : INFINITY);
    ++evaluations;
    return qdd_;
  }
  double max_force = 0.0, max_moment = 0.0;
  long evaluations = 0;

 private:
  const ClosedLoopModel& cl_;
  const DesignPoint& point_;
  ClosedLoopWork<double> work_;
  CurvePoint ref_;
  Eigen::VectorXd qdd_;
};

}  // namespace rea::elim::detail
