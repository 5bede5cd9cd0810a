// A solved trial turned into its result: the motion and its marker errors, the loads applied and
// the residuals left, joint moments and powers, estimated loads and the quality flags.
#include "run_stages.hpp"

#include <algorithm>
#include <cstdio>

#include "rea/io/storage.hpp"
#include "rea/trial/trial_checks.hpp"
#include "rea/elim/initial_motion.hpp"
#include "rea/elim/joint_kinetics.hpp"

namespace rea::elim::detail {

namespace {

/// Residual load (dynamics::rootWrench of A q̈ + b − D y) and applied ground reactions at every
/// frame: the measured (or registered) tracks, then each unmeasured stance's estimated load
/// (Eq. 1e) as a track named "estimated_<foot>", zero outside its stance.
void frameLoads(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& times, double t0,
                const Rollout& ro, io::Storage& residuals, io::Storage& loads, Eigen::MatrixXd& accelerations,
                std::vector<dynamics::Wrenches<double>>& wrenches) {
  const int frames = int(times.size()), n = cl.n();
  ClosedLoopWork<double> work(cl);
  CurvePoint ref(n, point.curves.terms());
  Eigen::VectorXd qdd(n);
  residuals = io::Storage();
  residuals.name = "pelvis residual load";
  residuals.labels = {"residual_force_x",  "residual_force_y",  "residual_force_z",
                      "residual_moment_x", "residual_moment_y", "residual_moment_z"};
  residuals.time = times.array() + t0;
  residuals.data.resize(frames, 6);
  loads = io::Storage();
  loads.name = "ground reactions applied by the REA";
  std::vector<std::string> tracks;
  for (const GroundLoads::Track& tr : cl.loads.tracks) tracks.push_back(tr.name);
  for (const EstimatedStance& st : cl.estimated.stances) tracks.push_back(estimatedTrackName(st.link));
  std::sort(tracks.begin() + cl.loads.tracks.size(), tracks.end());
  tracks.erase(std::unique(tracks.begin() + cl.loads.tracks.size(), tracks.end()), tracks.end());
  for (const std::string& name : tracks)
    for (const char* part : {"force_v", "point_p", "torque_"})
      for (const char* axis : {"x", "y", "z"}) loads.labels.push_back(name + "_" + part + axis);
  loads.time = residuals.time;
  loads.data.setZero(frames, loads.labels.size());
  dynamics::Wrenches<double> w(cl.loads.tracks.size());
  accelerations.resize(frames, n);
  wrenches.assign(size_t(frames), {});
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd q = ro.q.row(f).transpose(), v = ro.v.row(f).transpose();
    point.curves.evaluate(times[f], ref);
    closedLoopAcceleration<double>(cl, point.params, times[f], q, v, ref, point.kp, point.kv, work, qdd);
    accelerations.row(f) = qdd.transpose();
    const Vec6<double> r = work.A * qdd + work.b - work.Fw;
    const Vec6<double> wr = dynamics::rootWrench(work.data, r);
    residuals.data.block<1, 3>(f, 0) = wr.tail<3>().transpose();
    residuals.data.block<1, 3>(f, 3) = wr.head<3>().transpose();
    cl.loads.at(times[f], w);
    wrenches[size_t(f)] = w;
    for (size_t k = 0; k < w.size(); ++k) {
      loads.data.block<1, 3>(f, 9 * k) = w[k].force.transpose();
      // Reported as the data are: force at the centre of pressure plus the free moment.
      const Eigen::Vector3d p = cl.loads.pointAt(times[f], int(k));
      loads.data.block<1, 3>(f, 9 * k + 3) = p.transpose();
      loads.data.block<1, 3>(f, 9 * k + 6) = (w[k].moment - p.cross(w[k].force)).transpose();
    }
    if (!work.est.any) continue;
    const Mat6<double> St = rootSubspaces(work.data);
    for (size_t k = 0; k < cl.estimated.stances.size(); ++k) {
      const EstimatedStance& st = cl.estimated.stances[k];
      const Vec6<double> wrench = estimatedWrench(cl.estimated, work.est.stances[k], St, work.y);
      if (wrench.isZero(0.0)) continue;
      dynamics::ExternalWrench<double> e;  // at the origin: [moment about it; force]
      e.body = st.body;
      e.force = wrench.tail<3>();
      e.moment = wrench.head<3>();
      wrenches[size_t(f)].push_back(e);
      const ContactLoad c = contactLoadOf(wrench, st.floor_height);
      const int col = loads.columnIndex(estimatedTrackName(st.link) + "_force_vx");
      loads.data.block<1, 3>(f, col) = c.force.transpose();
      loads.data.block<1, 3>(f, col + 3) = c.cop.transpose();
      loads.data(f, col + 7) = c.free_moment;
    }
  }
}

/// The initial (IK) motion's pelvis residual load as a storage (motionResidualsAboutCom).
io::Storage initialMotionResiduals(const ClosedLoopModel& cl, const DesignPoint& initial, const Eigen::VectorXd& times,
                                   double t0) {
  io::Storage s;
  s.name = "pelvis residual load of the initial (IK) motion, moment about the centre of mass";
  s.labels = {"residual_force_x",      "residual_force_y",      "residual_force_z",
              "residual_moment_com_x", "residual_moment_com_y", "residual_moment_com_z"};
  s.time = times.array() + t0;
  s.data = motionResidualsAboutCom(cl, initial.curves, initial.params, times);
  return s;
}

/// Above this peak (in body weights) an estimated foot load is flagged as implausible.
constexpr double kPlausibleFootLoadBw = 3.0;

/// Joint moments and powers of the REA's motion (calibrated model, the loads it applied) and of
/// the initial motion (the Eq. 3 fit of IK, the model as given, the loads as measured): what a
/// lab gets with the REA and without it. The root rows of the first are the eliminated residual.
void jointKineticsOf(TrialSetup& setup, const Eigen::MatrixXd& q_full, const Eigen::MatrixXd& qdd_full,
                     const std::vector<dynamics::Wrenches<double>>& wrenches) {
  RunResult& res = setup.res;
  const ClosedLoopModel& cl = *setup.cl;
  const dynamics::CoordinateReduction& red = cl.reduction;
  const int frames = int(q_full.rows()), nv = res.model.nv(), n = red.nReduced();
  const Eigen::VectorXd times = setup.frame_times.array() + setup.t0;
  const double mass = res.model.totalMass();
  Eigen::MatrixXd qd_full(frames, nv), q0(frames, nv), v0(frames, nv), a0(frames, nv);
  Eigen::VectorXd x;
  CurvePoint ref(n, res.initial.curves.terms());
  dynamics::Wrenches<double> w(setup.measured_loads.tracks.size());
  std::vector<dynamics::Wrenches<double>> measured(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    red.expandVelocities(Eigen::VectorXd(res.rollout.v.row(f).transpose()), x);
    qd_full.row(f) = x.transpose();
    res.initial.curves.evaluate(setup.frame_times[f], ref);
    red.expandPositions(ref.q, x);
    q0.row(f) = x.transpose();
    red.expandVelocities(ref.v, x);
    v0.row(f) = x.transpose();
    red.expandVelocities(ref.a, x);
    a0.row(f) = x.transpose();
    setup.measured_loads.at(setup.frame_times[f], w);
    measured[size_t(f)] = w;
  }
  const JointKinetics rea =
      jointKinetics(res.model, res.final_point.params, q_full, qd_full, qdd_full, wrenches, cl.gravity);
  const JointKinetics ik = jointKinetics(res.model, res.initial.params, q0, v0, a0, measured, cl.gravity);
  res.root_rows_max = rea.tau.leftCols(6).cwiseAbs().maxCoeff();
  res.ik_root_rows_max = ik.tau.leftCols(6).cwiseAbs().maxCoeff();
  const std::string of_rea = "of the REA's motion (inverse dynamics, calibrated model, the loads it applied)";
  const std::string of_ik = "of the initial IK motion (inverse dynamics, the model as given, the loads as measured)";
  res.joint_moments = jointMomentsStorage(res.model, times, rea.tau, "net joint moments " + of_rea);
  res.joint_moments_per_kg = jointMomentsStorage(res.model, times, rea.tau, "net joint moments per kg " + of_rea, mass);
  res.joint_powers = jointPowersStorage(res.model, times, rea.power, "joint powers " + of_rea);
  res.ik_joint_moments = jointMomentsStorage(res.model, times, ik.tau, "net joint moments " + of_ik);
  res.ik_joint_moments_per_kg =
      jointMomentsStorage(res.model, times, ik.tau, "net joint moments per kg " + of_ik, mass);
  res.ik_joint_powers = jointPowersStorage(res.model, times, ik.power, "joint powers " + of_ik);
}

}  // namespace

/// The rollout at the solution and everything the outputs are made of.
RunResult finishTrial(const RunConfig& cfg, TrialSetup& setup, const Eigen::VectorXd& solution,
                      const SolveSummary& summary) {
  RunResult& res = setup.res;
  const model::Model& model = res.model;
  const ClosedLoopModel& cl = *setup.cl;
  const dynamics::CoordinateReduction& red = cl.reduction;
  const Eigen::VectorXd& frame_times = setup.frame_times;
  const prep::Trial& trial = res.trial;
  const int frames = int(frame_times.size());
  res.solve = summary;
  res.solution = solution;
  setup.layout->scatter(res.solution, res.final_point);
  // The result's own free edges (Eq. 1e), not the schedule the last Jacobian froze.
  cl.estimated.schedule = EdgeSchedule();
  res.rollout = rollout(cl, res.final_point, frame_times, cfg.integrator);
  Eigen::MatrixXd q_full(frames, model.nv());
  Eigen::VectorXd qf;
  for (int f = 0; f < frames; ++f) {
    red.expandPositions(Eigen::VectorXd(res.rollout.q.row(f).transpose()), qf);
    q_full.row(f) = qf.transpose();
  }
  std::vector<dynamics::Wrenches<double>> wrenches;
  frameLoads(cl, res.final_point, frame_times, setup.t0, res.rollout, res.residuals, res.ground_reactions,
             res.accelerations, wrenches);
  res.initial_residuals = initialMotionResiduals(cl, res.initial, frame_times, setup.t0);
  res.ik_com_drift_m = comDriftBeyondInitialState(res.initial_residuals.time, res.initial_residuals.data.leftCols(3),
                                                  res.model.totalMass());
  model::Model calibrated = model;
  calibrated.parameters = res.final_point.params;
  res.rea = sequenceFrom(calibrated, res.markers, trial.markers, q_full);
  // How good it is, in words: convergence, bounds, joint limits, accelerations.
  res.solve_stop = stopReason(res.solve, cfg.solver);
  if (res.warm_start.iterations > 0 || !res.warm_start.termination.empty()) {
    SolveOptions o = cfg.solver;
    o.max_iterations = cfg.warm_start_iterations;
    res.warm_start_stop = stopReason(res.warm_start, o);
  }
  res.on_bounds = variablesOnBounds(res.variables, res.solution);
  Eigen::MatrixXd qdd_full(frames, model.nv());
  for (int f = 0; f < frames; ++f) {
    red.expandVelocities(Eigen::VectorXd(res.accelerations.row(f).transpose()), qf);
    qdd_full.row(f) = qf.transpose();
  }
  res.quality = qualityOf(model, trial.markers.times, q_full, qdd_full);
  jointKineticsOf(setup, q_full, qdd_full, wrenches);
  for (const EstimatedStance& st : cl.estimated.stances) {
    EstimatedStanceReport e{st.link, st.start + setup.t0, st.end + setup.t0, 0.0, 0.0};
    const int col = res.ground_reactions.columnIndex(estimatedTrackName(st.link) + "_force_vy");
    int count = 0;
    for (int f = 0; f < frames && col >= 0; ++f) {
      if (frame_times[f] < st.start || frame_times[f] > st.end) continue;
      const double fy = res.ground_reactions.data(f, col);
      e.max_vertical_N = std::max(e.max_vertical_N, fy);
      e.mean_vertical_N += fy;
      ++count;
    }
    if (count) e.mean_vertical_N /= count;
    res.estimated.push_back(e);
    // Walking and running feet carry at most about 3 body weights; more is the elimination
    // putting a drift of the motion into the load (a stance the markers see too briefly).
    const double weight = model.totalMass() * cl.gravity.norm();
    if (e.max_vertical_N > kPlausibleFootLoadBw * weight) {
      char line[300];
      std::snprintf(
          line, sizeof line,
          "the estimated load on %s (%.2f-%.2f s) peaks at %.0f N, %.1f body weights: implausible for one foot; "
          "check that stance against the markers and the plates",
          e.link.c_str(), e.start_s, e.end_s, e.max_vertical_N, e.max_vertical_N / weight);
      res.quality.flags.push_back(line);
    }
  }
  if (!res.solve_stop.converged) res.warnings.push_back({"solve", "the solve " + res.solve_stop.words});
  addWarnings(res.warnings, "quality", res.quality.flags);
  // Free-body best case of each configured cluster, beside the REA's error for it.
  std::vector<std::pair<std::string, std::vector<std::string>>> clusters(cfg.best_case.begin(), cfg.best_case.end());
  if (clusters.empty()) clusters = hindfootClusters(res.markers);
  if (!clusters.empty()) {
    const prep::FrameIk ik(model, res.marker_set, trial.markers.names, cfg.ik_weights);
    for (const auto& [name, list] : clusters) {
      if (list.size() < 3) {  // the automatic clusters of a marker set with few foot markers
        res.warnings.push_back({"best_case", name + ": " + std::to_string(list.size()) +
                                                 " hindfoot marker(s); the free-body best case needs 3, not reported " +
                                                 "(name three with rea.best_case)"});
        continue;
      }
      prep::BestCaseRow row;
      row.name = name;
      row.markers = list;
      row.best = prep::statsOf(prep::freeBodyErrors(ik, trial.markers, list));
      row.ik = prep::markerStats(res.rea, list);
      res.best_case.push_back(row);
    }
  }
  return std::move(res);
}

}  // namespace rea::elim::detail
