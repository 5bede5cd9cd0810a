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
#include <tuple>
#include <algorithm>

#include "rea/config/config.hpp"
#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/ik/ik_config.hpp"
#include "rea/scale/scale.hpp"
#include "rea/synth/synthetic.hpp"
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
    << extra_motion << "  marker_set: " << dir.file("prior.yaml") << "\n"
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
// A span outside the data names the config line and the trial's time range.
TEST(ScaleMotionRoundTrip, SpanOutsideTheDataNamesLineAndRange) {
  const RoundTrip& rt = roundTrip();
  prep::ScaleConfig c = rt.config;
  c.motion->start_s = 5.0;
  c.motion->end_s = 6.0;
  try {
    prep::calibrate(c);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scale.yaml:4: scale.motion_trial.frames"), std::string::npos) << m;
    EXPECT_NE(m.find("5 - 6 s"), std::string::npos) << m;
    EXPECT_NE(m.find("221 frames at 0 - 2.2 s"), std::string::npos) << m;
  }
}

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

// ---------------------------------------------------------------------- standing-span search

// Half a second of walking, then 1.5 s of the synthetic standing trial (1 mm noise): the span
// found is the standing part, to the frame; walking alone has none.
TEST(ScaleStandingSpan, FindsTheStillStretchAndNoneInWalking) {
  const Subject subject = makeSubject();
  const model::Model model = model::loadUrdfString(model::toUrdf(subject.truth), "truth");
  prep::SyntheticOptions o;
  o.static_frames = 150;
  const prep::SyntheticTrials trials = prep::generateSyntheticTrials(model, subject.truth_set, o);
  io::MarkerTable t = trials.walk;
  t.frames.resize(50);
  t.times.conservativeResize(50);
  const io::MarkerTable& st = trials.static_trial;
  for (int f = 0; f < st.numFrames(); ++f) {
    Eigen::Matrix3Xd frame(3, t.numMarkers());
    for (int m = 0; m < t.numMarkers(); ++m)
      frame.col(m) = st.frames[size_t(f)].col(st.markerIndex(t.names[size_t(m)]));
    t.frames.push_back(frame);
  }
  t.times = Eigen::VectorXd::LinSpaced(t.numFrames(), 0.0, (t.numFrames() - 1) / 100.0);
  const prep::StandingSpan span = prep::findStandingSpan(t, -1e9, 1e9, 1.0, 5.0);
  ASSERT_TRUE(span.found());
  EXPECT_NEAR(span.start, 0.50, 1e-9);
  EXPECT_NEAR(span.end, 1.99, 1e-9);
  EXPECT_EQ(span.frames, 150);
  EXPECT_LT(span.worst_mm, 2.0);  // 1 mm per axis: 1.7 mm RMS in 3D
  EXPECT_FALSE(prep::findStandingSpan(trials.walk, -1e9, 1e9, 1.0, 5.0).found());
  EXPECT_FALSE(prep::findStandingSpan(t, -1e9, 1e9, 1.6, 5.0).found()) << "1.5 s is shorter than 1.6 s";
}

// ----------------------------------------------------------------------------- config errors

const char* kMotion = R"(scale:
  motion_trial:
    markers: walk.trc
    frames: {start: 0.0, end: 1.1}
  marker_set: markers.yaml
  subject: {mass_kg: 70, height_m: 1.8, sex: male}
  landmarks:
    pelvis: {right_asis: R.ASIS, left_asis: L.ASIS, sacrum: V.Sacral}
    knee_r: {functional: true}
    knee_l: {lateral: L.Knee.Lat, width_m: 0.1}
    ankle_r: {functional: true}
    ankle_l: {lateral: L.Ankle.Lat, width_m: 0.07}
    foot_r: {heel: R.Heel, toe: R.Toe.Tip}
    foot_l: {heel: L.Heel, toe: L.Toe.Tip}
  output: {urdf: a.urdf, markers: a.yaml, report: a.txt}
)";

std::string errorOf(const std::string& text) {
  try {
    prep::parseScaleConfig(config::ConfigNode::parse(text, "bad.yaml", "/tmp"));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

void expectError(const std::string& text, const std::vector<std::string>& fragments) {
  const std::string e = errorOf(text);
  ASSERT_FALSE(e.empty()) << "no error";
  for (const std::string& f : fragments) EXPECT_NE(e.find(f), std::string::npos) << "'" << f << "' not in: " << e;
}

TEST(ScaleMotionConfig, GoodConfigParses) {
  EXPECT_EQ(errorOf(kMotion), "");
  const prep::ScaleConfig c = prep::parseScaleConfig(config::ConfigNode::parse(kMotion, "good.yaml", "/data"));
  ASSERT_TRUE(c.motion);
  EXPECT_TRUE(c.static_trial.empty());
  EXPECT_EQ(c.motion->markers, "/data/walk.trc");
  EXPECT_DOUBLE_EQ(c.motion->end_s, 1.1);
  EXPECT_TRUE(c.motion->standing_auto);
  EXPECT_TRUE(c.landmarks.right.knee.functional);
  EXPECT_FALSE(c.landmarks.left.knee.functional);
  EXPECT_EQ(prep::calibrationTrial(c), "/data/walk.trc");
}

TEST(ScaleMotionConfig, ErrorsNameTheKey) {
  expectError(replaced(kMotion, "  marker_set:", "  static_trial: s.trc\n  marker_set:"),
              {"bad.yaml:2: scale", "'static_trial'", "'motion_trial'"});
  expectError(replaced(kMotion, "  motion_trial:\n    markers: walk.trc\n    frames: {start: 0.0, end: 1.1}\n", ""),
              {"bad.yaml:2: scale", "either 'static_trial'"});
  expectError(replaced(kMotion, "    frames: {start: 0.0, end: 1.1}\n",
                       "    frames: {start: 0.0, end: 1.1}\n    standing: maybe\n"),
              {"bad.yaml:5", "motion_trial.standing", "'auto'"});
  expectError(replaced(kMotion, "    frames: {start: 0.0, end: 1.1}\n",
                       "    frames: {start: 0.0, end: 1.1}\n    max_frames: 2\n"),
              {"bad.yaml:5", "motion_trial.max_frames", "at least 3"});
  expectError(replaced(kMotion, "  marker_set:", "  frames: {start: 0, end: 1}\n  marker_set:"),
              {"bad.yaml:5", "frames", "motion_trial.frames"});
  expectError(replaced(kMotion, "    frames: {start: 0.0, end: 1.1}\n",
                       "    frames: {start: 0.0, end: 1.1}\n    forces: {mot: g.mot, loads: feet}\n"),
              {"bad.yaml:5", "motion_trial.forces.loads", "'auto'"});
  expectError(replaced(kMotion, "mass_kg: 70", "mass_kg: force_plates"),
              {"bad.yaml:6", "mass_kg", "motion_trial.forces"});
  expectError(replaced(kMotion, "knee_r: {functional: true}", "knee_r: {functional: true, lateral: R.Knee.Lat}"),
              {"bad.yaml:9", "knee_r.lateral", "functional"});
  expectError(replaced(kMotion, "    foot_r:", "    elbow_r: {functional: true}\n    foot_r:"),
              {"bad.yaml:13", "elbow_r.functional", "knee or an ankle"});
  // A static trial has no motion to find a hinge in.
  const std::string as_static =
      replaced(kMotion, "  motion_trial:\n    markers: walk.trc\n    frames: {start: 0.0, end: 1.1}\n",
               "  static_trial: s.trc\n");
  expectError(as_static, {"bad.yaml:7", "knee_r.functional", "motion_trial"});
}

// ------------------------------------------------------------------------ the shared trials

prep::ScaleConfig projectConfig(const std::string& name) {
  return prep::loadScaleConfig(std::string(REA_SOURCE_DIR) + "/config/" + name);
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

// Mean over [a, b] of the summed vertical plate forces / g.
double meanVerticalMass(const std::string& mot, const std::vector<std::string>& columns, double a, double b) {
  const io::Storage s = io::readStorage(mot);
  std::vector<double> fy;
  for (int r = 0; r < s.numRows(); ++r) {
    const double t = s.time[r];
    if (t < a || t > b) continue;
    double sum = 0.0;
    for (const std::string& c : columns) sum += s.data(r, s.columnIndex(c));
    fy.push_back(sum);
  }
  return mean(fy) / 9.80665;
}

// OpenCap with the knees placed from r_knee and a 0.10 m width: every thigh is the median over
// the frames of the hip-centre marker to the knee centre half a width medial of r_knee
// perpendicular to the thigh, so its length follows from the marker distance alone:
// sqrt(d^2 - (w/2)^2), d the median of |R_HJC - r_knee| (computed here from the file; 1 mm: a
// median of a function is not the function of the median). The shipped config's functional
// knees are checked against these below.
prep::ScaleConfig opencapWithWidths() {
  prep::ScaleConfig c = projectConfig("scale_opencap_walking.yaml");
  for (auto [side, knee, ankle] :
       {std::tuple<prep::SideLandmarks*, const char*, const char*>{&c.landmarks.right, "r_knee", "r_ankle"},
        {&c.landmarks.left, "L_knee", "L_ankle"}}) {
    side->knee = {};
    side->knee.lateral = {knee, "test: knee"};
    side->knee.width_m = 0.10;
    side->ankle = {};
    side->ankle.lateral = {ankle, "test: ankle"};
    side->ankle.width_m = 0.07;
  }
  return c;
}

TEST(ScaleMotionSharedData, OpencapWalking) {
  REA_REQUIRE_SHARED(trc, "data/opencap-walking/walking1.trc");
  const prep::ScaleResult r = prep::calibrate(opencapWithWidths());
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.motion->source, prep::MotionFit::Source::Motion) << r.motion->standing_note;
  EXPECT_TRUE(r.motion->converged);
  EXPECT_EQ(r.frames_refit, 60);
  EXPECT_NEAR(r.mass_kg, 75.7, 1e-12);
  const io::MarkerTable t = io::readTrc(trc);
  for (const auto& [side, hjc, knee] :
       {std::tuple<std::string, std::string, std::string>{"_r", "R_HJC", "r_knee"}, {"_l", "L_HJC", "L_knee"}}) {
    std::vector<double> d;
    const int h = t.markerIndex(hjc), k = t.markerIndex(knee);
    for (int f = 0; f < t.numFrames(); ++f)
      d.push_back((t.frames[size_t(f)].col(h) - t.frames[size_t(f)].col(k)).norm());
    std::sort(d.begin(), d.end());
    const double median = d[d.size() / 2];
    EXPECT_NEAR(r.lengths.at("thigh" + side), std::sqrt(median * median - 0.05 * 0.05), 0.001) << side;
  }
  EXPECT_NEAR(r.lengths.at("hip_separation"), 0.2070, 0.0005);  // |R_HJC - L_HJC|, 0.2069-0.2070 m
  // Tracking with the calibrated offsets, measured 7.5 mm RMS over all markers (leg 8.2 mm).
  EXPECT_LT(r.motion->group_rms.at("all"), 0.009);
  EXPECT_LT(r.motion->group_rms.at("pelvis"), 0.004);
  // The _reg hip markers are not used, and said so.
  EXPECT_NE(std::find(r.unused_markers.begin(), r.unused_markers.end(), "R_HJC_reg"), r.unused_markers.end());

  // The shipped config (functional knees and ankles): a knee 15-20 mm more distal than the
  // width rule's (thighs longer by that, measured +17.5 and +11.0 mm), hinge-like knees, and
  // tracking better than with the widths (measured 6.5 against 7.5 mm).
  const prep::ScaleResult f = prep::calibrate(projectConfig("scale_opencap_walking.yaml"));
  ASSERT_TRUE(f.motion);
  EXPECT_TRUE(f.motion->converged);
  ASSERT_EQ(f.motion->functional.size(), 4u);
  for (const std::string sx : {"_r", "_l"}) {
    const double longer = f.lengths.at("thigh" + sx) - r.lengths.at("thigh" + sx);
    EXPECT_GT(longer, 0.005) << sx;
    EXPECT_LT(longer, 0.025) << sx;
  }
  for (const prep::FunctionalJoint& j : f.motion->functional) {
    if (j.joint.rfind("knee", 0) == 0) {
      EXPECT_LT(j.hinge_ratio, 0.3) << j.joint;
    }
  }
  EXPECT_LT(f.motion->group_rms.at("all"), r.motion->group_rms.at("all"));
}

// Treadmill step-on: the still span on the belts is found and used as the static; the mass is
// the plates' mean over 12.5-20 s (every sample on the belts, computed here from the file).
TEST(ScaleMotionSharedData, TreadmillStepOn) {
  REA_REQUIRE_SHARED(mot, "data/treadmill-step-on/grf.mot");
  const prep::ScaleConfig c = projectConfig("scale_treadmill_step_on.yaml");
  const prep::ScaleResult r = prep::calibrate(c);
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.motion->source, prep::MotionFit::Source::Standing) << r.motion->standing_note;
  EXPECT_GT(r.motion->span_start, 16.0);
  EXPECT_NEAR(r.motion->span_end, 19.99, 0.011);
  EXPECT_GE(r.frames_averaged, 100);
  EXPECT_NEAR(r.mass_kg, meanVerticalMass(mot, {"R_ground_force_vy", "L_ground_force_vy"}, 12.5, 20.0), 0.05);
  EXPECT_NEAR(r.mass_kg, 63.2, 0.1);
  double sum = 0.0;
  int n = 0;
  for (const prep::MarkerResidual& m : r.residuals)
    if (!m.virtual_marker) sum += m.after * m.after, ++n;
  EXPECT_LT(std::sqrt(sum / n), 0.003);  // a still span: near the markers' noise (measured 1.2 mm)
  // The straddle before step-on is the longest still span of the whole trial.
  const io::MarkerTable t = io::readTrc(rea::test::sharedDir() + "/data/treadmill-step-on/markers.trc");
  const prep::StandingSpan straddle = prep::findStandingSpan(t, -1e9, 1e9, 1.0, 5.0);
  EXPECT_LT(straddle.start, 0.1);
  EXPECT_GT(straddle.end, 10.5);
  EXPECT_LT(straddle.end, 11.7);
}

// Stair descent: the marker file's column header says "Times" (io::readTrc wants "Time"): the
// calibration runs on a copy with that one word changed. Mass: plateMass leaves out the stances
// on the unmeasured steps (left foot until 1.34 s and from 3.47 s, the markers say), so it is
// the plates' mean vertical force over 1.34-3.47 s, computed here from the file.
TEST(ScaleMotionSharedData, StairDescent) {
  REA_REQUIRE_SHARED(trc, "data/stair-descent/markers.trc");
  REA_REQUIRE_SHARED(mot, "data/stair-descent/grf.mot");
  TempDir dir;
  {
    std::ifstream in(trc);
    std::ofstream out(dir.file("markers.trc"));
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (n == 4) line = replaced(line, "Frame#\tTimes\t", "Frame#\tTime\t");
      out << line << "\n";
    }
  }
  prep::ScaleConfig c = projectConfig("scale_stair_descent.yaml");
  c.motion->markers = dir.file("markers.trc");
  for (std::string* o : {&c.output_urdf, &c.output_markers, &c.output_report})
    *o = dir.file(fs::path(*o).filename().string());
  const prep::ScaleResult r = prep::calibrate(c);
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.motion->source, prep::MotionFit::Source::Motion);
  EXPECT_TRUE(r.motion->converged) << r.motion->last_offset_change_m;
  const double plates = meanVerticalMass(mot, {"ground_force_vy", "1_ground_force_vy"}, 1.34, 3.47);
  EXPECT_NEAR(r.mass_kg, plates, 0.05);
  EXPECT_NEAR(r.mass_kg, 63.7, 0.1);
  EXPECT_LT(r.motion->group_rms.at("all"), 0.007);  // measured 5.3 mm
  for (const std::string sx : {"_r", "_l"}) {
    // Lateral knee to ankle marker distance, 0.438-0.446 m (medians), minus the widths' effect.
    EXPECT_NEAR(r.lengths.at("shank" + sx), 0.437, 0.008) << sx;
    EXPECT_NEAR(r.lengths.at("thigh" + sx), 0.452, 0.005) << sx;
  }
}

// The example subjects' motion trials (no knee or ankle markers: functional joints) against
// their static calibrations: thighs within 10 mm of the static's (measured: 0-6 mm); shanks
// longer by 0-35 mm (measured 0-31 mm: the functional ankle lies on the talocrural axis,
// below the malleoli midpoint the static uses); tracking over the fitted frames within 9 mm
// RMS (measured 8.1 and 8.0 mm).
void compareWithStatic(const char* motion_config, const char* static_config, const char* static_trial) {
  const prep::ScaleResult m = prep::calibrate(projectConfig(motion_config));
  prep::ScaleConfig sc = projectConfig(static_config);
  sc.static_trial = rea::test::sharedDir() + "/" + static_trial;
  const prep::ScaleResult s = prep::calibrate(sc);
  ASSERT_TRUE(m.motion);
  EXPECT_TRUE(m.motion->converged);
  EXPECT_EQ(m.motion->functional.size(), 4u);
  for (const std::string sx : {"_r", "_l"}) {
    EXPECT_NEAR(m.lengths.at("thigh" + sx), s.lengths.at("thigh" + sx), 0.010) << sx;
    const double shank = m.lengths.at("shank" + sx) - s.lengths.at("shank" + sx);
    EXPECT_GT(shank, -0.002) << sx;
    EXPECT_LT(shank, 0.035) << sx;
  }
  EXPECT_LT(m.motion->group_rms.at("all"), 0.009);
}

TEST(ScaleMotionSharedData, WalkingSubject01AgainstItsStatic) {
  REA_REQUIRE_SHARED(trial, "data/walking-subject01/subject01_walk1.trc");
  compareWithStatic("scale_walking_subject01_motion.yaml", "scale_walking_subject01.yaml",
                    "data/walking-subject01/subject01_static.trc");
}

TEST(ScaleMotionSharedData, RunningSubject02AgainstItsStatic) {
  REA_REQUIRE_SHARED(trial, "data/running-subject02/subject02_running.trc");
  compareWithStatic("scale_running_subject02_motion.yaml", "scale_running_subject02.yaml",
                    "data/running-subject02/subject02_static.trc");
}

// The running subject's two models through rea_ik's library with the shipped IK configs (the
// outputs written and read back as rea_ik reads them): calibrated on four other strides, the
// motion model tracks the IK cycle better than the static model, legs and all markers
// (measured 6.1 against 10.1 mm and 8.1 against 12.1 mm, docs/scale-without-static.md).
prep::ErrorStats ikWith(const prep::ScaleResult& scaled, const std::string& ik_config, const std::string& dir,
                        const std::string& group) {
  fs::create_directories(dir);
  std::ofstream(dir + "/model.urdf") << scaled.urdf;
  model::saveMarkerSet(scaled.markers, dir + "/markers.yaml");
  const config::ConfigNode root = config::ConfigNode::load(std::string(REA_SOURCE_DIR) + "/config/" + ik_config);
  prep::IkRunConfig cfg = prep::parseIkConfig(root["ik"]);
  cfg.model_path = dir + "/model.urdf";
  cfg.marker_set_path = dir + "/markers.yaml";
  const prep::IkRunResult r = prep::runIk(cfg, prep::loadTrial(root["trial"]));
  return prep::groupStats(r.raw, group);
}

TEST(ScaleMotionSharedData, RunningSubject02MotionModelTracksBetterInIk) {
  REA_REQUIRE_SHARED(trial, "data/running-subject02/subject02_running.trc");
  TempDir dir;
  const prep::ScaleResult motion = prep::calibrate(projectConfig("scale_running_subject02_motion.yaml"));
  prep::ScaleConfig sc = projectConfig("scale_running_subject02.yaml");
  sc.static_trial = rea::test::sharedDir() + "/data/running-subject02/subject02_static.trc";
  const prep::ScaleResult stat = prep::calibrate(sc);
  for (const char* group : {"leg", "all"}) {
    const prep::ErrorStats m = ikWith(motion, "ik_running_subject02_motion.yaml", dir.file("motion"), group);
    const prep::ErrorStats s = ikWith(stat, "ik_running_subject02.yaml", dir.file("static"), group);
    EXPECT_LT(m.rms, s.rms - 0.002) << group;
    EXPECT_LT(m.rms, 0.009) << group;
  }
}

// A lab_frame whose forward is the walking direction's opposite: the subject walks 180 deg from
// it, which is warned, and the trial is turned about the vertical (the pose fit's
// pelvis_rotation is limited); the lengths do not depend on it.
TEST(ScaleMotionSharedData, OpencapFacingBackwardsIsTurnedAndWarned) {
  REA_REQUIRE_SHARED(trc, "data/opencap-walking/walking1.trc");
  const prep::ScaleResult ahead = prep::calibrate(projectConfig("scale_opencap_walking.yaml"));
  prep::ScaleConfig c = projectConfig("scale_opencap_walking.yaml");
  c.lab.forward = "-X";
  const prep::ScaleResult back = prep::calibrate(c);
  EXPECT_GT(std::abs(back.heading_deg), 170.0);
  bool warned = false;
  for (const std::string& w : back.warnings)
    warned = warned || w.find("turns the trial about the vertical") != std::string::npos;
  EXPECT_TRUE(warned);
  ASSERT_TRUE(back.motion);
  EXPECT_TRUE(back.motion->converged);
  for (const char* name : {"thigh_r", "thigh_l", "shank_r", "shank_l", "foot_r", "hip_separation"})
    EXPECT_NEAR(back.lengths.at(name), ahead.lengths.at(name), 1e-6) << name;
  EXPECT_NEAR(back.motion->group_rms.at("all"), ahead.motion->group_rms.at("all"), 2e-4);
}

}  // namespace
