// The `scale:` section of a run config (see ScaleConfig), validated with file:line errors.
#include <stdexcept>
#include <tuple>

#include <yaml-cpp/yaml.h>

#include "rea/config/schema.hpp"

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

std::string given(const ConfigNode& n) {  // a structure as written (no paths inside)
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n.yaml();
  return e.c_str();
}

std::string showRange(double start, double end) {
  std::string out;
  if (start > -1e299) out += "start: " + config::show(start);
  if (end < 1e299) out += std::string(out.empty() ? "" : ", ") + "end: " + config::show(end);
  return out.empty() ? "~" : "{" + out + "}";
}

std::string showLoads(const std::vector<std::pair<std::string, std::string>>& loads) {
  if (loads.empty()) return "auto";
  std::string out;
  for (const auto& [prefix, body] : loads) out += (out.empty() ? "{" : ", ") + prefix + ": " + body;
  return out + "}";
}

std::string showMotionTrial(const ScaleConfig& c) {
  if (!c.motion) return "~";
  const MotionTrial& m = *c.motion;
  using config::show;
  std::string out = "{markers: " + config::showPath(m.markers) + ", frames: " + showRange(m.start_s, m.end_s) +
                    ", standing: " + (m.standing_auto ? "auto" : "off") +
                    ", standing_min_s: " + show(m.standing_min_s) +
                    ", standing_motion_mm: " + show(m.standing_motion_mm) + ", max_frames: " + show(m.max_frames) +
                    ", iterations: " + show(m.iterations) + ", tolerance_mm: " + show(m.tolerance_mm);
  if (m.forces)
    out += ", forces: {mot: " + config::showPath(m.forces->mot) + ", loads: " + showLoads(m.forces->loads) +
           ", cop_threshold_n: " + show(m.forces->cop_threshold_n) + "}";
  return out + "}";
}

using Sc = ScaleConfig;

void declareTrials(config::Schema<Sc>& s) {
  s.custom(
      "static_trial", config::Kind::Path, "", false, "a standing trial (.trc): one of static_trial and motion_trial",
      [](Sc& c, const ConfigNode& n) {
        c.static_trial = n.path();
        if (c.frames_where.empty()) c.frames_where = n.where();
      },
      [](const Sc& c) { return config::showPath(c.static_trial); });
  s.structure(
      "motion_trial",
      "calibrate from a motion trial: {markers, frames: {start, end}, standing: auto | off, standing_min_s, "
      "standing_motion_mm, max_frames, iterations, tolerance_mm, forces: {mot, loads, cop_threshold_n}} "
      "(docs/scale-without-static.md)",
      [](Sc& c, const ConfigNode& n) { c.motion = parseMotionTrial(n); }, showMotionTrial);
  s.structure(
      "frames", "{start, end}: the static trial's frames averaged (s)",
      [](Sc& c, const ConfigNode& n) { parseFrames(n, c.start_s, c.end_s, c.frames_where); },
      [](const Sc& c) { return showRange(c.start_s, c.end_s); });
  s.custom(
      "placement_trial", config::Kind::Path, "", false,
      "a second static trial for the pose fit and marker offsets (OpenSim's marker placer)",
      [](Sc& c, const ConfigNode& n) {
        c.placement_trial = n.path();
        if (c.placement_frames_where.empty()) c.placement_frames_where = n.where();
      },
      [](const Sc& c) { return config::showPath(c.placement_trial); });
  s.structure(
      "placement_frames", "{start, end}: the placement trial's frames (s)",
      [](Sc& c, const ConfigNode& n) {
        parseFrames(n, c.placement_start_s, c.placement_end_s, c.placement_frames_where);
      },
      [](const Sc& c) { return showRange(c.placement_start_s, c.placement_end_s); });
  s.path(
      "marker_set", true, "the generic model's marker set (YAML)",
      [](Sc& c, const std::string& v) { c.marker_set = v; },
      [](const Sc& c) { return config::showPath(c.marker_set); });
}

void declareSubject(config::Schema<Sc>& s) {
  s.custom(
      "subject", config::Kind::Structure, "", true, "{mass_kg: kg | force_plates, height_m, sex: male | female, name}",
      [](Sc& c, const ConfigNode& n) { parseSubject(n, c); },
      [](const Sc& c) {
        return "{mass_kg: " + (c.mass_kg ? config::show(*c.mass_kg) : std::string("force_plates")) +
               ", height_m: " + config::show(c.subject.height_m) + ", sex: " + model::toString(c.subject.sex) +
               (c.subject.name.empty() ? "" : ", name: " + config::quoted(c.subject.name)) + "}";
      });
  s.structure(
      "forces", "{file: .mot, vertical: [column labels], g}: the subject's mass from force plates",
      [](Sc& c, const ConfigNode& n) { c.force_plates = parseForces(n); },
      [](const Sc& c) {
        if (!c.force_plates) return std::string("~");
        return "{file: " + config::showPath(c.force_plates->file) +
               ", vertical: " + config::showList(c.force_plates->vertical) + ", g: " + config::show(c.force_plates->g) +
               "}";
      });
  s.custom(
      "back_model", config::Kind::Text, "", false, "the model's back: 1bjm, 2bjm-d or 2bjm-i",
      [](Sc& c, const ConfigNode& n) {
        try {
          c.subject.back = model::parseBackModel(n.string());
        } catch (const std::invalid_argument& e) {
          n.fail(e.what());
        }
      },
      [](const Sc& c) { return model::toString(c.subject.back); });
  s.structure(
      "lab_frame", "{up: axis, forward: axis} of the trials (X, Y or Z, signed)",
      [](Sc& c, const ConfigNode& lab) {
        lab.rejectUnknownKeys({"up", "forward"});
        c.lab.up = lab.get("up", std::string("Y"));
        c.lab.forward = lab.get("forward", std::string("X"));
        try {
          c.lab.worldFromLab();
        } catch (const ScaleError& e) {
          lab.fail(e.what());
        }
      },
      [](const Sc& c) { return "{up: " + c.lab.up + ", forward: " + c.lab.forward + "}"; });
  s.custom(
      "landmarks", config::Kind::Structure, "", true,
      "the anatomical markers: pelvis {right_asis, left_asis, sacrum | right_psis + left_psis}, hip_regression, "
      "knee_*, ankle_*, foot_*, hip_*, shoulder_*, elbow_*, wrist_*, head (docs/scale-and-ik.md)",
      [](Sc& c, const ConfigNode& n) {
        c.landmarks = parseLandmarks(n);
        c.landmarks_given = given(n);
      },
      [](const Sc& c) { return c.landmarks_given.empty() ? std::string("~") : c.landmarks_given; });
}

void declareFitAndChecks(config::Schema<Sc>& s) {
  s.number(
      "fit.marker_weight", "", config::atLeast(0), "the pose fit's weight of a marker no group or marker entry names",
      [](Sc& c, double v) { c.marker_weight = v; }, [](const Sc& c) { return config::show(c.marker_weight); });
  s.number(
      "fit.joint_centre_weight", "", config::atLeast(0), "weight of the virtual joint-centre markers",
      [](Sc& c, double v) { c.joint_centre_weight = v; },
      [](const Sc& c) { return config::show(c.joint_centre_weight); });
  s.number(
      "fit.foot_landmark_weight", "", config::atLeast(0), "weight of the heel and toe-tip targets",
      [](Sc& c, double v) { c.foot_landmark_weight = v; },
      [](const Sc& c) { return config::show(c.foot_landmark_weight); });
  s.structure(
      "fit.groups", "weight per marker group",
      [](Sc& c, const ConfigNode& n) {
        for (const auto& [k, v] : n.entries()) c.group_weights[k] = v.nonNegative();
      },
      [](const Sc& c) { return config::showMap(c.group_weights); });
  s.structure(
      "fit.markers", "weight per marker name",
      [](Sc& c, const ConfigNode& n) {
        for (const auto& [k, v] : n.entries()) c.marker_weights[k] = v.nonNegative();
      },
      [](const Sc& c) { return config::showMap(c.marker_weights); });
  s.number(
      "warnings.placement_shift_mm", "mm", config::above(0),
      "warn when a marker moves more than this on its segment between the two statics",
      [](Sc& c, double v) { c.placement_warn_mm = v; }, [](const Sc& c) { return config::show(c.placement_warn_mm); });
  s.number(
      "warnings.static_motion_mm", "mm", config::above(0), "warn above this RMS marker motion over the averaged frames",
      [](Sc& c, double v) { c.static_motion_warn_mm = v; },
      [](const Sc& c) { return config::show(c.static_motion_warn_mm); });
  s.number(
      "warnings.implausible_fraction", "", {0, 1, true, true, ""},
      "flag lengths and widths beyond this fraction of the generic model's",
      [](Sc& c, double v) { c.plausible_fraction = v; },
      [](const Sc& c) { return config::show(c.plausible_fraction); });
  s.structure(
      "reference", "OpenSim values to print beside the measured ones: {source, <measurement>: value}",
      [](Sc& c, const ConfigNode& n) { parseReference(n, c); },
      [](const Sc& c) {
        std::string out = c.reference_source.empty() ? "" : "source: " + config::quoted(c.reference_source);
        for (const auto& [k, v] : c.reference) out += (out.empty() ? "" : ", ") + k + ": " + config::show(v);
        return "{" + out + "}";
      });
  for (const auto& [key, doc, member] :
       {std::tuple{"output.urdf", "the scaled model (URDF)", &Sc::output_urdf},
        std::tuple{"output.markers", "its marker set (YAML)", &Sc::output_markers},
        std::tuple{"output.report", "the text report (its stem names the summary)", &Sc::output_report}}) {
    const auto m = member;
    s.path(
        key, true, doc, [m](Sc& c, const std::string& v) { c.*m = v; },
        [m](const Sc& c) { return config::showPath(c.*m); });
  }
}

/// The rules across keys: one calibration trial, placement with a static, a mass source, and
/// functional joints only with a motion.
void declareRules(config::Schema<Sc>& s) {
  s.rule([](const Sc&, const ConfigNode& n) {
    if (n.has("static_trial") == n.has("motion_trial"))
      n.fail("expected either 'static_trial' (a standing trial) or 'motion_trial' (a walking or other motion trial)");
    if (n.has("motion_trial"))
      for (const char* key : {"frames", "placement_trial", "placement_frames"})
        if (n.has(key)) n[key].fail("goes with 'static_trial'; with 'motion_trial' use motion_trial.frames");
    if (n.has("placement_frames") && !n.has("placement_trial")) n["placement_frames"].fail("needs 'placement_trial'");
  });
  s.rule([](const Sc& c, const ConfigNode& n) {
    if (!c.mass_kg && !c.force_plates && !(c.motion && c.motion->forces))
      n["subject"]["mass_kg"].fail(c.motion
                                       ? "'force_plates' needs motion_trial.forces (mot, loads) or a 'forces' section"
                                       : "'force_plates' needs a 'forces' section (file, vertical columns)");
    if (c.motion) return;
    for (const SideLandmarks* side : {&c.landmarks.right, &c.landmarks.left})
      for (const JointMarkers* j : {&side->knee, &side->ankle})
        if (j->functional)
          throw config::ConfigError(j->functional_where +
                                    ": a functional joint centre needs the motion of a "
                                    "'motion_trial' (a static trial has none)");
  });
}

config::Schema<Sc> buildSchema() {
  config::Schema<Sc> s("scale");
  declareTrials(s);
  declareSubject(s);
  declareFitAndChecks(s);
  declareRules(s);
  return s;
}

}  // namespace

const config::Schema<ScaleConfig>& scaleConfigSchema() {
  static const config::Schema<ScaleConfig> s = buildSchema();
  return s;
}

ScaleConfig parseScaleConfig(const ConfigNode& root) {
  ScaleConfig start;
  start.source = root.file();
  ScaleConfig c = scaleConfigSchema().parse(root["scale"], start);
  if (c.motion) c.frames_where = c.motion->frames_where;
  return c;
}

std::string printScaleConfig(const ScaleConfig& c) { return scaleConfigSchema().print(c); }

std::string scaleConfigMarkdown() {
  return "## The `scale:` section (rea_scale)\n\n"
         "Generated from the schema (`src/scale/scale_config.cpp`); `rea_scale --config FILE --print-config` prints\n"
         "the effective section. What each landmark means: [scale-and-ik.md](scale-and-ik.md).\n\n" +
         scaleConfigSchema().markdown(ScaleConfig{});
}

ScaleConfig loadScaleConfig(const std::string& path) { return parseScaleConfig(config::ConfigNode::load(path)); }

}  // namespace rea::prep
