// The solve strategy of rea.solver.strategy: the warm start, the growing horizon and the whole
// window (stopped once projected to end above the horizon), and the better of the state-only
// (original REA) and the enhanced solution kept, with the reason in words.
#include "run_stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rea::elim {

/// Geometric stages from `horizon_start_s`. The default growth of 2 is measured against finer
/// ones in docs/algorithm.md ("Growing horizon"): those moved the long treadmill window by 5 mm
/// with the path of stages and took the walking cycle 1.6 times as long (growth 1.25).
std::vector<int> horizonStages(const Eigen::VectorXd& frame_times, const SolveOptions& options) {
  const int frames = int(frame_times.size());
  std::vector<int> out;
  if (options.horizon_start_s > 0.0 && options.horizon_growth > 1.0)
    for (double h = options.horizon_start_s; h < 0.75 * frame_times[frames - 1]; h *= options.horizon_growth) {
      const int k = int(std::upper_bound(frame_times.data(), frame_times.data() + frames, h) - frame_times.data());
      if (k >= kMinWindowFrames && (out.empty() || k > out.back())) out.push_back(k);
    }
  out.push_back(frames);
  return out;
}

}  // namespace rea::elim

namespace rea::elim::detail {

namespace {

/// A solve resumed (the next horizon stage) adds to the one before it.
void accumulate(SolveSummary& total, const SolveSummary& next) {
  const int iterations = total.iterations + next.iterations;
  const double wall = total.wall_time_s + next.wall_time_s, jac = total.jacobian_time_s + next.jacobian_time_s;
  const int evals = total.jacobian_evaluations + next.jacobian_evaluations;
  const double initial = total.initial_cost, ridge = std::max(total.ridge, next.ridge);
  total = next;
  total.iterations = iterations;
  total.wall_time_s = wall;
  total.jacobian_time_s = jac;
  total.jacobian_evaluations = evals;
  total.initial_cost = initial;
  total.ridge = ridge;
}

/// ½|r|² at p, each evaluation with its own Eq. 1e edges (no schedule frozen by a Jacobian).
double trueCost(const ReaProblem& problem, const Eigen::VectorXd& p) {
  problem.closedLoop().estimated.schedule = EdgeSchedule();
  Eigen::VectorXd r;
  try {
    problem.residuals(p, r);
  } catch (const DivergenceError&) {
    return std::numeric_limits<double>::infinity();
  }
  return 0.5 * r.squaredNorm();
}

}  // namespace

/// Levenberg–Marquardt over a growing horizon (ReaProblem::setHorizon): each stage starts where
/// the last ended; the last covers the whole window. Stages before the last stop at a looser
/// function tolerance (each only prepares the next) and within `stage_iterations`. A stage
/// whose start diverges over its longer horizon ends the attempt: `usable` false, `strategy` says
/// where (curves fitted over a short horizon are free beyond it; stages put in halfway were
/// tried: on the synthetic subject four of them diverged too, at twice the time).
SolveSummary solveOverHorizon(const ReaProblem& problem, const Eigen::VectorXd& p0, const SolveOptions& options) {
  const std::vector<int> stages = horizonStages(problem.frameTimes(), options);
  SolveSummary total;
  Eigen::VectorXd p = p0;
  for (size_t k = 0; k < stages.size(); ++k) {
    problem.setHorizon(stages[k]);
    SolveOptions o = options;
    if (stages.size() > 1)
      o.stage = options.stage + ", horizon " + std::to_string(k + 1) + " of " + std::to_string(stages.size());
    if (k + 1 < stages.size()) {
      o.max_iterations = std::min(options.max_iterations, options.horizon_stage_iterations);
      o.function_tolerance = std::max(options.function_tolerance, options.horizon_stage_tolerance);
    }
    SolveSummary stage;
    try {
      stage = solve(problem, p, o);
    } catch (const DivergenceError&) {
      problem.setHorizon(int(problem.frameTimes().size()));
      total.usable = false;
      total.solution = p;
      total.strategy = "growing horizon: the start of stage " + std::to_string(k + 1) + " of " +
                       std::to_string(stages.size()) + " diverged over its longer horizon";
      return total;
    }
    p = stage.solution;
    if (k == 0)
      total = stage;
    else
      accumulate(total, stage);
  }
  problem.setHorizon(int(problem.frameTimes().size()));
  total.horizon_stages = int(stages.size());
  total.strategy =
      stages.size() > 1 ? "growing horizon (" + std::to_string(stages.size()) + " stages)" : "whole window";
  return total;
}

/// The enhanced REA holds every variable of the original REA, so it must not end above the cost
/// those alone reach (the warm start's, over the whole window); where it would (a solve stopped
/// by its cap, a poor start), the state-only solution is the result, with a warning saying so.
void keepTheBetterOfStateOnly(TrialSetup& s, SolveSummary& summary) {
  RunResult& res = s.res;
  res.final_true_cost = trueCost(*s.problem, summary.solution);
  if (res.state_only.size() == 0) return;
  res.state_only_cost = trueCost(*s.problem, res.state_only);
  if (res.final_true_cost <= res.state_only_cost) return;
  char line[400];
  std::snprintf(line, sizeof line,
                "the enhanced solve ended at cost %.6g, above the %.6g the original REA's variables reach alone "
                "(%s): the result is that state-only solution",
                res.final_true_cost, res.state_only_cost, summary.termination.c_str());
  res.warnings.push_back({"solve", line});
  res.fell_back_to_state_only = true;
  summary.solution = res.state_only;
  res.final_true_cost = res.state_only_cost;
}

/// The enhanced solve from the warm start (`options.strategy`). By default ("both") over the
/// whole window (the paper's solve) and over a growing horizon, the lower true cost kept:
/// neither wins everywhere. On every shared window with more than one stage the horizon ended
/// lower (walking 11.0 against 12.8 mm, stair 7.5 against 14.9 mm capped); on the synthetic
/// subject the whole window did (noise-free 0.1 against 1.7 mm; 1 mm noise at a cap of 20
/// iterations 1.9 against 6.3 mm, where the horizon ended above the original REA).
/// "horizon" and "whole" run one (half the time).
SolveSummary solveMain(TrialSetup& s, const SolveOptions& given) {
  const double inf = std::numeric_limits<double>::infinity();
  SolveOptions options = given;
  options.stage = "main solve";
  const auto wholeWindow = [&](double bar) {
    SolveOptions o = options;
    o.stage += ", whole window";
    o.abandon_above = bar;
    SolveSummary whole = solve(*s.problem, s.res.p0, o);
    whole.strategy = "whole window";
    return whole;
  };
  if (options.strategy == "whole" || horizonStages(s.problem->frameTimes(), options).size() <= 1)
    return wholeWindow(inf);
  if (options.strategy == "horizon") {
    SolveSummary grown = solveOverHorizon(*s.problem, s.res.p0, options);
    if (grown.usable) return grown;
    SolveSummary whole = wholeWindow(inf);
    whole.strategy += " (" + grown.strategy + ")";
    whole.wall_time_s += grown.wall_time_s;
    whole.iterations += grown.iterations;
    return whole;
  }
  // The growing horizon first (it ended lower on every shared window); the whole-window solve
  // then stops once it is projected to end above that cost (walking right: after 9 of the 52
  // iterations it would have run), so the second solve costs little where it cannot win.
  SolveSummary grown = solveOverHorizon(*s.problem, s.res.p0, options);
  const double grown_cost = grown.usable ? trueCost(*s.problem, grown.solution) : inf;
  SolveSummary whole = wholeWindow(grown_cost);
  const double whole_cost = trueCost(*s.problem, whole.solution);
  if (whole.abandoned)
    whole.strategy += ", stopped after " + std::to_string(whole.iterations) +
                      " iterations as projected to end above the growing horizon's cost";
  SolveSummary& best = grown_cost < whole_cost ? grown : whole;
  const SolveSummary& other = grown_cost < whole_cost ? whole : grown;
  char costs[160];
  std::snprintf(costs, sizeof costs, " (kept: cost %.6g; %s: %.6g)", std::min(whole_cost, grown_cost),
                other.strategy.c_str(), std::max(whole_cost, grown_cost));
  best.strategy += costs;
  best.wall_time_s += other.wall_time_s;
  best.iterations += other.iterations;
  return best;
}

}  // namespace rea::elim::detail
