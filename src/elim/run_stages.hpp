// The REA run's stages, one room each: a trial set up (trial_setup.cpp: model, loads, initial
// motion, closed loop, layout, problem), solved (solve_strategy.cpp: warm start, growing horizon
// and whole window, the better of the state-only and the enhanced solution kept) and turned into
// its result (trial_result.cpp: motion, loads, residuals, joint kinetics, quality). run.cpp
// orders them over one trial or several sharing parameters. Internal to src/elim.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rea/elim/run.hpp"

namespace rea::elim::detail {

/// One trial between loading and writing: what the solve of it (alone or with others) needs.
/// Heap-held and never moved: the closed loop, layout and problem point into `res.model`.
struct TrialSetup {
  RunResult res;
  Eigen::VectorXd frame_times;
  double t0 = 0.0;
  std::unique_ptr<ClosedLoopModel> cl;
  GroundLoads measured_loads;  ///< before any registration: a lab's plain inverse dynamics uses these
  std::unique_ptr<DesignLayout> layout;
  std::unique_ptr<ReaProblem> problem;
};

/// Loads the trial and its initial motion, fits the curves, builds layout and problem and runs
/// the initial-state warm start; `cost` is the trial's share of the cost weights.
std::unique_ptr<TrialSetup> prepareTrial(const RunConfig& cfg, const TrialInput& input, const CostWeights& cost);

/// Levenberg–Marquardt over a growing horizon (ReaProblem::setHorizon): each stage starts where
/// the last ended; the last covers the whole window. Stages before the last stop at a looser
/// function tolerance (each only prepares the next) and within `stage_iterations`. A stage
/// whose start diverges over its longer horizon ends the attempt: `usable` false, `strategy` says
/// where (curves fitted over a short horizon are free beyond it; stages put in halfway were
/// tried: on the synthetic subject four of them diverged too, at twice the time).
SolveSummary solveOverHorizon(const ReaProblem& problem, const Eigen::VectorXd& p0, const SolveOptions& options);

/// The enhanced solve from the warm start (`options.strategy`). By default ("both") over the
/// whole window (the paper's solve) and over a growing horizon, the lower true cost kept:
/// neither wins everywhere. On every shared window with more than one stage the horizon ended
/// lower (walking 11.0 against 12.8 mm, stair 7.5 against 14.9 mm capped); on the synthetic
/// subject the whole window did (noise-free 0.1 against 1.7 mm; 1 mm noise at a cap of 20
/// iterations 1.9 against 6.3 mm, where the horizon ended above the original REA).
/// "horizon" and "whole" run one (half the time).
SolveSummary solveMain(TrialSetup& s, const SolveOptions& given);

/// The enhanced REA holds every variable of the original REA, so it must not end above the cost
/// those alone reach (the warm start's, over the whole window); where it would (a solve stopped
/// by its cap, a poor start), the state-only solution is the result, with a warning saying so.
void keepTheBetterOfStateOnly(TrialSetup& s, SolveSummary& summary);

/// The rollout at the solution and everything the outputs are made of.
RunResult finishTrial(const RunConfig& cfg, TrialSetup& setup, const Eigen::VectorXd& solution,
                      const SolveSummary& summary);

prep::IkSequence sequenceFrom(const model::Model& model, const std::vector<TrackedMarker>& markers,
                              const io::MarkerTable& table, const Eigen::MatrixXd& q_full);

void addWarnings(std::vector<RunWarning>& to, const std::string& code, const std::vector<std::string>& from);

}  // namespace rea::elim::detail
