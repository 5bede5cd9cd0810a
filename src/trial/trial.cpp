#include "rea/trial/trial.hpp"

#include "rea/io/c3d.hpp"
#include "rea/io/trc.hpp"
#include "rea/trial/filter.hpp"
#include "rea/trial/frames.hpp"
#include "rea/trial/markers.hpp"
#include "rea/trial/plausibility.hpp"
#include "rea/trial/trial_checks.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "rea/io/format.hpp"

namespace rea::prep {
namespace {

using io::formatNumber;

using config::ConfigError;
using config::ConfigNode;

constexpr double kSlack = 1e-4;  // s; rounded time columns

std::string range(double a, double b) { return formatNumber(a) + "-" + formatNumber(b) + " s"; }

// c3d_plates: auto: every plate of the file, body "auto" until conditionTrial assigns its
// contacts to the feet (forces.feet or the marker set's).
io::GroundReactions autoPlates(const ForcesSpec& f, const std::string& c3d, io::Warnings* warnings) {
  io::C3dReadOptions options;
  options.computeForcePlates = false;
  std::vector<std::pair<int, std::string>> all;
  const io::C3dFile file = io::readC3d(c3d, nullptr, options);
  const io::C3dParameter* used = file.parameter("FORCE_PLATFORM", "USED");
  const int count = used && !used->numbers.empty() ? static_cast<int>(used->numbers[0]) : 0;
  for (int p = 1; p <= count; ++p) all.emplace_back(p, "auto");
  if (all.empty()) throw ConfigError(f.platesWhere + ": " + c3d + " has no force plates (FORCE_PLATFORM:USED)");
  return groundReactionsFromC3d(c3d, all, warnings);
}

io::GroundReactions motLoads(const ForcesSpec& f, io::Warnings* warnings) {
  const io::Storage st = io::readStorage(f.mot, warnings);
  std::vector<std::pair<std::string, std::string>> groups = f.groups;
  if (f.autoGroups) {
    for (const std::string& prefix : io::groundReactionPrefixes(st)) groups.emplace_back(prefix, "auto");
    if (groups.empty()) {
      std::string columns;
      for (const std::string& l : st.labels) columns += (columns.empty() ? "" : ", ") + l;
      throw io::InputError(f.mot +
                           ": no ground-reaction column group (<prefix>ground_force_vx/vy/vz with "
                           "<prefix>ground_force_px/py/pz) for " +
                           f.loadsWhere + ": auto; its columns: " + (columns.empty() ? "none" : columns));
    }
  }
  return io::groundReactionsFromPrefixes(st, groups, f.mot + " (" + f.loadsWhere + ")");
}

io::GroundReactions readForces(const ForcesSpec& f, const std::string& markers_path, TrialSettings& s,
                               io::Warnings* warnings) {
  s.forcesWhere = f.where;
  switch (f.source) {
    case ForcesSpec::Source::C3dPlates: {
      const std::string c3d = f.c3d.empty() ? markers_path : f.c3d;
      s.forcesFile = c3d;
      s.forcesWhere = f.platesWhere;
      return f.autoPlates ? autoPlates(f, c3d, warnings) : groundReactionsFromC3d(c3d, f.plates, warnings);
    }
    case ForcesSpec::Source::MotLoads:
      s.forcesFile = f.mot;
      s.forcesWhere = f.loadsWhere;
      return motLoads(f, warnings);
    case ForcesSpec::Source::MotExternalLoads:
      s.forcesFile = f.mot;
      return io::loadGroundReactions(f.externalLoads, f.mot, warnings);
    case ForcesSpec::Source::None:
      break;
  }
  return {};
}

/// forces.free_moments: none — every load's free moment set to zero (force at the COP only).
void dropFreeMoments(io::GroundReactions& loads, const TrialSettings& s, io::Warnings* warnings) {
  if (s.freeMoments) return;
  double largest = 0.0;
  for (io::AppliedForce& f : loads.forces) {
    if (f.torque.size() > 0) largest = std::max(largest, f.torque.colwise().norm().maxCoeff());
    f.torque.setZero();
  }
  if (warnings)
    warnings->push_back(s.forcesFile + ": free moments dropped (forces.free_moments: none; largest " +
                        std::to_string(largest) + " N m)");
}

// Samples [first, last] of `times` covering [start, end] (bracketing, so interpolation works).
std::pair<int, int> coveringSamples(const Eigen::VectorXd& times, double start, double end) {
  int first = 0, last = static_cast<int>(times.size()) - 1;
  while (first + 1 <= last && times[first + 1] <= start + kSlack) ++first;
  while (last - 1 >= first && times[last - 1] >= end - kSlack) --last;
  return {first, last};
}

void cropLoads(Trial& trial, double start, double end) {
  if (trial.loads.numSamples() == 0) return;
  const auto [a, b] = coveringSamples(trial.loads.times, start, end);
  const int n = b - a + 1;
  trial.loads.times = trial.loads.times.segment(a, n).eval();
  for (auto& load : trial.loads.forces) {
    load.force = load.force.middleCols(a, n).eval();
    load.point = load.point.middleCols(a, n).eval();
    load.torque = load.torque.middleCols(a, n).eval();
  }
  for (auto& flags : trial.loaded) flags = std::vector<bool>(flags.begin() + a, flags.begin() + b + 1);
}

void checkInside(const std::string& where, const char* data, double a, double b, double lo, double hi) {
  if (a < lo - kSlack || b > hi + kSlack)
    throw ConfigError(where + ": window " + range(a, b) + " lies outside the " + data + " " + range(lo, hi));
}

Window chooseWindow(const Trial& t, const TrialSettings& s, double mA, double mB) {
  const bool forces = t.hasForces();
  const double fA = forces ? t.loads.times[0] : mA;
  const double fB = forces ? t.loads.times[t.loads.numSamples() - 1] : mB;
  using Kind = TrialSettings::WindowKind;
  if (s.windowKind == Kind::Whole) return {std::max(mA, fA), std::min(mB, fB), "whole trial"};
  if (s.windowKind == Kind::Explicit) {
    checkInside(s.windowWhere, ("marker data of " + s.markersFile).c_str(), s.windowStart, s.windowEnd, mA, mB);
    if (forces)
      checkInside(s.windowWhere, ("force data of " + s.forcesFile).c_str(), s.windowStart, s.windowEnd, fA, fB);
    return {s.windowStart, s.windowEnd, "window " + range(s.windowStart, s.windowEnd)};
  }
  if (s.windowKind == Kind::Auto) {
    if (!t.stancesOfWholeTrial)
      throw ConfigError(s.windowWhere +
                        ": auto needs the feet's markers (forces.feet, or a command with a marker "
                        "set whose foot markers " +
                        s.markersFile + " has)");
    try {
      return autoWindow(t.stances, t.events, {s.autoSpan, s.gaitFoot, std::max(mA, fA), std::min(mB, fB), s.spanMaxS});
    } catch (const io::InputError& e) {
      throw io::InputError(s.windowWhere + ": " + e.what());
    }
  }
  if (s.labEvents) {
    try {
      return cycleFromLabEvents(t.labEvents, s.gaitFoot, std::max(mA, fA), std::min(mB, fB));
    } catch (const io::InputError& e) {
      throw io::InputError(s.windowWhere + ": " + e.what());
    }
  }
  if (!forces) throw ConfigError(s.windowWhere + ": gait_cycle needs force data (trial.forces) or events: c3d");
  try {
    return selectGaitCycle(t.events, t.loads, {s.gaitFoot, mA, mB, fA, fB, s.requireForceData});
  } catch (const io::InputError& e) {
    throw io::InputError(s.windowWhere + ": " + e.what());
  }
}

void filterAll(Trial& t, const TrialSettings& s, io::Warnings* warnings) {
  if (s.markersHz > 0) {
    const double rate = t.markers.rate;
    if (!(s.markersHz < rate / 2))
      throw ConfigError(s.markersHzWhere + ": cutoff " + formatNumber(s.markersHz) +
                        " Hz must be below the Nyquist frequency " + formatNumber(rate / 2) + " Hz of the markers (" +
                        formatNumber(rate) + " Hz, " + s.markersFile + ")");
    filterMarkers(t.markers, s.filterOrder, s.markersHz, warnings);
  }
  if (s.forcesHz > 0 && t.hasForces()) {
    double rate = 0;
    try {
      rate = uniformRate(t.loads.times, s.forcesFile);
    } catch (const std::invalid_argument& e) {
      throw io::InputError(std::string(e.what()) + " (cannot filter)");
    }
    if (!(s.forcesHz < rate / 2))
      throw ConfigError(s.forcesHzWhere + ": cutoff " + formatNumber(s.forcesHz) +
                        " Hz must be below the Nyquist frequency " + formatNumber(rate / 2) + " Hz of the forces (" +
                        formatNumber(rate) + " Hz, " + s.forcesFile + ")");
    filterGroundReactions(t.loads, s.filterOrder, s.forcesHz, t.loaded, warnings);
  }
}

void warnNanForces(const io::GroundReactions& loads, const std::string& file, io::Warnings* warnings) {
  for (const auto& load : loads.forces) {
    int bad = 0;
    for (int s = 0; s < loads.numSamples(); ++s) bad += load.force.col(s).allFinite() ? 0 : 1;
    if (bad && warnings)
      warnings->push_back(file + ": load " + load.name + " has " + std::to_string(bad) +
                          " samples with missing (NaN) force, treated as unloaded (zero force)");
  }
}

// The columns of `table` named `names`, in that order (the raw copy of a filtered table).
io::MarkerTable sameMarkers(io::MarkerTable table, const std::vector<std::string>& names) {
  std::vector<int> columns;
  for (const std::string& n : names) columns.push_back(table.markerIndex(n));
  for (Eigen::Matrix3Xd& f : table.frames) {
    Eigen::Matrix3Xd kept(3, long(columns.size()));
    for (size_t k = 0; k < columns.size(); ++k) kept.col(long(k)) = f.col(columns[k]);
    f = kept;
  }
  table.names = names;
  return table;
}

bool isFootStrike(const std::string& label) {
  std::string l;
  for (char c : label) l.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return l == "foot strike" || l == "heel strike" || l == "foot_strike" || l == "heel_strike";
}

bool sideMatches(const std::string& context, const std::string& foot) {
  std::string c;
  for (char ch : context) c.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  return foot == "first" ? (c == "right" || c == "left") : c == foot;
}

// forces.feet names markers the file must have (a typo would silently lose a foot).
void checkConfiguredFeet(const io::MarkerTable& markers, const TrialSettings& s) {
  for (const auto& [body, names] : s.autoFeet)
    for (const std::string& n : names)
      if (markers.markerIndex(n) < 0)
        throw ConfigError(s.forcesWhere + ": feet." + body + " names marker '" + n + "', which " + s.markersFile +
                          " does not have");
}

const FootMarkers& feetOf(const TrialSettings& s) { return s.autoFeet.empty() ? s.markerSetFeet : s.autoFeet; }

bool hasAutoLoads(const io::GroundReactions& loads) {
  return std::any_of(loads.forces.begin(), loads.forces.end(),
                     [](const io::AppliedForce& f) { return f.body == "auto"; });
}

io::GroundReactions assignAutoPlates(const io::GroundReactions& loads, const io::MarkerTable& markers,
                                     const TrialSettings& s) {
  const std::vector<FootTrack> feet = bindFeet(feetOf(s), markers);
  if (feet.empty())
    throw ConfigError(s.forcesWhere +
                      ": auto needs the feet's markers: forces.feet {body: [markers]}, or a "
                      "command with a marker set whose foot markers " +
                      s.markersFile + " has");
  try {
    return assignPlatesToFeet(loads, markers, feet, s.events);
  } catch (const io::InputError& e) {
    throw io::InputError(s.forcesFile + ": " + e.what());
  }
}

// Stances over the whole trial (before cropping) from the unfiltered markers, so heel strike
// and toe-off keep their timing, measured against the unfiltered loaded flags.
void detectTrialStances(Trial& t, const TrialSettings& s) {
  const std::vector<FootTrack> feet = bindFeet(feetOf(s), t.markers);
  t.stancesOfWholeTrial = !feet.empty();
  t.stances = detectStances(t.markers, feet);
  measureStances(t.stances, t.loads, t.loaded);
}

}  // namespace

Window cycleFromLabEvents(const std::vector<io::C3dEvent>& events, const std::string& foot, double start, double end) {
  std::vector<std::pair<double, std::string>> strikes;  // time, side
  std::string found;
  for (const io::C3dEvent& e : events) {
    found += (found.empty() ? "" : ", ") + e.context + " " + e.label + " " + formatNumber(e.time) + " s";
    if (isFootStrike(e.label) && sideMatches(e.context, foot)) strikes.emplace_back(e.time, e.context);
  }
  std::sort(strikes.begin(), strikes.end());
  for (size_t a = 0; a < strikes.size(); ++a) {
    if (strikes[a].first < start - kSlack) continue;
    for (size_t b = a + 1; b < strikes.size(); ++b) {
      if (strikes[b].second != strikes[a].second) continue;
      if (strikes[b].first > end + kSlack) break;
      return {strikes[a].first, strikes[b].first,
              strikes[a].second + " gait cycle " + range(strikes[a].first, strikes[b].first) + " (C3D events)"};
    }
  }
  throw io::InputError("gait cycle from the C3D events: no two " + foot + " foot strikes inside the data " +
                       range(start, end) + "; events found: " + (found.empty() ? "none" : found));
}

io::GroundReactions groundReactionsFromC3d(const std::string& path,
                                           const std::vector<std::pair<int, std::string>>& plates,
                                           io::Warnings* warnings) {
  const io::C3dFile c3d = io::readC3d(path, warnings);
  if (c3d.forcePlates.empty() || !(c3d.analogRate > 0))
    throw io::InputError(path + ": no force platforms (FORCE_PLATFORM:USED is 0 or no analogs)");
  io::GroundReactions out;
  const double t0 = c3d.points.times.size() ? c3d.points.times[0] : (c3d.firstFrame - 1) / c3d.points.rate;
  const Eigen::Index n = c3d.forcePlates[0].force.cols();
  out.times = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1)) / c3d.analogRate;
  out.times.array() += t0;
  for (const auto& [plate, body] : plates) {
    if (plate > static_cast<int>(c3d.forcePlates.size()))
      throw io::InputError(path + ": force plate " + std::to_string(plate) + " requested, the file has " +
                           std::to_string(c3d.forcePlates.size()));
    const io::ForcePlateData& p = c3d.forcePlates[plate - 1];
    out.forces.push_back({"plate" + std::to_string(plate), body, p.force, p.cop, p.freeMoment});
  }
  return out;
}

Trial conditionTrial(io::MarkerTable markers, io::GroundReactions loads, const TrialSettings& s, io::Warnings* warnings,
                     const std::vector<io::C3dEvent>& lab_events) {
  if (markers.numFrames() < 2) throw io::InputError(s.markersFile + ": fewer than two marker frames");
  dropMissingMarkers(markers, s.markersFile, warnings);
  if (markers.numMarkers() == 0) throw io::InputError(s.markersFile + ": no marker is ever seen");
  const double mA = markers.times[0], mB = markers.times[markers.numFrames() - 1];
  Trial t;
  t.settings = s;
  t.labEvents = lab_events;
  if (!loads.forces.empty()) {
    const double fA = loads.times[0], fB = loads.times[loads.numSamples() - 1];
    if (std::max(mA, fA) >= std::min(mB, fB))
      throw io::InputError("marker data " + s.markersFile + " (" + range(mA, mB) + ") and force data " + s.forcesFile +
                           " (" + range(fA, fB) + ") do not overlap in time");
    warnNanForces(loads, s.forcesFile, warnings);
  }
  rotateMarkers(markers, s.labToModel);
  rotateGroundReactions(loads, s.labToModel);
  checkConfiguredFeet(markers, s);
  if (hasAutoLoads(loads)) loads = assignAutoPlates(loads, markers, s);
  t.markers = std::move(markers);
  t.loads = std::move(loads);
  t.markersStart = mA;
  t.markersEnd = mB;
  // Events and loaded flags from the unfiltered force: filtering smears contact edges.
  t.loaded = loadedSamples(t.loads, s.copThreshold, 1);
  freeMomentsAtCop(t.loads, t.loaded, s.forcesFile, warnings);
  t.events = detectGaitEvents(t.loads, s.events);
  detectTrialStances(t, s);
  const io::MarkerTable raw = t.markers;
  filterAll(t, s, warnings);
  maskUnloaded(t.loads, t.loaded, warnings);
  t.window = chooseWindow(t, s, mA, mB);
  if (t.window.fallback && warnings) warnings->push_back(s.windowWhere + ": " + t.window.description);
  t.markers = cropMarkers(t.markers, t.window.start, t.window.end);
  if (t.markers.numFrames() < 2)
    throw ConfigError(s.windowWhere + ": window " + range(t.window.start, t.window.end) +
                      " holds fewer than two marker frames");
  if (s.resampleForcesToMarkers && t.hasForces()) {
    // Onto the cropped marker frames, which lie inside the force data's range.
    t.loaded = resampleLoaded(t.loaded, t.loads.times, t.markers.times);
    t.loads = resampleGroundReactions(t.loads, t.markers.times, s.forcesHz, warnings);
  } else {
    cropLoads(t, t.window.start, t.window.end);
  }
  const std::string inWindow = s.markersFile + " (" + range(t.window.start, t.window.end) + ")";
  dropMissingMarkers(t.markers, inWindow, warnings);
  reportGaps(t.markers, inWindow, warnings);
  t.rawMarkers = sameMarkers(cropMarkers(raw, t.window.start, t.window.end), t.markers.names);
  return t;
}

std::vector<std::pair<std::string, std::string>> trialFiles(const ConfigNode& node) {
  std::vector<std::pair<std::string, std::string>> out;
  if (node.has("markers")) out.emplace_back("markers", node["markers"].path());
  if (!node.has("forces")) return out;
  const ConfigNode forces = node["forces"];
  for (const char* key : {"mot", "external_loads", "c3d"})
    if (forces.has(key)) out.emplace_back(std::string("forces.") + key, forces[key].path());
  return out;
}

std::vector<std::pair<std::string, std::string>> trialFiles(const TrialSpec& spec) {
  std::vector<std::pair<std::string, std::string>> out = {{"markers", spec.markers}};
  const ForcesSpec& f = spec.forces;
  if (!f.mot.empty()) out.emplace_back("forces.mot", f.mot);
  if (!f.externalLoads.empty()) out.emplace_back("forces.external_loads", f.externalLoads);
  if (!f.c3d.empty()) out.emplace_back("forces.c3d", f.c3d);
  return out;
}

Trial loadTrial(const ConfigNode& node, io::Warnings* warnings) {
  return loadTrial(parseTrialSpec(node), {}, warnings);
}

Trial loadTrial(const ConfigNode& node, const FootMarkers& marker_set_feet, io::Warnings* warnings) {
  return loadTrial(parseTrialSpec(node), marker_set_feet, warnings);
}

Trial loadTrial(const TrialSpec& spec, const FootMarkers& marker_set_feet, io::Warnings* warnings) {
  TrialSettings s = spec.settings;
  s.markerSetFeet = marker_set_feet;
  s.markersFile = spec.markers;
  io::MarkerTable markers = readMarkerFile(s.markersFile, warnings, s.plausible);
  io::GroundReactions loads;
  if (spec.forces.source != ForcesSpec::Source::None) {
    loads = readForces(spec.forces, s.markersFile, s, warnings);
    dropFreeMoments(loads, s, warnings);
    // Before rotation: the lab's up axis is the model's Y (row 1 of labToModel).
    io::checkPlausibleLoads(loads, s.plausible, s.forcesFile, s.labToModel.row(1).transpose(), s.copThreshold);
  }
  std::vector<io::C3dEvent> labEvents;
  if (s.labEvents) {
    io::C3dReadOptions options;
    options.computeForcePlates = false;
    labEvents = io::readC3d(s.markersFile, nullptr, options).events;
  }
  return conditionTrial(std::move(markers), std::move(loads), s, warnings, labEvents);
}

}  // namespace rea::prep
