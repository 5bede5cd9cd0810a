// Workspace for the dynamics algorithms (Pinocchio's Data): sized once from a Model, then reused
// by every call, so nothing allocates inside an integration loop.
#pragma once

#include <vector>

#include "rea/dynamics/spatial.hpp"
#include "rea/model/model.hpp"

namespace rea::dynamics {

/// A force applied to a body, in world coordinates: force at a world point plus a free moment.
/// body == -1 (the world) is ignored.
template <class S>
struct ExternalWrench {
  int body = -1;
  Vec3<S> force = Vec3<S>::Zero();
  Vec3<S> point = Vec3<S>::Zero();
  Vec3<S> moment = Vec3<S>::Zero();
};

template <class S>
struct Data {
  using Vec6S = Vec6<S>;

  std::vector<Se3<S>> liMi;                    // joint i's body in its parent body
  std::vector<Se3<S>> oMi;                     // body i in the world
  std::vector<Vec6S> Sw;                       // joint motion subspace, world frame at world origin
  std::vector<Vec6S> v, a, f;                  // body velocity, acceleration, net force (world frame)
  std::vector<SpatialInertia<S>> Iw;           // body inertia, world frame
  std::vector<SpatialInertia<S>> Ycrb;         // composite (subtree) inertia, world frame
  MatX<S> M;                                   // joint-space mass matrix, nv x nv
  VecX<S> bias;                                // C(q, q̇) q̇ + g(q): generalized forces at q̈ = 0
  VecX<S> tau;                                 // inverse-dynamics result
  VecX<S> Q_ext;                               // generalized forces of external wrenches
  Eigen::Matrix<S, 6, Eigen::Dynamic> root_A;  // six root rows: A q̈ + b = root forces
  Vec6S root_b;

  explicit Data(const model::Model& model) { resize(model.nv()); }

  void resize(int n) {
    liMi.resize(n);
    oMi.resize(n);
    Sw.assign(n, Vec6S::Zero());
    v.assign(n, Vec6S::Zero());
    a.assign(n, Vec6S::Zero());
    f.assign(n, Vec6S::Zero());
    Iw.resize(n);
    Ycrb.resize(n);
    M = MatX<S>::Zero(n, n);
    bias = VecX<S>::Zero(n);
    tau = VecX<S>::Zero(n);
    Q_ext = VecX<S>::Zero(n);
    root_A = Eigen::Matrix<S, 6, Eigen::Dynamic>::Zero(6, n);
    root_b = Vec6S::Zero();
  }
};

}  // namespace rea::dynamics
