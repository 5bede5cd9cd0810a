// JSON pieces shared by the summaries the commands write (summary.json of an REA run, the IK and
// scale steps' summaries): one spelling of a number, a vector and the IK motion's residual check.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "rea/trial/trial_stances.hpp"
#include "rea/elim/initial_motion.hpp"

namespace rea::elim::summary_json {

using Json = nlohmann::ordered_json;

/// A number as JSON, null when not finite (JSON has no NaN).
inline Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

inline Json triple(const Eigen::Vector3d& v) { return Json::array({number(v.x()), number(v.y()), number(v.z())}); }

/// The residual the initial (IK) motion leaves under the loads, over the window.
inline Json initialCheckJson(const InitialResidualCheck& c) {
  return {{"mean_force_N", triple(c.mean_force)},
          {"mean_force_fraction_of_weight", number(c.mean_force_fraction)},
          {"mean_moment_com_Nm", triple(c.mean_moment_com)},
          {"com_offset_mm", number(1000.0 * c.com_offset_m)},
          {"predicted_com_drift_mm", number(1000.0 * c.predicted_drift_m)},
          {"com_drift_beyond_initial_state_mm", number(1000.0 * c.drift_beyond_initial_state_m)},
          {"mean_force_measured_loads_only_N", triple(c.mean_force_measured)},
          {"rms_force_N", number(c.rms_force)},
          {"rms_moment_Nm", number(c.rms_moment)}};
}

/// Stances as the foot markers give them, and the gait events they imply (a strike where a
/// stance begins, a foot off where it ends, unless the markers' start or end cuts it).
inline void stancesJson(const std::vector<prep::Stance>& stances, Json& o) {
  Json a = Json::array(), events = Json::array();
  for (const prep::Stance& s : stances) {
    a.push_back({{"body", s.body},
                 {"start_s", number(s.start)},
                 {"end_s", number(s.end)},
                 {"floor_height_m", number(s.floor_height)},
                 {"measured", s.measured},
                 {"loaded_share", number(s.coverage)}});
    if (!s.from_start) events.push_back({{"time_s", number(s.start)}, {"foot", s.body}, {"event", "strike"}});
    if (!s.to_end) events.push_back({{"time_s", number(s.end)}, {"foot", s.body}, {"event", "off"}});
  }
  o["stances"] = a;
  o["gait_events"] = events;
}

}  // namespace rea::elim::summary_json
