#include "rea/elim/step_summaries.hpp"

#include "rea/trial/trial_checks.hpp"
#include "rea/elim/outputs.hpp"
#include "summary_json.hpp"

namespace rea::elim {

namespace {

using summary_json::Json;
using summary_json::number;

Json filesJson(const StepFiles& files) {
  Json o = Json::object();
  for (const auto& [role, name] : files) o[role] = name;
  return o;
}

Json warningsJson(const std::vector<std::string>& warnings) {
  Json a = Json::array();
  for (const std::string& w : warnings) a.push_back({{"code", "data"}, {"message", w}});
  return a;
}

Json mm(double metres, int samples) { return samples ? number(1000.0 * metres) : Json(nullptr); }

/// Per segment group: RMS, maximum and worst-frame RMS (mm).
Json groupsJson(const prep::IkSequence& s) {
  Json o = Json::object();
  for (const std::string& g : prep::reportGroups()) {
    const prep::ErrorStats st = prep::groupStats(s, g);
    o[g] = {{"rms", mm(st.rms, st.samples)},
            {"max", mm(st.max, st.samples)},
            {"worst_frame_rms", mm(st.worst_frame_rms, st.samples)}};
  }
  return o;
}

Json markerRowsJson(const prep::IkSequence& raw, const prep::IkSequence* filtered) {
  Json a = Json::array();
  for (size_t k = 0; k < raw.markers.size(); ++k) {
    const prep::ErrorStats st = prep::markerStats(raw, {raw.markers[k]});
    Json row = {{"name", raw.markers[k]},
                {"segment", raw.groups[k]},
                {"rms_mm", mm(st.rms, st.samples)},
                {"max_mm", mm(st.max, st.samples)},
                {"frames", st.samples}};
    if (filtered) {
      const prep::ErrorStats f = prep::markerStats(*filtered, {raw.markers[k]});
      row["target_rms_mm"] = mm(f.rms, f.samples);
    }
    a.push_back(row);
  }
  return a;
}

}  // namespace

std::string formatIkSummaryJson(const prep::IkRunConfig& cfg, const prep::Trial& trial, const prep::IkRunResult& r,
                                const InitialResidualCheck* check, const StepFiles& files, const std::string& program) {
  Json o;
  o["schema_version"] = kStepSummarySchemaVersion;
  o["step"] = "ik";
  o["program"] = program;
  o["trial"] = trial.settings.markersFile;
  o["model_file"] = cfg.model_path;
  o["marker_set_file"] = cfg.marker_set_path;
  o["window"] = trial.window.description;
  o["window_s"] = Json::array({number(trial.window.start), number(trial.window.end)});
  o["frames"] = r.sequence.q.rows();
  o["solve_time_s"] = number(r.seconds);
  o["unconverged_frames"] = r.sequence.unconverged_frames;
  o["model_mass_kg"] = number(r.model_mass);
  Json excluded = Json::array();
  for (const auto& [a, b] : r.plate_mass.excluded) excluded.push_back(Json::array({number(a), number(b)}));
  o["force_plate_mass"] = {{"mass_kg", r.force_plate_mass > 0 ? number(r.force_plate_mass) : Json(nullptr)},
                           {"samples_used", r.plate_mass.samples_used},
                           {"samples_total", r.plate_mass.samples_total},
                           {"excluded_s", excluded}};
  if (trial.hasForces())
    summary_json::stancesJson(prep::checkContacts(trial, prep::footTracks(r.marker_set, trial.markers.names)).stances,
                              o);
  else
    summary_json::stancesJson({}, o);
  const bool filtered = trial.settings.markersHz > 0;
  o["rms_mm"] = groupsJson(r.raw);
  if (filtered) o["target_rms_mm"] = groupsJson(r.sequence);
  if (!cfg.refine_markers.empty()) {
    o["refined_markers"] = cfg.refine_markers;
    o["static_offsets_target_rms_mm"] = groupsJson(r.static_offsets);
  }
  o["markers"] = markerRowsJson(r.raw, filtered ? &r.sequence : nullptr);
  Json best = Json::array();
  for (const prep::BestCaseRow& b : r.best_case)
    best.push_back({{"name", b.name},
                    {"markers", b.markers},
                    {"best_rms_mm", mm(b.best.rms, b.best.samples)},
                    {"ik_rms_mm", mm(b.ik.rms, b.ik.samples)}});
  o["best_case"] = best;
  if (check) o["initial_residuals"] = summary_json::initialCheckJson(*check);
  o["warnings"] = warningsJson(r.warnings);
  o["files"] = filesJson(files);
  return o.dump(2) + "\n";
}

std::string formatScaleSummaryJson(const prep::ScaleConfig& cfg, const prep::ScaleResult& r, const StepFiles& files,
                                   const std::string& program) {
  Json o;
  o["schema_version"] = kStepSummarySchemaVersion;
  o["step"] = "scale";
  o["program"] = program;
  o["trial"] = prep::calibrationTrial(cfg);
  o["source"] = r.motion ? (r.motion->source == prep::MotionFit::Source::Standing ? "standing span of a motion trial"
                                                                                  : "frames of a motion trial")
                         : "static trial";
  o["marker_set_file"] = cfg.marker_set;
  o["mass_kg"] = number(r.mass_kg);
  o["mass_source"] = r.mass_source;
  o["height_m"] = number(r.description.subject.height_m);
  o["frames_averaged"] = r.frames_averaged;
  o["heading_deg"] = number(r.heading_deg);
  Json lengths = Json::object();
  for (const auto& [name, v] : r.lengths) lengths[name] = number(v);
  o["lengths_m"] = lengths;
  Json checks = Json::array();
  for (const prep::PlausibilityCheck& c : r.plausibility)
    checks.push_back(
        {{"name", c.name},
         {"measured_m", number(c.measured)},
         {"generic_m", number(c.generic)},
         {"kind", c.width ? "width (generic: its upper bound)" : "length (generic: de Leva for the height)"},
         {"plausible", c.plausible}});
  o["plausibility"] = checks;
  Json residuals = Json::array();
  for (const prep::MarkerResidual& m : r.residuals)
    residuals.push_back({{"name", m.name},
                         {"before_mm", number(1000.0 * m.before)},
                         {"after_mm", number(1000.0 * m.after)},
                         {"virtual", m.virtual_marker}});
  o["marker_residuals"] = residuals;
  o["offsets_moved"] = r.moved;
  o["offsets_kept"] = r.kept;
  o["unused_markers"] = r.unused_markers;
  Json segments = Json::array();
  for (const model::GeneratedLink& l : r.description.links)
    if (l.massive) segments.push_back({{"body", l.name}, {"mass_kg", number(l.mass)}});
  o["segments"] = segments;
  if (r.motion) {
    const prep::MotionFit& m = *r.motion;
    Json groups = Json::object();
    for (const auto& [g, v] : m.group_rms) groups[g] = number(1000.0 * v);
    Json functional = Json::array();
    for (const prep::FunctionalJoint& f : m.functional)
      functional.push_back({{"joint", f.joint},
                            {"residual_mm", number(1000.0 * f.residual_m)},
                            {"hinge_ratio", number(f.hinge_ratio)},
                            {"frames", f.frames}});
    o["motion_fit"] = {{"span_s", Json::array({number(m.span_start), number(m.span_end)})},
                       {"frames", m.frame_times.size()},
                       {"frames_skipped", m.frames_skipped},
                       {"iterations", m.iterations},
                       {"converged", m.converged},
                       {"last_offset_change_mm", number(1000.0 * m.last_offset_change_m)},
                       {"rms_mm", groups},
                       {"functional_joints", functional},
                       {"standing_note", m.standing_note},
                       {"mass_note", m.mass_note}};
  }
  o["warnings"] = warningsJson(r.warnings);
  o["files"] = filesJson(files);
  return o.dump(2) + "\n";
}

}  // namespace rea::elim
