#include "rea/rea/results.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "rea/io/atomic_file.hpp"
#include "rea/io/output_set.hpp"
#include "rea/model/osim_writer.hpp"
#include "rea/model/urdf_writer.hpp"
#include "rea/rea/osim_export.hpp"

namespace rea::rea {

namespace {

std::string num(double v, int digits = 6) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
      continue;
    }
    o += c;
  }
  return o + "\"";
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

std::string rmsObject(const prep::IkSequence& s, const RunResult& r) {
  std::ostringstream o;
  o << "{";
  bool first = true;
  for (const std::string& g : summaryGroups()) {
    const prep::ErrorStats st = statsOfGroup(s, r, g);
    o << (first ? "" : ", ") << quoted(g) << ": " << (st.samples ? num(1000 * st.rms, 5) : "null");
    first = false;
  }
  return o.str() + "}";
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

std::string meanTriple(const io::Storage& s, int c) {
  const Eigen::RowVector3d m = meanOf(s, c);
  return "[" + num(m[0], 4) + ", " + num(m[1], 4) + ", " + num(m[2], 4) + "]";
}

/// {program, version, commit, files: [{role, path, sha256}]}: what the result was made from.
std::string provenanceJson(const Provenance& p) {
  std::ostringstream o;
  o << "{\"program\": " << quoted(p.program) << ", \"version\": " << quoted(p.version)
    << ", \"commit\": " << quoted(p.commit) << ", \"files\": [";
  for (size_t k = 0; k < p.files.size(); ++k)
    o << (k ? ", " : "") << "{\"role\": " << quoted(p.files[k].role)
      << ", \"path\": " << quoted(p.files[k].path) << ", \"sha256\": " << quoted(p.files[k].sha256)
      << "}";
  o << "]}";
  return o.str();
}

}  // namespace

std::string formatSummaryJson(const RunConfig& cfg, const RunResult& r) {
  std::ostringstream o;
  o << "{\n  \"trial\": " << quoted(r.trial_name) << ",\n";
  o << "  \"mods\": " << quoted(cfg.mods.label()) << ",\n";
  o << "  \"model\": " << quoted(r.model.name) << ",\n";
  o << "  \"model_file\": " << quoted(cfg.model_path) << ",\n";
  o << "  \"dof\": " << r.model.nv() << ",\n";
  o << "  \"dof_independent\": " << r.initial.q0.size() << ",\n";
  o << "  \"window_s\": [" << num(r.trial.markers.times[0], 8) << ", "
    << num(r.trial.markers.times[r.trial.markers.numFrames() - 1], 8) << "],\n";
  o << "  \"frames\": " << r.trial.markers.numFrames() << ",\n";
  o << "  \"integrator\": " << quoted(cfg.integrator.kind == Integrator::Rk4 ? "rk4" : "cvodes") << ",\n";
  o << "  \"rk4_substeps\": " << cfg.integrator.substeps << ",\n";
  o << "  \"rhs_evaluations\": " << r.rollout.stages << ",\n";
  o << "  \"ik_time_s\": " << num(r.ik_seconds, 4) << ",\n";
  o << "  \"design_variables\": " << r.variables.size() << ",\n";
  o << "  \"design_variables_per_group\": {";
  for (size_t i = 0; i < r.layout_counts.size(); ++i)
    o << (i ? ", " : "") << quoted(r.layout_counts[i].first) << ": " << r.layout_counts[i].second;
  o << "},\n";
  o << "  \"iterations\": " << r.solve.iterations << ",\n";
  o << "  \"warm_start_iterations\": " << r.warm_start.iterations << ",\n";
  o << "  \"warm_start_time_s\": " << num(r.warm_start.wall_time_s, 4) << ",\n";
  o << "  \"termination\": " << quoted(r.solve.termination) << ",\n";
  o << "  \"wall_time_s\": " << num(r.warm_start.wall_time_s + r.solve.wall_time_s, 4) << ",\n";
  o << "  \"jacobian_s_per_iteration\": "
    << num(r.solve.jacobian_evaluations ? r.solve.jacobian_time_s / r.solve.jacobian_evaluations : 0.0, 4)
    << ",\n";
  o << "  \"jacobian_share_of_wall_time\": "
    << num(r.solve.wall_time_s > 0 ? r.solve.jacobian_time_s / r.solve.wall_time_s : 0.0, 3) << ",\n";
  o << "  \"initial_cost\": " << num(r.solve.initial_cost, 8) << ",\n";
  o << "  \"final_cost\": " << num(r.solve.final_cost, 8) << ",\n";
  o << "  \"residual_max_force_N\": " << num(r.rollout.max_residual_force, 3) << ",\n";
  o << "  \"residual_max_moment_Nm\": " << num(r.rollout.max_residual_moment, 3) << ",\n";
  o << "  \"ik_residual_rms_force_N\": " << num(normRms(r.initial_residuals, 0), 4) << ",\n";
  o << "  \"ik_residual_rms_moment_Nm\": " << num(normRms(r.initial_residuals, 3), 4) << ",\n";
  o << "  \"ik_residual_mean_force_N\": " << meanTriple(r.initial_residuals, 0) << ",\n";
  o << "  \"ik_residual_mean_moment_com_Nm\": " << meanTriple(r.initial_residuals, 3) << ",\n";
  o << "  \"load_registration\": ";
  if (r.registration) {
    const Eigen::Vector3d& u = r.unregistered_mean_moment;
    o << "{\"mode\": " << quoted(cfg.registration.mode) << ", \"tracks\": [";
    for (size_t k = 0; k < r.registration->tracks.size(); ++k) {
      const TrackRegistration& g = r.registration->tracks[k];
      const Eigen::Vector3d d = 1000.0 * g.cop_offset;
      o << (k ? ", " : "") << "{\"load\": " << quoted(g.load) << ", \"cop_offset_mm\": ["
        << num(d.x(), 4) << ", " << num(d.y(), 4) << ", " << num(d.z(), 4)
        << "], \"yaw_moment_at_weight_Nm\": " << num(g.yaw_moment_at_weight, 4) << "}";
    }
    o << "], \"unregistered_ik_residual_mean_moment_com_Nm\": [" << num(u.x(), 4) << ", "
      << num(u.y(), 4) << ", " << num(u.z(), 4) << "], \"unregistered_ik_residual_rms_moment_Nm\": "
      << num(r.unregistered_rms_moment, 4) << "},\n";
  } else {
    o << "{\"mode\": \"none\"},\n";
  }
  o << "  \"rms_mm\": " << rmsObject(r.rea, r) << ",\n";
  o << "  \"max_mm\": " << num(1000 * prep::groupStats(r.rea, "all").max, 5) << ",\n";
  o << "  \"ik_rms_mm\": " << rmsObject(r.ik, r) << ",\n";
  o << "  \"hindfoot_best_case_rms_mm\": {\"right\": " << num(bestCaseRms(r, "right_hindfoot"), 5)
    << ", \"left\": " << num(bestCaseRms(r, "left_hindfoot"), 5) << "},\n";
  o << "  \"hindfoot_rms_mm\": {";
  bool first = true;
  for (const prep::BestCaseRow& b : r.best_case) {
    o << (first ? "" : ", ") << quoted(b.name) << ": " << num(1000 * b.ik.rms, 5);
    first = false;
  }
  o << "},\n";
  // The position gains the loop ran with: Mod 3's calibrated groups, else the fixed kp.
  o << "  \"gains_kp\": {";
  first = true;
  for (size_t i = 0; i < r.variables.size() && i < size_t(r.solution.size()); ++i) {
    if (r.variables[i].group != VarGroup::Gain) continue;
    o << (first ? "" : ", ") << quoted(r.variables[i].name.substr(r.variables[i].name.find(':') + 1)) << ": " << num(r.solution[i], 6);
    first = false;
  }
  if (first) o << "\"all\": " << num(cfg.gains.fixed_kp, 6);
  o << "},\n";
  o << "  \"provenance\": " << provenanceJson(cfg.provenance) << "\n}\n";
  return o.str();
}

std::string formatReport(const RunConfig& cfg, const RunResult& r) {
  std::ostringstream o;
  char line[512];
  o << "REA run, mods " << cfg.mods.label() << " on " << r.trial_name << " ("
    << r.trial.window.description << ")\n";
  o << "model " << cfg.model_path << " (" << r.model.nv() << " DOF)\n" << r.layout_summary;
  if (r.warm_start.iterations > 0)
    o << "warm start (initial state alone): " << r.warm_start.iterations << " iterations, "
      << r.warm_start.termination << "\n";
  o << "solver: " << r.solve.iterations << " iterations, " << r.solve.termination << "\n";
  std::snprintf(line, sizeof line, "time: %.2f s (normal equations %.2f s in %d evaluations)\n",
                r.warm_start.wall_time_s + r.solve.wall_time_s, r.solve.jacobian_time_s,
                r.solve.jacobian_evaluations);
  o << line;
  std::snprintf(line, sizeof line,
                "pelvis residuals (every integrator stage and frame): max |F| %.3g N, max |M| %.3g N m\n\n",
                r.rollout.max_residual_force, r.rollout.max_residual_moment);
  o << line;
  if (r.initial_residuals.data.rows() > 0) {
    const Eigen::RowVector3d mf = meanOf(r.initial_residuals, 0), mm = meanOf(r.initial_residuals, 3);
    std::snprintf(line, sizeof line,
                  "the IK motion's residuals (what the REA removes): RMS |F| %.1f N, |M| %.1f N m "
                  "(about the COM); means F (%.1f, %.1f, %.1f) N, M (%.1f, %.1f, %.1f) N m\n\n",
                  normRms(r.initial_residuals, 0), normRms(r.initial_residuals, 3), mf[0], mf[1],
                  mf[2], mm[0], mm[1], mm[2]);
    o << line;
  }
  if (r.registration) {
    const Eigen::Vector3d& u = r.unregistered_mean_moment;
    std::snprintf(line, sizeof line,
                  "loads registered to the markers (rea.load_registration, %s); the IK motion's "
                  "moment before it: mean (%.1f, %.1f, %.1f) N m, RMS %.1f N m\n",
                  cfg.registration.mode.c_str(), u.x(), u.y(), u.z(), r.unregistered_rms_moment);
    o << line;
    for (const TrackRegistration& g : r.registration->tracks) {
      const Eigen::Vector3d d = 1000.0 * g.cop_offset;
      std::snprintf(line, sizeof line,
                    "  %s: centre of pressure shifted by (%.1f, %.1f, %.1f) mm, yaw moment %.2f N m "
                    "at body weight\n",
                    g.load.c_str(), d.x(), d.y(), d.z(), g.yaw_moment_at_weight);
      o << line;
    }
    o << "\n";
  }
  o << "marker distance errors (mm, against the conditioned markers the REA tracks)\n";
  o << "segment      REA RMS   REA max    IK RMS    IK max\n";
  for (const std::string& g : summaryGroups()) {
    const prep::ErrorStats a = statsOfGroup(r.rea, r, g), b = statsOfGroup(r.ik, r, g);
    if (!a.samples) continue;
    std::snprintf(line, sizeof line, "%-10s %9.2f %9.2f %9.2f %9.2f\n", g.c_str(), 1000 * a.rms,
                  1000 * a.max, 1000 * b.rms, 1000 * b.max);
    o << line;
  }
  if (!r.best_case.empty()) {
    o << "\nfree-body best case (cluster fitted as an isolated rigid body) vs REA, RMS mm\n";
    for (const prep::BestCaseRow& b : r.best_case) {
      std::snprintf(line, sizeof line, "%-16s best %7.2f  REA %7.2f  (+%.2f)\n", b.name.c_str(),
                    1000 * b.best.rms, 1000 * b.ik.rms, 1000 * (b.ik.rms - b.best.rms));
      o << line;
    }
  }
  o << "\nper marker (RMS mm): REA / IK, weight\n";
  for (size_t k = 0; k < r.markers.size(); ++k) {
    const prep::ErrorStats a = prep::markerStats(r.rea, {r.markers[k].name});
    const prep::ErrorStats b = prep::markerStats(r.ik, {r.markers[k].name});
    std::snprintf(line, sizeof line, "  %-16s %7.2f / %7.2f  w %g\n", r.markers[k].name.c_str(),
                  1000 * a.rms, 1000 * b.rms, r.markers[k].weight);
    o << line;
  }
  for (const std::string& w : r.warnings) o << "warning: " << w << "\n";
  return o.str();
}

std::string formatParameterTable(const RunResult& r) {
  std::ostringstream o;
  o << "variable,group,initial,calibrated,lower,upper,percent_of_bound_used\n";
  for (size_t i = 0; i < r.variables.size(); ++i) {
    const DesignVariable& v = r.variables[i];
    if (v.group < VarGroup::Mass) continue;
    const double half = 0.5 * (v.upper - v.lower), change = r.solution[i] - v.initial;
    o << v.name << "," << groupName(v.group) << "," << num(v.initial, 10) << ","
      << num(r.solution[i], 10) << "," << num(v.lower, 10) << "," << num(v.upper, 10) << ","
      << num(half > 0 ? 100.0 * std::abs(change) / half : 0.0, 4) << "\n";
  }
  return o.str();
}

namespace {

void writeText(const std::string& path, const std::string& text) {
  io::AtomicFile f(path);
  std::fputs(text.c_str(), f.stream());
  f.commit();
}

void writeTrialFiles(io::OutputSet& out, const RunConfig& cfg, const RunResult& r,
                     const std::string& stem, const std::string& summary_name) {
  writeText(out.add(summary_name), formatSummaryJson(cfg, r));
  prep::writeIkMot(r.rea, out.add(stem + "_rea.mot"));
  prep::writeIkErrorsCsv(r.rea, out.add(stem + "_rea_errors.csv"));
  prep::writeModelMarkersTrc(r.rea, r.trial.markers.rate, out.add(stem + "_rea_markers.trc"));
  io::writeStorage(out.add(stem + "_residuals.sto"), r.residuals);
  io::writeStorage(out.add(stem + "_ik_residuals.sto"), r.initial_residuals);
  io::writeStorage(out.add(stem + "_grf.sto"), r.ground_reactions);
  // For OpenSim's tools: the REA's exact motion (q, u, u̇) and the loads of <stem>_grf.sto.
  io::writeStorage(out.add(stem + "_rea_states.sto"), reaStates(r), 17);
  writeText(out.add(stem + "_grf_external_loads.xml"), reaExternalLoadsXml(r, stem + "_grf.sto"));
  writeText(out.add(stem + "_report.txt"), formatReport(cfg, r));
}

void writeModelFiles(io::OutputSet& out, const RunConfig& cfg, const RunResult& r,
                     const std::string& stem, const std::string& trials) {
  const std::string urdf_name = stem + "_calibrated.urdf";
  model::saveUrdf(r.model, r.final_point.params, out.add(urdf_name),
                  "calibrated by rea_calibrate (mods " + cfg.mods.label() + ") on " + trials +
                      " from " + cfg.model_path);
  model::MarkerSet set = r.marker_set;
  set.model = urdf_name;
  model::saveMarkerSet(set, out.add(stem + "_calibrated_markers.yaml"),
                       "marker set of " + urdf_name + " (offsets as given to rea_calibrate)");
  writeText(out.add(stem + "_parameters.csv"), formatParameterTable(r));
  // The same model for OpenSim (each trial's motion and loads are in its trial files).
  model::saveOsim(r.model, r.final_point.params, set, out.add(stem + "_calibrated.osim"),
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
  for (const RunResult& r : results) {
    warm += r.warm_start.wall_time_s;
    if (!joint) {
      solves += r.solve.wall_time_s;
      iterations += r.solve.iterations;
    }
  }
  std::ostringstream o;
  o << "{\n  \"trials\": [";
  for (size_t k = 0; k < results.size(); ++k) o << (k ? ", " : "") << quoted(results[k].trial_name);
  o << "],\n  \"trial_summaries\": [";
  for (size_t k = 0; k < summary_files.size(); ++k) o << (k ? ", " : "") << quoted(summary_files[k]);
  o << "],\n  \"mods\": " << quoted(cfg.mods.label()) << ",\n";
  o << "  \"shared_parameters\": " << (joint ? "true" : "false") << ",\n";
  o << "  \"shared_parameter_variables\": " << count.shared << ",\n";
  o << "  \"design_variables\": " << count.total << ",\n";
  o << "  \"iterations\": " << iterations << ",\n";
  o << "  \"termination\": " << quoted(r0.solve.termination) << ",\n";
  o << "  \"wall_time_s\": " << num(warm + solves, 4) << ",\n";
  o << "  \"rms_mm_all\": [";
  for (size_t k = 0; k < results.size(); ++k)
    o << (k ? ", " : "") << num(1000 * prep::groupStats(results[k].rea, "all").rms, 5);
  o << "],\n  \"provenance\": " << provenanceJson(cfg.provenance) << "\n}\n";
  return o.str();
}

void writeResults(const RunConfig& cfg, const RunResult& r, bool calibrated) {
  io::OutputSet out(cfg.output_dir);
  writeTrialFiles(out, cfg, r, cfg.output_name, "summary.json");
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
    writeTrialFiles(out, cfg, results[k], stems[k], summaries.back());
    names += (k ? ", " : "") + results[k].trial_name;
  }
  writeText(out.add("summary.json"), formatJointSummaryJson(cfg, results, summaries));
  if (calibrated) writeModelFiles(out, cfg, results.front(), cfg.output_name, names);
  out.commit();
}

}  // namespace rea::rea
