// Calibration from a motion trial (scale.motion_trial): a standing span of it used as the
// static trial, or, without one, dimensions from per-frame landmark lengths and offsets from a
// multi-frame pose fit with offsets shared across frames.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "rea/dynamics/algorithms.hpp"
#include "rea/io/external_loads.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/trial/heading.hpp"
#include "rea/ik/ik_run.hpp"
#include "rea/trial/markers.hpp"
#include "rea/trial/trial.hpp"
#include "rea/trial/trial_checks.hpp"
#include "scale_detail.hpp"

namespace rea::prep {

namespace {

using Eigen::Vector3d;

std::string num(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Running sums of one marker over a window of frames: its RMS motion about the window mean is
// sqrt(E|x|^2 - |E x|^2).
struct MarkerSums {
  Vector3d sum = Vector3d::Zero();
  double squares = 0.0;
  int count = 0;
  void add(const Vector3d& x, int sign) {
    sum += sign * x;
    squares += sign * x.squaredNorm();
    count += sign;
  }
  double rms() const {
    if (count < 2) return 0.0;
    const Vector3d mean = sum / count;
    return std::sqrt(std::max(0.0, squares / count - mean.squaredNorm()));
  }
};

struct WindowSums {
  const io::MarkerTable& table;
  std::vector<MarkerSums> markers;
  explicit WindowSums(const io::MarkerTable& t) : table(t), markers(size_t(t.numMarkers())) {}
  void clear() { std::fill(markers.begin(), markers.end(), MarkerSums{}); }
  void frame(int f, int sign) {
    for (int m = 0; m < table.numMarkers(); ++m)
      if (!table.missing(f, m)) markers[size_t(m)].add(table.frames[f].col(m), sign);
  }
  double worst() const {
    double w = 0.0;
    for (const MarkerSums& m : markers) w = std::max(w, m.rms());
    return w;
  }
};

}  // namespace

// Two pointers: for each first frame, the window grows while every marker stays still. The RMS
// motion of a window is not strictly monotone in its length, so this finds the longest window
// that grows frame by frame within the bound, which is what "still for a second" means.
StandingSpan findStandingSpan(const io::MarkerTable& table, double start, double end, double min_s, double motion_mm) {
  std::vector<int> frames;
  for (int f = 0; f < table.numFrames(); ++f)
    if (table.times[f] >= start - 1e-9 && table.times[f] <= end + 1e-9) frames.push_back(f);
  StandingSpan best;
  if (frames.size() < 2) return best;
  const double bound = motion_mm / 1000.0;
  WindowSums w(table);
  size_t b = 0;  // window [a, b)
  for (size_t a = 0; a < frames.size(); ++a) {
    if (b < a + 1) {
      w.clear();  // empty window: drop the rounding left by adding and removing frames
      w.frame(frames[a], +1);
      b = a + 1;
    }
    while (b < frames.size()) {
      w.frame(frames[b], +1);
      if (w.worst() > bound) {
        w.frame(frames[b], -1);
        break;
      }
      ++b;
    }
    const double length = table.times[frames[b - 1]] - table.times[frames[a]];
    if (length >= min_s - 1e-9 && int(b - a) > best.frames) {
      best.start = table.times[frames[a]];
      best.end = table.times[frames[b - 1]];
      best.frames = int(b - a);
      best.worst_mm = 1000.0 * w.worst();
    }
    w.frame(frames[a], -1);
  }
  return best;
}

namespace detail {

namespace {

// ------------------------------------------------------------------------- force-plate mass

// The plates of the file: the configured (prefix, body) pairs, or for `auto` every ground-
// reaction column group with body "auto" (each contact then goes to the foot over it).
io::GroundReactions plateLoads(const MotionForces& f, const io::Storage& s) {
  std::vector<std::pair<std::string, std::string>> plates = f.loads;
  if (plates.empty())
    for (const std::string& p : io::groundReactionPrefixes(s)) plates.emplace_back(p, "auto");
  if (plates.empty())
    throw config::ConfigError(f.where + ": " + f.mot +
                              " has no ground-reaction column group (<prefix>ground_force_v*, " +
                              "<prefix>ground_force_p*) for loads: auto");
  try {
    return io::groundReactionsFromPrefixes(s, plates, f.mot);
  } catch (const io::InputError& e) {
    throw config::ConfigError(f.where + ": " + e.what());
  }
}

// prep::plateMass over [start, end] of the motion trial (markers in the lab frame).
PlateMass motionPlateMass(const MotionForces& f, const io::MarkerTable& lab_markers, const std::string& markers_file,
                          const Eigen::Matrix3d& world_from_lab, const model::MarkerSet& set, double start, double end,
                          std::vector<std::string>& warnings) {
  const io::GroundReactions loads = plateLoads(f, io::readStorage(f.mot));
  TrialSettings s;
  s.markersFile = markers_file;
  s.forcesFile = f.mot;
  s.forcesWhere = f.where;
  s.labToModel = world_from_lab;
  s.copThreshold = f.cop_threshold_n;
  s.events.threshold_n = f.cop_threshold_n;
  // The marker set's feet: for the stances over the whole trial and, with loads: auto, the foot
  // over each contact.
  s.markerSetFeet = footMarkers(set);
  s.windowKind = TrialSettings::WindowKind::Explicit;
  const double t0 = std::max({start, lab_markers.times[0], loads.times[0]});
  const double t1 =
      std::min({end, lab_markers.times[lab_markers.numFrames() - 1], loads.times[loads.numSamples() - 1]});
  s.windowStart = t0;
  s.windowEnd = t1;
  io::Warnings trial_warnings;
  const Trial trial = conditionTrial(lab_markers, loads, s, &trial_warnings);
  PlateMass pm = plateMass(trial, footTracks(set, trial.markers.names));
  if (pm.mass_kg <= 0.0)
    throw ScaleError(f.where + ": no sample of " + f.mot + " in " + num(t0) + " - " + num(t1) +
                     " s has every standing foot on a plate: the force plates give no mass; give subject.mass_kg");
  for (const std::string& w : pm.warnings) warnings.push_back(f.mot + ": " + w);
  return pm;
}

void massFromPlates(const ScaleConfig& c, const io::MarkerTable& lab_markers, const model::MarkerSet& set,
                    ScaleResult& r, MotionFit& fit) {
  const MotionTrial& m = *c.motion;
  const PlateMass pm =
      motionPlateMass(*m.forces, lab_markers, m.markers, c.lab.worldFromLab(), set, m.start_s, m.end_s, r.warnings);
  r.mass_kg = pm.mass_kg;
  std::ostringstream s;
  s << "force plates (" << m.forces->mot << "): mean vertical force / 9.80665 m/s^2 over " << pm.samples_used << " of "
    << pm.samples_total << " samples, those where every foot the markers put on the ground is on a plate";
  r.mass_source = s.str();
  std::ostringstream note;
  note << pm.excluded.size() << " stance interval(s) without a plate left out";
  for (const auto& [a, b] : pm.excluded) note << " [" << num(a, 2) << ", " << num(b, 2) << " s]";
  fit.mass_note = note.str();
}

// -------------------------------------------------------------------------- frame selection

// Frames of [start, end] in which every landmark marker is present, thinned evenly to at most
// max_frames.
std::vector<int> fitFrames(const io::MarkerTable& table, const ScaleConfig& c, MotionFit& fit) {
  const MotionTrial& m = *c.motion;
  std::vector<int> cols;
  for (const std::string& name : landmarkMarkers(c.landmarks)) {
    const int i = table.markerIndex(name);
    if (i >= 0) cols.push_back(i);  // a marker the trial lacks: ConfigError from computeLandmarks
  }
  std::vector<int> usable;
  int in_span = 0;
  for (int f = 0; f < table.numFrames(); ++f) {
    if (table.times[f] < m.start_s - 1e-9 || table.times[f] > m.end_s + 1e-9) continue;
    ++in_span;
    if (std::all_of(cols.begin(), cols.end(), [&](int i) { return !table.missing(f, i); })) usable.push_back(f);
  }
  fit.frames_skipped = in_span - int(usable.size());
  if (in_span == 0) {
    std::ostringstream msg;
    msg << m.frames_where << ": no frame of " << m.markers << " lies in the configured span " << m.start_s << " - "
        << m.end_s << " s; the trial holds " << table.numFrames() << " frames at "
        << (table.numFrames() ? table.times[0] : 0.0) << " - "
        << (table.numFrames() ? table.times[table.numFrames() - 1] : 0.0) << " s";
    throw config::ConfigError(msg.str());
  }
  if (usable.empty())
    throw config::ConfigError(m.frames_where + ": no frame of " + m.markers + " in the configured span has every " +
                              "landmark marker (" + std::to_string(in_span) + " frames in the span)");
  if (int(usable.size()) <= m.max_frames) return usable;
  std::vector<int> out;
  for (int k = 0; k < m.max_frames; ++k)
    out.push_back(usable[size_t(std::llround(double(k) * double(usable.size() - 1) / double(m.max_frames - 1)))]);
  return out;
}

// The heading rule on the motion: the mean pelvis anterior axis over the fitted frames. A
// subject walking away from the configured forward axis is turned about the vertical, as a
// static trial is (nothing here depends on the heading; the pose fit's pelvis_rotation is
// limited).
double faceMotionForward(io::MarkerTable& table, const std::vector<PelvisFrame>& pelvis, const ScaleConfig& c,
                         std::vector<StaticLandmarks>& lms, std::vector<std::string>& warnings) {
  Vector3d anterior = Vector3d::Zero(), superior = Vector3d::Zero();
  for (const PelvisFrame& p : pelvis) anterior += p.R.col(0), superior += p.R.col(1);
  const Eigen::Matrix3d lab = c.lab.worldFromLab();
  const std::string what = "motion trial " + c.motion->markers;
  const double heading = headingDeg(anterior);
  const std::string up = upWarning(what + ": the mean pelvis superior axis", superior, lab);
  if (!up.empty()) warnings.push_back(up);
  const std::string w = headingWarning(what + " (mean over the fitted frames)", anterior, lab);
  if (w.empty()) return heading;
  warnings.push_back(w +
                     "; rea_scale turns the trial about the vertical to face forward (the calibration does "
                     "not depend on the heading), rea_ik only warns");
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(-heading * M_PI / 180.0, Vector3d::UnitY()).toRotationMatrix();
  rotateToWorld(table, turn);
  for (StaticLandmarks& lm : lms) {
    for (auto& [name, p] : lm.points) p = turn * p;
    lm.pelvis.R = turn * lm.pelvis.R;
    lm.pelvis.origin = turn * lm.pelvis.origin;
  }
  return heading;
}

// ------------------------------------------------------------------------------ dimensions

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double x = q * double(v.size() - 1);
  const size_t i = size_t(std::floor(x));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - double(i)) * (v[j] - v[i]);
}

// Per-frame lengths -> medians (the dimensions) and their spread; the representative landmarks
// are the middle fitted frame's, with each hip centre at the median of its pelvis-frame
// position over the frames (what the model's hip placement reads).
void medianDimensions(const std::vector<StaticLandmarks>& lms, ScaleResult& r, MotionFit& fit) {
  std::map<std::string, std::vector<double>> per_key;
  for (const StaticLandmarks& lm : lms)
    for (const auto& [key, v] : segmentLengths(lm)) per_key[key].push_back(v);
  for (const auto& [key, v] : per_key) {
    fit.lengths[key] = {quantile(v, 0.5), quantile(v, 0.25), quantile(v, 0.75), int(v.size())};
    r.lengths[key] = fit.lengths[key].median;
  }
  r.landmarks = lms[lms.size() / 2];
  for (const std::string sx : {"_r", "_l"}) {
    std::vector<double> x, y, z;
    for (const StaticLandmarks& lm : lms) {
      const Vector3d local = lm.pelvis.R.transpose() * (lm.points.at("hip" + sx) - lm.pelvis.origin);
      x.push_back(local.x()), y.push_back(local.y()), z.push_back(local.z());
    }
    const Vector3d median(quantile(x, 0.5), quantile(y, 0.5), quantile(z, 0.5));
    r.landmarks.points["hip" + sx] = r.landmarks.pelvis.toParent(median);
  }
  r.landmarks.notes.push_back(
      "motion fit: landmark points of the middle fitted frame; hip centres at their median "
      "pelvis-frame position; lengths are medians over " +
      std::to_string(lms.size()) + " frames");
}

// ------------------------------------------------------------------------ multi-frame fit

// Measured points the gauge targets need besides the landmarks: the sacrum (or mid-PSIS) and
// the lateral markers of joints placed by a width.
void addGaugePoints(const io::MarkerTable& table, const Eigen::Matrix3Xd& frame, const ScaleConfig& c,
                    StaticLandmarks& lm) {
  const LandmarkInput in{table, frame, c.motion->markers};
  const ScaleLandmarks& l = c.landmarks;
  lm.points["sacrum_mid"] =
      l.sacrum.given() ? in.point(l.sacrum) : Vector3d(0.5 * (in.point(l.right_psis) + in.point(l.left_psis)));
  for (const std::string sx : {"_r", "_l"}) {
    const SideLandmarks& side = sx == "_r" ? l.right : l.left;
    for (const auto& [joint, j] :
         {std::pair<std::string, const JointMarkers*>{"knee", &side.knee}, {"ankle", &side.ankle}})
      if (!j->functional && !j->centre.given() && !j->medial.given())
        lm.points[joint + "_lateral_marker" + sx] = in.point(j->lateral);
  }
}

// Targets that fix what the joint centres leave free when every offset is fitted: without them
// a segment could turn about the line through its joint centres, its markers' offsets turning
// with it, at no cost (the alternation then drifts instead of converging). The pelvis's
// anatomical frame sits where the prior marker set puts it (as the hip placement assumes); a
// femur or tibia turns so that the lateral marker of a width-placed joint lies on the model's
// joint axis, or so that the model's axis is the functional one.
void addGaugeTargets(const model::FullBodyDescription& d, const StaticLandmarks& lm, const PelvisFrame& prior_pelvis,
                     const Vector3d& prior_sacrum, const ScaleConfig& c, FitTargets& t) {
  std::vector<std::pair<model::MarkerDef, Vector3d>> extra;
  auto add = [&](const std::string& name, const std::string& body, const Vector3d& local, const std::string& measured) {
    if (lm.points.count(measured))
      extra.push_back({{"@" + name, body, local, kJointCentreGroup, false}, lm.points.at(measured)});
  };
  add("asis_mid", "pelvis", prior_pelvis.origin, "asis_mid");
  add("sacrum_mid", "pelvis", prior_sacrum, "sacrum_mid");
  for (const std::string sx : {"_r", "_l"}) {
    const SideLandmarks& side = sx == "_r" ? c.landmarks.right : c.landmarks.left;
    const double sign = sx == "_r" ? 1.0 : -1.0;
    for (const auto& [joint, j] :
         {std::pair<std::string, const JointMarkers*>{"knee", &side.knee}, {"ankle", &side.ankle}}) {
      const model::Landmark& centre = d.landmarks.at(joint + sx);
      if (j->functional)
        add(joint + "_axis" + sx, centre.body, centre.position + kAxisTargetM * lateralJointAxis(d, joint, sx),
            joint + "_axis" + sx);
      else if (j->width_m && !j->medial.given() && !j->centre.given())
        add(joint + "_lateral" + sx, centre.body, centre.position + Vector3d(0.0, 0.0, sign * 0.5 * *j->width_m),
            joint + "_lateral_marker" + sx);
    }
  }
  const long n0 = t.frame.cols();
  t.frame.conservativeResize(3, n0 + long(extra.size()));
  for (size_t i = 0; i < extra.size(); ++i) {
    t.set.markers.push_back(extra[i].first);
    t.names.push_back(extra[i].first.name);
    t.frame.col(n0 + long(i)) = extra[i].second;
  }
}

// The fit's state: per-frame poses and the shared offsets (r.markers), and the residuals.
struct MultiFrame {
  std::vector<FitTargets> targets;  // per fitted frame: measured positions incl. joint centres
  std::vector<VecX<double>> q;
  std::vector<IkMarker> fitted;             // the last FrameIk's markers (names, groups)
  std::vector<std::vector<double>> errors;  // per frame, per fitted marker
};

// The fit's marker set: the targets' virtual markers with the current offsets of r.markers.
model::MarkerSet withOffsets(const model::MarkerSet& target_set, const model::MarkerSet& current) {
  model::MarkerSet s = target_set;
  for (model::MarkerDef& m : s.markers) {
    const int i = current.find(m.name);
    if (i >= 0) m.offset = current.markers[size_t(i)].offset;
  }
  return s;
}

void solvePoses(const model::Model& model, const ScaleConfig& c, const model::MarkerSet& current, MultiFrame& mf) {
  const FrameIk ik(model, withOffsets(mf.targets[0].set, current), mf.targets[0].names, fitWeights(c));
  const bool first = mf.q.empty();
  if (first) mf.q.assign(mf.targets.size(), VecX<double>::Zero(model.nv()));
  mf.errors.assign(mf.targets.size(), {});
  for (size_t k = 0; k < mf.targets.size(); ++k) {
    if (first && k > 0) mf.q[k] = mf.q[k - 1];  // warm start from the previous frame
    const IkFrameResult res =
        first && k == 0 ? ik.solveFromScratch(mf.targets[k].frame, mf.q[k]) : ik.solve(mf.targets[k].frame, mf.q[k]);
    mf.errors[k] = res.errors;
  }
  mf.fitted = ik.markers();
}

// With the poses fixed, each offset's least-squares value is the mean over the frames of its
// measured position in its body frame (refineMarkerOffsets' rule). Returns the largest change.
double updateOffsets(const model::Model& model, const io::MarkerTable& table, const std::vector<int>& frames,
                     const MultiFrame& mf, model::MarkerSet& set) {
  std::vector<dynamics::Data<double>> data;
  for (size_t k = 0; k < frames.size(); ++k) {
    data.emplace_back(model);
    dynamics::forwardKinematics(model, model.parameters, data.back(), mf.q[k]);
  }
  double change = 0.0;
  for (model::MarkerDef& m : set.markers) {
    const int col = table.markerIndex(m.name);
    if (col < 0 || m.static_only) continue;
    Vector3d sum = Vector3d::Zero();
    int n = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
      if (table.missing(frames[k], col)) continue;
      sum += linkOffset(model, data[k], m.body, table.frames[frames[k]].col(col));
      ++n;
    }
    if (n == 0) continue;
    const Vector3d next = sum / n;
    change = std::max(change, (next - m.offset).norm());
    m.offset = next;
  }
  return change;
}

std::vector<double> rmsPerMarker(const std::vector<std::vector<double>>& errors, size_t markers) {
  std::vector<double> out(markers, std::nan(""));
  for (size_t i = 0; i < markers; ++i) {
    double sum = 0.0;
    int n = 0;
    for (const auto& e : errors)
      if (std::isfinite(e[i])) sum += e[i] * e[i], ++n;
    if (n > 0) out[i] = std::sqrt(sum / n);
  }
  return out;
}

// The calibrated offsets tracked the way rea_ik does (markers only, no joint-centre targets),
// each frame warm-started from the fit's pose: the "after" residuals and the per-group RMS.
std::map<std::string, double> trackWithOffsets(const model::Model& model, const ScaleConfig& c,
                                               const io::MarkerTable& table, const std::vector<int>& frames,
                                               const MultiFrame& mf, const model::MarkerSet& set, MotionFit& fit) {
  const FrameIk ik(model, set, table.names, fitWeights(c));
  IkSequence seq;
  seq.errors.resize(long(frames.size()), long(ik.markers().size()));
  for (const IkMarker& m : ik.markers()) seq.markers.push_back(m.name), seq.groups.push_back(m.group);
  std::vector<std::vector<double>> errors;
  for (size_t k = 0; k < frames.size(); ++k) {
    VecX<double> q = mf.q[k];
    const IkFrameResult res = ik.solve(table.frames[frames[k]], q);
    errors.push_back(res.errors);
    for (size_t i = 0; i < res.errors.size(); ++i) seq.errors(long(k), long(i)) = res.errors[i];
  }
  for (const std::string& g : reportGroups()) {
    const ErrorStats st = groupStats(seq, g);
    if (st.samples > 0) fit.group_rms[g] = st.rms;
  }
  const std::vector<double> rms = rmsPerMarker(errors, ik.markers().size());
  std::map<std::string, double> out;
  for (size_t i = 0; i < rms.size(); ++i) out[ik.markers()[i].name] = rms[i];
  return out;
}

void multiFrameFit(const model::Model& model, const ScaleConfig& c, const model::MarkerSet& prior_set,
                   const io::MarkerTable& table, const std::vector<int>& frames,
                   const std::vector<StaticLandmarks>& lms, ScaleResult& r, MotionFit& fit) {
  MultiFrame mf;
  const PelvisFrame prior_pelvis = priorPelvisFrame(prior_set, c.landmarks);
  auto offset = [&](const MarkerField& f) { return prior_set.markers[size_t(prior_set.find(f.marker))].offset; };
  const ScaleLandmarks& l = c.landmarks;
  const Vector3d prior_sacrum =
      l.sacrum.given() ? offset(l.sacrum) : Vector3d(0.5 * (offset(l.right_psis) + offset(l.left_psis)));
  for (size_t k = 0; k < frames.size(); ++k) {
    mf.targets.push_back(fitTargets(prior_set, r.description, lms[k], table, table.frames[frames[k]]));
    addGaugeTargets(r.description, lms[k], prior_pelvis, prior_sacrum, c, mf.targets.back());
  }
  r.markers = prior_set;
  r.markers.model = std::filesystem::path(c.output_urdf).filename().string();
  std::vector<double> before;
  for (fit.iterations = 1; fit.iterations <= c.motion->iterations; ++fit.iterations) {
    solvePoses(model, c, r.markers, mf);
    if (before.empty()) before = rmsPerMarker(mf.errors, mf.fitted.size());
    fit.last_offset_change_m = updateOffsets(model, table, frames, mf, r.markers);
    if (1000.0 * fit.last_offset_change_m < c.motion->tolerance_mm) {
      fit.converged = true;
      break;
    }
  }
  fit.iterations = std::min(fit.iterations, c.motion->iterations);
  solvePoses(model, c, r.markers, mf);  // poses for the final offsets
  const std::vector<double> targets_after = rmsPerMarker(mf.errors, mf.fitted.size());
  const std::map<std::string, double> after = trackWithOffsets(model, c, table, frames, mf, r.markers, fit);
  for (size_t i = 0; i < mf.fitted.size(); ++i) {
    const IkMarker& m = mf.fitted[i];
    const bool virt = m.group == kJointCentreGroup || m.group == kFootLandmarkGroup;
    const auto it = after.find(m.name);
    // A joint-centre target's "before" column holds its RMS over the frames with the final offsets.
    r.residuals.push_back(
        {m.name, virt ? targets_after[i] : before[i], it != after.end() ? it->second : std::nan(""), virt});
  }
  for (const model::MarkerDef& m : r.markers.markers)
    (table.markerIndex(m.name) >= 0 && !m.static_only ? r.moved : r.kept).push_back(m.name);
  r.frames_refit = int(frames.size());
  r.frames_averaged = int(frames.size());
  if (!fit.converged)
    r.warnings.push_back("motion fit: the marker offsets still moved " + num(1000.0 * fit.last_offset_change_m, 2) +
                         " mm in the last of " + std::to_string(c.motion->iterations) +
                         " pose/offset alternations (motion_trial.iterations, tolerance_mm)");
}

// Lengths that vary over the frames more than a rigid segment can: a landmark marker that
// slides (soft tissue) or a joint centre the width rule misplaces in some poses.
void warnLengthSpread(const MotionFit& fit, ScaleResult& r) {
  for (const auto& [name, s] : fit.lengths) {
    if (name.find("width") != std::string::npos || s.median <= 0.0) continue;
    const double iqr = s.q75 - s.q25;
    if (iqr > 0.05 * s.median)
      r.warnings.push_back("motion fit: " + name + " varies over the frames (interquartile range " +
                           num(1000.0 * iqr, 1) + " mm, " + num(100.0 * iqr / s.median, 1) + " % of its median " +
                           num(s.median, 4) + " m): check the landmark markers that define it");
  }
}

bool anyFunctional(const ScaleLandmarks& lm) {
  for (const SideLandmarks* s : {&lm.right, &lm.left})
    if (s->knee.functional || s->ankle.functional) return true;
  return false;
}

void configMass(const ScaleConfig& c, ScaleResult& r) {
  if (!c.mass_kg) return;
  r.mass_kg = *c.mass_kg;
  r.mass_source = "config (" + c.source + ")";
}

ScaleResult calibrateOverMotion(const ScaleConfig& c, io::MarkerTable table, const io::MarkerTable& lab_markers,
                                ScaleResult r, MotionFit fit) {
  const std::vector<int> frames = fitFrames(table, c, fit);
  std::vector<StaticLandmarks> lms;
  std::vector<PelvisFrame> pelvis;
  for (int f : frames) {
    lms.push_back(computeLandmarks(LandmarkInput{table, table.frames[f], c.motion->markers}, c.landmarks));
    pelvis.push_back(lms.back().pelvis);
  }
  r.heading_deg = faceMotionForward(table, pelvis, c, lms, r.warnings);
  const model::MarkerSet prior_set = model::loadMarkerSet(c.marker_set);
  for (size_t k = 0; k < frames.size(); ++k) addGaugePoints(table, table.frames[frames[k]], c, lms[k]);
  functionalJoints(table, frames, c, prior_set, lms, fit);
  fit.source = MotionFit::Source::Motion;
  fit.span_start = table.times[frames.front()];
  fit.span_end = table.times[frames.back()];
  for (int f : frames) fit.frame_times.push_back(table.times[f]);
  listUnusedMarkers(table, prior_set, c, r);
  configMass(c, r);
  if (!c.mass_kg && c.force_plates) {
    r.mass_kg = forcePlateMass(*c.force_plates, fit.span_start, fit.span_end);
    r.mass_source = "force plates: mean vertical force over the fitted span (" + c.force_plates->file + ")";
  } else if (!c.mass_kg) {
    massFromPlates(c, lab_markers, prior_set, r, fit);
  }
  medianDimensions(lms, r, fit);
  checkPlausibility(c, r);
  warnLengthSpread(fit, r);
  model::SubjectSpec spec = c.subject;
  spec.mass_kg = r.mass_kg;
  spec.measured = measuredDimensions(r, priorPelvisFrame(prior_set, c.landmarks));
  r.description = model::describeFullBody(spec);
  r.urdf = model::toUrdf(r.description);
  const model::Model model = model::loadUrdfString(r.urdf, spec.name.empty() ? "<scaled model>" : spec.name);
  prior_set.checkAgainst(model);
  multiFrameFit(model, c, prior_set, table, frames, lms, r, fit);
  r.motion = fit;
  return r;
}

}  // namespace

ScaleResult calibrateFromMotion(const ScaleConfig& c) {
  const MotionTrial& m = *c.motion;
  ScaleResult r;
  const io::MarkerTable lab_markers = readMarkerFile(m.markers, &r.warnings);
  io::MarkerTable table = lab_markers;
  rotateToWorld(table, c.lab.worldFromLab());
  MotionFit fit;
  StaticTrial standing;
  if (m.standing_auto && anyFunctional(c.landmarks)) {
    fit.standing_note = "not searched: a functional joint centre needs the motion, a standing span has none";
    return calibrateOverMotion(c, std::move(table), lab_markers, std::move(r), std::move(fit));
  }
  if (m.standing_auto) {
    const StandingSpan span = findStandingSpan(table, m.start_s, m.end_s, m.standing_min_s, m.standing_motion_mm);
    if (!span.found()) {
      fit.standing_note = "no span of " + num(m.standing_min_s, 1) + " s or longer with every marker within " +
                          num(m.standing_motion_mm, 1) + " mm RMS of its mean: multi-frame fit over the motion";
      return calibrateOverMotion(c, std::move(table), lab_markers, std::move(r), std::move(fit));
    }
    fit.source = MotionFit::Source::Standing;
    fit.span_start = span.start;
    fit.span_end = span.end;
    fit.standing_note = "standing span " + num(span.start, 2) + " - " + num(span.end, 2) + " s (" +
                        std::to_string(span.frames) + " frames, largest RMS marker motion " + num(span.worst_mm, 1) +
                        " mm) used as the static trial";
    standing.table = std::move(table);
    standing.avg = averageFrames(standing.table, span.start, span.end, m.frames_where, m.markers);
    faceForward(standing, c, m.markers, r.warnings);
    configMass(c, r);
    if (!c.mass_kg && !c.force_plates) massFromPlates(c, lab_markers, model::loadMarkerSet(c.marker_set), r, fit);
    r = calibrateStatic(c, standing, m.markers, std::move(r));
    r.motion = fit;
    return r;
  }
  fit.standing_note = "standing: off: multi-frame fit over the motion";
  return calibrateOverMotion(c, std::move(table), lab_markers, std::move(r), std::move(fit));
}

}  // namespace detail

}  // namespace rea::prep
