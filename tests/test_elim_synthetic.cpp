// The REA end to end on the built-in synthetic subject: a true model whose parameters differ
// from the nominal one within Mod 4's bounds, a walking trial whose ground reactions are
// consistent with it, markers from the true model. rea's run (runRea, as rea_calibrate runs
// it) starts from the nominal model and IK of the trial.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "rea/io/storage.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/synth/synthetic_rea.hpp"
#include "rea/elim/results.hpp"
#include "rea/elim/run.hpp"

namespace {

namespace R = rea::elim;
namespace fs = std::filesystem;

struct Subject {
  fs::path dir;
  rea::model::Model nominal;
  rea::model::Parameters<double> truth;
};

/// Removes the subject's folder at exit (it is this process's alone).
struct RemoveAtExit {
  fs::path dir;
  ~RemoveAtExit() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

/// Writes the subject once: noise-free calibration trial ("clean") and a noisy one ("noisy").
const Subject& subject() {
  static const Subject s = [] {
    Subject x;
    x.dir = fs::temp_directory_path() / ("rea_test_synthetic_" + std::to_string(::getpid()));
    fs::create_directories(x.dir);
    x.nominal = rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf");
    const rea::model::MarkerSet set =
        rea::model::loadMarkerSet(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm_markers.yaml");
    x.truth = rea::prep::perturbParameters(x.nominal);
    rea::model::Model truth_model = x.nominal;
    truth_model.parameters = x.truth;
    std::vector<rea::prep::ReaTrial> trials;
    rea::prep::ReaTrialOptions o;
    o.marker_rate_hz = 50.0;  // fewer frames keep the suite fast; the loop is the same
    o.noise_mm = 0.0;
    o.name = "clean";
    trials.push_back(rea::prep::generateReaTrial(truth_model, set, o));
    o.noise_mm = 1.0;
    o.name = "noisy";
    trials.push_back(rea::prep::generateReaTrial(truth_model, set, o));
    o.noise_mm = 0.0;  // a second calibration trial: slower, another cadence
    o.name = "clean_slow";
    o.speed_m_s = 1.15;
    o.period_s = 1.2;  // another cadence: a mere change of speed is the same motion (Galilean)
    o.seed = 2;
    trials.push_back(rea::prep::generateReaTrial(truth_model, set, o));
    rea::prep::writeReaSubject(x.nominal, x.truth, trials, x.dir.string());
    rea::model::saveMarkerSet(set, (x.dir / "markers.yaml").string());
    return x;
  }();
  static const RemoveAtExit cleanup{s.dir};
  return s;
}

std::string configFor(const Subject& s, const std::string& trial, const std::string& mods, int iterations,
                      double parameter_deviation = 1e-3) {
  const fs::path file = s.dir / (trial + "_" + mods + ".yaml");
  std::ofstream(file) << "rea:\n  model: " << REA_SOURCE_DIR << "/models/rea_1bjm.urdf\n"
                      << "  marker_set: markers.yaml\n  mods: '" << mods << "'\n"
                      << "  integrator: {type: rk4, substeps: 2}\n"
                      << "  solver: {max_iterations: " << iterations << ", progress: false}\n"
                      << "  cost: {parameter_deviation: " << parameter_deviation << "}\n"
                      << "  output: {dir: out_" << trial << "_" << mods << "}\n"
                      << "trial:\n  markers: " << trial << ".trc\n"
                      << "  forces: {mot: " << trial << "_grf.mot, external_loads: " << trial
                      << "_grf.xml}\n  window: {gait_cycle: right}\n";
  return file.string();
}

R::RunResult run(const std::string& config, R::RunConfig* cfg_out = nullptr) {
  const rea::config::ConfigNode root = rea::config::ConfigNode::load(config);
  R::RunConfig cfg = R::parseRunConfig(root["rea"]);
  if (cfg_out) *cfg_out = cfg;
  return R::runRea(cfg, rea::prep::parseTrialSpec(root["trial"]));
}

double rmsMm(const R::RunResult& r, const std::string& group) {
  return 1000.0 * rea::prep::groupStats(r.rea, group).rms;
}

/// RMS over a group's variables of (value − truth), for the initial and calibrated values.
std::pair<double, double> groupError(const R::RunResult& r, const Subject& s, R::VarGroup g) {
  std::vector<double> truth_flat(s.truth.size());
  s.truth.toVector(truth_flat.data());
  double a = 0, b = 0;
  int count = 0;
  for (size_t i = 0; i < r.variables.size(); ++i) {
    const R::DesignVariable& v = r.variables[i];
    if (v.group != g) continue;
    a += std::pow(v.initial - truth_flat[v.index], 2);
    b += std::pow(r.solution[i] - truth_flat[v.index], 2);
    ++count;
  }
  return {std::sqrt(a / count), std::sqrt(b / count)};
}

// Noise-free markers, started from the nominal model: below 0.1 mm, and the parameters the
// markers can observe much closer to the truth. The parameter-deviation weight is 1e-4 instead
// of the default 1e-3: with no noise to guard against, the pull toward the nominal values is
// what is left of the error (1e-3: 0.3 mm; README, the REA's solve). The default cap of 200
// iterations: from the converged warm start the whole-window solve needs about 100 (capped at
// 40 it stopped at 0.19 mm).
TEST(ReaSynthetic, EnhancedReaOnNoiseFreeMarkersReachesATenthOfAMillimetreAndRecoversParameters) {
  const Subject& s = subject();
  const R::RunResult r = run(configFor(s, "clean", "1234", 200, 5e-5));
  const R::RunResult original = run(configFor(s, "clean", "none", 30));
  std::cout << r.layout_summary << "iterations " << r.warm_start.iterations << " + " << r.solve.iterations
            << ", all-marker RMS " << rmsMm(r, "all") << " mm (original REA " << rmsMm(original, "all")
            << " mm, IK with the nominal model " << 1000 * rea::prep::groupStats(r.ik, "all").rms << " mm)\n";
  EXPECT_EQ(r.variables.size(), 793u);  // 1BJM: 58 + 580 + 9 + 146
  EXPECT_LT(rmsMm(r, "all"), 0.1);
  EXPECT_LT(r.rollout.max_residual_force, 1e-9);
  EXPECT_LT(r.rollout.max_residual_moment, 1e-9);
  for (R::VarGroup g : {R::VarGroup::Mass, R::VarGroup::Inertia, R::VarGroup::Com, R::VarGroup::JointPosition,
                        R::VarGroup::JointOrientation}) {
    const auto [initial, calibrated] = groupError(r, s, g);
    std::cout << R::groupName(g) << ": RMS error against the truth " << initial << " -> " << calibrated << "\n";
    EXPECT_LT(calibrated, initial) << R::groupName(g);
    // Masses and joint origins are seen best (through the root equations and the markers);
    // centres of mass and orientations partly (a hinge's rotation about its own axis, and any
    // rotation of a ball joint's origin, are a coordinate offset the curves absorb).
    if (g == R::VarGroup::Mass || g == R::VarGroup::JointPosition) {
      EXPECT_LT(calibrated, 0.6 * initial) << R::groupName(g);
    }
  }
}

TEST(ReaSynthetic, NoisyMarkersReachTheNoiseFloorAndBeatTheOriginalRea) {
  const Subject& s = subject();
  const R::RunResult enhanced = run(configFor(s, "noisy", "1234", 20));
  const R::RunResult original = run(configFor(s, "noisy", "none", 30));
  // 1 mm of noise per axis: the distance error of a perfect fit is about √3 mm, and fitting the
  // noise takes a little of it away; the IK of the nominal model is the comparison.
  const double floor_mm = std::sqrt(3.0);
  std::cout << "noisy: enhanced " << rmsMm(enhanced, "all") << " mm, original " << rmsMm(original, "all") << " mm, IK "
            << 1000 * rea::prep::groupStats(enhanced.ik, "all").rms << " mm\n";
  EXPECT_LT(rmsMm(enhanced, "all"), 1.1 * floor_mm);
  EXPECT_GT(rmsMm(enhanced, "all"), 0.8 * floor_mm);  // not fitting the noise itself
  for (const char* g : {"pelvis", "thigh", "shank", "foot", "arm", "trunk"})
    EXPECT_LT(rmsMm(enhanced, g), rmsMm(original, g)) << g;
}

// rea_calibrate with `trials:`: two noise-free trials (different speeds) calibrated together.
// One parameter set for both, each trial its own state, curves and gains; the joint solve
// lowers both trials' marker errors well below the nominal model's IK and moves the joint
// parameters toward the truth; the result set holds both trials and one model.
TEST(ReaSynthetic, TwoTrialsCalibratedTogetherShareOneParameterSet) {
  const Subject& s = subject();
  const fs::path file = s.dir / "two_trials.yaml";
  std::ofstream(file) << "rea:\n  model: " << REA_SOURCE_DIR << "/models/rea_1bjm.urdf\n"
                      << "  marker_set: markers.yaml\n  mods: '1234'\n"
                      << "  integrator: {type: rk4, substeps: 2}\n"
                      << "  solver: {max_iterations: 10, progress: false}\n"
                      << "  output: {dir: out_two_trials, name: joint}\n"
                      << "trials:\n";
  for (const char* t : {"clean", "clean_slow"})
    std::ofstream(file, std::ios::app) << "  - trial:\n      markers: " << t << ".trc\n      forces: {mot: " << t
                                       << "_grf.mot, external_loads: " << t
                                       << "_grf.xml}\n      window: {gait_cycle: right}\n";
  const rea::config::ConfigNode root = rea::config::ConfigNode::load(file.string());
  const R::RunConfig cfg = R::parseRunConfig(root["rea"]);
  std::vector<R::TrialInput> inputs;
  for (const rea::config::ConfigNode& e : root["trials"].elements())
    inputs.push_back({rea::prep::parseTrialSpec(e["trial"]), "", ""});
  const std::vector<R::RunResult> rs = R::runReaTrials(cfg, inputs);
  ASSERT_EQ(rs.size(), 2u);
  std::vector<double> a(rs[0].final_point.params.size()), b(a.size());
  rs[0].final_point.params.toVector(a.data());
  rs[1].final_point.params.toVector(b.data());
  EXPECT_EQ(a, b);
  EXPECT_NE(rs[0].final_point.q0, rs[1].final_point.q0);
  for (const R::RunResult& r : rs) {
    const double ik = 1000 * rea::prep::groupStats(r.ik, "all").rms;
    std::cout << r.trial_name << ": " << rmsMm(r, "all") << " mm (IK with the nominal model " << ik << " mm), "
              << r.solve.iterations << " joint iterations\n";
    EXPECT_LT(rmsMm(r, "all"), 0.5 * ik) << r.trial_name;
    EXPECT_LT(r.rollout.max_residual_force, 1e-9);
    EXPECT_LT(r.rollout.max_residual_moment, 1e-9);
  }
  for (R::VarGroup g : {R::VarGroup::JointPosition, R::VarGroup::JointOrientation}) {
    const auto [initial, calibrated] = groupError(rs[0], s, g);
    std::cout << R::groupName(g) << " (two trials): RMS error against the truth " << initial << " -> " << calibrated
              << "\n";
    EXPECT_LT(calibrated, initial) << R::groupName(g);
  }
  R::writeResults(cfg, rs, true);
  for (const char* f :
       {"summary.json", "joint_clean_summary.json", "joint_clean_slow_summary.json", "joint_clean_rea.mot",
        "joint_clean_slow_rea.mot", "joint_calibrated.urdf", "joint_parameters.csv"})
    EXPECT_TRUE(fs::exists(fs::path(cfg.output_dir) / f)) << f;
}

// The residual load the initial motion leaves (summary ik_residual_*, from the Eq. 3 curves
// fitted to it): with the true model and the true motion the ground reactions are consistent
// (rea_synth made them so), and what is left comes from the curve fit (its accelerations are
// worst at the window's ends and heel strikes); the nominal model's IK motion leaves the load
// that the parameter and IK errors imply (the 5 % mass errors: about 9 N). Medians over frames.
TEST(ReaSynthetic, InitialMotionResidualsAreSmallForTheTrueModelAndMotion) {
  const Subject& s = subject();
  const fs::path file = s.dir / "truth_residuals.yaml";
  std::ofstream(file) << "rea:\n  model: true_model.urdf\n  marker_set: markers.yaml\n"
                      << "  initial_motion: clean_truth.mot\n  mods: none\n"
                      << "  integrator: {type: rk4, substeps: 2}\n"
                      << "  solver: {max_iterations: 0, progress: false}\n"
                      << "  output: {dir: out_truth_residuals}\n"
                      << "trial:\n  markers: clean.trc\n"
                      << "  forces: {mot: clean_grf.mot, external_loads: clean_grf.xml}\n"
                      << "  window: {gait_cycle: right}\n";
  const R::RunResult truth = run(file.string());
  // The REA with the true model, tracking the truth's Eq. 3 curves, reproduces the markers
  // without a single iteration: the loads it integrates are the ones the motion needs.
  std::cout << "true model and motion, no iteration: marker RMS " << rmsMm(truth, "all") << " mm\n";
  EXPECT_LT(rmsMm(truth, "all"), 0.01);
  const R::RunResult nominal = run(configFor(s, "clean", "none", 0));
  auto median = [](const rea::io::Storage& st, int c) {
    Eigen::VectorXd v = st.data.middleCols(c, 3).rowwise().norm();
    std::sort(v.data(), v.data() + v.size());
    return v[v.size() / 2];
  };
  ASSERT_EQ(truth.initial_residuals.data.rows(), truth.trial.markers.numFrames());
  const double fT = median(truth.initial_residuals, 0), mT = median(truth.initial_residuals, 3);
  const double fN = median(nominal.initial_residuals, 0), mN = median(nominal.initial_residuals, 3);
  std::cout << "initial-motion residuals, median over frames: true model and motion " << fT << " N, " << mT
            << " N m; nominal model, IK motion " << fN << " N, " << mN << " N m\n";
  EXPECT_GT(fN, 1.0);
  EXPECT_GT(mN, 0.1);
  // The truth is an Eq. 3 curve: its fit is exact, and so is the balance of loads and motion.
  EXPECT_LT(fT, 1e-5);
  EXPECT_LT(mT, 1e-6);
}

TEST(ReaSynthetic, ResultSetIsWrittenWhole) {
  const Subject& s = subject();
  R::RunConfig cfg;
  const R::RunResult r = run(configFor(s, "noisy", "12", 5), &cfg);
  R::writeResults(cfg, r, true);
  for (const char* f :
       {"summary.json", "rea_rea.mot", "rea_rea_errors.csv", "rea_rea_markers.trc", "rea_residuals.sto",
        "rea_ik_residuals.sto", "rea_grf.sto", "rea_report.txt", "rea_calibrated.urdf", "rea_calibrated_markers.yaml",
        "rea_parameters.csv", "rea_joint_moments.sto", "rea_joint_moments_per_kg.sto", "rea_joint_powers.sto",
        "rea_ik_joint_moments.sto", "rea_ik_joint_moments_per_kg.sto", "rea_ik_joint_powers.sto"})
    EXPECT_TRUE(fs::exists(fs::path(cfg.output_dir) / f)) << f;
  // Without Mod 3 the summary names the fixed gain the loop ran with.
  std::ifstream summary(fs::path(cfg.output_dir) / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(summary);
  EXPECT_EQ(j.at("gains_kp"), nlohmann::json({{"all", 100.0}})) << j.at("gains_kp");
  // The files map names every file of the set, and each exists.
  for (const auto& [role, name] : j.at("files").items())
    EXPECT_TRUE(fs::exists(fs::path(cfg.output_dir) / name.get<std::string>())) << role << " " << name;
  // Joint moments and powers: OpenSim's column names; the root rows are the eliminated residual
  // (rounding), while plain inverse dynamics of the IK motion leaves a pelvis load; P = τ q̇.
  const rea::io::Storage tau = rea::io::readStorage((fs::path(cfg.output_dir) / "rea_joint_moments.sto").string());
  const rea::io::Storage power = rea::io::readStorage((fs::path(cfg.output_dir) / "rea_joint_powers.sto").string());
  const rea::io::Storage ik_tau =
      rea::io::readStorage((fs::path(cfg.output_dir) / "rea_ik_joint_moments.sto").string());
  ASSERT_GE(tau.columnIndex("knee_angle_r_moment"), 0);
  ASSERT_GE(tau.columnIndex("pelvis_ty_force"), 0);
  EXPECT_LT(j.at("joint_kinetics").at("root_rows_max").get<double>(), 1e-9);
  EXPECT_GT(j.at("joint_kinetics").at("ik_root_rows_max").get<double>(), 1.0);
  double root = 0.0, ik_root = 0.0;
  for (const char* c : {"pelvis_tx_force", "pelvis_ty_force", "pelvis_tz_force"}) {
    root = std::max(root, tau.column(c).cwiseAbs().maxCoeff());
    ik_root = std::max(ik_root, ik_tau.column(c).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(root, 1e-9);
  EXPECT_GT(ik_root, 1.0);
  const Eigen::VectorXd qd = r.rollout.v.col(0);  // reduced coordinate 0 is pelvis_tx (never coupled)
  const Eigen::VectorXd p = power.column("pelvis_tx_power"), t = tau.column("pelvis_tx_force");
  for (int f = 0; f < tau.numRows(); ++f) EXPECT_NEAR(p[f], t[f] * qd[f], 1e-9 * (1 + std::abs(p[f])));
  // The calibrated model loads back and carries the run's parameters.
  const rea::model::Model back = rea::model::loadUrdfFile((fs::path(cfg.output_dir) / "rea_calibrated.urdf").string());
  EXPECT_NEAR(back.totalMass(), r.model.totalMass(), 1e-9);
}

}  // namespace
