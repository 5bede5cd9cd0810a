#include "rea/trial/plausibility.hpp"

namespace rea::prep {

io::PlausibleRanges parsePlausibility(const config::ConfigNode& node) {
  io::PlausibleRanges r;
  node.rejectUnknownKeys({"marker_m", "force_n", "cop_m", "torque_nm"});
  r.marker_m = node.get("marker_m", r.marker_m);
  r.force_n = node.get("force_n", r.force_n);
  r.cop_m = node.get("cop_m", r.cop_m);
  r.torque_nm = node.get("torque_nm", r.torque_nm);
  for (const char* key : {"marker_m", "force_n", "cop_m", "torque_nm"})
    if (node.has(key)) node[key].positive();
  return r;
}

}  // namespace rea::prep
