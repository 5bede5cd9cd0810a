// The output contract of an REA run (rea_calibrate, rea_track), declared once: every file a run
// writes, by role, with its name and what it holds. The writer (results.cpp) writes exactly these
// files, summary.json lists them under `files` (role → name), and every reader — the report, the
// batch, the tests — asks summary.json for a role instead of guessing names. docs/outputs.md
// describes the same table (a test checks it against this one).
#pragma once

#include <string>
#include <vector>

namespace rea::elim {

/// Version of summary.json's layout: raised whenever a key changes meaning or goes away.
constexpr int kSummarySchemaVersion = 2;

struct OutputFile {
  const char* role;     ///< the key in summary.json `files`
  const char* suffix;   ///< appended to the run's (or trial's) stem
  bool calibration;     ///< written by rea_calibrate only (the calibrated model)
  const char* content;  ///< one line: what the file holds
};

/// Every file of a trial's result (stem = output.name, or <name>_<trial> with several trials), then
/// the calibrated model's (stem = output.name). The trial's summary is "summary.json" for one trial.
const std::vector<OutputFile>& outputFiles();

/// The file name of `role` for `stem` (throws std::out_of_range for an unknown role).
std::string outputName(const std::string& role, const std::string& stem);

/// A file of the steps before the REA (rea_ik, rea_scale): role, suffix, when it is written.
struct StepOutputFile {
  const char* role;     ///< the key in the step's summary `files`
  const char* suffix;   ///< appended to the stem
  const char* written;  ///< "always", or the setting that asks for it
  const char* content;  ///< one line: what the file holds
};

/// rea_ik's set (stem = ik.output.name + "_ik"), its summary first.
const std::vector<StepOutputFile>& ikOutputFiles();
/// rea_scale's set: the summary's stem is the report's name without its extension; the model,
/// marker set and report are named by scale.output.{urdf, markers, report}.
const std::vector<StepOutputFile>& scaleOutputFiles();
/// The name of `role` of `files` for `stem` (throws std::out_of_range for an unknown role).
std::string stepOutputName(const std::vector<StepOutputFile>& files, const std::string& role, const std::string& stem);

/// Version of the IK and scale summaries' layout.
constexpr int kStepSummarySchemaVersion = 1;

}  // namespace rea::elim
