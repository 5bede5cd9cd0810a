// The REA's optimization problem: weighted marker distance errors over the window, near-
// periodicity and parameter deviation (paper, Methods), its exact Jacobian from the RK4
// sensitivities, and the solve with Ceres.
//
// Residuals, in order:
//   markers      √w_m (x_model − x_measured) per frame, tracked marker (w_m > 0) and axis, m;
//                zero (and a zero Jacobian row) where the marker is missing
//   periodicity  per rotational coordinate: √w_per · (d − tol · sign d) where |d| > tol,
//                d = q(T) − q(0), tol = 5° (paper: "within five degrees"), else 0
//   parameters   Mod 4: √w_dev · (π − π0) / half-width of the bound, per model parameter
//   gains        Mod 3: √w_gain · ln(kp / kp0), per gain group (cost.gain_deviation > 0)
//   limits       √w_lim · (q − q_limit) per frame and limited coordinate beyond its limit, else 0
//
// Ceres sees a compressed problem with the same Levenberg–Marquardt steps: the normal
// equations H = JᵀJ and g = Jᵀr are formed here (frame by frame from the sensitivities, never
// storing J), H = RᵀR, and the cost function returns r̃ = R⁻ᵀ g with Jacobian R plus one
// residual e = √(‖r‖² − ‖r̃‖²) with a zero Jacobian row, so ½(‖r̃‖² + e²) = ½‖r‖² and
// ½‖r̃ + RΔ‖² + ½e² = ½‖r + JΔ‖² for every step Δ. Cost-only evaluations return r̃ = 0, e = ‖r‖.
#pragma once

#include <functional>
#include <string>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "rea/io/marker_table.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/elim/closed_loop.hpp"
#include "rea/elim/layout.hpp"
#include "rea/elim/marker_weighting.hpp"
#include "rea/elim/rollout.hpp"

namespace rea::elim {

struct CostWeights {
  double periodicity = 1.0;                               ///< w_per, per rad²
  double periodicity_tolerance_rad = 5.0 * M_PI / 180.0;  ///< paper: within five degrees
  double parameter_deviation = 1e-3;                      ///< w_dev
  /// w_gain, per gain: √w_gain · ln(kp / kp_initial) (not in the paper). Gains act only
  /// through model error: at the true model any gains track exactly, so this term leaves
  /// that optimum where it is, and keeps Mod 3's gains from wandering over decades where
  /// the markers barely see them (README, the REA's solve).
  double gain_deviation = 1e-4;
  /// w_lim, per rad² (m² for a translation): √w_lim · (q − limit) per frame and coordinate beyond
  /// the model's joint limits (URDF <limit>), a soft bound keeping the motion one a body makes
  /// (not in the paper; 0: off).
  double joint_limits = 10.0;
};

class ReaProblem {
 public:
  /// `measured` holds the window's marker frames (model frame, metres) at `frame_times`
  /// (seconds from the window start, the first 0).
  ReaProblem(const ClosedLoopModel& cl, const DesignLayout& layout, std::vector<TrackedMarker> markers,
             const io::MarkerTable& measured, Eigen::VectorXd frame_times, IntegratorOptions integrator,
             CostWeights weights);

  int numResiduals() const { return rows_markers_ + rows_periodicity_ + rows_parameters_ + rows_gains_ + rows_limits_; }
  /// The frames the cost and its rollouts cover: the first `frames` of the window (a growing
  /// horizon, the solve's continuation over the window: shorter rollouts drift less), or all.
  /// Periodicity counts only over the whole window.
  void setHorizon(int frames) const;
  int horizon() const { return horizon_; }
  int numMarkerResiduals() const { return rows_markers_; }
  const DesignLayout& layout() const { return layout_; }
  const std::vector<TrackedMarker>& markers() const { return markers_; }
  const Eigen::VectorXd& frameTimes() const { return times_; }
  const ClosedLoopModel& closedLoop() const { return cl_; }
  const IntegratorOptions& integrator() const { return integrator_; }

  /// Residuals at p (the configured integrator). Throws DivergenceError. With estimated loads
  /// (Eq. 1e) and an edge schedule frozen by the last Jacobian, the residuals with that schedule,
  /// or with p's own edges where those make the cost more than 10 % higher.
  Rollout residuals(const Eigen::VectorXd& p, Eigen::VectorXd& r) const;
  /// Residuals with H = JᵀJ, g = Jᵀr (RK4 sensitivities; lower triangle of H filled too).
  Rollout normalEquations(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& H, Eigen::VectorXd& g) const;
  /// The full Jacobian (tests and small problems).
  Rollout jacobian(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J) const;

  /// Model markers (3 x markers per frame, all bound markers) of a rollout.
  std::vector<Eigen::Matrix3Xd> modelMarkers(const Rollout& rollout, const model::Parameters<double>& params) const;
  /// Marker distance errors (frames x markers, m, NaN where missing) of a rollout.
  Eigen::MatrixXd markerErrors(const Rollout& rollout, const model::Parameters<double>& params) const;

 private:
  void otherResiduals(const Eigen::VectorXd& p, const Rollout& rollout, Eigen::VectorXd& r) const;
  /// The residuals with whatever schedule the loop holds.
  Rollout residualsOf(const Eigen::VectorXd& p, Eigen::VectorXd& r) const;
  /// A row after periodicity's (parameter and gain deviation): one variable, in closed form.
  struct DeviationRow {
    int column;
    double residual, derivative;
  };
  std::vector<DeviationRow> deviationRows(const Eigen::VectorXd& p) const;
  /// The sensitivity rollout at p, the scattered point and the parameters as constant Jets.
  Rollout sensitivities(const Eigen::VectorXd& p, std::vector<Eigen::MatrixXd>& Sq, DesignPoint& point,
                        std::vector<Jet8>& p_jet) const;
  /// Frame f's marker rows' Jacobian factors: B (rows x (n + joint params)) and residual rows.
  void frameRows(int f, const Eigen::VectorXd& q, const model::Parameters<double>& params,
                 const std::vector<Jet8>& joint_seed_values, Eigen::MatrixXd& B, Eigen::VectorXd& r) const;

  const ClosedLoopModel& cl_;
  const DesignLayout& layout_;
  std::vector<TrackedMarker> markers_;
  std::vector<int> tracked_;  ///< indices of markers with weight > 0
  std::vector<Eigen::Matrix3Xd> measured_;
  Eigen::VectorXd times_;
  IntegratorOptions integrator_;
  CostWeights weights_;
  std::vector<int> rotational_;    ///< reduced coordinates that are revolute
  std::vector<int> joint_params_;  ///< design variables that move markers (joint origins)
  mutable int rows_markers_ = 0;
  int rows_periodicity_ = 0, rows_parameters_ = 0, rows_gains_ = 0;
  mutable int horizon_ = 0;
  /// The limited coordinates (reduced index, lower, upper) and their rows: one per frame each.
  struct Limit {
    int coordinate;
    double lower, upper;
  };
  std::vector<Limit> limits_;
  mutable int rows_limits_ = 0;
  /// The limit rows' residual and the row of Sq that is its derivative's (sign folded in).
  struct LimitRow {
    int frame, coordinate;
    double residual, sign;
  };
  std::vector<LimitRow> limitRows(const Rollout& rollout) const;
  /// One row after the markers' (periodicity, parameter and gain deviation, joint limit) with
  /// its derivative: one entry (`column` >= 0) or a dense row over the design variables.
  struct PenaltyRow {
    int row, column;
    double value;
    Eigen::RowVectorXd dense;
  };
  /// Every non-zero penalty row's derivative, written once for the Jacobian and the normal
  /// equations (r holds the residuals otherResiduals wrote; Sq the sensitivities of q).
  std::vector<PenaltyRow> penaltyRows(const Eigen::VectorXd& p, const Rollout& rollout,
                                      const std::vector<Eigen::MatrixXd>& Sq, const Eigen::VectorXd& r) const;
  mutable Eigen::VectorXd horizon_times_;
};

struct SolveOptions {
  int max_iterations = 200;
  /// Ceres's own defaults. The walking cycle's enhanced solve converges linearly (each
  /// iteration takes about 0.67 of the last one's relative decrease), so at 1e-6 it stops
  /// about 13 iterations before 1e-9 would, for a marker RMS within 0.001 mm of it.
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  int threads = 2;
  bool progress = true;         ///< one line per iteration on stderr
  std::string stage = "solve";  ///< what the progress lines name (run.cpp sets it)
  /// Ceres's projected line search after each bounded step (Mod 3 and 4 have bounds). Off by
  /// default: it asks for the normal equations again (about twice the cost per iteration), and
  /// after a poor trust-region step it can shrink the step to nothing, which Ceres then takes
  /// for convergence (the noise-free synthetic solve "converged" at 2.8 mm after 7 iterations).
  bool projected_line_search = false;
  /// Ceres's non-monotonic steps (a step may raise the cost if the last few together lowered
  /// it): lower final costs on the shared trials, a higher one on the noise-free synthetic
  /// subject (README, the REA's status); off by default.
  bool nonmonotonic_steps = false;
  /// A growing horizon (ReaProblem::setHorizon, horizonStages): the first stage covers
  /// `horizon_start_s` of the window, each next `horizon_growth` times more, the last all of it.
  /// 0: the whole window at once.
  double horizon_start_s = 0.25;
  double horizon_growth = 2.0;
  int horizon_stage_iterations = 50;      ///< cap of each stage before the last
  double horizon_stage_tolerance = 1e-4;  ///< function tolerance of each stage before the last
  /// The enhanced solve (run.cpp solveMain): "both" (the whole window at once, the paper's
  /// solve, and the growing horizon, the lower true cost kept: twice the time), "horizon" (the
  /// whole window only where a stage diverges) or "whole".
  std::string strategy = "both";
  /// A cost this solve must beat (the other strategy's, with "both"): the solve stops once its
  /// cost is projected to end above it (quality.hpp projectedToEndAbove). Infinite: never.
  double abandon_above = std::numeric_limits<double>::infinity();
};

struct SolveSummary {
  Eigen::VectorXd solution;
  int iterations = 0;
  std::string termination;  ///< Ceres's termination type and message
  bool usable = false;
  double initial_cost = 0.0, final_cost = 0.0;
  double wall_time_s = 0.0;
  double jacobian_time_s = 0.0;  ///< time spent forming H and g
  int jacobian_evaluations = 0;
  double ridge = 0.0;         ///< largest ridge added to factor H (0: none)
  int horizon_stages = 1;     ///< stages of a growing horizon (1: the whole window)
  std::string strategy;       ///< how the solution was reached, in words (run.cpp)
  std::vector<double> costs;  ///< the cost after each iteration of the (last) solve
  int max_iterations = 0;     ///< the cap the (last) solve ran with
  bool abandoned = false;     ///< stopped as projected to end above abandon_above
};

/// What the compressed solve needs: the design variables (bounds, scales) and, at a point, the
/// residuals and the normal equations. One trial (TrialLeastSquares) or several sharing the
/// model parameters (SharedParameterProblem).
class LeastSquares {
 public:
  virtual ~LeastSquares() = default;
  virtual const std::vector<DesignVariable>& variables() const = 0;
  /// Throws DivergenceError.
  virtual void residuals(const Eigen::VectorXd& p, Eigen::VectorXd& r) const = 0;
  virtual void normalEquations(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& H,
                               Eigen::VectorXd& g) const = 0;
  /// Unweighted RMS marker distance (mm) of tracked markers from the residuals r.
  virtual double markerRmsMm(const Eigen::VectorXd& r) const = 0;
  int size() const { return int(variables().size()); }
};

class TrialLeastSquares : public LeastSquares {
 public:
  explicit TrialLeastSquares(const ReaProblem& problem) : problem_(problem) {}
  const std::vector<DesignVariable>& variables() const override { return problem_.layout().variables(); }
  void residuals(const Eigen::VectorXd& p, Eigen::VectorXd& r) const override { problem_.residuals(p, r); }
  void normalEquations(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& H,
                       Eigen::VectorXd& g) const override {
    problem_.normalEquations(p, r, H, g);
  }
  double markerRmsMm(const Eigen::VectorXd& r) const override;

 private:
  const ReaProblem& problem_;
};

/// Several trials calibrated together (rea_calibrate with `trials:`): each trial keeps its own
/// initial state, curves and gains, the model parameters (the layouts' last paramCount()
/// variables, identical in every trial) are one shared block. The design vector is
/// [trial 1's own variables, trial 2's, ..., the parameters]; the cost is the sum of the
/// trials' costs (give each trial 1/T of the parameter-deviation weight to count it once), so
/// H and g are the trials' H and g scattered into that vector and summed.
class SharedParameterProblem : public LeastSquares {
 public:
  /// Throws std::invalid_argument when the trials' parameter variables differ.
  explicit SharedParameterProblem(std::vector<const ReaProblem*> trials);
  const std::vector<DesignVariable>& variables() const override { return vars_; }
  void residuals(const Eigen::VectorXd& p, Eigen::VectorXd& r) const override;
  void normalEquations(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& H,
                       Eigen::VectorXd& g) const override;
  double markerRmsMm(const Eigen::VectorXd& r) const override;

  /// Trial k's design vector from the joint one, and the joint initial vector from the trials'.
  Eigen::VectorXd trialVector(int k, const Eigen::VectorXd& p) const;
  Eigen::VectorXd jointVector(const std::vector<Eigen::VectorXd>& trial_vectors) const;
  int trialCount() const { return int(trials_.size()); }

 private:
  /// Joint index of trial k's variable i.
  int jointIndex(int k, int i) const;

  std::vector<const ReaProblem*> trials_;
  std::vector<int> own_offset_;  ///< where trial k's own variables start
  int shared_offset_ = 0, shared_count_ = 0;
  std::vector<DesignVariable> vars_;
};

/// Levenberg–Marquardt (Ceres, dense normal Cholesky on the compressed problem, parameter
/// bounds from the variables) from p0. Throws DivergenceError if the loop diverges at p0.
SolveSummary solve(const LeastSquares& problem, const Eigen::VectorXd& p0, const SolveOptions& options);

inline SolveSummary solve(const ReaProblem& problem, const Eigen::VectorXd& p0, const SolveOptions& options) {
  return solve(TrialLeastSquares(problem), p0, options);
}

/// The frames each stage of a growing horizon covers (`frame_times` from 0; SolveOptions'
/// horizon_*): the last is all of them, and a stage within 25 % of the window is merged into it.
std::vector<int> horizonStages(const Eigen::VectorXd& frame_times, const SolveOptions& options);

}  // namespace rea::elim
