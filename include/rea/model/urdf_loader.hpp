// URDF in: revolute, continuous, prismatic and fixed joints with any origin and axis; fixed
// joints merged into their parent body; inertials with full tensors and offset/rotated frames.
#pragma once

#include <string>

#include "rea/model/model.hpp"

namespace rea::model {

/// Loads a URDF file. Throws ModelError naming the file, the element (link/joint and line) and
/// what was expected for malformed or unsupported input.
Model loadUrdfFile(const std::string& path);

/// Same, from URDF text; `source` names the input in error messages.
Model loadUrdfString(const std::string& xml, const std::string& source = "<string>");

}  // namespace rea::model
