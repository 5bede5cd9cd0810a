// The `plausibility:` section of a trial config: overrides of io::PlausibleRanges.
//
//   trial:
//     plausibility: {marker_m: 10, force_n: 20000, cop_m: 10, torque_nm: 5000}
#pragma once

#include "rea/config/config.hpp"
#include "rea/io/plausibility.hpp"

namespace rea::prep {

/// Reads the overrides present in `node` (absent: the defaults); each must be positive.
io::PlausibleRanges parsePlausibility(const config::ConfigNode& node);

}  // namespace rea::prep
