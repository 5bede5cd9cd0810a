// The REA's derivatives and rollouts on a dynamically consistent synthetic trial of the 1BJM
// model (prep::generateReaTrial, ground reactions on both feet):
//  * rolloutRk4WithSensitivities's ∂q/∂p against central differences of rolloutRk4 (same
//    substeps) for sampled columns of every design-variable group of mods 1234, also with the
//    total mass held, and 2 threads against 1;
//  * ReaProblem::jacobian against central differences of residuals() (marker, periodicity and
//    parameter-deviation rows) and normalEquations against JᵀJ, Jᵀr;
//  * CVODES and RK4 rollouts giving the same markers under the loads;
//  * the REA with the true parameters, state and curves reproducing the true motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "rea/model/marker_set.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/synth/synthetic.hpp"
#include "rea/synth/synthetic_rea.hpp"
#include "rea/elim/curves.hpp"
#include "rea/elim/feedback.hpp"
#include "rea/elim/layout.hpp"
#include "rea/elim/problem.hpp"
#include "rea/elim/rollout.hpp"
#include "support/standing_rea.hpp"

namespace {

namespace R = rea::elim;
namespace prep = rea::prep;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kModels = std::string(REA_SOURCE_DIR) + "/models/";
constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// The synthetic subject: the nominal 1BJM model, its true (perturbed) parameters and a
/// noise-free walking trial of the true model.
struct Subject {
  rea::model::Model nominal, truth;
  rea::model::MarkerSet markers;
  prep::ReaTrialOptions options;
  prep::ReaTrial trial;
  double height = 0.0;  // standing pelvis height the gait is built on

  /// The true motion (reduced = full coordinates for 1BJM) at trial time t.
  prep::GaitState at(double t) const {
    prep::SyntheticOptions s;
    s.period_s = options.period_s;
    s.speed_m_s = options.speed_m_s;
    s.noise_mm = options.noise_mm;
    s.seed = options.seed;
    return prep::gaitState(truth, t - trial.heel_strike_s, s, height);
  }
};

const Subject& subject() {
  static const Subject s = [] {
    Subject out;
    out.nominal = rea::model::loadUrdfFile(kModels + "rea_1bjm.urdf");
    out.markers = prep::alignLandmarks(out.nominal, rea::model::loadMarkerSet(kModels + "rea_1bjm_markers.yaml"));
    out.truth = out.nominal;
    out.truth.parameters = prep::perturbParameters(out.nominal);
    out.options.noise_mm = 0.0;
    out.options.cycles = 1.1;
    out.trial = prep::generateReaTrial(out.truth, out.markers, out.options);
    prep::SyntheticOptions s;
    s.period_s = out.options.period_s;
    s.speed_m_s = out.options.speed_m_s;
    s.noise_mm = out.options.noise_mm;
    s.seed = out.options.seed;
    out.height = prep::standingPelvisHeight(out.truth, out.markers, s);
    return out;
  }();
  return s;
}

/// A window of the trial from its first heel strike: frame times from 0, measured markers,
/// the true coordinates at the frames.
struct Window {
  int first = 0, frames = 0;
  double t0 = 0.0;
  VectorXd times;
  MatrixXd q_true;
  rea::io::MarkerTable measured;
};

Window window(int frames) {
  const Subject& s = subject();
  Window w;
  w.frames = frames;
  w.first = int(std::lround(s.trial.heel_strike_s * s.options.marker_rate_hz));
  w.t0 = s.trial.markers.times[w.first];
  w.times = s.trial.markers.times.segment(w.first, frames).array() - w.t0;
  w.q_true.resize(frames, s.nominal.nv());
  for (int f = 0; f < frames; ++f) w.q_true.row(f) = s.at(s.trial.markers.times[w.first + f]).q.transpose();
  w.measured.names = s.trial.markers.names;
  w.measured.rate = s.trial.markers.rate;
  w.measured.times = s.trial.markers.times.segment(w.first, frames);
  w.measured.frames.assign(s.trial.markers.frames.begin() + w.first, s.trial.markers.frames.begin() + w.first + frames);
  return w;
}

std::vector<std::string> reducedNames(const R::ClosedLoopModel& cl) {
  std::vector<std::string> names;
  for (int i : cl.reduction.independent()) names.push_back(cl.model->joints[i].name);
  return names;
}

/// Curves fitted to the true motion of the window; initial state off the curves by a few
/// millimetres / degrees so the feedback works; the nominal model's parameters.
R::DesignPoint initialPoint(const R::ClosedLoopModel& cl, const Window& w) {
  R::DesignPoint pt;
  const double T = w.times[w.frames - 1];
  pt.curves = R::fitCurves(w.times, w.q_true, T);
  const int n = cl.n();
  pt.q0 = pt.curves.q0;
  pt.v0 = pt.curves.v0;
  for (int j = 0; j < n; ++j) {
    pt.q0[j] += (j < 3 ? 0.004 : 1.5 * kDeg) * std::sin(1.0 + 2.3 * j);
    pt.v0[j] += (j < 3 ? 0.02 : 0.1) * std::cos(0.5 + 1.7 * j);
  }
  pt.params = cl.model->parameters;
  return pt;
}

/// The design point of the sensitivity checks: gains spread over 60..150 and (Mod 4) the
/// parameters moved off their initial values by a fifth of their bounds, alternating in sign.
VectorXd designPoint(const R::DesignLayout& layout) {
  VectorXd p = layout.initialVector();
  for (int g = 0; g < layout.count(R::VarGroup::Gain); ++g) p[layout.offset(R::VarGroup::Gain) + g] = 60.0 + 10.0 * g;
  for (int k = 0; k < layout.paramCount(); ++k) {
    const R::DesignVariable& v = layout.variables()[layout.paramOffset() + k];
    p[layout.paramOffset() + k] += 0.2 * (k % 2 ? -1.0 : 1.0) * 0.5 * (v.upper - v.lower);
  }
  return p;
}

/// `count` columns spread over the group, first and last included.
std::vector<int> sampleColumns(const R::DesignLayout& layout, R::VarGroup g, int count) {
  std::vector<int> out;
  const int c = layout.count(g), o = layout.offset(g);
  if (c == 0) return out;
  for (int i = 0; i < count; ++i) {
    const int k = count == 1 ? 0 : int(std::lround(double(i) * (c - 1) / (count - 1)));
    if (out.empty() || out.back() != o + k) out.push_back(o + k);
  }
  return out;
}

/// The central-difference step of column c: 1e-4 of the variable's scale, but never so small
/// that the outputs move by less than 1e-7 (`column` the largest derivative of the outputs):
/// below that, rounding in the outputs (~1e-16) would reach 1e-9 of the derivative. The tiny
/// bodies (the tali: inertias ~2e-5 kg m^2, masses 0.06 kg) need the floor.
double fdStep(const R::DesignLayout& layout, int c, double column) {
  const R::DesignVariable& v = layout.variables()[c];
  return std::max(1e-4 * v.scale, 1e-7 / column);
}

/// Largest |∂q/∂p_c − central difference| over all frames and coordinates, relative to the
/// column's largest entry (which goes to `column_size`).
double fdColumnError(const R::ClosedLoopModel& cl, const R::DesignLayout& layout, const VectorXd& p,
                     const VectorXd& times, int substeps, const std::vector<MatrixXd>& Sq, int c, double* column_size) {
  double column = 0.0;
  for (const MatrixXd& S : Sq) column = std::max(column, S.col(c).cwiseAbs().maxCoeff());
  if (!(column > 0)) {
    *column_size = 0.0;
    return std::numeric_limits<double>::infinity();
  }
  const double h = fdStep(layout, c, column);
  VectorXd pp = p, pm = p;
  pp[c] += h;
  pm[c] -= h;
  R::DesignPoint a, b;
  layout.scatter(pp, a);
  layout.scatter(pm, b);
  const R::Rollout ra = R::rolloutRk4(cl, a, times, substeps);
  const R::Rollout rb = R::rolloutRk4(cl, b, times, substeps);
  double err = 0.0, size = 0.0;
  for (int f = 0; f < int(times.size()); ++f) {
    const VectorXd fd = (ra.q.row(f) - rb.q.row(f)).transpose() / (2.0 * h);
    err = std::max(err, (fd - Sq[f].col(c)).cwiseAbs().maxCoeff());
    size = std::max(size, Sq[f].col(c).cwiseAbs().maxCoeff());
  }
  *column_size = size;
  return size > 0 ? err / size : std::numeric_limits<double>::infinity();
}

struct Loop {
  Window w;
  R::ClosedLoopModel cl;
  R::DesignPoint initial;
  Loop(int frames)
      : w(window(frames)),
        cl(subject().nominal, R::GroundLoads::from(subject().trial.loads, subject().nominal, w.t0)),
        initial(initialPoint(cl, w)) {}
};

R::DesignLayout makeLayout(const Loop& s, const R::Mod4Options& mod4) {
  return R::DesignLayout(subject().nominal, s.cl.reduction, R::ModSwitches::parse("1234"),
                         R::paperGainGroups(reducedNames(s.cl)), R::GainOptions{}, mod4, s.initial);
}

/// FD check of sampled columns of every group (each must be present unless `every_group` is
/// false).
void checkGroups(const R::ClosedLoopModel& cl, const R::DesignLayout& layout, const VectorXd& p, const VectorXd& times,
                 int substeps, const std::vector<MatrixXd>& Sq, int per_group, const char* label,
                 bool every_group = true) {
  for (int g = 0; g < R::kVarGroups; ++g) {
    const R::VarGroup group = R::VarGroup(g);
    if (!every_group && layout.count(group) == 0) continue;
    const std::vector<int> cols = sampleColumns(layout, group, per_group);
    ASSERT_FALSE(cols.empty()) << "group " << R::groupName(group) << " is empty";
    double worst = 0.0, smallest = 1e300;
    for (int c : cols) {
      double size = 0.0;
      const double e = fdColumnError(cl, layout, p, times, substeps, Sq, c, &size);
      EXPECT_GT(size, 0.0) << layout.variables()[c].name;
      EXPECT_LT(e, 1e-6) << label << ": " << layout.variables()[c].name << " (|column| " << size << ")";
      worst = std::max(worst, e);
      smallest = std::min(smallest, size);
    }
    std::cout << label << " " << R::groupName(group) << ": " << cols.size() << " columns, worst relative FD difference "
              << worst << " (smallest column max " << smallest << ")\n";
  }
}

// Mods 1234 over a 0.2 s window (21 frames, 2 RK4 substeps): every group's sampled columns
// agree with central differences; the nominal rollout is rolloutRk4's; 2 threads give the
// 1-thread sensitivities.
// Mod 1's roles from marker names as labs write them: toe markers (weight 0 in the paper's
// calibration) in any case, shoulder markers of the trunk by acromion or shoulder names, head
// markers of the trunk by head, temple or Plug-in-Gait names.
TEST(MarkerWeights, RolesAreFoundWhateverTheLabsCase) {
  auto def = [](const char* name, const char* group) {
    rea::model::MarkerDef d;
    d.name = name;
    d.group = group;
    return d;
  };
  for (const char* toe : {"R.Toe.Tip", "RTOE", "l_toe", "LToe"})
    EXPECT_EQ(R::markerRole(def(toe, "foot")), "toe") << toe;
  for (const char* heel : {"R.Heel", "RHEE", "L.Midfoot.Lat"})
    EXPECT_EQ(R::markerRole(def(heel, "foot")), "hindfoot") << heel;
  for (const char* sho : {"R.Acromium", "RSHO", "L_Shoulder"})
    EXPECT_EQ(R::markerRole(def(sho, "trunk")), "shoulder") << sho;
  for (const char* head : {"R.Temple", "Top.Head", "LFHD", "RBHD", "THEAD", "vertex"})
    EXPECT_EQ(R::markerRole(def(head, "trunk")), "head") << head;
  for (const char* trunk : {"CLAV", "C7", "T10", "STRN", "XYPH", "RBAK"})
    EXPECT_EQ(R::markerRole(def(trunk, "trunk")), "trunk") << trunk;
  EXPECT_EQ(R::markerRole(def("RSHO", "arm")), "arm");  // only the trunk's are shoulders
  const R::MarkerWeighting w;
  EXPECT_EQ(w.weightOf(def("RTOE", "foot"), true), 0.0);
  EXPECT_EQ(w.weightOf(def("RHEE", "foot"), true), 100.0);
  EXPECT_EQ(w.weightOf(def("RSHO", "trunk"), true), 10.0);
  EXPECT_EQ(w.weightOf(def("LFHD", "trunk"), true), 3.0);
  EXPECT_EQ(w.weightOf(def("C7", "trunk"), true), 0.2);
  EXPECT_EQ(w.weightOf(def("RTOE", "foot"), false), 5.0);  // original REA: lower body 5
  EXPECT_EQ(w.weightOf(def("RSHO", "trunk"), false), 1.0);
}

TEST(ReaSensitivities, MatchCentralDifferencesForEveryGroup) {
  const Loop s(21);
  const R::DesignLayout layout = makeLayout(s, R::Mod4Options{});
  const VectorXd p = designPoint(layout);
  R::IntegratorOptions opt;
  opt.substeps = 2;
  opt.threads = 2;
  std::vector<MatrixXd> Sq;
  const R::Rollout r = R::rolloutRk4WithSensitivities(s.cl, layout, p, s.w.times, opt, Sq);
  ASSERT_EQ(int(Sq.size()), s.w.frames);
  ASSERT_EQ(Sq[0].rows(), s.cl.n());
  ASSERT_EQ(Sq[0].cols(), layout.size());
  R::DesignPoint point;
  layout.scatter(p, point);
  const R::Rollout plain = R::rolloutRk4(s.cl, point, s.w.times, opt.substeps);
  EXPECT_EQ(r.q, plain.q);
  EXPECT_EQ(r.v, plain.v);
  EXPECT_LT(r.max_residual_force, 1e-9);
  EXPECT_LT(r.max_residual_moment, 1e-9);
  // S_0 = [I | 0].
  const int n = s.cl.n();
  EXPECT_EQ(Sq[0].leftCols(n), MatrixXd::Identity(n, n));
  EXPECT_EQ(Sq[0].rightCols(layout.size() - n).cwiseAbs().maxCoeff(), 0.0);
  checkGroups(s.cl, layout, p, s.w.times, opt.substeps, Sq, 5, "mods 1234");

  opt.threads = 1;
  std::vector<MatrixXd> Sq1;
  R::rolloutRk4WithSensitivities(s.cl, layout, p, s.w.times, opt, Sq1);
  double diff = 0.0, size = 0.0;
  for (int f = 0; f < s.w.frames; ++f) {
    diff = std::max(diff, (Sq1[f] - Sq[f]).cwiseAbs().maxCoeff());
    size = std::max(size, Sq[f].cwiseAbs().maxCoeff());
  }
  std::cout << "sensitivities, 2 threads vs 1: max |difference| " << diff << " (max |S| " << size << ")\n";
  EXPECT_LE(diff, 1e-12 * size);
}

// 2BJM-D (the thoracic joints follow the lumbar ones through CoordinateReduction), standing on
// one foot under load: every state column — analytic whole-body force derivatives combined
// through the reduction — and sampled columns of the other groups agree with central
// differences.
TEST(ReaSensitivities, CoupledCoordinatesMatchCentralDifferences) {
  rea::test::Standing st(0.0, "rea_2bjm_d.urdf");
  ASSERT_LT(st.cl.n(), st.model.nv());
  // Start the ankles off their curves, so that their gain columns are not vanishingly small.
  for (const char* joint : {"ankle_angle_r", "ankle_angle_l", "subtalar_angle_r", "subtalar_angle_l"})
    st.point.q0[st.index(joint)] += 0.05;
  const R::DesignLayout layout(st.model, st.cl.reduction, R::ModSwitches::parse("1234"),
                               R::paperGainGroups(reducedNames(st.cl)), R::GainOptions{}, R::Mod4Options{}, st.point);
  const VectorXd p = designPoint(layout);
  R::IntegratorOptions opt;
  opt.substeps = 2;
  opt.threads = 2;
  const VectorXd times = st.times.head(21);
  std::vector<MatrixXd> Sq;
  R::rolloutRk4WithSensitivities(st.cl, layout, p, times, opt, Sq);
  checkGroups(st.cl, layout, p, times, opt.substeps, Sq, 2 * st.cl.n(), "2bjm-d");
}

// A root chain whose virtual links carry mass (no shipped model has one: the URDF loader makes
// them massless) leaves the analytic whole-body derivatives' assumption; the Jet path takes
// over for the state columns and still agrees with central differences.
TEST(ReaSensitivities, MassiveRootChainFallsBackToJets) {
  rea::test::Standing st;
  st.point.params.bodies[3].set(2.0, Eigen::Vector3d(0.02, 0.05, -0.01),
                                Eigen::Vector3d(0.02, 0.03, 0.01).asDiagonal());
  const R::DesignLayout layout(st.model, st.cl.reduction, R::ModSwitches::parse("0"),
                               R::paperGainGroups(reducedNames(st.cl)), R::GainOptions{}, R::Mod4Options{}, st.point);
  const VectorXd p = layout.initialVector();
  R::IntegratorOptions opt;
  opt.substeps = 2;
  const VectorXd times = st.times.head(21);
  std::vector<MatrixXd> Sq;
  R::rolloutRk4WithSensitivities(st.cl, layout, p, times, opt, Sq);
  checkGroups(st.cl, layout, p, times, opt.substeps, Sq, 2 * st.cl.n(), "massive root chain", false);
}

// With the total mass held (masses rescaled to M / Σm), the mass columns are differentiated
// through the rescaling: central differences agree, and scaling every mass together changes
// nothing, so Σ_i m_i ∂q/∂m_i = 0.
TEST(ReaSensitivities, HoldTotalMassColumnsMatchCentralDifferences) {
  const Loop s(21);
  R::Mod4Options mod4;
  mod4.hold_total_mass = true;
  const R::DesignLayout layout = makeLayout(s, mod4);
  const VectorXd p = designPoint(layout);
  R::DesignPoint point;
  layout.scatter(p, point);
  double total = 0.0, moved = 0.0;
  for (int b = 0; b < subject().nominal.nv(); ++b) {
    total += point.params.bodies[b].mass;
    moved = std::max(moved, std::abs(point.params.bodies[b].mass - s.initial.params.bodies[b].mass));
  }
  EXPECT_NEAR(total, subject().nominal.totalMass(), 1e-12 * total);
  EXPECT_GT(moved, 0.01);  // the ratios did change
  R::IntegratorOptions opt;
  opt.substeps = 2;
  std::vector<MatrixXd> Sq;
  R::rolloutRk4WithSensitivities(s.cl, layout, p, s.w.times, opt, Sq);
  checkGroups(s.cl, layout, p, s.w.times, opt.substeps, Sq, 3, "hold total mass");
  const int om = layout.offset(R::VarGroup::Mass), nm = layout.count(R::VarGroup::Mass);
  double sum_max = 0.0, abs_max = 0.0;
  for (int f = 0; f < s.w.frames; ++f) {
    VectorXd sum = VectorXd::Zero(s.cl.n()), mag = VectorXd::Zero(s.cl.n());
    for (int k = 0; k < nm; ++k) {
      sum += p[om + k] * Sq[f].col(om + k);
      mag += (p[om + k] * Sq[f].col(om + k)).cwiseAbs();
    }
    sum_max = std::max(sum_max, sum.cwiseAbs().maxCoeff());
    abs_max = std::max(abs_max, mag.maxCoeff());
  }
  std::cout << "hold total mass: |Σ m_i ∂q/∂m_i| " << sum_max << " vs Σ |m_i ∂q/∂m_i| " << abs_max << "\n";
  EXPECT_GT(abs_max, 1e-6);
  EXPECT_LT(sum_max, 1e-10 * abs_max);
}

/// The markers of a problem with every marker the trial has, weights of Mod 1.
std::vector<R::TrackedMarker> markersOf(const Window& w) {
  return R::bindMarkers(subject().nominal, subject().markers, w.measured.names, R::MarkerWeighting{}, true).markers;
}

// ReaProblem over a 0.3 s window: the Jacobian against central differences of the residuals
// (markers measured from the true motion of the true model, so they differ from the
// simulation; one marker missing in one frame; periodicity rows active where a rotation moves
// more than 5°; parameter-deviation rows at a point off the initial parameters), and the
// normal equations against JᵀJ and Jᵀr.
TEST(ReaProblem, JacobianMatchesCentralDifferencesAndNormalEquations) {
  Loop s(31);
  const int missing_frame = 7, missing_marker = 0;
  s.w.measured.frames[missing_frame].col(missing_marker).setConstant(std::numeric_limits<double>::quiet_NaN());
  const R::DesignLayout layout = makeLayout(s, R::Mod4Options{});
  const VectorXd p = designPoint(layout);
  R::IntegratorOptions opt;
  opt.substeps = 2;
  R::CostWeights weights;
  weights.joint_limits = 0.0;  // their rows: ReaProblem.JointLimitRowsMatchCentralDifferences
  const R::ReaProblem problem(s.cl, layout, markersOf(s.w), s.w.measured, s.w.times, opt, weights);
  VectorXd r, r_plain;
  MatrixXd J;
  const R::Rollout ro = problem.jacobian(p, r, J);
  problem.residuals(p, r_plain);
  ASSERT_EQ(r.size(), problem.numResiduals());
  ASSERT_EQ(J.rows(), problem.numResiduals());
  ASSERT_EQ(J.cols(), layout.size());
  EXPECT_LT((r - r_plain).cwiseAbs().maxCoeff(), 1e-14);

  // The row blocks are all there and non-trivial.
  const int rows_m = problem.numMarkerResiduals();
  const int rows_par = layout.paramCount(), rows_gain = layout.count(R::VarGroup::Gain);
  const int rows_per = problem.numResiduals() - rows_m - rows_par - rows_gain;
  const int rows_tail = rows_per + rows_par + rows_gain;  // each row's Jacobian known in closed form
  ASSERT_GT(rows_per, 0);
  ASSERT_GT(weights.gain_deviation, 0.0);
  int active = 0;
  double nearest_kink = 1e300;
  for (int i = 0; i < rows_per; ++i) active += r[rows_m + i] != 0.0;
  for (int j = 3; j < s.cl.n(); ++j)
    nearest_kink = std::min(
        nearest_kink, std::abs(std::abs(ro.q(s.w.frames - 1, j) - ro.q(0, j)) - weights.periodicity_tolerance_rad));
  std::cout << "problem: " << problem.numResiduals() << " residuals (" << rows_m << " marker, " << rows_per
            << " periodicity, " << active << " active, " << rows_par << " parameter, " << rows_gain << " gain), |r| "
            << r.norm() << "; nearest |d| to the 5° kink " << nearest_kink << " rad\n";
  EXPECT_GT(active, 0);
  EXPECT_LT(active, rows_per);
  EXPECT_GT(nearest_kink, 1e-4);  // the differences below do not cross a kink
  EXPECT_GT(r.segment(rows_m + rows_per, rows_par).cwiseAbs().minCoeff(), 0.0);
  EXPECT_GT(r.tail(rows_gain).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(r.head(rows_m).cwiseAbs().maxCoeff(), 1e-3);
  // The missing marker's rows are zero (if it is tracked).
  int tracked_before = 0;
  bool tracked = false;
  for (const R::TrackedMarker& m : problem.markers())
    if (m.weight > 0) {
      if (m.column == missing_marker)
        tracked = true;
      else if (!tracked)
        ++tracked_before;
    }
  ASSERT_TRUE(tracked);
  const int per_frame = rows_m / s.w.frames;
  const int missing_row = per_frame * missing_frame + 3 * tracked_before;
  EXPECT_EQ(r.segment<3>(missing_row).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(J.middleRows(missing_row, 3).cwiseAbs().maxCoeff(), 0.0);

  // Central differences of residuals(), sampled columns of every group.
  for (int g = 0; g < R::kVarGroups; ++g) {
    double worst = 0.0;
    const std::vector<int> cols = sampleColumns(layout, R::VarGroup(g), 3);
    for (int c : cols) {
      const double size = J.col(c).cwiseAbs().maxCoeff();
      ASSERT_GT(size, 0.0) << layout.variables()[c].name;
      const double h = fdStep(layout, c, size);
      VectorXd pp = p, pm = p, rp, rm;
      pp[c] += h;
      pm[c] -= h;
      problem.residuals(pp, rp);
      problem.residuals(pm, rm);
      const VectorXd fd = (rp - rm) / (2 * h);
      const double e = (fd - J.col(c)).cwiseAbs().maxCoeff() / size;
      EXPECT_LT(e, 1e-6) << layout.variables()[c].name;
      // Periodicity and deviation rows on their own.
      const double e_tail = (fd - J.col(c)).tail(rows_tail).cwiseAbs().maxCoeff() /
                            std::max(1e-300, J.col(c).tail(rows_tail).cwiseAbs().maxCoeff());
      if (J.col(c).tail(rows_tail).cwiseAbs().maxCoeff() > 0) {
        EXPECT_LT(e_tail, 1e-6) << layout.variables()[c].name;
      }
      worst = std::max(worst, e);
    }
    std::cout << "jacobian " << R::groupName(R::VarGroup(g)) << ": worst relative FD difference " << worst << "\n";
  }

  // H = JᵀJ, g = Jᵀr, entry by entry relative to √(H_ii H_jj) and √H_ii |r|.
  VectorXd rn, gn;
  MatrixXd H;
  problem.normalEquations(p, rn, H, gn);
  EXPECT_LT((rn - r).cwiseAbs().maxCoeff(), 1e-14);
  const MatrixXd JtJ = J.transpose() * J;
  const VectorXd Jtr = J.transpose() * r;
  double worst_h = 0.0, worst_g = 0.0;
  const int N = layout.size();
  for (int j = 0; j < N; ++j) {
    const double gj = std::sqrt(JtJ(j, j)) * r.norm();
    worst_g = std::max(worst_g, std::abs(gn[j] - Jtr[j]) / gj);
    for (int i = 0; i < N; ++i)
      worst_h = std::max(worst_h, std::abs(H(i, j) - JtJ(i, j)) / std::sqrt(JtJ(i, i) * JtJ(j, j)));
  }
  std::cout << "normal equations: max |H − JᵀJ| / √(H_ii H_jj) " << worst_h << ", max |g − Jᵀr| / (√H_ii |r|) "
            << worst_g << "\n";
  EXPECT_LT(worst_h, 1e-9);
  EXPECT_LT(worst_g, 1e-9);
  EXPECT_EQ(H, H.transpose());
}

// Two windows of different length on the same model, sharing the Mod 4 parameters: the joint
// problem's residuals are the trials' stacked, its H and g equal JᵀJ and Jᵀr of the trials'
// Jacobians with their columns scattered into the joint vector (own variables per trial, one
// parameter block), and a trial with other Mod 4 bounds is refused.
TEST(SharedParameterProblem, NormalEquationsAreTheTrialsJacobiansScatteredAndStacked) {
  Loop a(11), b(16);
  const R::DesignLayout la = makeLayout(a, R::Mod4Options{}), lb = makeLayout(b, R::Mod4Options{});
  R::IntegratorOptions opt;
  opt.substeps = 2;
  const R::CostWeights weights;
  const R::ReaProblem pa(a.cl, la, markersOf(a.w), a.w.measured, a.w.times, opt, weights);
  const R::ReaProblem pb(b.cl, lb, markersOf(b.w), b.w.measured, b.w.times, opt, weights);
  const R::SharedParameterProblem joint({&pa, &pb});
  const int P = la.paramCount();
  ASSERT_EQ(P, lb.paramCount());
  ASSERT_EQ(joint.size(), la.size() + lb.size() - P);
  VectorXd xa = designPoint(la), xb = designPoint(lb);
  xb.head(lb.paramOffset()) *= 1.01;  // the trials' own variables differ, the parameters not
  const VectorXd p = joint.jointVector({xa, xb});
  EXPECT_EQ(joint.trialVector(0, p), xa);
  EXPECT_EQ(joint.trialVector(1, p), xb);

  VectorXd ra, rb, r, rn, g;
  MatrixXd Ja, Jb, H;
  pa.jacobian(xa, ra, Ja);
  pb.jacobian(xb, rb, Jb);
  joint.residuals(p, r);
  joint.normalEquations(p, rn, H, g);
  ASSERT_EQ(r.size(), ra.size() + rb.size());
  EXPECT_EQ(r.head(ra.size()), ra);
  EXPECT_EQ(r.tail(rb.size()), rb);
  EXPECT_LT((rn - r).cwiseAbs().maxCoeff(), 1e-14);
  MatrixXd J = MatrixXd::Zero(r.size(), joint.size());
  const int own_a = la.paramOffset(), own_b = lb.paramOffset();
  J.topLeftCorner(ra.size(), own_a) = Ja.leftCols(own_a);
  J.block(ra.size(), own_a, rb.size(), own_b) = Jb.leftCols(own_b);
  J.topRightCorner(ra.size(), P) = Ja.rightCols(P);
  J.bottomRightCorner(rb.size(), P) = Jb.rightCols(P);
  const MatrixXd JtJ = J.transpose() * J;
  const VectorXd Jtr = J.transpose() * r;
  double worst_h = 0.0, worst_g = 0.0;
  for (int j = 0; j < joint.size(); ++j) {
    ASSERT_GT(JtJ(j, j), 0.0) << joint.variables()[j].name;
    worst_g = std::max(worst_g, std::abs(g[j] - Jtr[j]) / (std::sqrt(JtJ(j, j)) * r.norm()));
    for (int i = 0; i < joint.size(); ++i)
      worst_h = std::max(worst_h, std::abs(H(i, j) - JtJ(i, j)) / std::sqrt(JtJ(i, i) * JtJ(j, j)));
  }
  std::cout << "shared parameters: " << joint.size() << " joint variables (" << P
            << " shared), max |H − JᵀJ| / √(H_ii H_jj) " << worst_h << ", max |g − Jᵀr| " << worst_g << "\n";
  EXPECT_LT(worst_h, 1e-9);
  EXPECT_LT(worst_g, 1e-9);
  // The trials' coupling is only through the parameters: no own-own block across trials.
  EXPECT_EQ(H.block(0, own_a, own_a, own_b).cwiseAbs().maxCoeff(), 0.0);
  // Trial 2 with other COM bounds does not share trial 1's parameters.
  R::Mod4Options other;
  other.com_m = 0.003;
  const R::DesignLayout lc = makeLayout(b, other);
  const R::ReaProblem pc(b.cl, lc, markersOf(b.w), b.w.measured, b.w.times, opt, weights);
  EXPECT_THROW(R::SharedParameterProblem({&pa, &pc}), std::invalid_argument);
}

/// The largest marker distance (m) between two sets of model markers.
double markerDistance(const std::vector<Eigen::Matrix3Xd>& a, const std::vector<Eigen::Matrix3Xd>& b) {
  double d = 0.0;
  for (size_t f = 0; f < a.size(); ++f) d = std::max(d, (a[f] - b[f]).colwise().norm().maxCoeff());
  return d;
}

// One gait cycle (1.1 s, 111 frames) with the trial's loads, true parameters, initial state
// off the curves: CVODES (rtol 1e-10) and RK4 (4 substeps) give the same markers. (Fails while
// GroundLoads::at interpolates force and point separately: CVODES sees the spurious moment of
// the left heel strike, RK4 at 4 substeps does not; ReaGroundLoads.MomentBetweenSamples...)
TEST(ReaRollout, CvodesAndRk4AgreeUnderLoads) {
  const Subject& sub = subject();
  const Loop s(111);
  R::DesignPoint pt = s.initial;
  pt.params = sub.truth.parameters;
  pt.kp = VectorXd::Constant(s.cl.n(), 100.0);
  pt.kv = VectorXd::Constant(s.cl.n(), 20.0);
  const R::DesignLayout layout(sub.nominal, s.cl.reduction, R::ModSwitches::parse("none"),
                               R::paperGainGroups(reducedNames(s.cl)), R::GainOptions{}, R::Mod4Options{}, pt);
  R::IntegratorOptions cv;
  cv.kind = R::Integrator::Cvodes;
  cv.rtol = 1e-10;
  cv.atol = 1e-12;
  const R::ReaProblem problem(s.cl, layout, markersOf(s.w), s.w.measured, s.w.times, cv, R::CostWeights{});
  const R::Rollout a = R::rolloutCvodes(s.cl, pt, s.w.times, cv);
  const R::Rollout b = R::rolloutRk4(s.cl, pt, s.w.times, 4);
  const double d = markerDistance(problem.modelMarkers(a, pt.params), problem.modelMarkers(b, pt.params));
  std::cout << "CVODES vs RK4(4) over one cycle: max marker distance " << d * 1e3 << " mm, max |Δq| "
            << (a.q - b.q).cwiseAbs().maxCoeff() << "; residual max CVODES " << a.max_residual_force << " N "
            << a.max_residual_moment << " N m, RK4 " << b.max_residual_force << " N " << b.max_residual_moment
            << " N m\n";
  EXPECT_LT(d, 1e-6);  // well below 0.01 mm
  for (const R::Rollout* x : {&a, &b}) {
    EXPECT_LT(x->max_residual_force, 1e-9);
    EXPECT_LT(x->max_residual_moment, 1e-9);
  }
  // The loop is not at rest: the pelvis moves forward about 1.4 m.
  EXPECT_GT(a.q(110, 0) - a.q(0, 0), 1.2);
}

/// Pelvis residual moments about the centre of mass (frames x 3) that a motion leaves.
MatrixXd residualMomentsAboutCom(const R::ClosedLoopModel& cl, const R::DesignPoint& pt, const VectorXd& times) {
  return R::motionResidualsAboutCom(cl, pt.curves, pt.params, times).rightCols(3);
}

/// The true parameters and the curves fitted to the true motion of the consistent trial.
R::DesignPoint trueMotion(const Loop& s) {
  R::DesignPoint pt;
  pt.curves = R::fitCurves(s.w.times, s.w.q_true, s.w.times[s.w.frames - 1]);
  pt.params = subject().truth.parameters;
  return pt;
}

// rea.load_registration on the consistent synthetic trial: with its loads moved by a known
// centre-of-pressure offset and a load-proportional yaw moment, the registration computed from
// the true motion's mean residual moments undoes exactly that change (the system is linear and
// the forces are unchanged), and the registered loads leave no mean moment.
TEST(ReaLoadRegistration, UndoesAKnownOffsetOnTheConsistentTrial) {
  const Subject& sub = subject();
  const Loop s(111);
  const R::DesignPoint pt = trueMotion(s);
  const double W = sub.truth.totalMass() * s.cl.gravity.norm();
  const R::LoadRegistration shift =
      R::LoadRegistration::uniform(s.cl.loads, Eigen::Vector3d(0.008, 0.0, -0.012), 2.0, W);
  const R::ClosedLoopModel moved(sub.nominal, R::registeredLoads(s.cl.loads, shift));
  const MatrixXd M0 = residualMomentsAboutCom(s.cl, pt, s.w.times);
  const MatrixXd M1 = residualMomentsAboutCom(moved, pt, s.w.times);
  const R::LoadRegistration r0 = R::registrationFromMeanResiduals(s.cl.loads, s.w.times, M0, W);
  const R::LoadRegistration r1 = R::registrationFromMeanResiduals(moved.loads, s.w.times, M1, W);
  ASSERT_EQ(r1.tracks.size(), s.cl.loads.tracks.size());
  const R::TrackRegistration &g0 = r0.tracks[0], &g1 = r1.tracks[0], &gs = shift.tracks[0];
  std::cout << "registration: consistent trial cop " << 1e3 * g0.cop_offset.transpose() << " mm, yaw "
            << g0.yaw_moment_at_weight << " N m; moved trial cop " << 1e3 * g1.cop_offset.transpose() << " mm, yaw "
            << g1.yaw_moment_at_weight << " N m; mean moment moved " << M1.colwise().mean() << " N m\n";
  // The consistent trial needs (almost) none; the moved one the imposed change undone.
  EXPECT_LT(g0.cop_offset.norm(), 1e-3);
  EXPECT_LT(std::abs(g0.yaw_moment_at_weight), 0.05);
  EXPECT_LT((g1.cop_offset - g0.cop_offset + gs.cop_offset).norm(), 1e-9);
  EXPECT_NEAR(g1.yaw_moment_at_weight - g0.yaw_moment_at_weight, -gs.yaw_moment_at_weight, 1e-7);
  for (const R::TrackRegistration& g : r1.tracks) {  // mean_residuals: the same for every track
    EXPECT_EQ(g.cop_offset, g1.cop_offset);
    EXPECT_EQ(g.yaw_moment_at_weight, g1.yaw_moment_at_weight);
  }
  EXPECT_GT(M1.colwise().mean().norm(), 5.0);  // the change is visible in the residuals
  const R::ClosedLoopModel registered(sub.nominal, R::registeredLoads(moved.loads, r1));
  const MatrixXd M2 = residualMomentsAboutCom(registered, pt, s.w.times);
  EXPECT_LT(M2.colwise().mean().norm(), 1e-9 * std::max(1.0, M1.cwiseAbs().maxCoeff()));
}

// rea.load_registration: least_squares on the consistent synthetic trial: each foot's loads moved
// by its own offset and yaw moment (which no single registration can undo), the per-track
// registration from the true motion's residual series recovers each foot's change (the series
// is linear in the registration, and with double support the feet's loads are independent
// columns), leaves the residual series as it was before the move and keeps the mean equations;
// mean_residuals on the same series leaves a residual that least_squares removes.
TEST(ReaLoadRegistration, LeastSquaresUndoesADifferentOffsetPerFoot) {
  const Subject& sub = subject();
  const Loop s(111);
  const R::DesignPoint pt = trueMotion(s);
  const double W = sub.truth.totalMass() * s.cl.gravity.norm();
  ASSERT_EQ(s.cl.loads.tracks.size(), 2u);
  R::LoadRegistration shift;
  shift.weight_N = W;
  shift.tracks = {{Eigen::Vector3d(0.012, 0.0, -0.006), 1.5, "right"},
                  {Eigen::Vector3d(-0.004, 0.0, 0.015), -3.0, "left"}};
  const R::ClosedLoopModel moved(sub.nominal, R::registeredLoads(s.cl.loads, shift));
  const MatrixXd M0 = residualMomentsAboutCom(s.cl, pt, s.w.times);
  const MatrixXd M1 = residualMomentsAboutCom(moved, pt, s.w.times);
  const R::LoadRegistration r0 = R::registrationFromResidualSeries(s.cl.loads, s.w.times, M0, W);
  const R::LoadRegistration r1 = R::registrationFromResidualSeries(moved.loads, s.w.times, M1, W);
  ASSERT_EQ(r1.tracks.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const R::TrackRegistration &g0 = r0.tracks[k], &g1 = r1.tracks[k], &gs = shift.tracks[k];
    std::cout << "least squares, " << g1.load << ": cop " << 1e3 * g1.cop_offset.transpose() << " mm, yaw "
              << g1.yaw_moment_at_weight << " N m\n";
    EXPECT_LT(g0.cop_offset.norm(), 1e-3) << k;
    EXPECT_LT((g1.cop_offset - g0.cop_offset + gs.cop_offset).norm(), 1e-9) << k;
    EXPECT_NEAR(g1.yaw_moment_at_weight - g0.yaw_moment_at_weight, -gs.yaw_moment_at_weight, 1e-7) << k;
  }
  const auto rms = [](const MatrixXd& M) { return std::sqrt(M.rowwise().squaredNorm().mean()); };
  const MatrixXd M2 =
      residualMomentsAboutCom(R::ClosedLoopModel(sub.nominal, R::registeredLoads(moved.loads, r1)), pt, s.w.times);
  const MatrixXd M3 = residualMomentsAboutCom(
      R::ClosedLoopModel(sub.nominal, R::registeredLoads(moved.loads, R::registrationFromMeanResiduals(
                                                                          moved.loads, s.w.times, M1, W))),
      pt, s.w.times);
  std::cout << "residual moment RMS: consistent " << rms(M0) << ", moved " << rms(M1) << ", mean_residuals " << rms(M3)
            << ", least_squares " << rms(M2) << " N m\n";
  EXPECT_GT(rms(M1), 5.0);
  EXPECT_GT(rms(M3), 1.0);  // one registration for both feet cannot undo two
  EXPECT_LT(rms(M2), rms(M0) + 1e-6);
  EXPECT_LT(M2.colwise().mean().norm(), 1e-9 * std::max(1.0, M1.cwiseAbs().maxCoeff()));
}

// rea.load_registration.tilt on the consistent synthetic trial: each foot's forces tilted by its
// own horizontal force in proportion to its vertical load (a plate leaning against the cameras'
// vertical), the per-track tilt fitted to the true motion's residual forces recovers each foot's
// tilt (the residual force is linear in it; double support separates the feet), the registered
// loads leave the mean horizontal residual force at zero and its series as before the tilt; one
// tilt for both feet keeps the mean at zero but cannot undo two.
TEST(ReaLoadRegistration, TiltUndoesADifferentLeanPerFoot) {
  const Subject& sub = subject();
  const Loop s(111);
  const R::DesignPoint pt = trueMotion(s);
  const double W = sub.truth.totalMass() * s.cl.gravity.norm();
  ASSERT_EQ(s.cl.loads.tracks.size(), 2u);
  R::LoadRegistration lean = R::LoadRegistration::uniform(s.cl.loads, Eigen::Vector3d::Zero(), 0.0, W);
  lean.tracks[0].force_at_weight = Eigen::Vector3d(14.0, 0.0, -5.0);
  lean.tracks[1].force_at_weight = Eigen::Vector3d(-6.0, 0.0, 9.0);
  const R::ClosedLoopModel moved(sub.nominal, R::registeredLoads(s.cl.loads, lean));
  const auto forces = [&](const R::ClosedLoopModel& cl) {
    return MatrixXd(R::motionResidualsAboutCom(cl, pt.curves, pt.params, s.w.times).leftCols(3));
  };
  const MatrixXd F0 = forces(s.cl), F1 = forces(moved);
  const R::LoadRegistration t0 = R::tiltFromResiduals(s.cl.loads, s.w.times, F0, W, true);
  const R::LoadRegistration t1 = R::tiltFromResiduals(moved.loads, s.w.times, F1, W, true);
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d undone = t1.tracks[k].force_at_weight - t0.tracks[k].force_at_weight;
    std::cout << "tilt, track " << k << ": fitted " << t1.tracks[k].force_at_weight.transpose() << " N at weight ("
              << t1.tracks[k].tiltDeg(W) << " deg), consistent trial " << t0.tracks[k].force_at_weight.transpose()
              << "\n";
    EXPECT_LT(t0.tracks[k].force_at_weight.norm(), 0.5) << k;
    EXPECT_LT((undone + lean.tracks[k].force_at_weight).norm(), 1e-6) << k;
  }
  const auto horizontal = [](const MatrixXd& F) {
    return std::sqrt((F.col(0).squaredNorm() + F.col(2).squaredNorm()) / double(F.rows()));
  };
  const MatrixXd F2 = forces(R::ClosedLoopModel(sub.nominal, R::registeredLoads(moved.loads, t1)));
  const MatrixXd F3 = forces(R::ClosedLoopModel(
      sub.nominal, R::registeredLoads(moved.loads, R::tiltFromResiduals(moved.loads, s.w.times, F1, W, false))));
  std::cout << "horizontal residual force RMS: consistent " << horizontal(F0) << ", leaning " << horizontal(F1)
            << ", one tilt " << horizontal(F3) << ", per track " << horizontal(F2) << " N\n";
  EXPECT_GT(std::abs(F1.col(0).mean()), 3.0);  // the lean is visible in the mean
  for (int axis : {0, 2}) {
    EXPECT_LT(std::abs(F2.col(axis).mean()), 1e-9);
    EXPECT_LT(std::abs(F3.col(axis).mean()), 1e-9);
  }
  EXPECT_LT(horizontal(F2), horizontal(F0) + 1e-6);
  EXPECT_GT(horizontal(F3), horizontal(F2) + 1.0);
}

// The key check of the whole loop: with the true parameters, the true initial state and curves
// fitted to the true motion, the REA reproduces the true motion of the consistent trial.
TEST(ReaRollout, TrueParametersReproduceTheTrueMotion) {
  const Subject& sub = subject();
  const Loop s(111);
  // The reconstructed true motion is the trial's (degrees there).
  for (int f = 0; f < s.w.frames; f += 10)
    for (int i = 0; i < sub.nominal.nv(); ++i) {
      const bool rev = sub.nominal.joints[i].type == rea::model::JointType::Revolute;
      EXPECT_NEAR(s.w.q_true(f, i), sub.trial.truth.data(s.w.first + f, i) * (rev ? kDeg : 1.0), 1e-12);
    }
  R::DesignPoint pt = trueMotion(s);
  const prep::GaitState g0 = sub.at(s.w.t0);
  pt.q0 = g0.q;
  pt.v0 = g0.qd;
  pt.kp = VectorXd::Constant(s.cl.n(), 100.0);
  pt.kv = VectorXd::Constant(s.cl.n(), 20.0);
  // The fit holds the motion: the gait is in the curves' span over one whole period.
  R::CurvePoint c;
  c.q.resize(s.cl.n());
  c.v.resize(s.cl.n());
  c.a.resize(s.cl.n());
  double fit_q = 0, fit_a = 0;
  for (int f = 0; f < s.w.frames; ++f) {
    const prep::GaitState g = sub.at(s.w.t0 + s.w.times[f]);
    pt.curves.evaluate(s.w.times[f], c);
    fit_q = std::max(fit_q, (c.q - g.q).cwiseAbs().maxCoeff());
    fit_a = std::max(fit_a, (c.a - g.qdd).cwiseAbs().maxCoeff());
  }
  const R::DesignLayout layout(sub.nominal, s.cl.reduction, R::ModSwitches::parse("none"),
                               R::paperGainGroups(reducedNames(s.cl)), R::GainOptions{}, R::Mod4Options{}, pt);
  R::IntegratorOptions opt;
  opt.substeps = 2;
  const R::ReaProblem problem(s.cl, layout, markersOf(s.w), s.w.measured, s.w.times, opt, R::CostWeights{});
  const R::Rollout ro = R::rolloutRk4(s.cl, pt, s.w.times, opt.substeps);
  const MatrixXd e = problem.markerErrors(ro, pt.params);
  const double q_err = (ro.q - s.w.q_true).cwiseAbs().maxCoeff();
  std::cout << "true parameters over one cycle: max marker error " << e.maxCoeff() * 1e3 << " mm, max |q − q_true| "
            << q_err << ", curve fit |q| " << fit_q << " |q̈| " << fit_a << ", residual " << ro.max_residual_force
            << " N " << ro.max_residual_moment << " N m\n";
  EXPECT_EQ(e.rows(), 111);
  EXPECT_LT(e.maxCoeff(), 1e-4);
  EXPECT_LT(ro.max_residual_force, 1e-9);
  EXPECT_LT(ro.max_residual_moment, 1e-9);
}

// Between two force samples, the loads the root rows see should be the linear interpolation of
// the sampled loads. GroundLoads::at interpolates each track's force and point separately, so
// the moment p × f it applies is quadratic in between and differs from the interpolated
// moment by w(1 − w) Δp × Δf. At a heel strike both change at once (the striking foot takes 15 %
// of the force within one sample and both centres of pressure move by several centimetres as the
// common offset is re-solved): a spurious moment of several N m for 1 ms, an angular impulse
// the residual elimination cannot remove (the root rows make the whole-body momentum follow the
// loads). Integrators whose stages fall inside that millisecond (CVODES, RK4 with 8 substeps)
// then drift from those whose stages do not (RK4 with 1-4 substeps at 100 Hz):
// ReaRollout.CvodesAndRk4AgreeUnderLoads.
TEST(ReaGroundLoads, MomentBetweenSamplesIsTheInterpolatedMoment) {
  const Subject& sub = subject();
  const rea::io::GroundReactions& gr = sub.trial.loads;
  const R::GroundLoads loads = R::GroundLoads::from(gr, sub.nominal, 0.0);
  // The left heel strike: the first sample after 0.3 s with a left force.
  int k = -1;
  for (int i = 300; i < gr.numSamples() && k < 0; ++i)
    if (gr.forces[1].force(1, i) > 0.0 && gr.forces[1].force(1, i - 1) == 0.0) k = i;
  ASSERT_GT(k, 0);
  auto moment = [&](int i) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const rea::io::AppliedForce& f : gr.forces)
      m += Eigen::Vector3d(f.point.col(i)).cross(Eigen::Vector3d(f.force.col(i))) + f.torque.col(i);
    return m;
  };
  rea::dynamics::Wrenches<double> w(loads.tracks.size());
  for (int i : {k - 200, k}) {  // mid-stance, then the heel strike
    const double t = 0.5 * (gr.times[i - 1] + gr.times[i]);
    loads.at(t, w);
    Eigen::Vector3d m = Eigen::Vector3d::Zero(), f = Eigen::Vector3d::Zero();
    for (const auto& e : w) {
      m += e.point.cross(e.force) + e.moment;
      f += e.force;
    }
    const Eigen::Vector3d m_interp = 0.5 * (moment(i - 1) + moment(i));
    const Eigen::Vector3d f_interp = 0.5 * (gr.totalForce().col(i - 1) + gr.totalForce().col(i));
    std::cout << "t " << gr.times[i] << " s: applied total moment about the origin differs from "
              << "the interpolated one by " << (m - m_interp).norm() << " N m (|moment| " << m_interp.norm()
              << ", sampled moments differ by " << (moment(i) - moment(i - 1)).norm() << " N m)\n";
    EXPECT_LT((f - f_interp).norm(), 1e-9 * f_interp.norm());
    EXPECT_LT((m - m_interp).norm(), 1e-9 * m_interp.norm()) << "at t = " << gr.times[i] << " s";
  }
}

}  // namespace

// ---------------------------------------------------------------- estimated loads (Eq. 1e)

/// The synthetic window with the left foot's load removed over its first `until` seconds and an
/// unmeasured stance of calcn_l estimated there instead (support points: its markers).
struct EstimatedLoop : Loop {
  EstimatedLoop(int frames, double until) : Loop(frames) {
    for (R::GroundLoads::Track& tr : cl.loads.tracks) {
      if (tr.link != "calcn_l") continue;
      for (int k = 0; k < int(cl.loads.times.size()); ++k)
        if (cl.loads.times[k] <= until) tr.force.col(k).setZero(), tr.torque.col(k).setZero();
    }
    R::GroundLoads rebuilt;
    rebuilt.times = cl.loads.times;
    for (R::GroundLoads::Track tr : cl.loads.tracks) rebuilt.add(tr);
    cl.loads = rebuilt;
    R::EstimatedStance st;
    st.link = "calcn_l";
    st.body = cl.model->link("calcn_l").body;
    st.start = 0.0;
    st.end = until;
    st.ramp_in = false;
    st.floor_height = 1e300;
    for (const rea::model::MarkerDef& m : subject().markers.markers) {
      if (m.body != "calcn_l" || m.static_only) continue;
      const auto it = std::find(w.measured.names.begin(), w.measured.names.end(), m.name);
      if (it == w.measured.names.end()) continue;
      st.columns.push_back(int(it - w.measured.names.begin()));
      for (const Eigen::Matrix3Xd& f : w.measured.frames)
        st.floor_height = std::min(st.floor_height, f(1, st.columns.back()));
    }
    cl.estimated.stances.push_back(st);
    cl.estimated.times = w.times;
    cl.estimated.markers = w.measured.frames;
    cl.estimated.total_mass = cl.model->totalMass();
  }
};

// Eq. 1e at every stage of a rollout: the root rows equal the estimated load's generalized forces
// (A q̈ + b = C c, so the residual left is rounding), every vertical force ≥ 0 and the centre of
// pressure inside the support points' hull, and the load carries body weight in double support.
TEST(ReaEstimatedLoads, EliminationKeepsTheContactConstraints) {
  const EstimatedLoop s(31, 0.15);
  ASSERT_GE(s.cl.estimated.stances[0].columns.size(), 3u);
  R::ClosedLoopWork<double> work(s.cl);
  R::CurvePoint ref(s.cl.n(), s.initial.curves.terms());
  Eigen::VectorXd qdd(s.cl.n());
  double worst_residual = 0.0, worst_negative = 0.0, largest_load = 0.0;
  int active = 0;
  for (double t = 0.0; t <= 0.3; t += 0.005) {
    s.initial.curves.evaluate(t, ref);
    R::closedLoopAcceleration<double>(s.cl, s.cl.model->parameters, t, ref.q, ref.v, ref,
                                      Eigen::VectorXd::Constant(s.cl.n(), 100.0),
                                      Eigen::VectorXd::Constant(s.cl.n(), 20.0), work, qdd);
    double f = 0, m = 0;
    R::residualLoad(work, qdd, &f, &m);
    worst_residual = std::max({worst_residual, f, m});
    if (!work.est.any) continue;
    ++active;
    for (const R::EstimateState::Stance& st : work.est.stances)
      if (st.c.size()) worst_negative = std::min(worst_negative, st.c.minCoeff());
    const R::Mat6<double> St = R::rootSubspaces(work.data);
    const rea::Vec6<double> wrench = R::estimatedWrench(s.cl.estimated, work.est.stances[0], St, work.y);
    largest_load = std::max(largest_load, wrench.tail<3>().norm());
    // The centre of pressure lies within the support points' bounding box (their hull's).
    const R::ContactLoad c = R::contactLoadOf(wrench, s.cl.estimated.stances[0].floor_height);
    if (wrench[4] > 1.0) {
      double xmin = 1e9, xmax = -1e9, zmin = 1e9, zmax = -1e9;
      for (const Eigen::Vector3d& p : work.est.stances[0].points)
        xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x()), zmin = std::min(zmin, p.z()),
        zmax = std::max(zmax, p.z());
      EXPECT_GE(c.cop.x(), xmin - 1e-9);
      EXPECT_LE(c.cop.x(), xmax + 1e-9);
      EXPECT_GE(c.cop.z(), zmin - 1e-9);
      EXPECT_LE(c.cop.z(), zmax + 1e-9);
      EXPECT_GE(c.force.y(), 0.0);
    }
  }
  std::cout << "Eq. 1e: " << active << " evaluations with the load active, largest load " << largest_load
            << " N, worst residual " << worst_residual << ", most negative edge force " << worst_negative << "\n";
  EXPECT_GT(active, 20);
  EXPECT_GT(largest_load, 50.0);  // the left foot carries body weight in double support
  EXPECT_LT(worst_residual, 1e-9);
  EXPECT_GE(worst_negative, 0.0);
}

// The sensitivities with an estimated load active over half of a 0.3 s window: every group's
// sampled columns against central differences (the root coordinates' columns by Jets then, since
// A q̈ + b ≠ 0 there; the rest analytically with Eq. 1e's K).
TEST(ReaEstimatedLoads, SensitivitiesMatchCentralDifferences) {
  const EstimatedLoop s(31, 0.15);
  const R::DesignLayout layout = makeLayout(s, R::Mod4Options{});
  const VectorXd p = designPoint(layout);
  R::IntegratorOptions opt;
  opt.substeps = 2;
  opt.threads = 2;
  std::vector<MatrixXd> Sq;
  const R::Rollout r = R::rolloutRk4WithSensitivities(s.cl, layout, p, s.w.times, opt, Sq);
  EXPECT_LT(r.max_residual_force, 1e-9);
  EXPECT_LT(r.max_residual_moment, 1e-9);
  checkGroups(s.cl, layout, p, s.w.times, opt.substeps, Sq, 5, "mods 1234, estimated load");
  // Every state column, where the root ones differ from the analytic path.
  double worst = 0.0;
  for (int c = 0; c < 2 * s.cl.n(); ++c) {
    double size = 0.0;
    worst = std::max(worst, fdColumnError(s.cl, layout, p, s.w.times, opt.substeps, Sq, c, &size));
  }
  std::cout << "estimated load: every state column, worst relative FD difference " << worst << "\n";
  EXPECT_LT(worst, 1e-6);
}

// The same with a root chain that carries mass: the Jet path, which takes Eq. 1e's dD y explicitly.
TEST(ReaEstimatedLoads, MassiveRootChainJetsMatchCentralDifferences) {
  EstimatedLoop s(31, 0.15);
  s.initial.params.bodies[3].set(2.0, Eigen::Vector3d(0.02, 0.05, -0.01),
                                 Eigen::Vector3d(0.02, 0.03, 0.01).asDiagonal());
  const R::DesignLayout layout(subject().nominal, s.cl.reduction, R::ModSwitches::parse("0"),
                               R::paperGainGroups(reducedNames(s.cl)), R::GainOptions{}, R::Mod4Options{}, s.initial);
  const VectorXd p = layout.initialVector();
  R::IntegratorOptions opt;
  opt.substeps = 2;
  std::vector<MatrixXd> Sq;
  R::rolloutRk4WithSensitivities(s.cl, layout, p, s.w.times, opt, Sq);
  checkGroups(s.cl, layout, p, s.w.times, opt.substeps, Sq, 2 * s.cl.n(), "estimated load, massive root chain", false);
}

// The joint-limit rows (a soft bound: √w_lim · (q − limit) beyond it) on a model whose knee and
// hip limits are drawn into the motion's range: rows active in some frames and not others, their
// Jacobian against central differences of residuals(), H and g against JᵀJ and Jᵀr.
TEST(ReaProblem, JointLimitRowsMatchCentralDifferences) {
  const Window w = window(31);
  rea::model::Model tight = subject().nominal;
  for (rea::model::Joint& j : tight.joints) {
    if (j.name == "knee_angle_r") j.upper = 0.3;  // the motion flexes the knee beyond 17°
    if (j.name == "hip_flexion_l") j.lower = -0.05;
  }
  R::ClosedLoopModel cl(tight, R::GroundLoads::from(subject().trial.loads, tight, w.t0));
  const R::DesignPoint initial = initialPoint(cl, w);
  const R::DesignLayout layout(tight, cl.reduction, R::ModSwitches::parse("1234"), R::paperGainGroups(reducedNames(cl)),
                               R::GainOptions{}, R::Mod4Options{}, initial);
  const VectorXd p = designPoint(layout);
  R::IntegratorOptions opt;
  opt.substeps = 2;
  R::CostWeights weights;
  weights.periodicity = 0.0;
  weights.parameter_deviation = 0.0;
  weights.gain_deviation = 0.0;
  const R::ReaProblem problem(
      cl, layout, R::bindMarkers(tight, subject().markers, w.measured.names, R::MarkerWeighting{}, true).markers,
      w.measured, w.times, opt, weights);
  VectorXd r, rn, g;
  MatrixXd J, H;
  problem.jacobian(p, r, J);
  const int rows_m = problem.numMarkerResiduals();
  const VectorXd limit_rows = r.tail(problem.numResiduals() - rows_m);
  int active = 0;
  for (int i = 0; i < limit_rows.size(); ++i) active += limit_rows[i] != 0.0;
  std::cout << "joint limits: " << limit_rows.size() << " rows, " << active << " active, largest "
            << limit_rows.cwiseAbs().maxCoeff() << "\n";
  ASSERT_GT(active, 3);
  ASSERT_LT(active, limit_rows.size());
  double worst = 0.0;
  for (int c :
       {0, 7, 40, layout.offset(R::VarGroup::Curve) + 3, layout.offset(R::VarGroup::Gain), layout.paramOffset() + 5}) {
    const double h = fdStep(layout, c, std::max(1e-12, J.col(c).cwiseAbs().maxCoeff()));
    VectorXd pp = p, pm = p, rp, rm;
    pp[c] += h;
    pm[c] -= h;
    problem.residuals(pp, rp);
    problem.residuals(pm, rm);
    const VectorXd fd = ((rp - rm) / (2 * h)).tail(limit_rows.size());
    const VectorXd an = J.col(c).tail(limit_rows.size());
    if (an.cwiseAbs().maxCoeff() == 0.0) continue;
    worst = std::max(worst, (fd - an).cwiseAbs().maxCoeff() / an.cwiseAbs().maxCoeff());
  }
  std::cout << "joint-limit rows: worst relative FD difference " << worst << "\n";
  EXPECT_LT(worst, 1e-6);
  problem.normalEquations(p, rn, H, g);
  const MatrixXd JtJ = J.transpose() * J;
  double worst_h = 0.0;
  for (int j = 0; j < layout.size(); ++j)
    for (int i = 0; i < layout.size(); ++i)
      worst_h = std::max(worst_h, std::abs(H(i, j) - JtJ(i, j)) / std::sqrt(JtJ(i, i) * JtJ(j, j) + 1e-300));
  EXPECT_LT(worst_h, 1e-9);
  EXPECT_LT((g - J.transpose() * r).cwiseAbs().maxCoeff(), 1e-9 * (J.transpose() * r).cwiseAbs().maxCoeff());
}
