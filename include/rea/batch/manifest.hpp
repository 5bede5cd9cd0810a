// rea::batch: a gait lab's whole processing as one plan — per subject rea_scale on the static
// trial, rea_ik on each trial, rea_calibrate on the calibration trial(s), rea_track on every
// other trial — from one manifest. This layer reads and checks the manifest and writes each
// step's run config; scripts/rea-batch.sh runs the steps (in dependency order, in parallel,
// skipping those whose outputs are complete for unchanged inputs).
//
// A step's config is its base run config (an ordinary rea_* config, named in the manifest)
// with the manifest's overrides merged in (maps key by key, anything else replaced), and then
// the keys the batch owns set: every input path (the subject's files, the previous steps'
// outputs) and every output path. Relative paths of the base config are made absolute
// against its own directory, the manifest's against the manifest's, so the generated configs
// run from anywhere.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace rea::batch {

/// Every scalar of `doc` under a key the rea_* parsers read as a file path (marker_set, model,
/// markers, mot, dir, ...) made absolute against `base_dir`: what lets a config move.
void absolutizePaths(YAML::Node doc, const std::string& base_dir);

/// One command of the plan.
struct Step {
  std::string id;    ///< "<subject>/scale", "<subject>/ik/<trial>", "<subject>/calibrate", "<subject>/track/<trial>"
  std::string kind;  ///< scale | ik | calibrate | track
  std::string subject, trial, task;  ///< trial and task empty for scale and calibrate
  std::vector<std::string> deps;     ///< ids of the steps whose outputs it reads
  std::string program;               ///< rea_scale, rea_ik, rea_calibrate or rea_track
  std::string config;                ///< the generated run config (absolute path)
  std::string config_text;
  std::string out_dir;              ///< where its outputs go (absolute)
  std::string done_file;            ///< the output that exists once the step has succeeded
  std::vector<std::string> inputs;  ///< every file it reads besides the config (absolute)
  /// calibrate: its trials (name, task) in the run's order (`trials:` and trial_summaries).
  std::vector<std::pair<std::string, std::string>> calibration_trials;
  /// The step's summary (absolute): summary.json of an REA run, the IK or scale step's own.
  std::string summary;
};

struct Plan {
  std::string manifest;     ///< absolute path of the manifest
  std::string output_dir;   ///< absolute: the batch's root (configs, outputs, logs, state)
  std::vector<Step> steps;  ///< in an order where every step follows its dependencies
};

/// Reads the manifest and builds the plan; throws config::ConfigError ("file:line: key.path:
/// ...") for a malformed manifest or base config, naming the key.
Plan planBatch(const std::string& manifest_path);

/// Writes every step's config (whole files, atomically) and `<output_dir>/.batch/plan.tsv`:
/// one line per step, tab-separated: id, kind, subject, trial, task, deps (comma-separated),
/// program, config, out_dir, done_file, inputs ('|'-separated); "-" for an empty field.
void writePlan(const Plan& plan);

/// The file name of a step's status, key and log: its id with '/' as '+' (no name holds '+'),
/// one to one; scripts/rea-batch.sh's fileName does the same.
std::string stepFileName(const std::string& id);

/// `<output_dir>/batch.json` from the plan and the runner's status files
/// (`.batch/status/<id with '/' as '+'>.tsv`: status, reason, seconds, one tab-separated line;
/// a step without one is "not_run").
std::string batchJson(const Plan& plan, const std::string& started, const std::string& finished);

}  // namespace rea::batch
