// Definitions of the algorithms declared in algorithms.hpp.
#pragma once

#include "rea/dynamics/algorithms.hpp"

namespace rea::dynamics {
namespace detail {

/// In-place right-multiplication of a rotation by a rotation of q about a principal axis (the
/// common case in gait models), or by Rodrigues' formula for a general axis.
template <class S>
inline void rotateAboutJointAxis(const model::Joint& j, const S& q, Mat3<S>& R) {
  using std::cos;
  using std::sin;
  if (j.axis_kind == model::AxisKind::General) {
    R = R * axisAngle(j.axis, q);
    return;
  }
  const S c = cos(q), s = sin(q);
  const int a = j.axis_kind == model::AxisKind::X ? 1 : (j.axis_kind == model::AxisKind::Y ? 2 : 0);
  const int b = j.axis_kind == model::AxisKind::X ? 2 : (j.axis_kind == model::AxisKind::Y ? 0 : 1);
  // Rotation about the third axis mixes the other two columns (cyclic order a, b).
  const Vec3<S> ca = R.col(a), cb = R.col(b);
  R.col(a) = c * ca + s * cb;
  R.col(b) = c * cb - s * ca;
}

/// Pose of body i in its parent for joint value q: placement ∘ joint motion.
template <class S>
inline void jointTransform(const model::Joint& j, const model::JointPlacement<S>& P, const S& q, Se3<S>& X) {
  X.R = P.X.R;
  X.p = P.X.p;
  if (j.type == model::JointType::Revolute) {
    rotateAboutJointAxis(j, q, X.R);
  } else {
    X.p.noalias() += P.X.R * (j.axis.template cast<S>() * q);
  }
}

/// Joint axis in world coordinates: a column of R for principal axes.
template <class S>
inline Vec3<S> worldAxis(const model::Joint& j, const Mat3<S>& R) {
  switch (j.axis_kind) {
    case model::AxisKind::X:
      return R.col(0);
    case model::AxisKind::Y:
      return R.col(1);
    case model::AxisKind::Z:
      return R.col(2);
    default:
      return R * j.axis.template cast<S>();
  }
}

/// World-frame body inertias, then composite inertias by a backward sweep.
template <class S>
inline void compositeInertias(const model::Model& model, const model::Parameters<S>& params, Data<S>& data) {
  const int n = model.nv();
  for (int i = 0; i < n; ++i) {
    data.Iw[i] = actInertia(data.oMi[i], params.bodies[i].spatial);
    data.Ycrb[i] = data.Iw[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    const int parent = model.joints[i].parent;
    if (parent >= 0) data.Ycrb[parent] += data.Ycrb[i];
  }
}

/// RNEA forward and backward sweeps in the world frame (RBDA Table 5.1 written in world
/// coordinates: a_i = a_λ + S q̈ + v_i × S q̇, f_i = I a_i + v_i ×* I v_i); data.Iw must be set.
/// qdd may be null (zero). Leaves joint forces in data.tau.
template <class S>
inline void rneaWorld(const model::Model& model, Data<S>& data, VecIn<S> qd, const S* qdd,
                      const Vec3<double>& gravity) {
  const int n = model.nv();
  Vec6<S> a0 = Vec6<S>::Zero();
  a0.template tail<3>() = -gravity.template cast<S>();  // gravity as a base acceleration
  for (int i = 0; i < n; ++i) {
    const int parent = model.joints[i].parent;
    const Vec6<S> vJ = data.Sw[i] * qd[i];
    data.v[i] = parent >= 0 ? Vec6<S>(data.v[parent] + vJ) : vJ;
    data.a[i] = (parent >= 0 ? data.a[parent] : a0) + crossMotion(data.v[i], vJ);
    if (qdd) data.a[i] += data.Sw[i] * qdd[i];
    data.f[i] = mulInertia(data.Iw[i], data.a[i]) + crossForce(data.v[i], mulInertia(data.Iw[i], data.v[i]));
  }
  for (int i = n - 1; i >= 0; --i) {
    data.tau[i] = data.Sw[i].dot(data.f[i]);
    const int parent = model.joints[i].parent;
    if (parent >= 0) data.f[parent] += data.f[i];
  }
}

/// H_ji = S_jᵀ (Ycrb_i S_i) for every ancestor j of i, for rows j < row_end.
template <class S, class Out>
inline void crbaOffDiagonal(const model::Model& model, const Data<S>& data, int row_end, Out& M) {
  for (int i = model.nv() - 1; i >= 0; --i) {
    const Vec6<S> F = mulInertia(data.Ycrb[i], data.Sw[i]);
    for (int j = i; j >= 0; j = model.joints[j].parent)
      if (j < row_end) M(j, i) = data.Sw[j].dot(F);
  }
}

template <class S>
inline Vec6<S> spatialWrench(const ExternalWrench<S>& w) {
  Vec6<S> F;
  F.template head<3>() = w.moment + w.point.cross(w.force);
  F.template tail<3>() = w.force;
  return F;
}

}  // namespace detail

template <class S>
void forwardKinematics(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q) {
  for (int i = 0; i < model.nv(); ++i) {
    const model::Joint& j = model.joints[i];
    detail::jointTransform(j, params.joints[i], q[i], data.liMi[i]);
    data.oMi[i] = j.parent >= 0 ? compose(data.oMi[j.parent], data.liMi[i]) : data.liMi[i];
    const Vec3<S> axis = detail::worldAxis(j, data.oMi[i].R);
    if (j.type == model::JointType::Revolute) {
      data.Sw[i].template head<3>() = axis;
      data.Sw[i].template tail<3>() = data.oMi[i].p.cross(axis);
    } else {
      data.Sw[i].template head<3>().setZero();
      data.Sw[i].template tail<3>() = axis;
    }
  }
}

template <class S>
Vec3<S> pointPosition(const Data<S>& data, int body, const Vec3<S>& local) {
  if (body < 0) return local;
  return data.oMi[body].R * local + data.oMi[body].p;
}

template <class S>
void pointJacobian(const model::Model& model, const Data<S>& data, int body, const Vec3<S>& world_point,
                   Eigen::Matrix<S, 3, Eigen::Dynamic>& J) {
  J.setZero(3, model.nv());
  for (int j = body; j >= 0; j = model.joints[j].parent)
    J.col(j) = data.Sw[j].template tail<3>() + Vec3<S>(data.Sw[j].template head<3>()).cross(world_point);
}

template <class S>
void crba(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q) {
  forwardKinematics(model, params, data, q);
  detail::compositeInertias(model, params, data);
  detail::crbaOffDiagonal(model, data, model.nv(), data.M);
  data.M.template triangularView<Eigen::StrictlyLower>() = data.M.transpose();
}

template <class S>
void bias(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q, VecIn<S> qd,
          const Vec3<double>& gravity) {
  forwardKinematics(model, params, data, q);
  for (int i = 0; i < model.nv(); ++i) data.Iw[i] = actInertia(data.oMi[i], params.bodies[i].spatial);
  detail::rneaWorld(model, data, qd, static_cast<const S*>(nullptr), gravity);
  data.bias = data.tau;
}

template <class S>
void massMatrixAndBias(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q,
                       VecIn<S> qd, const Vec3<double>& gravity) {
  forwardKinematics(model, params, data, q);
  detail::compositeInertias(model, params, data);
  detail::crbaOffDiagonal(model, data, model.nv(), data.M);
  data.M.template triangularView<Eigen::StrictlyLower>() = data.M.transpose();
  detail::rneaWorld(model, data, qd, static_cast<const S*>(nullptr), gravity);
  data.bias = data.tau;
}

template <class S>
void externalGeneralizedForces(const model::Model& model, Data<S>& data, const Wrenches<S>& external) {
  data.Q_ext.setZero();
  for (const ExternalWrench<S>& w : external) {
    const Vec6<S> F = detail::spatialWrench(w);
    for (int j = w.body; j >= 0; j = model.joints[j].parent) data.Q_ext[j] += data.Sw[j].dot(F);
  }
}

template <class S>
void inverseDynamics(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q,
                     VecIn<S> qd, VecIn<S> qdd, const Vec3<double>& gravity, const Wrenches<S>& external) {
  forwardKinematics(model, params, data, q);
  for (int i = 0; i < model.nv(); ++i) data.Iw[i] = actInertia(data.oMi[i], params.bodies[i].spatial);
  detail::rneaWorld(model, data, qd, qdd.data(), gravity);
  externalGeneralizedForces(model, data, external);
  data.tau -= data.Q_ext;
}

template <class S>
void rootRows(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q, VecIn<S> qd,
              const Vec3<double>& gravity, const Wrenches<S>& external) {
  forwardKinematics(model, params, data, q);
  detail::compositeInertias(model, params, data);
  data.root_A.setZero();
  detail::crbaOffDiagonal(model, data, 6, data.root_A);
  // Within the root chain crbaOffDiagonal filled only the upper triangle.
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < i; ++j) data.root_A(i, j) = data.root_A(j, i);
  detail::rneaWorld(model, data, qd, static_cast<const S*>(nullptr), gravity);
  externalGeneralizedForces(model, data, external);
  data.root_b = data.tau.template head<6>() - data.Q_ext.template head<6>();
}

template <class S>
Vec6<S> rootWrench(const Data<S>& data, const Vec6<S>& root_forces) {
  Eigen::Matrix<S, 6, 6> St;
  for (int j = 0; j < 6; ++j) St.row(j) = data.Sw[j].transpose();
  return St.partialPivLu().solve(root_forces);
}

template <class S>
Vec6<S> momentum(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q,
                 VecIn<S> qd) {
  forwardKinematics(model, params, data, q);
  Vec6<S> h = Vec6<S>::Zero();
  for (int i = 0; i < model.nv(); ++i) {
    const int parent = model.joints[i].parent;
    const Vec6<S> vJ = data.Sw[i] * qd[i];
    data.v[i] = parent >= 0 ? Vec6<S>(data.v[parent] + vJ) : vJ;
    h += mulInertia(actInertia(data.oMi[i], params.bodies[i].spatial), data.v[i]);
  }
  return h;
}

template <class S>
Vec3<S> centerOfMass(const model::Model& model, const model::Parameters<S>& params, const Data<S>& data) {
  S m(0);
  Vec3<S> h = Vec3<S>::Zero();
  for (int i = 0; i < model.nv(); ++i) {
    m += params.bodies[i].mass;
    h += params.bodies[i].mass * pointPosition(data, i, params.bodies[i].com);
  }
  return h / m;
}

template <class S>
S kineticEnergy(const model::Model& model, const model::Parameters<S>& params, Data<S>& data, VecIn<S> q, VecIn<S> qd) {
  forwardKinematics(model, params, data, q);
  S T(0);
  for (int i = 0; i < model.nv(); ++i) {
    const int parent = model.joints[i].parent;
    const Vec6<S> vJ = data.Sw[i] * qd[i];
    data.v[i] = parent >= 0 ? Vec6<S>(data.v[parent] + vJ) : vJ;
    T += S(0.5) * data.v[i].dot(mulInertia(actInertia(data.oMi[i], params.bodies[i].spatial), data.v[i]));
  }
  return T;
}

template <class S>
S potentialEnergy(const model::Model& model, const model::Parameters<S>& params, const Data<S>& data,
                  const Vec3<double>& gravity) {
  S V(0);
  for (int i = 0; i < model.nv(); ++i)
    V -= params.bodies[i].mass * gravity.template cast<S>().dot(pointPosition(data, i, params.bodies[i].com));
  return V;
}

}  // namespace rea::dynamics
