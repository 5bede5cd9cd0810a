// URDF in: revolute, continuous, prismatic and fixed joints with any origin and axis; fixed
// joints merged into their parent body; inertials with full tensors and offset/rotated frames.
#pragma once

#include <cstddef>
#include <string>

#include "rea/io/xml_limits.hpp"
#include "rea/model/model.hpp"

namespace rea::model {

/// Size limits, checked before any parsing or traversal: a file above them is refused with a
/// ModelError saying which limit it exceeds. The largest URDF of example-robot-data has 101
/// joints; 10,000 leaves room for any articulated model while bounding time and memory.
constexpr int kUrdfMaxLinks = 10000;
constexpr int kUrdfMaxJoints = 10000;
inline io::XmlLimits kUrdfXmlLimits() { return io::XmlLimits{16u << 20, 64}; }

/// Loads a URDF file. Throws ModelError naming the file, the element (link/joint and line) and
/// what was expected for malformed or unsupported input: beyond the limits above, joints that
/// form a cycle or give a link two parents, non-finite or implausible numbers (masses, inertias,
/// origins, axes), limits with lower > upper.
Model loadUrdfFile(const std::string& path);

/// Same, from URDF text; `source` names the input in error messages.
Model loadUrdfString(const std::string& xml, const std::string& source = "<string>");

}  // namespace rea::model
