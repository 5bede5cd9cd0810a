#include "rea/elim/initial_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/QR>

#include "rea/trial/trial_checks.hpp"

namespace rea::elim {

namespace {

/// Sub-intervals of [a, b] in which no load on `body` is loaded (a stance a plate measures only
/// in part is estimated only where it does not).
std::vector<std::pair<double, double>> unloadedParts(const prep::Trial& trial, const std::string& body, double a,
                                                     double b) {
  std::vector<std::pair<double, double>> out;
  const io::GroundReactions& loads = trial.loads;
  auto loadedAt = [&](int k) {
    for (size_t i = 0; i < loads.forces.size(); ++i)
      if (loads.forces[i].body == body && trial.loaded[i][size_t(k)]) return true;
    return false;
  };
  double open = a;
  bool inside = true;  // inside an unloaded part
  for (int k = 0; k < loads.numSamples(); ++k) {
    const double t = loads.times[k];
    if (t < a || t > b) continue;
    const bool loaded = loadedAt(k);
    if (loaded && inside) {
      if (t > open) out.emplace_back(open, t);
      inside = false;
    } else if (!loaded && !inside) {
      open = t;
      inside = true;
    }
  }
  if (inside && b > open) out.emplace_back(open, b);
  return out;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[640];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

}  // namespace

double comDriftBeyondInitialState(const Eigen::VectorXd& times, const Eigen::MatrixXd& force, double mass) {
  const Eigen::Index n = times.size();
  if (n < 3 || force.rows() != n || force.cols() != 3 || !(mass > 0.0)) return 0.0;
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(n, 3), x = Eigen::MatrixXd::Zero(n, 3);
  for (Eigen::Index f = 1; f < n; ++f) {
    const double dt = times[f] - times[f - 1];
    v.row(f) = v.row(f - 1) + 0.5 * dt * (force.row(f) + force.row(f - 1)) / mass;
    x.row(f) = x.row(f - 1) + 0.5 * dt * (v.row(f) + v.row(f - 1));
  }
  Eigen::MatrixXd line(n, 2);
  line.col(0).setOnes();
  line.col(1) = times.array() - times[0];
  const Eigen::MatrixXd fitted = line * line.colPivHouseholderQr().solve(x);
  return (x - fitted).rowwise().norm().maxCoeff();
}

/// Coordinates the initial motion leaves without values (rea_ik writes nan where no marker
/// sees a coordinate, e.g. the arms of a lower-body marker set): the loop needs a whole-body
/// motion, so a coordinate with no value at all is held at 0 (the model's reference pose) and
/// gaps are bridged linearly (held at the ends), each with a warning.
EstimatedContacts estimatedContactsOf(const prep::Trial& trial, const model::Model& model,
                                      const model::MarkerSet& markers, const Eigen::VectorXd& frame_times, double t0,
                                      const UnmeasuredStanceOptions& options, std::vector<std::string>& warnings) {
  EstimatedContacts ec;
  ec.cost_ratio = options.cost_ratio;
  ec.ramp_s = options.ramp_s;
  ec.total_mass = model.totalMass();
  ec.times = frame_times;
  ec.markers = trial.markers.frames;
  if (!options.estimate || trial.markers.numFrames() == 0) return ec;
  const double first = trial.markers.times[0], last = trial.markers.times[trial.markers.numFrames() - 1];
  const std::vector<prep::FootTrack> feet = prep::footTracks(markers, trial.markers.names);
  for (const prep::Stance& stance : trial.stances) {
    if (stance.measured || stance.end < first || stance.start > last) continue;
    const auto foot =
        std::find_if(feet.begin(), feet.end(), [&](const prep::FootTrack& f) { return f.body == stance.body; });
    if (foot == feet.end()) continue;
    for (const auto& [a0, b0] : unloadedParts(trial, stance.body, stance.start, stance.end)) {
      const double a = std::max(a0, first), b = std::min(b0, last);
      if (b - a < 1e-9) continue;
      EstimatedStance st;
      st.link = stance.body;
      st.body = model.link(stance.body).body;
      st.start = a - t0;
      st.end = b - t0;
      st.columns = foot->columns;
      st.floor_height = stance.floor_height;
      // The load ramps in and out where the foot lands or lifts, not where the window (or a
      // measured part of the stance) cuts it.
      st.ramp_in = a == stance.start && a > first;
      st.ramp_out = b == stance.end && b < last;
      ec.stances.push_back(st);
      char line[320];
      std::snprintf(line, sizeof line,
                    "%s stands on the ground %.3f-%.3f s (its markers) where no load measures it: it "
                    "gets the contact load the root equations need (Eq. 1e; rea.unmeasured_stance)",
                    st.link.c_str(), a, b);
      warnings.push_back(line);
    }
  }
  return ec;
}

InitialResidualCheck checkInitialResiduals(const ClosedLoopModel& cl, const TrackedCurves& curves,
                                           const model::Parameters<double>& params, const Eigen::VectorXd& frame_times,
                                           double plate_mass_kg, const InitialResidualLimits& limits) {
  InitialResidualCheck out;
  const double mass = cl.model->totalMass();
  out.weight_N = mass * cl.gravity.norm();
  const Eigen::MatrixXd with = motionResidualsAboutCom(cl, curves, params, frame_times, true);
  out.mean_force = with.leftCols(3).colwise().mean().transpose();
  out.mean_moment_com = with.rightCols(3).colwise().mean().transpose();
  out.rms_force = std::sqrt(with.leftCols(3).rowwise().squaredNorm().mean());
  out.rms_moment = std::sqrt(with.rightCols(3).rowwise().squaredNorm().mean());
  out.mean_force_measured = cl.estimated.empty()
                                ? out.mean_force
                                : Eigen::Vector3d(motionResidualsAboutCom(cl, curves, params, frame_times, false)
                                                      .leftCols(3)
                                                      .colwise()
                                                      .mean()
                                                      .transpose());
  out.mean_force_fraction = out.mean_force.norm() / out.weight_N;
  out.com_offset_m = std::hypot(out.mean_moment_com.x(), out.mean_moment_com.z()) / out.weight_N;
  const Eigen::Vector3d& F = out.mean_force;
  const double T = frame_times.size() ? frame_times[frame_times.size() - 1] : 0.0;
  out.predicted_drift_m = 0.5 * F.norm() / mass * T * T;
  out.drift_beyond_initial_state_m = comDriftBeyondInitialState(frame_times, with.leftCols(3), mass);
  if (out.drift_beyond_initial_state_m > limits.drift_m && out.predicted_drift_m <= limits.drift_m)
    out.warnings.push_back(
        fmt("over this %.2f s window the residual force series would move the whole-body centre of mass "
            "up to %.0f mm away from the initial motion's, beyond what any initial state absorbs (its "
            "mean alone: %.0f mm): a shorter window, or loads and markers that agree better, keep it small",
            T, 1000.0 * out.drift_beyond_initial_state_m, 1000.0 * out.predicted_drift_m));
  if (out.predicted_drift_m > limits.drift_m)
    out.warnings.push_back(
        fmt("over this %.2f s window the mean residual force of %.1f N alone would move the "
            "whole-body centre of mass by %.0f mm (1/2 F/m T^2) in the REA's rollout: a "
            "window of one gait cycle, or loads and mass that agree better, keep it small",
            T, F.norm(), 1000.0 * out.predicted_drift_m));
  if (out.mean_force_fraction > limits.force_fraction) {
    std::string causes =
        "a stance no plate measures (see the stances above), loads on the wrong foot or "
        "a plate's zero offset";
    if (plate_mass_kg > 0.0)
      causes += fmt(", or the model's mass (%.1f kg) against the plates' (%.1f kg)", mass, plate_mass_kg);
    out.warnings.push_back(fmt("the initial motion leaves a mean pelvis residual force of (%.1f, %.1f, %.1f) N "
                               "over the window, %.1f %% of body weight, which no motion can absorb: likely ",
                               F.x(), F.y(), F.z(), 100.0 * out.mean_force_fraction) +
                           causes);
  }
  if (out.com_offset_m > limits.com_offset_m)
    out.warnings.push_back(
        fmt("the initial motion's mean pelvis residual moment about the centre of mass, "
            "(%.1f, %.1f) N m about the horizontal axes, would need the whole-body centre "
            "of mass %.0f mm from where model and markers put it: likely a plate registered "
            "off its place in the cameras' frame, or the model's centre of mass "
            "(rea.load_registration registers the loads)",
            out.mean_moment_com.x(), out.mean_moment_com.z(), 1000.0 * out.com_offset_m));
  if (std::abs(out.mean_moment_com.y()) > limits.yaw_Nm)
    out.warnings.push_back(
        fmt("the initial motion's mean pelvis residual yaw moment is %.1f N m: likely a "
            "plate's free-moment offset (rea.load_registration registers it)",
            out.mean_moment_com.y()));
  return out;
}

Eigen::VectorXd curveTolerances(const model::Model& model, const dynamics::CoordinateReduction& red) {
  Eigen::VectorXd tol(red.nReduced());
  for (int j = 0; j < red.nReduced(); ++j)
    tol[j] = model.joints[red.independent()[j]].type == model::JointType::Prismatic ? kCurveFitMm / 1000.0
                                                                                    : kCurveFitDeg * M_PI / 180.0;
  return tol;
}

int autoHarmonics(const model::Model& model, const dynamics::CoordinateReduction& red,
                  const Eigen::VectorXd& frame_times, const Eigen::MatrixXd& q_r) {
  return harmonicsToFollow(frame_times, q_r, frame_times[frame_times.size() - 1], curveTolerances(model, red));
}

InitialResidualCheck checkIkMotion(const model::Model& model, const model::MarkerSet& markers, const prep::Trial& trial,
                                   const Eigen::MatrixXd& q, double plate_mass_kg) {
  if (!trial.hasForces() || trial.markers.numFrames() < 3 || !model.hasSixDofRoot()) return {};
  const double t0 = trial.markers.times[0];
  const Eigen::VectorXd frame_times = trial.markers.times.array() - t0;
  ClosedLoopModel cl(model, GroundLoads::from(trial.loads, model, t0));
  std::vector<std::string> unused;
  cl.estimated = estimatedContactsOf(trial, model, markers, frame_times, t0, UnmeasuredStanceOptions{}, unused);
  Eigen::MatrixXd q_full = q;
  prep::fillUnobservedCoordinates(model, q_full, unused);
  const dynamics::CoordinateReduction& red = cl.reduction;
  Eigen::MatrixXd q_r(q_full.rows(), red.nReduced());
  for (int j = 0; j < red.nReduced(); ++j) q_r.col(j) = q_full.col(red.independent()[j]);
  const TrackedCurves curves =
      fitCurves(frame_times, q_r, frame_times[frame_times.size() - 1], autoHarmonics(model, red, frame_times, q_r));
  return checkInitialResiduals(cl, curves, model.parameters, frame_times, plate_mass_kg);
}

}  // namespace rea::elim
