// The REA's synthetic subject, on generated data only: the true parameters stay within the
// Mod-4 bounds, the gait's analytic derivatives match finite differences, the ground reactions
// cancel the true model's root residual at every sample, and the files load back through the
// io readers and prep::loadTrial with the expected gait cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "rea/config/config.hpp"
#include "rea/dynamics/algorithms.hpp"
#include "rea/io/external_loads.hpp"
#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/trial/events.hpp"
#include "rea/synth/synthetic.hpp"
#include "rea/synth/synthetic_rea.hpp"
#include "rea/trial/trial.hpp"

namespace {

namespace fs = std::filesystem;
using namespace rea;

const std::string kModels = std::string(REA_SOURCE_DIR) + "/models/";
constexpr double kDeg = 3.14159265358979323846 / 180.0;
const Vec3<double> kGravity(0.0, -9.80665, 0.0);

struct Subject {
  model::Model nominal, truth;
  model::MarkerSet markers;
};

const Subject& subject() {
  static const Subject s = [] {
    Subject out;
    out.nominal = model::loadUrdfFile(kModels + "rea_1bjm.urdf");
    out.markers = prep::alignLandmarks(out.nominal, model::loadMarkerSet(kModels + "rea_1bjm_markers.yaml"));
    out.truth = out.nominal;
    out.truth.parameters = prep::perturbParameters(out.nominal);
    return out;
  }();
  return s;
}

const prep::ReaTrial& calibrationTrial() {
  static const prep::ReaTrial t = prep::generateReaTrial(subject().truth, subject().markers, {});
  return t;
}

TEST(SyntheticRea, GaitDerivativesMatchFiniteDifferences) {
  for (const char* file : {"rea_1bjm.urdf", "rea_2bjm_d.urdf"}) {
    SCOPED_TRACE(file);
    const model::Model m = model::loadUrdfFile(kModels + file);
    prep::SyntheticOptions o;
    o.period_s = 1.15;
    o.speed_m_s = 1.2;
    const double h = 1e-5;
    for (double t : {-0.05, 0.0, 0.137, 0.5, 0.83, 1.4}) {
      const prep::GaitState g = prep::gaitState(m, t, o, 0.9);
      EXPECT_EQ(g.q, prep::gaitPose(m, t, o, 0.9));
      const prep::GaitState a = prep::gaitState(m, t + h, o, 0.9), b = prep::gaitState(m, t - h, o, 0.9);
      const Eigen::VectorXd qd_fd = (a.q - b.q) / (2 * h), qdd_fd = (a.qd - b.qd) / (2 * h);
      EXPECT_LT((g.qd - qd_fd).cwiseAbs().maxCoeff(), 1e-6) << "t " << t;
      EXPECT_LT((g.qdd - qdd_fd).cwiseAbs().maxCoeff(), 1e-5) << "t " << t;
      EXPECT_GT(g.qdd.cwiseAbs().maxCoeff(), 1.0);  // a motion, not rest
    }
  }
}

TEST(SyntheticRea, GaitIsPeriodicOverOneCycle) {
  const model::Model& m = subject().nominal;
  prep::SyntheticOptions o;
  const prep::GaitState a = prep::gaitState(m, 0.0, o, 0.9), b = prep::gaitState(m, o.period_s, o, 0.9);
  const int tx = m.jointIndex("pelvis_tx");
  Eigen::VectorXd dq = b.q - a.q;
  EXPECT_NEAR(dq[tx], o.speed_m_s * o.period_s, 1e-12);
  dq[tx] = 0;
  EXPECT_LT(dq.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((b.qd - a.qd).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((b.qdd - a.qdd).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SyntheticRea, PerturbationStaysWithinBoundsAndIsDeterministic) {
  const model::Model& m = subject().nominal;
  const prep::PerturbationOptions o;
  const model::Parameters<double> p = prep::perturbParameters(m, o);
  double moved_mass = 0, moved_xyz = 0, moved_rpy = 0;
  for (int i = 0; i < m.nv(); ++i) {
    const auto &b0 = m.parameters.bodies[i], &b1 = p.bodies[i];
    if (b0.mass > 0) {
      EXPECT_LE(std::abs(b1.mass / b0.mass - 1), o.mass_frac);
      EXPECT_LE((b1.com - b0.com).cwiseAbs().maxCoeff(), o.com_m);
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(b1.inertia(k, k) / b0.inertia(k, k) - 1), o.inertia_frac);
      // Products unchanged, principal moments still those of a body (triangle inequality).
      EXPECT_EQ(b1.inertia(0, 1), b0.inertia(0, 1));
      const Eigen::Vector3d d = b1.inertia.diagonal();
      EXPECT_GE(d.sum(), 2 * d.maxCoeff()) << m.joints[i].child_link;
      moved_mass = std::max(moved_mass, std::abs(b1.mass / b0.mass - 1));
    } else {
      EXPECT_EQ(b1.mass, b0.mass);
      EXPECT_EQ(b1.com, b0.com);
    }
    const auto &j0 = m.parameters.joints[i], &j1 = p.joints[i];
    const bool listed = std::find(o.joints.begin(), o.joints.end(), m.joints[i].name) != o.joints.end();
    if (listed) {
      EXPECT_LE((j1.xyz - j0.xyz).cwiseAbs().maxCoeff(), o.joint_xyz_m);
      EXPECT_LE((j1.rpy - j0.rpy).cwiseAbs().maxCoeff(), o.joint_rpy_deg * kDeg + 1e-15);
      moved_xyz = std::max(moved_xyz, (j1.xyz - j0.xyz).cwiseAbs().maxCoeff());
      moved_rpy = std::max(moved_rpy, (j1.rpy - j0.rpy).cwiseAbs().maxCoeff());
    } else {
      EXPECT_EQ(j1.xyz, j0.xyz) << m.joints[i].name;
      EXPECT_EQ(j1.rpy, j0.rpy) << m.joints[i].name;
    }
  }
  // It perturbs for real: close to the bounds somewhere.
  EXPECT_GT(moved_mass, 0.5 * o.mass_frac);
  EXPECT_GT(moved_xyz, 0.5 * o.joint_xyz_m);
  EXPECT_GT(moved_rpy, 0.5 * o.joint_rpy_deg * kDeg);

  std::vector<double> x1(size_t(p.size())), x2(x1.size()), x3(x1.size());
  p.toVector(x1.data());
  prep::perturbParameters(m, o).toVector(x2.data());
  EXPECT_EQ(x1, x2);
  prep::PerturbationOptions other = o;
  other.seed += 1;
  prep::perturbParameters(m, other).toVector(x3.data());
  EXPECT_NE(x1, x3);
}

TEST(SyntheticRea, ContactScheduleSharesTheForceSmoothly) {
  const prep::ContactSchedule s;
  EXPECT_DOUBLE_EQ(prep::rightFootShare(0.0, s), s.strike_share);
  EXPECT_DOUBLE_EQ(prep::rightFootShare(0.3, s), 1.0);
  EXPECT_DOUBLE_EQ(prep::rightFootShare(0.5, s), 1.0 - s.strike_share);
  EXPECT_DOUBLE_EQ(prep::rightFootShare(0.8, s), 0.0);
  EXPECT_DOUBLE_EQ(prep::rightFootShare(1.3, s), 1.0);  // mod 1
  // Just before each toe-off the trailing foot still carries lift_share, dropped at once.
  EXPECT_NEAR(prep::rightFootShare(s.left_strike + s.double_support - 1e-9, s), s.lift_share, 1e-6);
  EXPECT_EQ(prep::rightFootShare(s.left_strike + s.double_support, s), 0.0);
  EXPECT_NEAR(prep::rightFootShare(s.double_support - 1e-9, s), 1.0 - s.lift_share, 1e-6);
  EXPECT_EQ(prep::rightFootShare(s.double_support, s), 1.0);
  // Continuous but at the heel strikes and toe-offs.
  for (double phi = 0.001; phi < 1.0; phi += 0.001) {
    if (std::abs(phi - s.left_strike) < 0.0015) continue;
    if (std::abs(phi - s.double_support) < 0.0015) continue;
    if (std::abs(phi - s.left_strike - s.double_support) < 0.0015) continue;
    EXPECT_LT(std::abs(prep::rightFootShare(phi, s) - prep::rightFootShare(phi - 0.001, s)), 0.02) << phi;
    const auto [right, left] = prep::footInStance(phi, s);
    const double share = prep::rightFootShare(phi, s);
    EXPECT_EQ(right, share > 0) << phi;
    EXPECT_EQ(left, share < 1) << phi;
  }
}

TEST(SyntheticRea, DistributedLoadsReproduceTheWrench) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 50; ++k) {
    Vec6<double> W;
    for (int i = 0; i < 6; ++i) W[i] = 100 * u(rng);
    W[4] = 700 + 100 * u(rng);
    const Vec3<double> nominal[2] = {Vec3<double>(u(rng), 0, u(rng)), Vec3<double>(u(rng), 0, u(rng))};
    const double alpha = 0.5 * (1 + u(rng));
    const prep::FootLoadSample s = prep::distributeGroundWrench(W, nominal, alpha);
    Vec3<double> force = Vec3<double>::Zero(), moment = Vec3<double>::Zero();
    for (int i = 0; i < 2; ++i) {
      force += s.force[i];
      moment += s.point[i].cross(s.force[i]) + s.torque[i];
      EXPECT_EQ(s.point[i].y(), 0.0);
      EXPECT_EQ(s.torque[i].x(), 0.0);
      EXPECT_EQ(s.torque[i].z(), 0.0);
    }
    EXPECT_LT((force - W.tail<3>()).norm(), 1e-10);
    EXPECT_LT((moment - W.head<3>()).norm(), 1e-10);
    EXPECT_NEAR(s.force[0].y(), alpha * W[4], 1e-10);
  }
  Vec6<double> down = Vec6<double>::Zero();
  down[4] = -1;
  const Vec3<double> nominal[2] = {Vec3<double>::Zero(), Vec3<double>::Zero()};
  EXPECT_THROW(prep::distributeGroundWrench(down, nominal, 0.5), std::domain_error);
}

/// max |A q̈ + b| of the root rows at force sample k, with the trial's loads applied (or none).
double rootResidual(const model::Model& m, const model::Parameters<double>& params, const prep::ReaTrial& t, int k,
                    double height, bool with_loads) {
  prep::SyntheticOptions motion;
  motion.period_s = t.period_s;
  const prep::GaitState g = prep::gaitState(m, t.loads.times[k] - t.heel_strike_s, motion, height);
  dynamics::Wrenches<double> w;
  for (const io::AppliedForce& f : t.loads.forces) {
    if (!with_loads) break;
    dynamics::ExternalWrench<double> e;
    e.body = m.link(f.body).body;
    e.force = f.force.col(k);
    e.point = f.point.col(k);
    e.moment = f.torque.col(k);
    w.push_back(e);
  }
  dynamics::Data<double> data(m);
  dynamics::rootRows(m, params, data, g.q, g.qd, kGravity, w);
  return (data.root_A * g.qdd + data.root_b).cwiseAbs().maxCoeff();
}

TEST(SyntheticRea, LoadsCancelTheTrueModelsRootResidualAtEverySample) {
  const Subject& s = subject();
  const prep::ReaTrial& t = calibrationTrial();
  ASSERT_EQ(t.loads.forces.size(), 2u);
  EXPECT_EQ(t.loads.forces[0].body, "calcn_r");
  EXPECT_EQ(t.loads.forces[1].body, "calcn_l");
  const double height = prep::standingPelvisHeight(s.truth, s.markers, prep::SyntheticOptions{});
  double worst = 0, smallest_unloaded = 1e300, smallest_nominal = 1e300;
  for (int k = 0; k < t.loads.numSamples(); ++k) {
    worst = std::max(worst, rootResidual(s.truth, s.truth.parameters, t, k, height, true));
    if (k % 50 != 0) continue;  // the two controls need only a few samples
    smallest_unloaded = std::min(smallest_unloaded, rootResidual(s.truth, s.truth.parameters, t, k, height, false));
    smallest_nominal = std::min(smallest_nominal, rootResidual(s.truth, s.nominal.parameters, t, k, height, true));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(t.max_root_residual, 1e-9);
  // Controls: without the loads the residual is about the body weight; with the nominal
  // parameters instead of the true ones it is not zero either (the REA has something to find).
  EXPECT_GT(smallest_unloaded, 100.0);
  EXPECT_GT(smallest_nominal, 1e-3);
  std::printf("largest COP offset %.1f mm, root residual %.2e (N, N m)\n", 1000 * t.max_cop_offset_m, worst);
}

TEST(SyntheticRea, ForcePlateMassIsTheTrueModelsMass) {
  const prep::ReaTrial& t = calibrationTrial();
  const io::GroundReactions& g = t.loads;
  double sum = 0;
  int n = 0;
  for (int k = 0; k < g.numSamples(); ++k) {
    const double time = g.times[k];
    if (time < t.heel_strike_s - 1e-9 || time >= t.heel_strike_s + t.period_s - 1e-9) continue;
    sum += g.forces[0].force(1, k) + g.forces[1].force(1, k);
    ++n;
  }
  ASSERT_EQ(n, 1100);
  const double plate_mass = sum / n / 9.80665;
  EXPECT_NEAR(plate_mass / subject().truth.totalMass(), 1.0, 0.005);
  std::printf("force-plate mass %.3f kg, true model %.3f kg\n", plate_mass, subject().truth.totalMass());
  EXPECT_GT(std::abs(subject().truth.totalMass() - subject().nominal.totalMass()), 0.05);
}

TEST(SyntheticRea, HeelStrikesAreCleanAndOnTheSchedule) {
  const prep::ReaTrial& t = calibrationTrial();
  const std::vector<prep::FootEvents> ev = prep::detectGaitEvents(t.loads);
  ASSERT_EQ(ev.size(), 2u);
  ASSERT_GE(ev[0].heelStrikes.size(), 2u);
  EXPECT_NEAR(ev[0].heelStrikes[0], t.heel_strike_s, 1e-9);
  EXPECT_NEAR(ev[0].heelStrikes[1], t.heel_strike_s + t.period_s, 1e-9);
  ASSERT_GE(ev[1].heelStrikes.size(), 1u);
  EXPECT_NEAR(ev[1].heelStrikes[0], t.heel_strike_s + 0.5 * t.period_s, 1.5e-3);
  // From the strike sample on, the striking foot carries well over the 20 N threshold.
  const int k = int(std::lround(t.heel_strike_s * 1000));
  EXPECT_EQ(t.loads.forces[0].force(1, k - 1), 0.0);
  EXPECT_GT(t.loads.forces[0].force(1, k), 60.0);
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SyntheticRea, FilesLoadBackAndGiveTheExpectedGaitCycle) {
  const Subject& s = subject();
  prep::ReaTrialOptions track;
  track.name = "walk_track";
  track.speed_m_s = 1.2;
  track.period_s = 1.15;
  track.seed = 2;
  const std::vector<prep::ReaTrial> trials = {calibrationTrial(), prep::generateReaTrial(s.truth, s.markers, track)};
  const fs::path dir = fs::path(REA_BINARY_DIR) / "test_synthetic_rea";
  fs::remove_all(dir);
  prep::writeReaSubject(s.nominal, s.truth.parameters, trials, dir.string());

  const model::Model back = model::loadUrdfFile((dir / "true_model.urdf").string());
  std::vector<double> xt(size_t(s.truth.parameters.size())), xb(xt.size());
  s.truth.parameters.toVector(xt.data());
  back.parameters.toVector(xb.data());
  for (size_t k = 0; k < xt.size(); ++k) EXPECT_NEAR(xt[k], xb[k], 1e-12 * std::max(1.0, std::abs(xt[k])));
  const std::string csv = readText((dir / "truth_parameters.csv").string());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 16 * s.nominal.nv());
  EXPECT_NE(csv.find("joint,knee_angle_r,x,"), std::string::npos);

  for (const prep::ReaTrial& t : trials) {
    SCOPED_TRACE(t.name);
    const std::string base = (dir / t.name).string();
    const io::MarkerTable trc = io::readTrc(base + ".trc");
    EXPECT_EQ(trc.numFrames(), t.markers.numFrames());
    EXPECT_EQ(trc.rate, 100.0);
    EXPECT_LT((trc.frames[10] - t.markers.frames[10]).cwiseAbs().maxCoeff(), 1e-8);
    const io::GroundReactions g = io::loadGroundReactions(base + "_grf.xml", base + "_grf.mot");
    ASSERT_EQ(g.forces.size(), 2u);
    EXPECT_EQ(g.onBody("calcn_r").name, "right");
    EXPECT_EQ(g.onBody("calcn_l").name, "left");
    ASSERT_EQ(g.numSamples(), t.loads.numSamples());
    for (int i = 0; i < 2; ++i) {
      EXPECT_LT((g.forces[i].force - t.loads.forces[i].force).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LT((g.forces[i].point - t.loads.forces[i].point).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((g.forces[i].torque - t.loads.forces[i].torque).cwiseAbs().maxCoeff(), 1e-9);
    }
    const io::Storage truth = io::readStorage(base + "_truth.mot");
    EXPECT_EQ(truth.labels, s.nominal.coordinateNames());
    EXPECT_TRUE(truth.inDegrees);

    // Through prep's trial reader, as the REA's configs will name these files.
    const std::string yaml = "trial:\n  markers: " + t.name + ".trc\n  forces: {mot: " + t.name +
                             "_grf.mot, external_loads: " + t.name + "_grf.xml}\n  window: {gait_cycle: right}\n";
    const prep::Trial trial = prep::loadTrial(config::ConfigNode::parse(yaml, "rea.yaml", dir.string())["trial"]);
    EXPECT_NEAR(trial.window.start, t.heel_strike_s, 1e-9) << trial.window.description;
    EXPECT_NEAR(trial.window.end, t.heel_strike_s + t.period_s, 1e-9) << trial.window.description;
    // The default conditioning (contact below 20 N masked) keeps every generated load, so the
    // loads the REA integrates are the ones the true model's motion needs.
    ASSERT_GT(trial.loads.numSamples(), 1000);
    double worst = 0.0;
    for (int k = 0; k < trial.loads.numSamples(); ++k) {
      const long j = std::lround(trial.loads.times[k] * 1000.0);
      ASSERT_NEAR(t.loads.times[j], trial.loads.times[k], 1e-9);
      for (int i = 0; i < 2; ++i) {
        const io::AppliedForce &a = trial.loads.forces[i], &b = t.loads.forces[i];
        const Vec3<double> ma = a.point.col(k).cross(a.force.col(k)) + a.torque.col(k);
        const Vec3<double> mb = b.point.col(j).cross(b.force.col(j)) + b.torque.col(j);
        worst =
            std::max({worst, (a.force.col(k) - b.force.col(j)).cwiseAbs().maxCoeff(), (ma - mb).cwiseAbs().maxCoeff()});
      }
    }
    EXPECT_LT(worst, 1e-7);
  }
}

}  // namespace
