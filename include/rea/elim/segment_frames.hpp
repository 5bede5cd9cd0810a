// Where every body of the model is at every frame of a motion, for the report's 3D view and for
// any tool that draws the model: each body's origin (its joint centre) and orientation, plus the
// display ellipsoid of each body with mass (the solid ellipsoid of its mass and central inertia,
// as the .osim carries).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/io/storage.hpp"
#include "rea/model/model.hpp"

namespace rea::elim {

/// Columns `<link>_x, _y, _z` (the body's origin in the model frame, m) and `<link>_qw, _qx,
/// _qy, _qz` (the unit quaternion turning body axes into model axes) for every body, named by
/// the URDF link its joint moves, at each row of q (frames × nv, full coordinates).
io::Storage segmentFrames(const model::Model& model, const model::Parameters<double>& params,
                          const Eigen::VectorXd& times, const Eigen::MatrixXd& q);

/// A body's fixed drawing: its parent body (-1: the world), and for a body with mass the display
/// ellipsoid's centre (the centre of mass) and semi-axes as vectors, in the body frame.
struct SegmentShape {
  std::string link;
  int parent = -1;
  double mass = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d semi_axes = Eigen::Matrix3d::Zero();  ///< columns: radius × principal axis
};
std::vector<SegmentShape> segmentShapes(const model::Model& model, const model::Parameters<double>& params);

}  // namespace rea::elim
