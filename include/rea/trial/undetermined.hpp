// Coordinates a trial cannot determine: when every marker of the segments a coordinate moves
// is missing for the whole window, IK leaves it at its start value, which is no measurement.
#pragma once

#include <vector>

#include "rea/io/marker_table.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/model.hpp"

namespace rea::prep {

/// Indices of the coordinates that no marker of `set` present in some frame of `markers`
/// depends on (a coordinate moves every body below its joint; a coupled coordinate follows its
/// independent one), in model order.
std::vector<int> undeterminedCoordinates(const model::Model& model, const model::MarkerSet& set,
                                         const io::MarkerTable& markers);

}  // namespace rea::prep
