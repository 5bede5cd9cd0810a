// Ground reactions from a .mot without an ExternalLoads file (trial.forces.loads), and unloaded
// samples whose centre of pressure is junk (a plate nobody stands on: force 0, COP 346 m or NaN).
// Fixtures are written by the tests (io::writeStorage / io::writeTrc) into the build tree.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <Eigen/Geometry>

#include "rea/config/config.hpp"
#include "rea/io/external_loads.hpp"
#include "rea/io/plausibility.hpp"
#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"
#include "rea/trial/loads.hpp"
#include "rea/trial/trial.hpp"
#include "support/shared_data.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;

fs::path testDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(REA_BINARY_DIR) / "test_trial_forces_mot.d" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

constexpr double kJunk = 346.0;  // m: what some exporters leave in an unloaded plate's COP

// Two plates at 1000 Hz over 0..1 s: "R_" loaded 0.2-0.8 s (half sine, 30 N offset so the edges
// cross 20 N cleanly; COP from x 0.1 to 0.3 m), its COP junk while unloaded; "L_" never loaded,
// force exactly 0, COP 346 m (NaN in its first 100 samples). `up` is the lab's vertical column.
io::Storage twoPlates(int up = 1, bool torque = true) {
  io::Storage st;
  st.name = "grf";
  const int n = 1001;
  st.time = Eigen::VectorXd::LinSpaced(n, 0, 1);
  for (const char* p : {"R_", "L_"}) {
    for (const char* q : {"ground_force_vx", "ground_force_vy", "ground_force_vz", "ground_force_px", "ground_force_py",
                          "ground_force_pz"})
      st.labels.push_back(std::string(p) + q);
    if (torque)
      for (const char* q : {"ground_torque_x", "ground_torque_y", "ground_torque_z"})
        st.labels.push_back(std::string(p) + q);
  }
  const int w = torque ? 9 : 6;
  st.data = Eigen::MatrixXd::Zero(n, 2 * w);
  for (int s = 0; s < n; ++s) {
    const double t = st.time[s];
    const bool on = t >= 0.2 && t <= 0.8;
    st.data(s, up) = on ? 30 + 600 * std::sin(M_PI * (t - 0.2) / 0.6) : 0.0;
    st.data(s, 3) = on ? 0.1 + (t - 0.2) / 3 : kJunk;
    st.data(s, 5) = on ? 0.05 : kJunk;
    if (torque) st.data(s, 6 + up) = on ? 2.0 : 0.0;
    for (int k = 3; k < 6; ++k) st.data(s, w + k) = s < 100 ? NAN : kJunk;
  }
  return st;
}

// Two markers standing still over 0..1 s at 100 Hz (metres).
void writeMarkers(const std::string& path) {
  io::MarkerTable m;
  m.rate = 100;
  m.names = {"A", "B"};
  m.sourceUnits = "m";
  m.times = Eigen::VectorXd::LinSpaced(101, 0, 1);
  for (int f = 0; f < 101; ++f) {
    Eigen::Matrix3Xd p(3, 2);
    p << 0.1, 0.3, 0.9, 1.0, 0.05, -0.1;
    m.frames.push_back(p);
  }
  io::writeTrc(path, m);
}

prep::Trial loadWith(const fs::path& dir, const std::string& forces, const std::string& extra = "",
                     io::Warnings* w = nullptr) {
  const std::string yaml = "markers: markers.trc\nforces: " + forces + "\n" + extra;
  return prep::loadTrial(config::ConfigNode::parse(yaml, (dir / "trial.yaml").string(), dir.string()), w);
}

// ---------------------------------------------------------------- forces.loads

TEST(ForcesMot, PrefixMapReadsWhatAnExternalLoadsFileWouldSay) {
  const fs::path dir = testDir();
  io::writeStorage((dir / "grf.mot").string(), twoPlates());
  writeMarkers((dir / "markers.trc").string());
  std::ofstream(dir / "grf.xml") << R"(<OpenSimDocument Version="30000"><ExternalLoads name="x"><objects>
  <ExternalForce name="right"><applied_to_body>calcn_r</applied_to_body>
    <force_identifier>R_ground_force_v</force_identifier><point_identifier>R_ground_force_p</point_identifier>
    <torque_identifier>R_ground_torque_</torque_identifier></ExternalForce>
  <ExternalForce name="left"><applied_to_body>calcn_l</applied_to_body>
    <force_identifier>L_ground_force_v</force_identifier><point_identifier>L_ground_force_p</point_identifier>
    <torque_identifier>L_ground_torque_</torque_identifier></ExternalForce>
</objects></ExternalLoads></OpenSimDocument>)";
  const prep::Trial by_prefix = loadWith(dir, "{mot: grf.mot, loads: {R_: calcn_r, L_: calcn_l}}");
  const prep::Trial by_xml = loadWith(dir, "{mot: grf.mot, external_loads: grf.xml}");
  ASSERT_EQ(by_prefix.loads.forces.size(), 2u);
  EXPECT_EQ(by_prefix.loads.forces[0].name, "R_ground_force");
  EXPECT_EQ(by_prefix.loads.forces[1].body, "calcn_l");
  for (size_t i = 0; i < 2; ++i) {
    const io::AppliedForce &a = by_prefix.loads.forces[i], &b = by_xml.loads.forces[i];
    EXPECT_EQ(a.body, b.body);
    EXPECT_EQ((a.force - b.force).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((a.point - b.point).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((a.torque - b.torque).cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_NEAR(by_prefix.loads.forces[0].torque(1, 500), 2.0, 1e-12);  // the torque columns are read
}

TEST(ForcesMot, TorqueColumnsAreOptionalAndTheUnprefixedGroupIsAllowed) {
  const fs::path dir = testDir();
  io::Storage st = twoPlates(1, false);
  for (std::string& l : st.labels)
    if (l.rfind("R_", 0) == 0) l = l.substr(2);  // "" and "L_"
  io::writeStorage((dir / "grf.mot").string(), st);
  writeMarkers((dir / "markers.trc").string());
  EXPECT_EQ(io::groundReactionPrefixes(st), (std::vector<std::string>{"", "L_"}));
  const prep::Trial t = loadWith(dir, R"({mot: grf.mot, loads: {"": calcn_r}})");
  ASSERT_EQ(t.loads.forces.size(), 1u);
  EXPECT_EQ(t.loads.forces[0].name, "ground_force");
  EXPECT_EQ(t.loads.forces[0].torque.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(t.loads.forces[0].force(1, 500), 630.0, 1e-9);  // sample at 0.5 s: 30 + 600
}

TEST(ForcesMot, MissingGroupsAreErrorsListingWhatTheFileHas) {
  const fs::path dir = testDir();
  io::writeStorage((dir / "grf.mot").string(), twoPlates());
  writeMarkers((dir / "markers.trc").string());
  std::string msg = errorOf([&] { loadWith(dir, "{mot: grf.mot, loads: {R_: calcn_r, 1_: calcn_l}}"); });
  EXPECT_NE(msg.find("prefix \"1_\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("the file's groups: \"R_\", \"L_\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("trial.yaml:2: forces.loads"), std::string::npos) << msg;

  io::Storage other;
  other.labels = {"hip_flexion", "knee_angle"};
  other.time = Eigen::VectorXd::LinSpaced(11, 0, 1);
  other.data = Eigen::MatrixXd::Zero(11, 2);
  io::writeStorage((dir / "angles.mot").string(), other);
  msg = errorOf([&] { loadWith(dir, "{mot: angles.mot, loads: auto, feet: {calcn_r: [A]}}"); });
  EXPECT_NE(msg.find("no ground-reaction column group"), std::string::npos) << msg;
  EXPECT_NE(msg.find("its columns: hip_flexion, knee_angle"), std::string::npos) << msg;

  msg = errorOf([&] { loadWith(dir, "{mot: grf.mot, loads: {R_: calcn_r}, external_loads: x.xml}"); });
  EXPECT_NE(msg.find("not both"), std::string::npos) << msg;
  msg = errorOf([&] { loadWith(dir, "{mot: grf.mot, loads: auto}"); });  // no feet, no marker set
  EXPECT_NE(msg.find("auto needs the feet's markers"), std::string::npos) << msg;
}

// ---------------------------------------------------- unloaded samples have no COP

TEST(UnloadedCop, PlausibilityChecksTheCopOnlyWhereLoadedInTheLabsUpAxis) {
  io::GroundReactions g;
  const io::Storage st = twoPlates(2);  // a Z-up lab: vertical force in column z
  g = io::groundReactionsFromPrefixes(st, {{"R_", "calcn_r"}, {"L_", "calcn_l"}}, "grf.mot");
  // Checked everywhere (the old overload) the junk COP is an error; checked where loaded along
  // lab Z it is not: neither plate carries weight where its COP is 346 m.
  EXPECT_THROW(io::checkPlausibleLoads(g, {}, "grf.mot"), io::InputError);
  EXPECT_NO_THROW(io::checkPlausibleLoads(g, {}, "grf.mot", Eigen::Vector3d::UnitZ(), 20.0));
  // With the wrong up axis (Y) no sample counts as loaded, so nothing would be checked: the
  // check must follow the configured axis. A junk COP where the plate is loaded along Z stays
  // an error, naming the sample and the threshold.
  g.forces[0].point(0, 500) = kJunk;
  EXPECT_NO_THROW(io::checkPlausibleLoads(g, {}, "grf.mot", Eigen::Vector3d::UnitY(), 20.0));
  const std::string msg = errorOf([&] { io::checkPlausibleLoads(g, {}, "grf.mot", Eigen::Vector3d::UnitZ(), 20.0); });
  EXPECT_NE(msg.find("sample 501"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at least 20 N"), std::string::npos) << msg;
}

TEST(UnloadedCop, JunkCopIsNeverPropagated) {
  const fs::path dir = testDir();
  io::writeStorage((dir / "grf.mot").string(), twoPlates(2));
  writeMarkers((dir / "markers.trc").string());
  for (const std::string extra :
       {"", "filter: {forces_hz: 20, order: 4}\n", "filter: {forces_hz: 20, order: 4}\nresample_forces: markers\n"}) {
    SCOPED_TRACE(extra);
    io::Warnings w;
    const prep::Trial t = loadWith(dir, "{mot: grf.mot, loads: {R_: calcn_r, L_: calcn_l}}",
                                   "lab_frame: {up: Z, forward: X}\n" + extra, &w);
    ASSERT_EQ(t.loads.forces.size(), 2u);
    // Every COP the trial holds is a measured one (model frame: lab x -> x, lab y -> -z... any
    // coordinate of a real COP here is within 0.3 m of the origin), never the 346 m junk.
    for (const io::AppliedForce& f : t.loads.forces) {
      ASSERT_TRUE(f.point.allFinite()) << f.name;
      EXPECT_LT(f.point.cwiseAbs().maxCoeff(), 0.31) << f.name;
    }
    // The right plate's COP while unloaded is held at its nearest loaded value (x 0.1 before the
    // contact, 0.3 after); the events come from the force alone.
    EXPECT_NEAR(t.loads.forces[0].point(0, 0), 0.1, 1e-3);
    EXPECT_NEAR(t.loads.forces[0].point(0, t.loads.numSamples() - 1), 0.3, 2e-3);
    ASSERT_EQ(t.events[0].contacts.size(), 1u);
    EXPECT_NEAR(t.events[0].contacts[0].start, 0.2, 1e-9);
    EXPECT_NEAR(t.events[0].contacts[0].end, 0.8, 1e-9);
    EXPECT_TRUE(t.events[1].contacts.empty());
  }
}

/// One load of `n` samples with a vertical force, a moving COP and a free moment about the
/// vertical; `about_origin` adds p x f to the torque, as plate software that exports the moment
/// about the lab origin does.
io::GroundReactions oneLoad(int n, bool about_origin) {
  io::GroundReactions g;
  g.times = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  io::AppliedForce f;
  f.name = "plate";
  f.body = "calcn_r";
  f.force.resize(3, n);
  f.point.resize(3, n);
  f.torque.resize(3, n);
  for (int s = 0; s < n; ++s) {
    const double t = g.times[s];
    f.force.col(s) << 30.0 * std::sin(6 * t), 700.0 + 100.0 * std::cos(5 * t), -20.0 * t;
    f.point.col(s) << 0.4 + 0.2 * t, 0.0, -0.3 + 0.05 * t;
    f.torque.col(s) << 0.0, 3.0 * std::sin(4 * t), 0.0;
    if (about_origin) f.torque.col(s) += Eigen::Vector3d(f.point.col(s)).cross(Eigen::Vector3d(f.force.col(s)));
  }
  g.forces.push_back(f);
  return g;
}

// Torque about the lab origin is converted to the free moment at the COP (exactly: T - p x f),
// with a warning; a free moment is left alone without one; a horizontal torque that is neither
// is warned and left alone.
TEST(FreeMoments, TorqueAboutTheOriginBecomesTheFreeMomentAtTheCop) {
  const io::GroundReactions truth = oneLoad(200, false);
  io::GroundReactions g = oneLoad(200, true);
  const prep::LoadedFlags loaded(1, std::vector<bool>(200, true));
  io::Warnings w;
  prep::freeMomentsAtCop(g, loaded, "grf.mot", &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("grf.mot: load plate's torque columns hold the moment about the lab origin"), std::string::npos)
      << w[0];
  EXPECT_LT((g.forces[0].torque - truth.forces[0].torque).cwiseAbs().maxCoeff(), 1e-9);
  io::GroundReactions free = oneLoad(200, false);
  w.clear();
  prep::freeMomentsAtCop(free, loaded, "grf.mot", &w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(free.forces[0].torque, truth.forces[0].torque);
  io::GroundReactions odd = oneLoad(200, false);
  odd.forces[0].torque.row(0).setConstant(40.0);  // 40 N m about x at the COP: neither convention
  w.clear();
  prep::freeMomentsAtCop(odd, loaded, "grf.mot", &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("a free moment at the centre of pressure has none"), std::string::npos) << w[0];
  EXPECT_EQ(odd.forces[0].torque(0, 5), 40.0);
}

// -------------------------------------------------------------- the shared trials

// The treadmill's torque columns are the moment about the lab origin (horizontal components equal
// p x f); the opencap and stair plates' are free moments. Only the treadmill's are converted.
TEST(FreeMomentsShared, TreadmillTorqueIsAboutTheOriginTheOthersAreFreeMoments) {
  REA_REQUIRE_SHARED(treadmill, "data/treadmill-step-on/grf.mot");
  REA_REQUIRE_SHARED(opencap, "data/opencap-walking/walking1_grf.mot");
  REA_REQUIRE_SHARED(stairs, "data/stair-descent/grf.mot");
  const std::pair<std::string, std::vector<std::pair<std::string, std::string>>> files[] = {
      {treadmill, {{"R_", "calcn_r"}, {"L_", "calcn_l"}}},
      {opencap, {{"R_", "calcn_r"}, {"L_", "calcn_l"}}},
      {stairs, {{"", "calcn_r"}, {"1_", "calcn_l"}}}};
  for (const auto& [file, prefixes] : files) {
    io::GroundReactions g = io::groundReactionsFromPrefixes(io::readStorage(file), prefixes, file);
    const prep::LoadedFlags loaded = prep::loadedSamples(g, 20.0, 1);  // all three: Y up
    io::Warnings w;
    prep::freeMomentsAtCop(g, loaded, file, &w);
    const bool is_treadmill = file == treadmill;
    EXPECT_EQ(w.size(), is_treadmill ? 2u : 0u) << file << (w.empty() ? "" : ": " + w[0]);
    for (size_t i = 0; i < g.forces.size() && is_treadmill; ++i) {
      double horizontal = 0.0;
      for (int s = 0; s < g.numSamples(); ++s)
        if (loaded[i][s])
          horizontal = std::max(horizontal, std::hypot(g.forces[i].torque(0, s), g.forces[i].torque(2, s)));
      EXPECT_LT(horizontal, 1.0) << g.forces[i].name;  // was up to about 100 N m
    }
  }
}

TEST(ForcesMotShared, OpencapAndTreadmillByPrefixStairsByPlate) {
  REA_REQUIRE_SHARED(opencap, "data/opencap-walking/walking1_grf.mot");
  REA_REQUIRE_SHARED(stairs, "data/stair-descent/grf.mot");
  const io::Storage oc = io::readStorage(opencap);
  EXPECT_EQ(io::groundReactionPrefixes(oc), (std::vector<std::string>{"R_", "L_"}));
  const io::GroundReactions g = io::groundReactionsFromPrefixes(oc, {{"R_", "calcn_r"}, {"L_", "calcn_l"}}, opencap);
  ASSERT_EQ(g.forces.size(), 2u);
  // Over the trial the plates average 70.3 kg (data notes; their "mean vertical 731 N" would be
  // 74.5 kg: 689 N is what 70.3 kg weighs).
  EXPECT_NEAR(g.totalForce().row(1).mean() / 9.80665, 70.3, 0.05);
  const io::Storage st = io::readStorage(stairs);
  EXPECT_EQ(io::groundReactionPrefixes(st), (std::vector<std::string>{"", "1_"}));
  const io::GroundReactions p = io::groundReactionsFromPrefixes(st, {{"", "auto"}, {"1_", "auto"}}, stairs);
  EXPECT_GT(p.forces[1].torque.cwiseAbs().maxCoeff(), 0.0);  // the torque columns of plate "1_"
}

}  // namespace
