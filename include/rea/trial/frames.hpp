// Lab frame -> model frame. The model frame is X forward, Y up, Z right (OpenSim's convention);
// a lab names which of its signed axes point up and forward, e.g. {up: Z, forward: Y} for a
// Z-up lab whose subject walks along +Y. Right is forward x up.
#pragma once

#include "rea/io/external_loads.hpp"
#include "rea/io/marker_table.hpp"

#include <Eigen/Core>

#include <string>

namespace rea::prep {

/// Unit vector of a signed axis name: "X", "+y", "-Z" (case-insensitive); throws
/// std::invalid_argument for anything else.
Eigen::Vector3d axisVector(const std::string& name);

/// Rotation R with p_model = R p_lab for a lab whose `up` and `forward` axes are given by name.
/// Throws std::invalid_argument if they are not orthogonal (e.g. up: Y, forward: -Y).
Eigen::Matrix3d labToModel(const std::string& up, const std::string& forward);

/// Rotates every marker position (NaN stays NaN).
void rotateMarkers(io::MarkerTable& markers, const Eigen::Matrix3d& R);
/// Rotates force, point and torque of every load (points about the lab origin).
void rotateGroundReactions(io::GroundReactions& loads, const Eigen::Matrix3d& R);

}  // namespace rea::prep
