// Gait events from vertical ground reaction force, and selection of the analysed window.
//
// A contact is a run of samples whose vertical force exceeds the threshold. Runs shorter than
// minContact are noise and dropped (except runs cut by the start or end of the data); dips
// below the threshold of at most minGap inside a stance are bridged. Heel strike = first loaded sample of a contact, toe-off = last loaded
// sample (sample times, so they agree with a threshold table to the sample). A contact that
// touches the start or end of the force data is truncated: it has no heel strike or toe-off.
#pragma once

#include "rea/io/error.hpp"
#include "rea/io/external_loads.hpp"

#include <string>
#include <vector>

namespace rea::prep {

struct EventOptions {
  double threshold_n = 20.0;   ///< vertical force above this is contact
  double minContact_s = 0.05;  ///< shorter contacts are rejected as noise
  double minGap_s = 0.02;      ///< shorter unloaded dips inside a contact are bridged
  int upAxis = 1;              ///< model frame: Y up
};

struct Contact {
  double start = 0, end = 0;   ///< s: first and last loaded sample
  bool hasHeelStrike = false;  ///< false if the contact begins at the start of the data
  bool hasToeOff = false;      ///< false if it lasts to the end of the data
};

struct FootEvents {
  std::string body;  ///< e.g. calcn_r
  std::string load;  ///< the AppliedForce name
  std::vector<Contact> contacts;
  std::vector<double> heelStrikes, toeOffs;  ///< s, ascending
};

/// Events of every load in `loads` (one FootEvents per AppliedForce, same order).
std::vector<FootEvents> detectGaitEvents(const io::GroundReactions& loads, const EventOptions& options = {});

/// Analysed time window [start, end] in seconds.
struct Window {
  double start = 0, end = 0;
  std::string description;  ///< e.g. "right gait cycle 0.618-1.853 s (calcn_r)"
  bool fallback = false;    ///< window: auto found no cycle measured throughout (warned)
};

struct CycleRequest {
  std::string foot = "first";               ///< "right", "left", "first" (earliest complete), or a body name
  double markersStart = 0, markersEnd = 0;  ///< the cycle must lie inside both ranges
  double forcesStart = 0, forcesEnd = 0;
  /// Also require every foot to have at least one contact overlapping the cycle and no NaN
  /// force in it (a foot off the plates would otherwise go unmeasured).
  bool requireForceData = true;
};

/// First heel strike -> next heel strike of the same foot satisfying the request. The heel
/// strikes of all loads acting on one body are pooled (overground walkways: each plate sees one
/// stance), and a foot counts as measured in a cycle when any load on its body has a contact in
/// it. Throws io::InputError listing what was found if there is none.
Window selectGaitCycle(const std::vector<FootEvents>& events, const io::GroundReactions& loads,
                       const CycleRequest& request);

/// True if `body` belongs to the requested side ("right": ends in _r or contains "right", etc.)
bool footMatches(const std::string& body, const std::string& foot);

}  // namespace rea::prep
