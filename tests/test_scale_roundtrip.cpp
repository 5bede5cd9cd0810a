// Static calibration on synthetic data (a model of known dimensions in a known pose, its
// markers written as a TRC in another lab frame) and the hip regressions on hand-computed
// values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "rea/dynamics/algorithms.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/scale/scale.hpp"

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
  // One directory per test: ctest runs the tests of this file in parallel processes.
  TempDir()
      : path_(fs::temp_directory_path() /
              ("rea_scale_roundtrip_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()))) {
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
  s.lengths = {{"thigh_r", 0.440},   {"thigh_l", 0.446},  {"shank_r", 0.418},     {"shank_l", 0.425},
               {"foot_r", 0.262},    {"foot_l", 0.268},   {"upper_arm_r", 0.292}, {"upper_arm_l", 0.286},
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
      {"pelvis_tx", 0.4},        {"pelvis_ty", 0.93},      {"pelvis_tz", -0.2},        {"pelvis_rotation", 0.35},
      {"pelvis_tilt", 0.05},     {"pelvis_list", -0.02},   {"hip_flexion_r", 0.15},    {"hip_flexion_l", -0.1},
      {"hip_adduction_r", 0.03}, {"hip_rotation_l", 0.05}, {"knee_angle_r", -0.2},     {"knee_angle_l", -0.1},
      {"ankle_angle_r", 0.1},    {"ankle_angle_l", -0.05}, {"subtalar_angle_r", 0.05}, {"lumbar_extension", -0.05},
      {"lumbar_rotation", 0.04}, {"arm_flex_r", 0.2},      {"arm_add_r", -0.3},        {"arm_add_l", -0.25},
      {"arm_rot_r", 0.1},        {"elbow_flex_r", 0.4},    {"elbow_flex_l", 0.3}};
  for (const auto& [name, v] : angles) q[model.jointIndex(name)] = v;
  return q;
}

// A named point fixed in a body (a lab's joint-centre "marker"), added to a static trial.
struct ExtraPoint {
  std::string name, body;
  Vector3d local;
};

// The static trial: every marker's world position at pose q (and the extra points), in a lab
// whose frame is world_from_lab.
io::MarkerTable staticTrial(const model::Model& model, const model::MarkerSet& truth_set,
                            const Eigen::Matrix3d& world_from_lab, const VecX<double>& q,
                            const std::vector<ExtraPoint>& extra = {}) {
  dynamics::Data<double> data(model);
  dynamics::forwardKinematics(model, model.parameters, data, q);
  io::MarkerTable t;
  t.rate = 100.0;
  t.sourceUnits = "mm";
  Eigen::Matrix3Xd frame(3, long(truth_set.markers.size() + extra.size()));
  for (size_t i = 0; i < truth_set.markers.size(); ++i) {
    const model::MarkerDef& m = truth_set.markers[i];
    t.names.push_back(m.name);
    frame.col(long(i)) = world_from_lab.transpose() * worldOf(model, data, m.body, m.offset);
  }
  for (size_t i = 0; i < extra.size(); ++i) {
    t.names.push_back(extra[i].name);
    frame.col(long(truth_set.markers.size() + i)) =
        world_from_lab.transpose() * worldOf(model, data, extra[i].body, extra[i].local);
  }
  t.times = Eigen::VectorXd::LinSpaced(5, 0.0, 0.04);
  t.frames.assign(5, frame);
  return t;
}

io::MarkerTable staticTrial(const model::Model& model, const model::MarkerSet& truth_set,
                            const Eigen::Matrix3d& world_from_lab) {
  return staticTrial(model, truth_set, world_from_lab, staticPose(model));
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

// The known subject of the round trip: prior marker set (with medial elbow markers), truth
// model, true marker set and the lab (Z up, -Y forward).
struct RoundTrip {
  TempDir dir;
  model::MarkerSet prior, truth_set;
  Synthetic syn;
  std::unique_ptr<model::Model> model;
  prep::LabFrame lab;
};

std::unique_ptr<RoundTrip> makeRoundTrip() {
  auto rt = std::make_unique<RoundTrip>();
  model::SubjectSpec plain_spec;
  plain_spec.height_m = 1.80;
  plain_spec.mass_kg = 70.0;
  rt->prior = toMarkerSet(model::describeFullBody(plain_spec));
  for (const std::string s : {"R", "L"}) {
    model::MarkerDef m = rt->prior.markers[rt->prior.find(s + ".Elbow")];
    m.name = s + ".Elbow.Med";
    m.offset.z() = -m.offset.z();
    m.static_only = true;
    rt->prior.markers.push_back(m);
  }
  rt->syn.truth = model::describeFullBody(truthSpec(rt->prior, rt->syn));
  rt->model = std::make_unique<model::Model>(model::loadUrdfString(model::toUrdf(rt->syn.truth), "truth"));
  rt->truth_set = rt->prior;
  for (size_t k = 0; k < rt->truth_set.markers.size(); ++k)
    rt->truth_set.markers[k].offset = trueOffset(rt->syn.truth, rt->truth_set.markers[k], int(k));
  placeAcromia(*rt->model, rt->syn.truth, rt->prior, rt->truth_set);
  rt->lab.up = "Z";
  rt->lab.forward = "-Y";
  model::saveMarkerSet(rt->prior, rt->dir.file("prior.yaml"));
  return rt;
}

// The round trip's config with `replace` applied (each first occurrence of .first -> .second)
// and `extra` lines appended to the scale section.
prep::ScaleConfig configWith(const RoundTrip& rt, const std::vector<std::pair<std::string, std::string>>& replace,
                             const std::string& extra = "") {
  std::string text = configText(rt.dir);
  for (const auto& [from, to] : replace) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  std::ofstream(rt.dir.file("scale.yaml")) << text << extra;
  return prep::loadScaleConfig(rt.dir.file("scale.yaml"));
}

bool anyWarning(const prep::ScaleResult& r, const std::vector<std::string>& fragments) {
  for (const std::string& w : r.warnings) {
    bool all = true;
    for (const std::string& f : fragments) all = all && w.find(f) != std::string::npos;
    if (all) return true;
  }
  return false;
}

const prep::PlausibilityCheck* plausibility(const prep::ScaleResult& r, const std::string& name) {
  for (const prep::PlausibilityCheck& p : r.plausibility)
    if (p.name == name) return &p;
  return nullptr;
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
  { std::ofstream(dir.file("scale.yaml")) << configText(dir); }

  const prep::ScaleConfig config = prep::loadScaleConfig(dir.file("scale.yaml"));
  const prep::ScaleResult r = prep::calibrate(config);

  for (const auto& [name, value] : syn.lengths) EXPECT_NEAR(r.lengths.at(name), value, 1e-3) << name;
  for (const auto& [name, value] : syn.lengths)
    EXPECT_NEAR(r.description.segment_lengths.at(name), value, 1e-3) << name;
  double mass = 0.0;
  for (const auto& l : r.description.links) mass += l.mass;
  EXPECT_NEAR(mass, 70.0, 1e-12);
  EXPECT_EQ(r.mass_kg, 70.0);
  for (const bool right : {true, false}) {
    const std::string sx = right ? "_r" : "_l";
    EXPECT_LT((r.description.landmarks.at("hip" + sx).position - syn.truth.landmarks.at("hip" + sx).position).norm(),
              1e-3);
  }
  ASSERT_EQ(r.markers.markers.size(), truth_set.markers.size());
  for (const model::MarkerDef& m : r.markers.markers) {
    const model::MarkerDef& t = truth_set.markers[truth_set.find(m.name)];
    EXPECT_LT((m.offset - t.offset).norm(), 1e-3)
        << m.name << ": " << m.offset.transpose() << " vs " << t.offset.transpose();
  }
  EXPECT_EQ(r.moved.size(), truth_set.markers.size());
  EXPECT_TRUE(r.kept.empty());
  for (const prep::MarkerResidual& res : r.residuals) {
    if (res.virtual_marker) continue;
    EXPECT_LT(res.after, 1e-4) << res.name;
  }
}

// Point 2: joint centres exported as markers replace the regressions and midpoints; static
// markers nobody uses are listed.
TEST(ScaleRoundTrip, JointCentreMarkersReplaceRegressionsAndUnusedMarkersAreListed) {
  const auto rt = makeRoundTrip();
  const model::FullBodyDescription& d = rt->syn.truth;
  std::vector<ExtraPoint> centres;
  std::vector<std::pair<std::string, std::string>> replace = {
      {"hip_regression: harrington2007", "hip_regression: bell1990"}};  // must not be used
  for (const std::string s : {"R", "L"}) {
    const std::string sx = s == "R" ? "_r" : "_l";
    for (const std::string joint : {"hip", "knee", "ankle", "shoulder", "elbow", "wrist"}) {
      const model::Landmark& l = d.landmarks.at(joint + sx);
      centres.push_back({s + "_" + joint + "JC", l.body, l.position});
    }
    const std::string jc = s + "_";
    replace.push_back({"knee" + sx + ": {lateral: " + s + ".Knee.Lat,",
                       "knee" + sx + ": {marker: " + jc + "kneeJC, lateral: " + s + ".Knee.Lat,"});
    replace.push_back({"ankle" + sx + ": {lateral: " + s + ".Ankle.Lat, medial: " + s + ".Ankle.Med}",
                       "ankle" + sx + ": {marker: " + jc + "ankleJC}"});
    replace.push_back({"shoulder" + sx + ": {acromion: " + s + ".Acromium, offset_m: ",
                       "shoulder" + sx + ": {marker: " + jc + "shoulderJC}\n    #"});
    replace.push_back({"elbow" + sx + ": {lateral: " + s + ".Elbow, medial: " + s + ".Elbow.Med}",
                       "elbow" + sx + ": {marker: " + jc + "elbowJC}"});
    replace.push_back({"wrist" + sx + ": {lateral: " + s + ".Wrist.Lat, medial: " + s + ".Wrist.Med}",
                       "wrist" + sx + ": {marker: " + jc + "wristJC}"});
    replace.push_back({"    foot" + sx, "    hip" + sx + ": {marker: " + jc + "hipJC}\n    foot" + sx});
  }
  centres.push_back({"LAB.REF", "pelvis", Vector3d(0.1, 0.5, 0.0)});  // in neither set nor landmarks
  const VecX<double> q = staticPose(*rt->model);
  io::writeTrc(rt->dir.file("static.trc"), staticTrial(*rt->model, rt->truth_set, rt->lab.worldFromLab(), q, centres),
               6);
  const prep::ScaleConfig c = configWith(*rt, replace);
  const prep::ScaleResult r = prep::calibrate(c);
  for (const auto& [name, value] : rt->syn.lengths) EXPECT_NEAR(r.lengths.at(name), value, 1e-5) << name;
  for (const std::string sx : {"_r", "_l"})
    EXPECT_LT((r.description.landmarks.at("hip" + sx).position - d.landmarks.at("hip" + sx).position).norm(), 1e-5);
  EXPECT_NEAR(r.lengths.at("knee_width_r"), 0.11, 1e-6);  // the lateral/medial pair still gives the width
  ASSERT_EQ(r.unused_markers.size(), 1u);
  EXPECT_EQ(r.unused_markers[0], "LAB.REF");
  EXPECT_TRUE(anyWarning(r, {"neither landmarks nor in the marker set", "LAB.REF"}));
  EXPECT_NE(
      prep::formatReport(c, r).find("static markers not used (neither landmarks nor in the marker set) (1): LAB.REF"),
      std::string::npos);
}

// Point 3: a second static for marker placement; a marker re-applied 15 mm away on its segment
// is found, reported and warned about, and its offset comes from the placement static.
TEST(ScaleRoundTrip, PlacementTrialReportsMarkersMovedOnTheirSegment) {
  const auto rt = makeRoundTrip();
  io::writeTrc(rt->dir.file("static.trc"), staticTrial(*rt->model, rt->truth_set, rt->lab.worldFromLab()), 6);
  model::MarkerSet reapplied = rt->truth_set;
  const Vector3d shift(0.009, 0.012, 0.0);  // 15 mm on the thigh
  reapplied.markers[reapplied.find("R.Thigh.Upper")].offset += shift;
  VecX<double> q2 = staticPose(*rt->model);
  q2[rt->model->jointIndex("pelvis_tx")] += 0.3;
  q2[rt->model->jointIndex("pelvis_rotation")] -= 0.25;
  q2[rt->model->jointIndex("hip_flexion_r")] = -0.05;
  io::writeTrc(rt->dir.file("placement.trc"), staticTrial(*rt->model, reapplied, rt->lab.worldFromLab(), q2), 6);
  const prep::ScaleConfig c =
      configWith(*rt, {}, "  placement_trial: placement.trc\n  placement_frames: {start: 0.0, end: 0.04}\n");
  const prep::ScaleResult r = prep::calibrate(c);
  for (const auto& [name, value] : rt->syn.lengths) EXPECT_NEAR(r.lengths.at(name), value, 1e-3) << name;
  ASSERT_FALSE(r.placement_shifts.empty());
  for (const prep::PlacementShift& p : r.placement_shifts) {
    if (p.name == "R.Thigh.Upper") {
      EXPECT_NEAR(p.shift_m, 0.015, 1e-3);
    } else {
      EXPECT_LT(p.shift_m, 1e-3) << p.name;
    }
  }
  const model::MarkerDef& placed = r.markers.markers[r.markers.find("R.Thigh.Upper")];
  EXPECT_LT((placed.offset - reapplied.markers[reapplied.find("R.Thigh.Upper")].offset).norm(), 1e-3);
  EXPECT_TRUE(anyWarning(r, {"R.Thigh.Upper moved 15.0 mm on femur_r", "placement static"}));
  int warned = 0;
  for (const std::string& w : r.warnings) warned += w.find(" moved ") != std::string::npos;
  EXPECT_EQ(warned, 1);
  EXPECT_EQ(r.placement_frames, 5);
}

// Point 4: an elbow with only a lateral marker on a static with the elbows at 90 deg lands far
// from the marker; the elbow width (and the arm lengths) then disagree with the generic model.
TEST(ScaleRoundTrip, ImplausibleWidthsAndLengthsAreWarned) {
  const auto rt = makeRoundTrip();
  VecX<double> q = staticPose(*rt->model);
  q[rt->model->jointIndex("elbow_flex_r")] = M_PI / 2;
  io::writeTrc(rt->dir.file("static.trc"), staticTrial(*rt->model, rt->truth_set, rt->lab.worldFromLab(), q), 6);
  const prep::ScaleResult good = prep::calibrate(configWith(*rt, {}));
  for (const prep::PlausibilityCheck& p : good.plausibility)
    EXPECT_TRUE(p.plausible) << p.name << " " << p.measured << " vs " << p.generic;
  EXPECT_FALSE(anyWarning(good, {"generic model"}));

  const prep::ScaleResult r = prep::calibrate(
      configWith(*rt, {{"elbow_r: {lateral: R.Elbow, medial: R.Elbow.Med}", "elbow_r: {lateral: R.Elbow}"}}));
  const prep::PlausibilityCheck* width = plausibility(r, "elbow_width_r");
  ASSERT_NE(width, nullptr);
  EXPECT_FALSE(width->plausible);
  EXPECT_GT(width->measured, 0.3);  // the marker's distance to the shoulder-wrist line, doubled
  EXPECT_TRUE(
      anyWarning(r, {"elbow_width_r", "generic model's segment for a 1.80 m subject", "'medial' or 'width_m'"}));
  EXPECT_TRUE(plausibility(r, "elbow_width_l")->plausible);
  // The centre on the shoulder-wrist line of a 90 deg elbow shortens both arm segments.
  const prep::PlausibilityCheck* upper = plausibility(r, "upper_arm_r");
  ASSERT_NE(upper, nullptr);
  EXPECT_LT(upper->measured, 0.8 * rt->syn.lengths.at("upper_arm_r"));
  for (const prep::PlausibilityCheck& p : r.plausibility)
    if (!p.plausible) {
      EXPECT_TRUE(anyWarning(r, {p.name + " = "})) << p.name;
    }
}

// Point 9: a moving "static" is warned about; a frames range outside the data names the config
// line and the data's range.
TEST(ScaleRoundTrip, MovingStaticWarnsAndFramesOutsideTheDataNameLineAndRange) {
  const auto rt = makeRoundTrip();
  io::MarkerTable moving = staticTrial(*rt->model, rt->truth_set, rt->lab.worldFromLab());
  for (size_t f = 0; f < moving.frames.size(); ++f)  // walking 1.3 m/s along the lab's -Y
    moving.frames[f].row(1).array() -= 1.3 * moving.times[long(f)];
  io::writeTrc(rt->dir.file("static.trc"), moving, 6);
  const prep::ScaleResult r = prep::calibrate(configWith(*rt, {}));
  EXPECT_TRUE(anyWarning(r, {"markers move more than 5 mm RMS", "not a still standing pose", "frames: {start, end}"}));
  EXPECT_NEAR(r.static_motion_mm.at("R.ASIS"), 1000 * 1.3 * 0.01 * std::sqrt(2.0),
              1e-3);  // RMS of 5 frames 10 ms apart

  io::writeTrc(rt->dir.file("static.trc"), staticTrial(*rt->model, rt->truth_set, rt->lab.worldFromLab()), 6);
  const prep::ScaleResult still = prep::calibrate(configWith(*rt, {}));
  EXPECT_FALSE(anyWarning(still, {"not a still standing pose"}));
  try {
    prep::calibrate(configWith(*rt, {}, "  frames: {start: 2.0, end: 3.0}\n"));
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scale.yaml:"), std::string::npos) << m;
    EXPECT_NE(m.find("scale.frames"), std::string::npos) << m;
    EXPECT_NE(m.find("5 frames at 0 - 0.04 s"), std::string::npos) << m;
  }
}

// Point 10: a static facing another way than the configured forward axis is turned to face
// it (by the heading rule) and warned about; the calibration is the same.
TEST(ScaleRoundTrip, StaticFacingAnotherWayIsTurnedAndWarned) {
  const auto rt = makeRoundTrip();
  VecX<double> q = staticPose(*rt->model);
  q[rt->model->jointIndex("pelvis_rotation")] += M_PI;  // facing the lab's +Y, forward is -Y
  io::writeTrc(rt->dir.file("static.trc"), staticTrial(*rt->model, rt->truth_set, rt->lab.worldFromLab(), q), 6);
  const prep::ScaleResult r = prep::calibrate(configWith(*rt, {}));
  EXPECT_TRUE(anyWarning(r, {"the subject faces lab Y", "turns this static trial"}));
  EXPECT_NEAR(std::abs(r.heading_deg), 180.0 - 0.35 * 180.0 / M_PI, 0.5);
  for (const auto& [name, value] : rt->syn.lengths) EXPECT_NEAR(r.lengths.at(name), value, 1e-3) << name;
  for (const model::MarkerDef& m : r.markers.markers) {
    const model::MarkerDef& t = rt->truth_set.markers[rt->truth_set.find(m.name)];
    EXPECT_LT((m.offset - t.offset).norm(), 1e-3) << m.name;
  }
  for (const prep::MarkerResidual& res : r.residuals)
    if (!res.virtual_marker) {
      EXPECT_LT(res.after, 1e-4) << res.name;
    }
}

}  // namespace
