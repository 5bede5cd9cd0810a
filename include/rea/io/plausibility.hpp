// Plausibility ranges: values no gait lab produces (a marker 1,000 km away, a force of 1e300 N,
// a centre of pressure 1,000 km off the plate) are corrupt exports, not data. Markers beyond
// range are masked as missing with a warning (a missing marker is a standard repair); loads
// beyond range are an error, since no repair of a force is standard. Every message names the
// file, the frame or sample, the marker or load and component, and the range with its config key
// (trial.plausibility.<key>). Infinite values are always beyond range; NaN stays "missing".
#pragma once

#include "rea/io/error.hpp"
#include "rea/io/external_loads.hpp"
#include "rea/io/marker_table.hpp"

#include <string>

namespace rea::io {

struct PlausibleRanges {
  double marker_m = 10.0;     ///< |marker coordinate| in the lab, m (labs span < 10 m)
  double force_n = 20000.0;   ///< |force component| of one load, N (running: < 5 kN)
  double cop_m = 10.0;        ///< |centre-of-pressure coordinate|, m
  double torque_nm = 5000.0;  ///< |free-moment / torque component|, N m
};

/// Sets marker coordinates beyond ±marker_m (or infinite) to NaN, all three of that marker in
/// that frame; one warning per marker (frames masked, the first and its value). Returns the
/// number of (frame, marker) samples masked.
int maskImplausibleMarkers(MarkerTable& markers, const PlausibleRanges& ranges, const std::string& source,
                           Warnings* warnings);

/// Throws InputError for the first sample of a load beyond its range: force or torque not
/// finite or beyond ±force_n / ±torque_nm, a centre of pressure infinite or beyond ±cop_m.
void checkPlausibleLoads(const GroundReactions& loads, const PlausibleRanges& ranges, const std::string& source);

/// The same, with the centre of pressure checked only where the load carries weight: its force
/// along `up` (the lab's up axis, in the loads' frame) at or above `threshold_n`. A plate nobody
/// stands on is often exported with force 0 and a junk COP (346 m, NaN); that COP is no
/// measurement, and conditioning never reads it (prep/loads.hpp: maskUnloaded).
void checkPlausibleLoads(const GroundReactions& loads, const PlausibleRanges& ranges, const std::string& source,
                         const Eigen::Vector3d& up, double threshold_n);

}  // namespace rea::io
