#include "rea/trial/trial_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "rea/io/format.hpp"
#include "rea/trial/heading.hpp"
#include "rea/trial/rigid_fit.hpp"

namespace rea::prep {

namespace {

using io::formatNumber;

constexpr double kOrphanMin = 0.05;    // s: a contact's part with no stance shorter than this is timing
constexpr double kStanceSlack = 0.05;  // s: marker stances are that accurate at their ends
constexpr double kFootReach = 0.25;    // m, COP to the foot markers' centroid
constexpr double kWalkingSpeed = 0.3;  // m/s: slower (treadmill, standing) gives no direction

std::string interval(double a, double b) { return formatNumber(a, "%.3f") + "-" + formatNumber(b, "%.3f") + " s"; }

int nearestIndex(const Eigen::VectorXd& times, double t) {
  const double* begin = times.data();
  const double* end = begin + times.size();
  const double* it = std::lower_bound(begin, end, t);
  if (it == end) return int(times.size()) - 1;
  if (it != begin && t - *(it - 1) < *it - t) --it;
  return int(it - begin);
}

bool inAny(const std::vector<std::pair<double, double>>& intervals, double t) {
  for (const auto& [a, b] : intervals)
    if (t >= a - 1e-9 && t <= b + 1e-9) return true;
  return false;
}

// Stances of the whole trial when it has them, else detected in the window with `feet`.
std::vector<Stance> stancesOf(const Trial& trial, const std::vector<FootTrack>& feet) {
  if (trial.stancesOfWholeTrial) return trial.stances;
  std::vector<Stance> out = detectStances(trial.markers, feet);
  measureStances(out, trial.loads, trial.loaded);
  return out;
}

std::string unmeasuredWarning(const Trial& trial, const Stance& s) {
  std::string w = s.body + " stands on the ground " + interval(s.start, s.end) + " (foot markers; lowest marker " +
                  formatNumber(s.floor_height, "%.3f") + " m) with no force plate under it (a load on " + s.body +
                  " carries weight over " + formatNumber(100 * s.coverage, "%.0f") + " % of it)";
  if (trial.hasForces() && s.end > trial.window.start && s.start < trial.window.end)
    w += ", inside the window: those samples are left out of the force-plate mass";
  return w;
}

// Parts of [a, b] longer than kOrphanMin that no interval of `covered` touches.
std::vector<std::pair<double, double>> uncovered(double a, double b, std::vector<std::pair<double, double>> covered) {
  std::sort(covered.begin(), covered.end());
  std::vector<std::pair<double, double>> out;
  double from = a;
  for (const auto& [c0, c1] : covered) {
    if (c1 < from || c0 > b) continue;
    if (c0 - from > kOrphanMin) out.emplace_back(from, c0);
    from = std::max(from, c1);
  }
  if (b - from > kOrphanMin) out.emplace_back(from, b);
  return out;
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

FootMarkers footMarkers(const model::MarkerSet& set) {
  FootMarkers out;
  for (const model::MarkerDef& m : set.markers) {
    if (m.group != "foot" || m.static_only) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& f) { return f.first == m.body; });
    if (it == out.end()) it = out.insert(out.end(), {m.body, {}});
    it->second.push_back(m.name);
  }
  return out;
}

std::vector<std::pair<double, double>> stanceIntervals(const io::MarkerTable& m, const FootTrack& foot) {
  std::vector<std::pair<double, double>> out;
  for (const Stance& s : detectStances(m, {foot})) out.emplace_back(s.start, s.end);
  return out;
}

PlateMass plateMass(const Trial& trial, const std::vector<FootTrack>& feet, double g) {
  PlateMass out;
  out.samples_total = trial.loads.numSamples();
  if (trial.loads.forces.empty() || out.samples_total == 0) return out;
  const double first = trial.loads.times[0], last = trial.loads.times[out.samples_total - 1];
  for (const Stance& s : stancesOf(trial, feet)) {
    if (s.measured || s.end < first || s.start > last) continue;
    const double a = std::max(s.start, first), b = std::min(s.end, last);
    out.excluded.emplace_back(a, b);
    out.warnings.push_back(s.body + " stands on the ground " + interval(a, b) +
                           " (foot markers) with no force plate under it: those samples are left out of the "
                           "force-plate mass");
  }
  const Eigen::Matrix3Xd total = trial.loads.totalForce();
  double sum = 0.0;
  for (int k = 0; k < out.samples_total; ++k) {
    if (inAny(out.excluded, trial.loads.times[k])) continue;
    sum += total(1, k);
    ++out.samples_used;
  }
  if (out.samples_used > 0) out.mass_kg = sum / out.samples_used / g;
  return out;
}

ContactCheck checkContacts(const Trial& trial, const std::vector<FootTrack>& feet) {
  ContactCheck out;
  out.stances = stancesOf(trial, feet);
  for (const Stance& s : out.stances)
    if (!s.measured && trial.hasForces()) out.warnings.push_back(unmeasuredWarning(trial, s));
  std::vector<std::string> tracked;
  for (const FootTrack& f : feet) tracked.push_back(f.body);
  for (const Stance& s : out.stances) tracked.push_back(s.body);
  if (tracked.empty()) return out;
  const double markersFrom = trial.stancesOfWholeTrial ? trial.markersStart : trial.markers.times[0];
  const double markersTo =
      trial.stancesOfWholeTrial ? trial.markersEnd : trial.markers.times[trial.markers.numFrames() - 1];
  for (size_t i = 0; i < trial.events.size() && i < trial.loads.forces.size(); ++i) {
    const io::AppliedForce& load = trial.loads.forces[i];
    if (std::find(tracked.begin(), tracked.end(), load.body) == tracked.end()) {
      out.warnings.push_back("load " + load.name + " acts on " + load.body +
                             ", which no foot markers track: its contacts are not checked against the markers");
      continue;
    }
    std::vector<std::pair<double, double>> covered;
    for (const Stance& s : out.stances)
      if (s.body == load.body) covered.emplace_back(s.start - kStanceSlack, s.end + kStanceSlack);
    for (const Contact& c : trial.events[i].contacts) {
      const double a = std::max(c.start, markersFrom), b = std::min(c.end, markersTo);
      if (b <= a) continue;
      for (const auto& [u0, u1] : uncovered(a, b, covered)) {
        out.orphans.push_back({load.name, load.body, u0, u1});
        out.warnings.push_back("load " + load.name + " carries weight " + interval(u0, u1) + " while no foot of " +
                               load.body + " stands on the ground (foot markers): check trial.forces");
      }
    }
  }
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
                             formatNumber(kFootReach, "%.3g") + " m of the centre of pressure (c3d_plates: auto)");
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
         formatNumber(speed, "%.2f") + " m/s, not along the configured forward axis " +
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
    add(upWarning(trial.settings.forcesFile + ": the mean ground reaction", trial.loads.totalForce().rowwise().mean(),
                  lab));
  Eigen::Matrix3d R;
  int frame = 0;
  if (pelvisAxes(trial.markers, set, R, frame)) {
    const std::string what =
        trial.settings.markersFile + " at " + formatNumber(trial.markers.times[frame], "%.3f") + " s";
    add(upWarning(what + ": the pelvis superior axis (pelvis markers)", R.col(1), lab));
    add(headingWarning(what, R.col(0), lab));
  }
  add(walkingDirection(trial, set));
  return out;
}

}  // namespace rea::prep
