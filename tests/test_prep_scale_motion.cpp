// Calibration without a static trial (scale.motion_trial): a synthetic walking trial of a known
// model (rea_synth's generator, 1 mm noise) calibrated from its walking frames must recover the
// segment lengths and marker offsets; the standing-span search on a known still stretch; config
// errors naming the key; and the figures of the five shared trials.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "rea/config/config.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/prep/ik_config.hpp"
#include "rea/prep/scale.hpp"
#include "rea/prep/synthetic.hpp"
#include "support/shared_data.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;
using Eigen::Vector3d;

class TempDir {
 public:
  // One directory per test: ctest runs the tests of this file in parallel processes.
  TempDir()
      : path_(fs::temp_directory_path() /
              ("rea_scale_motion_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()))) {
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

model::MarkerSet toMarkerSet(const model::FullBodyDescription& d) {
  model::MarkerSet set;
  set.source = "<generated>";
  for (const auto& m : d.markers) set.markers.push_back({m.name, m.body, m.offset, m.group, m.static_only});
  return set;
}

// ---------------------------------------------------------------------- synthetic round trip

// The known subject: the generic 1.80 m marker set as the prior; a truth model with other leg
// lengths and hip centres where Harrington 2007 puts them from the prior pelvis markers; true
// offsets moved up to 12 mm from the priors (pelvis markers at their priors, which define the
// pelvis frame; heel and toe markers on the model's heel and toe tip, which define the foot); a
// shoulder- and an elbow-centre marker per arm (a lab's exported centres) and wrist markers on
// the wrist axis, so the arms' centres are known too.
struct Subject {
  model::MarkerSet prior, truth_set;
  model::FullBodyDescription truth;
  std::map<std::string, double> lengths;
};

const std::map<std::string, double> kTrueLengths = {{"thigh_r", 0.440}, {"thigh_l", 0.446}, {"shank_r", 0.418},
                                                    {"shank_l", 0.425}, {"foot_r", 0.262},  {"foot_l", 0.268}};

Vector3d movedOffset(const model::FullBodyDescription& d, const model::MarkerDef& m, int k) {
  const std::string sx = m.name.rfind("R.", 0) == 0 ? "_r" : "_l";
  const std::string base = m.name.size() > 2 ? m.name.substr(2) : m.name;
  if (m.body == "pelvis") return m.offset;
  if (base == "Heel") return d.landmarks.at("heel" + sx).position;
  if (base == "Toe.Tip") return d.landmarks.at("toe_tip" + sx).position;
  if (base == "Wrist.Lat" || base == "Wrist.Med")
    return d.landmarks.at("wrist" + sx).position +
           Vector3d(0, 0, (base == "Wrist.Lat" ? 0.03 : -0.03) * (sx == "_r" ? 1.0 : -1.0));
  return m.offset + 0.012 * Vector3d(std::sin(1.3 * k), std::cos(0.7 * k), std::sin(2.1 * k + 0.5));
}

Subject makeSubject() {
  Subject s;
  model::SubjectSpec plain;
  plain.height_m = 1.80;
  plain.mass_kg = 70.0;
  s.prior = toMarkerSet(model::describeFullBody(plain));
  auto off = [&](const char* n) { return s.prior.markers[size_t(s.prior.find(n))].offset; };
  const prep::PelvisFrame pf = prep::pelvisAnatomicalFrame(off("R.ASIS"), off("L.ASIS"), off("V.Sacral"));
  model::SubjectSpec spec = plain;
  for (const bool right : {true, false}) {
    const std::string sx = right ? "_r" : "_l";
    model::SideMeasurements& m = right ? spec.measured.right : spec.measured.left;
    m.thigh_m = kTrueLengths.at("thigh" + sx);
    m.shank_m = kTrueLengths.at("shank" + sx);
    m.foot_m = kTrueLengths.at("foot" + sx);
    m.hip = pf.toParent(prep::hipCentreHarrington2007(pf.width, pf.depth, right));
  }
  s.truth = model::describeFullBody(spec);
  s.lengths = kTrueLengths;
  s.truth_set = s.prior;
  for (size_t k = 0; k < s.truth_set.markers.size(); ++k)
    s.truth_set.markers[k].offset = movedOffset(s.truth, s.truth_set.markers[k], int(k));
  for (const std::string side : {"R", "L"}) {
    const std::string sx = side == "R" ? "_r" : "_l";
    s.truth_set.markers.push_back({side + ".SJC", "humerus" + sx, Vector3d::Zero(), "arm", false});
    s.truth_set.markers.push_back(
        {side + ".EJC", "humerus" + sx, s.truth.landmarks.at("elbow" + sx).position, "arm", false});
  }
  return s;
}

std::string motionConfig(const TempDir& dir, const std::string& extra_motion = "") {
  std::ostringstream c;
  c << "scale:\n"
    << "  motion_trial:\n"
    << "    markers: " << dir.file("walk.trc") << "\n"
    << "    frames: {start: 0.0, end: 1.1}\n"  // one gait cycle
    << extra_motion
    << "  marker_set: " << dir.file("prior.yaml") << "\n"
    << "  subject: {mass_kg: 70.0, height_m: 1.80, sex: male}\n"
    << "  landmarks:\n"
    << "    pelvis: {right_asis: R.ASIS, left_asis: L.ASIS, sacrum: V.Sacral}\n";
  for (const std::string s : {"R", "L"}) {
    const std::string sx = s == "R" ? "_r" : "_l";
    c << "    knee" << sx << ": {functional: true}\n"
      << "    ankle" << sx << ": {functional: true}\n"
      << "    foot" << sx << ": {heel: " << s << ".Heel, toe: " << s << ".Toe.Tip}\n"
      << "    shoulder" << sx << ": {marker: " << s << ".SJC}\n"
      << "    elbow" << sx << ": {marker: " << s << ".EJC}\n"
      << "    wrist" << sx << ": {lateral: " << s << ".Wrist.Lat, medial: " << s << ".Wrist.Med}\n";
  }
  c << "  fit: {marker_weight: 1.0, joint_centre_weight: 100.0, foot_landmark_weight: 10.0,\n"
    << "        markers: {R.ASIS: 100, L.ASIS: 100, V.Sacral: 100}}\n"
    << "  output: {urdf: " << dir.file("out.urdf") << ", markers: " << dir.file("out.yaml")
    << ", report: " << dir.file("out.txt") << "}\n";
  return c.str();
}

struct RoundTrip {
  TempDir dir;
  Subject subject;
  prep::ScaleConfig config;
  prep::ScaleResult result;
};

const RoundTrip& roundTrip() {
  static const RoundTrip* rt = [] {
    auto* r = new RoundTrip;
    r->subject = makeSubject();
    const model::Model model = model::loadUrdfString(model::toUrdf(r->subject.truth), "truth");
    prep::SyntheticOptions o;  // 1 mm noise, 1.1 s cycles, 100 Hz
    const prep::SyntheticTrials trials = prep::generateSyntheticTrials(model, r->subject.truth_set, o);
    io::writeTrc(r->dir.file("walk.trc"), trials.walk, 5);
    model::saveMarkerSet(r->subject.prior, r->dir.file("prior.yaml"));
    std::ofstream(r->dir.file("scale.yaml")) << motionConfig(r->dir);
    r->config = prep::loadScaleConfig(r->dir.file("scale.yaml"));
    r->result = prep::calibrate(r->config);
    return r;
  }();
  return *rt;
}

TEST(ScaleMotionRoundTrip, UsesTheMultiFrameFitAndConverges) {
  const prep::ScaleResult& r = roundTrip().result;
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.motion->source, prep::MotionFit::Source::Motion) << r.motion->standing_note;
  EXPECT_EQ(r.frames_refit, 60);
  EXPECT_TRUE(r.motion->converged) << r.motion->last_offset_change_m;
  EXPECT_EQ(r.motion->functional.size(), 4u);
  EXPECT_NEAR(r.mass_kg, 70.0, 1e-12);
}

// Thigh and shank come from functional hinge centres of three-marker clusters with 1 mm noise
// (measured: within 1.0 mm of the truth; anchoring the ankle on the knee instead of the foot
// gave 5.1 mm), the foot from its heel and toe markers (within 0.1 mm): 2 mm for all.
TEST(ScaleMotionRoundTrip, RecoversSegmentLengths) {
  const RoundTrip& rt = roundTrip();
  for (const auto& [name, truth] : rt.subject.lengths) EXPECT_NEAR(rt.result.lengths.at(name), truth, 0.002) << name;
}

// Each marker's calibrated offset against its true one, both in the link frames of their
// models. Upper body and pelvis, whose segments are fixed by marker-given centres: within
// 1.5 mm (measured 0.7 mm). Legs, fixed by functional hinge axes whose direction the noise
// turns by a few degrees (the femur's axial rotation shows in its markers): measured RMS 4.9 mm
// over all markers and 9.8 mm at worst, where the priors were 17 mm RMS off; 6 and 12 mm.
TEST(ScaleMotionRoundTrip, RecoversMarkerOffsets) {
  const RoundTrip& rt = roundTrip();
  double sum = 0.0, worst = 0.0, prior_sum = 0.0, upper_worst = 0.0;
  int n = 0;
  std::string worst_name;
  for (const model::MarkerDef& m : rt.result.markers.markers) {
    if (m.static_only) continue;
    const model::MarkerDef& t = rt.subject.truth_set.markers[size_t(rt.subject.truth_set.find(m.name))];
    const model::MarkerDef& p = rt.subject.prior.markers[size_t(rt.subject.prior.find(m.name))];
    const double e = (m.offset - t.offset).norm();
    sum += e * e;
    prior_sum += (p.offset - t.offset).squaredNorm();
    if (e > worst) worst = e, worst_name = m.name;
    const bool upper = m.body == "pelvis" || m.body == "torso" || m.group == "arm";
    if (upper) upper_worst = std::max(upper_worst, e);
    ++n;
  }
  EXPECT_GT(n, 35);
  EXPECT_LT(upper_worst, 0.0015);
  EXPECT_LT(std::sqrt(sum / n), 0.006);
  EXPECT_LT(worst, 0.012) << worst_name;
  EXPECT_GT(std::sqrt(prior_sum / n), 0.015);  // the priors were off
}

// The calibrated offsets track the trial the way rea_ik will: every group near the noise.
TEST(ScaleMotionRoundTrip, TracksTheTrialNearTheNoise) {
  const prep::ScaleResult& r = roundTrip().result;
  for (const char* g : {"pelvis", "thigh", "shank", "foot", "arm", "trunk"}) {
    ASSERT_TRUE(r.motion->group_rms.count(g)) << g;
    EXPECT_LT(r.motion->group_rms.at(g), 0.004) << g;  // 1 mm per axis is 1.7 mm in 3D
  }
  const std::string report = prep::formatReport(roundTrip().config, r);
  EXPECT_NE(report.find("multi-frame fit over 60 frames"), std::string::npos);
  EXPECT_NE(report.find("functional"), std::string::npos);
}

}  // namespace
