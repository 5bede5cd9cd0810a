// Checks of a conditioned trial against its markers: which foot is on the ground (from the
// foot markers), whether a force plate is under it, whether each plate's load acts on the foot
// standing on it, and whether the configured lab axes agree with gravity and with the walking
// direction. rea_ik runs them with the marker set's foot and pelvis markers.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rea/io/marker_table.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/model.hpp"
#include "rea/trial/trial.hpp"

namespace rea::prep {

/// Feet of a marker set: markers of group "foot" grouped by body, bound to `names` (a body
/// without a marker in the table is left out).
std::vector<FootTrack> footTracks(const model::MarkerSet& set, const std::vector<std::string>& names);
/// The same by name (static-only markers left out), for loadTrial before any table is read.
FootMarkers footMarkers(const model::MarkerSet& set);

/// Time intervals [start, end] (s) during which the markers put the foot on the ground
/// (detectStances of trial_stances.hpp over this table alone).
std::vector<std::pair<double, double>> stanceIntervals(const io::MarkerTable& markers, const FootTrack& foot);

/// The subject's mass from the force plates over the samples where every foot the markers put
/// on the ground is on a plate: the samples of the window inside an unmeasured stance
/// (trial.stances, or detected in the window with `feet` when the trial has none) are left out.
struct PlateMass {
  double mass_kg = 0.0;  ///< 0 without loads or usable samples
  int samples_used = 0, samples_total = 0;
  std::vector<std::pair<double, double>> excluded;  ///< unmeasured stances, cut to the window
  std::vector<std::string> warnings;                ///< one per excluded stance
};
PlateMass plateMass(const Trial& trial, const std::vector<FootTrack>& feet, double g = 9.80665);

/// Markers against loads over the whole trial. A load's contact (its events) during which no
/// foot of its body stands on the ground (for longer than 0.05 s, allowing for the stances'
/// timing) is a load without a foot.
struct LoadWithoutFoot {
  std::string load, body;
  double start = 0, end = 0;  ///< s: the part of the contact with no stance of `body`
};
struct ContactCheck {
  std::vector<Stance> stances;  ///< every stance, measured or not, in time order per foot
  std::vector<LoadWithoutFoot> orphans;
  std::vector<std::string> warnings;  ///< one per unmeasured stance and per orphan
};
/// Uses trial.stances when the trial detected them over the whole trial; otherwise detects them
/// with `feet` (columns of trial.markers) in the window, measured against the window's loads.
ContactCheck checkContacts(const Trial& trial, const std::vector<FootTrack>& feet);

/// Per load and contact: the foot whose markers lie nearest (horizontally) to the centre of
/// pressure at mid-contact, or "" when no foot is within 0.25 m.
std::string footOverCop(const io::MarkerTable& markers, const std::vector<FootTrack>& feet, const Eigen::Vector3d& cop,
                        double time);

/// Warnings for each contact whose centre of pressure lies under another foot than the body its
/// load is configured on.
std::vector<std::string> checkPlateFeet(const Trial& trial, const std::vector<FootTrack>& feet);

/// Loads of `auto` plates (body "auto") split per contact onto the foot over the centre of
/// pressure (footOverCop): one load per plate and foot, zero where the other foot stands.
/// Throws io::InputError naming the plate and time of a contact under no foot.
io::GroundReactions assignPlatesToFeet(const io::GroundReactions& loads, const io::MarkerTable& markers,
                                       const std::vector<FootTrack>& feet, const EventOptions& events);

/// The configured lab axes against the data: the mean ground reaction and the pelvis's
/// superior axis should point up, the pelvis's anterior axis (the heading rule of
/// rea/trial/heading.hpp) and the walking direction (pelvis markers, when faster than 0.3 m/s)
/// forward. Pelvis axes from a rigid fit of the marker set's pelvis markers to the first frame.
std::vector<std::string> checkLabAxes(const Trial& trial, const model::MarkerSet& set);

}  // namespace rea::prep
