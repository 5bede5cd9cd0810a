// A trial from another lab (tests/fixtures/lab2/, scripts/make_lab_fixture.py): rea_synth's
// male 1.78 m 80 kg subject wearing the Plug-in-Gait-style set (models/pig_markers.yaml: lateral
// knee and ankle markers only, PSIS, no arm markers), written as C3D in a Z-up lab walking
// along +Y, labels "Lab2:LASI", four type-2 walkway plates (left, right, left, right stance).
// rea_scale's and rea_ik's libraries run it with config/scale_lab2.yaml and config/ik_lab2.yaml
// as shipped (outputs moved into the build tree) and must recover the generating model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "rea/config/config.hpp"
#include "rea/io/storage.hpp"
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

// The generating model: what rea_model --height 1.78 --mass 80 --sex male --back 1bjm writes.
model::Model truthModel() {
  model::SubjectSpec spec;
  spec.height_m = 1.78;
  spec.mass_kg = 80.0;
  spec.sex = model::Sex::Male;
  spec.back = model::BackModel::OneJoint;
  return model::loadUrdfString(model::toUrdf(model::describeFullBody(spec)), "truth");
}

double jointOffset(const model::Model& m, const std::string& joint) {
  return m.parameters.joints[m.jointIndex(joint)].xyz.norm();
}

TEST(Lab2, ScaleAndIkRecoverTheSubject) {
  const fs::path out = fs::path(REA_BINARY_DIR) / "test_synth_lab2.d";
  fs::remove_all(out);
  fs::create_directories(out);

  // --- rea_scale
  prep::ScaleConfig sc = prep::loadScaleConfig(kSource + "/config/scale_lab2.yaml");
  sc.output_urdf = (out / "subject.urdf").string();
  sc.output_markers = (out / "subject_markers.yaml").string();
  sc.output_report = (out / "subject_scale.txt").string();
  const prep::ScaleResult r = prep::calibrate(sc);
  // The only warnings: heel to a Plug-in-Gait toe marker (on the metatarsal head, not the toe
  // tip) is far shorter than de Leva's foot, which the plausibility check reports.
  ASSERT_EQ(r.warnings.size(), 2u) << r.warnings.front();
  for (const std::string& w : r.warnings) EXPECT_EQ(w.rfind("foot_", 0), 0u) << w;
  EXPECT_EQ(r.frames_averaged, 50);
  EXPECT_EQ(r.moved.size(), 22u);  // every marker found in the static C3D despite the prefixes
  const model::Model truth = truthModel();
  for (const std::string sx : {"_r", "_l"}) {
    const double thigh = jointOffset(truth, "knee_angle" + sx), shank = jointOffset(truth, "ankle_angle" + sx);
    EXPECT_NEAR(r.lengths.at("thigh" + sx), thigh, 0.01) << sx;
    EXPECT_NEAR(r.lengths.at("shank" + sx), shank, 0.01) << sx;
    // Measured: within 0.4 mm.
    EXPECT_NEAR(r.lengths.at("thigh" + sx), thigh, 0.002) << sx;
    EXPECT_NEAR(r.lengths.at("shank" + sx), shank, 0.002) << sx;
    EXPECT_DOUBLE_EQ(r.lengths.at("knee_width" + sx), 0.10);
  }
  const Vec3<double> hip_r = truth.parameters.joints[truth.jointIndex("hip_flexion_r")].xyz;
  const Vec3<double> hip_l = truth.parameters.joints[truth.jointIndex("hip_flexion_l")].xyz;
  EXPECT_NEAR(r.lengths.at("hip_separation"), (hip_r - hip_l).norm(), 0.002);
  const model::Model calibrated = model::loadUrdfString(r.urdf, "calibrated");
  EXPECT_NEAR(calibrated.totalMass(), 80.0, 1e-9);
  {
    std::FILE* f = std::fopen(sc.output_urdf.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(r.urdf.c_str(), f);
    std::fclose(f);
  }
  model::saveMarkerSet(r.markers, sc.output_markers);

  // --- rea_ik
  const config::ConfigNode root = config::ConfigNode::load(kSource + "/config/ik_lab2.yaml");
  prep::IkRunConfig ic = prep::parseIkConfig(root["ik"]);
  ic.model_path = sc.output_urdf;
  ic.marker_set_path = sc.output_markers;
  ic.output_dir = (out / "ik").string();
  io::Warnings warnings;
  const prep::Trial trial = prep::loadTrial(root["trial"], &warnings);

  // The lab frame: the subject walks along model +X (lab +Y), about 1.3 m/s, upright (+Y).
  const int sacrum = trial.markers.markerIndex("RPSI");
  ASSERT_GE(sacrum, 0) << "subject prefix not removed";
  const int last = trial.markers.numFrames() - 1;
  const Eigen::Vector3d walked = trial.markers.frames[last].col(sacrum) - trial.markers.frames[0].col(sacrum);
  EXPECT_NEAR(walked.x(), 1.3 * 1.1, 0.1) << walked.transpose();
  EXPECT_LT(std::abs(walked.z()), 0.05) << walked.transpose();
  EXPECT_NEAR(trial.markers.frames[0](1, sacrum), 0.95, 0.1);

  // The gait cycle from the plates: right heel strike on plate 2 (1.10 s) to the next on plate 4
  // (2.20 s); the first loaded sample above 20 N comes a few ms after the stance starts.
  ASSERT_EQ(trial.loads.forces.size(), 4u);
  EXPECT_NE(trial.window.description.find("right"), std::string::npos) << trial.window.description;
  EXPECT_NEAR(trial.window.start, 1.10, 0.01);
  EXPECT_NEAR(trial.window.end, 2.20, 0.01);
  EXPECT_GE(trial.window.start, 1.10);
  EXPECT_GE(trial.window.end, 2.20);

  const prep::IkRunResult ik = prep::runIk(ic, trial);
  EXPECT_EQ(ik.sequence.unconverged_frames, 0);
  ASSERT_EQ(ik.sequence.markers.size(), 22u);
  // Mass from the plates over the cycle: the fixture's loads average body weight over a cycle.
  EXPECT_NEAR(ik.model_mass, 80.0, 1e-9);
  EXPECT_NEAR(ik.force_plate_mass, 80.0, 0.05 * 80.0);
  EXPECT_NEAR(ik.force_plate_mass, 80.0, 0.5);  // measured: 79.88 kg

  // Marker errors: 1 mm noise per axis (1.7 mm in 3-D), low-passed at 6 Hz by the config.
  // Measured: all 1.0 mm RMS, max 3.6 mm; thigh 1.1, shank 0.8, foot 0.5, pelvis 0.6.
  const prep::ErrorStats all = prep::groupStats(ik.sequence, "all");
  EXPECT_LT(all.rms, 0.0018) << all.rms;
  EXPECT_GT(all.rms, 0.0005) << all.rms << ": below the filtered noise, the IK cannot be right";
  EXPECT_LT(all.max, 0.006) << all.max;
  for (const char* g : {"pelvis", "thigh", "shank", "foot"})
    EXPECT_LT(prep::groupStats(ik.sequence, g).rms, 0.002) << g;

  // Coordinates against rea_synth's truth over the cycle.
  prep::writeIkMot(ik.sequence, (out / "walk_ik.mot").string());
  const io::Storage truth_mot = io::readStorage(kSource + "/tests/fixtures/lab2/walk_truth.mot");
  const auto diffs = prep::compareStorages(truth_mot, io::readStorage((out / "walk_ik.mot").string()));
  ASSERT_EQ(int(diffs.size()), calibrated.nv());
  double sum2 = 0;
  int n = 0;
  std::set<std::string> checked;
  for (const prep::CoordinateDifference& d : diffs) {
    if (!d.rotational) continue;  // pelvis_t*: the lab origin and the model's pelvis origin differ
    if (d.coordinate.rfind("arm_", 0) == 0 || d.coordinate.rfind("elbow_", 0) == 0) continue;  // no arm markers
    EXPECT_EQ(d.samples, int(ik.sequence.q.rows())) << d.coordinate;
    if (d.coordinate.rfind("lumbar_", 0) == 0) {
      // The lumbar joint has no landmark: the calibrated trunk keeps the prior's placement
      // relative to the pelvis markers, a constant offset of the extension (measured -4.6 deg).
      EXPECT_LT(d.rms, 6.0) << d.coordinate << " (deg)";
      EXPECT_LT(d.rms - std::abs(d.mean), 0.5) << d.coordinate << ": more than a constant offset";
      continue;
    }
    // Measured: worst subtalar_r 0.62 deg RMS, largest mean 0.22 deg (hip_flexion_r).
    EXPECT_LT(d.rms, 1.5) << d.coordinate << " (deg)";
    EXPECT_LT(std::abs(d.mean), 1.0) << d.coordinate << " (deg): a bias";
    sum2 += d.rms * d.rms;
    ++n;
    checked.insert(d.coordinate);
  }
  EXPECT_EQ(n, 15);  // pelvis 3 + legs 2 x 6
  EXPECT_LT(std::sqrt(sum2 / n), 0.6);
  EXPECT_TRUE(checked.count("knee_angle_r") && checked.count("subtalar_angle_l"));
}

}  // namespace
