// A trial from another lab, issue 7 points 5-8 and 10 (rea_ik's side): C3D force plates with
// the ORIGIN stored the other way round, the C3D EVENT group as the gait cycle, IK errors against
// the raw and the filtered markers, the force-plate mass over a walkway with a stance off the
// plates, plates checked (and assigned) against the feet, lab axes checked against the data.
// Fixtures: tests/fixtures/lab2/walk.c3d (scripts/make_lab_fixture.py: Z-up lab walking +Y,
// four type-2 plates, stances left 1, right 2, left 3, right 4), copies of it patched here,
// and C3D/TRC files these tests write from the built-in synthetic subject.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "rea/config/config.hpp"
#include "rea/io/c3d.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/full_body_generator.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/ik/ik_config.hpp"
#include "rea/synth/synthetic.hpp"
#include "rea/trial/trial.hpp"
#include "rea/trial/trial_checks.hpp"
#include "support/c3d_writer.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;

const std::string kSource = REA_SOURCE_DIR;
const std::string kWalk = kSource + "/tests/fixtures/lab2/walk.c3d";

fs::path testDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(REA_BINARY_DIR) / "test_synth_other_lab.d" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool anyContains(const std::vector<std::string>& ws, const std::vector<std::string>& fragments) {
  for (const std::string& w : ws) {
    bool all = true;
    for (const std::string& f : fragments) all = all && w.find(f) != std::string::npos;
    if (all) return true;
  }
  return false;
}

// lab2's trial section with the plates and lab frame given.
prep::Trial lab2Trial(const std::string& plates, const std::string& lab_frame, io::Warnings* w,
                      const std::string& window = "{gait_cycle: right}") {
  const std::string yaml = "markers: " + kWalk + "\nforces: " + plates + "\nlab_frame: " + lab_frame +
                           "\nfilter: {markers_hz: 6, forces_hz: 6, order: 4}\ncop_threshold_n: 20\nwindow: " + window +
                           "\n";
  return prep::loadTrial(config::ConfigNode::parse(yaml, "lab2_trial.yaml", kSource), w);
}

const char* kPlates = "{c3d_plates: {1: calcn_l, 2: calcn_r, 3: calcn_l, 4: calcn_r}}";
const char* kLab = "{up: Z, forward: Y}";

model::MarkerSet pigMarkers() { return model::loadMarkerSet(kSource + "/models/pig_markers.yaml"); }

// ------------------------------------------------------------------ point 7: C3D conventions

// Negates the three floats of each plate's FORCE_PLATFORM:ORIGIN in a copy of an Intel C3D.
std::string withOriginNegated(const fs::path& dir) {
  const io::C3dFile original = io::readC3d(kWalk);
  const io::C3dParameter* p = original.parameter("FORCE_PLATFORM", "ORIGIN");
  EXPECT_NE(p, nullptr);
  EXPECT_EQ(original.processorType, 84);
  std::ifstream in(kWalk, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const long at = p->byteOffset;
  const int name = std::abs(static_cast<signed char>(bytes[at]));
  const int dims = static_cast<unsigned char>(bytes[at + 2 + name + 3]);
  const long data = at + 2 + name + 4 + dims;
  for (size_t k = 0; k < p->numbers.size(); ++k) bytes[data + 4 * long(k) + 3] ^= char(0x80);  // sign bit
  const std::string path = (dir / "origin_flipped.c3d").string();
  std::ofstream(path, std::ios::binary).write(bytes.data(), long(bytes.size()));
  return path;
}

TEST(OtherLabC3d, OriginWithPositiveZIsNegatedWithAWarning) {
  const fs::path dir = testDir();
  io::Warnings plain_warnings, flipped_warnings;
  const io::C3dFile plain = io::readC3d(kWalk, &plain_warnings);
  const io::C3dFile flipped = io::readC3d(withOriginNegated(dir), &flipped_warnings);
  EXPECT_TRUE(plain_warnings.empty());
  ASSERT_EQ(flipped.forcePlates.size(), 4u);
  ASSERT_EQ(flipped_warnings.size(), 4u);  // one per plate
  EXPECT_NE(flipped_warnings[0].find("FORCE_PLATFORM:ORIGIN"), std::string::npos) << flipped_warnings[0];
  EXPECT_NE(flipped_warnings[0].find("z > 0"), std::string::npos) << flipped_warnings[0];
  const io::C3dParameter* stored = flipped.parameter("FORCE_PLATFORM", "ORIGIN");
  EXPECT_GT(stored->numbers[2], 0.0);  // the copy really stores z > 0 (+40 mm)
  for (size_t p = 0; p < 4; ++p) {
    const io::ForcePlateData &a = plain.forcePlates[p], &b = flipped.forcePlates[p];
    EXPECT_FALSE(a.originFlipped);
    EXPECT_TRUE(b.originFlipped);
    EXPECT_LT((a.origin - b.origin).norm(), 1e-12);
    EXPECT_LT((a.transducerOrigin - b.transducerOrigin).norm(), 1e-12);
    double worst = 0.0;
    for (Eigen::Index s = 0; s < a.cop.cols(); ++s) {
      if (!a.cop.col(s).allFinite()) {
        EXPECT_FALSE(b.cop.col(s).allFinite());
        continue;
      }
      worst = std::max(worst, (a.cop.col(s) - b.cop.col(s)).norm());
      worst = std::max(worst, (a.freeMoment.col(s) - b.freeMoment.col(s)).norm());
    }
    EXPECT_LT(worst, 1e-12) << "plate " << p + 1;
  }
}

// The built-in synthetic subject walking (1.1 s cycles, right heel strike at 0), as a C3D with
// the heel strikes and toe-offs a lab marked in its EVENT group, and no force plates.
TEST(OtherLabC3d, EventGroupIsReadAndGivesTheGaitCycle) {
  const fs::path dir = testDir();
  const model::Model model = model::loadUrdfFile(kSource + "/models/rea_1bjm.urdf");
  const model::MarkerSet set = model::loadMarkerSet(kSource + "/models/rea_1bjm_markers.yaml");
  prep::SyntheticOptions options;
  options.cycles = 2.05;
  const prep::SyntheticTrials trials = prep::generateSyntheticTrials(model, set, options);
  const std::vector<io::C3dEvent> events = {{"Foot Strike", "Left", "", 0.55},  {"Foot Off", "Right", "", 0.66},
                                            {"Foot Strike", "Right", "", 1.10}, {"Foot Strike", "Left", "", 1.65},
                                            {"Foot Off", "Right", "", 1.76},    {"Foot Strike", "Right", "", 2.20}};
  const std::string path = (dir / "walk_events.c3d").string();
  rea_test::writeC3d(path, trials.walk, events);

  const io::C3dFile c3d = io::readC3d(path);
  ASSERT_EQ(c3d.events.size(), events.size());
  for (size_t k = 0; k < events.size(); ++k) {
    EXPECT_EQ(c3d.events[k].label, events[k].label);
    EXPECT_EQ(c3d.events[k].context, events[k].context);
    EXPECT_NEAR(c3d.events[k].time, events[k].time, 1e-6);
  }
  auto trialWith = [&](const std::string& foot) {
    const std::string yaml = "markers: " + path + "\nwindow: {gait_cycle: " + foot + ", events: c3d}\n";
    return prep::loadTrial(config::ConfigNode::parse(yaml, "events.yaml", dir.string()));
  };
  const prep::Trial right = trialWith("right");
  EXPECT_NEAR(right.window.start, 1.10, 1e-6);
  EXPECT_NEAR(right.window.end, 2.20, 1e-6);
  EXPECT_NE(right.window.description.find("C3D events"), std::string::npos);
  EXPECT_NEAR(right.markers.times[0], 1.10, 1e-6);
  const prep::Trial left = trialWith("left");
  EXPECT_NEAR(left.window.start, 0.55, 1e-6);
  EXPECT_NEAR(left.window.end, 1.65, 1e-6);
  rea_test::writeC3d(path, trials.walk, {{"Foot Strike", "Right", "", 1.10}});
  try {
    trialWith("right");
    ADD_FAILURE() << "expected an InputError";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("events.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Right Foot Strike 1.1 s"), std::string::npos) << e.what();
  }
}

// ----------------------------------------------------- point 6: errors against raw and filtered

TEST(OtherLabIk, ErrorsAreReportedAgainstRawAndFilteredMarkers) {
  const fs::path dir = testDir();
  const std::string urdf = kSource + "/models/rea_1bjm.urdf", markers = kSource + "/models/rea_1bjm_markers.yaml";
  const model::Model model = model::loadUrdfFile(urdf);
  prep::SyntheticOptions options;
  options.cycles = 1.0;
  options.noise_mm = 3.0;
  options.rate_hz = 60.0;
  const prep::SyntheticTrials trials = prep::generateSyntheticTrials(model, model::loadMarkerSet(markers), options);
  const std::string trc = (dir / "walk.trc").string();
  io::writeTrc(trc, trials.walk, 6);
  const std::string yaml = "ik: {model: " + urdf + ", marker_set: " + markers + ", output: {dir: " + dir.string() +
                           "}}\ntrial: {markers: " + trc +
                           ", filter: {markers_hz: 6}, window: {start: 0.3, end: 0.8}}\n";
  const config::ConfigNode root = config::ConfigNode::parse(yaml, "ik.yaml", dir.string());
  const prep::Trial trial = prep::loadTrial(root["trial"]);
  const prep::IkRunConfig cfg = prep::parseIkConfig(root["ik"]);
  const prep::IkRunResult r = prep::runIk(cfg, trial);

  // The raw errors are the model markers against the file's markers, frame by frame.
  const io::MarkerTable file = io::readTrc(trc);
  const int first = file.markerIndex("R.Heel") >= 0 ? 0 : -1;
  ASSERT_EQ(first, 0);
  double worst = 0.0;
  for (size_t m = 0; m < r.raw.markers.size(); ++m) {
    const int column = file.markerIndex(r.raw.markers[m]);
    for (int f = 0; f < r.raw.errors.rows(); ++f) {
      int k = 0;
      while (std::abs(file.times[k] - r.raw.times[f]) > 1e-9) ++k;
      const Eigen::Vector3d model_marker = r.raw.model_markers.block<1, 3>(f, 3 * long(m)).transpose();
      worst = std::max(worst, std::abs(r.raw.errors(f, long(m)) - (model_marker - file.frames[k].col(column)).norm()));
    }
  }
  EXPECT_LT(worst, 1e-9);
  // 3 mm noise per axis: the raw errors hold the noise (3-D RMS 5.2 mm), the filtered ones the
  // part above 6 Hz removed, so they are smaller.
  const prep::ErrorStats raw = prep::groupStats(r.raw, "all"), filtered = prep::groupStats(r.sequence, "all");
  EXPECT_GT(raw.rms, 0.004);
  EXPECT_LT(raw.rms, 0.0065);
  EXPECT_LT(filtered.rms, 0.6 * raw.rms);
  EXPECT_GT(raw.max, filtered.max);
  const std::string report = prep::formatIkReport(cfg, trial, r);
  const size_t raw_at = report.find("against the raw markers"),
               filtered_at = report.find("against the filtered markers");
  ASSERT_NE(raw_at, std::string::npos) << report;
  ASSERT_NE(filtered_at, std::string::npos) << report;
  EXPECT_LT(raw_at, filtered_at);  // raw is the headline
}

// Point 11: refinement passes start each frame from the previous pass; from a converged pass
// over the same markers and offsets that must reproduce the solution.
TEST(OtherLabIk, WarmStartedPassReproducesTheSolution) {
  const model::Model model = model::loadUrdfFile(kSource + "/models/rea_1bjm.urdf");
  const model::MarkerSet set = model::loadMarkerSet(kSource + "/models/rea_1bjm_markers.yaml");
  prep::SyntheticOptions options;
  options.cycles = 0.3;
  options.soft_tissue_mm = 8.0;
  const prep::SyntheticTrials trials = prep::generateSyntheticTrials(model, set, options);
  const prep::FrameIk ik(model, set, trials.walk.names, {});
  const prep::IkSequence cold = prep::solveSequence(ik, trials.walk);
  const prep::IkSequence warm = prep::solveSequence(ik, trials.walk, &cold);
  ASSERT_EQ(warm.q.rows(), cold.q.rows());
  EXPECT_EQ(cold.unconverged_frames, 0);
  EXPECT_LT((warm.q - cold.q).cwiseAbs().maxCoeff(), 1e-5);            // rad or m
  EXPECT_LT((warm.errors - cold.errors).cwiseAbs().maxCoeff(), 1e-6);  // m
}

// ----------------------------------------------- point 5: force-plate mass over a walkway

TEST(OtherLabPlates, MassLeavesOutAStanceWithNoPlate) {
  const model::MarkerSet set = pigMarkers();
  io::Warnings w;
  const prep::Trial all = lab2Trial(kPlates, kLab, &w);
  const std::vector<prep::FootTrack> feet = prep::footTracks(set, all.markers.names);
  ASSERT_EQ(feet.size(), 2u);
  const prep::PlateMass full = prep::plateMass(all, feet);
  EXPECT_TRUE(full.warnings.empty()) << full.warnings.front();
  EXPECT_EQ(full.samples_used, full.samples_total);
  EXPECT_NEAR(full.mass_kg, 80.0, 0.5);  // the fixture's loads average body weight over the cycle

  // Without plate 3 the left stance from 1.65 s (phase 0.5 of the cycle from 1.10 s) is off the
  // plates; the plain mean would count it as unloaded.
  const prep::Trial missing = lab2Trial("{c3d_plates: {1: calcn_l, 2: calcn_r, 4: calcn_r}}", kLab, &w);
  const prep::PlateMass part = prep::plateMass(missing, feet);
  ASSERT_EQ(part.excluded.size(), 1u);
  EXPECT_NEAR(part.excluded[0].first, 1.65, 0.06);
  EXPECT_NEAR(part.excluded[0].second, 2.20, 0.06);
  EXPECT_TRUE(anyContains(part.warnings, {"calcn_l stands on the ground", "no force plate under it"}));
  const double naive = prep::forcePlateMass(missing.loads);
  EXPECT_LT(naive, 0.8 * 80.0);  // half a stance of weight missing from the mean
  // Over right single support and the double support before it, the fixture's double-hump force
  // averages 0.95-1.0 body weight (single support alone: 0.955, from its formula).
  EXPECT_GT(part.mass_kg, 0.94 * 80.0);
  EXPECT_LT(part.mass_kg, 1.02 * 80.0);
  const double kept =
      1.0 - (part.excluded[0].second - part.excluded[0].first) / (missing.window.end - missing.window.start);
  EXPECT_NEAR(double(part.samples_used) / part.samples_total, kept, 0.01);
}

// --------------------------------------------- point 8: plates and feet, lab axes

TEST(OtherLabPlates, UnknownBodyIsAnErrorAndAWrongFootIsWarned) {
  const fs::path dir = testDir();
  model::SubjectSpec spec;
  spec.height_m = 1.78;
  spec.mass_kg = 80.0;
  const std::string urdf = (dir / "truth.urdf").string();
  std::ofstream(urdf) << model::toUrdf(model::describeFullBody(spec));
  prep::IkRunConfig cfg;
  cfg.model_path = urdf;
  cfg.marker_set_path = kSource + "/models/pig_markers.yaml";
  io::Warnings w;
  const prep::Trial typo = lab2Trial("{c3d_plates: {1: calcn_left, 2: calcn_r, 3: calcn_l, 4: calcn_r}}", kLab, &w);
  try {
    prep::runIk(cfg, typo);
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("lab2_trial.yaml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("'calcn_left'"), std::string::npos) << m;
    EXPECT_NE(m.find("calcn_l, calcn_r"), std::string::npos) << m;
  }
  const model::MarkerSet set = pigMarkers();
  const prep::Trial right = lab2Trial(kPlates, kLab, &w);
  EXPECT_TRUE(prep::checkPlateFeet(right, prep::footTracks(set, right.markers.names)).empty());
  const prep::Trial swapped =
      lab2Trial("{c3d_plates: {1: calcn_l, 2: calcn_r, 3: calcn_r, 4: calcn_r}}", kLab, &w, "{start: 1.2, end: 2.1}");
  const auto warnings = prep::checkPlateFeet(swapped, prep::footTracks(set, swapped.markers.names));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("plate3 contact"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("under calcn_l's markers, but the load is configured on calcn_r"), std::string::npos)
      << warnings[0];
}

TEST(OtherLabPlates, AutoAssignsEachContactToTheFootOverIt) {
  io::Warnings w;
  const prep::Trial configured = lab2Trial(kPlates, kLab, &w);
  const prep::Trial automatic =
      lab2Trial("{c3d_plates: auto, feet: {calcn_r: [RHEE, RTOE], calcn_l: [LHEE, LTOE]}}", kLab, &w);
  ASSERT_EQ(automatic.loads.forces.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(automatic.loads.forces[i].name, configured.loads.forces[i].name);
    EXPECT_EQ(automatic.loads.forces[i].body, configured.loads.forces[i].body) << i;
    EXPECT_LT((automatic.loads.forces[i].force - configured.loads.forces[i].force).cwiseAbs().maxCoeff(), 1e-9);
  }
  EXPECT_DOUBLE_EQ(automatic.window.start, configured.window.start);
  EXPECT_DOUBLE_EQ(automatic.window.end, configured.window.end);
}

TEST(OtherLabAxes, WrongUpOrForwardIsSaidWithWhatTheDataSuggest) {
  const model::MarkerSet set = pigMarkers();
  io::Warnings w;
  const prep::Trial good = lab2Trial(kPlates, kLab, &w);
  EXPECT_TRUE(prep::checkLabAxes(good, set).empty()) << prep::checkLabAxes(good, set).front();

  // Y taken as up: the ground reaction and the pelvis point along model X instead.
  const prep::Trial wrong_up = lab2Trial(kPlates, "{up: Y, forward: X}", &w, "{start: 1.2, end: 2.1}");
  const auto up = prep::checkLabAxes(wrong_up, set);
  EXPECT_TRUE(anyContains(up, {"the mean ground reaction points along lab Z", "lab_frame.up: Z"}));
  EXPECT_TRUE(anyContains(up, {"the pelvis superior axis", "lab_frame.up: Z"}));

  // Forward sign wrong: the subject faces and walks along the configured backward direction.
  const prep::Trial backwards = lab2Trial(kPlates, "{up: Z, forward: -Y}", &w);
  const auto fwd = prep::checkLabAxes(backwards, set);
  EXPECT_TRUE(
      anyContains(fwd, {"the subject faces lab Y", "from the configured forward axis -Y", "lab_frame.forward: Y"}))
      << (fwd.empty() ? "" : fwd.front());
  EXPECT_TRUE(anyContains(fwd, {"the pelvis markers move along lab Y", "lab_frame.forward: Y"}));
  EXPECT_EQ(fwd.size(), 2u);
}

}  // namespace
