#include "rea/elim/command.hpp"

#include <cmath>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "rea/cli/version.hpp"
#include "rea/io/output_set.hpp"
#include "rea/io/sha256.hpp"
#include "rea/elim/results.hpp"
#include "rea/elim/run_schema.hpp"

namespace rea::elim {

namespace {

/// `trial: {...}` (one trial) or `trials: [{trial: {...}, initial_motion: path, name: n}, ...]`.
std::vector<TrialInput> trialInputs(const config::ConfigNode& root) {
  if (root.has("trial") == root.has("trials"))
    throw config::ConfigError(root.where() +
                              ": expected exactly one of 'trial' (one trial) or "
                              "'trials' (a list of {trial: {...}, initial_motion: path})");
  if (root.has("trial")) return {TrialInput{prep::parseTrialSpec(root["trial"]), "", ""}};
  const config::ConfigNode list = root["trials"];
  if (!list.isSequence() || list.size() == 0)
    list.fail("expected a non-empty list of {trial: {...}, initial_motion: path}");
  std::vector<TrialInput> out;
  for (const config::ConfigNode& e : list.elements()) {
    e.rejectUnknownKeys({"trial", "initial_motion", "name"});
    const std::string name = e.get("name", std::string());
    if (e.has("name")) {
      try {
        io::checkOutputName(name + "_summary.json");
      } catch (const io::InputError& err) {
        e["name"].fail(std::string("expected a plain name for the trial's output files: ") + err.what());
      }
    }
    out.push_back(
        TrialInput{prep::parseTrialSpec(e["trial"]), e.has("initial_motion") ? e["initial_motion"].path() : "", name});
  }
  return out;
}

/// Every solver evaluation allocates the same multi-megabyte buffers (the sensitivities, the
/// normal equations' blocks). Above glibc's mmap threshold each is a fresh mapping whose pages
/// the kernel zeroes on first touch — a tenth of an enhanced run under perf. Keep them in the
/// heap, where the next evaluation reuses them.
void keepLargeBuffersInTheHeap() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

/// summary.json's provenance: the program, its build, and the SHA-256 of the config and of
/// every file the run read (hashed after the run, which has checked that they exist).
Provenance provenanceOf(const std::string& program, const RunConfig& cfg, const std::vector<TrialInput>& trials) {
  std::vector<std::pair<std::string, std::string>> files = {{"config", cfg.config_file}, {"model", cfg.model_path}};
  if (!cfg.marker_set_path.empty()) files.emplace_back("marker_set", cfg.marker_set_path);
  if (!cfg.initial_motion.empty()) files.emplace_back("initial_motion", cfg.initial_motion);
  for (size_t k = 0; k < trials.size(); ++k) {
    const std::string prefix = trials.size() > 1 ? "trials[" + std::to_string(k) + "]." : "trial.";
    if (!trials[k].initial_motion.empty()) files.emplace_back(prefix + "initial_motion", trials[k].initial_motion);
    for (const auto& [role, path] : prep::trialFiles(trials[k].trial)) files.emplace_back(prefix + role, path);
  }
  Provenance p{program, cli::version(), cli::commit(), {}};
  for (const auto& [role, path] : files) p.files.push_back({role, path, io::sha256OfFile(path)});
  return p;
}

}  // namespace

int runCommand(const cli::Args& args, bool calibrate) {
  keepLargeBuffersInTheHeap();
  if (args.has("config-docs")) {
    std::cout << runConfigMarkdown();
    return 0;
  }
  const config::ConfigNode root = config::ConfigNode::load(args.required("config"));
  root.rejectUnknownKeys({"rea", "trial", "trials"});
  const std::vector<TrialInput> trials = trialInputs(root);
  RunConfig cfg = parseRunConfig(root["rea"]);
  if (args.has("mods")) {
    try {
      cfg.mods = ModSwitches::parse(args.required("mods"));
    } catch (const std::invalid_argument& e) {
      throw cli::ArgError(std::string("--mods: ") + e.what());
    }
  }
  if (args.has("out")) cfg.output_dir = args.required("out");
  if (args.has("max-iterations")) {
    const double k = args.number("max-iterations");
    if (k < 0 || k != std::floor(k) || k > 100000)
      throw cli::ArgError("--max-iterations must be a whole number in 0..100000");
    cfg.solver.max_iterations = int(k);
  }
  if (args.has("print-config")) {
    std::cout << printRunConfig(cfg);
    if (trials.size() == 1) std::cout << prep::printTrialSpec(trials.front().trial);
    return 0;
  }
  if (!calibrate && cfg.mods.parameters)
    throw cli::ArgError(
        "rea_track keeps the model's parameters: --mods/mods may hold 1, 2 and 3 "
        "only (calibrate parameters with rea_calibrate)");
  std::vector<RunResult> results;
  try {
    std::cerr << "rea: mods " << cfg.mods.label() << ", config " << cfg.config_file;
    if (trials.size() > 1)
      std::cerr << ", " << trials.size() << " trials"
                << (cfg.mods.parameters ? " sharing the model parameters" : " solved one by one");
    std::cerr << "\n";
    results = runReaTrials(cfg, trials);
  } catch (const DivergenceError& e) {
    std::cerr << "error: " << e.what() << "\n  nothing was written; check the initial motion "
              << "(initial_motion / IK) and the gains\n";
    return 1;
  }
  for (const RunResult& result : results) std::cout << result.layout_summary;
  if (sharesParameters(cfg, results.size())) {
    const VariableCount c = countVariables(cfg, results);
    std::cout << "joint design variables: " << c.total << " =";
    for (size_t k = 0; k < results.size(); ++k)
      std::cout << (k ? " + " : " ") << results[k].variables.size() - c.shared;
    std::cout << " (each trial's own) + " << c.shared << " shared parameters\n";
  }
  for (const RunResult& result : results) {
    if (!result.solve.usable) {
      std::cerr << "error: the solver failed on " << result.trial_name << ": " << result.solve.termination
                << "\n  nothing was written\n";
      return 1;
    }
    if (!(result.rollout.max_residual_force < 1e-6) || !(result.rollout.max_residual_moment < 1e-6)) {
      std::cerr << "error: pelvis residuals were not eliminated on " << result.trial_name << " (max "
                << result.rollout.max_residual_force << " N, " << result.rollout.max_residual_moment
                << " N m)\n  nothing was written\n";
      return 1;
    }
  }
  cfg.provenance = provenanceOf(calibrate ? "rea_calibrate" : "rea_track", cfg, trials);
  writeResults(cfg, results, calibrate);
  for (const RunResult& result : results) std::cout << formatReport(cfg, result);
  std::cout << "wrote " << cfg.output_dir << "/ (summary.json, " << cfg.output_name
            << (results.size() > 1 ? "_<trial>" : "") << "_rea.mot, ...)\n";
  return 0;
}

}  // namespace rea::elim
