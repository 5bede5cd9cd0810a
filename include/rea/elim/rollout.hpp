// Integration of the REA's closed loop over the trial window (paper Fig. 2) and the forward
// sensitivities of the simulated coordinates with respect to every design variable.
//
// RK4 with `substeps` equal steps per marker-frame interval, so every frame is a step end. The
// sensitivities S = ∂x/∂p are propagated through the same four stages (differentiating the
// discrete map, so they are exact to rounding for the rollout the cost sees):
//   K_c = F_x(x_c) S_c + F_p(x_c),  S_{i+1} = S_i + h/6 (K1 + 2 K2 + 2 K3 + K4),
// with S_c the stage's argument (S_i, S_i + h/2 K1, S_i + h/2 K2, S_i + h K3) and S_0 = [I | 0].
// F_x and the joint-placement columns of F_p come from the analytic whole-body force
// derivatives (dynamics/derivatives.hpp) through Eq. 1's closed-form derivative, the inertial
// columns from the dynamics' linearity in each body's inertia, the curve and gain columns in
// closed form (q̈* is linear in the Eq. 3 coefficients and the projector P of Eq. 1 maps q̈* to
// q̈); Jets through the root rows only for a model whose root chain carries mass. The stages'
// F_x and F_p are computed in parallel over stages, then S is propagated in parallel over
// column blocks.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/elim/closed_loop.hpp"
#include "rea/elim/layout.hpp"

namespace rea::elim {

/// The loop diverged: non-finite or runaway state (|q̇| above 1e3) at `time`, worst in `dof`.
class DivergenceError : public std::runtime_error {
 public:
  DivergenceError(const std::string& message, double time, std::string dof)
      : std::runtime_error(message), time_(time), dof_(std::move(dof)) {}
  double time() const { return time_; }
  const std::string& dof() const { return dof_; }

 private:
  double time_;
  std::string dof_;
};

enum class Integrator { Rk4, Cvodes };

struct IntegratorOptions {
  Integrator kind = Integrator::Rk4;
  int substeps = 2;     ///< RK4 steps per marker-frame interval
  double rtol = 1e-10;  ///< CVODES relative tolerance
  double atol = 1e-12;  ///< CVODES absolute tolerance
  int threads = 2;      ///< sensitivity threads
};

struct Rollout {
  Eigen::VectorXd times;             ///< frame times, s from the window start
  Eigen::MatrixXd q, v;              ///< frames x n, reduced coordinates
  double max_residual_force = 0.0;   ///< N, over every stage and frame
  double max_residual_moment = 0.0;  ///< N·m
  long stages = 0;                   ///< right-hand-side evaluations
};

/// One simulation of the closed loop from the design point's initial state over `frame_times`
/// (the first must be 0). Throws DivergenceError.
Rollout rolloutRk4(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times,
                   int substeps);

/// The same with CVODES (SUNDIALS, Adams–Moulton, tolerances from `options`), reporting the
/// residual load at every right-hand-side evaluation and at every frame.
Rollout rolloutCvodes(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times,
                      const IntegratorOptions& options);

/// Dispatches on options.kind.
Rollout rollout(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times,
                const IntegratorOptions& options);

/// The edges Eq. 1e's estimated loads would choose (NNLS, no schedule) at the RK4 stages of the
/// rollout at `point`, as a schedule (estimated_loads.hpp). Empty without estimated contacts.
EdgeSchedule edgeScheduleOf(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times,
                            int substeps);

/// RK4 rollout at design vector p with sensitivities: `Sq[f]` (n x layout.size()) is
/// ∂q(t_f)/∂p for every frame.
Rollout rolloutRk4WithSensitivities(const ClosedLoopModel& cl, const DesignLayout& layout, const Eigen::VectorXd& p,
                                    const Eigen::VectorXd& frame_times, const IntegratorOptions& options,
                                    std::vector<Eigen::MatrixXd>& Sq);

}  // namespace rea::elim
