#include "rea/rea/run.hpp"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <thread>

#include "rea/io/storage.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/prep/trial_checks.hpp"

namespace rea::rea {

namespace {

using config::ConfigNode;

std::vector<std::pair<std::string, double>> numberMap(const ConfigNode& node) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [key, value] : node.entries()) out.emplace_back(key, value.nonNegative());
  return out;
}

void parseWeights(const ConfigNode& node, MarkerWeighting& w) {
  if (!node.present()) return;
  node.rejectUnknownKeys({"roles", "original", "markers", "promoted_fraction"});
  if (node.has("promoted_fraction")) {
    w.promoted_fraction = node["promoted_fraction"].number();
    if (!(w.promoted_fraction > 0.0 && w.promoted_fraction <= 1.0))
      node["promoted_fraction"].fail("expected a fraction in (0, 1] of the body's largest weight");
  }
  const ConfigNode roles = node.optional("roles");
  if (roles.present()) {
    roles.rejectUnknownKeys({"hindfoot", "toe", "shoulder", "pelvis", "thigh", "shank", "arm", "trunk"});
    for (const auto& [role, value] : numberMap(roles))
      for (auto& entry : w.roles)
        if (entry.first == role) entry.second = value;
  }
  const ConfigNode original = node.optional("original");
  if (original.present()) {
    original.rejectUnknownKeys({"lower_body", "upper_body"});
    w.original_lower_body = original.get("lower_body", w.original_lower_body);
    w.original_upper_body = original.get("upper_body", w.original_upper_body);
  }
  if (node.has("markers")) w.markers = numberMap(node["markers"]);
}

void parseIntegrator(const ConfigNode& node, IntegratorOptions& o) {
  if (!node.present()) return;
  node.rejectUnknownKeys({"type", "substeps", "rtol", "atol", "threads"});
  const std::string type = node.get("type", "rk4");
  if (type == "rk4") o.kind = Integrator::Rk4;
  else if (type == "cvodes") o.kind = Integrator::Cvodes;
  else node["type"].fail("expected rk4 or cvodes, got '" + type + "'");
  if (node.has("substeps")) {
    o.substeps = node["substeps"].integer();
    if (o.substeps < 1 || o.substeps > 1000) node["substeps"].fail("expected a whole number in 1..1000");
  }
  if (node.has("rtol")) o.rtol = node["rtol"].positive();
  if (node.has("atol")) o.atol = node["atol"].positive();
}

void parseParameters(const ConfigNode& node, Mod4Options& m) {
  if (!node.present()) return;
  node.rejectUnknownKeys({"mass_fraction", "inertia_fraction", "com_mm", "joint_position_mm",
                          "joint_orientation_deg", "joints", "hold_total_mass", "total_mass_kg"});
  if (node.has("mass_fraction")) m.mass_fraction = node["mass_fraction"].nonNegative();
  if (node.has("inertia_fraction")) m.inertia_fraction = node["inertia_fraction"].nonNegative();
  if (node.has("com_mm")) m.com_m = node["com_mm"].nonNegative() / 1000.0;
  if (node.has("joint_position_mm")) m.joint_position_m = node["joint_position_mm"].nonNegative() / 1000.0;
  if (node.has("joint_orientation_deg"))
    m.joint_orientation_rad = node["joint_orientation_deg"].nonNegative() * M_PI / 180.0;
  if (node.has("joints")) m.joints = node["joints"].strings();
  m.hold_total_mass = node.get("hold_total_mass", m.hold_total_mass);
  if (node.has("total_mass_kg")) m.total_mass_kg = node["total_mass_kg"].positive();
}

void parseSolver(const ConfigNode& node, SolveOptions& s) {
  if (!node.present()) return;
  node.rejectUnknownKeys({"max_iterations", "function_tolerance", "gradient_tolerance",
                          "parameter_tolerance", "threads", "progress", "projected_line_search",
                          "nonmonotonic_steps"});
  if (node.has("max_iterations")) s.max_iterations = node["max_iterations"].integer();
  if (s.max_iterations < 0) node["max_iterations"].fail("expected a whole number >= 0");
  if (node.has("function_tolerance")) s.function_tolerance = node["function_tolerance"].positive();
  if (node.has("gradient_tolerance")) s.gradient_tolerance = node["gradient_tolerance"].positive();
  if (node.has("parameter_tolerance")) s.parameter_tolerance = node["parameter_tolerance"].positive();
  if (node.has("threads")) {
    s.threads = node["threads"].integer();
    const int machine = int(std::max(1u, std::thread::hardware_concurrency()));
    if (s.threads < 1 || s.threads > machine)
      node["threads"].fail("expected a whole number in 1.." + std::to_string(machine) +
                           " (this machine's hardware threads), got " + std::to_string(s.threads));
  }
  s.threads = std::min(s.threads, int(std::max(1u, std::thread::hardware_concurrency())));
  s.progress = node.get("progress", s.progress);
  s.projected_line_search = node.get("projected_line_search", s.projected_line_search);
  s.nonmonotonic_steps = node.get("nonmonotonic_steps", s.nonmonotonic_steps);
}

}  // namespace

RunConfig parseRunConfig(const ConfigNode& node) {
  node.rejectUnknownKeys({"model", "marker_set", "initial_motion", "ik_weights", "mods",
                          "integrator", "weights", "gains", "parameters", "cost", "solver",
                          "best_case", "output", "warm_start", "load_registration",
                          "unmeasured_stance"});
  RunConfig c;
  c.config_file = node.file();
  c.model_path = node["model"].path();
  c.marker_set_path = node["marker_set"].path();
  if (node.has("initial_motion")) c.initial_motion = node["initial_motion"].path();
  if (node.has("ik_weights")) {
    const ConfigNode w = node["ik_weights"];
    w.rejectUnknownKeys({"default", "groups", "markers"});
    c.ik_weights.default_weight = w.get("default", 1.0);
    for (const auto& [k, v] : numberMap(w.optional("groups"))) c.ik_weights.groups[k] = v;
    for (const auto& [k, v] : numberMap(w.optional("markers"))) c.ik_weights.markers[k] = v;
  }
  if (node.has("mods")) {
    try {
      c.mods = ModSwitches::parse(node["mods"].string());
    } catch (const std::invalid_argument& e) {
      node["mods"].fail(e.what());
    }
  }
  parseIntegrator(node.optional("integrator"), c.integrator);
  parseWeights(node.optional("weights"), c.weighting);
  if (node.has("gains")) {
    const ConfigNode g = node["gains"];
    g.rejectUnknownKeys({"fixed_kp", "fixed_kv", "initial_kp", "kp_bounds"});
    c.gains.fixed_kp = g.get("fixed_kp", c.gains.fixed_kp);
    c.gains.fixed_kv = g.get("fixed_kv", c.gains.fixed_kv);
    c.gains.initial_kp = g.get("initial_kp", c.gains.initial_kp);
    if (g.has("kp_bounds")) {
      const std::vector<double> b = g["kp_bounds"].numbers(2);
      if (!(b[0] > 0 && b[0] < b[1])) g["kp_bounds"].fail("expected [lower, upper] with 0 < lower < upper");
      c.gains.lower_kp = b[0];
      c.gains.upper_kp = b[1];
    }
  }
  parseParameters(node.optional("parameters"), c.mod4);
  if (node.has("cost")) {
    const ConfigNode k = node["cost"];
    k.rejectUnknownKeys({"periodicity", "periodicity_tolerance_deg", "parameter_deviation", "gain_deviation"});
    if (k.has("periodicity")) c.cost.periodicity = k["periodicity"].nonNegative();
    if (k.has("periodicity_tolerance_deg"))
      c.cost.periodicity_tolerance_rad = k["periodicity_tolerance_deg"].nonNegative() * M_PI / 180.0;
    if (k.has("parameter_deviation")) c.cost.parameter_deviation = k["parameter_deviation"].nonNegative();
    if (k.has("gain_deviation")) c.cost.gain_deviation = k["gain_deviation"].nonNegative();
  }
  parseSolver(node.optional("solver"), c.solver);
  if (node.has("warm_start")) {
    const ConfigNode ws = node["warm_start"];
    ws.rejectUnknownKeys({"enabled", "max_iterations"});
    c.warm_start = ws.get("enabled", c.warm_start);
    if (ws.has("max_iterations")) c.warm_start_iterations = ws["max_iterations"].integer();
  }
  if (node.has("load_registration")) {
    const ConfigNode r = node["load_registration"];
    r.rejectUnknownKeys({"mode", "max_cop_mm", "max_free_moment_Nm"});
    const std::string mode = r.get("mode", std::string("none"));
    if (mode != "none" && mode != "mean_residuals" && mode != "least_squares")
      r["mode"].fail("expected none, mean_residuals or least_squares, got '" + mode + "'");
    c.registration.mode = mode;
    if (r.has("max_cop_mm")) c.registration.max_cop_m = r["max_cop_mm"].positive() / 1000.0;
    if (r.has("max_free_moment_Nm")) c.registration.max_yaw_Nm = r["max_free_moment_Nm"].positive();
    c.registration.where = r.where();
  }
  if (node.has("unmeasured_stance")) {
    const ConfigNode u = node["unmeasured_stance"];
    u.rejectUnknownKeys({"mode", "cost_ratio", "ramp_s"});
    const std::string mode = u.get("mode", std::string("estimate"));
    if (mode != "estimate" && mode != "none")
      u["mode"].fail("expected estimate (the foot gets the load the root equations need) or none "
                     "(the loads as measured), got '" + mode + "'");
    c.unmeasured.estimate = mode == "estimate";
    if (u.has("cost_ratio")) c.unmeasured.cost_ratio = u["cost_ratio"].positive();
    if (u.has("ramp_s")) c.unmeasured.ramp_s = u["ramp_s"].nonNegative();
  }
  c.integrator.threads = c.solver.threads;
  for (const auto& [name, list] : node.optional("best_case").entries()) {
    std::vector<std::string>& markers = c.best_case[name] = list.strings();
    if (markers.size() < 3) list.fail("expected at least 3 markers (a rigid-body fit)");
  }
  const ConfigNode out = node["output"];
  out.rejectUnknownKeys({"dir", "name"});
  c.output_dir = out["dir"].path();
  c.output_name = out.get("name", c.output_name);
  return c;
}

namespace {

/// Full coordinates (frames x nv) of a .mot at the given times (linear interpolation).
Eigen::MatrixXd motionAt(const std::string& path, const model::Model& model,
                         const Eigen::VectorXd& times) {
  const io::Storage s = io::readStorage(path);
  Eigen::MatrixXd q(times.size(), model.nv());
  for (int j = 0; j < model.nv(); ++j) {
    const std::string& name = model.joints[j].name;
    if (s.columnIndex(name) < 0)
      throw io::InputError(path + ": no column '" + name + "' (the model's coordinate)");
    Eigen::VectorXd c = s.column(name);
    if (s.inDegrees && model.joints[j].type == model::JointType::Revolute) c *= M_PI / 180.0;
    for (int f = 0; f < times.size(); ++f) {
      const double t = times[f];
      if (t < s.time[0] - 1e-6 || t > s.time[s.numRows() - 1] + 1e-6)
        throw io::InputError(path + ": covers " + std::to_string(s.time[0]) + "-" +
                             std::to_string(s.time[s.numRows() - 1]) + " s, the window needs " +
                             std::to_string(t) + " s");
      int i = int(std::upper_bound(s.time.data(), s.time.data() + s.numRows(), t) - s.time.data()) - 1;
      i = std::clamp(i, 0, s.numRows() - 2);
      const double w = std::clamp((t - s.time[i]) / (s.time[i + 1] - s.time[i]), 0.0, 1.0);
      q(f, j) = (1 - w) * c[i] + w * c[i + 1];
    }
  }
  return q;
}

/// Coordinates the initial motion leaves without values (rea_ik writes nan where no marker
/// sees a coordinate, e.g. the arms of a lower-body marker set): the loop needs a whole-body
/// motion, so a coordinate with no value at all is held at 0 (the model's reference pose) and
/// gaps are bridged linearly (held at the ends), each with a warning.
void fillUnobservedCoordinates(const model::Model& model, Eigen::MatrixXd& q,
                               std::vector<std::string>& warnings) {
  const int frames = int(q.rows());
  for (int j = 0; j < q.cols(); ++j) {
    std::vector<int> known;
    for (int f = 0; f < frames; ++f)
      if (std::isfinite(q(f, j))) known.push_back(f);
    if (int(known.size()) == frames) continue;
    const std::string& name = model.joints[j].name;
    if (known.empty()) {
      q.col(j).setZero();
      warnings.push_back("initial motion: coordinate '" + name +
                         "' has no value in the window (no marker observes it): held at 0");
      continue;
    }
    for (int f = 0; f < frames; ++f) {
      if (std::isfinite(q(f, j))) continue;
      const auto next = std::lower_bound(known.begin(), known.end(), f);
      if (next == known.begin()) q(f, j) = q(*next, j);
      else if (next == known.end()) q(f, j) = q(known.back(), j);
      else {
        const int a = *(next - 1), b = *next;
        q(f, j) = q(a, j) + (q(b, j) - q(a, j)) * double(f - a) / double(b - a);
      }
    }
    warnings.push_back("initial motion: coordinate '" + name + "' has no value at " +
                       std::to_string(frames - int(known.size())) + " of " + std::to_string(frames) +
                       " frames: bridged linearly");
  }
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
void frameLoads(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& times,
                double t0, const Rollout& ro, io::Storage& residuals, io::Storage& loads,
                Eigen::MatrixXd& accelerations) {
  const int frames = int(times.size()), n = cl.n();
  ClosedLoopWork<double> work(cl);
  CurvePoint ref(n);
  Eigen::VectorXd qdd(n);
  residuals = io::Storage();
  residuals.name = "pelvis residual load";
  residuals.labels = {"residual_force_x", "residual_force_y", "residual_force_z",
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
      for (const char* axis : {"x", "y", "z"})
        loads.labels.push_back(name + "_" + part + axis);
  loads.time = residuals.time;
  loads.data.setZero(frames, loads.labels.size());
  dynamics::Wrenches<double> w(cl.loads.tracks.size());
  accelerations.resize(frames, n);
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd q = ro.q.row(f).transpose(), v = ro.v.row(f).transpose();
    point.curves.evaluate(times[f], ref);
    closedLoopAcceleration<double>(cl, point.params, times[f], q, v, ref, point.kp, point.kv, work, qdd);
    accelerations.row(f) = qdd.transpose();
    const Vec6<double> r = work.A * qdd + work.b - work.D * work.y;
    const Vec6<double> wr = dynamics::rootWrench(work.data, r);
    residuals.data.block<1, 3>(f, 0) = wr.tail<3>().transpose();
    residuals.data.block<1, 3>(f, 3) = wr.head<3>().transpose();
    cl.loads.at(times[f], w);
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
      const ContactLoad c = contactLoadOf(wrench, st.floor_height);
      const int col = loads.columnIndex(estimatedTrackName(st.link) + "_force_vx");
      loads.data.block<1, 3>(f, col) = c.force.transpose();
      loads.data.block<1, 3>(f, col + 3) = c.cop.transpose();
      loads.data(f, col + 7) = c.free_moment;
    }
  }
}

/// The initial (IK) motion's pelvis residual load as a storage (motionResidualsAboutCom).
io::Storage initialMotionResiduals(const ClosedLoopModel& cl, const DesignPoint& initial,
                                   const Eigen::VectorXd& times, double t0) {
  io::Storage s;
  s.name = "pelvis residual load of the initial (IK) motion, moment about the centre of mass";
  s.labels = {"residual_force_x", "residual_force_y", "residual_force_z",
              "residual_moment_com_x", "residual_moment_com_y", "residual_moment_com_z"};
  s.time = times.array() + t0;
  s.data = motionResidualsAboutCom(cl, initial.curves, initial.params, times);
  return s;
}

/// Stances of the window that no load measures (the foot's markers on the ground, no load on
/// its body in that interval), as Eq. 1e's estimated contacts.
EstimatedContacts unmeasuredStances(const RunConfig& cfg, const RunResult& res,
                                    const Eigen::VectorXd& frame_times, double t0) {
  EstimatedContacts ec;
  ec.cost_ratio = cfg.unmeasured.cost_ratio;
  ec.ramp_s = cfg.unmeasured.ramp_s;
  ec.total_mass = res.model.totalMass();
  ec.times = frame_times;
  ec.markers = res.trial.markers.frames;
  const prep::Trial& trial = res.trial;
  for (const prep::FootTrack& foot : prep::footTracks(res.marker_set, trial.markers.names)) {
    for (const auto& [a, b] : prep::stanceIntervals(trial.markers, foot)) {
      bool measured = false;
      for (size_t i = 0; i < trial.loads.forces.size() && !measured; ++i) {
        if (trial.loads.forces[i].body != foot.body) continue;
        for (int k = 0; k < trial.loads.numSamples() && !measured; ++k)
          measured = trial.loads.times[k] >= a && trial.loads.times[k] <= b && trial.loaded[i][k];
      }
      if (measured) continue;
      EstimatedStance st;
      st.link = foot.body;
      st.body = res.model.link(foot.body).body;
      st.start = a - t0;
      st.end = b - t0;
      st.columns = foot.columns;
      const double first = trial.markers.times[0], last = trial.markers.times[trial.markers.numFrames() - 1];
      st.ramp_in = a > first + 1e-9;
      st.ramp_out = b < last - 1e-9;
      st.floor_height = INFINITY;
      for (int f = 0; f < trial.markers.numFrames(); ++f)
        if (trial.markers.times[f] >= a - 1e-9 && trial.markers.times[f] <= b + 1e-9)
          for (int c : foot.columns)
            if (!trial.markers.missing(f, c)) st.floor_height = std::min(st.floor_height, trial.markers.frames[f](1, c));
      if (!std::isfinite(st.floor_height)) continue;
      ec.stances.push_back(st);
    }
  }
  return ec;
}

/// rea.best_case's clusters, before the solve: each marker in the trial and the marker set,
/// all of a cluster on one body (the free-body fit after the solve needs that).
void checkBestCaseClusters(const RunConfig& cfg, const std::vector<TrackedMarker>& markers) {
  for (const auto& [name, list] : cfg.best_case) {
    int body = -1;
    for (const std::string& marker : list) {
      const auto m = std::find_if(markers.begin(), markers.end(),
                                  [&](const TrackedMarker& t) { return t.name == marker; });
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
void warnIfLoadsOffGrid(const Eigen::VectorXd& load_times, const Eigen::VectorXd& frame_times,
                        double t0, const IntegratorOptions& o, std::vector<std::string>& warnings) {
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

/// One trial between loading and writing: what the solve of it (alone or with others) needs.
/// Heap-held and never moved: the closed loop, layout and problem point into `res.model`.
struct TrialSetup {
  RunResult res;
  Eigen::VectorXd frame_times;
  double t0 = 0.0;
  std::unique_ptr<ClosedLoopModel> cl;
  std::unique_ptr<DesignLayout> layout;
  std::unique_ptr<ReaProblem> problem;
};

/// rea.load_registration: the registration that zeroes the initial motion's mean residual
/// moment (and in mode least_squares fits its time series per track), refused beyond the
/// configured limits; the loop's loads are then the registered ones.
void registerLoads(const LoadRegistrationOptions& o, const Eigen::VectorXd& frame_times,
                   ClosedLoopModel& cl, RunResult& res) {
  const Eigen::MatrixXd moments =
      motionResidualsAboutCom(cl, res.initial.curves, res.initial.params, frame_times).rightCols(3);
  res.unregistered_mean_moment = moments.colwise().mean().transpose();
  res.unregistered_rms_moment = std::sqrt(moments.rowwise().squaredNorm().mean());
  const double weight = cl.model->totalMass() * cl.gravity.norm();
  const LoadRegistration r =
      o.mode == "least_squares"
          ? registrationFromResidualSeries(cl.loads, frame_times, moments, weight)
          : registrationFromMeanResiduals(cl.loads, frame_times, moments, weight);
  for (size_t k = 0; k < r.tracks.size(); ++k) {
    const double cop = r.tracks[k].cop_offset.norm(), yaw = r.tracks[k].yaw_moment_at_weight;
    if (cop <= o.max_cop_m && std::abs(yaw) <= o.max_yaw_Nm) continue;
    std::ostringstream m;
    m << o.where << ": the residuals ask for a centre-of-pressure offset of " << 1000.0 * cop
      << " mm and a yaw moment of " << yaw << " N m at body weight on "
      << r.tracks[k].load << "; the limits are max_cop_mm " << 1000.0 * o.max_cop_m
      << " and max_free_moment_Nm " << o.max_yaw_Nm
      << " (loads and markers this far apart need checking, not registering)";
    throw io::InputError(m.str());
  }
  res.registration = r;
  cl.loads = registeredLoads(cl.loads, r);
}

/// Loads the trial and its initial motion, fits the curves, builds layout and problem and runs
/// the initial-state warm start; `cost` is the trial's share of the cost weights.
std::unique_ptr<TrialSetup> prepareTrial(const RunConfig& cfg, const TrialInput& input,
                                         const CostWeights& cost) {
  auto setup = std::make_unique<TrialSetup>();
  RunResult& res = setup->res;
  const config::ConfigNode& trial_node = input.trial_node;
  const std::string initial_motion = input.initial_motion.empty() ? cfg.initial_motion : input.initial_motion;
  res.model = model::loadUrdfFile(cfg.model_path);
  if (!res.model.hasSixDofRoot())
    throw model::ModelError(cfg.model_path + ": the REA needs a 6-DOF pelvis root (3 prismatic + 3 revolute joints first)");
  res.marker_set = model::loadMarkerSet(cfg.marker_set_path);
  res.marker_set.checkAgainst(res.model);
  io::Warnings warnings;
  res.trial = prep::loadTrial(trial_node, &warnings);
  res.warnings.assign(warnings.begin(), warnings.end());
  const prep::Trial& trial = res.trial;
  res.trial_name = std::filesystem::path(trial.settings.markersFile).stem().string();
  res.label = input.name;
  if (!trial.hasForces())
    throw io::InputError(trial_node.where() + ": the REA needs the trial's ground reactions (trial.forces)");
  const int frames = trial.markers.numFrames();
  if (frames < kMinWindowFrames) {
    const std::string key = trial_node.has("window") ? trial_node["window"].where() : trial_node.where() + ".window";
    throw io::InputError(key + ": the window holds " + std::to_string(frames) + " marker frame(s); the REA's tracked " +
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

  warnIfLoadsOffGrid(trial.loads.times, frame_times, t0, cfg.integrator, res.warnings);
  const model::Model& model = res.model;
  BoundMarkers bound = bindMarkers(model, res.marker_set, trial.markers.names, cfg.weighting, cfg.mods.weights);
  res.markers = std::move(bound.markers);
  res.promotions = std::move(bound.promotions);
  res.warnings.insert(res.warnings.end(), bound.warnings.begin(), bound.warnings.end());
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
  fillUnobservedCoordinates(model, q_ik, res.warnings);
  res.ik = sequenceFrom(model, res.markers, trial.markers, q_ik);

  setup->cl = std::make_unique<ClosedLoopModel>(model, GroundLoads::from(trial.loads, model, t0));
  if (cfg.unmeasured.estimate) {
    setup->cl->estimated = unmeasuredStances(cfg, res, frame_times, t0);
    for (const EstimatedStance& st : setup->cl->estimated.stances) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "%s stands on the ground %.3f-%.3f s (its markers) where no load measures it: "
                    "it gets the contact load the root equations need (rea.unmeasured_stance)",
                    st.link.c_str(), st.start + t0, st.end + t0);
      res.warnings.push_back(line);
    }
  }
  const ClosedLoopModel& cl = *setup->cl;
  const dynamics::CoordinateReduction& red = cl.reduction;
  Eigen::MatrixXd q_r(frames, red.nReduced());
  for (int j = 0; j < red.nReduced(); ++j) q_r.col(j) = q_ik.col(red.independent()[j]);
  res.initial.curves = fitCurves(frame_times, q_r, T);
  res.initial.q0 = res.initial.curves.q0;
  res.initial.v0 = res.initial.curves.v0;
  res.initial.params = model.parameters;
  if (cfg.registration.enabled()) registerLoads(cfg.registration, frame_times, *setup->cl, res);
  std::vector<std::string> names;
  for (int i : red.independent()) names.push_back(model.joints[i].name);
  setup->layout = std::make_unique<DesignLayout>(model, red, cfg.mods, paperGainGroups(names), cfg.gains,
                                                 cfg.mod4, res.initial, frame_times);
  const DesignLayout& layout = *setup->layout;
  res.layout_summary = layout.summary();
  res.layout_counts = layout.counts();
  res.variables = layout.variables();
  setup->problem = std::make_unique<ReaProblem>(cl, layout, res.markers, trial.markers, frame_times,
                                                cfg.integrator, cost);
  res.p0 = layout.initialVector();
  if (cfg.warm_start && (cfg.mods.curves || cfg.mods.gains || cfg.mods.parameters)) {
    // The initial state first, alone (the original REA's 2n variables, cheap per iteration):
    // the whole-body motion is set by the ground reactions and the initial state, and a start
    // far from it (the IK curves' own initial state drifts by decimetres) slows the full solve.
    ModSwitches only_state;
    only_state.weights = cfg.mods.weights;
    const DesignLayout state_layout(model, red, only_state, paperGainGroups(names), cfg.gains,
                                    cfg.mod4, res.initial);
    const ReaProblem state_problem(cl, state_layout, res.markers, trial.markers, frame_times,
                                   cfg.integrator, cost);
    SolveOptions o = cfg.solver;
    o.max_iterations = cfg.warm_start_iterations;
    res.warm_start = solve(state_problem, state_layout.initialVector(), o);
    const int n = red.nReduced();
    res.p0.segment(layout.offset(VarGroup::InitialQ), n) = res.warm_start.solution.head(n);
    res.p0.segment(layout.offset(VarGroup::InitialV), n) = res.warm_start.solution.segment(n, n);
  }
  return setup;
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
  res.rollout = rollout(cl, res.final_point, frame_times, cfg.integrator);
  Eigen::MatrixXd q_full(frames, model.nv());
  Eigen::VectorXd qf;
  for (int f = 0; f < frames; ++f) {
    red.expandPositions(Eigen::VectorXd(res.rollout.q.row(f).transpose()), qf);
    q_full.row(f) = qf.transpose();
  }
  frameLoads(cl, res.final_point, frame_times, setup.t0, res.rollout, res.residuals, res.ground_reactions,
             res.accelerations);
  res.initial_residuals = initialMotionResiduals(cl, res.initial, frame_times, setup.t0);
  model::Model calibrated = model;
  calibrated.parameters = res.final_point.params;
  res.rea = sequenceFrom(calibrated, res.markers, trial.markers, q_full);
  // Free-body best case of each configured cluster, beside the REA's error for it.
  std::vector<std::pair<std::string, std::vector<std::string>>> clusters(cfg.best_case.begin(), cfg.best_case.end());
  if (clusters.empty()) clusters = hindfootClusters(res.markers);
  if (!clusters.empty()) {
    const prep::FrameIk ik(model, res.marker_set, trial.markers.names, cfg.ik_weights);
    for (const auto& [name, list] : clusters) {
      if (list.size() < 3) {  // the automatic clusters of a marker set with few foot markers
        res.warnings.push_back(name + ": " + std::to_string(list.size()) +
                               " hindfoot marker(s); the free-body best case needs 3, not reported " +
                               "(name three with rea.best_case)");
        continue;
      }
      prep::BestCaseRow row;
      row.name = name;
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
      const SolveSummary summary = solve(*s->problem, s->res.p0, cfg.solver);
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
  const SolveSummary summary = solve(joint, joint.jointVector(starts), cfg.solver);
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

}  // namespace rea::rea
