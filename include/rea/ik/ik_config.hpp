// rea_ik's run: the `ik:` section of a run config (its keys: ikConfigSchema below, listed in
// docs/config.md), the trial it reads (`trial:`, rea/trial/trial.hpp), and the report.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "rea/config/config.hpp"
#include "rea/config/schema.hpp"
#include "rea/ik/ik.hpp"
#include "rea/ik/ik_run.hpp"
#include "rea/trial/trial.hpp"
#include "rea/trial/trial_checks.hpp"

namespace rea::prep {

struct IkRunConfig {
  std::string model_path, marker_set_path;
  MarkerWeights weights;
  IkOptions options;
  std::map<std::string, std::vector<std::string>> best_case;
  std::vector<std::string> refine_markers;
  int refine_iterations = 3;
  std::string output_dir, output_name = "ik";
};

/// The `ik:` section, declared once (src/ik/ik_schema.cpp): every key's kind, range, default
/// and doc; parsing with range checks and suggestions for unknown keys.
const config::Schema<IkRunConfig>& ikConfigSchema();
IkRunConfig parseIkConfig(const config::ConfigNode& ik_node);
/// The effective section as YAML, defaults filled (rea_ik --print-config).
std::string printIkConfig(const IkRunConfig& c);
/// Its reference table (a section of docs/config.md).
std::string ikConfigMarkdown();

/// One cluster's free-body best case beside the IK result for the same markers.
struct BestCaseRow {
  std::string name;
  ErrorStats best, ik;
  std::vector<std::string> markers;  ///< the cluster
};

struct IkRunResult {
  IkSequence sequence;          // errors against the filtered markers (the IK targets)
  IkSequence raw;               // the same solution, errors against the unfiltered markers
  IkSequence static_offsets;    // the first pass, before refine_offsets (if any)
  model::MarkerSet marker_set;  // the marker set of `sequence` (refined if asked)
  std::vector<BestCaseRow> best_case;
  double seconds = 0.0;  // wall time of the IK solve
  double model_mass = 0.0;
  /// Mean vertical ground reaction / g over the window's samples where every foot the markers
  /// put on the ground is on a plate (plate_mass says which); 0 without loads.
  double force_plate_mass = 0.0;
  PlateMass plate_mass;
  std::vector<std::string> warnings;
};

/// Mean total vertical ground reaction over the loads' samples divided by g: the subject's mass
/// when the window is a whole gait cycle (no net change of vertical momentum). 0 without loads.
double forcePlateMass(const io::GroundReactions& loads, double g = 9.80665);

/// Loads model, marker set and trial, solves IK over the trial window, computes best cases.
IkRunResult runIk(const IkRunConfig& cfg, const Trial& trial);

/// The text report: per-segment RMS / max / worst-frame RMS table (mm), best cases, warnings.
std::string formatIkReport(const IkRunConfig& cfg, const Trial& trial, const IkRunResult& r);

}  // namespace rea::prep
