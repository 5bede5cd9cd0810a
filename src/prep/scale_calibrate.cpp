// Static calibration: trial -> landmarks -> subject model -> pose fit -> marker offsets.
#include <cmath>
#include <filesystem>
#include <sstream>

#include "rea/dynamics/algorithms.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/prep/ik.hpp"
#include "rea/prep/markers.hpp"
#include "scale_detail.hpp"

namespace rea::prep {

namespace {

using Eigen::Vector3d;
constexpr const char* kJointCentreGroup = "joint_centre";
constexpr const char* kFootLandmarkGroup = "foot_landmark";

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
struct FitTargets {
  model::MarkerSet set;
  std::vector<std::string> names;
  Eigen::Matrix3Xd frame;
};

FitTargets fitTargets(const model::MarkerSet& prior_set, const model::FullBodyDescription& d,
                      const StaticLandmarks& lm, const io::MarkerTable& table, const Eigen::Matrix3Xd& mean) {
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
      {"hip_r", "hip_r"},       {"hip_l", "hip_l"},           {"knee_r", "knee_r"},     {"knee_l", "knee_l"},
      {"ankle_r", "ankle_r"},   {"ankle_l", "ankle_l"},       {"heel_r", "heel_r"},     {"heel_l", "heel_l"},
      {"toe_r", "toe_tip_r"},   {"toe_l", "toe_tip_l"},       {"shoulder_r", "shoulder_r"},
      {"shoulder_l", "shoulder_l"}, {"elbow_r", "elbow_r"}, {"elbow_l", "elbow_l"}, {"wrist_r", "wrist_r"},
      {"wrist_l", "wrist_l"}};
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

}  // namespace

ScaleResult calibrate(const ScaleConfig& c) {
  ScaleResult r;
  io::MarkerTable table = readMarkerFile(c.static_trial, &r.warnings);
  rotateToWorld(table, c.lab.worldFromLab());
  const detail::AveragedFrame avg = detail::averageFrames(table, c.start_s, c.end_s);
  r.frames_averaged = int(avg.frames.size());
  const model::MarkerSet prior_set = model::loadMarkerSet(c.marker_set);
  subjectMass(c, table, avg.frames, r);

  model::SubjectSpec spec = c.subject;
  spec.mass_kg = r.mass_kg;
  const detail::LandmarkInput in{table, avg.mean, c.static_trial};
  r.landmarks = detail::computeLandmarks(in, c.landmarks);
  r.lengths = detail::segmentLengths(r.landmarks);
  spec.measured = measuredDimensions(r, priorPelvisFrame(prior_set, c.landmarks));
  r.description = model::describeFullBody(spec);
  r.urdf = model::toUrdf(r.description);
  const model::Model model = model::loadUrdfString(r.urdf, spec.name.empty() ? "<scaled model>" : spec.name);
  prior_set.checkAgainst(model);

  const FitTargets targets = fitTargets(prior_set, r.description, r.landmarks, table, avg.mean);
  const FrameIk ik(model, targets.set, targets.names, fitWeights(c));
  VecX<double> q = VecX<double>::Zero(model.nv());
  const IkFrameResult fit = ik.solveFromScratch(targets.frame, q);

  r.markers = prior_set;
  r.markers.model = std::filesystem::path(c.output_urdf).filename().string();
  moveOffsets(model, q, table, avg.mean, r);
  const std::map<std::string, double> after = refitResiduals(model, c, table, avg.frames, q, r);
  for (size_t k = 0; k < ik.markers().size(); ++k) {
    const IkMarker& m = ik.markers()[k];
    const bool virt = m.group == kJointCentreGroup || m.group == kFootLandmarkGroup;
    const auto it = after.find(m.name);
    r.residuals.push_back({m.name, fit.errors[k], it != after.end() ? it->second : std::nan(""), virt});
  }
  return r;
}

}  // namespace rea::prep
