// The REA over one trial or several sharing parameters (run.hpp): each trial set up, solved
// alone or jointly, and turned into its result by the stages of run_stages.hpp.
#include "rea/elim/run.hpp"

#include <memory>

#include "run_stages.hpp"

namespace rea::elim {

using detail::finishTrial;
using detail::keepTheBetterOfStateOnly;
using detail::prepareTrial;
using detail::solveMain;
using detail::TrialSetup;

std::vector<RunResult> runReaTrials(const RunConfig& cfg, const std::vector<TrialInput>& trials) {
  if (trials.empty()) throw io::InputError(cfg.config_file + ": no trial to run");
  const bool shared = sharesParameters(cfg, trials.size());
  CostWeights cost = cfg.cost;
  if (shared) cost.parameter_deviation /= double(trials.size());  // counted once in the sum
  std::vector<std::unique_ptr<TrialSetup>> setups;
  for (const TrialInput& t : trials) setups.push_back(prepareTrial(cfg, t, cost));
  std::vector<RunResult> out;
  if (!shared) {
    for (auto& s : setups) {
      SolveSummary summary = solveMain(*s, cfg.solver);
      keepTheBetterOfStateOnly(*s, summary);
      out.push_back(finishTrial(cfg, *s, summary.solution, summary));
    }
    return out;
  }
  std::vector<const ReaProblem*> problems;
  std::vector<Eigen::VectorXd> starts;
  for (auto& s : setups) {
    problems.push_back(s->problem.get());
    starts.push_back(s->res.p0);
  }
  const SharedParameterProblem joint(problems);
  SolveOptions o = cfg.solver;
  o.stage = "joint solve over " + std::to_string(setups.size()) + " trials";
  const SolveSummary summary = solve(joint, joint.jointVector(starts), o);
  for (size_t k = 0; k < setups.size(); ++k)
    out.push_back(finishTrial(cfg, *setups[k], joint.trialVector(int(k), summary.solution), summary));
  return out;
}

VariableCount countVariables(const RunConfig& cfg, const std::vector<RunResult>& results) {
  VariableCount c;
  if (sharesParameters(cfg, results.size()))
    for (const DesignVariable& v : results.front().variables) c.shared += v.group >= VarGroup::Mass;
  c.total = c.shared;
  for (const RunResult& r : results) c.total += long(r.variables.size()) - c.shared;
  return c;
}

RunResult runRea(const RunConfig& cfg, const prep::TrialSpec& trial) {
  return std::move(runReaTrials(cfg, {TrialInput{trial, "", ""}}).front());
}

}  // namespace rea::elim
