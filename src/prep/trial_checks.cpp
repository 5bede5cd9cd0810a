#include "rea/prep/trial_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "rea/prep/heading.hpp"
#include "rea/prep/ik.hpp"

namespace rea::prep {

namespace {

constexpr double kContactHeight = 0.04;   // m above the marker's lowest height
constexpr double kContactSpeed = 1.0;     // m/s, horizontal (a swinging foot moves 3-6 m/s)
constexpr double kMinStance = 0.1;        // s
constexpr double kFootReach = 0.25;       // m, COP to the foot markers' centroid
constexpr double kWalkingSpeed = 0.3;     // m/s: slower (treadmill, standing) gives no direction

std::string num(double v, const char* format = "%.3g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string interval(double a, double b) { return num(a, "%.3f") + "-" + num(b, "%.3f") + " s"; }

int nearestIndex(const Eigen::VectorXd& times, double t) {
  const double* begin = times.data();
  const double* end = begin + times.size();
  const double* it = std::lower_bound(begin, end, t);
  if (it == end) return int(times.size()) - 1;
  if (it != begin && t - *(it - 1) < *it - t) --it;
  return int(it - begin);
}

bool footOnGround(const io::MarkerTable& m, const FootTrack& foot, const std::vector<double>& lowest, int f) {
  const int last = m.numFrames() - 1;
  const int a = std::max(0, f - 1), b = std::min(last, f + 1);
  for (size_t k = 0; k < foot.columns.size(); ++k) {
    const int c = foot.columns[k];
    if (m.missing(f, c) || m.missing(a, c) || m.missing(b, c) || b == a) continue;
    const Eigen::Vector3d v = (m.frames[b].col(c) - m.frames[a].col(c)) / (m.times[b] - m.times[a]);
    if (m.frames[f](1, c) < lowest[k] + kContactHeight && std::hypot(v.x(), v.z()) < kContactSpeed) return true;
  }
  return false;
}

bool inAny(const std::vector<std::pair<double, double>>& intervals, double t) {
  for (const auto& [a, b] : intervals)
    if (t >= a - 1e-9 && t <= b + 1e-9) return true;
  return false;
}

bool loadedIn(const Trial& trial, const std::string& body, double a, double b) {
  for (size_t i = 0; i < trial.loads.forces.size(); ++i) {
    if (trial.loads.forces[i].body != body) continue;
    for (int s = 0; s < trial.loads.numSamples(); ++s)
      if (trial.loads.times[s] >= a && trial.loads.times[s] <= b && trial.loaded[i][s]) return true;
  }
  return false;
}

}  // namespace

std::vector<FootTrack> footTracks(const model::MarkerSet& set, const std::vector<std::string>& names) {
  std::map<std::string, FootTrack> feet;
  for (const model::MarkerDef& m : set.markers) {
    if (m.group != "foot") continue;
    const auto it = std::find(names.begin(), names.end(), m.name);
    if (it == names.end()) continue;
    feet[m.body].body = m.body;
    feet[m.body].columns.push_back(int(it - names.begin()));
  }
  std::vector<FootTrack> out;
  for (auto& [body, track] : feet) out.push_back(track);
  return out;
}

std::vector<std::pair<double, double>> stanceIntervals(const io::MarkerTable& m, const FootTrack& foot) {
  std::vector<double> lowest(foot.columns.size(), std::numeric_limits<double>::infinity());
  for (int f = 0; f < m.numFrames(); ++f)
    for (size_t k = 0; k < foot.columns.size(); ++k)
      if (!m.missing(f, foot.columns[k])) lowest[k] = std::min(lowest[k], m.frames[f](1, foot.columns[k]));
  std::vector<std::pair<double, double>> out;
  int start = -1;
  for (int f = 0; f <= m.numFrames(); ++f) {
    const bool on = f < m.numFrames() && footOnGround(m, foot, lowest, f);
    if (on && start < 0) start = f;
    if (!on && start >= 0) {
      if (m.times[f - 1] - m.times[start] >= kMinStance) out.emplace_back(m.times[start], m.times[f - 1]);
      start = -1;
    }
  }
  return out;
}

PlateMass plateMass(const Trial& trial, const std::vector<FootTrack>& feet, double g) {
  PlateMass out;
  out.samples_total = trial.loads.numSamples();
  if (trial.loads.forces.empty() || out.samples_total == 0) return out;
  for (const FootTrack& foot : feet)
    for (const auto& [a, b] : stanceIntervals(trial.markers, foot)) {
      if (loadedIn(trial, foot.body, a, b)) continue;
      out.excluded.emplace_back(a, b);
      out.warnings.push_back(foot.body + " stands on the ground " + interval(a, b) +
                             " (foot markers) with no force plate under it: those samples are left out of the "
                             "force-plate mass");
    }
  const Eigen::Matrix3Xd total = trial.loads.totalForce();
  double sum = 0.0;
  for (int s = 0; s < out.samples_total; ++s) {
    if (inAny(out.excluded, trial.loads.times[s])) continue;
    sum += total(1, s);
    ++out.samples_used;
  }
  if (out.samples_used > 0) out.mass_kg = sum / out.samples_used / g;
  return out;
}

std::string footOverCop(const io::MarkerTable& markers, const std::vector<FootTrack>& feet, const Eigen::Vector3d& cop,
                        double time) {
  if (!cop.allFinite() || markers.numFrames() == 0) return "";
  const int f = nearestIndex(markers.times, time);
  std::string best;
  double best_distance = kFootReach;
  for (const FootTrack& foot : feet) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int n = 0;
    for (int c : foot.columns)
      if (!markers.missing(f, c)) centroid += markers.frames[f].col(c), ++n;
    if (n == 0) continue;
    centroid /= n;
    const double d = std::hypot(centroid.x() - cop.x(), centroid.z() - cop.z());
    if (d < best_distance) best_distance = d, best = foot.body;
  }
  return best;
}

std::vector<std::string> checkPlateFeet(const Trial& trial, const std::vector<FootTrack>& feet) {
  std::vector<std::string> out;
  const io::MarkerTable& m = trial.markers;
  if (m.numFrames() == 0 || trial.loads.numSamples() == 0) return out;
  for (size_t i = 0; i < trial.loads.forces.size() && i < trial.events.size(); ++i) {
    const io::AppliedForce& load = trial.loads.forces[i];
    for (const Contact& c : trial.events[i].contacts) {
      const double mid = 0.5 * (c.start + c.end);
      if (mid < m.times[0] || mid > m.times[m.numFrames() - 1]) continue;
      const int s = nearestIndex(trial.loads.times, mid);
      const std::string foot = footOverCop(m, feet, load.point.col(s), mid);
      if (foot.empty() || foot == load.body) continue;
      out.push_back(load.name + " contact " + interval(c.start, c.end) + ": the centre of pressure lies under " + foot +
                    "'s markers, but the load is configured on " + load.body +
                    "; check trial.forces (c3d_plates: auto assigns each contact to the foot over it)");
    }
  }
  return out;
}

io::GroundReactions assignPlatesToFeet(const io::GroundReactions& loads, const io::MarkerTable& markers,
                                       const std::vector<FootTrack>& feet, const EventOptions& events) {
  io::GroundReactions out;
  out.times = loads.times;
  for (const io::AppliedForce& load : loads.forces) {
    if (load.body != "auto") {
      out.forces.push_back(load);
      continue;
    }
    io::GroundReactions one;
    one.times = loads.times;
    one.forces = {load};
    // Each sample goes to the foot of the nearest contact in time, so a plate that only one
    // foot touches keeps its load unchanged (sub-threshold edges included).
    std::vector<std::pair<const Contact*, std::string>> assigned;
    const std::vector<FootEvents> contacts = detectGaitEvents(one, events);
    for (const Contact& c : contacts[0].contacts) {
      const double mid = 0.5 * (c.start + c.end);
      const std::string foot = footOverCop(markers, feet, load.point.col(nearestIndex(loads.times, mid)), mid);
      if (foot.empty())
        throw io::InputError(load.name + " contact " + interval(c.start, c.end) + ": no foot's markers within " +
                             num(kFootReach) + " m of the centre of pressure (c3d_plates: auto)");
      assigned.emplace_back(&c, foot);
    }
    if (assigned.empty()) continue;  // never loaded: no foot to give it to
    std::map<std::string, std::vector<int>> samples_of;
    for (int s = 0; s < loads.numSamples(); ++s) {
      const double t = loads.times[s];
      double nearest = std::numeric_limits<double>::infinity();
      std::string foot;
      for (const auto& [c, f] : assigned) {
        const double d = t < c->start ? c->start - t : (t > c->end ? t - c->end : 0.0);
        if (d < nearest) nearest = d, foot = f;
      }
      samples_of[foot].push_back(s);
    }
    for (const auto& [foot, samples] : samples_of) {
      io::AppliedForce part = load;
      part.body = foot;
      if (samples_of.size() > 1) part.name = load.name + "_" + foot;
      part.force.setZero();
      part.torque.setZero();
      part.point.setConstant(std::numeric_limits<double>::quiet_NaN());
      for (int s : samples) {
        part.force.col(s) = load.force.col(s);
        part.torque.col(s) = load.torque.col(s);
        part.point.col(s) = load.point.col(s);
      }
      out.forces.push_back(part);
    }
  }
  return out;
}

namespace {

// Body axes of the pelvis in the model frame from its markers in the first frame where at
// least three are present; false if none.
bool pelvisAxes(const io::MarkerTable& m, const model::MarkerSet& set, Eigen::Matrix3d& R, int& frame) {
  for (frame = 0; frame < m.numFrames(); ++frame) {
    std::vector<Vec3<double>> local, measured;
    for (const model::MarkerDef& d : set.markers) {
      const int c = d.body == "pelvis" && !d.static_only ? m.markerIndex(d.name) : -1;
      if (c < 0 || m.missing(frame, c)) continue;
      local.push_back(d.offset);
      measured.push_back(m.frames[frame].col(c));
    }
    const RigidFit fit = fitRigidBody(local, measured);
    if (fit.ok) {
      R = fit.R;
      return true;
    }
  }
  return false;
}

std::string walkingDirection(const Trial& trial, const model::MarkerSet& set) {
  const io::MarkerTable& m = trial.markers;
  std::vector<int> columns;
  for (const model::MarkerDef& d : set.markers)
    if (d.body == "pelvis" && m.markerIndex(d.name) >= 0) columns.push_back(m.markerIndex(d.name));
  const int last = m.numFrames() - 1;
  Eigen::Vector3d moved = Eigen::Vector3d::Zero();
  int n = 0;
  for (int c : columns)
    if (!m.missing(0, c) && !m.missing(last, c)) moved += m.frames[last].col(c) - m.frames[0].col(c), ++n;
  if (n == 0 || last < 1) return "";
  const Eigen::Vector3d v(moved.x() / n, 0.0, moved.z() / n);
  const double speed = v.norm() / (m.times[last] - m.times[0]);
  if (speed < kWalkingSpeed || std::abs(headingDeg(v)) <= kHeadingWarnDeg) return "";
  const Eigen::Matrix3d& lab = trial.settings.labToModel;
  return trial.settings.markersFile + ": the pelvis markers move along lab " + labAxisOf(v, lab) + " at " +
         num(speed, "%.2f") + " m/s, not along the configured forward axis " +
         labAxisOf(Eigen::Vector3d::UnitX(), lab) + "; the data suggest lab_frame.forward: " + labAxisOf(v, lab);
}

}  // namespace

std::vector<std::string> checkLabAxes(const Trial& trial, const model::MarkerSet& set) {
  std::vector<std::string> out;
  const Eigen::Matrix3d& lab = trial.settings.labToModel;
  auto add = [&](const std::string& w) {
    if (!w.empty()) out.push_back(w);
  };
  if (trial.hasForces() && trial.loads.numSamples() > 0)
    add(upWarning(trial.settings.forcesFile + ": the mean ground reaction",
                  trial.loads.totalForce().rowwise().mean(), lab));
  Eigen::Matrix3d R;
  int frame = 0;
  if (pelvisAxes(trial.markers, set, R, frame)) {
    const std::string what = trial.settings.markersFile + " at " + num(trial.markers.times[frame], "%.3f") + " s";
    add(upWarning(what + ": the pelvis superior axis (pelvis markers)", R.col(1), lab));
    add(headingWarning(what, R.col(0), lab));
  }
  add(walkingDirection(trial, set));
  return out;
}

}  // namespace rea::prep
