// The summaries of the steps before the REA, the figures a lab checks before it trusts the model
// and the motion the REA starts from (the report's IK and scale pages read them): rea_ik's
// <name>_ik_summary.json and rea_scale's <report stem>_summary.json. Keys: docs/outputs.md.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rea/ik/ik_config.hpp"
#include "rea/scale/scale.hpp"
#include "rea/trial/trial.hpp"
#include "rea/elim/initial_motion.hpp"

namespace rea::elim {

/// role → file name, the files of the set actually written (ikOutputFiles / scaleOutputFiles).
using StepFiles = std::vector<std::pair<std::string, std::string>>;

/// rea_ik's summary: window, solve, mass check, stances, marker errors per segment and per marker
/// (raw and, with a filter, filtered), best cases, the residual the motion leaves, warnings.
/// `check` may be null (a trial without loads). `program` is the versionLine.
std::string formatIkSummaryJson(const prep::IkRunConfig& cfg, const prep::Trial& trial, const prep::IkRunResult& r,
                                const InitialResidualCheck* check, const StepFiles& files, const std::string& program);

/// rea_scale's summary: mass and its source, lengths with their plausibility checks, each
/// marker's residual before and after, the motion fit (without a static trial), warnings.
std::string formatScaleSummaryJson(const prep::ScaleConfig& cfg, const prep::ScaleResult& r, const StepFiles& files,
                                   const std::string& program);

}  // namespace rea::elim
