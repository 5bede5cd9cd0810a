// Stance from the foot markers alone: when each foot stands on the ground, on which floor, and
// whether a load measures it. Works on flat floors, stairs (each stance has its own floor) and
// treadmills (the ground may move: belts), since nothing compares a height with the lowest the
// trial reaches or a speed with the lab's zero.
//
// Per foot (its markers, model frame, Y up; velocities by central differences of the file's
// markers, unfiltered, so heel strike and toe-off are not smeared by a low-pass):
//  1. ground velocity: the horizontal velocity shared by most vertically still lowest-marker
//     samples of all feet within +-2 s (the mode, within ground_speed_mps): zero on a floor, the
//     belt's velocity on a running treadmill;
//  2. cores: runs of at least min_core_s where the foot's lowest marker is vertically still
//     (|vy| < still_vertical_mps) and moves with the ground (within ground_speed_mps): a foot
//     at rest on its floor (a swinging foot is never at the ground's velocity);
//  3. each core grows while some marker stays near its own rest height in the core (at most
//     edge_above_m above, edge_below_m below, |vy| < edge_vertical_mps): the heel's approach
//     before the toe markers settle, and the toe's roll before it lifts;
//  4. overlapping stances of a foot merge; stances shorter than min_stance_s are dropped unless
//     cut by the start or end of the markers.
// Validated against the plates of the five shared trials (tests/test_trial_contacts.cpp).
#pragma once

#include "rea/io/external_loads.hpp"
#include "rea/io/marker_table.hpp"
#include "rea/trial/loads.hpp"

#include <string>
#include <utility>
#include <vector>

namespace rea::prep {

/// A foot's markers: the body they are on (e.g. calcn_r) and their columns in a marker table.
struct FootTrack {
  std::string body;
  std::vector<int> columns;
};

/// Feet by marker name: body -> the names of its markers (config forces.feet, or the markers of
/// group "foot" of a marker set, per body).
using FootMarkers = std::vector<std::pair<std::string, std::vector<std::string>>>;

/// `feet` bound to the columns of `markers`; names the table lacks are left out, and so is a
/// foot with none left.
std::vector<FootTrack> bindFeet(const FootMarkers& feet, const io::MarkerTable& markers);

struct StanceOptions {
  double still_vertical_mps = 0.15;  ///< core: lowest marker's vertical speed below this
  double ground_speed_mps = 0.4;     ///< core: horizontal speed relative to the ground
  double min_core_s = 0.03;          ///< running at 60 Hz: three frames
  double edge_above_m = 0.01;        ///< growth: a marker at most this above its rest height
  double edge_below_m = 0.06;        ///<   and this below it (stairs: a step is ~0.17 m)
  double edge_vertical_mps = 0.5;    ///<   moving vertically slower than this
  double edge_speed_mps = 1.5;       ///<   and horizontally, relative to the ground
  double min_stance_s = 0.1;
};

/// One interval during which a foot stands on the ground (from its markers).
struct Stance {
  std::string body;
  double start = 0, end = 0;  ///< s: first and last frame on the ground
  /// m, model frame (Y up): the lowest height a marker of this foot reaches in the stance, the
  /// level of that floor or step plus the marker's height above the sole.
  double floor_height = 0;
  /// Horizontal velocity of the ground under it (x, z model frame, m/s): a moving belt's.
  double ground_vx = 0, ground_vz = 0;
  bool from_start = false, to_end = false;  ///< cut by the start / end of the markers
  /// Fraction of the force samples in [start, end] at which a load on `body` is loaded (0 without
  /// force data there); `measured` when at least half.
  double coverage = 0;
  bool measured = false;
};

/// Stances of every foot over the whole table, each foot's in time order, feet in `feet` order.
std::vector<Stance> detectStances(const io::MarkerTable& markers, const std::vector<FootTrack>& feet,
                                  const StanceOptions& options = {});

/// Sets coverage and measured of each stance from `loaded` (per load of `loads`, its samples).
void measureStances(std::vector<Stance>& stances, const io::GroundReactions& loads, const LoadedFlags& loaded);

}  // namespace rea::prep
