// Rigid-body algorithms as free function templates over Scalar (double or ceres::Jet). Every
// algorithm reads the structure from a Model, the calibratable numbers from Parameters<S> and
// writes into a preallocated Data<S>. Spatial quantities are kept in the world frame at the
// world origin (as Pinocchio's crba does), so composite inertias and forces add up without
// transforms on the backward passes.
//
// Definitions are in algorithms.hxx; src/dynamics/instantiate.cpp compiles them for double and
// ceres::Jet<double, 8 / 32>. Include algorithms.hxx yourself for any other Scalar.
#pragma once

#include <vector>

#include "rea/dynamics/data.hpp"
#include "rea/model/model.hpp"

namespace rea::dynamics {

template <class T>
struct NonDeduced {
  using type = T;
};
/// A read-only vector argument whose Scalar is taken from the Parameters argument, so a VecX,
/// a segment or a Map all bind without copies.
template <class S>
using VecIn = typename NonDeduced<Eigen::Ref<const VecX<S>>>::type;
template <class S>
using Wrenches = std::vector<ExternalWrench<S>>;

/// Forward kinematics (RBDA §4.1 with the world-frame convention): fills data.liMi, data.oMi
/// and data.Sw (each joint's motion subspace in world coordinates) for joint values q (nv).
template <class S>
void forwardKinematics(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q);

/// World position of a point fixed in a body (local coordinates in the body frame), after
/// forwardKinematics. body == -1 is the world.
template <class S>
Vec3<S> pointPosition(const Data<S>& data, int body, const Vec3<S>& local);

/// 3 x nv Jacobian of a point fixed in `body` whose world position is `world_point`, after
/// forwardKinematics: the point's velocity is J q̇.
template <class S>
void pointJacobian(const model::Model& model, const Data<S>& data, int body, const Vec3<S>& world_point,
                   Eigen::Matrix<S, 3, Eigen::Dynamic>& J);

/// Composite-rigid-body algorithm (RBDA §6.2): joint-space mass matrix M(q) into data.M,
/// symmetric, both triangles filled. Runs forwardKinematics.
template <class S>
void crba(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q);

/// Recursive Newton–Euler (RBDA §5.3) with q̈ = 0: data.bias = C(q, q̇) q̇ + g(q), the
/// generalized forces that hold the model at zero acceleration under `gravity`.
template <class S>
void bias(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q, VecIn<S> qd,
          const Vec3<double>& gravity);

/// M and bias together, sharing one kinematics pass (what an integrator step needs).
template <class S>
void massMatrixAndBias(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q,
                       VecIn<S> qd, const Vec3<double>& gravity);

/// Inverse dynamics: data.tau = M q̈ + bias − Jᵀ F_ext, the joint forces that produce q̈ while
/// the external wrenches act.
template <class S>
void inverseDynamics(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q,
                     VecIn<S> qd, VecIn<S> qdd, const Vec3<double>& gravity, const Wrenches<S>& external);

/// Generalized forces of external wrenches (force at a point plus free moment, world frame),
/// into data.Q_ext, after forwardKinematics.
template <class S>
void externalGeneralizedForces(const model::Model& model, Data<S>& data, const Wrenches<S>& external);

/// The six root (pelvis) rows of the equations of motion, in which no joint force appears:
/// residual = data.root_A q̈ + data.root_b, with root_A = M[0:6, :] and
/// root_b = bias[0:6] − Q_ext[0:6]. The REA's residual elimination (paper Eq. 1) zeroes this
/// residual. Requires model.hasSixDofRoot(); computes only these rows.
template <class S>
void rootRows(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q, VecIn<S> qd,
              const Vec3<double>& gravity, const Wrenches<S>& external);

/// The spatial wrench [moment about the world origin; force], world frame, that acting on the
/// root body produces the six root generalized forces `root_forces`, after forwardKinematics:
/// the pelvis residual load in lab terms.
template <class S>
Vec6<S> rootWrench(const Data<S>& data, const Vec6<S>& root_forces);

/// Whole-body spatial momentum [angular about the world origin; linear], world frame.
template <class S>
Vec6<S> momentum(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q, VecIn<S> qd);

/// Whole-body centre of mass in the world, after forwardKinematics.
template <class S>
Vec3<S> centerOfMass(const model::Model& model, const model::Parameters<S>& params, const Data<S>& data);

template <class S>
S kineticEnergy(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q, VecIn<S> qd);

/// Potential energy −Σ mᵢ g·cᵢ, after forwardKinematics.
template <class S>
S potentialEnergy(const model::Model& model, const model::Parameters<S>& params, const Data<S>& data,
                  const Vec3<double>& gravity);

}  // namespace rea::dynamics

#include "rea/dynamics/algorithms.hxx"
#include "rea/dynamics/instantiate.hpp"
