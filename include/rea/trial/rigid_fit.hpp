// The least-squares rigid transform of a marker cluster (Söderkvist & Wedin 1993): the free-body
// best case every foot figure is measured against, and the rigid fits of scaling.
#pragma once

#include <vector>

#include "rea/dynamics/spatial.hpp"

namespace rea::prep {

/// Least-squares rigid transform (R, p) with R local_i + p ≈ measured_i (Söderkvist & Wedin
/// 1993, via SVD), and the residual distance of each point.
struct RigidFit {
  Mat3<double> R = Mat3<double>::Identity();
  Vec3<double> p = Vec3<double>::Zero();
  std::vector<double> errors;
  bool ok = false;  // false with fewer than three non-collinear points
};
RigidFit fitRigidBody(const std::vector<Vec3<double>>& local, const std::vector<Vec3<double>>& measured);

}  // namespace rea::prep
