#include "rea/rea/command.hpp"

#include <cmath>
#include <iostream>

#include "rea/rea/results.hpp"

namespace rea::rea {

int runCommand(const cli::Args& args, bool calibrate) {
  const config::ConfigNode root = config::ConfigNode::load(args.required("config"));
  root.rejectUnknownKeys({"rea", "trial"});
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
    if (k < 0 || k != std::floor(k) || k > 100000) throw cli::ArgError("--max-iterations must be a whole number >= 0");
    cfg.solver.max_iterations = int(k);
  }
  if (!calibrate && cfg.mods.parameters)
    throw cli::ArgError("rea_track keeps the model's parameters: --mods/mods may hold 1, 2 and 3 "
                        "only (calibrate parameters with rea_calibrate)");
  RunResult result;
  try {
    std::cerr << "rea: mods " << cfg.mods.label() << ", config " << cfg.config_file << "\n";
    result = runRea(cfg, root["trial"]);
  } catch (const DivergenceError& e) {
    std::cerr << "error: " << e.what() << "\n  nothing was written; check the initial motion "
              << "(initial_motion / IK) and the gains\n";
    return 1;
  }
  std::cout << result.layout_summary;
  if (!result.solve.usable) {
    std::cerr << "error: the solver failed: " << result.solve.termination << "\n  nothing was written\n";
    return 1;
  }
  if (!(result.rollout.max_residual_force < 1e-6) || !(result.rollout.max_residual_moment < 1e-6)) {
    std::cerr << "error: pelvis residuals were not eliminated (max " << result.rollout.max_residual_force
              << " N, " << result.rollout.max_residual_moment << " N m)\n  nothing was written\n";
    return 1;
  }
  writeResults(cfg, result, calibrate);
  std::cout << formatReport(cfg, result) << "wrote " << cfg.output_dir << "/ (summary.json, "
            << cfg.output_name << "_rea.mot, ...)\n";
  return 0;
}

}  // namespace rea::rea
