// The `scale:` section of a run config (see ScaleConfig), validated with file:line errors.
#include <stdexcept>

#include "rea/scale/scale.hpp"

namespace rea::prep {

namespace {

using config::ConfigNode;

MarkerField markerField(const ConfigNode& parent, const std::string& key) {
  const ConfigNode n = parent.optional(key);
  if (!n.present()) return {};
  return {n.string(), n.where()};
}

MarkerField requiredMarker(const ConfigNode& parent, const std::string& key) {
  const ConfigNode n = parent[key];
  return {n.string(), n.where()};
}

// {marker: R_KJC} (the centre itself), or {lateral, medial | width_m}; with a centre marker the
// lateral/medial pair is optional and only gives the width.
JointMarkers jointMarkers(const ConfigNode& n, bool needs_medial_or_width, bool may_be_functional = false) {
  n.rejectUnknownKeys({"marker", "lateral", "medial", "width_m", "functional"});
  JointMarkers j;
  if (n.has("functional")) {
    if (!may_be_functional) n["functional"].fail("only a knee or an ankle can be functional");
    j.functional = n["functional"].boolean();
    j.functional_where = n["functional"].where();
  }
  if (j.functional) {
    for (const char* key : {"marker", "lateral", "medial"})
      if (n.has(key))
        n[key].fail("a functional joint centre comes from the motion, not from a '" + std::string(key) + "' marker");
    if (n.has("width_m")) j.width_m = n["width_m"].positive();
    return j;
  }
  j.centre = markerField(n, "marker");
  j.lateral = j.centre.given() ? markerField(n, "lateral") : requiredMarker(n, "lateral");
  j.medial = markerField(n, "medial");
  if (n.has("width_m")) j.width_m = n["width_m"].positive();
  if (j.medial.given() && !j.lateral.given()) n.fail("'medial' needs a 'lateral' marker too");
  if (needs_medial_or_width && !j.centre.given() && !j.medial.given() && !j.width_m)
    n.fail("needs 'marker' (the joint centre), 'medial' (a marker) or 'width_m' (the joint width)");
  return j;
}

void finishSide(const ConfigNode& lm, const std::string& sx, SideLandmarks& side) {
  if (lm.has("elbow" + sx)) side.elbow = jointMarkers(lm["elbow" + sx], false);
  if (lm.has("wrist" + sx)) side.wrist = jointMarkers(lm["wrist" + sx], true);
}

void parseSide(const ConfigNode& lm, const std::string& sx, SideLandmarks& side) {
  side.knee = jointMarkers(lm["knee" + sx], true, true);
  side.ankle = jointMarkers(lm["ankle" + sx], true, true);
  const ConfigNode foot = lm["foot" + sx];
  foot.rejectUnknownKeys({"heel", "toe"});
  side.heel = requiredMarker(foot, "heel");
  side.toe = requiredMarker(foot, "toe");
  if (lm.has("hip" + sx)) {
    const ConfigNode hip = lm["hip" + sx];
    hip.rejectUnknownKeys({"marker"});
    side.hip_centre = requiredMarker(hip, "marker");
  }
  if (lm.has("shoulder" + sx)) {
    const ConfigNode sh = lm["shoulder" + sx];
    sh.rejectUnknownKeys({"marker", "acromion", "offset_m"});
    side.shoulder_centre = markerField(sh, "marker");
    if (side.shoulder_centre.given() == sh.has("acromion"))
      sh.fail("expected either 'marker' (the shoulder centre) or 'acromion' (+ optional offset_m)");
    if (side.shoulder_centre.given()) return finishSide(lm, sx, side);
    side.acromion = requiredMarker(sh, "acromion");
    if (sh.has("offset_m")) {
      const std::vector<double> v = sh["offset_m"].numbers(3);
      side.shoulder_offset = Eigen::Vector3d(v[0], v[1], v[2]);
    }
  }
  finishSide(lm, sx, side);
}

ScaleLandmarks parseLandmarks(const ConfigNode& lm) {
  lm.rejectUnknownKeys({"pelvis", "hip_regression", "hip_r", "hip_l", "knee_r", "knee_l", "ankle_r", "ankle_l",
                        "foot_r", "foot_l", "shoulder_r", "shoulder_l", "elbow_r", "elbow_l", "wrist_r", "wrist_l",
                        "head"});
  ScaleLandmarks out;
  const ConfigNode pelvis = lm["pelvis"];
  pelvis.rejectUnknownKeys({"right_asis", "left_asis", "sacrum", "right_psis", "left_psis"});
  out.right_asis = requiredMarker(pelvis, "right_asis");
  out.left_asis = requiredMarker(pelvis, "left_asis");
  out.sacrum = markerField(pelvis, "sacrum");
  out.right_psis = markerField(pelvis, "right_psis");
  out.left_psis = markerField(pelvis, "left_psis");
  const bool psis = out.right_psis.given() && out.left_psis.given();
  if (out.sacrum.given() == psis || out.right_psis.given() != out.left_psis.given())
    pelvis.fail("needs either 'sacrum' or both 'right_psis' and 'left_psis'");
  if (lm.has("hip_regression")) {
    const ConfigNode h = lm["hip_regression"];
    const std::string name = h.string();
    if (name == "harrington2007")
      out.hip_regression = HipRegression::Harrington2007;
    else if (name == "bell1990")
      out.hip_regression = HipRegression::Bell1990;
    else
      h.fail("expected harrington2007 or bell1990, got '" + name + "'");
  }
  parseSide(lm, "_r", out.right);
  parseSide(lm, "_l", out.left);
  if (lm.has("head")) {
    const ConfigNode head = lm["head"];
    head.rejectUnknownKeys({"top"});
    out.head_top = requiredMarker(head, "top");
  }
  return out;
}

void parseSubject(const ConfigNode& n, ScaleConfig& c) {
  n.rejectUnknownKeys({"mass_kg", "height_m", "sex", "name"});
  c.subject.height_m = n["height_m"].positive();
  const ConfigNode mass = n["mass_kg"];
  if (mass.isScalar() && mass.string() == "force_plates") {
    c.mass_kg.reset();
  } else {
    c.mass_kg = mass.positive();
  }
  try {
    c.subject.sex = model::parseSex(n["sex"].string());
  } catch (const std::invalid_argument& e) {
    n["sex"].fail(e.what());
  }
  if (n.has("name")) c.subject.name = n["name"].string();
}

ForcePlateMass parseForces(const ConfigNode& n) {
  n.rejectUnknownKeys({"file", "vertical", "g"});
  ForcePlateMass f;
  f.file = n["file"].path();
  f.vertical = n["vertical"].strings();
  if (f.vertical.empty()) n["vertical"].fail("expected at least one column label");
  f.g = n.get<double>("g", f.g);
  if (!(f.g > 0.0)) n["g"].fail("expected a positive number");
  f.where = n.where();
  return f;
}

void parseFit(const ConfigNode& n, ScaleConfig& c) {
  n.rejectUnknownKeys({"marker_weight", "joint_centre_weight", "foot_landmark_weight", "groups", "markers"});
  if (n.has("marker_weight")) c.marker_weight = n["marker_weight"].nonNegative();
  if (n.has("joint_centre_weight")) c.joint_centre_weight = n["joint_centre_weight"].nonNegative();
  if (n.has("foot_landmark_weight")) c.foot_landmark_weight = n["foot_landmark_weight"].nonNegative();
  for (const auto& [k, v] : n.optional("groups").entries()) c.group_weights[k] = v.nonNegative();
  for (const auto& [k, v] : n.optional("markers").entries()) c.marker_weights[k] = v.nonNegative();
}

void parseReference(const ConfigNode& n, ScaleConfig& c) {
  static const std::vector<std::string> kKeys = {"source",       "thigh_r",        "thigh_l",       "shank_r",
                                                 "shank_l",      "foot_r",         "foot_l",        "upper_arm_r",
                                                 "upper_arm_l",  "forearm_r",      "forearm_l",     "knee_width_r",
                                                 "knee_width_l", "ankle_width_r",  "ankle_width_l", "pelvis_width",
                                                 "pelvis_depth", "hip_separation", "trunk_height",  "mass_kg"};
  n.rejectUnknownKeys(kKeys);
  for (const auto& [k, v] : n.entries()) {
    if (k == "source")
      c.reference_source = v.string();
    else
      c.reference[k] = v.positive();
  }
}

void parseFrames(const ConfigNode& n, double& start, double& end, std::string& where) {
  n.rejectUnknownKeys({"start", "end"});
  if (n.has("start")) start = n["start"].number();
  if (n.has("end")) end = n["end"].number();
  if (end < start) n["end"].fail("end is before start");
  where = n.where();
}

void parseWarnings(const ConfigNode& n, ScaleConfig& c) {
  n.rejectUnknownKeys({"placement_shift_mm", "static_motion_mm", "implausible_fraction"});
  if (n.has("placement_shift_mm")) c.placement_warn_mm = n["placement_shift_mm"].positive();
  if (n.has("static_motion_mm")) c.static_motion_warn_mm = n["static_motion_mm"].positive();
  if (n.has("implausible_fraction")) {
    c.plausible_fraction = n["implausible_fraction"].positive();
    if (c.plausible_fraction >= 1.0) n["implausible_fraction"].fail("expected a fraction below 1");
  }
}

// forces: {mot: grf.mot, loads: {R_: calcn_r, L_: calcn_l} | auto, cop_threshold_n: 20}
MotionForces parseMotionForces(const ConfigNode& n) {
  n.rejectUnknownKeys({"mot", "loads", "cop_threshold_n"});
  MotionForces f;
  f.mot = n["mot"].path();
  f.where = n.where();
  const ConfigNode loads = n["loads"];
  if (loads.isScalar()) {
    if (loads.string() != "auto")
      loads.fail("expected a map of column prefix: body, or 'auto', got '" + loads.string() + "'");
  } else {
    for (const auto& [prefix, body] : loads.entries()) f.loads.emplace_back(prefix, body.string());
    if (f.loads.empty()) loads.fail("expected column prefix: body entries (e.g. R_: calcn_r), or 'auto'");
  }
  if (n.has("cop_threshold_n")) f.cop_threshold_n = n["cop_threshold_n"].nonNegative();
  return f;
}

// motion_trial: {markers, frames: {start, end}, standing: auto | off, standing_min_s,
// standing_motion_mm, max_frames, iterations, tolerance_mm, forces}
MotionTrial parseMotionTrial(const ConfigNode& n) {
  n.rejectUnknownKeys({"markers", "frames", "standing", "standing_min_s", "standing_motion_mm", "max_frames",
                       "iterations", "tolerance_mm", "forces"});
  MotionTrial m;
  m.markers = n["markers"].path();
  m.where = n["markers"].where();
  m.frames_where = n.where();
  if (n.has("frames")) parseFrames(n["frames"], m.start_s, m.end_s, m.frames_where);
  if (n.has("standing")) {
    const std::string v = n["standing"].string();
    if (v != "auto" && v != "off")
      n["standing"].fail("expected 'auto' (use a still span if the trial has one) or 'off', got '" + v + "'");
    m.standing_auto = v == "auto";
  }
  if (n.has("standing_min_s")) m.standing_min_s = n["standing_min_s"].positive();
  if (n.has("standing_motion_mm")) m.standing_motion_mm = n["standing_motion_mm"].positive();
  if (n.has("max_frames")) {
    m.max_frames = n["max_frames"].integer();
    if (m.max_frames < 3) n["max_frames"].fail("expected at least 3 frames");
  }
  if (n.has("iterations")) {
    m.iterations = n["iterations"].integer();
    if (m.iterations < 1) n["iterations"].fail("expected at least 1 iteration");
  }
  if (n.has("tolerance_mm")) m.tolerance_mm = n["tolerance_mm"].positive();
  if (n.has("forces")) m.forces = parseMotionForces(n["forces"]);
  return m;
}

// Exactly one of static_trial and motion_trial; frames and placement_trial go with a static.
void parseTrialSource(const ConfigNode& s, ScaleConfig& c) {
  if (s.has("static_trial") == s.has("motion_trial"))
    s.fail("expected either 'static_trial' (a standing trial) or 'motion_trial' (a walking or other motion trial)");
  if (s.has("static_trial")) {
    c.static_trial = s["static_trial"].path();
    c.frames_where = s["static_trial"].where();
    return;
  }
  c.motion = parseMotionTrial(s["motion_trial"]);
  c.frames_where = c.motion->frames_where;
  for (const char* key : {"frames", "placement_trial", "placement_frames"})
    if (s.has(key)) s[key].fail("goes with 'static_trial'; with 'motion_trial' use motion_trial.frames");
}

void parseOutput(const ConfigNode& n, ScaleConfig& c) {
  n.rejectUnknownKeys({"urdf", "markers", "report"});
  c.output_urdf = n["urdf"].path();
  c.output_markers = n["markers"].path();
  c.output_report = n["report"].path();
}

}  // namespace

ScaleConfig parseScaleConfig(const ConfigNode& root) {
  const ConfigNode s = root["scale"];
  s.rejectUnknownKeys({"static_trial", "motion_trial", "marker_set", "subject", "forces", "back_model", "lab_frame",
                       "frames", "placement_trial", "placement_frames", "warnings", "landmarks", "fit", "output",
                       "reference"});
  ScaleConfig c;
  c.source = root.file();
  parseTrialSource(s, c);
  if (s.has("placement_trial")) {
    c.placement_trial = s["placement_trial"].path();
    c.placement_frames_where = s["placement_trial"].where();
  }
  if (s.has("placement_frames")) {
    if (c.placement_trial.empty()) s["placement_frames"].fail("needs 'placement_trial'");
    parseFrames(s["placement_frames"], c.placement_start_s, c.placement_end_s, c.placement_frames_where);
  }
  if (s.has("warnings")) parseWarnings(s["warnings"], c);
  c.marker_set = s["marker_set"].path();
  parseSubject(s["subject"], c);
  if (s.has("forces")) c.force_plates = parseForces(s["forces"]);
  if (!c.mass_kg && !c.force_plates && !(c.motion && c.motion->forces))
    s["subject"]["mass_kg"].fail(c.motion
                                     ? "'force_plates' needs motion_trial.forces (mot, loads) or a 'forces' section"
                                     : "'force_plates' needs a 'forces' section (file, vertical columns)");
  if (s.has("back_model")) {
    try {
      c.subject.back = model::parseBackModel(s["back_model"].string());
    } catch (const std::invalid_argument& e) {
      s["back_model"].fail(e.what());
    }
  }
  if (s.has("lab_frame")) {
    const ConfigNode lab = s["lab_frame"];
    lab.rejectUnknownKeys({"up", "forward"});
    c.lab.up = lab.get("up", "Y");
    c.lab.forward = lab.get("forward", "X");
    try {
      c.lab.worldFromLab();
    } catch (const ScaleError& e) {
      lab.fail(e.what());
    }
  }
  if (s.has("frames")) parseFrames(s["frames"], c.start_s, c.end_s, c.frames_where);
  c.landmarks = parseLandmarks(s["landmarks"]);
  if (s.has("fit")) parseFit(s["fit"], c);
  parseOutput(s["output"], c);
  if (s.has("reference")) parseReference(s["reference"], c);
  if (!c.motion)
    for (const SideLandmarks* side : {&c.landmarks.right, &c.landmarks.left})
      for (const JointMarkers* j : {&side->knee, &side->ankle})
        if (j->functional)
          throw config::ConfigError(j->functional_where +
                                    ": a functional joint centre needs the motion of a "
                                    "'motion_trial' (a static trial has none)");
  return c;
}

ScaleConfig loadScaleConfig(const std::string& path) { return parseScaleConfig(config::ConfigNode::load(path)); }

}  // namespace rea::prep
