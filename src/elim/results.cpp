#include "rea/elim/results.hpp"

#include "rea/io/trc.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "rea/io/atomic_file.hpp"
#include "rea/io/output_set.hpp"
#include "rea/model/osim_writer.hpp"
#include "rea/model/urdf_writer.hpp"
#include "rea/elim/osim_export.hpp"
#include "rea/elim/outputs.hpp"
#include "rea/elim/segment_frames.hpp"

#include "summary_json.hpp"

namespace rea::elim {

namespace {

std::string num(double v, int digits = 6) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::vector<std::string> hindfootNames(const RunResult& r) {
  std::vector<std::string> out;
  for (const TrackedMarker& m : r.markers)
    if (m.hindfoot) out.push_back(m.name);
  return out;
}

prep::ErrorStats statsOfGroup(const prep::IkSequence& s, const RunResult& r, const std::string& g) {
  if (g == "hindfoot") return prep::markerStats(s, hindfootNames(r));
  return prep::groupStats(s, g);
}

std::vector<std::string> summaryGroups() {
  return {"pelvis", "thigh", "shank", "foot", "hindfoot", "arm", "trunk", "leg", "all"};
}

double bestCaseRms(const RunResult& r, const std::string& name) {
  for (const prep::BestCaseRow& b : r.best_case)
    if (b.name == name) return 1000 * b.best.rms;
  return NAN;
}

/// RMS over frames of |columns c..c+2| of a residual storage.
double normRms(const io::Storage& s, int c) {
  if (s.data.rows() == 0) return 0.0;
  return std::sqrt(s.data.middleCols(c, 3).rowwise().squaredNorm().mean());
}

/// Mean over frames of columns c..c+2 (zero for an empty storage).
Eigen::RowVector3d meanOf(const io::Storage& s, int c) {
  if (s.data.rows() == 0) return Eigen::RowVector3d::Zero();
  return s.data.middleCols(c, 3).colwise().mean();
}

}  // namespace

namespace {

using summary_json::initialCheckJson;
using summary_json::Json;
using summary_json::number;
using summary_json::triple;

Json rmsJson(const prep::IkSequence& s, const RunResult& r) {
  Json o = Json::object();
  for (const std::string& g : summaryGroups()) {
    const prep::ErrorStats st = statsOfGroup(s, r, g);
    o[g] = st.samples ? number(1000 * st.rms) : Json(nullptr);
  }
  return o;
}

Json solveJson(const SolveSummary& s, const StopReason& stop) {
  return {{"converged", stop.converged},          {"stop_reason", stop.words},
          {"termination", s.termination},         {"iterations", s.iterations},
          {"horizon_stages", s.horizon_stages},   {"strategy", s.strategy},
          {"wall_time_s", number(s.wall_time_s)}, {"initial_cost", number(s.initial_cost)},
          {"final_cost", number(s.final_cost)}};
}

Json markersJson(const RunResult& r) {
  Json a = Json::array();
  for (const TrackedMarker& m : r.markers)
    a.push_back({{"name", m.name},
                 {"segment", m.group},
                 {"body", m.link},
                 {"role", m.role},
                 {"weight", number(m.weight)},
                 {"mod1_weight", number(m.mod1_weight)},
                 {"weight_source", m.weight_source},
                 {"hindfoot", m.hindfoot}});
  return a;
}

/// Every load track of ground_reactions: measured (or registered) plates, then estimated stances.
Json loadsJson(const RunConfig& cfg, const RunResult& r) {
  Json a = Json::array();
  for (const io::AppliedForce& f : r.trial.loads.forces)
    a.push_back({{"name", f.name},
                 {"body", f.body},
                 {"kind", r.registration ? "registered" : "measured"},
                 {"registration", r.registration ? cfg.registration.mode : "none"}});
  for (const EstimatedStanceReport& e : r.estimated)
    a.push_back({{"name", estimatedTrackName(e.link)},
                 {"body", e.link},
                 {"kind", "estimated"},
                 {"interval_s", Json::array({number(e.start_s), number(e.end_s)})},
                 {"max_vertical_N", number(e.max_vertical_N)},
                 {"mean_vertical_N", number(e.mean_vertical_N)}});
  return a;
}

Json segmentsJson(const RunResult& r) {
  Json a = Json::array();
  for (const SegmentShape& sh : segmentShapes(r.model, r.final_point.params)) {
    Json e = {{"link", sh.link}, {"parent", sh.parent}, {"mass_kg", number(sh.mass)}};
    if (sh.mass > 0.0) {
      e["centre_m"] = triple(sh.centre);
      e["semi_axes_m"] =
          Json::array({triple(sh.semi_axes.col(0)), triple(sh.semi_axes.col(1)), triple(sh.semi_axes.col(2))});
    }
    a.push_back(e);
  }
  return a;
}

Json qualityJson(const RunResult& r) {
  Json limits = Json::array(), accelerations = Json::array();
  for (const LimitExcursion& e : r.quality.beyond_limits)
    limits.push_back({{"coordinate", e.coordinate},
                      {"unit", e.revolute ? "deg" : "m"},
                      {"limit", number(e.limit)},
                      {"worst_beyond", number(e.worst_beyond)},
                      {"start_s", number(e.start_s)},
                      {"end_s", number(e.end_s)},
                      {"frames", e.frames}});
  for (const AccelerationPeak& p : r.quality.largest_accelerations)
    accelerations.push_back({{"coordinate", p.coordinate},
                             {"unit", p.revolute ? "rad/s^2" : "m/s^2"},
                             {"value", number(p.value)},
                             {"time_s", number(p.time_s)},
                             {"implausible", p.implausible}});
  return {{"converged", r.solve_stop.converged},
          {"variables_on_bounds", r.on_bounds.size()},
          {"on_bounds", r.on_bounds},
          {"beyond_limits", limits},
          {"largest_accelerations", accelerations},
          {"fell_back_to_state_only", r.fell_back_to_state_only},
          {"flags", r.quality.flags}};
}

Json provenanceJsonOf(const Provenance& p) {
  Json files = Json::array();
  for (const Provenance::File& f : p.files) files.push_back({{"role", f.role}, {"path", f.path}, {"sha256", f.sha256}});
  return {{"program", p.program}, {"version", p.version}, {"commit", p.commit}, {"files", files}};
}

}  // namespace

std::string formatSummaryJson(const RunConfig& cfg, const RunResult& r, const SummaryFiles& names) {
  Json o;
  o["schema_version"] = kSummarySchemaVersion;
  o["trial"] = r.trial_name;
  o["label"] = r.label;
  o["mods"] = cfg.mods.label();
  o["model"] = r.model.name;
  o["model_file"] = cfg.model_path;
  o["dof"] = r.model.nv();
  o["dof_independent"] = r.initial.q0.size();
  o["window_s"] =
      Json::array({number(r.trial.markers.times[0]), number(r.trial.markers.times[r.trial.markers.numFrames() - 1])});
  o["window"] = r.trial.window.description;
  // The feet's stances over the trial and the gait events they give: the report shows the ones
  // just before the window, what the window was cut from.
  summary_json::stancesJson(r.trial.stances, o);
  o["frames"] = r.trial.markers.numFrames();
  o["integrator"] = cfg.integrator.kind == Integrator::Rk4 ? "rk4" : "cvodes";
  o["rk4_substeps"] = cfg.integrator.substeps;
  o["rhs_evaluations"] = r.rollout.stages;
  o["ik_time_s"] = number(r.ik_seconds);
  o["design_variables"] = r.variables.size();
  Json groups = Json::object();
  for (const auto& [name, count] : r.layout_counts) groups[name] = count;
  o["design_variables_per_group"] = groups;
  o["iterations"] = r.solve.iterations;
  o["warm_start_iterations"] = r.warm_start.iterations;
  o["warm_start_time_s"] = number(r.warm_start.wall_time_s);
  o["termination"] = r.solve.termination;
  o["converged"] = r.solve_stop.converged;
  o["stop_reason"] = r.solve_stop.words;
  o["solve"] = solveJson(r.solve, r.solve_stop);
  o["warm_start"] = solveJson(r.warm_start, r.warm_start_stop);
  o["state_only_cost"] = number(r.state_only_cost);
  o["final_true_cost"] = number(r.final_true_cost);
  o["wall_time_s"] = number(r.warm_start.wall_time_s + r.solve.wall_time_s);
  o["jacobian_s_per_iteration"] =
      number(r.solve.jacobian_evaluations ? r.solve.jacobian_time_s / r.solve.jacobian_evaluations : 0.0);
  o["jacobian_share_of_wall_time"] =
      number(r.solve.wall_time_s > 0 ? r.solve.jacobian_time_s / r.solve.wall_time_s : 0.0);
  o["initial_cost"] = number(r.solve.initial_cost);
  o["final_cost"] = number(r.solve.final_cost);
  o["residual_max_force_N"] = number(r.rollout.max_residual_force);
  o["residual_max_moment_Nm"] = number(r.rollout.max_residual_moment);
  o["ik_residual_rms_force_N"] = number(normRms(r.initial_residuals, 0));
  o["ik_residual_rms_moment_Nm"] = number(normRms(r.initial_residuals, 3));
  const Eigen::RowVector3d mf = meanOf(r.initial_residuals, 0), mm = meanOf(r.initial_residuals, 3);
  o["ik_residual_mean_force_N"] = triple(mf.transpose());
  o["ik_residual_mean_moment_com_Nm"] = triple(mm.transpose());
  o["ik_residual_com_drift_mm"] = number(1000.0 * r.ik_com_drift_m);
  o["initial_residuals"] = initialCheckJson(r.initial_check);
  o["curve_fit"] = {{"harmonics", r.curve_fit.harmonics},
                    {"rotation", r.curve_fit.rotation},
                    {"rotation_rms_deg", number(r.curve_fit.rotation_rms_deg)},
                    {"translation", r.curve_fit.translation},
                    {"translation_rms_mm", number(r.curve_fit.translation_rms_mm)}};
  if (r.registration) {
    Json tracks = Json::array();
    for (const TrackRegistration& g : r.registration->tracks)
      tracks.push_back({{"load", g.load},
                        {"cop_offset_mm", triple(1000.0 * g.cop_offset)},
                        {"yaw_moment_at_weight_Nm", number(g.yaw_moment_at_weight)},
                        {"force_at_weight_N", triple(g.force_at_weight)},
                        {"tilt_deg", number(g.tiltDeg(r.registration->weight_N))}});
    o["load_registration"] = {{"mode", cfg.registration.mode},
                              {"tracks", tracks},
                              {"unregistered_ik_residual_mean_moment_com_Nm", triple(r.unregistered_mean_moment)},
                              {"unregistered_ik_residual_rms_moment_Nm", number(r.unregistered_rms_moment)},
                              {"unregistered_ik_residual_mean_force_N", triple(r.unregistered_mean_force)},
                              {"tilt_choice", r.tilt_choice}};
  } else {
    o["load_registration"] = {{"mode", "none"}};
  }
  o["loads"] = loadsJson(cfg, r);
  o["markers"] = markersJson(r);
  o["rms_mm"] = rmsJson(r.rea, r);
  o["max_mm"] = number(1000 * prep::groupStats(r.rea, "all").max);
  o["ik_rms_mm"] = rmsJson(r.ik, r);
  o["hindfoot_best_case_rms_mm"] = {{"right", number(bestCaseRms(r, "right_hindfoot"))},
                                    {"left", number(bestCaseRms(r, "left_hindfoot"))}};
  Json hind = Json::object(), clusters = Json::object();
  for (const prep::BestCaseRow& b : r.best_case) {
    hind[b.name] = number(1000 * b.ik.rms);
    clusters[b.name] = b.markers;
  }
  o["hindfoot_rms_mm"] = hind;
  o["best_case_markers"] = clusters;
  // The position gains the loop ran with: Mod 3's calibrated groups, else the fixed kp.
  Json gains = Json::object();
  for (size_t i = 0; i < r.variables.size() && i < size_t(r.solution.size()); ++i)
    if (r.variables[i].group == VarGroup::Gain)
      gains[r.variables[i].name.substr(r.variables[i].name.find(':') + 1)] = number(r.solution[Eigen::Index(i)]);
  if (gains.empty()) gains["all"] = number(cfg.gains.fixed_kp);
  o["gains_kp"] = gains;
  o["segments"] = segmentsJson(r);
  o["quality"] = qualityJson(r);
  // The root rows of the REA's joint moments are its eliminated residual; the IK motion's are
  // what a lab's inverse dynamics leaves at the pelvis.
  o["joint_kinetics"] = {{"root_rows_max", number(r.root_rows_max)},
                         {"ik_root_rows_max", number(r.ik_root_rows_max)},
                         {"mass_kg", number(r.model.totalMass())}};
  Json warnings = Json::array();
  for (const RunWarning& w : r.warnings) warnings.push_back({{"code", w.code}, {"message", w.message}});
  o["warnings"] = warnings;
  Json files = Json::object();
  files["summary"] = names.summary;
  for (const OutputFile& f : outputFiles())
    if (!f.calibration) files[f.role] = outputName(f.role, names.stem);
  if (!names.model_stem.empty())
    for (const OutputFile& f : outputFiles())
      if (f.calibration) files[f.role] = outputName(f.role, names.model_stem);
  o["files"] = files;
  o["provenance"] = provenanceJsonOf(cfg.provenance);
  return o.dump(2) + "\n";
}

std::string formatReport(const RunConfig& cfg, const RunResult& r) {
  std::ostringstream o;
  char line[512];
  o << "REA run, mods " << cfg.mods.label() << " on " << r.trial_name << " (" << r.trial.window.description << ")\n";
  o << "model " << cfg.model_path << " (" << r.model.nv() << " DOF)\n" << r.layout_summary;
  if (r.warm_start.iterations > 0)
    o << "warm start (initial state alone): " << r.warm_start.iterations << " iterations, " << r.warm_start.termination
      << "\n";
  o << "solver: " << r.solve.iterations << " iterations, " << r.solve.termination << "\n";
  std::snprintf(line, sizeof line, "time: %.2f s (normal equations %.2f s in %d evaluations)\n",
                r.warm_start.wall_time_s + r.solve.wall_time_s, r.solve.jacobian_time_s, r.solve.jacobian_evaluations);
  o << line;
  std::snprintf(line, sizeof line,
                "pelvis residuals (every integrator stage and frame): max |F| %.3g N, max |M| %.3g N m\n\n",
                r.rollout.max_residual_force, r.rollout.max_residual_moment);
  o << line;
  if (r.initial_residuals.data.rows() > 0) {
    const Eigen::RowVector3d mf = meanOf(r.initial_residuals, 0), mm = meanOf(r.initial_residuals, 3);
    std::snprintf(line, sizeof line,
                  "the IK motion's residuals (what the REA removes): RMS |F| %.1f N, |M| %.1f N m "
                  "(about the COM); means F (%.1f, %.1f, %.1f) N, M (%.1f, %.1f, %.1f) N m; its force would move "
                  "the centre of mass %.0f mm off the motion's path beyond what an initial state absorbs\n",
                  normRms(r.initial_residuals, 0), normRms(r.initial_residuals, 3), mf[0], mf[1], mf[2], mm[0], mm[1],
                  mm[2], 1000.0 * r.ik_com_drift_m);
    o << line;
    std::snprintf(line, sizeof line,
                  "Eq. 3's curves (%d harmonics) against the IK motion: %.2f deg RMS (%s), %.1f mm RMS (%s), the worst "
                  "coordinates\n\n",
                  r.curve_fit.harmonics, r.curve_fit.rotation_rms_deg, r.curve_fit.rotation.c_str(),
                  r.curve_fit.translation_rms_mm, r.curve_fit.translation.c_str());
    o << line;
  }
  if (r.registration) {
    const Eigen::Vector3d& u = r.unregistered_mean_moment;
    std::snprintf(line, sizeof line,
                  "loads registered to the markers (rea.load_registration, %s); the IK motion's "
                  "moment before it: mean (%.1f, %.1f, %.1f) N m, RMS %.1f N m; its mean force (%.1f, %.1f, "
                  "%.1f) N\n",
                  cfg.registration.mode.c_str(), u.x(), u.y(), u.z(), r.unregistered_rms_moment,
                  r.unregistered_mean_force.x(), r.unregistered_mean_force.y(), r.unregistered_mean_force.z());
    o << line;
    for (const TrackRegistration& g : r.registration->tracks) {
      const Eigen::Vector3d d = 1000.0 * g.cop_offset;
      std::snprintf(line, sizeof line,
                    "  %s: centre of pressure shifted by (%.1f, %.1f, %.1f) mm, yaw moment %.2f N m "
                    "at body weight, force tilted by %.2f deg ((%.1f, %.1f, %.1f) N at body weight)\n",
                    g.load.c_str(), d.x(), d.y(), d.z(), g.yaw_moment_at_weight, g.tiltDeg(r.registration->weight_N),
                    g.force_at_weight.x(), g.force_at_weight.y(), g.force_at_weight.z());
      o << line;
    }
    if (!r.tilt_choice.empty()) o << "  " << r.tilt_choice << "\n";
    o << "\n";
  }
  o << "marker distance errors (mm, against the conditioned markers the REA tracks)\n";
  o << "segment      REA RMS   REA max    IK RMS    IK max\n";
  for (const std::string& g : summaryGroups()) {
    const prep::ErrorStats a = statsOfGroup(r.rea, r, g), b = statsOfGroup(r.ik, r, g);
    if (!a.samples) continue;
    std::snprintf(line, sizeof line, "%-10s %9.2f %9.2f %9.2f %9.2f\n", g.c_str(), 1000 * a.rms, 1000 * a.max,
                  1000 * b.rms, 1000 * b.max);
    o << line;
  }
  if (!r.best_case.empty()) {
    o << "\nfree-body best case (cluster fitted as an isolated rigid body) vs REA, RMS mm\n";
    for (const prep::BestCaseRow& b : r.best_case) {
      std::snprintf(line, sizeof line, "%-16s best %7.2f  REA %7.2f  (+%.2f)\n", b.name.c_str(), 1000 * b.best.rms,
                    1000 * b.ik.rms, 1000 * (b.ik.rms - b.best.rms));
      o << line;
    }
  }
  o << "\nper marker (RMS mm): REA / IK, weight\n";
  for (size_t k = 0; k < r.markers.size(); ++k) {
    const prep::ErrorStats a = prep::markerStats(r.rea, {r.markers[k].name});
    const prep::ErrorStats b = prep::markerStats(r.ik, {r.markers[k].name});
    std::snprintf(line, sizeof line, "  %-16s %7.2f / %7.2f  w %g\n", r.markers[k].name.c_str(), 1000 * a.rms,
                  1000 * b.rms, r.markers[k].weight);
    o << line;
  }
  for (const RunWarning& w : r.warnings) o << "warning: " << w.message << "\n";
  return o.str();
}

std::string formatParameterTable(const RunResult& r) {
  std::ostringstream o;
  o << "variable,group,initial,calibrated,lower,upper,percent_of_bound_used\n";
  for (size_t i = 0; i < r.variables.size(); ++i) {
    const DesignVariable& v = r.variables[i];
    if (v.group < VarGroup::Mass) continue;
    const double half = 0.5 * (v.upper - v.lower), change = r.solution[i] - v.initial;
    o << v.name << "," << groupName(v.group) << "," << num(v.initial, 10) << "," << num(r.solution[i], 10) << ","
      << num(v.lower, 10) << "," << num(v.upper, 10) << "," << num(half > 0 ? 100.0 * std::abs(change) / half : 0.0, 4)
      << "\n";
  }
  return o.str();
}

namespace {

void writeText(const std::string& path, const std::string& text) {
  io::AtomicFile f(path);
  std::fputs(text.c_str(), f.stream());
  f.commit();
}

void writeTrialFiles(io::OutputSet& out, const RunConfig& cfg, const RunResult& r, const SummaryFiles& names) {
  const std::string& stem = names.stem;
  auto file = [&](const char* role) { return out.add(outputName(role, stem)); };
  writeText(out.add(names.summary), formatSummaryJson(cfg, r, names));
  const std::string& program = cfg.provenance.program;
  prep::writeIkMot(r.rea, file("motion"),
                   (program.empty() ? std::string("rea") : program) + " " + cfg.provenance.version +
                       ": the REA's motion (dynamically consistent with its loads)");
  prep::writeIkErrorsCsv(r.rea, file("marker_errors"));
  prep::writeIkErrorsCsv(r.ik, file("ik_marker_errors"));
  prep::writeModelMarkersTrc(r.rea, r.trial.markers.rate, file("model_markers"));
  io::MarkerTable measured = r.trial.markers;  // cropped to the window: the REA's frames
  measured.sourceUnits = "mm";                 // as the model's markers file
  io::writeTrc(file("measured_markers"), measured);
  io::writeStorage(file("residuals"), r.residuals);
  io::writeStorage(file("ik_residuals"), r.initial_residuals);
  io::writeStorage(file("ground_reactions"), r.ground_reactions);
  io::writeStorage(file("joint_moments"), r.joint_moments);
  io::writeStorage(file("joint_moments_per_kg"), r.joint_moments_per_kg);
  io::writeStorage(file("joint_powers"), r.joint_powers);
  io::writeStorage(file("ik_joint_moments"), r.ik_joint_moments);
  io::writeStorage(file("ik_joint_moments_per_kg"), r.ik_joint_moments_per_kg);
  io::writeStorage(file("ik_joint_powers"), r.ik_joint_powers);
  // For OpenSim's tools: the REA's exact motion (q, u, u̇) and the loads of the ground reactions.
  io::writeStorage(file("states"), reaStates(r), 17);
  io::writeStorage(file("segment_frames"), segmentFrames(r.model, r.final_point.params, r.rea.times, r.rea.q), 9);
  writeText(file("external_loads"), reaExternalLoadsXml(r, outputName("ground_reactions", stem)));
  writeText(file("report"), formatReport(cfg, r));
}

void writeModelFiles(io::OutputSet& out, const RunConfig& cfg, const RunResult& r, const std::string& stem,
                     const std::string& trials) {
  const std::string urdf_name = outputName("calibrated_urdf", stem);
  model::saveUrdf(
      r.model, r.final_point.params, out.add(urdf_name),
      "calibrated by rea_calibrate (mods " + cfg.mods.label() + ") on " + trials + " from " + cfg.model_path);
  model::MarkerSet set = r.marker_set;
  set.model = urdf_name;
  model::saveMarkerSet(set, out.add(outputName("calibrated_markers", stem)),
                       "marker set of " + urdf_name + " (offsets as given to rea_calibrate)");
  writeText(out.add(outputName("parameters", stem)), formatParameterTable(r));
  // The same model for OpenSim (each trial's motion and loads are in its trial files).
  model::saveOsim(r.model, r.final_point.params, set, out.add(outputName("calibrated_osim", stem)),
                  "calibrated by rea_calibrate (mods " + cfg.mods.label() + ") on " + trials);
}

/// Output stems of several trials: <name>_<label or trial>, numbered where two would be equal.
std::vector<std::string> trialStems(const RunConfig& cfg, const std::vector<RunResult>& results) {
  auto base = [&](size_t k) {
    return cfg.output_name + "_" + (results[k].label.empty() ? results[k].trial_name : results[k].label);
  };
  std::vector<std::string> stems;
  for (size_t k = 0; k < results.size(); ++k) {
    std::string stem = base(k);
    for (size_t j = 0; j < results.size(); ++j)
      if (j != k && base(j) == stem) {
        stem += "_" + std::to_string(k + 1);
        break;
      }
    stems.push_back(stem);
  }
  return stems;
}

}  // namespace

std::string formatJointSummaryJson(const RunConfig& cfg, const std::vector<RunResult>& results,
                                   const std::vector<std::string>& summary_files) {
  const RunResult& r0 = results.front();
  const bool joint = sharesParameters(cfg, results.size());
  const VariableCount count = countVariables(cfg, results);
  double warm = 0.0, solves = joint ? r0.solve.wall_time_s : 0.0;  // one joint solve, or one per trial
  int iterations = joint ? r0.solve.iterations : 0;
  Json trials = Json::array(), rms = Json::array();
  for (const RunResult& r : results) {
    warm += r.warm_start.wall_time_s;
    if (!joint) {
      solves += r.solve.wall_time_s;
      iterations += r.solve.iterations;
    }
    trials.push_back(r.trial_name);
    rms.push_back(number(1000 * prep::groupStats(r.rea, "all").rms));
  }
  Json o;
  o["schema_version"] = kSummarySchemaVersion;
  o["trials"] = trials;
  o["trial_summaries"] = summary_files;
  o["mods"] = cfg.mods.label();
  o["shared_parameters"] = joint;
  o["shared_parameter_variables"] = count.shared;
  o["design_variables"] = count.total;
  o["iterations"] = iterations;
  o["termination"] = r0.solve.termination;
  o["converged"] = r0.solve_stop.converged;
  o["stop_reason"] = r0.solve_stop.words;
  o["wall_time_s"] = number(warm + solves);
  o["rms_mm_all"] = rms;
  o["provenance"] = provenanceJsonOf(cfg.provenance);
  return o.dump(2) + "\n";
}

void writeResults(const RunConfig& cfg, const RunResult& r, bool calibrated) {
  io::OutputSet out(cfg.output_dir);
  writeTrialFiles(out, cfg, r, {"summary.json", cfg.output_name, calibrated ? cfg.output_name : ""});
  if (calibrated) writeModelFiles(out, cfg, r, cfg.output_name, r.trial_name);
  out.commit();
}

void writeResults(const RunConfig& cfg, const std::vector<RunResult>& results, bool calibrated) {
  if (results.size() == 1) return writeResults(cfg, results.front(), calibrated);
  io::OutputSet out(cfg.output_dir);
  const std::vector<std::string> stems = trialStems(cfg, results);
  std::vector<std::string> summaries;
  std::string names;
  for (size_t k = 0; k < results.size(); ++k) {
    summaries.push_back(stems[k] + "_summary.json");
    writeTrialFiles(out, cfg, results[k], {summaries.back(), stems[k], calibrated ? cfg.output_name : ""});
    names += (k ? ", " : "") + results[k].trial_name;
  }
  writeText(out.add("summary.json"), formatJointSummaryJson(cfg, results, summaries));
  if (calibrated) writeModelFiles(out, cfg, results.front(), cfg.output_name, names);
  out.commit();
}

}  // namespace rea::elim
