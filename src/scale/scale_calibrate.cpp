// Static calibration: trial -> landmarks -> subject model -> pose fit -> marker offsets.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "rea/dynamics/algorithms.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/trial/heading.hpp"
#include "rea/ik/ik.hpp"
#include "rea/trial/markers.hpp"
#include "scale_detail.hpp"

namespace rea::prep {

namespace detail {

using Eigen::Vector3d;

void rotateToWorld(io::MarkerTable& table, const Eigen::Matrix3d& R) {
  for (Eigen::Matrix3Xd& f : table.frames) f = R * f;
}

// Mean summed vertical force / g over the averaged time range.
double forcePlateMass(const ForcePlateMass& fp, double start_s, double end_s) {
  const io::Storage s = io::readStorage(fp.file);
  double sum = 0.0;
  int n = 0;
  for (int r = 0; r < s.numRows(); ++r) {
    if (s.time[r] < start_s - 1e-9 || s.time[r] > end_s + 1e-9) continue;
    double fy = 0.0;
    for (const std::string& label : fp.vertical) {
      const int c = s.columnIndex(label);
      if (c < 0) throw config::ConfigError(fp.where + ": column '" + label + "' is not in " + fp.file);
      fy += s.data(r, c);
    }
    sum += fy;
    ++n;
  }
  if (n == 0) throw config::ConfigError(fp.where + ": " + fp.file + " has no rows in the static time range");
  return sum / n / fp.g;
}

const model::MarkerDef* prior(const model::MarkerSet& set, const MarkerField& f) {
  const int i = f.given() ? set.find(f.marker) : -1;
  return i >= 0 ? &set.markers[i] : nullptr;
}

// The pelvis anatomical frame built from the prior offsets of the pelvis markers, i.e. the
// anatomical frame expressed in the model's pelvis frame.
PelvisFrame priorPelvisFrame(const model::MarkerSet& set, const ScaleLandmarks& lm) {
  auto offset = [&](const MarkerField& f) {
    const model::MarkerDef* m = prior(set, f);
    if (!m) throw config::ConfigError(f.where + ": marker '" + f.marker + "' is not in the marker set " + set.source);
    if (m->body != "pelvis")
      throw config::ConfigError(f.where + ": marker '" + f.marker + "' is on body '" + m->body + "', not the pelvis");
    return m->offset;
  };
  const Vector3d sacrum =
      lm.sacrum.given() ? offset(lm.sacrum) : Vector3d(0.5 * (offset(lm.right_psis) + offset(lm.left_psis)));
  return pelvisAnatomicalFrame(offset(lm.right_asis), offset(lm.left_asis), sacrum);
}

model::SubjectMeasurements measuredDimensions(const ScaleResult& r, const PelvisFrame& prior_pelvis) {
  model::SubjectMeasurements m;
  auto length = [&](const std::string& key) {
    const auto it = r.lengths.find(key);
    return it != r.lengths.end() ? std::optional<double>(it->second) : std::nullopt;
  };
  const PelvisFrame& lab = r.landmarks.pelvis;
  for (const bool right : {true, false}) {
    const std::string sx = right ? "_r" : "_l";
    model::SideMeasurements& s = right ? m.right : m.left;
    s.thigh_m = length("thigh" + sx);
    s.shank_m = length("shank" + sx);
    s.foot_m = length("foot" + sx);
    s.upper_arm_m = length("upper_arm" + sx);
    s.forearm_m = length("forearm" + sx);
    const Vector3d local = lab.R.transpose() * (r.landmarks.points.at("hip" + sx) - lab.origin);
    s.hip = prior_pelvis.toParent(local);
  }
  return m;
}

// The pose-fit targets: the prior dynamic markers plus virtual joint-centre markers fixed in
// the model (hip, knee, knee epicondyles, ankle, heel, toe tip, shoulder, elbow, wrist), their
// measured positions appended to the averaged frame. With these the skeleton's pose follows
// the measured joint centres, whatever the prior offsets.
FitTargets fitTargets(const model::MarkerSet& prior_set, const model::FullBodyDescription& d, const StaticLandmarks& lm,
                      const io::MarkerTable& table, const Eigen::Matrix3Xd& mean) {
  FitTargets t;
  t.set.source = prior_set.source;
  for (const model::MarkerDef& m : prior_set.markers)
    if (!m.static_only) t.set.markers.push_back(m);
  t.names = table.names;
  std::vector<Vector3d> measured;
  auto add = [&](const std::string& name, const std::string& body, const Vector3d& local, const Vector3d& world) {
    const bool foot = name.rfind("heel", 0) == 0 || name.rfind("toe", 0) == 0;
    t.set.markers.push_back({"@" + name, body, local, foot ? kFootLandmarkGroup : kJointCentreGroup, false});
    t.names.push_back("@" + name);
    measured.push_back(world);
  };
  // measured landmark -> model landmark
  static const std::vector<std::pair<std::string, std::string>> kTargets = {
      {"hip_r", "hip_r"},     {"hip_l", "hip_l"},     {"knee_r", "knee_r"},         {"knee_l", "knee_l"},
      {"ankle_r", "ankle_r"}, {"ankle_l", "ankle_l"}, {"heel_r", "heel_r"},         {"heel_l", "heel_l"},
      {"toe_r", "toe_tip_r"}, {"toe_l", "toe_tip_l"}, {"shoulder_r", "shoulder_r"}, {"shoulder_l", "shoulder_l"},
      {"elbow_r", "elbow_r"}, {"elbow_l", "elbow_l"}, {"wrist_r", "wrist_r"},       {"wrist_l", "wrist_l"}};
  for (const auto& [key, model_key] : kTargets) {
    if (!lm.points.count(key) || !d.landmarks.count(model_key)) continue;
    const model::Landmark& l = d.landmarks.at(model_key);
    add(key, l.body, l.position, lm.points.at(key));
  }
  for (const std::string sx : {"_r", "_l"}) {
    if (!lm.widths.count("knee" + sx) || !lm.points.count("knee_lateral" + sx)) continue;
    const model::Landmark& k = d.landmarks.at("knee" + sx);
    const Vector3d half(0.0, 0.0, (sx == std::string("_r") ? 0.5 : -0.5) * lm.widths.at("knee" + sx));
    add("knee_lateral" + sx, k.body, k.position + half, lm.points.at("knee_lateral" + sx));
    add("knee_medial" + sx, k.body, k.position - half, lm.points.at("knee_medial" + sx));
  }
  t.frame.resize(3, mean.cols() + long(measured.size()));
  t.frame.leftCols(mean.cols()) = mean;
  for (size_t i = 0; i < measured.size(); ++i) t.frame.col(mean.cols() + long(i)) = measured[i];
  return t;
}

MarkerWeights fitWeights(const ScaleConfig& c) {
  MarkerWeights w;
  w.default_weight = c.marker_weight;
  w.groups = c.group_weights;
  w.groups[kJointCentreGroup] = c.joint_centre_weight;
  w.groups[kFootLandmarkGroup] = c.foot_landmark_weight;
  w.markers = c.marker_weights;
  return w;
}

// Offset in its link's frame of a marker measured at `world`, with the model at data's pose.
Vector3d linkOffset(const model::Model& model, const dynamics::Data<double>& data, const std::string& link,
                    const Vector3d& world) {
  const model::LinkFrame& lf = model.link(link);
  const Se3<double> pose = compose(data.oMi[lf.body], lf.pose_in_body);
  return pose.R.transpose() * (world - pose.p);
}

void moveOffsets(const model::Model& model, const VecX<double>& q, const io::MarkerTable& table,
                 const Eigen::Matrix3Xd& mean, ScaleResult& r) {
  dynamics::Data<double> data(model);
  dynamics::forwardKinematics(model, model.parameters, data, q);
  for (model::MarkerDef& m : r.markers.markers) {
    const int i = table.markerIndex(m.name);
    if (i < 0 || !mean.col(i).allFinite()) {
      r.kept.push_back(m.name);
      continue;
    }
    m.offset = linkOffset(model, data, m.body, mean.col(i));
    r.moved.push_back(m.name);
  }
}

// RMS per marker over the static frames of the calibrated model, each frame fitted with the
// calibrated offsets (dynamic markers only), warm-started from the static pose.
std::map<std::string, double> refitResiduals(const model::Model& model, const ScaleConfig& c,
                                             const io::MarkerTable& table, const std::vector<int>& frames,
                                             const VecX<double>& q0, ScaleResult& r) {
  const FrameIk ik(model, r.markers, table.names, fitWeights(c));
  std::vector<double> sum(ik.markers().size(), 0.0);
  std::vector<int> count(ik.markers().size(), 0);
  VecX<double> q = q0;
  for (int f : frames) {
    const IkFrameResult res = ik.solve(table.frames[f], q);
    for (size_t k = 0; k < res.errors.size(); ++k) {
      if (!std::isfinite(res.errors[k])) continue;
      sum[k] += res.errors[k] * res.errors[k];
      ++count[k];
    }
  }
  std::map<std::string, double> out;
  for (size_t k = 0; k < sum.size(); ++k)
    if (count[k] > 0) out[ik.markers()[k].name] = std::sqrt(sum[k] / count[k]);
  r.frames_refit = int(frames.size());
  return out;
}

void subjectMass(const ScaleConfig& c, const io::MarkerTable& table, const std::vector<int>& frames, ScaleResult& r) {
  if (c.mass_kg) {
    r.mass_kg = *c.mass_kg;
    r.mass_source = "config (" + c.source + ")";
    return;
  }
  r.mass_kg = forcePlateMass(*c.force_plates, table.times[frames.front()], table.times[frames.back()]);
  std::ostringstream s;
  s << "force plates: mean vertical force / " << c.force_plates->g << " m/s^2 over the static frames ("
    << c.force_plates->file << ")";
  r.mass_source = s.str();
}

std::string mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f mm", 1000.0 * metres);
  return buf;
}

// The heading rule (rea/trial/heading.hpp) on a static trial: a subject facing more than 45 deg
// away from the configured forward axis is turned about the vertical to face it. Nothing
// rea_scale computes depends on the heading, but the pose fit's pelvis_rotation is limited.
void faceForward(StaticTrial& s, const ScaleConfig& c, const std::string& path, std::vector<std::string>& warnings) {
  const LandmarkInput in{s.table, s.avg.mean, path};
  const ScaleLandmarks& lm = c.landmarks;
  const Vector3d sacrum =
      lm.sacrum.given() ? in.point(lm.sacrum) : Vector3d(0.5 * (in.point(lm.right_psis) + in.point(lm.left_psis)));
  const PelvisFrame pelvis = pelvisAnatomicalFrame(in.point(lm.right_asis), in.point(lm.left_asis), sacrum);
  const Eigen::Matrix3d lab = c.lab.worldFromLab();
  s.heading_deg = headingDeg(pelvis.R.col(0));
  const std::string up = upWarning("static trial " + path + ": the pelvis superior axis", pelvis.R.col(1), lab);
  if (!up.empty()) warnings.push_back(up);
  const std::string w = headingWarning("static trial " + path, pelvis.R.col(0), lab);
  if (w.empty()) return;
  warnings.push_back(w +
                     "; rea_scale turns this static trial about the vertical to face forward (the "
                     "calibration does not depend on the heading), rea_ik only warns");
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(-s.heading_deg * M_PI / 180.0, Vector3d::UnitY()).toRotationMatrix();
  rotateToWorld(s.table, turn);
  s.avg.mean = turn * s.avg.mean;
}

StaticTrial readStatic(const std::string& path, const ScaleConfig& c, double start, double end,
                       const std::string& where, std::vector<std::string>& warnings) {
  StaticTrial s;
  s.table = readMarkerFile(path, &warnings);
  rotateToWorld(s.table, c.lab.worldFromLab());
  s.avg = averageFrames(s.table, start, end, where, path);
  faceForward(s, c, path, warnings);
  return s;
}

// Markers that move over the averaged frames: a walking trial used as the static, or a
// subject who shifted; averaging them shortens segments.
void warnStaticMotion(const StaticTrial& s, const std::string& path, const std::string& where, double warn_mm,
                      ScaleResult& r) {
  const std::vector<double> motion = staticMotion(s.table, s.avg);
  std::vector<std::pair<double, std::string>> moving;
  for (int m = 0; m < s.table.numMarkers(); ++m) {
    if (!std::isfinite(motion[m])) continue;
    r.static_motion_mm[s.table.names[m]] = 1000.0 * motion[m];
    if (1000.0 * motion[m] > warn_mm) moving.emplace_back(motion[m], s.table.names[m]);
  }
  if (moving.empty()) return;
  std::sort(moving.rbegin(), moving.rend());
  std::ostringstream w;
  w << path << ": " << moving.size() << " of " << s.table.numMarkers() << " markers move more than " << warn_mm
    << " mm RMS over the " << s.avg.frames.size() << " averaged frames (";
  for (size_t k = 0; k < moving.size() && k < 5; ++k)
    w << (k ? ", " : "") << moving[k].second << " " << mm(moving[k].first);
  w << (moving.size() > 5 ? ", ..." : "") << "): this is not a still standing pose, and averaging a moving subject "
    << "shortens segments; choose a still stretch with " << where << " (frames: {start, end}, s)";
  r.warnings.push_back(w.str());
}

std::set<std::string> landmarkMarkers(const ScaleLandmarks& lm) {
  std::set<std::string> out;
  auto add = [&](const MarkerField& f) {
    if (f.given()) out.insert(f.marker);
  };
  for (const MarkerField* f : {&lm.right_asis, &lm.left_asis, &lm.sacrum, &lm.right_psis, &lm.left_psis, &lm.head_top})
    add(*f);
  for (const SideLandmarks* s : {&lm.right, &lm.left}) {
    for (const MarkerField* f : {&s->hip_centre, &s->shoulder_centre, &s->heel, &s->toe, &s->acromion}) add(*f);
    for (const JointMarkers* j : {&s->knee, &s->ankle, &s->elbow, &s->wrist})
      for (const MarkerField* f : {&j->centre, &j->lateral, &j->medial}) add(*f);
  }
  return out;
}

// Static markers that neither the landmarks nor the marker set use: ignored, so said.
void listUnusedMarkers(const io::MarkerTable& table, const model::MarkerSet& set, const ScaleConfig& c,
                       ScaleResult& r) {
  const std::set<std::string> used = landmarkMarkers(c.landmarks);
  for (const std::string& name : table.names)
    if (!used.count(name) && set.find(name) < 0) r.unused_markers.push_back(name);
  if (r.unused_markers.empty()) return;
  std::string w = calibrationTrial(c) + ": " + std::to_string(r.unused_markers.size()) +
                  " static markers are neither landmarks nor in the marker set " + c.marker_set + ", ignored:";
  for (const std::string& n : r.unused_markers) w += " " + n;
  r.warnings.push_back(w);
}

void checkPlausibility(const ScaleConfig& c, ScaleResult& r) {
  r.plausibility = plausibilityChecks(c.subject, r.lengths, c.plausible_fraction);
  for (const PlausibilityCheck& p : r.plausibility) {
    if (p.plausible) continue;
    char buf[320];
    if (p.width) {
      std::snprintf(buf, sizeof buf,
                    "%s = %.3f m puts the joint centre %.3f m from its lateral marker, more than %.0f %% of the "
                    "generic model's segment for a %.2f m subject (width bound %.3f m): check the landmark markers "
                    "(an elbow with only a lateral marker needs 'medial' or 'width_m')",
                    p.name.c_str(), p.measured, 0.5 * p.measured, 100.0 * c.plausible_fraction, c.subject.height_m,
                    p.generic);
      r.warnings.push_back(buf);
      continue;
    }
    std::snprintf(buf, sizeof buf,
                  "%s = %.3f m is %+.0f %% from %.3f m, the generic model's for a %.2f m subject (beyond +-%.0f %%): "
                  "check the landmark markers that define it",
                  p.name.c_str(), p.measured, 100.0 * (p.measured / p.generic - 1.0), p.generic, c.subject.height_m,
                  100.0 * c.plausible_fraction);
    r.warnings.push_back(buf);
  }
}

// Pose fit of the model to one averaged static frame: markers with their prior offsets plus
// the joint-centre targets measured in that frame.
VecX<double> fitStaticPose(const model::Model& model, const ScaleConfig& c, const model::MarkerSet& prior_set,
                           const model::FullBodyDescription& d, const StaticLandmarks& lm, const StaticTrial& s,
                           std::vector<double>* errors, std::vector<IkMarker>* fitted) {
  const FitTargets targets = fitTargets(prior_set, d, lm, s.table, s.avg.mean);
  const FrameIk ik(model, targets.set, targets.names, fitWeights(c));
  VecX<double> q = VecX<double>::Zero(model.nv());
  const IkFrameResult fit = ik.solveFromScratch(targets.frame, q);
  if (errors) *errors = fit.errors;
  if (fitted) *fitted = ik.markers();
  return q;
}

// Marker offsets from the placement static (the model from the dimensions static), and how
// far each moved on its segment from the dimensions static's offsets.
void placeMarkers(const model::Model& model, const ScaleConfig& c, const model::MarkerSet& prior_set,
                  const StaticTrial& p, VecX<double>& q, std::vector<double>& errors, std::vector<IkMarker>& fitted,
                  ScaleResult& r) {
  const model::MarkerSet from_dimensions = r.markers;
  const LandmarkInput in{p.table, p.avg.mean, c.placement_trial};
  const StaticLandmarks lm = computeLandmarks(in, c.landmarks);
  q = fitStaticPose(model, c, prior_set, r.description, lm, p, &errors, &fitted);
  const std::vector<std::string> measured_before = r.moved;
  r.markers = prior_set;
  r.markers.model = from_dimensions.model;
  r.moved.clear();
  r.kept.clear();
  moveOffsets(model, q, p.table, p.avg.mean, r);
  for (const std::string& name : r.moved) {
    if (std::find(measured_before.begin(), measured_before.end(), name) == measured_before.end()) continue;
    const model::MarkerDef& now = r.markers.markers[r.markers.find(name)];
    const model::MarkerDef& before = from_dimensions.markers[from_dimensions.find(name)];
    const double shift = (now.offset - before.offset).norm();
    r.placement_shifts.push_back({name, now.body, shift});
    if (1000.0 * shift > c.placement_warn_mm)
      r.warnings.push_back("marker " + name + " moved " + mm(shift) + " on " + now.body + " between the static " +
                           c.static_trial + " and the placement static " + c.placement_trial +
                           " (re-applied?); its offset is taken from the placement static");
  }
  r.placement_frames = int(p.avg.frames.size());
}

ScaleResult calibrateStatic(const ScaleConfig& c, const StaticTrial& dims, const std::string& path, ScaleResult r) {
  r.heading_deg = dims.heading_deg;
  const io::MarkerTable& table = dims.table;
  const AveragedFrame& avg = dims.avg;
  r.frames_averaged = int(avg.frames.size());
  warnStaticMotion(dims, path, c.frames_where, c.static_motion_warn_mm, r);
  const model::MarkerSet prior_set = model::loadMarkerSet(c.marker_set);
  listUnusedMarkers(table, prior_set, c, r);
  if (r.mass_kg <= 0.0) subjectMass(c, table, avg.frames, r);

  model::SubjectSpec spec = c.subject;
  spec.mass_kg = r.mass_kg;
  const LandmarkInput in{table, avg.mean, path};
  r.landmarks = computeLandmarks(in, c.landmarks);
  r.lengths = segmentLengths(r.landmarks);
  checkPlausibility(c, r);
  spec.measured = measuredDimensions(r, priorPelvisFrame(prior_set, c.landmarks));
  r.description = model::describeFullBody(spec);
  r.urdf = model::toUrdf(r.description);
  const model::Model model = model::loadUrdfString(r.urdf, spec.name.empty() ? "<scaled model>" : spec.name);
  prior_set.checkAgainst(model);

  std::vector<double> errors;
  std::vector<IkMarker> fitted;
  VecX<double> q = fitStaticPose(model, c, prior_set, r.description, r.landmarks, dims, &errors, &fitted);

  r.markers = prior_set;
  r.markers.model = std::filesystem::path(c.output_urdf).filename().string();
  moveOffsets(model, q, table, avg.mean, r);
  const StaticTrial* placement = &dims;
  StaticTrial second;
  if (!c.placement_trial.empty()) {
    second =
        readStatic(c.placement_trial, c, c.placement_start_s, c.placement_end_s, c.placement_frames_where, r.warnings);
    warnStaticMotion(second, c.placement_trial, c.placement_frames_where, c.static_motion_warn_mm, r);
    placeMarkers(model, c, prior_set, second, q, errors, fitted, r);
    placement = &second;
  }
  const std::map<std::string, double> after = refitResiduals(model, c, placement->table, placement->avg.frames, q, r);
  for (size_t k = 0; k < fitted.size(); ++k) {
    const IkMarker& m = fitted[k];
    const bool virt = m.group == kJointCentreGroup || m.group == kFootLandmarkGroup;
    const auto it = after.find(m.name);
    r.residuals.push_back({m.name, errors[k], it != after.end() ? it->second : std::nan(""), virt});
  }
  return r;
}

}  // namespace detail

std::string calibrationTrial(const ScaleConfig& c) { return c.motion ? c.motion->markers : c.static_trial; }

ScaleResult calibrate(const ScaleConfig& c) {
  if (c.motion) return detail::calibrateFromMotion(c);
  ScaleResult r;
  const detail::StaticTrial dims =
      detail::readStatic(c.static_trial, c, c.start_s, c.end_s, c.frames_where, r.warnings);
  return detail::calibrateStatic(c, dims, c.static_trial, std::move(r));
}

}  // namespace rea::prep
