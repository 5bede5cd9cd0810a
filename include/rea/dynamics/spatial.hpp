// Spatial algebra over any Scalar (double, ceres::Jet): 6-vectors stacked [angular; linear]
// as in Featherstone, "Rigid Body Dynamics Algorithms" (RBDA), ch. 2. Everything here is a
// small fixed-size function so that it inlines and never allocates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rea {

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S>
using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S>
using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S>
using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

/// Rigid transform: the pose of a child frame in a parent frame. R holds the child's axes in
/// parent coordinates and p the child origin in parent coordinates (Pinocchio's liMi).
template <class S>
struct Se3 {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> p = Vec3<S>::Zero();
};

/// Spatial inertia about a frame's origin, in that frame: mass m, first moment h = m c and
/// rotational inertia Ibar about the origin (RBDA eq. 2.63 written in its (m, h, Ibar) form).
template <class S>
struct SpatialInertia {
  S m = S(0);
  Vec3<S> h = Vec3<S>::Zero();
  Mat3<S> I = Mat3<S>::Zero();

  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
};

template <class S>
inline Mat3<S> skew(const Vec3<S>& v) {
  Mat3<S> m;
  m << S(0), -v.z(), v.y(), v.z(), S(0), -v.x(), -v.y(), v.x(), S(0);
  return m;
}

/// a ∘ b: pose of b's child in a's parent.
template <class S>
inline Se3<S> compose(const Se3<S>& a, const Se3<S>& b) {
  Se3<S> out;
  out.R.noalias() = a.R * b.R;
  out.p.noalias() = a.R * b.p;
  out.p += a.p;
  return out;
}

/// Motion vector given in the child frame, expressed in the parent frame.
template <class S>
inline Vec6<S> actMotion(const Se3<S>& X, const Vec6<S>& v) {
  Vec6<S> out;
  out.template head<3>().noalias() = X.R * v.template head<3>();
  out.template tail<3>().noalias() = X.R * v.template tail<3>();
  out.template tail<3>() += X.p.cross(Vec3<S>(out.template head<3>()));
  return out;
}

/// Force vector given in the child frame, expressed in the parent frame.
template <class S>
inline Vec6<S> actForce(const Se3<S>& X, const Vec6<S>& f) {
  Vec6<S> out;
  out.template tail<3>().noalias() = X.R * f.template tail<3>();
  out.template head<3>().noalias() = X.R * f.template head<3>();
  out.template head<3>() += X.p.cross(Vec3<S>(out.template tail<3>()));
  return out;
}

/// Spatial inertia given in the child frame, expressed about the parent origin in parent axes.
/// With y = R h, the parallel-axis theorem gives Ibar' = R Ibar Rᵀ − m[p]×² − [p]×[y]× − [y]×[p]×;
/// using [a]×[b]× = b aᵀ − (a·b) 1 this is
///   R Ibar Rᵀ + (m|p|² + 2 p·y) 1 − m p pᵀ − p yᵀ − y pᵀ,
/// which needs no division by m (massless links stay exact) and no 3x3 products but one.
template <class S>
inline SpatialInertia<S> actInertia(const Se3<S>& X, const SpatialInertia<S>& I) {
  SpatialInertia<S> out;
  out.m = I.m;
  const Vec3<S> y = X.R * I.h;
  out.h = y + I.m * X.p;
  const Mat3<S> RI = X.R * I.I;
  const Vec3<S>& p = X.p;
  const S diag = I.m * p.squaredNorm() + S(2) * p.dot(y);
  const Vec3<S> mp_y = I.m * p + y;  // m p pᵀ + y pᵀ = (m p + y) pᵀ
  for (int c = 0; c < 3; ++c)
    for (int r = c; r < 3; ++r) {
      S v = RI.row(r).dot(X.R.row(c)) - mp_y[r] * p[c] - p[r] * y[c];
      if (r == c) v += diag;
      out.I(r, c) = v;
      out.I(c, r) = v;
    }
  return out;
}

/// Momentum of a body moving with spatial velocity v: I v (RBDA eq. 2.62).
template <class S>
inline Vec6<S> mulInertia(const SpatialInertia<S>& I, const Vec6<S>& v) {
  const Vec3<S> w = v.template head<3>();
  const Vec3<S> u = v.template tail<3>();
  Vec6<S> out;
  out.template head<3>().noalias() = I.I * w;
  out.template head<3>() += I.h.cross(u);
  out.template tail<3>() = I.m * u - I.h.cross(w);
  return out;
}

/// Motion cross product v ×m m (RBDA eq. 2.31).
template <class S>
inline Vec6<S> crossMotion(const Vec6<S>& v, const Vec6<S>& m) {
  const Vec3<S> w = v.template head<3>();
  const Vec3<S> u = v.template tail<3>();
  Vec6<S> out;
  out.template head<3>() = w.cross(Vec3<S>(m.template head<3>()));
  out.template tail<3>() = w.cross(Vec3<S>(m.template tail<3>())) + u.cross(Vec3<S>(m.template head<3>()));
  return out;
}

/// Force cross product v ×* f (RBDA eq. 2.32).
template <class S>
inline Vec6<S> crossForce(const Vec6<S>& v, const Vec6<S>& f) {
  const Vec3<S> w = v.template head<3>();
  const Vec3<S> u = v.template tail<3>();
  Vec6<S> out;
  out.template head<3>() = w.cross(Vec3<S>(f.template head<3>())) + u.cross(Vec3<S>(f.template tail<3>()));
  out.template tail<3>() = w.cross(Vec3<S>(f.template tail<3>()));
  return out;
}

/// URDF roll-pitch-yaw to a rotation matrix: R = Rz(yaw) Ry(pitch) Rx(roll).
template <class S>
inline Mat3<S> rpyToMatrix(const Vec3<S>& rpy) {
  using std::cos;
  using std::sin;
  const S cr = cos(rpy.x()), sr = sin(rpy.x());
  const S cp = cos(rpy.y()), sp = sin(rpy.y());
  const S cy = cos(rpy.z()), sy = sin(rpy.z());
  Mat3<S> R;
  // The matrix row by row:
  // clang-format off
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
       -sp, cp * sr, cp * cr;
  // clang-format on
  return R;
}

/// Rotation by angle q about unit axis a (Rodrigues).
template <class S>
inline Mat3<S> axisAngle(const Vec3<double>& a, const S& q) {
  using std::cos;
  using std::sin;
  const S c = cos(q), s = sin(q), t = S(1) - c;
  Mat3<S> R;
  R << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
  return R;
}

}  // namespace rea
