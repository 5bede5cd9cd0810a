// Stances from the foot markers against the plates (prep/trial_stances.hpp, checkContacts of
// prep/trial_checks.hpp) and window: auto, on synthetic feet whose contacts are known and on the
// five shared trials. On the shared trials the plates are the reference: wherever a plate
// measures a foot, the marker stance must start and end within 50 ms of the plate contact
// (vertical force > 20 N), the target the stance design was made for.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "rea/config/config.hpp"
#include "rea/trial/trial.hpp"
#include "rea/trial/trial_checks.hpp"
#include "support/shared_data.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;

constexpr double kAgreement = 0.050;  // s: marker stance vs plate contact, heel strike and toe-off
// The treadmill trial's left foot shifts its weight off the belt (below 20 N at 12.57 s) while
// it still rests on it, still for 50 ms more by its markers, before a shuffle step: no marker
// sees a foot unloading, so that toe-off can only be this close.
constexpr double kWeightShift = 0.075;

// ------------------------------------------------------------------ synthetic feet

struct FootPlan {
  std::vector<std::pair<double, double>> stances;  // s
  std::vector<double> floors;                      // m, one per stance
};

// One foot, heel and toe markers (heel 0.06 m, toe 0.03 m above the sole, 0.2 m apart): flat on
// its floor during each stance, moving with the ground (`belt` m/s along x); between stances a
// swing arc 0.12 m above the higher floor, forward at swing speed. Heel rises first at the end of
// a stance and lands first at the start (the last / first 60 ms roll about the toe / heel).
io::MarkerTable footTable(const FootPlan& plan, double belt, double z, double T, double rate = 100) {
  io::MarkerTable m;
  m.rate = rate;
  m.names = {"HEEL", "TOE"};
  const int n = int(std::round(T * rate)) + 1;
  m.times = Eigen::VectorXd::LinSpaced(n, 0, T);
  double x = 0.0;
  for (int f = 0; f < n; ++f) {
    const double t = m.times[f];
    Eigen::Matrix3Xd p(3, 2);
    size_t k = 0;
    while (k < plan.stances.size() && t > plan.stances[k].second) ++k;
    const bool on = k < plan.stances.size() && t >= plan.stances[k].first;
    double heel_lift = 0.0, toe_lift = 0.0, floor = 0.0;
    if (on) {
      floor = plan.floors[k];
      x += belt / rate;
      const double to_end = plan.stances[k].second - t, from_start = t - plan.stances[k].first;
      if (to_end < 0.06) heel_lift = 0.5 * (0.06 - to_end);         // heel off, rolling over the toe
      if (from_start < 0.06) toe_lift = 0.5 * (0.06 - from_start);  // toe lands after the heel
    } else {
      const double a = k > 0 ? plan.stances[k - 1].second : 0.0;
      const double b = k < plan.stances.size() ? plan.stances[k].first : T;
      const double from = k > 0 ? plan.floors[k - 1] : plan.floors[0];
      const double to = k < plan.stances.size() ? plan.floors[k] : from;
      const double u = (t - a) / std::max(1e-9, b - a);
      floor = from + (to - from) * u + (std::max(from, to) - std::min(from, to) + 0.12) * std::sin(M_PI * u);
      x += 3.0 / rate;
      heel_lift = 0.03 * std::sin(M_PI * u);
    }
    p.col(0) << x, floor + 0.06 + heel_lift, z;
    p.col(1) << x + 0.2, floor + 0.03 + toe_lift, z;
    m.frames.push_back(p);
  }
  return m;
}

void expectStances(const std::vector<prep::Stance>& found, const FootPlan& plan, double tolerance) {
  ASSERT_EQ(found.size(), plan.stances.size());
  for (size_t k = 0; k < found.size(); ++k) {
    EXPECT_NEAR(found[k].start, plan.stances[k].first, tolerance) << "stance " << k;
    EXPECT_NEAR(found[k].end, plan.stances[k].second, tolerance) << "stance " << k;
    EXPECT_NEAR(found[k].floor_height, plan.floors[k] + 0.03, 0.005) << "stance " << k;  // the toe marker
  }
}

TEST(Stances, FlatFloorStairsAndBeltFromMarkersAlone) {
  const FootPlan flat{{{0.2, 0.8}, {1.3, 1.9}}, {0.0, 0.0}};
  const FootPlan stairs{{{0.2, 0.8}, {1.3, 1.9}, {2.4, 3.0}}, {0.51, 0.34, 0.17}};  // descending
  for (const auto& [plan, belt] : {std::make_pair(flat, 0.0), std::make_pair(stairs, 0.0), std::make_pair(flat, -1.2),
                                   std::make_pair(flat, -3.9)}) {
    const io::MarkerTable m = footTable(plan, belt, 0.1, plan.stances.back().second + 0.4);
    const std::vector<prep::Stance> found = prep::detectStances(m, {{"calcn_r", {0, 1}}});
    SCOPED_TRACE("belt " + std::to_string(belt) + " m/s, " + std::to_string(plan.stances.size()) + " stances");
    expectStances(found, plan, 0.021);  // two frames
    for (const prep::Stance& s : found) EXPECT_NEAR(s.ground_vx, belt, 0.05);
  }
}

// The old rule ("within 40 mm of the lowest height of the table, slower than 1 m/s") finds
// neither the upper steps nor a 1.2 m/s belt's stances; stanceIntervals now uses the new one.
TEST(Stances, StanceIntervalsUsesTheNewDetection) {
  const FootPlan stairs{{{0.2, 0.8}, {1.3, 1.9}}, {0.34, 0.17}};
  const std::vector<std::pair<double, double>> found =
      prep::stanceIntervals(footTable(stairs, -1.2, 0.1, 2.3), {"calcn_l", {0, 1}});
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(found[0].first, 0.2, 0.021);
  EXPECT_NEAR(found[1].second, 1.9, 0.021);
}

// -------------------------------------------------------------- the five shared trials

struct SharedTrial {
  const char* name;
  const char* markers;  // under shared/
  std::string forces;   // the forces: node, paths under shared/ written as {S}
};

std::string sharedPath(const std::string& rel) { return test::sharedDir() + "/" + rel; }

std::string withShared(std::string s) {
  for (size_t at; (at = s.find("{S}")) != std::string::npos;) s.replace(at, 3, test::sharedDir());
  return s;
}

// The stair trial's TRC names its time column "Times"; io::readTrc reads it as it is.
std::string markersOf(const SharedTrial& c) { return sharedPath(c.markers); }

prep::Trial loadShared(const SharedTrial& c, const std::string& window, io::Warnings* w = nullptr) {
  const std::string yaml = "markers: " + markersOf(c) + "\nforces: " + withShared(c.forces) + "\n" +
                           (window.empty() ? "" : "window: " + window + "\n");
  return prep::loadTrial(config::ConfigNode::parse(yaml, std::string(c.name) + ".yaml"), w);
}

const char* kWalkFeet =
    "feet: {calcn_r: [R.Heel, R.Midfoot.Sup, R.Midfoot.Lat, R.Toe.Tip, R.Toe.Lat, R.Toe.Med], "
    "calcn_l: [L.Heel, L.Midfoot.Sup, L.Midfoot.Lat, L.Toe.Tip, L.Toe.Lat, L.Toe.Med]}";

const SharedTrial kWalking{"walking-subject01", "data/walking-subject01/subject01_walk1.trc",
                           std::string("{mot: {S}/data/walking-subject01/subject01_walk1_grf.mot, external_loads: "
                                       "{S}/data/walking-subject01/subject01_walk1_grf.xml, ") +
                               kWalkFeet + "}"};
const SharedTrial kRunning{"running-subject02", "data/running-subject02/subject02_running.trc",
                           std::string("{mot: {S}/data/running-subject02/subject02_running_grf.mot, external_loads: "
                                       "{S}/data/running-subject02/External_Loads.xml, ") +
                               kWalkFeet + "}"};
const SharedTrial kOpencap{"opencap-walking", "data/opencap-walking/walking1.trc",
                           "{mot: {S}/data/opencap-walking/walking1_grf.mot, loads: {R_: calcn_r, L_: calcn_l}, "
                           "feet: {calcn_r: [r_calc, r_5meta, r_toe], calcn_l: [L_calc, L_5meta, L_toe]}}"};
const SharedTrial kTreadmill{"treadmill-step-on", "data/treadmill-step-on/markers.trc",
                             "{mot: {S}/data/treadmill-step-on/grf.mot, loads: {R_: calcn_r, L_: calcn_l}, "
                             "feet: {calcn_r: [RHEE, RTOE, RMT5], calcn_l: [LHEE, LTOE, LMT5]}}"};
const SharedTrial kStairs{"stair-descent", "data/stair-descent/markers.trc",
                          "{mot: {S}/data/stair-descent/grf.mot, loads: auto, "
                          "feet: {calcn_r: [RHEE, RTOE, RLatFoot], calcn_l: [LHEE, LTOE, LLatFoot]}}"};

// Per plate contact with a heel strike or toe-off: the marker stance of its body that overlaps it
// most, and the differences (marker - plate) in s; printed for the record.
struct Agreement {
  double worst_strike = 0, worst_off = 0;
  int strikes = 0, offs = 0;
};

Agreement compareWithPlates(const prep::Trial& t, const char* name) {
  Agreement a;
  for (size_t i = 0; i < t.events.size(); ++i)
    for (const prep::Contact& c : t.events[i].contacts) {
      // A contact that the end of the data cuts within a stance's minimum length has no core
      // (the foot has not settled yet): nothing to compare.
      if ((!c.hasHeelStrike || !c.hasToeOff) && c.end - c.start < 0.1) continue;
      const prep::Stance* best = nullptr;
      double overlap = 0;
      for (const prep::Stance& s : t.stances) {
        const double o = std::min(s.end, c.end) - std::max(s.start, c.start);
        if (s.body == t.loads.forces[i].body && o > overlap) overlap = o, best = &s;
      }
      EXPECT_NE(best, nullptr) << name << ": no marker stance of " << t.loads.forces[i].body << " in the plate contact "
                               << c.start << "-" << c.end << " s";
      if (!best) continue;
      EXPECT_TRUE(best->measured) << name << " " << best->start;
      std::printf("%s %-14s plate %.3f-%.3f s  markers %.3f-%.3f s", name, t.loads.forces[i].name.c_str(), c.start,
                  c.end, best->start, best->end);
      if (c.hasHeelStrike && !best->from_start) {
        std::printf("  heel strike %+4.0f ms", 1000 * (best->start - c.start));
        a.worst_strike = std::max(a.worst_strike, std::abs(best->start - c.start));
        ++a.strikes;
      }
      if (c.hasToeOff && !best->to_end) {
        std::printf("  toe-off %+4.0f ms", 1000 * (best->end - c.end));
        a.worst_off = std::max(a.worst_off, std::abs(best->end - c.end));
        ++a.offs;
      }
      std::printf("\n");
    }
  return a;
}

void printStances(const prep::Trial& t, const char* name) {
  for (const prep::Stance& s : t.stances)
    std::printf("%s stance %s %.3f-%.3f s lowest %.3f m belt %.2f m/s coverage %.2f %s\n", name, s.body.c_str(),
                s.start, s.end, s.floor_height, s.ground_vx, s.coverage, s.measured ? "measured" : "UNMEASURED");
}

TEST(StancesShared, AgreeWithThePlatesOnAllFiveTrials) {
  for (const SharedTrial* c : {&kWalking, &kRunning, &kOpencap, &kTreadmill, &kStairs}) {
    REA_REQUIRE_SHARED(markers, c->markers);
    const prep::Trial t = loadShared(*c, "");
    printStances(t, c->name);
    const Agreement a = compareWithPlates(t, c->name);
    std::printf("%s: worst heel strike %.0f ms over %d, worst toe-off %.0f ms over %d\n", c->name,
                1000 * a.worst_strike, a.strikes, 1000 * a.worst_off, a.offs);
    EXPECT_LE(a.worst_strike, kAgreement) << c->name;
    EXPECT_LE(a.worst_off, c == &kTreadmill ? kWeightShift : kAgreement) << c->name;
  }
}

// ------------------------------------------------------------------- window: auto

prep::Stance stance(const char* body, double a, double b, bool measured) {
  prep::Stance s;
  s.body = body;
  s.start = a;
  s.end = b;
  s.measured = measured;
  s.from_start = a == 0.0;
  return s;
}

TEST(AutoWindow, LongestMeasuredCycleOrSpanOrAnErrorListingTheCandidates) {
  // Right cycles 0.1-1.1 (left stance 0.0-0.3 unmeasured in it) and 1.1-2.2; left 0.6-1.65.
  const std::vector<prep::Stance> stances = {stance("calcn_r", 0.1, 0.7, true), stance("calcn_r", 1.1, 1.7, true),
                                             stance("calcn_r", 2.2, 2.6, true), stance("calcn_l", 0.0, 0.3, false),
                                             stance("calcn_l", 0.6, 1.2, true), stance("calcn_l", 1.65, 2.3, true)};
  prep::FootEvents plate{"calcn_r", "plate", {}, {0.12, 1.13, 2.21}, {}};  // the plates' heel strikes
  const std::vector<prep::FootEvents> events = {plate};
  const prep::Window any = prep::autoWindow(stances, events, {false, "any", 0.0, 2.6});
  EXPECT_NEAR(any.start, 1.13, 1e-12);  // snapped to the plate
  EXPECT_NEAR(any.end, 2.21, 1e-12);
  EXPECT_NE(any.description.find("calcn_r gait cycle 1.130-2.210 s"), std::string::npos) << any.description;
  EXPECT_NE(any.description.find("the longest of 2"), std::string::npos) << any.description;
  const prep::Window left = prep::autoWindow(stances, events, {false, "left", 0.0, 2.6});
  EXPECT_NEAR(left.start, 0.6, 1e-12);
  EXPECT_NEAR(left.end, 1.65, 1e-12);
  // The whole stretch after the unmeasured stance's end, to the end of the data.
  const prep::Window span = prep::autoWindow(stances, events, {true, "any", 0.0, 2.6});
  EXPECT_NEAR(span.start, 0.3, 1e-12);
  EXPECT_NEAR(span.end, 2.6, 1e-12);
  // A span at most 1.5 s long: the longest measured span, cut to its first 1.5 s.
  const prep::Window capped = prep::autoWindow(stances, events, {true, "any", 0.0, 2.6, 1.5});
  EXPECT_NEAR(capped.start, 0.3, 1e-12) << capped.description;
  EXPECT_NEAR(capped.end, 1.8, 1e-12) << capped.description;
  EXPECT_NE(capped.description.find("cut to its first 1.500 s"), std::string::npos) << capped.description;
  // Only 0-1.5 s of data: no whole measured cycle. The one whose unmeasured stance is the least
  // share of it (0.12-0.30 s of 0.12-1.13 s: 18 %) is picked, flagged and said so.
  const prep::Window partly = prep::autoWindow(stances, events, {false, "right", 0.0, 1.5});
  EXPECT_NEAR(partly.start, 0.12, 1e-12);
  EXPECT_NEAR(partly.end, 1.13, 1e-12);
  EXPECT_TRUE(partly.fallback);
  EXPECT_FALSE(any.fallback);
  EXPECT_NE(partly.description.find("no gait cycle has every stance measured"), std::string::npos)
      << partly.description;
  EXPECT_NE(partly.description.find("(18 % of it), calcn_l stance 0.000-0.300 s unmeasured"), std::string::npos)
      << partly.description;
  // A longer unmeasured stance (0.0-0.5 s: 38 % of the cycle) is beyond what an estimate should
  // carry: the error lists each candidate and why.
  std::vector<prep::Stance> longer = stances;
  longer[3] = stance("calcn_l", 0.0, 0.5, false);
  try {
    prep::autoWindow(longer, events, {false, "right", 0.0, 1.5});
    ADD_FAILURE() << "expected an InputError";
  } catch (const io::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("calcn_r 0.120-1.130 s: calcn_l stance 0.000-0.500 s unmeasured"), std::string::npos) << m;
    EXPECT_NE(m.find("calcn_r 1.130-2.210 s: outside the marker and force data"), std::string::npos) << m;
  }
}

// The shared trials: what window: auto picks (printed), checked against the plates' contact
// table of the data notes and the marker stances above.
TEST(AutoWindowShared, PicksMeasuredCyclesAndSpans) {
  REA_REQUIRE_SHARED(opencap, kOpencap.markers);
  REA_REQUIRE_SHARED(treadmill, kTreadmill.markers);
  REA_REQUIRE_SHARED(stairs, kStairs.markers);
  REA_REQUIRE_SHARED(walking, kWalking.markers);
  auto errorOf = [](const SharedTrial& c, const std::string& window) {
    try {
      loadShared(c, window);
    } catch (const io::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // walking-subject01: the right cycle of the data notes, 0.618-1.853 s, every contact on the
  // plates (the left foot's last contact, 2.46-2.5 s, is too short for a marker stance).
  const prep::Trial w = loadShared(kWalking, "auto");
  std::printf("walking-subject01 window: %s\n", w.window.description.c_str());
  EXPECT_NEAR(w.window.start, 0.618, 1e-3);
  EXPECT_NEAR(w.window.end, 1.853, 1e-3);
  const std::string wl = errorOf(kWalking, "{auto: cycle, gait_cycle: left}");
  EXPECT_NE(wl.find("no two heel strikes of one foot"), std::string::npos) << wl;
  // opencap-walking: the right cycle 0.031-1.107 s starts on an unmeasured left stance (to
  // 0.2 s, 16 % of it), and the left foot strikes once: no cycle measured throughout, so auto
  // picks that one, flagged (the REA estimates the missing load); the span after that stance
  // runs to the end of the data.
  const prep::Trial oc = loadShared(kOpencap, "auto");
  std::printf("opencap-walking window auto: %s\n", oc.window.description.c_str());
  EXPECT_TRUE(oc.window.fallback);
  EXPECT_NEAR(oc.window.start, 0.031, 1e-3);
  EXPECT_NEAR(oc.window.end, 1.107, 1e-3);
  EXPECT_NE(oc.window.description.find("calcn_l stance 0.000-"), std::string::npos) << oc.window.description;
  const prep::Trial os = loadShared(kOpencap, "{auto: span}");
  std::printf("opencap-walking window: %s\n", os.window.description.c_str());
  EXPECT_NEAR(os.window.start, 0.2, 0.05);  // the left foot's marker toe-off
  EXPECT_NEAR(os.window.end, 1.35, 0.011);  // the end of the markers
  // treadmill-step-on: the subject steps on (left 11.71 s, right 12.33 s). window: auto: the left
  // foot's first cycle on its belt, 11.71-12.81 s, in which the right foot stands beside the
  // belts until 11.92 s (19 %), flagged. The span starts when the right foot leaves the
  // unmeasured side platform (its marker toe-off) and runs to the end, 8 s of it, cut to its
  // first max_s (2.5 s by default; {auto: span, max_s: 10} keeps it whole).
  const prep::Trial tm = loadShared(kTreadmill, "auto");
  std::printf("treadmill-step-on window auto: %s\n", tm.window.description.c_str());
  EXPECT_TRUE(tm.window.fallback);
  EXPECT_NEAR(tm.window.start, 11.71, 0.011);
  EXPECT_NEAR(tm.window.end, 12.81, 0.011);
  const prep::Trial ts = loadShared(kTreadmill, "{auto: span}");
  std::printf("treadmill-step-on window: %s\n", ts.window.description.c_str());
  EXPECT_NEAR(ts.window.start, 11.92, 0.05);
  EXPECT_GT(ts.window.start, 11.71);  // the left foot is on its belt by then
  EXPECT_NEAR(ts.window.end, ts.window.start + 2.5, 1e-9);
  const prep::Trial tw = loadShared(kTreadmill, "{auto: span, max_s: 10}");
  EXPECT_NEAR(tw.window.start, ts.window.start, 1e-12);
  EXPECT_NEAR(tw.window.end, 19.99, 0.011);
  // stair-descent: the left cycle from its plate heel strike (2.015 s) to its landing on the
  // unmeasured floor; the right cycle contains the left foot's unmeasured stance on the top.
  const prep::Trial sc = loadShared(kStairs, "auto");
  std::printf("stair-descent window: %s\n", sc.window.description.c_str());
  EXPECT_NEAR(sc.window.start, 2.015, 1e-9);
  EXPECT_NEAR(sc.window.end, 3.47, 0.05);
  const prep::Trial ss = loadShared(kStairs, "{auto: span}");
  std::printf("stair-descent window: %s\n", ss.window.description.c_str());
  EXPECT_NEAR(ss.window.start, 1.34, 0.05);  // the left foot leaves the top landing
  EXPECT_NEAR(ss.window.end, 3.47, 0.05);    // the left foot lands on the floor below the plates
}

// -------------------------------------------------- unmeasured stances and orphans

bool anyContains(const std::vector<std::string>& ws, const std::string& fragment) {
  for (const std::string& w : ws)
    if (w.find(fragment) != std::string::npos) return true;
  return false;
}

TEST(ContactCheckShared, UnmeasuredStancesWhereNoPlateIsAndNoOrphans) {
  REA_REQUIRE_SHARED(opencap, kOpencap.markers);
  REA_REQUIRE_SHARED(treadmill, kTreadmill.markers);
  REA_REQUIRE_SHARED(stairs, kStairs.markers);
  auto unmeasured = [](const prep::ContactCheck& c) {
    std::vector<prep::Stance> out;
    for (const prep::Stance& s : c.stances)
      if (!s.measured) out.push_back(s);
    return out;
  };
  // opencap-walking: the left foot stands from the start to about 0.19 s, before its plate.
  const prep::Trial oc = loadShared(kOpencap, "");
  const prep::ContactCheck occ = prep::checkContacts(oc, {});
  const std::vector<prep::Stance> ou = unmeasured(occ);
  ASSERT_EQ(ou.size(), 1u);
  EXPECT_EQ(ou[0].body, "calcn_l");
  EXPECT_LE(ou[0].start, 0.04);
  EXPECT_NEAR(ou[0].end, 0.19, 0.03);
  EXPECT_TRUE(occ.orphans.empty());
  EXPECT_TRUE(anyContains(occ.warnings, "calcn_l stands on the ground 0.000-0.")) << occ.warnings.size();
  // treadmill-step-on: both feet stand beside the belts until they step on.
  const prep::Trial tm = loadShared(kTreadmill, "");
  const prep::ContactCheck tmc = prep::checkContacts(tm, {});
  const std::vector<prep::Stance> tu = unmeasured(tmc);
  ASSERT_EQ(tu.size(), 2u);
  for (const prep::Stance& s : tu) {
    EXPECT_TRUE(s.from_start);
    EXPECT_GT(s.end, 11.4);
    EXPECT_LT(s.end, 12.0);
    EXPECT_GT(s.floor_height, 0.06);  // the side platform, about 3 cm above the belts
  }
  EXPECT_TRUE(tmc.orphans.empty());
  // stair-descent (loads: auto): the top landing before 1.1 s and the floor after 3.6 s are
  // unmeasured; each plate contact went to the foot whose markers stand then.
  const prep::Trial st = loadShared(kStairs, "");
  const prep::ContactCheck stc = prep::checkContacts(st, {});
  EXPECT_TRUE(stc.orphans.empty());
  for (const prep::Stance& s : unmeasured(stc)) EXPECT_TRUE(s.end < 1.4 || s.start > 3.4) << s.start << "-" << s.end;
  EXPECT_EQ(unmeasured(stc).size(), 4u);
  ASSERT_EQ(st.loads.forces.size(), 2u);
  EXPECT_EQ(st.loads.forces[0].body, "calcn_l");  // plate "" 2.015-2.909 s
  EXPECT_EQ(st.loads.forces[1].body, "calcn_r");  // plate "1_", both its contacts
  // Floors: the landing, three plate steps, the floor below (the lowest marker above each).
  std::vector<double> floors;
  for (const prep::Stance& s : stc.stances) floors.push_back(s.floor_height);
  std::sort(floors.begin(), floors.end());
  EXPECT_LT(floors.front(), 0.05);
  EXPECT_GT(floors.back(), 0.6);
}

// A load on the wrong foot shows as a load without a foot where the configured foot swings.
TEST(ContactCheckShared, SwappedLoadsAreLoadsWithoutAFoot) {
  REA_REQUIRE_SHARED(opencap, kOpencap.markers);
  SharedTrial swapped = kOpencap;
  swapped.forces =
      "{mot: {S}/data/opencap-walking/walking1_grf.mot, loads: {R_: calcn_l, L_: calcn_r}, "
      "feet: {calcn_r: [r_calc, r_5meta, r_toe], calcn_l: [L_calc, L_5meta, L_toe]}}";
  const prep::ContactCheck c = prep::checkContacts(loadShared(swapped, ""), {});
  ASSERT_FALSE(c.orphans.empty());
  // The right plate's 0.031-0.787 s contact, on calcn_l: the left foot swings 0.2-0.6 s.
  EXPECT_EQ(c.orphans[0].load, "R_ground_force");
  EXPECT_EQ(c.orphans[0].body, "calcn_l");
  EXPECT_NEAR(c.orphans[0].start, 0.25, 0.05);
  EXPECT_NEAR(c.orphans[0].end, 0.55, 0.05);
  EXPECT_TRUE(anyContains(c.warnings, "while no foot of calcn_l stands on the ground"));
}

}  // namespace
