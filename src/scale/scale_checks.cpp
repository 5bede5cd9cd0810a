// Plausibility of a static calibration's measurements against the generic model for the
// subject's height: a single-marker landmark that lands in the wrong place shows here as a
// segment or joint width far from de Leva's proportions.
#include <cmath>

#include "scale_detail.hpp"

namespace rea::prep::detail {

namespace {

using Eigen::Vector3d;

// The segment a joint closes, whose de Leva length bounds the joint's half width.
const std::map<std::string, std::string>& segmentOfJoint() {
  static const std::map<std::string, std::string> k = {
      {"knee", "thigh"}, {"ankle", "shank"}, {"elbow", "upper_arm"}, {"wrist", "forearm"}};
  return k;
}

std::map<std::string, double> genericLengths(const model::SubjectSpec& subject) {
  model::SubjectSpec spec = subject;
  spec.measured = {};
  const model::FullBodyDescription d = model::describeFullBody(spec);
  std::map<std::string, double> out;
  for (const std::string sx : {"_r", "_l"})
    for (const std::string seg : {"thigh", "shank", "foot", "upper_arm", "forearm"})
      if (d.segment_lengths.count(seg + sx)) out[seg + sx] = d.segment_lengths.at(seg + sx);
  out["hip_separation"] = (d.landmarks.at("hip_r").position - d.landmarks.at("hip_l").position).norm();
  return out;
}

}  // namespace

// Lengths: within +-fraction of the generic (de Leva) length. Widths have no de Leva value:
// a joint's half width (how far its centre lies from the lateral marker) must stay below
// `fraction` of the generic length of the segment the joint closes; `generic` then holds that
// bound (twice it, as a width).
std::vector<PlausibilityCheck> plausibilityChecks(const model::SubjectSpec& subject,
                                                  const std::map<std::string, double>& lengths, double fraction) {
  const std::map<std::string, double> generic = genericLengths(subject);
  std::vector<PlausibilityCheck> out;
  for (const auto& [name, value] : generic) {
    const auto it = lengths.find(name);
    if (it == lengths.end()) continue;
    out.push_back({name, it->second, value, std::abs(it->second / value - 1.0) <= fraction, false});
  }
  for (const std::string sx : {"_r", "_l"})
    for (const auto& [joint, segment] : segmentOfJoint()) {
      const auto it = lengths.find(joint + "_width" + sx);
      if (it == lengths.end() || !generic.count(segment + sx)) continue;
      const double bound = 2.0 * fraction * generic.at(segment + sx);
      out.push_back({joint + "_width" + sx, it->second, bound, it->second <= bound, true});
    }
  return out;
}

}  // namespace rea::prep::detail
