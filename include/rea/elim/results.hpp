// What a REA run writes, as one set (io::OutputSet: whole or not at all) into output.dir:
//   summary.json                 the run's figures (see formatSummaryJson)
//   <name>_rea.mot               the REA's motion (OpenSim coordinates, degrees)
//   <name>_rea_errors.csv        per-frame marker distance errors, mm
//   <name>_rea_markers.trc       the model's markers
//   <name>_residuals.sto         pelvis residual force and moment at every frame
//   <name>_ik_residuals.sto      the same for the initial (IK) motion, moment about the COM
//   <name>_grf.sto               the ground reactions the REA applied, at every frame
//   <name>_report.txt            per-segment errors of the REA beside the initial IK's
// and, for rea_calibrate, <name>_calibrated.urdf, <name>_calibrated_markers.yaml and
// <name>_parameters.csv (initial, calibrated, bounds, % of bound used).
#pragma once

#include <string>
#include <vector>

#include "rea/elim/run.hpp"

namespace rea::elim {

/// The names a trial's summary lists under `files`: its own file, its stem, and the calibrated
/// model's stem (empty: rea_track, no model files).
struct SummaryFiles {
  std::string summary, stem, model_stem;
};

/// summary.json (nlohmann::json, schema kSummarySchemaVersion; the keys: docs/outputs.md).
std::string formatSummaryJson(const RunConfig& cfg, const RunResult& r, const SummaryFiles& names);
std::string formatReport(const RunConfig& cfg, const RunResult& r);
/// The parameter table: one row per Mod 4 variable.
std::string formatParameterTable(const RunResult& r);

/// Writes the set; `calibrated` adds the model files. Throws io::InputError.
void writeResults(const RunConfig& cfg, const RunResult& r, bool calibrated);
/// Several trials (`trials:`), one set: per trial <name>_<trial>_summary.json and the files
/// above under the stem <name>_<trial>; summary.json lists the trials and the joint solve; the
/// model files once (the parameters are shared with Mod 4).
void writeResults(const RunConfig& cfg, const std::vector<RunResult>& results, bool calibrated);
std::string formatJointSummaryJson(const RunConfig& cfg, const std::vector<RunResult>& results,
                                   const std::vector<std::string>& summary_files);

}  // namespace rea::elim
