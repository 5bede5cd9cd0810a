// The built-in synthetic subject end to end: the paper's subject (male, 1.70 m, 69 kg, 1BJM)
// generated in memory, its static and walking trials (1 mm noise per axis, fixed seeds)
// written to a temporary directory, then rea_scale's and rea_ik's libraries with the shipped
// configs (config/scale_synthetic.yaml, config/ik_synthetic.yaml; paths overridden), checked
// against the truth.
//
// Measured (seed 7; the demo's seed 1 gives the same to within 0.1): segment lengths within
// 0.2 mm, IK all-marker RMS 1.5 mm, every rotational coordinate within 0.8 deg RMS (0.4 deg
// over all), pelvis translations within 0.7 mm RMS. The thresholds below are several times
// those and still fail for a real defect (the generic marker set without alignLandmarks gives
// a shank 39 mm short; a 3 deg foot-frame tilt shows as a 3 deg ankle bias).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "rea/config/config.hpp"
#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/full_body_generator.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/ik/ik_config.hpp"
#include "rea/scale/scale.hpp"
#include "rea/synth/synthetic.hpp"
#include "rea/trial/trial.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;

const std::string kSource = REA_SOURCE_DIR;

class TempDir {
 public:
  explicit TempDir(const std::string& name) : path_(fs::temp_directory_path() / name) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

struct Subject {
  model::FullBodyDescription description;
  model::Model model;
  model::MarkerSet generic;
};

const Subject& paperSubject() {
  static const Subject s = [] {
    Subject out;
    model::SubjectSpec spec;  // defaults: male, 1.70 m, 69 kg, 1BJM
    spec.name = "subject_1bjm";
    out.description = model::describeFullBody(spec);
    out.model = model::loadUrdfString(model::toUrdf(out.description), "subject_1bjm");
    out.generic.source = "<generated>";
    for (const auto& m : out.description.markers)
      out.generic.markers.push_back({m.name, m.body, m.offset, m.group, m.static_only});
    return out;
  }();
  return s;
}

prep::ScaleConfig scaleConfig(const TempDir& dir, const std::string& prior) {
  prep::ScaleConfig c = prep::loadScaleConfig(kSource + "/config/scale_synthetic.yaml");
  c.static_trial = dir.file("static.trc");
  c.marker_set = prior;
  c.output_urdf = dir.file("subject.urdf");
  c.output_markers = dir.file("subject_markers.yaml");
  c.output_report = dir.file("subject_scale.txt");
  return c;
}

double jointDistance(const model::Model& m, const std::string& joint) {
  return m.parameters.joints[m.jointIndex(joint)].xyz.norm();
}

// ------------------------------------------------------------------------ the generated data

TEST(Synthetic, GaitHasTheDocumentedShape) {
  const Subject& s = paperSubject();
  prep::SyntheticOptions o;
  const double h = prep::standingPelvisHeight(s.model, s.generic, o);
  EXPECT_GT(h, 0.85);
  EXPECT_LT(h, 1.05);
  double knee_min = 1e9, knee_max = -1e9, hip_min = 1e9, hip_max = -1e9, elbow_min = 1e9, elbow_max = -1e9;
  const int knee = s.model.jointIndex("knee_angle_r"), hip = s.model.jointIndex("hip_flexion_r");
  const int elbow = s.model.jointIndex("elbow_flex_l"), arm_r = s.model.jointIndex("arm_flex_r");
  const int hip_l = s.model.jointIndex("hip_flexion_l");
  for (int k = 0; k < 1100; ++k) {
    const Eigen::VectorXd q = prep::gaitPose(s.model, k * 0.001, o, h);
    knee_min = std::min(knee_min, -q[knee]);
    knee_max = std::max(knee_max, -q[knee]);
    hip_min = std::min(hip_min, q[hip]);
    hip_max = std::max(hip_max, q[hip]);
    elbow_min = std::min(elbow_min, q[elbow]);
    elbow_max = std::max(elbow_max, q[elbow]);
    // Arm swing opposite to the legs: right arm forward when the left hip flexes.
    if (k == 0) {
      EXPECT_LT(q[arm_r], 0.0);
      EXPECT_GT(q[hip], 0.0);
      EXPECT_LT(q[hip_l], 0.0);
    }
  }
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(knee_min / deg, 2.2, 0.5);
  EXPECT_NEAR(knee_max / deg, 60.0, 0.5);
  EXPECT_NEAR(hip_min / deg, -14.6, 0.5);
  EXPECT_NEAR(hip_max / deg, 30.6, 0.5);
  EXPECT_NEAR(elbow_min / deg, 20.0, 0.1);
  EXPECT_NEAR(elbow_max / deg, 40.0, 0.1);
  // Periodic, and 1.3 m/s forward over a cycle.
  const Eigen::VectorXd q0 = prep::gaitPose(s.model, 0.0, o, h), q1 = prep::gaitPose(s.model, o.period_s, o, h);
  const int tx = s.model.jointIndex("pelvis_tx");
  EXPECT_NEAR(q1[tx] - q0[tx], o.speed_m_s * o.period_s, 1e-12);
  Eigen::VectorXd d = q1 - q0;
  d[tx] = 0;
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Synthetic, TrialsHaveTheRightMarkersNoiseAndTruth) {
  const Subject& s = paperSubject();
  prep::SyntheticOptions o;
  o.seed = 3;
  const prep::SyntheticTrials a = prep::generateSyntheticTrials(s.model, s.generic, o);
  EXPECT_EQ(a.static_trial.numMarkers(), 49);  // 41 + 8 static-only
  EXPECT_EQ(a.walk.numMarkers(), 41);
  EXPECT_EQ(a.static_trial.numFrames(), 100);
  EXPECT_EQ(a.walk.numFrames(), 221);  // 2 cycles of 1.1 s at 100 Hz, both ends
  EXPECT_EQ(a.walk.markerIndex("R.Knee.Med"), -1);
  EXPECT_EQ(a.truth.numRows(), 221);
  EXPECT_EQ(a.truth.numColumns(), s.model.nv());
  EXPECT_TRUE(a.truth.inDegrees);
  // Static noise: per-axis standard deviation about the mean frame ~ 1 mm.
  double sum2 = 0;
  long n = 0;
  Eigen::Matrix3Xd mean = Eigen::Matrix3Xd::Zero(3, a.static_trial.numMarkers());
  for (const auto& f : a.static_trial.frames) mean += f / a.static_trial.numFrames();
  for (const auto& f : a.static_trial.frames) {
    sum2 += (f - mean).squaredNorm();
    n += 3 * f.cols();
  }
  EXPECT_NEAR(std::sqrt(sum2 / n) * 1000.0, 1.0, 0.05);
  // Walking markers are the forward kinematics of the true coordinates plus that noise.
  Eigen::VectorXd q(s.model.nv());
  const int f = 57;
  for (int i = 0; i < s.model.nv(); ++i)
    q[i] = a.truth.data(f, i) * (s.model.joints[i].type == model::JointType::Revolute ? M_PI / 180.0 : 1.0);
  std::vector<int> dyn;
  for (size_t k = 0; k < s.generic.markers.size(); ++k)
    if (!s.generic.markers[k].static_only) dyn.push_back(int(k));
  const Eigen::Matrix3Xd exact = prep::markerPositions(s.model, s.generic, dyn, q);
  const double rms = std::sqrt((a.walk.frames[f] - exact).squaredNorm() / exact.cols()) * 1000.0;
  EXPECT_GT(rms, 1.0);
  EXPECT_LT(rms, 2.5);
  // Same seed, same data; another seed, other noise.
  const prep::SyntheticTrials b = prep::generateSyntheticTrials(s.model, s.generic, o);
  EXPECT_EQ((a.walk.frames[10] - b.walk.frames[10]).norm(), 0.0);
  o.seed = 4;
  const prep::SyntheticTrials c = prep::generateSyntheticTrials(s.model, s.generic, o);
  EXPECT_GT((a.walk.frames[10] - c.walk.frames[10]).norm(), 1e-3);
  // Soft tissue: a low-frequency offset on top (without noise, the markers leave the bones).
  o.noise_mm = 0;
  o.soft_tissue_mm = 5;
  const prep::SyntheticTrials st = prep::generateSyntheticTrials(s.model, s.generic, o);
  const double dev = (st.walk.frames[f] - exact).cwiseAbs().maxCoeff() * 1000.0;
  EXPECT_GT(dev, 1.0);
  EXPECT_LE(dev, 5.0 + 1e-9);
}

TEST(Synthetic, CompareStoragesReportsOffsetsInDegreesAndMm) {
  io::Storage truth, est;
  truth.labels = est.labels = {"pelvis_tx", "knee_angle_r", "only_in_truth"};
  truth.time = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);
  truth.data = Eigen::MatrixXd::Zero(11, 3);
  truth.data.col(1) = truth.time * 10.0;  // degrees
  truth.inDegrees = true;
  est.labels = {"knee_angle_r", "pelvis_tx"};
  est.time = Eigen::VectorXd::LinSpaced(5, 0.05, 0.45);  // between the truth's samples
  est.data = Eigen::MatrixXd(5, 2);
  est.data.col(0) = (est.time * 10.0 + Eigen::VectorXd::Constant(5, 2.0)) * M_PI / 180.0;  // radians, +2 deg
  est.data.col(1) = Eigen::VectorXd::Constant(5, 0.003);                                   // +3 mm
  est.inDegrees = false;
  const auto d = prep::compareStorages(truth, est);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].coordinate, "knee_angle_r");
  EXPECT_TRUE(d[0].rotational);
  EXPECT_NEAR(d[0].rms, 2.0, 1e-9);
  EXPECT_NEAR(d[0].mean, 2.0, 1e-9);
  EXPECT_FALSE(d[1].rotational);
  EXPECT_NEAR(d[1].rms, 3.0, 1e-9);
  EXPECT_EQ(d[0].samples, 5);
  est.time.array() += 5.0;
  EXPECT_THROW(prep::compareStorages(truth, est), io::InputError);
}

// ------------------------------------------------------------------------ scale + IK recovery

TEST(Synthetic, GenericMarkerSetIsNotRecoverableWhichIsWhyLandmarksAreAligned) {
  // The generic set's malleoli sit ~30 mm above the talocrural joint: a subject generated with
  // them calibrates to a shank 39 mm short.
  const Subject& s = paperSubject();
  TempDir dir("rea_synthetic_generic");
  prep::SyntheticOptions o;
  o.seed = 11;
  prep::writeSyntheticTrials(prep::generateSyntheticTrials(s.model, s.generic, o), dir.str());
  model::saveMarkerSet(s.generic, dir.file("markers.yaml"));
  const prep::ScaleResult r = prep::calibrate(scaleConfig(dir, dir.file("markers.yaml")));
  EXPECT_GT(jointDistance(s.model, "ankle_angle_r") - r.lengths.at("shank_r"), 0.03);
}

TEST(Synthetic, ScaleAndIkRecoverTheGeneratingModelAndItsMotion) {
  const Subject& s = paperSubject();
  TempDir dir("rea_synthetic_pipeline");
  const model::MarkerSet truth_set = prep::alignLandmarks(s.model, s.generic);
  prep::SyntheticOptions o;
  o.seed = 7;
  o.noise_mm = 1.0;
  const prep::SyntheticTrials trials = prep::generateSyntheticTrials(s.model, truth_set, o);
  prep::writeSyntheticTrials(trials, dir.str());
  model::saveMarkerSet(truth_set, dir.file("markers.yaml"));

  // rea_scale with the shipped config.
  const prep::ScaleConfig sc = scaleConfig(dir, dir.file("markers.yaml"));
  const prep::ScaleResult r = prep::calibrate(sc);
  const std::map<std::string, double> truth_lengths = {{"thigh_r", jointDistance(s.model, "knee_angle_r")},
                                                       {"thigh_l", jointDistance(s.model, "knee_angle_l")},
                                                       {"shank_r", jointDistance(s.model, "ankle_angle_r")},
                                                       {"shank_l", jointDistance(s.model, "ankle_angle_l")}};
  for (const auto& [name, value] : truth_lengths) {
    EXPECT_NEAR(r.lengths.at(name), value, 0.01) << name;
    EXPECT_NEAR(r.description.segment_lengths.at(name), value, 0.01) << name;
  }
  // Hip centres (Harrington from the aligned pelvis markers) and the arms (height-based).
  const model::Model calibrated = model::loadUrdfString(r.urdf, "calibrated");
  for (const char* j : {"hip_flexion_r", "hip_flexion_l", "arm_flex_r", "elbow_flex_r", "elbow_flex_l"}) {
    const Vec3<double> a = calibrated.parameters.joints[calibrated.jointIndex(j)].xyz;
    const Vec3<double> b = s.model.parameters.joints[s.model.jointIndex(j)].xyz;
    EXPECT_LT((a - b).norm(), 0.005) << j << ": " << a.transpose() << " vs " << b.transpose();
  }
  for (const char* seg : {"upper_arm_r", "forearm_l"})
    EXPECT_NEAR(r.description.segment_lengths.at(seg), s.description.segment_lengths.at(seg), 1e-9) << seg;
  EXPECT_NEAR(calibrated.totalMass(), 69.0, 1e-9);

  // rea_ik with the shipped config, on the calibrated model.
  {
    std::FILE* f = std::fopen(dir.file("subject.urdf").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(r.urdf.c_str(), f);
    std::fclose(f);
  }
  model::saveMarkerSet(r.markers, dir.file("subject_markers.yaml"));
  const config::ConfigNode root = config::ConfigNode::load(kSource + "/config/ik_synthetic.yaml");
  prep::IkRunConfig ic = prep::parseIkConfig(root["ik"]);
  ic.model_path = dir.file("subject.urdf");
  ic.marker_set_path = dir.file("subject_markers.yaml");
  ic.output_dir = dir.str();
  const prep::Trial trial = prep::conditionTrial(io::readTrc(dir.file("walk.trc")), io::GroundReactions{},
                                                 prep::parseTrialSettings(root["trial"]));
  ASSERT_EQ(trial.markers.numFrames(), 221);
  const prep::IkRunResult ik = prep::runIk(ic, trial);
  EXPECT_EQ(ik.sequence.unconverged_frames, 0);
  const prep::ErrorStats all = prep::groupStats(ik.sequence, "all");
  EXPECT_LT(all.rms, 0.0025) << all.rms;
  EXPECT_GT(all.rms, 0.0010) << "below the noise: the IK cannot be fitting 1 mm noise";
  EXPECT_LT(all.max, 0.008);

  // Coordinates against the truth.
  prep::writeIkMot(ik.sequence, dir.file("walk_ik.mot"));
  const auto diffs = prep::compareStorages(trials.truth, io::readStorage(dir.file("walk_ik.mot")));
  ASSERT_EQ(int(diffs.size()), s.model.nv());
  double sum2 = 0;
  int n = 0;
  for (const prep::CoordinateDifference& d : diffs) {
    EXPECT_EQ(d.samples, 221) << d.coordinate;
    if (d.rotational) {
      EXPECT_LT(d.rms, 2.0) << d.coordinate << " (deg)";
      EXPECT_LT(std::abs(d.mean), 1.5) << d.coordinate << " (deg): a bias";
      sum2 += d.rms * d.rms;
      ++n;
    } else {
      EXPECT_LT(d.rms, 3.0) << d.coordinate << " (mm)";
    }
  }
  EXPECT_LT(std::sqrt(sum2 / n), 1.0);
}

}  // namespace

namespace {

// rea_synth --landmarks-from: another lab's rules (lateral markers with widths, PSIS).
TEST(Synthetic, AlignLandmarksByAScaleConfigsRules) {
  const Subject& s = paperSubject();
  const prep::LandmarkRules rules =
      prep::landmarkRules(prep::loadScaleConfig(kSource + "/config/scale_lab2.yaml").landmarks);
  EXPECT_EQ(rules.right_psis, "RPSI");
  EXPECT_TRUE(rules.sacrum.empty());
  const model::MarkerSet set =
      prep::alignLandmarks(s.model, model::loadMarkerSet(kSource + "/models/pig_markers.yaml"), rules);
  auto offset = [&](const char* name) { return set.markers[set.find(name)].offset; };
  auto joint = [&](const char* name) { return s.model.parameters.joints[s.model.jointIndex(name)].xyz; };
  EXPECT_LT((offset("RKNE") - (joint("knee_angle_r") + Vec3<double>(0, 0, 0.05))).norm(), 1e-12);
  EXPECT_LT((offset("LANK") - (joint("ankle_angle_l") - Vec3<double>(0, 0, 0.035))).norm(), 1e-12);
  // Harrington from the moved ASIS and the PSIS midpoint gives the model's hips.
  const prep::PelvisFrame pf =
      prep::pelvisAnatomicalFrame(offset("RASI"), offset("LASI"), 0.5 * (offset("RPSI") + offset("LPSI")));
  for (const bool right : {true, false}) {
    const Vec3<double> hip = pf.toParent(prep::hipCentreHarrington2007(pf.width, pf.depth, right));
    EXPECT_LT((hip - joint(right ? "hip_flexion_r" : "hip_flexion_l")).norm(), 1e-9) << right;
  }
}

}  // namespace
