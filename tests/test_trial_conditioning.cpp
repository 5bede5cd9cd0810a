// Gait events, cycle selection, Trial loading on synthetic data and the two shared trials.
#include "rea/trial/events.hpp"
#include "rea/trial/markers.hpp"
#include "rea/trial/trial.hpp"
#include "rea/config/schema.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

#include "support/shared_data.hpp"

namespace fs = std::filesystem;
using namespace rea::prep;
using rea::config::ConfigError;
using rea::config::ConfigNode;

namespace {

// Right foot loaded in [a, b) intervals, left in [c, d), 100 Hz over 0..T.
rea::io::GroundReactions twoFeet(double T, const std::vector<std::pair<double, double>>& right,
                                 const std::vector<std::pair<double, double>>& left) {
  const int n = static_cast<int>(std::round(T * 100)) + 1;
  rea::io::GroundReactions g;
  g.times = Eigen::VectorXd::LinSpaced(n, 0, T);
  for (const auto& [body, intervals] : {std::make_pair("calcn_r", right), std::make_pair("calcn_l", left)}) {
    rea::io::AppliedForce f{body, body, Eigen::Matrix3Xd::Zero(3, n), Eigen::Matrix3Xd::Zero(3, n),
                            Eigen::Matrix3Xd::Zero(3, n)};
    for (int s = 0; s < n; ++s)
      for (const auto& [a, b] : intervals)
        if (g.times[s] >= a - 1e-9 && g.times[s] < b - 1e-9)
          f.force(1, s) = 600 * std::sin(M_PI * (g.times[s] - a) / (b - a)) + 30;
    g.forces.push_back(f);
  }
  return g;
}

rea::io::MarkerTable markersOver(double t0, double t1, double rate = 100) {
  rea::io::MarkerTable m;
  m.rate = rate;
  m.names = {"A", "B", "Dead"};
  const int n = static_cast<int>(std::round((t1 - t0) * rate)) + 1;
  m.times = Eigen::VectorXd::LinSpaced(n, t0, t1);
  for (int f = 0; f < n; ++f) {
    Eigen::Matrix3Xd p(3, 3);
    p << 1, 2, NAN, 0.9, 1.0, NAN, 0.1 * f / rate, -0.1, NAN;
    m.frames.push_back(p);
  }
  return m;
}

std::string writeConfig(const std::string& name, const std::string& yaml) {
  const fs::path dir = fs::path(REA_BINARY_DIR) / "test_trial_conditioning.d";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << yaml;
  return p.string();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

bool anyContains(const rea::io::Warnings& w, const std::string& text) {
  for (const auto& s : w)
    if (s.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(GaitEvents, ContactsHeelStrikesToeOffs) {
  auto g = twoFeet(3, {{0, 0.3}, {1.0, 1.6}, {2.0, 2.6}}, {{0.5, 1.1}, {1.5, 2.1}});
  // A 20 ms noise spike and a 10 ms dip inside a stance.
  g.forces[1].force(1, 280) = 100;
  g.forces[1].force(1, 281) = 100;
  g.forces[0].force(1, 130) = 5;
  const auto ev = detectGaitEvents(g);
  ASSERT_EQ(ev.size(), 2u);
  ASSERT_EQ(ev[0].contacts.size(), 3u);
  EXPECT_FALSE(ev[0].contacts[0].hasHeelStrike);  // starts with the data
  EXPECT_EQ(ev[0].heelStrikes, (std::vector<double>{1.0, 2.0}));
  ASSERT_EQ(ev[0].toeOffs.size(), 3u);
  EXPECT_NEAR(ev[0].toeOffs[1], 1.59, 1e-9);
  EXPECT_EQ(ev[1].contacts.size(), 2u);  // spike rejected
  EXPECT_EQ(ev[1].heelStrikes, (std::vector<double>{0.5, 1.5}));
}

TEST(GaitEvents, CycleSelection) {
  const auto g = twoFeet(3, {{0, 0.3}, {1.0, 1.6}, {2.0, 2.6}}, {{0.5, 1.1}, {1.5, 2.1}});
  const auto ev = detectGaitEvents(g);
  CycleRequest r{"right", 0, 3, 0, 3, true};
  Window w = selectGaitCycle(ev, g, r);
  EXPECT_EQ(w.start, 1.0);
  EXPECT_EQ(w.end, 2.0);
  r.foot = "left";
  EXPECT_EQ(selectGaitCycle(ev, g, r).start, 0.5);
  r.foot = "first";
  EXPECT_EQ(selectGaitCycle(ev, g, r).start, 0.5);
  r.markersEnd = 1.9;  // no right cycle inside the markers any more
  r.foot = "right";
  const std::string msg = errorOf([&] { selectGaitCycle(ev, g, r); });
  EXPECT_NE(msg.find("outside the marker data"), std::string::npos) << msg;
  r.foot = "calcn_x";
  EXPECT_THROW(selectGaitCycle(ev, g, r), rea::io::InputError);
  // A foot without any contact in the cycle (off the plates) disqualifies it.
  const auto g2 = twoFeet(3, {{0, 0.3}, {1.0, 1.6}, {2.0, 2.6}}, {});
  r = {"right", 0, 3, 0, 3, true};
  EXPECT_THROW(selectGaitCycle(detectGaitEvents(g2), g2, r), rea::io::InputError);
  r.requireForceData = false;
  EXPECT_EQ(selectGaitCycle(detectGaitEvents(g2), g2, r).start, 1.0);
}

TEST(GaitEvents, OvergroundPlatesPoolHeelStrikesPerFoot) {
  // One plate per stance, as in an overground walkway: plates 1 and 3 under the right foot,
  // 2 and 4 under the left; no plate sees two heel strikes.
  const auto a = twoFeet(3, {{1.0, 1.6}}, {{0.5, 1.1}});
  const auto b = twoFeet(3, {{2.0, 2.6}}, {{1.5, 2.1}});
  rea::io::GroundReactions g = a;
  g.forces = {a.forces[0], a.forces[1], b.forces[0], b.forces[1]};
  for (int i = 0; i < 4; ++i) g.forces[i].name = "plate" + std::to_string(i + 1);
  const auto ev = detectGaitEvents(g);
  ASSERT_EQ(ev.size(), 4u);
  for (const auto& e : ev) EXPECT_EQ(e.heelStrikes.size(), 1u) << e.load;
  CycleRequest r{"right", 0, 3, 0, 3, true};
  const Window w = selectGaitCycle(ev, g, r);
  EXPECT_EQ(w.start, 1.0);
  EXPECT_EQ(w.end, 2.0);
  r.foot = "left";
  EXPECT_EQ(selectGaitCycle(ev, g, r).start, 0.5);
  EXPECT_EQ(selectGaitCycle(ev, g, r).end, 1.5);
  // A plate nobody steps on does not disqualify the cycle: the left foot is on plate 2.
  rea::io::GroundReactions extra = g;
  extra.forces.push_back(a.forces[1]);
  extra.forces.back().force.setZero();
  extra.forces.back().name = "plate5";
  r.foot = "right";
  EXPECT_EQ(selectGaitCycle(detectGaitEvents(extra), extra, r).start, 1.0);
}

TEST(MarkerChecks, NamesAgainstAMarkerSet) {
  const auto m = markersOver(0, 1);
  rea::io::Warnings w;
  checkMarkerNames(m, {"A", "B", "C"}, &w);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "trial markers not in the marker set, ignored: Dead");
  EXPECT_EQ(w[1], "marker-set markers absent from the trial: C");
  EXPECT_THROW(checkMarkerNames(m, {"X", "Y"}, &w), rea::io::InputError);
}

TEST(MarkerChecks, DropAndGapReport) {
  auto m = markersOver(0, 1);
  m.frames[10].col(0).setConstant(NAN);
  m.frames[11].col(0).setConstant(NAN);
  rea::io::Warnings w;
  EXPECT_EQ(dropMissingMarkers(m, "t.trc", &w), (std::vector<std::string>{"Dead"}));
  EXPECT_EQ(m.numMarkers(), 2);
  reportGaps(m, "t.trc", &w);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[1],
            "t.trc: marker A missing in 2 of 101 frames, 1 gap(s): 0.1-0.11 s "
            "(left missing, not interpolated)");
}

TEST(Trial, ConditionsSyntheticDataAndCropsToTheCycle) {
  const auto g = twoFeet(3, {{0, 0.3}, {1.0, 1.6}, {2.0, 2.6}}, {{0.5, 1.1}, {1.5, 2.1}});
  TrialSettings s = parseTrialSettings(
      ConfigNode::parse("{filter: {markers_hz: 6, forces_hz: 10}, window: {gait_cycle: right}}", "run.yaml"));
  rea::io::Warnings w;
  const Trial t = conditionTrial(markersOver(0, 3), g, s, &w);
  EXPECT_EQ(t.window.start, 1.0);
  EXPECT_EQ(t.window.end, 2.0);
  EXPECT_NEAR(t.markers.times[0], 1.0, 1e-12);
  EXPECT_NEAR(t.markers.times[t.markers.numFrames() - 1], 2.0, 1e-12);
  EXPECT_EQ(t.markers.numMarkers(), 2);
  EXPECT_TRUE(anyContains(w, "dropped: Dead"));
  for (const auto& f : t.loads.forces) EXPECT_TRUE(f.force.allFinite() && f.point.allFinite() && f.torque.allFinite());
  EXPECT_EQ(t.loaded[0].size(), static_cast<std::size_t>(t.loads.numSamples()));
}

TEST(Trial, NonOverlappingTimesAndWindowsOutsideTheData) {
  auto g = twoFeet(3, {{1.0, 1.6}}, {{0.5, 1.1}});
  g.times.array() += 100;
  TrialSettings s;
  s.markersFile = "m.trc";
  s.forcesFile = "f.mot";
  std::string msg = errorOf([&] { conditionTrial(markersOver(0, 3), g, s); });
  EXPECT_EQ(msg,
            "marker data m.trc (0-3 s) and force data f.mot (100-103 s) do not overlap in "
            "time");
  s = parseTrialSettings(ConfigNode::parse("window: {start: 2, end: 4}\n", "run.yaml"));
  s.markersFile = "m.trc";
  msg = errorOf([&] { conditionTrial(markersOver(0, 3), {}, s); });
  EXPECT_EQ(msg, "run.yaml:1: window: window 2-4 s lies outside the marker data of m.trc 0-3 s");
  s = parseTrialSettings(ConfigNode::parse("window: {gait_cycle: left}\n", "run.yaml"));
  EXPECT_THROW(conditionTrial(markersOver(0, 3), {}, s), ConfigError);  // no forces
}

// The trial: section read once at the door (TrialSpec): every setting from the schema, the
// effective section printed with the defaults filled, and that print parsed again prints the same
// (the files resolved to absolute paths, so the printed section reads the same from anywhere).
TEST(TrialSpec, PrintedSectionRoundTripsAndNamesEveryFile) {
  const char* yaml =
      "trial:\n"
      "  markers: data/walk.trc\n"
      "  forces: {mot: data/walk_grf.mot, loads: {R_: calcn_r, L_: calcn_l}, free_moments: none}\n"
      "  lab_frame: {up: Z, forward: -Y}\n"
      "  filter: {markers_hz: 6, forces_hz: 12, order: 2}\n"
      "  window: {auto: span, max_s: 1.5}\n"
      "  plausibility: {force_n: 9000}\n";
  const std::string file = writeConfig("spec.yaml", yaml);
  const fs::path dir = fs::path(file).parent_path();
  const TrialSpec spec = parseTrialSpec(ConfigNode::load(file)["trial"]);
  EXPECT_EQ(fs::path(spec.markers), (dir / "data/walk.trc").lexically_normal());
  EXPECT_EQ(spec.forces.source, ForcesSpec::Source::MotLoads);
  EXPECT_EQ(spec.forces.groups.size(), 2u);
  EXPECT_FALSE(spec.settings.freeMoments);
  EXPECT_EQ(spec.settings.markersHz, 6.0);
  EXPECT_EQ(spec.settings.filterOrder, 2);
  EXPECT_TRUE(spec.settings.autoSpan);
  EXPECT_EQ(spec.settings.spanMaxS, 1.5);
  EXPECT_EQ(spec.settings.plausible.force_n, 9000.0);
  EXPECT_EQ(spec.settings.events.threshold_n, spec.settings.copThreshold);
  const std::vector<std::pair<std::string, std::string>> files = trialFiles(spec);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(fs::path(files[1].second), (dir / "data/walk_grf.mot").lexically_normal());
  const std::string printed = printTrialSpec(spec);
  const TrialSpec again = parseTrialSpec(ConfigNode::load(writeConfig("sub/printed.yaml", printed))["trial"]);
  EXPECT_EQ(printTrialSpec(again), printed) << printed;
  EXPECT_EQ(again.settings.labToModel, spec.settings.labToModel);
  EXPECT_EQ(trialSchema().pathKeys().count("markers"), 1u);
  // The whole section is checked before any file is read: a missing markers key, a bad extension.
  EXPECT_THROW(parseTrialSpec(ConfigNode::parse("trial: {forces: {mot: a.mot, loads: auto}}", "r.yaml")["trial"]),
               ConfigError);
  EXPECT_THROW(parseTrialSpec(ConfigNode::parse("trial: {markers: a.csv}", "r.yaml")["trial"]), ConfigError);
}

TEST(Trial, ConfigErrorsNameTheField) {
  auto settings = [](const std::string& yaml) {
    return errorOf([&] { parseTrialSettings(ConfigNode::parse(yaml, "run.yaml")["trial"]); });
  };
  EXPECT_EQ(settings("trial:\n  filter: {markers_hz: six}\n"),
            "run.yaml:2: trial.filter.markers_hz: expected a number, got 'six'");
  EXPECT_EQ(settings("trial:\n  filter: {markers_hz: -6}\n"),
            "run.yaml:2: trial.filter.markers_hz: expected a number >= 0, got -6");
  EXPECT_NE(settings("trial:\n  fliter: {markers_hz: 6}\n").find("did you mean 'filter'"), std::string::npos);
  EXPECT_EQ(settings("trial:\n  filter: {order: 20}\n").substr(0, 54),
            "run.yaml:2: trial.filter.order: expected a whole numbe");
  EXPECT_EQ(settings("trial:\n  lab_frame: {up: Y, forward: -Y}\n"),
            "run.yaml:2: trial.lab_frame: up 'Y' and forward '-Y' must be different "
            "(orthogonal) axes");
  EXPECT_EQ(settings("trial:\n  lab_frame: {up: W, forward: X}\n"),
            "run.yaml:2: trial.lab_frame.up: expected an axis X, Y or Z with optional sign, "
            "got 'W'");
  EXPECT_EQ(settings("trial:\n  filter: {order: 3}\n"),
            "run.yaml:2: trial.filter.order: expected an even zero-lag filter order 2..16, got 3");
  EXPECT_NE(settings("trial:\n  windw: {start: 1, end: 2}\n").find("unknown key 'windw'"), std::string::npos);
  EXPECT_NE(settings("trial:\n  window: {start: 1}\n").find("missing required field 'end'"), std::string::npos);
  EXPECT_NE(settings("trial:\n  window: {start: 2, end: 1}\n").find("must be after"), std::string::npos);
  EXPECT_EQ(settings("trial:\n  lab_frame: {up: Z, forward: Y}\n"), "(no error)");
  EXPECT_NE(settings("trial:\n  forces: {mot: a.mot, external_loads: a.xml, free_moments: off}\n")
                .find("forces.free_moments: expected 'measured' or 'none', got 'off'"),
            std::string::npos);
}

TEST(SharedTrials, WalkingEventsAndRightCycle) {
  REA_REQUIRE_SHARED(trc, "data/walking-subject01/subject01_walk1.trc");
  REA_REQUIRE_SHARED(mot, "data/walking-subject01/subject01_walk1_grf.mot");
  REA_REQUIRE_SHARED(xml, "data/walking-subject01/subject01_walk1_grf.xml");
  const std::string cfg = writeConfig("walk.yaml", "trial:\n  markers: " + trc + "\n  forces: {mot: " + mot +
                                                       ", external_loads: " + xml + "}\n" +
                                                       "  filter: {markers_hz: 6, forces_hz: 6, order: 4}\n"
                                                       "  window: {gait_cycle: right}\n");
  rea::io::Warnings w;
  const Trial t = loadTrial(ConfigNode::load(cfg)["trial"], &w);
  const double sample = 1.0 / 600;
  EXPECT_NEAR(t.window.start, 0.618, sample);
  EXPECT_NEAR(t.window.end, 1.853, sample);
  const auto find = [&](const std::string& body) -> const FootEvents& {
    for (const auto& e : t.events)
      if (e.body == body) return e;
    throw std::runtime_error("no events for " + body);
  };
  const FootEvents& r = find("calcn_r");
  const FootEvents& l = find("calcn_l");
  // README: right 0-0.163, 0.618-1.408, 1.853-2.5 s; left 0-0.787, 1.247-2.017, 2.46-2.5 s.
  ASSERT_EQ(r.contacts.size(), 3u);
  ASSERT_EQ(l.contacts.size(), 3u);
  const double rs[][2] = {{0, 0.163}, {0.618, 1.408}, {1.853, 2.5}};
  const double ls[][2] = {{0, 0.787}, {1.247, 2.017}, {2.46, 2.5}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.contacts[k].start, rs[k][0], sample) << k;
    EXPECT_NEAR(r.contacts[k].end, rs[k][1], sample) << k;
    EXPECT_NEAR(l.contacts[k].start, ls[k][0], sample) << k;
    EXPECT_NEAR(l.contacts[k].end, ls[k][1], sample) << k;
  }
  EXPECT_EQ(r.heelStrikes.size(), 2u);
  EXPECT_NEAR(t.markers.times[0], 0.618, 1.0 / 60);
  EXPECT_LE(t.markers.times[t.markers.numFrames() - 1], 1.853 + 1e-4);
  EXPECT_EQ(t.markers.numMarkers(), 41);
  for (const auto& f : t.loads.forces) EXPECT_TRUE(f.force.allFinite() && f.point.allFinite() && f.torque.allFinite());
  EXPECT_LE(t.loads.times[0], t.window.start);
  EXPECT_GE(t.loads.times[t.loads.numSamples() - 1], t.window.end);
  // Resampled onto the marker frames, the loads stay finite and the body weight is plausible.
  const auto r60 = resampleGroundReactions(t.loads, t.markers.times, 6);
  const double meanFy = r60.totalForce().row(1).mean();
  EXPECT_NEAR(meanFy / 9.81, 72.9, 3.0);
  // The same through the config: resample_forces puts the loads on the marker frames.
  const std::string cfg2 =
      writeConfig("walk_resampled.yaml", "trial:\n  markers: " + trc + "\n  forces: {mot: " + mot +
                                             ", external_loads: " + xml + "}\n" +
                                             "  filter: {markers_hz: 6, forces_hz: 6, order: 4}\n"
                                             "  window: {gait_cycle: right}\n  resample_forces: markers\n");
  const Trial tr = loadTrial(ConfigNode::load(cfg2)["trial"], &w);
  ASSERT_EQ(tr.loads.numSamples(), tr.markers.numFrames());
  EXPECT_LT((tr.loads.times - tr.markers.times).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(tr.loads.totalForce().row(1).mean(), meanFy, 1e-9 * std::abs(meanFy));
  ASSERT_EQ(tr.loaded.size(), tr.loads.forces.size());
  // free_moments: none keeps forces and centres of pressure and zeroes the free moments
  // (which on this trial are up to about 9 N m, the same sign on both feet).
  const std::string cfg3 =
      writeConfig("walk_no_free.yaml", "trial:\n  markers: " + trc + "\n  forces: {mot: " + mot +
                                           ", external_loads: " + xml + ", free_moments: none}\n" +
                                           "  filter: {markers_hz: 6, forces_hz: 6, order: 4}\n"
                                           "  window: {gait_cycle: right}\n  resample_forces: markers\n");
  rea::io::Warnings w3;
  const Trial tn = loadTrial(ConfigNode::load(cfg3)["trial"], &w3);
  ASSERT_EQ(tn.loads.forces.size(), tr.loads.forces.size());
  for (size_t k = 0; k < tn.loads.forces.size(); ++k) {
    EXPECT_GT(tr.loads.forces[k].torque.cwiseAbs().maxCoeff(), 1.0) << k;
    EXPECT_EQ(tn.loads.forces[k].torque.cwiseAbs().maxCoeff(), 0.0) << k;
    EXPECT_EQ(tn.loads.forces[k].force, tr.loads.forces[k].force) << k;
    EXPECT_EQ(tn.loads.forces[k].point, tr.loads.forces[k].point) << k;
  }
  bool warned = false;
  for (const std::string& m : w3) warned |= m.find("free moments dropped") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(SharedTrials, RunningEventsCycleAndDroppedBicep) {
  REA_REQUIRE_SHARED(trc, "data/running-subject02/subject02_running.trc");
  REA_REQUIRE_SHARED(mot, "data/running-subject02/subject02_running_grf.mot");
  REA_REQUIRE_SHARED(xml, "data/running-subject02/External_Loads.xml");
  const std::string base =
      "trial:\n  markers: " + trc + "\n  forces: {mot: " + mot + ", external_loads: " + xml + "}\n";
  rea::io::Warnings w;
  const Trial t =
      loadTrial(ConfigNode::load(writeConfig("run.yaml", base + "  filter: {markers_hz: 8, forces_hz: 12}\n"
                                                                "  window: {gait_cycle: right}\n"))["trial"],
                &w);
  const double sample = 1.0 / 60;
  EXPECT_NEAR(t.window.start, 0.400, sample);
  EXPECT_NEAR(t.window.end, 1.117, sample);
  const FootEvents& r = t.events[0].body == "calcn_r" ? t.events[0] : t.events[1];
  const FootEvents& l = t.events[0].body == "calcn_r" ? t.events[1] : t.events[0];
  ASSERT_GE(r.heelStrikes.size(), 3u);
  EXPECT_NEAR(r.heelStrikes[0], 0.400, sample);
  EXPECT_NEAR(r.heelStrikes[1], 1.117, sample);
  EXPECT_NEAR(r.heelStrikes[2], 1.783, sample);
  EXPECT_EQ(r.contacts.size(), 14u);
  EXPECT_EQ(l.contacts.size(), 15u);
  for (const auto& c : r.contacts) {
    EXPECT_GE(c.end - c.start + sample, 0.2) << c.start;
    EXPECT_LE(c.end - c.start + sample, 0.27) << c.start;
  }
  EXPECT_EQ(t.markers.markerIndex("L.Bicep"), -1);
  EXPECT_EQ(t.markers.numMarkers(), 40);
  EXPECT_TRUE(anyContains(w, "dropped: L.Bicep")) << ::testing::PrintToString(w);
  EXPECT_TRUE(anyContains(w, "901"));  // the wrong header repaired by the reader
  for (const auto& f : t.loads.forces) {
    EXPECT_TRUE(f.force.allFinite() && f.point.allFinite() && f.torque.allFinite());
    EXPECT_GE(f.force.row(1).minCoeff(), 0.0);  // negative vertical forces are unloaded
  }
  // 'first' picks the earliest complete cycle of either foot: left 0.083 -> 0.767 s.
  const Trial first =
      loadTrial(ConfigNode::load(writeConfig("run_first.yaml", base + "  window: {gait_cycle: first}\n"))["trial"]);
  EXPECT_NEAR(first.window.start, 0.083, sample);
  EXPECT_NEAR(first.window.end, 0.767, sample);
  // A force cutoff above the 30 Hz Nyquist frequency of these 60 Hz forces.
  const std::string cfg = writeConfig("run_bad.yaml", base + "  filter: {forces_hz: 40}\n");
  const std::string msg = errorOf([&] { loadTrial(ConfigNode::load(cfg)["trial"]); });
  EXPECT_NE(msg.find(cfg + ":4: trial.filter.forces_hz: cutoff 40 Hz must be below the Nyquist "
                           "frequency 30 Hz"),
            std::string::npos)
      << msg;
  const std::string out = writeConfig("run_out.yaml", base + "  window: {start: 9, end: 11}\n");
  const std::string msg2 = errorOf([&] { loadTrial(ConfigNode::load(out)["trial"]); });
  EXPECT_NE(msg2.find("trial.window: window 9-11 s lies outside the marker data"), std::string::npos) << msg2;
}

TEST(SharedTrials, MissingFilesAndWrongExtensions) {
  const std::string cfg = writeConfig("bad_ext.yaml", "trial:\n  markers: walk.csv\n");
  EXPECT_EQ(errorOf([&] { loadTrial(ConfigNode::load(cfg)["trial"]); }),
            cfg + ":2: trial.markers: expected a .trc or .c3d file, got 'walk.csv'");
  const std::string cfg2 = writeConfig("missing.yaml", "trial:\n  markers: nothere.trc\n");
  EXPECT_THROW(loadTrial(ConfigNode::load(cfg2)["trial"]), rea::io::InputError);
}

TEST(Trial, C3dMarkersAndForcePlates) {
  const std::string c3d = std::string(REA_SOURCE_DIR) + "/tests/fixtures/c3d/float_intel.c3d";
  const std::string cfg = writeConfig("c3d.yaml", "trial:\n  markers: " + c3d +
                                                      "\n  forces: {c3d_plates: {1: calcn_r, 2: calcn_l}}\n"
                                                      "  lab_frame: {up: Z, forward: X}\n");
  rea::io::Warnings w;
  const Trial t = loadTrial(ConfigNode::load(cfg)["trial"], &w);
  ASSERT_EQ(t.loads.forces.size(), 2u);
  EXPECT_EQ(t.loads.forces[0].body, "calcn_r");
  EXPECT_EQ(t.loads.forces[1].name, "plate2");
  EXPECT_EQ(t.markers.numFrames(), 6);
  // "Subj:RHEE" etc.: the subject prefix goes, as in rea_scale, so marker-set names match.
  EXPECT_EQ(t.markers.names, (std::vector<std::string>{"RHEE", "LHEE", "SACR"}));
  EXPECT_NEAR(t.loads.times[1] - t.loads.times[0], 1.0 / 200, 1e-12);
  for (const auto& f : t.loads.forces) EXPECT_TRUE(f.force.allFinite() && f.point.allFinite() && f.torque.allFinite());
  const std::string bad =
      writeConfig("c3d_bad.yaml", "trial:\n  markers: " + c3d + "\n  forces: {c3d_plates: {9: calcn_r}}\n");
  const std::string msg = errorOf([&] { loadTrial(ConfigNode::load(bad)["trial"]); });
  EXPECT_NE(msg.find("force plate 9 requested, the file has 4"), std::string::npos) << msg;
  const std::string bad2 =
      writeConfig("c3d_bad2.yaml", "trial:\n  markers: " + c3d + "\n  forces: {c3d_plates: {one: calcn_r}}\n");
  EXPECT_THROW(loadTrial(ConfigNode::load(bad2)["trial"]), ConfigError);
}
