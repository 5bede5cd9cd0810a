// One REA run (rea_calibrate, rea_track): the `rea:` section of a run config, the trial, the
// initial curves from inverse kinematics, the solve, and everything the outputs are made of.
//
// The `rea:` section's keys, defaults and ranges are declared once, in src/elim/run_schema.cpp
// (reference: docs/config.md, generated from it; `rea_calibrate --config F --print-config`
// prints a config's effective values). The trial: section: rea/trial/trial.hpp.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rea/config/config.hpp"
#include "rea/io/storage.hpp"
#include "rea/ik/ik.hpp"
#include "rea/ik/ik_config.hpp"
#include "rea/ik/ik_run.hpp"
#include "rea/trial/trial.hpp"
#include "rea/elim/initial_motion.hpp"
#include "rea/elim/layout.hpp"
#include "rea/elim/problem.hpp"
#include "rea/elim/quality.hpp"
#include "rea/elim/rollout.hpp"

namespace rea::elim {

/// `rea.load_registration`: register the loads to the markers from the initial motion's
/// residual moments (LoadRegistration); off by default (the paper uses the loads as measured).
struct LoadRegistrationOptions {
  /// none; mean_residuals (one registration for all tracks, from the mean moment);
  /// least_squares (one per track, from the moments' time series, the mean still zeroed)
  std::string mode = "none";
  bool enabled() const { return mode != "none"; }
  double max_cop_m = 0.03;    ///< refuse a larger centre-of-pressure offset
  double max_yaw_Nm = 10.0;   ///< refuse a larger yaw moment at body weight
  bool fit_tilt = true;       ///< fit each track's force tilt too (TrackRegistration::force_at_weight)
  double max_tilt_deg = 3.0;  ///< refuse a larger tilt
  std::string where;          ///< file:line of the config key, for messages
};

/// An unmeasured stance's estimated load (Eq. 1e) as the result applied it.
struct EstimatedStanceReport {
  std::string link;
  double start_s = 0.0, end_s = 0.0;  ///< trial time
  double max_vertical_N = 0.0, mean_vertical_N = 0.0;
};

/// A warning the run printed: what it concerns (a short code: data, stance, initial_residuals,
/// mod1, solve, quality, registration) and the message.
struct RunWarning {
  std::string code = "data", message;
  RunWarning(std::string m) : message(std::move(m)) {}  // NOLINT: plain messages are data warnings
  RunWarning(const char* m) : message(m) {}             // NOLINT
  RunWarning(std::string c, std::string m) : code(std::move(c)), message(std::move(m)) {}
};

/// What a result was made from (summary.json `provenance`): the program, its version and
/// commit, and every input file and the config with their SHA-256.
struct Provenance {
  struct File {
    std::string role, path, sha256;
  };
  std::string program, version, commit;
  std::vector<File> files;
};

/// Fewest marker frames a window may hold: Eq. 3's 20 coefficients and the curve's initial
/// position and velocity are fitted to the frames, 22 unknowns per coordinate.
constexpr int kMinWindowFrames = 22;

struct RunConfig {
  std::string config_file;
  Provenance provenance;  ///< filled by the command after the run (rea/elim/command.hpp)
  std::string model_path, marker_set_path, initial_motion;
  prep::MarkerWeights ik_weights;
  ModSwitches mods;
  IntegratorOptions integrator;
  MarkerWeighting weighting;
  GainOptions gains;
  Mod4Options mod4;
  CostWeights cost;
  SolveOptions solver;
  LoadRegistrationOptions registration;
  UnmeasuredStanceOptions unmeasured;
  /// With Mods 2-4: solve for the initial state alone first (original-REA variables).
  bool warm_start = true;
  int curve_harmonics = 0;            ///< Eq. 3's harmonics; 0: auto (the fewest from 8 that follow the motion)
  std::string curve_harmonics_where;  ///< file:line of rea.curves.harmonics when configured, for messages
  int warm_start_iterations = 500;    ///< a cap only: the warm start runs to its own convergence
  std::map<std::string, std::vector<std::string>> best_case;
  std::string output_dir, output_name = "rea";
};

/// Parses the `rea:` node; throws config::ConfigError with file:line: key.path.
RunConfig parseRunConfig(const config::ConfigNode& rea_node);

/// How closely Eq. 3's curves follow the initial motion they were fitted to: the coordinates with
/// the largest RMS difference over the window, a rotation (deg) and a translation (mm).
struct CurveFit {
  int harmonics = 0;  ///< Eq. 3's harmonics of the window (curves.harmonics)
  std::string rotation, translation;
  double rotation_rms_deg = 0.0, translation_rms_mm = 0.0;
};

struct RunResult {
  std::string trial_name;  ///< the markers file's stem
  std::string label;       ///< `trials:` item's name (output stem); empty: trial_name
  model::Model model;
  model::MarkerSet marker_set;
  prep::Trial trial;
  Eigen::VectorXd p0, solution;
  /// The warm start's solution in the full layout (the original REA's variables alone, the rest at
  /// their initial values): the enhanced solve must end at or below its cost (empty: no warm start).
  Eigen::VectorXd state_only;
  double state_only_cost = NAN;  ///< ½|r|² at state_only (NaN without a warm start)
  double final_true_cost = NAN;  ///< ½|r|² at the solution
  bool fell_back_to_state_only = false;
  DesignPoint initial, final_point;
  SolveSummary warm_start;  ///< the initial-state stage (iterations 0 when skipped)
  SolveSummary solve;
  Rollout rollout;       ///< at the solution
  prep::IkSequence rea;  ///< the REA's motion, errors, model markers (frames)
  prep::IkSequence ik;   ///< the initial inverse kinematics, same frames
  std::vector<prep::BestCaseRow> best_case;
  std::vector<TrackedMarker> markers;
  std::vector<WeightPromotion> promotions;  ///< Mod 1's observability rule (marker_weighting.hpp)
  std::string layout_summary;
  std::vector<std::pair<std::string, int>> layout_counts;
  std::vector<DesignVariable> variables;
  io::Storage residuals;          ///< pelvis residual force and moment at every frame
  io::Storage initial_residuals;  ///< the same for the initial (IK) motion, moment about the COM
  double ik_com_drift_m = 0.0;    ///< its force's drift beyond the initial state (comDriftBeyondInitialState)
  io::Storage ground_reactions;   ///< the applied loads at every frame
  /// Net joint moments (N·m, N), per kg, and joint powers (W) of the REA's motion and of the
  /// initial IK motion (rea/elim/joint_kinetics.hpp); the root rows' largest |τ| of each.
  io::Storage joint_moments, joint_moments_per_kg, joint_powers;
  io::Storage ik_joint_moments, ik_joint_moments_per_kg, ik_joint_powers;
  double root_rows_max = 0.0, ik_root_rows_max = 0.0;
  Eigen::MatrixXd accelerations;  ///< the closed loop's q̈ at every frame (frames x reduced n)
  /// rea.load_registration's result, when applied (the loads above are then the registered ones)
  std::optional<LoadRegistration> registration;
  Eigen::Vector3d unregistered_mean_moment = Eigen::Vector3d::Zero();  ///< before it, about the COM
  Eigen::Vector3d unregistered_mean_force = Eigen::Vector3d::Zero();   ///< the IK motion's, before it
  double unregistered_rms_moment = 0.0;  ///< the IK motion's RMS |moment| before it, about the COM
  std::string tilt_choice;  ///< whether the registration's tilt was kept, and the costs that chose, in words
  double ik_seconds = 0.0;
  CurveFit curve_fit;                            ///< how closely Eq. 3 follows the initial motion
  InitialResidualCheck initial_check;            ///< the initial motion's mean residuals, before registration
  StopReason warm_start_stop, solve_stop;        ///< why each solve stopped, in words
  std::vector<std::string> on_bounds;            ///< design variables on a bound at the solution
  QualityFlags quality;                          ///< joint limits and accelerations of the REA's motion
  std::vector<EstimatedStanceReport> estimated;  ///< the unmeasured stances' loads
  std::vector<RunWarning> warnings;
};

/// Loads model, marker set, trial and initial motion, builds the problem and solves it.
/// Throws DivergenceError (loop diverged at the start), io/model/config errors for input.
RunResult runRea(const RunConfig& cfg, const prep::TrialSpec& trial);

/// One trial of a run with several (`trials:` in the run config).
struct TrialInput {
  prep::TrialSpec trial;       ///< the `trial:` section, parsed at the door (rea/trial/trial.hpp)
  std::string initial_motion;  ///< this trial's IK result; empty: rea.initial_motion
  std::string name;            ///< output stem <output.name>_<name>; empty: the markers file's
};

/// Several trials in one run. With Mod 4 and more than one trial, one solve over all of them:
/// the model parameters are shared (SharedParameterProblem; the parameter-deviation weight is
/// split between the trials so that it counts once), each trial has its own initial state,
/// curves and gains and its own warm start. Otherwise each trial is solved on its own.
std::vector<RunResult> runReaTrials(const RunConfig& cfg, const std::vector<TrialInput>& trials);

/// Whether runReaTrials solves `trials` trials as one problem (Mod 4, more than one trial).
inline bool sharesParameters(const RunConfig& cfg, size_t trials) { return cfg.mods.parameters && trials > 1; }

/// The design variables of a run: with shared parameters each trial's own plus the parameters
/// once; otherwise the sum of the trials' layouts.
struct VariableCount {
  long total = 0;
  int shared = 0;  ///< the shared parameter block (0 without sharing)
};
VariableCount countVariables(const RunConfig& cfg, const std::vector<RunResult>& results);

}  // namespace rea::elim
