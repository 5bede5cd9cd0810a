// URDF out: any Model with any Parameters (a calibrated or a perturbed model), in a form
// loadUrdfString reads back to the same structure and numbers.
#pragma once

#include <string>

#include "rea/model/model.hpp"

namespace rea::model {

/// URDF text of `model` with the numbers of `params`: joint origins (xyz, rpy), body mass,
/// centre of mass and inertia tensor, written with 17 significant digits. Joint names, types,
/// axes and limits are the model's; couplings become <mimic>. Each body is the link its joint
/// moves; every other link of model.links (merged by the loader) is kept as a massless link
/// on a fixed joint at its pose in its body, so marker sets naming merged links still resolve.
/// `comment` goes into an XML comment at the top ("--" is broken up, as XML requires).
/// Throws ModelError when the joints are not in the depth-first order the loader would give
/// them (the coordinates would come back reordered) or params does not fit the model.
std::string toUrdf(const Model& model, const Parameters<double>& params, const std::string& comment = "");

/// Writes toUrdf(...) to `path` atomically (rea/io/atomic_file.hpp): whole or not at all.
void saveUrdf(const Model& model, const Parameters<double>& params, const std::string& path,
              const std::string& comment = "");

}  // namespace rea::model
