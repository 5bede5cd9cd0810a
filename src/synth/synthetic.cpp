#include "rea/synth/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>

#include "rea/dynamics/algorithms.hpp"
#include "rea/io/error.hpp"
#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"
#include "rea/scale/scale.hpp"

namespace rea::prep {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
/// Height of the lowest marker above the floor (y = 0) in the standing pose, m.
constexpr double kLowestMarkerHeight = 0.02;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int findJoint(const model::Model& model, const std::string& name) {
  for (int i = 0; i < model.nv(); ++i)
    if (model.joints[i].name == name) return i;
  return -1;
}

/// Value and first and second derivatives with respect to time of a series at phase
/// phi = t / period (the derivatives carry the chain-rule factors 1/period, 1/period^2).
Eigen::Vector3d evaluate(const GaitSeries& s, double phi, double period) {
  double v = s.mean, dv = 0.0, ddv = 0.0;
  for (size_t k = 0; 2 * k + 1 < s.cos_sin.size(); ++k) {
    const double omega = 2.0 * kPi * double(k + 1);
    const double w = omega * phi, a = s.cos_sin[2 * k], b = s.cos_sin[2 * k + 1];
    const double c = std::cos(w), sn = std::sin(w);
    v += a * c + b * sn;
    dv += omega * (b * c - a * sn);
    ddv -= omega * omega * (a * c + b * sn);
  }
  const double unit = s.angle ? kDeg : 1.0;
  return Eigen::Vector3d(v * unit, dv * unit / period, ddv * unit / (period * period));
}

void applyCouplings(const model::Model& model, Eigen::VectorXd& q) {
  for (const model::Coupling& c : model.couplings) q[c.dependent] = c.multiplier * q[c.independent] + c.offset;
}

std::vector<int> markerIndices(const model::MarkerSet& set, bool include_static_only) {
  std::vector<int> out;
  for (size_t i = 0; i < set.markers.size(); ++i)
    if (include_static_only || !set.markers[i].static_only) out.push_back(int(i));
  return out;
}

io::MarkerTable emptyTable(const model::MarkerSet& set, const std::vector<int>& markers, double rate, int frames) {
  io::MarkerTable t;
  for (int m : markers) t.names.push_back(set.markers[m].name);
  t.rate = rate;
  t.firstFrame = 1;
  t.sourceUnits = "m";
  t.times = Eigen::VectorXd(frames);
  for (int f = 0; f < frames; ++f) t.times[f] = double(f) / rate;
  t.frames.reserve(frames);
  return t;
}

}  // namespace

const std::vector<GaitSeries>& gaitSeries() {
  // Knee and ankle: the first five harmonics of smooth stance/swing shapes (a loading-response
  // flexion peak and a swing peak; heel-strike plantarflexion, stance dorsiflexion, push-off).
  static const std::vector<GaitSeries> table = {
      {"pelvis_tx", 0.0, {0, 0, 0, 0.01}, false},
      {"pelvis_ty", -0.02, {0, 0, -0.02, 0}, false},
      {"pelvis_tz", 0.0, {0, 0.02}, false},
      {"pelvis_tilt", -3.0, {0, 0, 2, 0}},
      {"pelvis_list", 0.0, {0, 4}},
      {"pelvis_rotation", 0.0, {5, 0}},
      {"hip_flexion_r", 8.0, {22, 5}},
      {"hip_adduction_r", 2.0, {0, 4, -2, 0}},
      {"hip_rotation_r", -2.0, {4, 0}},
      {"knee_angle_r", -18.62, {1.08, 18.78, 13.31, -8.73, -0.92, -5.83, -0.05, 1.53, 0.41, 0.66}},
      {"ankle_angle_r", 0.55, {-2.45, 3.87, 1.78, -5.84, -3.66, 0.37, 1.55, 0.48, 0.17, -1.79}},
      {"subtalar_angle_r", 0.0, {0, 3, 1, 0}},
      {"lumbar_extension", -2.0, {0, 0, 2, 0}},
      {"lumbar_bending", 0.0, {0, 2}},
      {"lumbar_rotation", 0.0, {-3, 0}},
      {"arm_flex_r", 0.0, {-15, 0}},
      {"arm_add_r", -8.0, {0, 0, 1, 0}},
      {"arm_rot_r", 0.0, {2, 0}},
      {"elbow_flex_r", 30.0, {-10, 0}},
  };
  return table;
}

Eigen::Matrix3Xd markerPositions(const model::Model& model, const model::MarkerSet& set,
                                 const std::vector<int>& markers, const Eigen::VectorXd& q) {
  dynamics::Data<double> data(model);
  dynamics::forwardKinematics(model, model.parameters, data, q);
  Eigen::Matrix3Xd out(3, long(markers.size()));
  for (size_t k = 0; k < markers.size(); ++k) {
    const model::MarkerDef& m = set.markers[markers[k]];
    const model::LinkFrame& lf = model.link(m.body);
    const Vec3<double> local = lf.pose_in_body.R * m.offset + lf.pose_in_body.p;
    out.col(long(k)) = dynamics::pointPosition(data, lf.body, local);
  }
  return out;
}

namespace {

/// The standing pose with the pelvis at height 0.
Eigen::VectorXd standingPoseAtZero(const model::Model& model, const SyntheticOptions& o) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv());
  auto set = [&](const std::string& name, double v) {
    const int i = findJoint(model, name);
    if (i >= 0) q[i] = v;
  };
  for (const char* side : {"_r", "_l"}) {
    set(std::string("arm_add") + side, -o.arm_abduction_deg * kDeg);
    set(std::string("elbow_flex") + side, o.static_elbow_deg * kDeg);
  }
  applyCouplings(model, q);
  return q;
}

}  // namespace

double standingPelvisHeight(const model::Model& model, const model::MarkerSet& set, const SyntheticOptions& o) {
  const Eigen::Matrix3Xd p = markerPositions(model, set, markerIndices(set, true), standingPoseAtZero(model, o));
  return kLowestMarkerHeight - p.row(1).minCoeff();
}

Eigen::VectorXd standingPose(const model::Model& model, const model::MarkerSet& set, const SyntheticOptions& options) {
  Eigen::VectorXd q = standingPoseAtZero(model, options);
  if (const int i = findJoint(model, "pelvis_ty"); i >= 0) q[i] += standingPelvisHeight(model, set, options);
  return q;
}

GaitState gaitState(const model::Model& model, double t, const SyntheticOptions& o, double standing_height) {
  GaitState g;
  g.q = Eigen::VectorXd::Zero(model.nv());
  g.qd = Eigen::VectorXd::Zero(model.nv());
  g.qdd = Eigen::VectorXd::Zero(model.nv());
  auto put = [&](int i, const Eigen::Vector3d& v) {
    g.q[i] = v[0];
    g.qd[i] = v[1];
    g.qdd[i] = v[2];
  };
  const double phi = t / o.period_s;
  for (const GaitSeries& s : gaitSeries()) {
    const int i = findJoint(model, s.coordinate);
    if (i >= 0) put(i, evaluate(s, phi, o.period_s));
    if (endsWith(s.coordinate, "_r")) {
      const std::string left = s.coordinate.substr(0, s.coordinate.size() - 2) + "_l";
      const int j = findJoint(model, left);
      if (j >= 0) put(j, evaluate(s, phi + 0.5, o.period_s));
    }
  }
  if (const int i = findJoint(model, "pelvis_tx"); i >= 0) {
    g.q[i] += o.start_x_m + o.speed_m_s * t;
    g.qd[i] += o.speed_m_s;
  }
  if (const int i = findJoint(model, "pelvis_ty"); i >= 0) g.q[i] += standing_height;
  applyCouplings(model, g.q);
  for (const model::Coupling& c : model.couplings) {  // the offset drops out of the rates
    g.qd[c.dependent] = c.multiplier * g.qd[c.independent];
    g.qdd[c.dependent] = c.multiplier * g.qdd[c.independent];
  }
  return g;
}

Eigen::VectorXd gaitPose(const model::Model& model, double t, const SyntheticOptions& o, double standing_height) {
  return gaitState(model, t, o, standing_height).q;
}

model::MarkerSet alignLandmarks(const model::Model& model, const model::MarkerSet& set, const LandmarkRules& rules,
                                std::vector<std::pair<std::string, double>>* moved_mm) {
  model::MarkerSet out = set;
  // Marker positions are handled in their body's frame (links may be merged into bodies).
  auto inBody = [&](int k) {
    const model::MarkerDef& m = out.markers[k];
    const model::LinkFrame& lf = model.link(m.body);
    return std::pair<int, Vec3<double>>(lf.body, lf.pose_in_body.R * m.offset + lf.pose_in_body.p);
  };
  auto setInBody = [&](int k, const Vec3<double>& p) {
    model::MarkerDef& m = out.markers[k];
    const model::LinkFrame& lf = model.link(m.body);
    m.offset = lf.pose_in_body.R.transpose() * (p - lf.pose_in_body.p);
  };

  for (const LandmarkRules::Pair& pair : rules.pairs) {
    const int a = out.find(pair.lateral), b = out.find(pair.medial);
    const int j = findJoint(model, pair.joint);
    if (pair.medial.empty() && a >= 0 && j >= 0 && pair.width_m > 0) {
      const auto [body_a, pa] = inBody(a);
      if (body_a != model.joints[j].parent) continue;
      const double side = endsWith(pair.joint, "_l") ? -1.0 : 1.0;
      setInBody(a, model.parameters.joints[j].X.p + side * 0.5 * pair.width_m * Vec3<double>::UnitZ());
      continue;
    }
    if (a < 0 || b < 0 || j < 0) continue;
    const auto [body_a, pa] = inBody(a);
    const auto [body_b, pb] = inBody(b);
    if (body_a != body_b || body_a != model.joints[j].parent) continue;
    const Vec3<double> shift = model.parameters.joints[j].X.p - 0.5 * (pa + pb);
    setInBody(a, pa + shift);
    setInBody(b, pb + shift);
  }

  for (const LandmarkRules::Foot& foot : rules.feet) {
    const int h = out.find(foot.heel), t = out.find(foot.toe);
    if (h < 0 || t < 0 || out.markers[h].body != out.markers[t].body) continue;
    const Vec3<double> heel = out.markers[h].offset;
    const double length = (out.markers[t].offset - heel).norm();
    out.markers[t].offset = heel + length * Vec3<double>::UnitX();
  }

  const int ra = out.find(rules.right_asis), la = out.find(rules.left_asis);
  // The sacrum marker, or both PSIS markers (their midpoint stands for it).
  std::vector<int> back;
  if (!rules.sacrum.empty())
    back = {out.find(rules.sacrum)};
  else
    back = {out.find(rules.right_psis), out.find(rules.left_psis)};
  const bool have_back = std::all_of(back.begin(), back.end(), [](int k) { return k >= 0; });
  const int hr = findJoint(model, rules.right_hip_joint), hl = findJoint(model, rules.left_hip_joint);
  if (ra >= 0 && la >= 0 && have_back && hr >= 0 && hl >= 0) {
    const int body = model.joints[hr].parent;
    auto [b_ra, p_ra] = inBody(ra);
    auto [b_la, p_la] = inBody(la);
    bool same_body = b_ra == body && b_la == body && model.joints[hl].parent == body;
    std::vector<Vec3<double>> p_back;
    Vec3<double> p_sa = Vec3<double>::Zero();
    for (int k : back) {
      const auto [b, p] = inBody(k);
      same_body = same_body && b == body;
      p_back.push_back(p);
      p_sa += p / double(back.size());
    }
    if (same_body) {
      const Vec3<double> hip_r = model.parameters.joints[hr].X.p, hip_l = model.parameters.joints[hl].X.p;
      // Harrington: hip z = +-(0.33 PW + 7.3 mm) in the pelvis frame, so PW follows from the
      // hip separation; the other two equations are met by translating all three markers.
      const double width = (0.5 * (hip_r - hip_l).norm() - 0.0073) / 0.33;
      const Vec3<double> mid = 0.5 * (p_ra + p_la), half = 0.5 * (p_ra - p_la).normalized() * width;
      p_ra = mid + half;
      p_la = mid - half;
      const PelvisFrame pf = pelvisAnatomicalFrame(p_ra, p_la, p_sa);
      const Vec3<double> predicted = 0.5 * (pf.toParent(hipCentreHarrington2007(pf.width, pf.depth, true)) +
                                            pf.toParent(hipCentreHarrington2007(pf.width, pf.depth, false)));
      const Vec3<double> shift = 0.5 * (hip_r + hip_l) - predicted;
      setInBody(ra, p_ra + shift);
      setInBody(la, p_la + shift);
      for (size_t k = 0; k < back.size(); ++k) setInBody(back[k], p_back[k] + shift);
    }
  }
  if (moved_mm)
    for (size_t k = 0; k < out.markers.size(); ++k) {
      const double d = (out.markers[k].offset - set.markers[k].offset).norm();
      if (d > 1e-9) moved_mm->push_back({out.markers[k].name, 1000.0 * d});
    }
  return out;
}

LandmarkRules landmarkRules(const ScaleLandmarks& lm) {
  if (lm.hip_regression != HipRegression::Harrington2007)
    throw std::invalid_argument(
        "landmark alignment inverts Harrington et al. 2007 only (hip_regression: harrington2007)");
  LandmarkRules r;
  r.right_asis = lm.right_asis.marker;
  r.left_asis = lm.left_asis.marker;
  r.sacrum = lm.sacrum.marker;
  r.right_psis = lm.right_psis.marker;
  r.left_psis = lm.left_psis.marker;
  r.pairs.clear();
  for (const auto& [side, sx] : {std::pair<const SideLandmarks*, std::string>{&lm.right, "_r"}, {&lm.left, "_l"}}) {
    for (const auto& [joint, name] :
         {std::pair<const JointMarkers*, std::string>{&side->knee, "knee_angle"}, {&side->ankle, "ankle_angle"}})
      r.pairs.push_back({joint->lateral.marker, joint->medial.marker, name + sx,
                         joint->medial.given() ? 0.0 : joint->width_m.value_or(0.0)});
  }
  r.feet = {{lm.right.heel.marker, lm.right.toe.marker}, {lm.left.heel.marker, lm.left.toe.marker}};
  return r;
}

namespace {

void checkSyntheticOptions(const SyntheticOptions& o) {
  if (!(o.rate_hz > 0) || o.static_frames < 1 || !(o.period_s > 0) || !(o.cycles > 0) || !(o.noise_mm >= 0) ||
      !(o.soft_tissue_mm >= 0))
    throw std::invalid_argument(
        "synthetic trials: rate, static frames, period and cycles must be positive, noise and "
        "soft tissue non-negative");
}

/// The standing trial (all markers) with noise drawn by `gauss` from `rng` (the walking trial's
/// noise continues the same stream); its pose into `q`.
io::MarkerTable standingTrial(const model::Model& model, const model::MarkerSet& set, const SyntheticOptions& o,
                              std::mt19937_64& rng, std::normal_distribution<double>& gauss, Eigen::VectorXd* q) {
  const std::vector<int> all = markerIndices(set, true);
  *q = standingPose(model, set, o);
  const Eigen::Matrix3Xd standing = markerPositions(model, set, all, *q);
  io::MarkerTable t = emptyTable(set, all, o.rate_hz, o.static_frames);
  for (int f = 0; f < o.static_frames; ++f) {
    Eigen::Matrix3Xd p = standing;
    if (o.noise_mm > 0)
      for (long c = 0; c < p.cols(); ++c)
        for (int r = 0; r < 3; ++r) p(r, c) += gauss(rng);
    t.frames.push_back(p);
  }
  return t;
}

}  // namespace

io::MarkerTable syntheticStaticTrial(const model::Model& model, const model::MarkerSet& set,
                                     const SyntheticOptions& o) {
  checkSyntheticOptions(o);
  set.checkAgainst(model);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, o.noise_mm * 1e-3);
  Eigen::VectorXd q;
  return standingTrial(model, set, o, rng, gauss, &q);
}

SyntheticTrials generateSyntheticTrials(const model::Model& model, const model::MarkerSet& set,
                                        const SyntheticOptions& o) {
  checkSyntheticOptions(o);
  set.checkAgainst(model);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, o.noise_mm * 1e-3);
  auto noisy = [&](Eigen::Matrix3Xd p) {
    if (o.noise_mm > 0)
      for (long c = 0; c < p.cols(); ++c)
        for (int r = 0; r < 3; ++r) p(r, c) += gauss(rng);
    return p;
  };

  SyntheticTrials out;
  const double height = standingPelvisHeight(model, set, o);
  out.static_trial = standingTrial(model, set, o, rng, gauss, &out.static_q);  // all markers

  // Walking trial: dynamic markers only.
  const std::vector<int> dyn = markerIndices(set, false);
  const int frames = int(std::floor(o.cycles * o.period_s * o.rate_hz + 1e-9)) + 1;
  out.walk = emptyTable(set, dyn, o.rate_hz, frames);
  struct Artefact {
    double amplitude, omega, phase;
  };
  std::vector<Artefact> artefacts;
  if (o.soft_tissue_mm > 0) {
    std::uniform_real_distribution<double> freq(0.3, 1.5), phase(0.0, 2.0 * kPi);
    for (size_t k = 0; k < 3 * dyn.size(); ++k)
      artefacts.push_back({o.soft_tissue_mm * 1e-3, 2.0 * kPi * freq(rng), phase(rng)});
  }
  out.truth.name = "walk_truth";
  out.truth.labels = model.coordinateNames();
  out.truth.time = out.walk.times;
  out.truth.data = Eigen::MatrixXd(frames, model.nv());
  out.truth.inDegrees = true;
  out.truth.inDegreesGiven = true;
  for (int f = 0; f < frames; ++f) {
    const double t = out.walk.times[f];
    const Eigen::VectorXd q = gaitPose(model, t, o, height);
    Eigen::Matrix3Xd p = markerPositions(model, set, dyn, q);
    for (size_t k = 0; k < artefacts.size(); ++k)
      p(int(k % 3), long(k / 3)) += artefacts[k].amplitude * std::sin(artefacts[k].omega * t + artefacts[k].phase);
    out.walk.frames.push_back(noisy(p));
    for (int i = 0; i < model.nv(); ++i)
      out.truth.data(f, i) = model.joints[i].type == model::JointType::Revolute ? q[i] / kDeg : q[i];
  }
  return out;
}

void writeSyntheticTrials(const SyntheticTrials& trials, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  io::writeTrc((d / "static.trc").string(), trials.static_trial, 5);
  io::writeTrc((d / "walk.trc").string(), trials.walk, 5);
  io::writeStorage((d / "walk_truth.mot").string(), trials.truth);
}

// ------------------------------------------------------------------ comparing .mot files

namespace {

double interpolate(const Eigen::VectorXd& times, const Eigen::VectorXd& values, double t) {
  const long n = times.size();
  if (n == 1) return values[0];
  const double* begin = times.data();
  long hi = long(std::upper_bound(begin, begin + n, t) - begin);
  hi = std::clamp(hi, 1L, n - 1);
  const long lo = hi - 1;
  const double span = times[hi] - times[lo];
  const double w = span > 0 ? (t - times[lo]) / span : 0.0;
  return (1.0 - w) * values[lo] + w * values[hi];
}

}  // namespace

std::vector<CoordinateDifference> compareStorages(const io::Storage& truth, const io::Storage& estimate,
                                                  const std::vector<std::string>& translational) {
  if (truth.numRows() == 0 || estimate.numRows() == 0) throw io::InputError("compare: a storage has no rows");
  const double t0 = truth.time[0] - 1e-9, t1 = truth.time[truth.numRows() - 1] + 1e-9;
  std::vector<int> rows;
  for (int r = 0; r < estimate.numRows(); ++r)
    if (estimate.time[r] >= t0 && estimate.time[r] <= t1) rows.push_back(r);
  if (rows.empty())
    throw io::InputError("compare: the estimate's times (" + std::to_string(estimate.time[0]) + " .. " +
                         std::to_string(estimate.time[estimate.numRows() - 1]) + " s) lie outside the truth's");
  std::vector<CoordinateDifference> out;
  for (int c = 0; c < estimate.numColumns(); ++c) {
    const std::string& label = estimate.labels[c];
    const int tc = truth.columnIndex(label);
    if (tc < 0) continue;
    CoordinateDifference d;
    d.coordinate = label;
    d.rotational = translational.empty()
                       ? !(endsWith(label, "_tx") || endsWith(label, "_ty") || endsWith(label, "_tz"))
                       : std::find(translational.begin(), translational.end(), label) == translational.end();
    const double to_deg = 180.0 / kPi;
    const double ks = d.rotational ? (truth.inDegrees ? 1.0 : to_deg) : 1000.0;
    const double ke = d.rotational ? (estimate.inDegrees ? 1.0 : to_deg) : 1000.0;
    const Eigen::VectorXd truth_col = truth.data.col(tc);
    double sum2 = 0.0, sum = 0.0;
    for (int r : rows) {
      const double e = estimate.data(r, c) * ke;
      const double s = interpolate(truth.time, truth_col, estimate.time[r]) * ks;
      if (!std::isfinite(e) || !std::isfinite(s)) continue;
      const double diff = e - s;
      sum += diff;
      sum2 += diff * diff;
      d.max = std::max(d.max, std::abs(diff));
      ++d.samples;
    }
    if (d.samples > 0) {
      d.rms = std::sqrt(sum2 / d.samples);
      d.mean = sum / d.samples;
    }
    out.push_back(d);
  }
  if (out.empty()) throw io::InputError("compare: the two storages share no column");
  return out;
}

std::string formatDifferences(const std::vector<CoordinateDifference>& diffs) {
  std::string s;
  char line[160];
  std::snprintf(line, sizeof line, "  %-20s %9s %9s %9s  %s\n", "coordinate", "rms", "max", "mean", "unit");
  s += line;
  double sum2 = 0.0, worst = 0.0;
  int n = 0;
  std::string worst_name;
  for (const CoordinateDifference& d : diffs) {
    std::snprintf(line, sizeof line, "  %-20s %9.3f %9.3f %9.3f  %s\n", d.coordinate.c_str(), d.rms, d.max, d.mean,
                  d.rotational ? "deg" : "mm");
    s += line;
    if (!d.rotational || d.samples == 0) continue;
    sum2 += d.rms * d.rms;
    ++n;
    if (d.rms > worst) {
      worst = d.rms;
      worst_name = d.coordinate;
    }
  }
  if (n > 0) {
    std::snprintf(line, sizeof line, "  rotational coordinates: RMS over %d = %.3f deg, worst %s %.3f deg\n", n,
                  std::sqrt(sum2 / n), worst_name.c_str(), worst);
    s += line;
  }
  return s;
}

}  // namespace rea::prep
