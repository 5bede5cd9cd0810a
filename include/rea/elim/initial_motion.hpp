// The data checked before the solve, where the dynamics are needed: the unmeasured stances'
// estimated contacts (Eq. 1e) of a trial window, and the pelvis residual the initial (IK) motion
// leaves under the loads — its mean over the window as a fraction of body weight, which no motion
// can absorb when it is large (a stance no plate measures, a mass that differs from the plates',
// a plate registered to the cameras off its place). rea_calibrate, rea_track and rea_ik run them.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/model/marker_set.hpp"
#include "rea/model/model.hpp"
#include "rea/ik/ik_run.hpp"
#include "rea/trial/trial.hpp"
#include "rea/elim/closed_loop.hpp"
#include "rea/elim/curves.hpp"

namespace rea::elim {

/// `rea.unmeasured_stance`: a foot on the ground where no load measures it (estimated_loads.hpp).
struct UnmeasuredStanceOptions {
  bool estimate = true;       ///< estimate: Eq. 1e's contact load; none: the loads as measured
  double cost_ratio = 100.0;  ///< κ
  double ramp_s = 0.02;
};

/// The window's stances that no load measures (prep::Trial::stances, from the feet's markers over
/// the whole trial), as Eq. 1e's estimated contacts, each only where no load on its foot is loaded;
/// one warning per stance into `warnings`. `frame_times` are the window's frames from its start t0.
EstimatedContacts estimatedContactsOf(const prep::Trial& trial, const model::Model& model,
                                      const model::MarkerSet& markers, const Eigen::VectorXd& frame_times, double t0,
                                      const UnmeasuredStanceOptions& options, std::vector<std::string>& warnings);

/// The initial motion's pelvis residual over the window (motionResidualsAboutCom of its Eq. 3 fit).
struct InitialResidualCheck {
  double weight_N = 0.0;                                          ///< the model's weight
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero();           ///< N, lab axes, estimated loads applied
  Eigen::Vector3d mean_moment_com = Eigen::Vector3d::Zero();      ///< N·m about the COM
  Eigen::Vector3d mean_force_measured = Eigen::Vector3d::Zero();  ///< N, the measured loads alone
  double rms_force = 0.0, rms_moment = 0.0;                       ///< N, N·m
  /// |mean force| / weight, and the horizontal mean moment as the COM offset it would take,
  /// |(Mx, Mz)| / weight (m).
  double mean_force_fraction = 0.0, com_offset_m = 0.0;
  /// ½ |mean force| / mass · T²: how far the mean residual force alone would move the
  /// whole-body centre of mass over the window (T) in a single-shooting rollout (m). The
  /// initial velocity absorbs a linear drift, nothing absorbs this one but the loads or the mass.
  double predicted_drift_m = 0.0;
  /// The whole residual force series, not only its mean: the largest distance (m) by which the
  /// loads would move the centre of mass away from the motion's over the window, after the best
  /// initial position and velocity (comDriftBeyondInitialState).
  double drift_beyond_initial_state_m = 0.0;
  std::vector<std::string> warnings;
};

/// How far a residual force series (frames x 3, N, at `times` s) moves a body of `mass` kg away
/// from the motion's path, beyond what an initial position and velocity can absorb: the largest
/// |x(t) − (a + b t)| over the frames, x the double integral of force / mass (trapezoids) and
/// a + b t its least-squares line (m). A single-shooting rollout of the REA follows the loads,
/// so this is the centre-of-mass error no initial state removes.
double comDriftBeyondInitialState(const Eigen::VectorXd& times, const Eigen::MatrixXd& force, double mass);

/// Thresholds of the warnings: a mean residual force above 5 % of body weight, a mean moment that
/// would need the whole-body centre of mass 10 mm or more from where model and markers put it,
/// a mean yaw moment above 3 N·m, a predicted drift (either figure) above 50 mm.
struct InitialResidualLimits {
  double force_fraction = 0.05;
  double com_offset_m = 0.010;
  double yaw_Nm = 3.0;
  double drift_m = 0.05;
};

/// The check of a motion given by its curves under `cl`'s loads (and estimated contacts);
/// `plate_mass_kg` (0: unknown) is named among the likely causes of a vertical mean force.
InitialResidualCheck checkInitialResiduals(const ClosedLoopModel& cl, const TrackedCurves& curves,
                                           const model::Parameters<double>& params, const Eigen::VectorXd& frame_times,
                                           double plate_mass_kg, const InitialResidualLimits& limits = {});

/// How closely Eq. 3's curves are to follow the initial motion (RMS over the window). One gait
/// cycle with the paper's 8 harmonics leaves at most 0.44 deg and 0.3 mm on the shared trials;
/// the treadmill's 3 s window (2.5 cycles) left 1.68 deg and 1.0 mm with 8.
constexpr double kCurveFitDeg = 1.0, kCurveFitMm = 3.0;

/// The RMS difference each reduced coordinate's curve may leave: kCurveFitDeg for a rotation,
/// kCurveFitMm for a translation.
Eigen::VectorXd curveTolerances(const model::Model& model, const dynamics::CoordinateReduction& red);

/// curves.harmonics: auto: the fewest harmonics, from the paper's 8, whose curves follow the
/// reduced coordinates `q_r` (frames × red.nReduced(), at `frame_times` from 0) within
/// curveTolerances.
int autoHarmonics(const model::Model& model, const dynamics::CoordinateReduction& red,
                  const Eigen::VectorXd& frame_times, const Eigen::MatrixXd& q_r);

/// rea_ik's check: the IK coordinates (frames × the model's coordinates, radians / m, at the
/// trial's marker frames) fitted by Eq. 3 (autoHarmonics) and checked under the trial's loads
/// with its unmeasured stances estimated. Without loads, nothing (an empty check).
InitialResidualCheck checkIkMotion(const model::Model& model, const model::MarkerSet& markers, const prep::Trial& trial,
                                   const Eigen::MatrixXd& q, double plate_mass_kg);

}  // namespace rea::elim
