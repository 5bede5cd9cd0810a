// A trial set up for the solve: model and loads, the initial motion, its residual check and the
// loads registered to it, the closed loop, the layout of the design variables and the problem.
#include "run_stages.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "rea/io/output_set.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/osim_writer.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/trial/trial_checks.hpp"
#include "rea/elim/initial_motion.hpp"
#include "rea/elim/joint_kinetics.hpp"

namespace rea::elim::detail {

namespace {

/// Full coordinates (frames x nv) of a .mot at the given times (io::sampleColumns: linear
/// between its rows), revolute ones in radians.
Eigen::MatrixXd motionAt(const std::string& path, const model::Model& model, const Eigen::VectorXd& times) {
  const io::Storage s = io::readStorage(path);
  std::vector<std::string> names;
  for (const model::Joint& j : model.joints) names.push_back(j.name);  // sampleColumns names a missing one
  Eigen::MatrixXd q = io::sampleColumns(s, names, times, path);
  for (int j = 0; j < model.nv(); ++j)
    if (s.inDegrees && model.joints[j].type == model::JointType::Revolute) q.col(j) *= M_PI / 180.0;
  return q;
}

/// rea.best_case's clusters, before the solve: each marker in the trial and the marker set,
/// all of a cluster on one body (the free-body fit after the solve needs that).
void checkBestCaseClusters(const RunConfig& cfg, const std::vector<TrackedMarker>& markers) {
  for (const auto& [name, list] : cfg.best_case) {
    int body = -1;
    for (const std::string& marker : list) {
      const auto m =
          std::find_if(markers.begin(), markers.end(), [&](const TrackedMarker& t) { return t.name == marker; });
      const std::string where = cfg.config_file + ": rea.best_case." + name + ": marker '" + marker + "'";
      if (m == markers.end()) throw io::InputError(where + " is not in both the marker set and the trial");
      if (body >= 0 && m->body != body) throw io::InputError(where + " is on another body than '" + list[0] + "'");
      body = m->body;
    }
  }
}

/// RK4 integrates the piecewise-linear loads to its order only when every force sample is a
/// step boundary; otherwise each sample inside a step costs accuracy (README: RK4 against
/// CVODES on the walking trial with its 600 Hz forces kept).
void warnIfLoadsOffGrid(const Eigen::VectorXd& load_times, const Eigen::VectorXd& frame_times, double t0,
                        const IntegratorOptions& o, std::vector<std::string>& warnings) {
  if (o.kind != Integrator::Rk4) return;
  const double h = (frame_times[frame_times.size() - 1] / (frame_times.size() - 1)) / o.substeps;
  const double T = frame_times[frame_times.size() - 1];
  int off = 0;
  for (int i = 0; i < load_times.size(); ++i) {
    const double t = load_times[i] - t0;
    if (t <= 0.0 || t >= T) continue;
    if (std::abs(t / h - std::round(t / h)) > 1e-6) ++off;
  }
  if (off > 0)
    warnings.push_back(std::to_string(off) + " ground-reaction samples fall inside RK4 steps (step " +
                       std::to_string(h) + " s): RK4 keeps its order through them only if the loads " +
                       "are smooth (synthetic ones); for measured plates set trial.resample_forces: " +
                       "markers, or rea.integrator.substeps to a multiple of the force rate / marker rate");
}

/// The harmonics of Eq. 3 for this window: `cfg.curve_harmonics`, or (0: auto) the fewest from
/// the paper's 8 that follow the initial motion within curveTolerances (autoHarmonics). A count
/// the window is too short for names the key's line and the window's.
int curveHarmonics(const RunConfig& cfg, const model::Model& model, const dynamics::CoordinateReduction& red,
                   const Eigen::VectorXd& times, const Eigen::MatrixXd& q_r, const std::string& window_where) {
  const int configured = cfg.curve_harmonics, frames = int(times.size()), most = maxHarmonicsFor(frames);
  if (configured > most)
    throw io::InputError(
        (cfg.curve_harmonics_where.empty() ? window_where + ": rea.curves.harmonics" : cfg.curve_harmonics_where) +
        " " + std::to_string(configured) + " needs at least " + std::to_string(curveTerms(configured) + 2) +
        " marker frames; the window holds " + std::to_string(frames) + " (at most " + std::to_string(most) +
        " harmonics; " + window_where + ")");
  if (configured > 0) return configured;
  return autoHarmonics(model, red, times, q_r);
}

/// The coordinates Eq. 3 follows least closely, with a warning where they are off by more than
/// curveTolerances allow.
CurveFit curveFitOf(const model::Model& model, const dynamics::CoordinateReduction& red, const TrackedCurves& curves,
                    const Eigen::VectorXd& times, const Eigen::MatrixXd& q_r, std::vector<std::string>& warnings) {
  CurveFit out;
  out.harmonics = curves.harmonics;
  const Eigen::VectorXd rms = curveFitRms(curves, times, q_r);
  for (int j = 0; j < red.nReduced(); ++j) {
    const model::Joint& joint = model.joints[red.independent()[j]];
    if (joint.type == model::JointType::Prismatic && 1000.0 * rms[j] > out.translation_rms_mm)
      out.translation_rms_mm = 1000.0 * rms[j], out.translation = joint.name;
    if (joint.type == model::JointType::Revolute && rms[j] * 180.0 / M_PI > out.rotation_rms_deg)
      out.rotation_rms_deg = rms[j] * 180.0 / M_PI, out.rotation = joint.name;
  }
  const double T = times.size() ? times[times.size() - 1] : 0.0;
  char line[400];
  if (out.rotation_rms_deg > kCurveFitDeg || out.translation_rms_mm > kCurveFitMm) {
    std::snprintf(line, sizeof line,
                  "Eq. 3's curves (%d harmonics of this %.2f s window) follow the initial motion only to %.2f deg "
                  "RMS (%s) and %.1f mm (%s): the REA tracks these curves, so the markers will be tracked no "
                  "closer; more harmonics (rea.curves.harmonics) or a window of about one gait cycle follow it better",
                  curves.harmonics, T, out.rotation_rms_deg, out.rotation.c_str(), out.translation_rms_mm,
                  out.translation.c_str());
    warnings.push_back(line);
  }
  return out;
}

/// The first track of `r` beyond the limits, in words ("" when none is).
std::string beyondRegistrationLimits(const LoadRegistrationOptions& o, const LoadRegistration& r) {
  for (const TrackRegistration& t : r.tracks) {
    const double cop = t.cop_offset.norm(), yaw = t.yaw_moment_at_weight;
    if (cop <= o.max_cop_m && std::abs(yaw) <= o.max_yaw_Nm) continue;
    std::ostringstream m;
    m << "a centre-of-pressure offset of " << 1000.0 * cop << " mm and a yaw moment of " << yaw
      << " N m at body weight on " << t.load << " (limits: max_cop_mm " << 1000.0 * o.max_cop_m
      << ", max_free_moment_Nm " << o.max_yaw_Nm << ")";
    return m.str();
  }
  return "";
}

/// The tilt of rea.load_registration.tilt, fitted to the initial motion's residual forces: one
/// per track in mode least_squares, else one for all; beyond max_tilt_deg the per-track fit
/// gives way to one for all, and that to none, each step warned.
LoadRegistration fitTilt(const LoadRegistrationOptions& o, const Eigen::VectorXd& frame_times,
                         const ClosedLoopModel& cl, const Eigen::MatrixXd& forces, double weight, RunResult& res) {
  const auto steepest = [&](const LoadRegistration& r) {
    const TrackRegistration* worst = &r.tracks.front();
    for (const TrackRegistration& t : r.tracks)
      if (t.tiltDeg(weight) > worst->tiltDeg(weight)) worst = &t;
    return worst;
  };
  const auto asks = [&](const TrackRegistration& t) {
    std::ostringstream m;
    m << "a tilt of " << t.tiltDeg(weight) << " deg (" << t.force_at_weight.norm() << " N at body weight) of " << t.load
      << " (limit: max_tilt_deg " << o.max_tilt_deg << ")";
    return m.str();
  };
  const bool per_track = o.mode == "least_squares";
  LoadRegistration r = tiltFromResiduals(cl.loads, frame_times, forces, weight, per_track);
  if (r.tracks.empty() || steepest(r)->tiltDeg(weight) <= o.max_tilt_deg) return r;
  if (per_track) {
    res.warnings.push_back({"registration", o.where + ": the per-track tilt asks " + asks(*steepest(r)) +
                                                ": one tilt of all tracks instead"});
    r = tiltFromResiduals(cl.loads, frame_times, forces, weight, false);
    if (steepest(r)->tiltDeg(weight) <= o.max_tilt_deg) return r;
  }
  res.warnings.push_back({"registration", o.where + ": the residual forces ask " + asks(*steepest(r)) +
                                              ": the forces are not tilted (check the plates' levelling and zero)"});
  return LoadRegistration::uniform(cl.loads, Eigen::Vector3d::Zero(), 0.0, weight);
}

/// rea.load_registration: the registration that zeroes the initial motion's mean residual
/// moment (and in mode least_squares fits its time series per track), after the tilt that
/// zeroes its mean horizontal residual force; the loop's loads are then the registered ones.
/// Beyond the configured limits the per-track fit gives way to the one registration of all
/// tracks, and that to the loads as measured, each step warned: a fit that far off is a data
/// problem to report, not a reason to refuse the trial (a running cycle whose last frames hold
/// the onset of a stance asked a 587 mm offset of that track).
void registerLoads(const LoadRegistrationOptions& o, const Eigen::VectorXd& frame_times, ClosedLoopModel& cl,
                   RunResult& res) {
  const Eigen::MatrixXd residuals = motionResidualsAboutCom(cl, res.initial.curves, res.initial.params, frame_times);
  Eigen::MatrixXd moments = residuals.rightCols(3);
  res.unregistered_mean_moment = moments.colwise().mean().transpose();
  res.unregistered_rms_moment = std::sqrt(moments.rowwise().squaredNorm().mean());
  res.unregistered_mean_force = residuals.leftCols(3).colwise().mean().transpose();
  const double weight = cl.model->totalMass() * cl.gravity.norm();
  const GroundLoads measured = cl.loads;
  const LoadRegistration tilt = o.fit_tilt ? fitTilt(o, frame_times, cl, residuals.leftCols(3), weight, res)
                                           : LoadRegistration::uniform(measured, Eigen::Vector3d::Zero(), 0.0, weight);
  if (o.fit_tilt) {  // the moments the tilted forces leave, about the same centre of mass
    cl.loads = registeredLoads(measured, tilt);
    moments = motionResidualsAboutCom(cl, res.initial.curves, res.initial.params, frame_times).rightCols(3);
  }
  LoadRegistration r = o.mode == "least_squares"
                           ? registrationFromResidualSeries(cl.loads, frame_times, moments, weight)
                           : registrationFromMeanResiduals(cl.loads, frame_times, moments, weight);
  std::string beyond = beyondRegistrationLimits(o, r);
  if (!beyond.empty() && o.mode == "least_squares") {
    res.warnings.push_back({"registration", o.where + ": the per-track fit asks " + beyond +
                                                ": one registration of all tracks (mode mean) instead"});
    r = registrationFromMeanResiduals(cl.loads, frame_times, moments, weight);
    beyond = beyondRegistrationLimits(o, r);
  }
  if (!beyond.empty()) {
    bool tilted = false;
    for (const TrackRegistration& t : tilt.tracks) tilted = tilted || t.force_at_weight.norm() > 0.0;
    res.warnings.push_back({"registration", o.where + ": the residuals ask " + beyond +
                                                (tilted ? ": the centres of pressure and free moments are used as "
                                                          "measured, the forces tilted (check the plates' placement)"
                                                        : ": the loads are used as measured (check the plates' "
                                                          "placement)")});
    if (!tilted) {
      cl.loads = measured;
      return;
    }
    r = LoadRegistration::uniform(measured, Eigen::Vector3d::Zero(), 0.0, weight);
  }
  for (size_t k = 0; k < r.tracks.size(); ++k) r.tracks[k].force_at_weight = tilt.tracks[k].force_at_weight;
  res.registration = r;
  cl.loads = registeredLoads(measured, r);
}

}  // namespace

/// The loads registered without the tilt, kept aside while the tilted ones are tried.
struct TiltChoice {
  GroundLoads plain_loads;
  std::optional<LoadRegistration> plain;
  std::vector<RunWarning> plain_warnings;
  double max_tilt_deg = 0.0;
};

/// rea.load_registration with its tilt: registered both without and with it (the loop's loads
/// the tilted ones). A tilt moves the whole-body centre of mass; whether the markers agree is
/// measured by chooseTilt, so the untilted registration is returned when a tilt was fitted.
std::optional<TiltChoice> registerLoadsTiltOrNot(const LoadRegistrationOptions& o, const Eigen::VectorXd& frame_times,
                                                 ClosedLoopModel& cl, RunResult& res) {
  if (!o.fit_tilt) {
    registerLoads(o, frame_times, cl, res);
    return std::nullopt;
  }
  const GroundLoads measured = cl.loads;
  const size_t w0 = res.warnings.size();
  LoadRegistrationOptions plain_options = o;
  plain_options.fit_tilt = false;
  registerLoads(plain_options, frame_times, cl, res);
  TiltChoice c{cl.loads, res.registration, {res.warnings.begin() + long(w0), res.warnings.end()}, 0.0};
  res.warnings.erase(res.warnings.begin() + long(w0), res.warnings.end());
  res.registration.reset();
  cl.loads = measured;
  registerLoads(o, frame_times, cl, res);
  const double W = cl.model->totalMass() * cl.gravity.norm();
  if (res.registration)
    for (const TrackRegistration& t : res.registration->tracks) c.max_tilt_deg = std::max(c.max_tilt_deg, t.tiltDeg(W));
  if (c.max_tilt_deg > 0.0) return c;
  return std::nullopt;
}

/// The initial state alone over the window (the original REA's variables) to convergence,
/// over a growing horizon (over the whole window at once where a stage diverges; from the
/// first stage's state instead, the synthetic subject ended at 6.2 mm against 1.8 mm).
SolveSummary solveStateOnly(const ReaProblem& problem, const Eigen::VectorXd& start, const SolveOptions& o) {
  SolveSummary s = solveOverHorizon(problem, start, o);
  if (!s.usable && s.strategy.find("diverged") != std::string::npos) {
    const std::string why = s.strategy;
    s = solve(problem, start, o);
    s.strategy = "whole window (" + why + ")";
  }
  return s;
}

/// Keeps the tilt (the loop's loads as they are) only where the original REA's variables track
/// the markers better with it than without: the mean horizontal residual force a tilt removes
/// can come from the plates (a belt's drag: the treadmill's state-only cost fell 3.54 to 0.66)
/// or from the motion itself (walking subject01: it rose 8.31 to 8.65). `untilted` solves again.
template <class Solve>
void chooseTilt(ClosedLoopModel& cl, TiltChoice& c, RunResult& res, SolveSummary& state_only, Solve untilted) {
  const GroundLoads tilted = cl.loads;
  cl.loads = c.plain_loads;
  SolveSummary plain = untilted();
  char line[300];
  const bool keep = state_only.usable && (!plain.usable || state_only.final_cost <= plain.final_cost);
  std::snprintf(line, sizeof line,
                "rea.load_registration.tilt: the loads %s tilted (up to %.2f deg): the original REA's variables "
                "reach cost %.6g with the tilt, %.6g without",
                keep ? "are" : "are not", c.max_tilt_deg, state_only.final_cost, plain.final_cost);
  const double extra = plain.wall_time_s;
  if (keep) {
    cl.loads = tilted;
  } else {
    std::swap(state_only, plain);
    res.registration = c.plain;
    std::vector<RunWarning> kept;
    for (const RunWarning& w : res.warnings)
      if (w.code != "registration") kept.push_back(w);
    kept.insert(kept.end(), c.plain_warnings.begin(), c.plain_warnings.end());
    res.warnings = kept;
  }
  state_only.wall_time_s += extra;
  state_only.strategy += std::string(" (") + line + ")";
  res.tilt_choice = line;
  std::fprintf(stderr, "  %s\n", line);
}

/// Loads the trial and its initial motion, fits the curves, builds layout and problem and runs
/// the initial-state warm start; `cost` is the trial's share of the cost weights.
std::unique_ptr<TrialSetup> prepareTrial(const RunConfig& cfg, const TrialInput& input, const CostWeights& cost) {
  auto setup = std::make_unique<TrialSetup>();
  RunResult& res = setup->res;
  const prep::TrialSpec& spec = input.trial;
  const std::string initial_motion = input.initial_motion.empty() ? cfg.initial_motion : input.initial_motion;
  res.model = model::loadUrdfFile(cfg.model_path);
  if (!res.model.hasSixDofRoot())
    throw model::ModelError(cfg.model_path +
                            ": the REA needs a 6-DOF pelvis root (3 prismatic + 3 revolute joints first)");
  if (!cfg.mod4.joints_where.empty())
    for (const std::string& name : cfg.mod4.joints)
      if (std::none_of(res.model.joints.begin(), res.model.joints.end(),
                       [&](const model::Joint& j) { return j.name == name; }))
        throw io::InputError(cfg.mod4.joints_where + ": joint '" + name + "' is not a coordinate of the model " +
                             cfg.model_path);
  res.marker_set = model::loadMarkerSet(cfg.marker_set_path);
  res.marker_set.checkAgainst(res.model);
  model::checkOsimNames(res.model, res.marker_set);  // the run writes a .osim: refuse before solving
  io::Warnings warnings;
  res.trial = prep::loadTrial(spec, prep::footMarkers(res.marker_set), &warnings);
  res.warnings.assign(warnings.begin(), warnings.end());
  const prep::Trial& trial = res.trial;
  res.trial_name = std::filesystem::path(trial.settings.markersFile).stem().string();
  res.label = input.name;
  if (!trial.hasForces())
    throw io::InputError(spec.where + ": the REA needs the trial's ground reactions (trial.forces)");
  const int frames = trial.markers.numFrames();
  if (frames < kMinWindowFrames) {
    throw io::InputError(
        spec.windowWhere + ": the window holds " + std::to_string(frames) + " marker frame(s); the REA's tracked " +
        "curves (Eq. 3: 20 coefficients, an initial value and an initial rate per coordinate) need at least " +
        std::to_string(kMinWindowFrames) + ": widen the window");
  }
  const double t0 = trial.markers.times[0];
  setup->t0 = t0;
  setup->frame_times = trial.markers.times.array() - t0;
  const Eigen::VectorXd& frame_times = setup->frame_times;
  const double T = frame_times[frames - 1];
  if (trial.loads.times[0] > t0 + 1e-6 || trial.loads.times[trial.loads.numSamples() - 1] < t0 + T - 1e-6)
    throw io::InputError(trial.settings.forcesFile + ": ground reactions do not cover the window");

  std::vector<std::string> notes;
  warnIfLoadsOffGrid(trial.loads.times, frame_times, t0, cfg.integrator, notes);
  addWarnings(res.warnings, "integrator", notes);
  const model::Model& model = res.model;
  BoundMarkers bound = bindMarkers(model, res.marker_set, trial.markers.names, cfg.weighting, cfg.mods.weights);
  res.markers = std::move(bound.markers);
  res.promotions = std::move(bound.promotions);
  addWarnings(res.warnings, "mod1", bound.warnings);
  checkBestCaseClusters(cfg, res.markers);
  Eigen::MatrixXd q_ik;
  const auto ik_start = std::chrono::steady_clock::now();
  if (!initial_motion.empty()) {
    q_ik = motionAt(initial_motion, model, trial.markers.times);
  } else {
    const prep::FrameIk ik(model, res.marker_set, trial.markers.names, cfg.ik_weights);
    q_ik = prep::solveSequence(ik, trial.markers).q;
  }
  res.ik_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ik_start).count();
  notes.clear();
  prep::fillUnobservedCoordinates(model, q_ik, notes);
  addWarnings(res.warnings, "initial_motion", notes);
  res.ik = sequenceFrom(model, res.markers, trial.markers, q_ik);

  setup->cl = std::make_unique<ClosedLoopModel>(model, GroundLoads::from(trial.loads, model, t0));
  notes.clear();
  setup->cl->estimated = estimatedContactsOf(res.trial, model, res.marker_set, frame_times, t0, cfg.unmeasured, notes);
  addWarnings(res.warnings, "stance", notes);
  const ClosedLoopModel& cl = *setup->cl;
  const dynamics::CoordinateReduction& red = cl.reduction;
  Eigen::MatrixXd q_r(frames, red.nReduced());
  for (int j = 0; j < red.nReduced(); ++j) q_r.col(j) = q_ik.col(red.independent()[j]);
  const int harmonics = curveHarmonics(cfg, model, red, frame_times, q_r, spec.windowWhere);
  res.initial.curves = fitCurves(frame_times, q_r, T, harmonics);
  notes.clear();
  res.curve_fit = curveFitOf(model, red, res.initial.curves, frame_times, q_r, notes);
  addWarnings(res.warnings, "curves", notes);
  res.initial.q0 = res.initial.curves.q0;
  res.initial.v0 = res.initial.curves.v0;
  res.initial.params = model.parameters;
  // The data checked before the solve: the residual the initial motion leaves (means over the
  // window, with the unmeasured stances' estimated loads), before any registration of the loads.
  const prep::PlateMass plates = prep::plateMass(trial, prep::footTracks(res.marker_set, trial.markers.names));
  res.initial_check =
      checkInitialResiduals(*setup->cl, res.initial.curves, res.initial.params, frame_times, plates.mass_kg);
  addWarnings(res.warnings, "initial_residuals", res.initial_check.warnings);
  setup->measured_loads = setup->cl->loads;
  std::optional<TiltChoice> tilt_choice;
  if (cfg.registration.enabled()) tilt_choice = registerLoadsTiltOrNot(cfg.registration, frame_times, *setup->cl, res);
  std::vector<std::string> names;
  for (int i : red.independent()) names.push_back(model.joints[i].name);
  setup->layout = std::make_unique<DesignLayout>(model, red, cfg.mods, paperGainGroups(names), cfg.gains, cfg.mod4,
                                                 res.initial, frame_times);
  const DesignLayout& layout = *setup->layout;
  res.layout_summary = layout.summary();
  res.layout_counts = layout.counts();
  res.variables = layout.variables();
  setup->problem =
      std::make_unique<ReaProblem>(cl, layout, res.markers, trial.markers, frame_times, cfg.integrator, cost);
  res.p0 = layout.initialVector();
  const bool warm = cfg.warm_start && (cfg.mods.curves || cfg.mods.gains || cfg.mods.parameters);
  const bool choose = tilt_choice.has_value();
  if (!warm && !choose) return setup;
  // The initial state first, alone (the original REA's 2n variables, cheap per iteration):
  // the whole-body motion is set by the ground reactions and the initial state, and a start
  // far from it (the IK curves' own initial state drifts by decimetres) slows the full solve.
  ModSwitches only_state;
  only_state.weights = cfg.mods.weights;
  const DesignLayout state_layout(model, red, only_state, paperGainGroups(names), cfg.gains, cfg.mod4, res.initial);
  const ReaProblem state_problem(cl, state_layout, res.markers, trial.markers, frame_times, cfg.integrator, cost);
  SolveOptions o = cfg.solver;
  o.max_iterations = warm ? cfg.warm_start_iterations : std::max(cfg.solver.max_iterations, 1);
  o.stage = "warm start";
  SolveSummary state_only = solveStateOnly(state_problem, state_layout.initialVector(), o);
  if (choose) {
    o.stage = "warm start, loads not tilted";
    chooseTilt(*setup->cl, *tilt_choice, res, state_only,
               [&] { return solveStateOnly(state_problem, state_layout.initialVector(), o); });
  }
  if (!warm) return setup;
  res.warm_start = state_only;
  const int n = red.nReduced();
  res.p0.segment(layout.offset(VarGroup::InitialQ), n) = res.warm_start.solution.head(n);
  res.p0.segment(layout.offset(VarGroup::InitialV), n) = res.warm_start.solution.segment(n, n);
  res.state_only = res.p0;
  return setup;
}

}  // namespace rea::elim::detail
