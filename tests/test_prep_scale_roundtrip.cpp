// Static calibration on synthetic data (a model of known dimensions in a known pose, its
// markers written as a TRC in another lab frame) and the hip regressions on hand-computed
// values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "rea/dynamics/algorithms.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/prep/scale.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;
using Eigen::Vector3d;

// ------------------------------------------------------------------------- hip regressions

// Textbook pelvis: width (inter-ASIS) 250 mm, depth (mid-ASIS to sacrum) 160 mm.
TEST(ScaleHipRegression, Harrington2007HandComputed) {
  // x = -0.24*160 - 9.9 = -48.3; y = -0.30*250 - 10.9 = -85.9; z = 0.33*250 + 7.3 = 89.8 (mm)
  const Vector3d r = prep::hipCentreHarrington2007(0.250, 0.160, true);
  const Vector3d l = prep::hipCentreHarrington2007(0.250, 0.160, false);
  EXPECT_LT((r - Vector3d(-0.0483, -0.0859, 0.0898)).norm(), 1e-12);
  EXPECT_LT((l - Vector3d(-0.0483, -0.0859, -0.0898)).norm(), 1e-12);
}

TEST(ScaleHipRegression, Bell1990HandComputed) {
  // -19 %, -30 %, +-36 % of 250 mm
  EXPECT_LT((prep::hipCentreBell1990(0.250, true) - Vector3d(-0.0475, -0.075, 0.09)).norm(), 1e-12);
  EXPECT_LT((prep::hipCentreBell1990(0.250, false) - Vector3d(-0.0475, -0.075, -0.09)).norm(), 1e-12);
}

TEST(ScaleHipRegression, PelvisFrameAxesAndRotatedPelvis) {
  // Pelvis with markers in the ISB layout: the frame is the identity at the ASIS midpoint.
  const Vector3d ra(0.0, 0.0, 0.125), la(0.0, 0.0, -0.125), sacrum(-0.16, 0.0, 0.0);
  const prep::PelvisFrame p = prep::pelvisAnatomicalFrame(ra, la, sacrum);
  EXPECT_LT((p.R - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_NEAR(p.width, 0.25, 1e-15);
  EXPECT_NEAR(p.depth, 0.16, 1e-15);
  // The same pelvis turned 90 deg about the vertical and moved: the hip centre moves with it.
  Eigen::Matrix3d R;
  R << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  const Vector3d t(1.0, 0.9, -0.3);
  const prep::PelvisFrame q = prep::pelvisAnatomicalFrame(R * ra + t, R * la + t, R * sacrum + t);
  const Vector3d hip = q.toParent(prep::hipCentreHarrington2007(q.width, q.depth, true));
  EXPECT_LT((hip - (R * Vector3d(-0.0483, -0.0859, 0.0898) + t)).norm(), 1e-12);
}

// ---------------------------------------------------------------------- synthetic round trip

model::MarkerSet toMarkerSet(const model::FullBodyDescription& d) {
  model::MarkerSet set;
  set.source = "<generated>";
  for (const auto& m : d.markers) set.markers.push_back({m.name, m.body, m.offset, m.group, m.static_only});
  return set;
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / "rea_scale_roundtrip") {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

struct Synthetic {
  model::FullBodyDescription truth;
  std::map<std::string, Vector3d> offsets;  // true marker offsets (link frames)
  std::map<std::string, double> lengths;
};

const Vector3d kShoulderOffset(0.03, -0.05, 0.02);

// A subject whose hip centres are where Harrington 2007 puts them from the prior pelvis markers.
model::SubjectSpec truthSpec(const model::MarkerSet& prior, Synthetic& s) {
  auto off = [&](const char* n) { return prior.markers[prior.find(n)].offset; };
  const prep::PelvisFrame pf = prep::pelvisAnatomicalFrame(off("R.ASIS"), off("L.ASIS"), off("V.Sacral"));
  model::SubjectSpec spec;
  spec.height_m = 1.80;
  spec.mass_kg = 70.0;
  s.lengths = {{"thigh_r", 0.440}, {"thigh_l", 0.446}, {"shank_r", 0.418}, {"shank_l", 0.425},
               {"foot_r", 0.262}, {"foot_l", 0.268}, {"upper_arm_r", 0.292}, {"upper_arm_l", 0.286},
               {"forearm_r", 0.271}, {"forearm_l", 0.276}};
  for (const bool right : {true, false}) {
    const std::string sx = right ? "_r" : "_l";
    model::SideMeasurements& m = right ? spec.measured.right : spec.measured.left;
    m.thigh_m = s.lengths["thigh" + sx];
    m.shank_m = s.lengths["shank" + sx];
    m.foot_m = s.lengths["foot" + sx];
    m.upper_arm_m = s.lengths["upper_arm" + sx];
    m.forearm_m = s.lengths["forearm" + sx];
    m.hip = pf.toParent(prep::hipCentreHarrington2007(pf.width, pf.depth, right));
  }
  return spec;
}

// True offsets: joint-centre markers on their joint axes (body Z), heel and toe on the foot
// landmarks, pelvis markers at their priors, every other marker moved from its prior.
Vector3d trueOffset(const model::FullBodyDescription& d, const model::MarkerDef& m, int k) {
  const bool right = m.name.rfind("R.", 0) == 0;
  const std::string sx = right ? "_r" : "_l";
  const double side = right ? 1.0 : -1.0;
  auto onAxis = [&](const char* landmark, double width, bool lateral) {
    const Vector3d c = d.landmarks.at(landmark + sx).position;
    return Vector3d(c + Vector3d(0, 0, (lateral ? 0.5 : -0.5) * side * width));
  };
  const std::string base = m.name.size() > 2 ? m.name.substr(2) : m.name;
  if (m.body == "pelvis") return m.offset;
  if (base == "Knee.Lat" || base == "Knee.Med") return onAxis("knee", 0.11, base == "Knee.Lat");
  if (base == "Ankle.Lat" || base == "Ankle.Med") return onAxis("ankle", 0.075, base == "Ankle.Lat");
  if (base == "Wrist.Lat" || base == "Wrist.Med") return onAxis("wrist", 0.06, base == "Wrist.Lat");
  if (base == "Elbow" || base == "Elbow.Med") return onAxis("elbow", 0.08, base == "Elbow");
  if (base == "Heel") return d.landmarks.at("heel" + sx).position;
  if (base == "Toe.Tip") return d.landmarks.at("toe_tip" + sx).position;
  return m.offset + 0.012 * Vector3d(std::sin(1.3 * k), std::cos(0.7 * k), std::sin(2.1 * k + 0.5));
}

Vector3d worldOf(const model::Model& model, const dynamics::Data<double>& data, const std::string& link,
                 const Vector3d& local) {
  const model::LinkFrame& lf = model.link(link);
  const Se3<double> pose = compose(data.oMi[lf.body], lf.pose_in_body);
  return pose.R * local + pose.p;
}

VecX<double> staticPose(const model::Model& model) {
  VecX<double> q = VecX<double>::Zero(model.nv());
  const std::map<std::string, double> angles = {
      {"pelvis_tx", 0.4},        {"pelvis_ty", 0.93},       {"pelvis_tz", -0.2},      {"pelvis_rotation", 0.35},
      {"pelvis_tilt", 0.05},     {"pelvis_list", -0.02},    {"hip_flexion_r", 0.15},  {"hip_flexion_l", -0.1},
      {"hip_adduction_r", 0.03}, {"hip_rotation_l", 0.05},  {"knee_angle_r", -0.2},   {"knee_angle_l", -0.1},
      {"ankle_angle_r", 0.1},    {"ankle_angle_l", -0.05},  {"subtalar_angle_r", 0.05}, {"lumbar_extension", -0.05},
      {"lumbar_rotation", 0.04}, {"arm_flex_r", 0.2},       {"arm_add_r", -0.3},      {"arm_add_l", -0.25},
      {"arm_rot_r", 0.1},        {"elbow_flex_r", 0.4},     {"elbow_flex_l", 0.3}};
  for (const auto& [name, v] : angles) q[model.jointIndex(name)] = v;
  return q;
}

// The static trial: every marker's world position, in a lab with Z up and -Y forward.
io::MarkerTable staticTrial(const model::Model& model, const model::MarkerSet& truth_set, const Eigen::Matrix3d& world_from_lab) {
  dynamics::Data<double> data(model);
  dynamics::forwardKinematics(model, model.parameters, data, staticPose(model));
  io::MarkerTable t;
  t.rate = 100.0;
  t.sourceUnits = "mm";
  Eigen::Matrix3Xd frame(3, long(truth_set.markers.size()));
  for (size_t i = 0; i < truth_set.markers.size(); ++i) {
    const model::MarkerDef& m = truth_set.markers[i];
    t.names.push_back(m.name);
    frame.col(long(i)) = world_from_lab.transpose() * worldOf(model, data, m.body, m.offset);
  }
  t.times = Eigen::VectorXd::LinSpaced(5, 0.0, 0.04);
  t.frames.assign(5, frame);
  return t;
}

// Acromion markers where the configured shoulder offset (pelvis anatomical axes) puts the
// shoulder centres on the model's shoulder joints.
void placeAcromia(const model::Model& model, const model::FullBodyDescription& d, const model::MarkerSet& prior,
                  model::MarkerSet& truth_set) {
  dynamics::Data<double> data(model);
  dynamics::forwardKinematics(model, model.parameters, data, staticPose(model));
  auto world = [&](const char* n) {
    const model::MarkerDef& m = truth_set.markers[truth_set.find(n)];
    return worldOf(model, data, m.body, m.offset);
  };
  const prep::PelvisFrame pf = prep::pelvisAnatomicalFrame(world("R.ASIS"), world("L.ASIS"), world("V.Sacral"));
  (void)prior;
  const model::LinkFrame& torso = model.link("torso");
  const Se3<double> pose = compose(data.oMi[torso.body], torso.pose_in_body);
  for (const bool right : {true, false}) {
    const std::string sx = right ? "_r" : "_l";
    const Vector3d sjc = worldOf(model, data, "torso", d.landmarks.at("shoulder" + sx).position);
    const Vector3d off(kShoulderOffset.x(), kShoulderOffset.y(), (right ? 1 : -1) * kShoulderOffset.z());
    const Vector3d acromion = sjc - pf.R * off;
    truth_set.markers[truth_set.find(right ? "R.Acromium" : "L.Acromium")].offset =
        pose.R.transpose() * (acromion - pose.p);
  }
}

std::string configText(const TempDir& dir) {
  std::ostringstream c;
  const std::string off = "[" + std::to_string(kShoulderOffset.x()) + ", " + std::to_string(kShoulderOffset.y()) +
                          ", " + std::to_string(kShoulderOffset.z()) + "]";
  c << "scale:\n"
    << "  static_trial: " << dir.file("static.trc") << "\n"
    << "  marker_set: " << dir.file("prior.yaml") << "\n"
    << "  subject: {mass_kg: 70.0, height_m: 1.80, sex: male}\n"
    << "  back_model: 1bjm\n"
    << "  lab_frame: {up: Z, forward: -Y}\n"
    << "  landmarks:\n"
    << "    pelvis: {right_asis: R.ASIS, left_asis: L.ASIS, sacrum: V.Sacral}\n"
    << "    hip_regression: harrington2007\n";
  for (const std::string s : {"R", "L"}) {
    const std::string sx = s == "R" ? "_r" : "_l";
    c << "    knee" << sx << ": {lateral: " << s << ".Knee.Lat, medial: " << s << ".Knee.Med}\n"
      << "    ankle" << sx << ": {lateral: " << s << ".Ankle.Lat, medial: " << s << ".Ankle.Med}\n"
      << "    foot" << sx << ": {heel: " << s << ".Heel, toe: " << s << ".Toe.Tip}\n"
      << "    shoulder" << sx << ": {acromion: " << s << ".Acromium, offset_m: " << off << "}\n"
      << "    elbow" << sx << ": {lateral: " << s << ".Elbow, medial: " << s << ".Elbow.Med}\n"
      << "    wrist" << sx << ": {lateral: " << s << ".Wrist.Lat, medial: " << s << ".Wrist.Med}\n";
  }
  c << "    head: {top: Top.Head}\n"
    << "  fit: {joint_centre_weight: 10000, foot_landmark_weight: 10000}\n"
    << "  output: {urdf: " << dir.file("out.urdf") << ", markers: " << dir.file("out.yaml")
    << ", report: " << dir.file("out.txt") << "}\n";
  return c.str();
}

TEST(ScaleRoundTrip, RecoversLengthsOffsetsAndMass) {
  TempDir dir;
  model::SubjectSpec plain_spec;
  plain_spec.height_m = 1.80;
  plain_spec.mass_kg = 70.0;
  model::MarkerSet prior = toMarkerSet(model::describeFullBody(plain_spec));
  for (const std::string s : {"R", "L"}) {  // medial elbow markers for the static trial
    model::MarkerDef m = prior.markers[prior.find(s + ".Elbow")];
    m.name = s + ".Elbow.Med";
    m.offset.z() = -m.offset.z();
    m.static_only = true;
    prior.markers.push_back(m);
  }
  Synthetic syn;
  syn.truth = model::describeFullBody(truthSpec(prior, syn));
  const model::Model model = model::loadUrdfString(model::toUrdf(syn.truth), "truth");
  model::MarkerSet truth_set = prior;
  for (size_t k = 0; k < truth_set.markers.size(); ++k)
    truth_set.markers[k].offset = trueOffset(syn.truth, truth_set.markers[k], int(k));
  placeAcromia(model, syn.truth, prior, truth_set);

  prep::LabFrame lab;
  lab.up = "Z";
  lab.forward = "-Y";
  io::writeTrc(dir.file("static.trc"), staticTrial(model, truth_set, lab.worldFromLab()), 6);
  model::saveMarkerSet(prior, dir.file("prior.yaml"));
  {
    std::ofstream(dir.file("scale.yaml")) << configText(dir);
  }

  const prep::ScaleConfig config = prep::loadScaleConfig(dir.file("scale.yaml"));
  const prep::ScaleResult r = prep::calibrate(config);

  for (const auto& [name, value] : syn.lengths) EXPECT_NEAR(r.lengths.at(name), value, 1e-3) << name;
  for (const auto& [name, value] : syn.lengths) EXPECT_NEAR(r.description.segment_lengths.at(name), value, 1e-3) << name;
  double mass = 0.0;
  for (const auto& l : r.description.links) mass += l.mass;
  EXPECT_NEAR(mass, 70.0, 1e-12);
  EXPECT_EQ(r.mass_kg, 70.0);
  for (const bool right : {true, false}) {
    const std::string sx = right ? "_r" : "_l";
    EXPECT_LT((r.description.landmarks.at("hip" + sx).position - syn.truth.landmarks.at("hip" + sx).position).norm(), 1e-3);
  }
  ASSERT_EQ(r.markers.markers.size(), truth_set.markers.size());
  for (const model::MarkerDef& m : r.markers.markers) {
    const model::MarkerDef& t = truth_set.markers[truth_set.find(m.name)];
    EXPECT_LT((m.offset - t.offset).norm(), 1e-3) << m.name << ": " << m.offset.transpose() << " vs " << t.offset.transpose();
  }
  EXPECT_EQ(r.moved.size(), truth_set.markers.size());
  EXPECT_TRUE(r.kept.empty());
  for (const prep::MarkerResidual& res : r.residuals) {
    if (res.virtual_marker) continue;
    EXPECT_LT(res.after, 1e-4) << res.name;
  }
}

}  // namespace
