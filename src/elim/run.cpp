#include "rea/elim/run.hpp"

#include "rea/model/osim_writer.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <thread>

#include "rea/io/output_set.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/prep/trial_checks.hpp"
#include "rea/elim/initial_motion.hpp"
#include "rea/elim/joint_kinetics.hpp"

namespace rea::elim {

using config::ConfigNode;

namespace {

/// Full coordinates (frames x nv) of a .mot at the given times (linear interpolation).
Eigen::MatrixXd motionAt(const std::string& path, const model::Model& model, const Eigen::VectorXd& times) {
  const io::Storage s = io::readStorage(path);
  for (int i = 1; i < s.numRows(); ++i)
    if (!(s.time[i] > s.time[i - 1]))
      throw io::InputError(path + ": data row " + std::to_string(i + 1) + " has time " + std::to_string(s.time[i]) +
                           " s, not after the row before it (" + std::to_string(s.time[i - 1]) +
                           " s): expected strictly increasing times");
  if (s.numRows() < 2) throw io::InputError(path + ": fewer than two rows (expected a motion over the window)");
  Eigen::MatrixXd q(times.size(), model.nv());
  for (int j = 0; j < model.nv(); ++j) {
    const std::string& name = model.joints[j].name;
    if (s.columnIndex(name) < 0) throw io::InputError(path + ": no column '" + name + "' (the model's coordinate)");
    Eigen::VectorXd c = s.column(name);
    if (s.inDegrees && model.joints[j].type == model::JointType::Revolute) c *= M_PI / 180.0;
    for (int f = 0; f < times.size(); ++f) {
      const double t = times[f];
      if (t < s.time[0] - 1e-6 || t > s.time[s.numRows() - 1] + 1e-6)
        throw io::InputError(path + ": covers " + std::to_string(s.time[0]) + "-" +
                             std::to_string(s.time[s.numRows() - 1]) + " s, the window needs " + std::to_string(t) +
                             " s");
      int i = int(std::upper_bound(s.time.data(), s.time.data() + s.numRows(), t) - s.time.data()) - 1;
      i = std::clamp(i, 0, s.numRows() - 2);
      const double w = std::clamp((t - s.time[i]) / (s.time[i + 1] - s.time[i]), 0.0, 1.0);
      q(f, j) = (1 - w) * c[i] + w * c[i + 1];
    }
  }
  return q;
}

prep::IkSequence sequenceFrom(const model::Model& model, const std::vector<TrackedMarker>& markers,
                              const io::MarkerTable& table, const Eigen::MatrixXd& q_full) {
  prep::IkSequence s;
  s.coordinates = model.coordinateNames();
  for (const model::Joint& j : model.joints) s.rotational.push_back(j.type == model::JointType::Revolute);
  s.times = table.times;
  s.q = q_full;
  for (const TrackedMarker& m : markers) {
    s.markers.push_back(m.name);
    s.groups.push_back(m.group);
  }
  const int frames = table.numFrames(), M = int(markers.size());
  s.errors.resize(frames, M);
  s.model_markers.resize(frames, 3 * M);
  dynamics::Data<double> data(model);
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd q = q_full.row(f).transpose();
    dynamics::forwardKinematics(model, model.parameters, data, q);
    for (int k = 0; k < M; ++k) {
      const Vec3<double> x = dynamics::pointPosition(data, markers[k].body, markers[k].offset);
      s.model_markers.block<1, 3>(f, 3 * k) = x.transpose();
      const Eigen::Vector3d meas = table.frames[f].col(markers[k].column);
      s.errors(f, k) = meas.allFinite() ? (x - meas).norm() : NAN;
    }
  }
  return s;
}

/// Residual load (dynamics::rootWrench of A q̈ + b − D y) and applied ground reactions at every
/// frame: the measured (or registered) tracks, then each unmeasured stance's estimated load
/// (Eq. 1e) as a track named "estimated_<foot>", zero outside its stance.
void frameLoads(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& times, double t0,
                const Rollout& ro, io::Storage& residuals, io::Storage& loads, Eigen::MatrixXd& accelerations,
                std::vector<dynamics::Wrenches<double>>& wrenches) {
  const int frames = int(times.size()), n = cl.n();
  ClosedLoopWork<double> work(cl);
  CurvePoint ref(n);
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

/// Above this peak (in body weights) an estimated foot load is flagged as implausible.
constexpr double kPlausibleFootLoadBw = 3.0;

/// One trial between loading and writing: what the solve of it (alone or with others) needs.
/// Heap-held and never moved: the closed loop, layout and problem point into `res.model`.
struct TrialSetup {
  RunResult res;
  Eigen::VectorXd frame_times;
  double t0 = 0.0;
  std::unique_ptr<ClosedLoopModel> cl;
  GroundLoads measured_loads;  ///< before any registration: a lab's plain inverse dynamics uses these
  std::unique_ptr<DesignLayout> layout;
  std::unique_ptr<ReaProblem> problem;
};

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

/// rea.load_registration: the registration that zeroes the initial motion's mean residual
/// moment (and in mode least_squares fits its time series per track); the loop's loads are then
/// the registered ones. Beyond the configured limits the per-track fit gives way to the one
/// registration of all tracks, and that to the loads as measured, each step warned: a fit
/// that far off is a data problem to report, not a reason to refuse the trial (a running cycle
/// whose last frames hold the onset of a stance asked a 587 mm offset of that track).
void registerLoads(const LoadRegistrationOptions& o, const Eigen::VectorXd& frame_times, ClosedLoopModel& cl,
                   RunResult& res) {
  const Eigen::MatrixXd moments =
      motionResidualsAboutCom(cl, res.initial.curves, res.initial.params, frame_times).rightCols(3);
  res.unregistered_mean_moment = moments.colwise().mean().transpose();
  res.unregistered_rms_moment = std::sqrt(moments.rowwise().squaredNorm().mean());
  const double weight = cl.model->totalMass() * cl.gravity.norm();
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
    res.warnings.push_back({"registration", o.where + ": the residuals ask " + beyond +
                                                ": the loads are used as measured (check the plates' placement)"});
    return;
  }
  res.registration = r;
  cl.loads = registeredLoads(cl.loads, r);
}

/// A solve resumed (the next horizon stage) adds to the one before it.
void accumulate(SolveSummary& total, const SolveSummary& next) {
  const int iterations = total.iterations + next.iterations;
  const double wall = total.wall_time_s + next.wall_time_s, jac = total.jacobian_time_s + next.jacobian_time_s;
  const int evals = total.jacobian_evaluations + next.jacobian_evaluations;
  const double initial = total.initial_cost, ridge = std::max(total.ridge, next.ridge);
  total = next;
  total.iterations = iterations;
  total.wall_time_s = wall;
  total.jacobian_time_s = jac;
  total.jacobian_evaluations = evals;
  total.initial_cost = initial;
  total.ridge = ridge;
}

/// The frames of each stage of a growing horizon: from `start_s` of the window, `growth` times
/// longer each stage, the last the whole window (a stage within 25 % of it is merged into it).
std::vector<int> horizonStages(const Eigen::VectorXd& frame_times, double start_s, double growth) {
  const int frames = int(frame_times.size());
  std::vector<int> out;
  if (start_s > 0.0 && growth > 1.0)
    for (double h = start_s; h < 0.75 * frame_times[frames - 1]; h *= growth) {
      const int k = int(std::upper_bound(frame_times.data(), frame_times.data() + frames, h) - frame_times.data());
      if (k >= kMinWindowFrames && (out.empty() || k > out.back())) out.push_back(k);
    }
  out.push_back(frames);
  return out;
}

/// Levenberg–Marquardt over a growing horizon (ReaProblem::setHorizon): each stage starts where
/// the last ended; the last covers the whole window. Stages before the last stop at a looser
/// function tolerance (each only prepares the next) and within `stage_iterations`. A stage
/// whose start diverges over its longer horizon ends the attempt: `usable` false, `strategy` says
/// where (curves fitted over a short horizon are free beyond it; stages put in halfway were
/// tried: on the synthetic subject four of them diverged too, at twice the time).
SolveSummary solveOverHorizon(const ReaProblem& problem, const Eigen::VectorXd& p0, const SolveOptions& options) {
  const std::vector<int> stages = horizonStages(problem.frameTimes(), options.horizon_start_s, options.horizon_growth);
  SolveSummary total;
  Eigen::VectorXd p = p0;
  for (size_t k = 0; k < stages.size(); ++k) {
    problem.setHorizon(stages[k]);
    SolveOptions o = options;
    if (stages.size() > 1)
      o.stage = options.stage + ", horizon " + std::to_string(k + 1) + " of " + std::to_string(stages.size());
    if (k + 1 < stages.size()) {
      o.max_iterations = std::min(options.max_iterations, options.horizon_stage_iterations);
      o.function_tolerance = std::max(options.function_tolerance, options.horizon_stage_tolerance);
    }
    SolveSummary stage;
    try {
      stage = solve(problem, p, o);
    } catch (const DivergenceError&) {
      problem.setHorizon(int(problem.frameTimes().size()));
      total.usable = false;
      total.solution = p;
      total.strategy = "growing horizon: the start of stage " + std::to_string(k + 1) + " of " +
                       std::to_string(stages.size()) + " diverged over its longer horizon";
      return total;
    }
    p = stage.solution;
    if (k == 0)
      total = stage;
    else
      accumulate(total, stage);
  }
  problem.setHorizon(int(problem.frameTimes().size()));
  total.horizon_stages = int(stages.size());
  total.strategy =
      stages.size() > 1 ? "growing horizon (" + std::to_string(stages.size()) + " stages)" : "whole window";
  return total;
}

void addWarnings(std::vector<RunWarning>& to, const std::string& code, const std::vector<std::string>& from) {
  for (const std::string& m : from) to.push_back({code, m});
}

/// ½|r|² at p, each evaluation with its own Eq. 1e edges (no schedule frozen by a Jacobian).
double trueCost(const ReaProblem& problem, const Eigen::VectorXd& p) {
  problem.closedLoop().estimated.schedule = EdgeSchedule();
  Eigen::VectorXd r;
  try {
    problem.residuals(p, r);
  } catch (const DivergenceError&) {
    return std::numeric_limits<double>::infinity();
  }
  return 0.5 * r.squaredNorm();
}

/// The enhanced REA holds every variable of the original REA, so it must not end above the cost
/// those alone reach (the warm start's, over the whole window); where it would (a solve stopped
/// by its cap, a poor start), the state-only solution is the result, with a warning saying so.
void keepTheBetterOfStateOnly(TrialSetup& s, SolveSummary& summary) {
  RunResult& res = s.res;
  res.final_true_cost = trueCost(*s.problem, summary.solution);
  if (res.state_only.size() == 0) return;
  res.state_only_cost = trueCost(*s.problem, res.state_only);
  if (res.final_true_cost <= res.state_only_cost) return;
  char line[400];
  std::snprintf(line, sizeof line,
                "the enhanced solve ended at cost %.6g, above the %.6g the original REA's variables reach alone "
                "(%s): the result is that state-only solution",
                res.final_true_cost, res.state_only_cost, summary.termination.c_str());
  res.warnings.push_back({"solve", line});
  res.fell_back_to_state_only = true;
  summary.solution = res.state_only;
  res.final_true_cost = res.state_only_cost;
}

/// The enhanced solve from the warm start (`options.strategy`). By default ("both") over the
/// whole window (the paper's solve) and over a growing horizon, the lower true cost kept:
/// neither wins everywhere. On every shared window with more than one stage the horizon ended
/// lower (walking 11.0 against 12.8 mm, stair 7.5 against 14.9 mm capped); on the synthetic
/// subject the whole window did (noise-free 0.1 against 1.7 mm; 1 mm noise at a cap of 20
/// iterations 1.9 against 6.3 mm, where the horizon ended above the original REA).
/// "horizon" and "whole" run one (half the time).
SolveSummary solveMain(TrialSetup& s, const SolveOptions& given) {
  const double inf = std::numeric_limits<double>::infinity();
  SolveOptions options = given;
  options.stage = "main solve";
  const auto wholeWindow = [&](double bar) {
    SolveOptions o = options;
    o.stage += ", whole window";
    o.abandon_above = bar;
    SolveSummary whole = solve(*s.problem, s.res.p0, o);
    whole.strategy = "whole window";
    return whole;
  };
  if (options.strategy == "whole" ||
      horizonStages(s.problem->frameTimes(), options.horizon_start_s, options.horizon_growth).size() <= 1)
    return wholeWindow(inf);
  if (options.strategy == "horizon") {
    SolveSummary grown = solveOverHorizon(*s.problem, s.res.p0, options);
    if (grown.usable) return grown;
    SolveSummary whole = wholeWindow(inf);
    whole.strategy += " (" + grown.strategy + ")";
    whole.wall_time_s += grown.wall_time_s;
    whole.iterations += grown.iterations;
    return whole;
  }
  // The growing horizon first (it ended lower on every shared window); the whole-window solve
  // then stops once it is projected to end above that cost (walking right: after 9 of the 52
  // iterations it would have run), so the second solve costs little where it cannot win.
  SolveSummary grown = solveOverHorizon(*s.problem, s.res.p0, options);
  const double grown_cost = grown.usable ? trueCost(*s.problem, grown.solution) : inf;
  SolveSummary whole = wholeWindow(grown_cost);
  const double whole_cost = trueCost(*s.problem, whole.solution);
  if (whole.abandoned)
    whole.strategy += ", stopped after " + std::to_string(whole.iterations) +
                      " iterations as projected to end above the growing horizon's cost";
  SolveSummary& best = grown_cost < whole_cost ? grown : whole;
  const SolveSummary& other = grown_cost < whole_cost ? whole : grown;
  char costs[160];
  std::snprintf(costs, sizeof costs, " (kept: cost %.6g; %s: %.6g)", std::min(whole_cost, grown_cost),
                other.strategy.c_str(), std::max(whole_cost, grown_cost));
  best.strategy += costs;
  best.wall_time_s += other.wall_time_s;
  best.iterations += other.iterations;
  return best;
}

/// Loads the trial and its initial motion, fits the curves, builds layout and problem and runs
/// the initial-state warm start; `cost` is the trial's share of the cost weights.
std::unique_ptr<TrialSetup> prepareTrial(const RunConfig& cfg, const TrialInput& input, const CostWeights& cost) {
  auto setup = std::make_unique<TrialSetup>();
  RunResult& res = setup->res;
  const config::ConfigNode& trial_node = input.trial_node;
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
  res.trial = prep::loadTrial(trial_node, prep::footMarkers(res.marker_set), &warnings);
  res.warnings.assign(warnings.begin(), warnings.end());
  const prep::Trial& trial = res.trial;
  res.trial_name = std::filesystem::path(trial.settings.markersFile).stem().string();
  res.label = input.name;
  if (!trial.hasForces())
    throw io::InputError(trial_node.where() + ": the REA needs the trial's ground reactions (trial.forces)");
  const int frames = trial.markers.numFrames();
  if (frames < kMinWindowFrames) {
    const std::string key = trial_node.has("window") ? trial_node["window"].where() : trial_node.where() + ".window";
    throw io::InputError(
        key + ": the window holds " + std::to_string(frames) + " marker frame(s); the REA's tracked " +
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
  fillUnobservedCoordinates(model, q_ik, notes);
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
  res.initial.curves = fitCurves(frame_times, q_r, T);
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
  if (cfg.registration.enabled()) registerLoads(cfg.registration, frame_times, *setup->cl, res);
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
  if (cfg.warm_start && (cfg.mods.curves || cfg.mods.gains || cfg.mods.parameters)) {
    // The initial state first, alone (the original REA's 2n variables, cheap per iteration):
    // the whole-body motion is set by the ground reactions and the initial state, and a start
    // far from it (the IK curves' own initial state drifts by decimetres) slows the full solve.
    ModSwitches only_state;
    only_state.weights = cfg.mods.weights;
    const DesignLayout state_layout(model, red, only_state, paperGainGroups(names), cfg.gains, cfg.mod4, res.initial);
    const ReaProblem state_problem(cl, state_layout, res.markers, trial.markers, frame_times, cfg.integrator, cost);
    SolveOptions o = cfg.solver;
    o.max_iterations = cfg.warm_start_iterations;
    o.stage = "warm start";
    // Over the whole window (growing horizon) to convergence: the cost the original REA's
    // variables alone reach, which the enhanced solve must not end above, and the enhanced
    // solve's start (over the whole window at once: from the first stage's state instead, the
    // synthetic subject ended at 6.2 mm against 1.8 mm and one run diverged).
    res.warm_start = solveOverHorizon(state_problem, state_layout.initialVector(), o);
    if (!res.warm_start.usable && res.warm_start.strategy.find("diverged") != std::string::npos) {
      const std::string why = res.warm_start.strategy;
      res.warm_start = solve(state_problem, state_layout.initialVector(), o);
      res.warm_start.strategy = "whole window (" + why + ")";
    }
    const int n = red.nReduced();
    res.p0.segment(layout.offset(VarGroup::InitialQ), n) = res.warm_start.solution.head(n);
    res.p0.segment(layout.offset(VarGroup::InitialV), n) = res.warm_start.solution.segment(n, n);
    res.state_only = res.p0;
  }
  return setup;
}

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
  CurvePoint ref(n);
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

}  // namespace

std::vector<RunResult> runReaTrials(const RunConfig& cfg, const std::vector<TrialInput>& trials) {
  if (trials.empty()) throw io::InputError(cfg.config_file + ": no trial to run");
  const bool shared = sharesParameters(cfg, trials.size());
  CostWeights cost = cfg.cost;
  if (shared) cost.parameter_deviation /= double(trials.size());  // counted once in the sum
  std::vector<std::unique_ptr<TrialSetup>> setups;
  for (const TrialInput& t : trials) setups.push_back(prepareTrial(cfg, t, cost));
  std::vector<RunResult> out;
  if (!shared) {
    for (auto& s : setups) {
      SolveSummary summary = solveMain(*s, cfg.solver);
      keepTheBetterOfStateOnly(*s, summary);
      out.push_back(finishTrial(cfg, *s, summary.solution, summary));
    }
    return out;
  }
  std::vector<const ReaProblem*> problems;
  std::vector<Eigen::VectorXd> starts;
  for (auto& s : setups) {
    problems.push_back(s->problem.get());
    starts.push_back(s->res.p0);
  }
  const SharedParameterProblem joint(problems);
  SolveOptions o = cfg.solver;
  o.stage = "joint solve over " + std::to_string(setups.size()) + " trials";
  const SolveSummary summary = solve(joint, joint.jointVector(starts), o);
  for (size_t k = 0; k < setups.size(); ++k)
    out.push_back(finishTrial(cfg, *setups[k], joint.trialVector(int(k), summary.solution), summary));
  return out;
}

VariableCount countVariables(const RunConfig& cfg, const std::vector<RunResult>& results) {
  VariableCount c;
  if (sharesParameters(cfg, results.size()))
    for (const DesignVariable& v : results.front().variables) c.shared += v.group >= VarGroup::Mass;
  c.total = c.shared;
  for (const RunResult& r : results) c.total += long(r.variables.size()) - c.shared;
  return c;
}

RunResult runRea(const RunConfig& cfg, const config::ConfigNode& trial_node) {
  return std::move(runReaTrials(cfg, {TrialInput{trial_node, "", ""}}).front());
}

}  // namespace rea::elim
